//! The model described as tables, generated from the code so that the documentation cannot
//! drift from it (`shoulderlab describe`, docs/model.md §4.4 and §5).
//!
//! In: a [`ModelAsset`] (the built-in one for the documentation). Out: Markdown text — the
//! element table (number, name, the bones its path crosses, wrap surface, PCSA, force bound at
//! k_S = 1) and the system table (the 60 unknowns and the 22 rows of the equilibrium system in
//! order, [`crate::equilibrium::Unknown`] and [`crate::equilibrium::Row`]) — each between a
//! `<!-- BEGIN GENERATED name ... -->` and an `<!-- END GENERATED name -->` line, and
//! [`splice`], which replaces those blocks in a document.

use std::fmt::Write as _;

use crate::equilibrium::{Row, Unknown, N_ROWS, N_UNKNOWNS};
use crate::model::asset::{ModelAsset, WrapKind, SPECIFIC_TENSION_N_PER_CM2};

/// The names of the generated blocks, in the order [`markdown`] writes them.
pub const BLOCKS: [&str; 2] = ["elements", "system"];

/// The first line of a generated block.
pub fn begin_marker(block: &str) -> String {
    format!("<!-- BEGIN GENERATED {block} (shoulderlab describe --markdown) -->")
}

/// The last line of a generated block.
pub fn end_marker(block: &str) -> String {
    format!("<!-- END GENERATED {block} -->")
}

/// The element table of `asset`, without markers.
pub fn elements_table(asset: &ModelAsset) -> String {
    let mut out = String::new();
    out.push_str(
        "| # | element | bones along the path | wrap surface | PCSA [cm²] | σ·PCSA [N] | data |\n\
         |---:|---|---|---|---:|---:|---|\n",
    );
    for e in &asset.elements {
        let mut bones: Vec<&str> = Vec::new();
        for a in &e.path {
            if bones.last() != Some(&a.bone.name()) {
                bones.push(a.bone.name());
            }
        }
        let wrap = match e.wrap.as_deref() {
            None => "—".to_string(),
            Some(name) => match asset.wraps.get(name) {
                Some(w) => {
                    let kind = match w.kind {
                        WrapKind::Sphere => "sphere",
                        WrapKind::Cylinder => "cylinder",
                    };
                    format!("`{name}` ({kind}, {})", w.bone.name())
                }
                None => format!("`{name}`"),
            },
        };
        let data = if e.estimated {
            "estimated by anatomy"
        } else {
            "DAS4"
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {:.2} | {:.0} | {} |",
            e.number,
            e.name,
            bones.join(" → "),
            wrap,
            e.pcsa_cm2,
            SPECIFIC_TENSION_N_PER_CM2 * e.pcsa_cm2,
            data
        );
    }
    let _ = writeln!(
        out,
        "\nσ = {SPECIFIC_TENSION_N_PER_CM2} N/cm²; the bound of a subject is σ·PCSA·k_S·s_i \
         (§5.3). \"via\" points are not listed: the bones column names each bone the path \
         touches, origin first."
    );
    out
}

/// The table of unknowns and rows of the equilibrium system, without markers.
pub fn system_table() -> String {
    let mut out = String::new();
    let _ = writeln!(out, "Unknowns ({N_UNKNOWNS}, the columns of A in order):\n");
    out.push_str("| column | name | unknown | bounds |\n|---:|---|---|---|\n");
    for k in 0..N_UNKNOWNS {
        if let Some(u) = Unknown::from_index(k) {
            let _ = writeln!(
                out,
                "| {k} | `{}` | {} | {} |",
                u.name(),
                u.meaning(),
                u.bounds()
            );
        }
    }
    let _ = writeln!(out, "\nRows ({N_ROWS}, the rows of A and b in order):\n");
    out.push_str("| row | name | equation |\n|---:|---|---|\n");
    for r in 0..N_ROWS {
        if let Some(row) = Row::from_index(r) {
            let _ = writeln!(out, "| {r} | {} | {} |", row.name(), row.statement());
        }
    }
    out
}

/// One generated block with its markers.
fn block(name: &str, body: &str) -> String {
    format!("{}\n{}{}\n", begin_marker(name), body, end_marker(name))
}

/// Both blocks with their markers, as `shoulderlab describe --markdown` prints them.
pub fn markdown(asset: &ModelAsset) -> String {
    format!(
        "{}\n{}",
        block("elements", &elements_table(asset)),
        block("system", &system_table())
    )
}

/// Why a document's generated blocks could not be replaced.
#[derive(Debug, PartialEq, Eq, thiserror::Error)]
pub enum SpliceError {
    /// A block's begin or end line is missing (or the end comes first).
    #[error(
        "the document has no `{marker}` line; add the block's BEGIN and END lines where the \
         table belongs"
    )]
    MissingMarker {
        /// The line looked for.
        marker: String,
    },
}

/// `doc` with every generated block replaced by the tables of `asset`.
pub fn splice(doc: &str, asset: &ModelAsset) -> Result<String, SpliceError> {
    let mut out = doc.to_string();
    for (name, body) in [
        ("elements", elements_table(asset)),
        ("system", system_table()),
    ] {
        let begin = begin_marker(name);
        let end = end_marker(name);
        let missing = |marker: &str| SpliceError::MissingMarker {
            marker: marker.to_string(),
        };
        let b = out.find(&begin).ok_or_else(|| missing(&begin))?;
        let after_begin = b + begin.len();
        let e = out[after_begin..]
            .find(&end)
            .map(|i| after_begin + i)
            .ok_or_else(|| missing(&end))?;
        out.replace_range(b..e + end.len(), block(name, &body).trim_end_matches('\n'));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    type TestResult = Result<(), Box<dyn std::error::Error>>;

    #[test]
    fn the_tables_name_every_element_unknown_and_row() -> TestResult {
        let asset = ModelAsset::default_asset()?;
        let t = elements_table(&asset);
        assert_eq!(t.lines().filter(|l| l.starts_with("| ")).count(), 1 + 38);
        let s = system_table();
        assert!(s.contains("| 41 | `gh_x` |"), "{s}");
        assert!(
            s.contains("| 0 | elbow flexion torque | Σ f_i e_i = τ_elbow |"),
            "{s}"
        );
        Ok(())
    }

    #[test]
    fn splice_replaces_the_blocks_and_keeps_the_rest() -> TestResult {
        let asset = ModelAsset::default_asset()?;
        let doc = format!(
            "# A\ntext\n{}\nold\n{}\nmiddle\n{}\n{}\nend\n",
            begin_marker("elements"),
            end_marker("elements"),
            begin_marker("system"),
            end_marker("system")
        );
        let new = splice(&doc, &asset)?;
        assert!(new.starts_with("# A\ntext\n"));
        assert!(new.ends_with("\nend\n"));
        assert!(!new.contains("\nold\n"));
        assert_eq!(splice(&new, &asset)?, new, "splicing twice changes nothing");
        match splice("no blocks", &asset) {
            Err(err) => assert!(
                err.to_string().contains("BEGIN GENERATED elements"),
                "{err}"
            ),
            Ok(text) => panic!("spliced a document without blocks: {text}"),
        }
        Ok(())
    }
}
