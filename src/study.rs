//! Batch studies (docs/model.md §8): every condition of a grid through the pipeline, one row of the
//! study table per trial ([`crate::export::study`] has its columns), whole or one shard of it,
//! and the shards' tables joined back into the whole one.
//!
//! In: subjects, stability multipliers, a solver, optionally a [`Shard`]. Out: the rows, in a
//! fixed order, the same for any number of threads.
//!
//! # Conditions and shards
//! A study's conditions are numbered 0, 1, 2, … in the table's order: by subject (in the order
//! given), target (the order of [`dissertation_targets`]), load
//! ([`DISSERTATION_LOADS_PCT`]), ϑ (in the order given); condition `i` is row `i` of the
//! table. Shard `K/N` (0 ≤ K < N) is the conditions `K, K + N, K + 2N, …`: every shard holds
//! conditions of every subject and target, so N shards take about the same time. A shard's
//! table ([`part_table`]) starts with one line that names the study ([`StudySpec::id`]), the
//! shard and the number of conditions; [`merge_parts`] checks those lines (one study, every
//! shard once, each with its rows) and interleaves the rows into the table the unsharded study
//! writes, byte for byte.

use std::fmt;

use crate::dynamics::HandForce;
use crate::export::study::{
    parse_part_preamble, part_preamble, study_header, study_row, Condition, PartPreamble,
};
use crate::model::population;
use crate::model::subject::{Sex, StrengthRule, Subject};
use crate::motion::reach::{dissertation_targets, Target, DISSERTATION_LOADS_PCT};
use crate::pipeline::{Load, Pipeline, PipelineError, Trial};
use crate::solve::SolverKind;

/// One of N equal parts of a study's conditions: the conditions `index, index + count, …`
/// (module docs). Written `K/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, from 0.
    pub index: usize,
    /// N, at least 1.
    pub count: usize,
}

impl Shard {
    /// The whole study (`0/1`).
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index/count`, refused unless `index < count`.
    pub fn new(index: usize, count: usize) -> Result<Self, ShardError> {
        if count == 0 {
            return Err(ShardError::NoShards { index });
        }
        if index >= count {
            return Err(ShardError::IndexTooLarge { index, count });
        }
        Ok(Shard { index, count })
    }

    /// Whether condition `i` is in this shard.
    pub fn holds(&self, i: usize) -> bool {
        i % self.count == self.index
    }

    /// How many of `total` conditions are in this shard.
    pub fn len_of(&self, total: usize) -> usize {
        (total + self.count - 1 - self.index) / self.count
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = ShardError;
    fn from_str(s: &str) -> Result<Self, ShardError> {
        let bad = || ShardError::Syntax {
            text: s.to_string(),
        };
        let (k, n) = s.trim().split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }
}

/// A shard that cannot be.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not `K/N`.
    #[error("shard {text}: write K/N, e.g. 0/4 for the first of 4 shards (K from 0 to N−1)")]
    Syntax {
        /// What was given.
        text: String,
    },
    /// N = 0.
    #[error("shard {index}/0: a study is cut into at least 1 shard (N ≥ 1)")]
    NoShards {
        /// K.
        index: usize,
    },
    /// K ≥ N.
    #[error("shard {index}/{count}: K runs from 0 to {} for {count} shards", count - 1)]
    IndexTooLarge {
        /// K.
        index: usize,
        /// N.
        count: usize,
    },
}

/// What defines a study's conditions and results, as its shards' tables name it: the
/// identity [`merge_parts`] compares.
#[derive(Clone, Debug, PartialEq)]
pub struct StudySpec {
    /// The grid (`dissertation`).
    pub grid: String,
    /// How the subjects were chosen: preset names, or the population sample.
    pub subjects: String,
    /// Stability multipliers ϑ.
    pub thetas: Vec<f64>,
    /// External hand force \[N\] on every trial.
    pub hand_force: HandForce,
    /// Solver.
    pub solver: SolverKind,
}

impl StudySpec {
    /// The study's identity, one line of `key=value` pairs separated by `; `: e.g.
    /// `grid=dissertation; subjects=male-mean,female-mean; theta=1,0.7; hand_force=0,0,0;
    /// solver=fast` (numbers in their shortest round-trip form, so equal identities are equal
    /// studies).
    pub fn id(&self) -> String {
        let thetas: Vec<String> = self.thetas.iter().map(|t| t.to_string()).collect();
        format!(
            "grid={}; subjects={}; theta={}; hand_force={}; solver={}",
            self.grid,
            self.subjects,
            thetas.join(","),
            self.hand_force,
            self.solver.name()
        )
    }
}

/// Which sexes a sampled population holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PopulationSex {
    /// Men and women: the first ⌈N/2⌉ subjects men, the rest women.
    Both,
    /// Men only.
    Male,
    /// Women only.
    Female,
}

impl PopulationSex {
    /// Parse `both`, `male` or `female`.
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "both" => Some(Self::Both),
            "male" => Some(Self::Male),
            "female" => Some(Self::Female),
            _ => None,
        }
    }

    /// The name a user types.
    pub fn name(self) -> &'static str {
        match self {
            Self::Both => "both",
            Self::Male => "male",
            Self::Female => "female",
        }
    }
}

/// `n` subjects sampled with `seed` from the NHANES 2021–2023 distributions of stature and
/// mass, drawn jointly, τS by the model's rule (D13's sex default): [`population::sample`]
/// (docs/model.md §2.1.1, D63), in a fixed order — for [`PopulationSex::Both`] the first
/// ⌈n/2⌉ men (`male-pop-0`, …), then ⌊n/2⌋ women (`female-pop-0`, …). The same on every
/// platform and in every shard (each shard samples the whole population, then runs its
/// conditions).
pub fn population_subjects(n: usize, seed: u64, sex: PopulationSex) -> Vec<Subject> {
    let rule = StrengthRule::SexDefault;
    match sex {
        PopulationSex::Male => population::sample_with(Sex::Male, n, seed, rule),
        PopulationSex::Female => population::sample_with(Sex::Female, n, seed, rule),
        PopulationSex::Both => {
            let men = n.div_ceil(2);
            let mut s = population::sample_with(Sex::Male, men, seed, rule);
            s.extend(population::sample_with(Sex::Female, n - men, seed, rule));
            s
        }
    }
}

/// A sampled subject the body-segment regressions refuse (docs/model.md §3.1, D15), left out of
/// a population's study: percent capable counts such subjects out the same way
/// ([`crate::pipeline::capable::CapableShare::excluded`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LeftOut {
    /// The subject as sampled.
    pub subject: Subject,
    /// The regressions' refusal, in words.
    pub reason: String,
}

/// Why the body-segment regressions of a default trial refuse `subject` (D15), if they do.
/// Cheap (no motion, no solve): every subject of a study is checked before anything is solved.
pub fn bsp_refusal(subject: &Subject) -> Option<crate::dynamics::BspError> {
    use crate::dynamics::{BodySegmentParameters, DynamicsOptions, SegmentLengths};
    // The regressions need only sex, stature and mass. The segment lengths are checked for
    // being positive and used only by de Leva's radii of gyration, which cannot refuse a
    // subject: fixed fractions of stature of about the arm's proportions serve here.
    let lengths = SegmentLengths {
        upper_arm_m: 0.186 * subject.stature_m,
        forearm_m: 0.146 * subject.stature_m,
        hand_m: 0.108 * subject.stature_m,
    };
    BodySegmentParameters::new(subject, DynamicsOptions::default().bsp, &lengths).err()
}

/// [`population_subjects`] split into the subjects a study can run and those the body-segment
/// regressions refuse ([`LeftOut`]), each in the sample's order. The split is the same in every
/// shard, so the conditions' order is too.
pub fn population_for_study(
    n: usize,
    seed: u64,
    sex: PopulationSex,
) -> (Vec<Subject>, Vec<LeftOut>) {
    let mut kept = Vec::with_capacity(n);
    let mut left_out = Vec::new();
    for subject in population_subjects(n, seed, sex) {
        match bsp_refusal(&subject) {
            None => kept.push(subject),
            Some(e) => left_out.push(LeftOut {
                subject,
                reason: e.to_string(),
            }),
        }
    }
    (kept, left_out)
}

/// One sentence on the subjects a population's study left out (empty when none was): how
/// many, why, and the first few by name and measures.
pub fn left_out_note(sampled: usize, left_out: &[LeftOut]) -> String {
    if left_out.is_empty() {
        return String::new();
    }
    let named: Vec<String> = left_out
        .iter()
        .take(5)
        .map(|l| {
            format!(
                "{} ({:.3} m, {:.1} kg)",
                l.subject.name, l.subject.stature_m, l.subject.mass_kg
            )
        })
        .collect();
    let more = if left_out.len() > named.len() {
        ", …"
    } else {
        ""
    };
    format!(
        "{} of {sampled} sampled subjects left out: the body-segment regressions refuse their \
         stature and mass (docs/model.md D15; percent capable counts them out too): {}{more}",
        left_out.len(),
        named.join(", ")
    )
}

/// The `subjects` of a [`StudySpec`] for a sampled population.
pub fn population_label(n: usize, seed: u64, sex: PopulationSex) -> String {
    format!(
        "population {n} (NHANES 2021-2023, sex {}, seed {seed}, strength sex-default)",
        sex.name()
    )
}

/// The number of conditions of the dissertation study for these subjects and ϑ values.
pub fn dissertation_condition_count(subjects: usize, thetas: usize) -> usize {
    subjects * dissertation_targets().len() * DISSERTATION_LOADS_PCT.len() * thetas
}

/// The dissertation's study (docs/model.md §2.2: 26 targets × 3 loads = 78 reaches) for each subject
/// and stability multiplier, with `hand_force` \[N\] (docs/model.md §3.4; [`HandForce::ZERO`]
/// for the dissertation's own) on every trial: one [`study_row`] per trial, ordered by subject,
/// target, load, ϑ.
pub fn dissertation_study(
    subjects: &[Subject],
    thetas: &[f64],
    hand_force: HandForce,
    solver: SolverKind,
    on_trial: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<String>>, PipelineError> {
    dissertation_study_shard(subjects, thetas, hand_force, solver, Shard::WHOLE, on_trial)
}

/// The rows of one [`Shard`] of [`dissertation_study`]: the conditions `shard.index,
/// shard.index + shard.count, …` in the study's order (module docs).
///
/// One pipeline per (subject, target) with a condition in the shard re-uses its motion,
/// geometry and systems for its loads and ϑ values (an evaluation does not depend on the ones
/// before it: the warm start runs within a trial's frames). On native targets the (subject,
/// target) jobs run in parallel (rayon; each job's frames then run serially), which also
/// spreads the motion synthesis over the cores; the rows do not depend on the number of
/// threads. `on_trial` is called after each trial (progress).
pub fn dissertation_study_shard(
    subjects: &[Subject],
    thetas: &[f64],
    hand_force: HandForce,
    solver: SolverKind,
    shard: Shard,
    on_trial: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<String>>, PipelineError> {
    let targets = dissertation_targets();
    // A subject the body-segment regressions refuse would fail only when its first trial is
    // solved, after the others' work: refused before anything is solved.
    for s in subjects {
        if let Some(e) = bsp_refusal(s) {
            return Err(PipelineError::Dynamics(
                crate::dynamics::DynamicsError::Bsp(e),
            ));
        }
    }
    // (subject, target, the conditions of this job in the shard: (load %, ϑ)).
    type Job<'a> = (&'a Subject, Target, Vec<(f64, f64)>);
    let mut jobs: Vec<Job<'_>> = Vec::new();
    let mut i = 0usize;
    for s in subjects {
        for t in &targets {
            let mut conds = Vec::new();
            for &pct in &DISSERTATION_LOADS_PCT {
                for &theta in thetas {
                    if shard.holds(i) {
                        conds.push((pct, theta));
                    }
                    i += 1;
                }
            }
            if !conds.is_empty() {
                jobs.push((s, *t, conds));
            }
        }
    }
    let job = |(subject, target, conds): &Job<'_>| -> Result<Vec<Vec<String>>, PipelineError> {
        let first = Trial {
            hand_force,
            ..Trial::reach((*subject).clone(), *target, Load::PercentOfStrength(0.0))
        };
        let mut pipe = Pipeline::new(first)?;
        pipe.solve_options.solver = solver;
        pipe.parallel = false;
        let mut rows = Vec::with_capacity(conds.len());
        for &(pct, theta) in conds {
            pipe.set_load(Load::PercentOfStrength(pct));
            let mut params = pipe.trial().params.clone();
            params.stability_multiplier = theta;
            pipe.set_params(params)?;
            let eval = pipe.evaluate()?;
            let cond = Condition {
                subject: (*subject).clone(),
                target: *target,
                load_pct: pct,
                theta,
                hand_force,
            };
            rows.push(study_row(&cond, &eval));
            on_trial();
        }
        Ok(rows)
    };
    #[cfg(not(target_arch = "wasm32"))]
    let results: Vec<Result<Vec<Vec<String>>, PipelineError>> = {
        use rayon::prelude::*;
        jobs.par_iter().map(job).collect()
    };
    #[cfg(target_arch = "wasm32")]
    let results: Vec<Result<Vec<Vec<String>>, PipelineError>> = jobs.iter().map(job).collect();
    let mut rows = Vec::with_capacity(shard.len_of(i));
    for r in results {
        rows.extend(r?);
    }
    Ok(rows)
}

/// The study table of `rows` ([`study_header`], then a row a line), as the unsharded study
/// writes it.
pub fn table(rows: &[Vec<String>]) -> String {
    let mut out = study_header().join(",");
    out.push('\n');
    for r in rows {
        out.push_str(&r.join(","));
        out.push('\n');
    }
    out
}

/// The table of one shard: its preamble line (the study's identity, the shard, the number of
/// conditions of the whole study), then [`table`] of its rows.
pub fn part_table(
    spec: &StudySpec,
    shard: Shard,
    conditions: usize,
    rows: &[Vec<String>],
) -> String {
    let mut out = part_preamble(&PartPreamble {
        study: spec.id(),
        shard_index: shard.index,
        shard_count: shard.count,
        conditions,
    });
    out.push_str(&table(rows));
    out
}

/// Why shards' tables do not join into one study's table. Each names the part.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// No parts given.
    #[error("no parts to merge: give the tables of every shard (study --shard K/N --out …)")]
    NoParts,
    /// A part without the preamble line.
    #[error("{part}: not a shard's table (its first line is not `# shoulderlab study part: …`; write shards with study --shard K/N)")]
    NotAPart {
        /// The part's name.
        part: String,
    },
    /// Parts of different studies.
    #[error("{part} is a part of another study than {first}:\n  {part}: {other}\n  {first}: {study}\n(merge the shards of one study only)")]
    OtherStudy {
        /// The part.
        part: String,
        /// The first part.
        first: String,
        /// The part's study.
        other: String,
        /// The first part's study.
        study: String,
    },
    /// Parts cut into different numbers of shards, or of different sizes.
    #[error("{part} is shard {shard} of {conditions} conditions, {first} is one of {count} shards of {first_conditions}: merge the shards of one run")]
    OtherSplit {
        /// The part.
        part: String,
        /// Its shard, K/N.
        shard: String,
        /// Its number of conditions.
        conditions: usize,
        /// The first part.
        first: String,
        /// The first part's N.
        count: usize,
        /// The first part's number of conditions.
        first_conditions: usize,
    },
    /// One shard twice.
    #[error("{part} and {other} are both shard {shard}: give every shard once")]
    Overlap {
        /// The part.
        part: String,
        /// The other part.
        other: String,
        /// The shard, K/N.
        shard: String,
    },
    /// Shards missing.
    #[error("shards {missing} of {count} are missing: run them (study … --shard K/{count}) and merge every part")]
    Missing {
        /// The missing K values.
        missing: String,
        /// N.
        count: usize,
    },
    /// A part whose column header is not the study table's.
    #[error("{part}: its column header is not this version's study table (line 2); write the shards and merge with one shoulderlab version")]
    Header {
        /// The part.
        part: String,
    },
    /// A part with too many or too few rows (cut short).
    #[error("{part}: shard {shard} of {conditions} conditions has {expected} rows, the file {found} (cut short? run the shard again)")]
    Rows {
        /// The part.
        part: String,
        /// Its shard, K/N.
        shard: String,
        /// The study's conditions.
        conditions: usize,
        /// Rows it should have.
        expected: usize,
        /// Rows it has.
        found: usize,
    },
}

/// Join the tables of every shard of one study (`(name, text)` each, in any order) into the
/// table of the whole study ([`table`] of all its rows), byte for byte what the unsharded study
/// writes (module docs). Refuses parts of different studies or splits, a shard twice, a
/// missing shard, a foreign header or a part with the wrong number of rows.
pub fn merge_parts(parts: &[(String, String)]) -> Result<String, MergeError> {
    struct Part<'a> {
        name: &'a str,
        pre: PartPreamble,
        rows: Vec<&'a str>,
    }
    if parts.is_empty() {
        return Err(MergeError::NoParts);
    }
    let header = study_header().join(",");
    let mut read: Vec<Part<'_>> = Vec::with_capacity(parts.len());
    for (name, text) in parts {
        let mut lines = text.lines();
        let pre = lines
            .next()
            .and_then(parse_part_preamble)
            .ok_or_else(|| MergeError::NotAPart { part: name.clone() })?;
        if lines.next() != Some(header.as_str()) {
            return Err(MergeError::Header { part: name.clone() });
        }
        let rows: Vec<&str> = lines.filter(|l| !l.is_empty()).collect();
        read.push(Part { name, pre, rows });
    }
    let first = &read[0];
    let count = first.pre.shard_count;
    let conditions = first.pre.conditions;
    let mut by_index: Vec<Option<usize>> = vec![None; count];
    for (p_i, p) in read.iter().enumerate() {
        let shard = format!("{}/{}", p.pre.shard_index, p.pre.shard_count);
        if p.pre.study != first.pre.study {
            return Err(MergeError::OtherStudy {
                part: p.name.to_string(),
                first: first.name.to_string(),
                other: p.pre.study.clone(),
                study: first.pre.study.clone(),
            });
        }
        if p.pre.shard_count != count
            || p.pre.conditions != conditions
            || p.pre.shard_index >= count
        {
            return Err(MergeError::OtherSplit {
                part: p.name.to_string(),
                shard,
                conditions: p.pre.conditions,
                first: first.name.to_string(),
                count,
                first_conditions: conditions,
            });
        }
        if let Some(o) = by_index[p.pre.shard_index] {
            return Err(MergeError::Overlap {
                part: p.name.to_string(),
                other: read[o].name.to_string(),
                shard,
            });
        }
        by_index[p.pre.shard_index] = Some(p_i);
        let expected = Shard {
            index: p.pre.shard_index,
            count,
        }
        .len_of(conditions);
        if p.rows.len() != expected {
            return Err(MergeError::Rows {
                part: p.name.to_string(),
                shard,
                conditions,
                expected,
                found: p.rows.len(),
            });
        }
    }
    let missing: Vec<String> = (0..count)
        .filter(|&k| by_index[k].is_none())
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(MergeError::Missing {
            missing: missing.join(", "),
            count,
        });
    }
    let mut out = header;
    out.push('\n');
    for i in 0..conditions {
        // Every index is present (checked above).
        let p = by_index[i % count].map(|k| &read[k]);
        if let Some(p) = p {
            out.push_str(p.rows[i / count]);
            out.push('\n');
        }
    }
    Ok(out)
}
