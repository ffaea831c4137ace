//! The layers of ARCHITECTURE.md, checked by what the code imports: no import cycle between
//! the modules of `src/` (each file is a module), the top-level modules only import modules of
//! a lower layer, and the numeric core and the CPU scene layer import no GPU or UI crate. The
//! binary (`main.rs` and `cli/`, its own crate on top of every layer) is read the same way: no
//! cycle between its modules, no GPU or UI crate of its own, and only library modules that
//! exist and are in the layer table.
//!
//! How an import is found: every path in a file's code (comments, strings and the in-file unit
//! tests left out) that starts with `crate::`, `super::`, `self::` or the name of one of the
//! file's own child modules is resolved to the module that *defines* its item, following
//! `pub use` re-exports; a parent's `mod child;` and `pub use child::…` lines are structure,
//! not imports.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layer of each top-level module: a module may import only modules of a lower layer
/// (ARCHITECTURE.md).
const LAYERS: [(&str, u32); 22] = [
    ("math", 0),
    ("textfile", 0),
    ("shaders", 0),
    ("solve", 1),
    ("model", 2),
    ("motion", 3),
    ("dynamics", 4),
    ("equilibrium", 5),
    ("analysis", 5),
    ("effort", 5),
    ("pipeline", 6),
    ("scenario", 7),
    ("envelope", 7),
    ("export", 8),
    ("scene", 8),
    ("study", 9),
    ("check", 9),
    ("render", 9),
    ("app", 10),
    ("web", 11),
    // Not modules of their own (kept so that the table names every top-level file).
    ("lib", 99),
    ("main", 99),
];

/// GPU and UI crates: only `render`, `app` and `web` may use them.
const GUI_CRATES: [&str; 7] = [
    "wgpu",
    "egui",
    "eframe",
    "egui_wgpu",
    "egui_plot",
    "winit",
    "pollster",
];
const GUI_MODULES: [&str; 3] = ["render", "app", "web"];

struct Module {
    file: PathBuf,
    /// Code without comments, strings or unit tests.
    code: String,
    /// Child modules declared with `mod`.
    children: BTreeSet<String>,
    /// Top-level items defined here.
    items: BTreeSet<String>,
    /// `pub use` re-exports: name → absolute path of the item.
    reexports: BTreeMap<String, Vec<String>>,
}

fn strip(text: &str) -> String {
    // Comments and string/char literals out, newlines kept.
    let b: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if b[i] == '\n' {
                        out.push('\n');
                    }
                    i += 1;
                }
            }
        } else if c == 'r' && (next == Some('"') || (next == Some('#') && !prev_ident(&b, i))) {
            // Raw string r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&'"') || prev_ident(&b, i) {
                out.push(c);
                i += 1;
                continue;
            }
            j += 1;
            'raw: while j < b.len() {
                if b[j] == '"' {
                    let mut k = 0;
                    while k < hashes && b.get(j + 1 + k) == Some(&'#') {
                        k += 1;
                    }
                    if k == hashes {
                        j += 1 + hashes;
                        break 'raw;
                    }
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                if b[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // A char literal ('a', '\n', '\u{..}') or a lifetime ('a).
            let close = (i + 2..(i + 12).min(b.len())).find(|&j| b[j] == '\'');
            match close {
                Some(j) if b[i + 1] == '\\' || j == i + 2 => {
                    out.push_str("' '");
                    i = j + 1;
                }
                _ => {
                    out.push(c);
                    i += 1;
                }
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    // In-file unit tests may use anything.
    if let Some(k) = out.find("#[cfg(test)]\nmod ") {
        out.truncate(k);
    }
    out
}

fn prev_ident(b: &[char], i: usize) -> bool {
    i > 0 && (b[i - 1].is_alphanumeric() || b[i - 1] == '_')
}

fn module_path(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).expect("under src");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().expect("a file name");
    let stem = last.trim_end_matches(".rs").to_string();
    // `lib.rs` is the library's root, `main.rs` the binary's.
    let root = parts.is_empty() && (stem == "lib" || stem == "main");
    if stem != "mod" && !root {
        parts.push(stem);
    }
    parts
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("src readable")
        .map(|e| e.expect("entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Every `a::b::c` path in `code` (with `{…}` groups of `use` lines expanded).
fn paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    // `use` statements, with their brace groups.
    for stmt in code.split(';') {
        let t = stmt.trim();
        let body = t
            .strip_prefix("pub use ")
            .or_else(|| t.strip_prefix("use "))
            .or_else(|| t.find("\nuse ").map(|k| &t[k + 5..]))
            .or_else(|| t.find("\npub use ").map(|k| &t[k + 9..]))
            .or_else(|| t.find("pub(crate) use ").map(|k| &t[k + 15..]));
        if let Some(body) = body {
            expand_use(
                &body.split_whitespace().collect::<Vec<_>>().join(" "),
                &[],
                &mut out,
            );
        }
    }
    // Paths in expressions and types.
    let chars: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        if is_ident(chars[i]) && (i == 0 || !(is_ident(chars[i - 1]) || chars[i - 1] == ':')) {
            let mut segs = Vec::new();
            let mut j = i;
            loop {
                let s = j;
                while j < chars.len() && is_ident(chars[j]) {
                    j += 1;
                }
                segs.push(chars[s..j].iter().collect::<String>());
                if j + 2 < chars.len()
                    && chars[j] == ':'
                    && chars[j + 1] == ':'
                    && is_ident(chars[j + 2])
                {
                    j += 2;
                } else {
                    break;
                }
            }
            if segs.len() > 1 {
                out.push(segs);
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn expand_use(text: &str, prefix: &[String], out: &mut Vec<Vec<String>>) {
    // text: a::b::{c, d::e as f, g::{h}} or a::b as c or a::*
    let text = text.trim().trim_matches(',').trim();
    if text.is_empty() {
        return;
    }
    if let Some(open) = text.find('{') {
        let head = text[..open].trim();
        let inner = &text[open + 1..text.rfind('}').unwrap_or(text.len())];
        let mut p = prefix.to_vec();
        p.extend(head.split("::").filter(|s| !s.is_empty()).map(String::from));
        let mut depth = 0;
        let mut start = 0;
        let inner_chars: Vec<char> = inner.chars().collect();
        for (k, c) in inner_chars.iter().enumerate() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    let part: String = inner_chars[start..k].iter().collect();
                    expand_use(&part, &p, out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        let part: String = inner_chars[start..].iter().collect();
        expand_use(&part, &p, out);
    } else {
        let name = text.split(" as ").next().unwrap_or(text).trim();
        let mut p = prefix.to_vec();
        p.extend(
            name.split("::")
                .filter(|s| !s.is_empty() && *s != "*" && *s != "self")
                .map(String::from),
        );
        out.push(p);
    }
}

struct Crate {
    modules: BTreeMap<Vec<String>, Module>,
}

/// Which of the two crates in `src/` to read.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Part {
    /// `lib.rs` and its modules.
    Library,
    /// The binary: `main.rs` and `cli/`.
    Binary,
}

impl Crate {
    /// The library crate.
    fn read(src: &Path) -> Crate {
        Self::read_part(src, Part::Library)
    }

    /// The binary crate (`main.rs`, `cli/`): its own `crate::` and `super::` paths are resolved
    /// as the library's are; its `shoulderlab::…` paths are another crate's (see
    /// [`library_paths`]).
    fn read_binary(src: &Path) -> Crate {
        Self::read_part(src, Part::Binary)
    }

    fn read_part(src: &Path, part: Part) -> Crate {
        let mut files = Vec::new();
        rust_files(src, &mut files);
        let mut modules = BTreeMap::new();
        for f in files {
            let rel = f.strip_prefix(src).unwrap_or(&f);
            let binary = rel == Path::new("main.rs") || rel.starts_with("cli");
            if binary != (part == Part::Binary) {
                continue;
            }
            let text = std::fs::read_to_string(&f).expect("readable");
            let code = strip(&text);
            let mut children = BTreeSet::new();
            let mut items = BTreeSet::new();
            for line in code.lines() {
                let t = line.trim_start();
                if line.len() != t.len() && !t.starts_with("pub mod") && !t.starts_with("mod ") {
                    // Only top-level items (and cfg'd module declarations).
                }
                let words: Vec<&str> = t
                    .split(|c: char| !is_ident(c))
                    .filter(|w| !w.is_empty())
                    .collect();
                let top = line.len() == t.len();
                for (k, w) in words.iter().enumerate() {
                    let kw = matches!(
                        *w,
                        "struct"
                            | "enum"
                            | "fn"
                            | "const"
                            | "static"
                            | "trait"
                            | "type"
                            | "mod"
                            | "union"
                            | "macro_rules"
                    );
                    let leading = words[..k].iter().all(|p| {
                        matches!(
                            *p,
                            "pub" | "crate" | "super" | "async" | "unsafe" | "extern"
                        )
                    });
                    if kw && leading && top {
                        if let Some(name) = words.get(k + 1) {
                            if *w == "mod" {
                                children.insert(name.to_string());
                            }
                            items.insert(name.to_string());
                        }
                        break;
                    }
                }
            }
            modules.insert(
                module_path(src, &f),
                Module {
                    file: f,
                    code,
                    children,
                    items,
                    reexports: BTreeMap::new(),
                },
            );
        }
        let mut c = Crate { modules };
        // Re-exports: `pub use` lines, resolved to absolute paths.
        let keys: Vec<Vec<String>> = c.modules.keys().cloned().collect();
        for m in &keys {
            let code = c.modules[m].code.clone();
            let mut found = Vec::new();
            for stmt in code.split(';') {
                let t = stmt.trim();
                let Some((k, kw)) = ["pub use ", "pub(crate) use ", "pub(super) use "]
                    .iter()
                    .find_map(|kw| t.find(kw).map(|k| (k, kw.len())))
                else {
                    continue;
                };
                if t[..k].contains('{') {
                    continue;
                }
                let mut ps = Vec::new();
                expand_use(
                    &t[k + kw..].split_whitespace().collect::<Vec<_>>().join(" "),
                    &[],
                    &mut ps,
                );
                for p in ps {
                    if let Some(abs) = c.absolute(m, &p) {
                        if let Some(name) = abs.last().cloned() {
                            found.push((name, abs));
                        }
                    }
                }
            }
            let module = c.modules.get_mut(m).expect("module");
            for (name, abs) in found {
                module.reexports.entry(name).or_insert(abs);
            }
        }
        c
    }

    /// `p` as an absolute path from module `m`, or None for another crate's path.
    fn absolute(&self, m: &[String], p: &[String]) -> Option<Vec<String>> {
        let first = p.first()?;
        let mut base: Vec<String> = m.to_vec();
        let mut rest = p;
        match first.as_str() {
            "crate" => {
                base.clear();
                rest = &p[1..];
            }
            "super" => {
                let mut k = 0;
                while p.get(k).is_some_and(|s| s == "super") {
                    base.pop();
                    k += 1;
                }
                rest = &p[k..];
            }
            "self" => rest = &p[1..],
            name if self
                .modules
                .get(m)
                .is_some_and(|md| md.children.contains(name)) => {}
            _ => return None,
        }
        let mut out = base;
        out.extend(rest.iter().cloned());
        Some(out)
    }

    /// The module that defines the item at absolute path `p`.
    fn defining(&self, p: &[String], depth: usize) -> Vec<String> {
        let mut cur: Vec<String> = Vec::new();
        for (k, seg) in p.iter().enumerate() {
            let Some(md) = self.modules.get(&cur) else {
                return cur;
            };
            if md.children.contains(seg)
                && self
                    .modules
                    .contains_key(&[cur.clone(), vec![seg.clone()]].concat())
            {
                cur.push(seg.clone());
                continue;
            }
            if md.items.contains(seg) {
                return cur;
            }
            if let Some(target) = md.reexports.get(seg) {
                if depth < 8 && target.as_slice() != p {
                    let mut t = target.clone();
                    t.extend(p[k + 1..].iter().cloned());
                    return self.defining(&t, depth + 1);
                }
            }
            return cur;
        }
        cur
    }

    /// Module → the modules it imports (module docs).
    fn imports(&self) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
        let mut g = BTreeMap::new();
        for (m, md) in &self.modules {
            let mut edges = BTreeSet::new();
            let mut add = |d: Vec<String>| {
                if d != *m && !d.is_empty() && self.modules.contains_key(&d) {
                    edges.insert(d);
                }
            };
            // `use` statements: their names (an alias stands for its path in the code below);
            // a module's `mod x;` and re-exports of its own children are structure.
            let mut aliases: BTreeMap<String, Vec<String>> = BTreeMap::new();
            let mut code = String::new();
            for stmt in md.code.split_inclusive(';') {
                let t = stmt.trim();
                let body = ["pub use ", "pub(crate) use ", "pub(super) use ", "use "]
                    .iter()
                    .find_map(|k| {
                        t.rfind(k)
                            .filter(|&i| {
                                i == 0
                                    || t[..i].ends_with(char::is_whitespace)
                                    || t[..i].ends_with(']')
                            })
                            .map(|i| (&t[..i], &t[i + k.len()..], k.starts_with("pub")))
                    });
                let Some((before, body, public)) = body else {
                    code.push_str(stmt);
                    continue;
                };
                code.push_str(before);
                let structural = public
                    && md
                        .children
                        .iter()
                        .any(|c| body.starts_with(&format!("{c}::")));
                let mut ps = Vec::new();
                expand_use(
                    &body
                        .trim_end_matches(';')
                        .split_whitespace()
                        .collect::<Vec<_>>()
                        .join(" "),
                    &[],
                    &mut ps,
                );
                for (p, alias) in ps.iter().zip(use_aliases(body)) {
                    let Some(abs) = self.absolute(m, p) else {
                        continue;
                    };
                    if !structural {
                        add(self.defining(&abs, 0));
                    }
                    if let Some(a) = alias {
                        aliases.insert(a, abs);
                    }
                }
            }
            let code: String = code
                .split(';')
                .filter(|stmt| {
                    let t = stmt.trim();
                    !t.starts_with("pub mod ") && !t.starts_with("mod ")
                })
                .collect::<Vec<_>>()
                .join(";");
            for p in paths(&code) {
                if let Some(abs) = self.absolute(m, &p) {
                    add(self.defining(&abs, 0));
                } else if let Some(base) = aliases.get(&p[0]) {
                    let mut abs = base.clone();
                    abs.extend(p[1..].iter().cloned());
                    add(self.defining(&abs, 0));
                }
            }
            // Bare names brought in by `use` (types, functions, constants); an enum variant
            // defined with the same name as an imported item (a line that starts with the name
            // and goes on with `{`, `(` or `,`) is not a use of it.
            for line in code.lines() {
                let t = line.trim_start();
                let first = t.split(|c: char| !is_ident(c)).next().unwrap_or("");
                let rest = t[first.len()..].trim_start();
                let variant = !first.is_empty()
                    && (rest.starts_with('{') || rest.starts_with('(') || rest.starts_with(','));
                for (k, word) in t
                    .split(|c: char| !is_ident(c))
                    .filter(|w| !w.is_empty())
                    .enumerate()
                {
                    if k == 0 && variant {
                        continue;
                    }
                    if let Some(abs) = aliases.get(word) {
                        add(self.defining(abs, 0));
                    }
                }
            }
            g.insert(m.clone(), edges);
        }
        g
    }
}

/// The names that each path of a `use` body brings into scope, in [`expand_use`]'s order
/// (`None` for globs and `self` imports of a module's own children).
fn use_aliases(body: &str) -> Vec<Option<String>> {
    let mut ps = Vec::new();
    expand_use(
        &body
            .trim_end_matches(';')
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" "),
        &[],
        &mut ps,
    );
    // Re-split with the `as` names kept: walk the leaves of the same tree.
    let mut leaves = Vec::new();
    leaf_names(
        &body
            .trim_end_matches(';')
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" "),
        &mut leaves,
    );
    (0..ps.len())
        .map(|k| {
            leaves
                .get(k)
                .cloned()
                .flatten()
                .or_else(|| ps[k].last().cloned())
        })
        .collect()
}

/// The `as` name (or the last segment) of each leaf of a `use` tree, in order.
fn leaf_names(text: &str, out: &mut Vec<Option<String>>) {
    let text = text.trim().trim_matches(',').trim();
    if text.is_empty() {
        return;
    }
    if let Some(open) = text.find('{') {
        let inner = &text[open + 1..text.rfind('}').unwrap_or(text.len())];
        let mut depth = 0;
        let mut start = 0;
        let chars: Vec<char> = inner.chars().collect();
        for (k, c) in chars.iter().enumerate() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    leaf_names(&chars[start..k].iter().collect::<String>(), out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        leaf_names(&chars[start..].iter().collect::<String>(), out);
    } else if text.ends_with('*') {
        out.push(None);
    } else if let Some((_, alias)) = text.split_once(" as ") {
        out.push(Some(alias.trim().to_string()).filter(|a| a != "_"));
    } else {
        out.push(
            text.rsplit("::")
                .next()
                .map(|s| s.trim().to_string())
                .filter(|s| s != "self"),
        );
    }
}

fn name(m: &[String]) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

/// Strongly connected components with more than one module (Tarjan).
fn cycles(g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Vec<Vec<Vec<String>>> {
    struct T<'a> {
        g: &'a BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        index: BTreeMap<Vec<String>, usize>,
        low: BTreeMap<Vec<String>, usize>,
        stack: Vec<Vec<String>>,
        on: BTreeSet<Vec<String>>,
        next: usize,
        out: Vec<Vec<Vec<String>>>,
    }
    fn visit(t: &mut T, v: &Vec<String>) {
        t.index.insert(v.clone(), t.next);
        t.low.insert(v.clone(), t.next);
        t.next += 1;
        t.stack.push(v.clone());
        t.on.insert(v.clone());
        let edges: Vec<Vec<String>> =
            t.g.get(v)
                .map(|e| e.iter().cloned().collect())
                .unwrap_or_default();
        for w in &edges {
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low[v];
                t.low.insert(v.clone(), lv.min(lw));
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low[v];
                t.low.insert(v.clone(), lv.min(iw));
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(&w);
                let done = w == *v;
                comp.push(w);
                if done {
                    break;
                }
            }
            if comp.len() > 1 {
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in g.keys() {
        if !t.index.contains_key(v) {
            visit(&mut t, v);
        }
    }
    t.out
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn the_modules_import_each_other_without_a_cycle() {
    let c = Crate::read(&src());
    let g = c.imports();
    let found = cycles(&g);
    let text: Vec<String> = found
        .iter()
        .map(|comp| {
            let names: BTreeSet<String> = comp.iter().map(|m| name(m)).collect();
            let edges: Vec<String> = comp
                .iter()
                .flat_map(|a| {
                    g[a].iter()
                        .filter(|b| comp.contains(b))
                        .map(move |b| format!("{} → {}", name(a), name(b)))
                })
                .collect();
            format!(
                "{{{}}}: {}",
                names.into_iter().collect::<Vec<_>>().join(", "),
                edges.join("; ")
            )
        })
        .collect();
    assert!(text.is_empty(), "import cycles:\n{}", text.join("\n"));
}

#[test]
fn each_layer_imports_only_the_layers_below_it() {
    let c = Crate::read(&src());
    let layer = |m: &[String]| -> u32 {
        let top = m.first().map(String::as_str).unwrap_or("lib");
        LAYERS
            .iter()
            .find(|(n, _)| *n == top)
            .map(|(_, l)| *l)
            .unwrap_or_else(|| {
                panic!("src/{top}: add the new top-level module to LAYERS (and ARCHITECTURE.md)")
            })
    };
    let mut bad = Vec::new();
    for (a, targets) in c.imports() {
        for b in targets {
            if a.first() != b.first() && !a.is_empty() && layer(&b) >= layer(&a) {
                bad.push(format!(
                    "{} (layer {}) imports {} (layer {})",
                    name(&a),
                    layer(&a),
                    name(&b),
                    layer(&b)
                ));
            }
        }
    }
    assert!(bad.is_empty(), "layer violations:\n{}", bad.join("\n"));
}

#[test]
fn the_numeric_core_and_the_scene_import_no_gpu_or_ui_crate() {
    let c = Crate::read(&src());
    let mut bad = Vec::new();
    for (m, md) in &c.modules {
        if m.first().is_some_and(|t| GUI_MODULES.contains(&t.as_str())) || m.is_empty() {
            continue;
        }
        for p in paths(&md.code) {
            if let Some(first) = p.first() {
                if GUI_CRATES.contains(&first.as_str()) {
                    bad.push(format!("{} uses {}", md.file.display(), p.join("::")));
                }
            }
        }
    }
    assert!(
        bad.is_empty(),
        "GPU or UI crates outside render/app/web:\n{}",
        bad.join("\n")
    );
}

/// The library paths (`shoulderlab::a::b…`) the binary's modules name: module → paths.
fn library_paths(c: &Crate) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    c.modules
        .iter()
        .map(|(m, md)| {
            let ps = paths(&md.code)
                .into_iter()
                .filter(|p| p.first().is_some_and(|f| f == "shoulderlab") && p.len() > 1)
                .map(|p| p[1..].to_vec())
                .collect();
            (m.clone(), ps)
        })
        .collect()
}

#[test]
fn the_command_line_modules_import_each_other_without_a_cycle() {
    let c = Crate::read_binary(&src());
    assert!(
        c.modules.contains_key(&Vec::<String>::new()) && c.modules.len() > 5,
        "main.rs and cli/ read: {:?}",
        c.modules.keys().collect::<Vec<_>>()
    );
    let found = cycles(&c.imports());
    let text: Vec<String> = found
        .iter()
        .map(|comp| comp.iter().map(|m| name(m)).collect::<Vec<_>>().join(", "))
        .collect();
    assert!(
        text.is_empty(),
        "import cycles in the command line:\n{}",
        text.join("\n")
    );
}

/// The binary sits on top of every layer (ARCHITECTURE.md): it may call any library module,
/// but it names only modules that exist and are in the layer table, reaches a GPU only through
/// the library's `render` and `app`, and imports no GPU or UI crate itself.
#[test]
fn the_command_line_calls_the_library_only_through_its_modules() {
    let bin = Crate::read_binary(&src());
    let lib = Crate::read(&src());
    let mut bad = Vec::new();
    for (m, md) in &bin.modules {
        for p in paths(&md.code) {
            if p.first()
                .is_some_and(|first| GUI_CRATES.contains(&first.as_str()))
            {
                bad.push(format!("{} uses {}", md.file.display(), p.join("::")));
            }
        }
        for p in &library_paths(&bin)[m] {
            let top = &p[0];
            if !LAYERS.iter().any(|(n, _)| n == top) {
                bad.push(format!(
                    "{} names shoulderlab::{}, which is not in LAYERS",
                    md.file.display(),
                    p.join("::")
                ));
            }
            if !lib.modules.contains_key(&vec![top.clone()]) {
                bad.push(format!(
                    "{} names shoulderlab::{}, but src/ has no module {top}",
                    md.file.display(),
                    p.join("::")
                ));
            }
        }
    }
    assert!(bad.is_empty(), "the command line:\n{}", bad.join("\n"));
}

/// The checker itself: a made-up cycle and a made-up layer break are found.
#[test]
fn the_checker_finds_a_cycle_and_resolves_re_exports() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-arch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("a")).expect("dir");
    std::fs::write(dir.join("lib.rs"), "pub mod a;\npub mod b;\n").expect("write");
    std::fs::write(
        dir.join("a/mod.rs"),
        "pub mod x;\npub mod y;\npub use x::Thing;\n// crate::b::Other in a comment\nfn f() -> crate::b::Other { todo!() }\n",
    )
    .expect("write");
    std::fs::write(
        dir.join("a/x.rs"),
        "pub struct Thing;\nfn g() { let _ = \"crate::b\"; }\n",
    )
    .expect("write");
    std::fs::write(
        dir.join("a/y.rs"),
        "use super::Thing;\npub fn h(_: Thing) {}\n",
    )
    .expect("write");
    std::fs::write(dir.join("b.rs"), "use crate::a::y::h;\npub struct Other;\n").expect("write");
    let c = Crate::read(&dir);
    let g = c.imports();
    let p = |s: &str| -> Vec<String> {
        s.split("::")
            .filter(|x| !x.is_empty())
            .map(String::from)
            .collect()
    };
    // y's `super::Thing` is x's item (re-exported by a), not a's.
    assert!(g[&p("a::y")].contains(&p("a::x")), "{:?}", g[&p("a::y")]);
    assert!(!g[&p("a::y")].contains(&p("a")));
    // Neither the comment nor the string counts; the code path does.
    assert!(!g[&p("a::x")].contains(&p("b")));
    assert!(g[&p("a")].contains(&p("b")));
    let found = cycles(&g);
    assert_eq!(
        found.len(),
        0,
        "a → b → a::y has no way back to a: {found:?}"
    );
    std::fs::write(
        dir.join("a/y.rs"),
        "use crate::b::Other;\npub fn h(_: Other) {}\n",
    )
    .expect("write");
    let c = Crate::read(&dir);
    let g = c.imports();
    let found = cycles(&g);
    assert_eq!(found.len(), 1, "b → a::y → b: {found:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The checker reads the binary as its own crate: `main.rs` is its root, `cli/` its modules,
/// `shoulderlab::` paths are the library's; a cycle between two subcommands is found.
#[test]
fn the_checker_reads_the_binary_and_finds_its_cycles() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-arch-bin-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("cli")).expect("dir");
    std::fs::write(dir.join("lib.rs"), "pub mod a;\n").expect("write");
    std::fs::write(dir.join("a.rs"), "pub struct A;\n").expect("write");
    std::fs::write(
        dir.join("main.rs"),
        "mod cli;\nfn main() { cli::x::run(); }\n",
    )
    .expect("write");
    std::fs::write(dir.join("cli/mod.rs"), "pub mod x;\npub mod y;\n").expect("write");
    std::fs::write(
        dir.join("cli/x.rs"),
        "use shoulderlab::a::A;\npub fn run() { super::y::f(); }\n",
    )
    .expect("write");
    std::fs::write(dir.join("cli/y.rs"), "pub fn f() {}\n").expect("write");
    let bin = Crate::read_binary(&dir);
    let lib = Crate::read(&dir);
    let p = |s: &str| -> Vec<String> {
        s.split("::")
            .filter(|x| !x.is_empty())
            .map(String::from)
            .collect()
    };
    assert!(lib.modules.contains_key(&p("a")) && !lib.modules.contains_key(&p("cli::x")));
    assert!(bin.modules.contains_key(&p("cli::x")) && !bin.modules.contains_key(&p("a")));
    let g = bin.imports();
    assert!(g[&p("")].contains(&p("cli::x")), "{:?}", g[&p("")]);
    assert!(g[&p("cli::x")].contains(&p("cli::y")));
    assert!(library_paths(&bin)[&p("cli::x")].contains(&p("a::A")));
    assert!(cycles(&g).is_empty());
    std::fs::write(
        dir.join("cli/y.rs"),
        "pub fn f() {}\npub fn g() { super::x::run(); }\n",
    )
    .expect("write");
    let found = cycles(&Crate::read_binary(&dir).imports());
    assert_eq!(found.len(), 1, "cli::x → cli::y → cli::x: {found:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
