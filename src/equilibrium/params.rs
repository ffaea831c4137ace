//! The parameters of the muscle model that a user changes (docs/model.md §5.3–§5.5): stability
//! multiplier, strength scale, per-element bound scales and disabled elements, the objective.
//!
//! In: a subject's strength or edited values. Out: validated [`SystemParameters`] and a muscle
//! element's force bound F_max,i = σ·PCSA_i·k_S·s_i ([`SystemParameters::max_force_n`]), the
//! one formula that the assembly and the pipeline's reports both use.

use crate::model::asset::{N_ELEMENTS, SPECIFIC_TENSION_N_PER_CM2};

/// Reference shoulder strength for the strength scale k_S = τS / τ_ref [N·m]: the mean male of
/// dissertation Table 2.1 (Decision: the reference body's muscles are taken as his).
pub const REFERENCE_STRENGTH_NM: f64 = 52.3;

/// Which objective to minimise (docs/model.md §5.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ObjectiveKind {
    /// Σ (f_i / PCSA_i)³ (the dissertation's).
    #[default]
    Cubic,
    /// Σ (f_i / PCSA_i)².
    SquaredStress,
    /// Σ f_i².
    SquaredForce,
}

/// The parameters of the muscle model that a user changes (docs/model.md §5.3–§5.5): each a
/// parameter of the pipeline, not a code change.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SystemParameters {
    /// Stability multiplier ϑ ∈ (0, 1].
    pub stability_multiplier: f64,
    /// Strength scale k_S.
    pub strength_scale: f64,
    /// Per-element bound scale (1 = σ·PCSA·k_S), by Appendix F number − 1 (length 38).
    pub bound_scale: Vec<f64>,
    /// Disabled elements (their force is fixed at 0), by Appendix F number − 1 (length 38).
    pub disabled: Vec<bool>,
    /// The objective.
    pub objective: ObjectiveKind,
}

impl SystemParameters {
    /// Defaults for a subject of strength τS [N·m]: ϑ = 1, k_S = τS / 52.3, no edits, cubic.
    pub fn for_strength(strength_nm: f64) -> Self {
        Self {
            stability_multiplier: 1.0,
            strength_scale: strength_nm / REFERENCE_STRENGTH_NM,
            bound_scale: vec![1.0; N_ELEMENTS],
            disabled: vec![false; N_ELEMENTS],
            objective: ObjectiveKind::Cubic,
        }
    }

    /// The force bound of muscle element `element` (Appendix F number − 1, `< N_ELEMENTS`)
    /// with PCSA `pcsa_cm2` \[cm²\]: F_max = σ·PCSA·k_S·s \[N\] (docs/model.md §5.3), whether or not
    /// the element is disabled (a disabled element's upper bound is 0 in the system).
    pub fn max_force_n(&self, element: usize, pcsa_cm2: f64) -> f64 {
        SPECIFIC_TENSION_N_PER_CM2 * pcsa_cm2 * self.strength_scale * self.bound_scale[element]
    }

    /// Refuse values the model cannot use.
    pub fn validate(&self) -> Result<(), ParameterError> {
        let t = self.stability_multiplier;
        if !(t.is_finite() && t > 0.0 && t <= 1.0) {
            return Err(ParameterError {
                field: "stability_multiplier".into(),
                value: t,
                message: "θ must be in (0, 1] (the study used 0.40 … 1.00)",
            });
        }
        if self.bound_scale.len() != N_ELEMENTS || self.disabled.len() != N_ELEMENTS {
            return Err(ParameterError {
                field: "bound_scale/disabled".into(),
                value: self.bound_scale.len() as f64,
                message: "need one entry per muscle element (38)",
            });
        }
        if !(self.strength_scale.is_finite() && self.strength_scale > 0.0) {
            return Err(ParameterError {
                field: "strength_scale".into(),
                value: self.strength_scale,
                message: "must be a positive number",
            });
        }
        for (i, s) in self.bound_scale.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(ParameterError {
                    field: format!("bound_scale[{}] (element {})", i, i + 1),
                    value: *s,
                    message: "must be a positive number",
                });
            }
        }
        Ok(())
    }
}

/// A parameter outside its range.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("parameter `{field}` = {value}: {message}")]
pub struct ParameterError {
    /// Field.
    pub field: String,
    /// Value.
    pub value: f64,
    /// What to do.
    pub message: &'static str,
}
