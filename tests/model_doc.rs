//! docs/model.md is the model's reference inside the repository: every "docs/model.md §N"
//! citation in the code, the tests and the README names a section it has, no citation points
//! outside the repository (to the specification's own file), and its generated tables are the ones the code gives
//! (`shoulderlab describe --markdown`; `scripts/model-doc` regenerates them).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use shoulderlab::export::describe;
use shoulderlab::model::asset::ModelAsset;

const DOC: &str = "docs/model.md";
const CITE: &str = "docs/model.md";
/// A citation of the specification's file, which is not in the repository (written in two
/// parts so that this file does not cite it).
const LEGACY: &str = concat!("MODEL", ".md §");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The section numbers of the document's headings: `## 4. Geometry` → "4", `### 4.5 Lines` →
/// "4.5", `#### 4.5.1 Collision` → "4.5.1".
fn sections(doc: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut in_code = false;
    for line in doc.lines() {
        if line.starts_with("```") {
            in_code = !in_code;
        }
        if in_code || !line.starts_with("##") {
            continue;
        }
        let rest = line.trim_start_matches('#').trim_start();
        let number: String = rest
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        let number = number.trim_end_matches('.');
        if !number.is_empty() {
            out.insert(number.to_string());
        }
    }
    out
}

/// A section number at the start of `s` (after an optional `§`/`§§` and spaces): `4.5.1`.
fn number_at(s: &str) -> Option<(String, usize)> {
    let t = s.trim_start_matches('§').trim_start();
    let skipped = s.len() - t.len();
    let n: String = t
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    let n = n.trim_end_matches('.').to_string();
    if n.is_empty() || !n.starts_with(|c: char| c.is_ascii_digit()) {
        None
    } else {
        Some((n.clone(), skipped + n.len()))
    }
}

/// Every section a citation names: "docs/model.md §4.4–4.5", "§5.1–§5.2", "§§2.3, 2.4 and 7".
/// Text is joined across comment line breaks first (`//!`, `///`, `//` markers removed), so a
/// citation split over two lines is read whole.
fn citations(text: &str) -> Vec<String> {
    let joined: String = text
        .lines()
        .map(|l| {
            let t = l.trim_start();
            t.trim_start_matches("//!")
                .trim_start_matches("///")
                .trim_start_matches("//")
                .trim_start()
        })
        .collect::<Vec<_>>()
        .join(" ");
    let mut out = Vec::new();
    let mut rest = joined.as_str();
    while let Some(i) = rest.find(CITE) {
        rest = &rest[i + CITE.len()..];
        let mut s = rest.trim_start();
        if !s.starts_with('§') {
            continue;
        }
        while let Some((n, used)) = number_at(s) {
            out.push(n);
            s = &s[used..];
            // A range or a list goes on: "–4.5", "-§5.2", ", 2.4", " and 7".
            let next = ["–", "-", ", ", " and ", " or "]
                .iter()
                .find(|sep| s.starts_with(**sep) && number_at(&s[sep.len()..]).is_some());
            match next {
                Some(sep) => s = &s[sep.len()..],
                None => break,
            }
        }
    }
    out
}

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            if p.file_name()
                .is_some_and(|n| n == "target" || n == "corpus")
            {
                continue;
            }
            files_under(&p, out);
        } else if p
            .extension()
            .and_then(|x| x.to_str())
            .is_some_and(|x| matches!(x, "rs" | "md" | "toml" | "sh" | "js" | "html" | "wgsl"))
        {
            out.push(p);
        }
    }
}

fn cited_files() -> Vec<PathBuf> {
    let r = root();
    let mut files = Vec::new();
    for d in [
        "src", "tests", "benches", "examples", "web", "scripts", "assets", "shaders", "fuzz",
    ] {
        files_under(&r.join(d), &mut files);
    }
    for f in ["README.md", "ARCHITECTURE.md", "Cargo.toml"] {
        files.push(r.join(f));
    }
    files.retain(|f| f.is_file());
    files
}

#[test]
fn every_section_citation_names_a_section_of_the_document() {
    let doc = std::fs::read_to_string(root().join(DOC)).expect("docs/model.md");
    let have = sections(&doc);
    assert!(have.contains("4.5") && have.contains("11"), "{have:?}");
    let mut bad = Vec::new();
    let mut count = 0;
    for f in cited_files() {
        let Ok(text) = std::fs::read_to_string(&f) else {
            continue;
        };
        let name = f.strip_prefix(root()).unwrap_or(&f).display().to_string();
        for n in citations(&text) {
            count += 1;
            if !have.contains(&n) {
                bad.push(format!("{name}: docs/model.md §{n}"));
            }
        }
        for (i, line) in text.lines().enumerate() {
            if line.contains(LEGACY) {
                bad.push(format!(
                    "{name}:{}: cites the specification's file, which is not in the repository; \
                     cite docs/model.md",
                    i + 1
                ));
            }
        }
    }
    assert!(
        count > 100,
        "only {count} citations found: is the scan broken?"
    );
    assert!(
        bad.is_empty(),
        "citations without a section:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_citation_reader_reads_ranges_lists_and_broken_lines() {
    assert_eq!(citations("see docs/model.md §4.5."), ["4.5"]);
    assert_eq!(citations("(docs/model.md §5.1–§5.2)"), ["5.1", "5.2"]);
    assert_eq!(citations("docs/model.md §4.4–4.5, and"), ["4.4", "4.5"]);
    assert_eq!(
        citations("docs/model.md §§2.3, 2.4 and 7"),
        ["2.3", "2.4", "7"]
    );
    assert_eq!(citations("/// at (docs/model.md\n/// §2.4) when"), ["2.4"]);
    assert_eq!(citations("docs/model.md, and §3"), Vec::<String>::new());
    let doc = "# T\n## 4. Geometry\n### 4.5 Lines\n```\n## 9. not a heading\n```\n";
    assert_eq!(
        sections(doc),
        BTreeSet::from(["4".to_string(), "4.5".to_string()])
    );
}

#[test]
fn the_generated_tables_are_the_ones_the_code_gives() {
    let doc = std::fs::read_to_string(root().join(DOC)).expect("docs/model.md");
    let asset = ModelAsset::default_asset().expect("built-in asset");
    let want = describe::splice(&doc, &asset).expect("the blocks");
    if want != doc {
        let first = doc
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .map_or(0, |i| i + 1);
        panic!(
            "{DOC}'s generated tables differ from the code's (first at line {first}); run \
             scripts/model-doc and commit the result"
        );
    }
    for block in describe::BLOCKS {
        assert!(doc.contains(&describe::begin_marker(block)), "{block}");
    }
}
