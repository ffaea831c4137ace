//! The check's JUnit XML report (`shoulderlab check DIR --junit FILE`), the format CI systems
//! (GitLab, Jenkins, GitHub's test reporters) read: one `testsuite` named after the folder, one
//! `testcase` per case, a `failure` for a case outside its tolerances (each difference on a
//! line of its text), an `error` for a case that could not be checked.
//!
//! In: the folder's name and the [`CaseResult`]s. Out: the XML text.

use std::fmt::Write as _;

use super::result::{CaseOutcome, CaseResult};

/// `text` with XML's five special characters escaped, and characters XML 1.0 cannot hold
/// (control characters other than tab and newline) dropped.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 => {}
            c => out.push(c),
        }
    }
    out
}

/// The JUnit XML report of the cases of `suite` (module docs).
pub fn junit_xml(suite: &str, results: &[CaseResult]) -> String {
    let failures = results.iter().filter(|r| r.failed()).count();
    let errors = results.iter().filter(|r| r.errored()).count();
    let time: f64 = results.iter().map(|r| r.seconds).sum();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<testsuites name=\"shoulderlab check\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{time:.3}\">",
        results.len()
    );
    let _ = writeln!(
        x,
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"0\" time=\"{time:.3}\">",
        escape(suite),
        results.len()
    );
    for r in results {
        let _ = write!(
            x,
            "    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3}\"",
            escape(suite),
            escape(&r.name),
            r.seconds
        );
        let details = r.details();
        match &r.outcome {
            CaseOutcome::Pass { .. } | CaseOutcome::Updated { .. } if details.is_empty() => {
                x.push_str("/>\n");
            }
            CaseOutcome::Pass { .. } | CaseOutcome::Updated { .. } => {
                let _ = writeln!(
                    x,
                    ">\n      <system-out>{}</system-out>\n    </testcase>",
                    escape(&details.join("\n"))
                );
            }
            CaseOutcome::Fail { failures, .. } => {
                let _ = writeln!(
                    x,
                    ">\n      <failure message=\"{}\" type=\"tolerance\">{}</failure>\n    </testcase>",
                    escape(&r.line()),
                    escape(&failures.join("\n"))
                );
            }
            CaseOutcome::Error(m) => {
                let _ = writeln!(
                    x,
                    ">\n      <error message=\"{}\" type=\"error\">{}</error>\n    </testcase>",
                    escape(m),
                    escape(m)
                );
            }
        }
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_report_counts_failures_and_errors_and_escapes_the_text() {
        let results = vec![
            CaseResult {
                name: "reach".into(),
                outcome: CaseOutcome::Pass {
                    values: 3,
                    images: 0,
                },
                seconds: 1.0,
                notes: vec![],
            },
            CaseResult {
                name: "posture/a&b".into(),
                outcome: CaseOutcome::Fail {
                    failures: vec!["x: 2 (expected 1 ± 0) <big>".into()],
                    values: 3,
                    images: 0,
                },
                seconds: 0.5,
                notes: vec![],
            },
            CaseResult {
                name: "broken".into(),
                outcome: CaseOutcome::Error("broken.toml: \"?\"\u{1}".into()),
                seconds: 0.0,
                notes: vec![],
            },
        ];
        let x = junit_xml("examples/regression", &results);
        assert!(
            x.contains(
                "<testsuite name=\"examples/regression\" tests=\"3\" failures=\"1\" errors=\"1\""
            ),
            "{x}"
        );
        assert!(x.contains("name=\"posture/a&amp;b\""), "{x}");
        assert!(
            x.contains("x: 2 (expected 1 ± 0) &lt;big&gt;</failure>"),
            "{x}"
        );
        assert!(
            x.contains("<error message=\"broken.toml: &quot;?&quot;\""),
            "{x}"
        );
        assert!(x.contains(
            "<testcase classname=\"examples/regression\" name=\"reach\" time=\"1.000\"/>"
        ));
        assert_eq!(x.matches("<testcase").count(), 3);
        assert!(!x.contains('\u{1}'));
    }
}
