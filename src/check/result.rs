//! The outcome of one check case, and its line in the report.
//!
//! In: what the caller found (the mismatching values, the images that differ, or why the case
//! could not be checked). Out: [`CaseResult::line`], one line per case, and the details that
//! the JUnit report and the console print below a failure.

/// How a case came out.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseOutcome {
    /// Every value and image within its tolerance.
    Pass {
        /// Values compared.
        values: usize,
        /// Images compared.
        images: usize,
    },
    /// Some value or image outside its tolerance: one line each.
    Fail {
        /// What differs (`torque.dynamic.max_nm: 9.9 (expected 9.8 ± 0.001 …)`).
        failures: Vec<String>,
        /// Values compared.
        values: usize,
        /// Images compared.
        images: usize,
    },
    /// The expectations were written (`--update`).
    Updated {
        /// Values written.
        values: usize,
        /// Images written.
        images: usize,
    },
    /// The case could not be checked (its scenario or expectation file is unreadable, the
    /// trial cannot be evaluated, no GPU adapter): the message says what to do.
    Error(String),
}

/// One case's outcome, with its name and how long it took.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// The case's name ([`super::Case::name`]).
    pub name: String,
    /// The outcome.
    pub outcome: CaseOutcome,
    /// Wall-clock time \[s\] it took (reported, never compared).
    pub seconds: f64,
    /// Notes that do not change the outcome (e.g. the images' adapter differs from the one that
    /// drew the expected images), one per line.
    pub notes: Vec<String>,
}

impl CaseResult {
    /// Whether the case passed (or was updated).
    pub fn passed(&self) -> bool {
        matches!(
            self.outcome,
            CaseOutcome::Pass { .. } | CaseOutcome::Updated { .. }
        )
    }

    /// Whether it failed a comparison.
    pub fn failed(&self) -> bool {
        matches!(self.outcome, CaseOutcome::Fail { .. })
    }

    /// Whether it could not be checked.
    pub fn errored(&self) -> bool {
        matches!(self.outcome, CaseOutcome::Error(_))
    }

    /// The case's line in the report: `PASS  reach (41 values, 1 image, 0.84 s)`, `FAIL  …
    /// (3 of 41 values and 1 image differ, …)`, `ERROR …: message`, `UPDATED …`.
    pub fn line(&self) -> String {
        let n = |k: usize, what: &str| format!("{k} {what}{}", if k == 1 { "" } else { "s" });
        match &self.outcome {
            CaseOutcome::Pass { values, images } => format!(
                "PASS    {} ({}, {}, {:.2} s)",
                self.name,
                n(*values, "value"),
                n(*images, "image"),
                self.seconds
            ),
            CaseOutcome::Fail {
                failures,
                values,
                images,
            } => format!(
                "FAIL    {} ({} of {} and {} differ, {:.2} s)",
                self.name,
                failures.len(),
                n(*values, "value"),
                n(*images, "image"),
                self.seconds
            ),
            CaseOutcome::Updated { values, images } => format!(
                "UPDATED {} ({}, {} written)",
                self.name,
                n(*values, "value"),
                n(*images, "image")
            ),
            CaseOutcome::Error(m) => format!("ERROR   {}: {m}", self.name),
        }
    }

    /// The lines below the case's line: each failure, then the notes.
    pub fn details(&self) -> Vec<String> {
        let mut out = match &self.outcome {
            CaseOutcome::Fail { failures, .. } => failures.clone(),
            _ => Vec::new(),
        };
        out.extend(self.notes.iter().cloned());
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_per_case_says_pass_fail_or_error() {
        let r = |outcome| CaseResult {
            name: "reach".into(),
            outcome,
            seconds: 0.5,
            notes: vec![],
        };
        assert_eq!(
            r(CaseOutcome::Pass {
                values: 41,
                images: 1
            })
            .line(),
            "PASS    reach (41 values, 1 image, 0.50 s)"
        );
        let f = r(CaseOutcome::Fail {
            failures: vec!["frames.unsolved: 2 (expected 0 ± 0)".into()],
            values: 41,
            images: 0,
        });
        assert!(f.failed() && !f.passed());
        assert_eq!(
            f.line(),
            "FAIL    reach (1 of 41 values and 0 images differ, 0.50 s)"
        );
        assert_eq!(f.details(), ["frames.unsolved: 2 (expected 0 ± 0)"]);
        let e = r(CaseOutcome::Error("reach.toml: no such file".into()));
        assert!(e.errored());
        assert_eq!(e.line(), "ERROR   reach: reach.toml: no such file");
    }
}
