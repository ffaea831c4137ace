//! Percent capable (docs/model.md §8.2, Decision D65): the share of a sampled population of
//! each sex that can hold one posture with its load and hand force.
//!
//! In: a model asset, a [`Posture`], the [`Trial`] whose load, hand force, muscle parameters
//! (ϑ, bound scales, disabled elements, objective) and rhythm form apply, a
//! [`PopulationSpec`] and solve options. Out: [`PercentCapable`], per sex the number of
//! subjects sampled ([`crate::model::population`]) and how many of them can hold it.
//!
//! A subject *can hold* the posture when its static hold, scaled to the subject (stature, the
//! segment masses of its body mass) with F_max from its τS (k_S = τS/52.3 N·m, §5.3), has a
//! solution: every muscle force within its capacity and the GH force inside the stability
//! cone of ϑ (§5.4) while the joint is in equilibrium. A load in % of strength is that share
//! of each subject's own strength; a load in kg is the same mass for everyone.

use crate::model::asset::ModelAsset;
use crate::model::geometry::{Model, Posture};
use crate::model::population;
use crate::model::subject::{Sex, StrengthRule};
use crate::solve::{FastSolver, SolveOptions};

use super::hold::{HoldStages, Start};
use super::{Pipeline, PipelineError, Trial};

/// Which population percent capable counts (per sex).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct PopulationSpec {
    /// Subjects per sex.
    pub n: usize,
    /// Seed of [`population::sample_with`].
    pub seed: u64,
    /// τS of each subject.
    pub strength: StrengthRule,
}

impl Default for PopulationSpec {
    /// 200 subjects per sex, seed 1, τS the sex default (D13).
    fn default() -> Self {
        Self {
            n: 200,
            seed: 1,
            strength: StrengthRule::SexDefault,
        }
    }
}

/// The share of one sex that can hold the posture (serialised with its `percent`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapableShare {
    /// Subjects sampled.
    pub subjects: usize,
    /// Subjects who can hold it.
    pub capable: usize,
    /// Subjects left out because the body-segment regressions refuse their stature and mass
    /// (docs/model.md §3.1, D15: out of the regression's range); not in `subjects`.
    pub excluded: usize,
}

impl serde::Serialize for CapableShare {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("CapableShare", 4)?;
        st.serialize_field("subjects", &self.subjects)?;
        st.serialize_field("capable", &self.capable)?;
        st.serialize_field("excluded", &self.excluded)?;
        st.serialize_field("percent", &self.percent())?;
        st.end()
    }
}

impl CapableShare {
    /// Percent capable [%] of the subjects counted (None when none is).
    pub fn percent(&self) -> Option<f64> {
        (self.subjects > 0).then(|| 100.0 * self.capable as f64 / self.subjects as f64)
    }
}

/// Percent capable of both sexes (module docs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PercentCapable {
    /// Women.
    pub female: CapableShare,
    /// Men.
    pub male: CapableShare,
    /// The population counted.
    pub population: PopulationSpec,
}

impl PercentCapable {
    /// The share of `sex`.
    pub fn of(&self, sex: Sex) -> CapableShare {
        match sex {
            Sex::Female => self.female,
            Sex::Male => self.male,
        }
    }

    /// The lower of the two sexes' percentages [%] (a sex with no subject counted is left
    /// out; None when neither has one): the share a design for both must go by.
    pub fn lower_percent(&self) -> Option<f64> {
        match (self.female.percent(), self.male.percent()) {
            (Some(f), Some(m)) => Some(f.min(m)),
            (f, m) => f.or(m),
        }
    }
}

/// The sampled subjects' models, kept between postures (the app's posture mode, an envelope):
/// one scaled model per subject of each sex.
#[derive(Debug)]
pub struct CapablePopulation {
    spec: PopulationSpec,
    alpha_c: crate::model::rhythm::AlphaCForm,
    subjects: Vec<(crate::model::subject::Subject, Model)>,
}

impl CapablePopulation {
    /// The population of `spec`, women first, each subject's model scaled from `asset` with
    /// `template`'s rhythm form.
    pub fn new(asset: &ModelAsset, template: &Trial, spec: PopulationSpec) -> Self {
        let subjects = [Sex::Female, Sex::Male]
            .into_iter()
            .flat_map(|sex| population::sample_with(sex, spec.n, spec.seed, spec.strength))
            .map(|subject| {
                let t = Trial {
                    subject: subject.clone(),
                    ..template.clone()
                };
                let model = Pipeline::model_for(asset.clone(), &t);
                (subject, model)
            })
            .collect();
        Self {
            spec,
            alpha_c: template.alpha_c,
            subjects,
        }
    }

    /// Whether this population is the one `spec` and `template`'s rhythm form give.
    pub fn fits(&self, template: &Trial, spec: &PopulationSpec) -> bool {
        self.spec == *spec && self.alpha_c == template.alpha_c
    }

    /// Percent capable of `posture` for `template`'s load, hand force and parameters.
    pub fn percent_capable(
        &self,
        posture: &Posture,
        template: &Trial,
        options: &SolveOptions,
    ) -> Result<PercentCapable, PipelineError> {
        let job = |solver: &mut FastSolver,
                   (subject, model): &(crate::model::subject::Subject, Model)|
         -> Result<(Sex, Option<bool>), PipelineError> {
            let mut params = template.params.clone();
            params.strength_scale =
                crate::equilibrium::SystemParameters::for_strength(subject.strength_nm)
                    .strength_scale;
            let trial = Trial {
                subject: subject.clone(),
                params,
                dynamic: false,
                ..template.clone()
            };
            let mut stages = HoldStages::new(model, posture)?;
            let mut problem = crate::equilibrium::empty_problem();
            // Subjects in turn warm-start from each other (one solver per work split): the
            // answer is the same optimum, and whether it exists does not depend on the start.
            match stages.solve(
                model,
                &trial,
                options,
                solver,
                &mut problem,
                Start::Previous,
            ) {
                Ok(r) => Ok((subject.sex, Some(r.frame.status.is_solved()))),
                // Outside the body-segment regressions' range (D15): not counted.
                Err(PipelineError::Dynamics(crate::dynamics::DynamicsError::Bsp(_))) => {
                    Ok((subject.sex, None))
                }
                Err(e) => Err(e),
            }
        };
        #[cfg(not(target_arch = "wasm32"))]
        let results: Vec<Result<(Sex, Option<bool>), PipelineError>> = {
            use rayon::prelude::*;
            self.subjects
                .par_iter()
                .map_init(FastSolver::new, job)
                .collect()
        };
        #[cfg(target_arch = "wasm32")]
        let results: Vec<Result<(Sex, Option<bool>), PipelineError>> = {
            let mut solver = FastSolver::new();
            self.subjects.iter().map(|s| job(&mut solver, s)).collect()
        };
        let mut female = CapableShare {
            subjects: 0,
            capable: 0,
            excluded: 0,
        };
        let mut male = female;
        for r in results {
            let (sex, ok) = r?;
            let share = match sex {
                Sex::Female => &mut female,
                Sex::Male => &mut male,
            };
            match ok {
                Some(ok) => {
                    share.subjects += 1;
                    share.capable += usize::from(ok);
                }
                None => share.excluded += 1,
            }
        }
        Ok(PercentCapable {
            female,
            male,
            population: self.spec,
        })
    }
}

/// Percent capable of `posture` for `template`'s setting (module docs), with a population made
/// for this call (keep a [`CapablePopulation`] to ask about many postures).
pub fn percent_capable(
    asset: &ModelAsset,
    posture: &Posture,
    template: &Trial,
    spec: &PopulationSpec,
    options: &SolveOptions,
) -> Result<PercentCapable, PipelineError> {
    CapablePopulation::new(asset, template, *spec).percent_capable(posture, template, options)
}
