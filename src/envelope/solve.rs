//! Solving an envelope's points (docs/model.md §8.1, D64): the hold posture of each target, its
//! kept stages, the solve, the measures.
//!
//! In: a template [`Trial`], a model asset, an [`EnvelopeGrid`], solve options, the lines to
//! compute. Out: the [`EnvelopePoint`]s of those lines in grid order. An [`EnvelopeCache`] keeps
//! what depends on the subject, the rhythm form, the asset and the grid alone between calls
//! (module docs of [`crate::envelope`]).

use crate::effort::{effort_eq7, effort_eq8, elevation_cm_above_seat, EffortInputs};
use crate::equilibrium::{empty_problem, stability_margin};
use crate::math::Vec3;
use crate::model::asset::ModelAsset;
use crate::model::geometry::{Model, Posture};
use crate::model::subject::Subject;
use crate::motion::reach::{hold_posture_on_line, max_reach, ReachError, Target};
use crate::pipeline::{
    CapablePopulation, HoldResult, HoldStages, MotionSource, Pipeline, PipelineError,
    PopulationSpec, Start, Trial,
};
use crate::solve::{FastSolver, ForceProblem, SolveOptions};

use super::{
    envelope_of, Envelope, EnvelopeError, EnvelopeGrid, EnvelopePoint, EnvelopeProgress,
    PointStatus,
};

/// What one grid point keeps between settings.
#[derive(Clone, Debug)]
enum PointCache {
    /// Out of reach (the point as reported; it does not depend on the setting).
    Unreachable(Box<EnvelopePoint>),
    /// A hold: its posture, target point and stages (with its last solution).
    Hold {
        target: Target,
        posture: Posture,
        target_point: Vec3,
        stages: Box<HoldStages>,
    },
}

/// What the cached part of an envelope depends on: the subject, the rhythm form, the asset
/// and the grid.
#[derive(Clone, Debug, PartialEq)]
struct CacheKey {
    subject: Subject,
    alpha_c: crate::model::rhythm::AlphaCForm,
    grid: EnvelopeGrid,
}

/// The kept stages of an envelope's points and their last solutions (module docs of
/// [`crate::envelope`]). A computation for another subject, rhythm form, asset or grid starts
/// it afresh; one for another load, hand force, ϑ, bounds or objective reuses it. Points
/// computed for the first time are solved cold, so a fresh cache gives the one-by-one holds bit
/// for bit; a point solved before starts from its last solution (the same optimum to the
/// solver's tolerances).
#[derive(Debug, Default)]
pub struct EnvelopeCache {
    key: Option<CacheKey>,
    model: Option<Model>,
    /// Per line (grid order), its points once computed.
    lines: Vec<Option<Vec<PointCache>>>,
    /// The population percent capable is counted over, when asked for.
    capable: Option<PopulationSpec>,
    /// Its subjects' models (made on the first computation that needs them).
    population: Option<CapablePopulation>,
}

/// A solver's reused buffers (one per rayon work split).
struct Buffers {
    solver: FastSolver,
    problem: ForceProblem,
}

impl Buffers {
    fn new() -> Self {
        Self {
            solver: FastSolver::new(),
            problem: empty_problem(),
        }
    }
}

/// The template's trial as the points solve it (a posture, static loads, no window).
fn hold_trial(template: &Trial) -> Trial {
    Trial {
        source: MotionSource::Posture(Posture::hanging()),
        dynamic: false,
        window: None,
        ..template.clone()
    }
}

impl EnvelopeCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// Also give each point's percent capable over `spec`'s population (docs/model.md §8.2;
    /// [`crate::envelope::Measure::Capable`]), or stop giving it (`None`, the default). It
    /// solves the hold of every subject at every point: 400 holds per point for the default
    /// population.
    pub fn set_capable(&mut self, spec: Option<PopulationSpec>) {
        if spec != self.capable {
            self.population = None;
        }
        self.capable = spec;
    }

    /// The population percent capable is counted over, if any ([`EnvelopeCache::set_capable`]).
    pub fn capable(&self) -> Option<PopulationSpec> {
        self.capable
    }

    /// Make the cache fit `template`'s subject and rhythm form, `asset` and `grid` (dropping
    /// what it kept for others); validates the inputs.
    fn prepare(
        &mut self,
        template: &Trial,
        asset: &ModelAsset,
        grid: &EnvelopeGrid,
    ) -> Result<(), EnvelopeError> {
        grid.validate()?;
        template.subject.validate().map_err(PipelineError::from)?;
        template.params.validate().map_err(PipelineError::from)?;
        let key = CacheKey {
            subject: template.subject.clone(),
            alpha_c: template.alpha_c,
            grid: *grid,
        };
        let same_asset = self.model.as_ref().is_some_and(|m| m.asset == *asset);
        if self.key.as_ref() != Some(&key) || !same_asset {
            self.model = Some(Pipeline::model_for(asset.clone(), template));
            self.key = Some(key);
            let [na, ne, _] = grid.dims();
            self.lines = vec![None; na * ne];
        }
        match self.capable {
            Some(spec) => {
                let fits = same_asset
                    && self
                        .population
                        .as_ref()
                        .is_some_and(|p| p.fits(template, &spec));
                if !fits {
                    self.population = Some(CapablePopulation::new(asset, template, spec));
                }
            }
            None => self.population = None,
        }
        Ok(())
    }

    /// The envelope of `template`'s setting over `grid`, every line (in parallel on native
    /// targets), reusing what this cache kept (module docs of [`crate::envelope`]).
    pub fn compute(
        &mut self,
        template: &Trial,
        asset: &ModelAsset,
        grid: &EnvelopeGrid,
        options: &SolveOptions,
        progress: &EnvelopeProgress,
    ) -> Result<Envelope, EnvelopeError> {
        let lines = 0..grid.dims()[0] * grid.dims()[1];
        let points = self.compute_lines(template, asset, grid, options, lines, progress)?;
        Ok(envelope_of(template, *grid, points))
    }

    /// The points of lines `lines` (line n = azimuth index n / elevations, elevation index
    /// n % elevations), in grid order, as [`EnvelopeCache::compute`] computes them.
    pub fn compute_lines(
        &mut self,
        template: &Trial,
        asset: &ModelAsset,
        grid: &EnvelopeGrid,
        options: &SolveOptions,
        lines: std::ops::Range<usize>,
        progress: &EnvelopeProgress,
    ) -> Result<Vec<EnvelopePoint>, EnvelopeError> {
        let list: Vec<usize> = lines.collect();
        let per_line = self.compute_line_list(template, asset, grid, options, &list, progress)?;
        Ok(per_line
            .into_iter()
            .flat_map(|(_, points)| points)
            .collect())
    }

    /// The points of each line in `lines`, in that order (a line given twice, or beyond the
    /// grid, is left out), as [`EnvelopeCache::compute`] computes them: the lines in parallel on
    /// native targets. A caller refining an envelope coarse to fine asks for every other line
    /// first and for the rest next.
    pub fn compute_line_list(
        &mut self,
        template: &Trial,
        asset: &ModelAsset,
        grid: &EnvelopeGrid,
        options: &SolveOptions,
        lines: &[usize],
        progress: &EnvelopeProgress,
    ) -> Result<Vec<(usize, Vec<EnvelopePoint>)>, EnvelopeError> {
        self.prepare(template, asset, grid)?;
        let trial = hold_trial(template);
        let Some(model) = self.model.as_ref() else {
            unreachable!("prepare sets the model")
        };
        let population = self.population.as_ref();
        let n_lines = self.lines.len();
        let (azimuths, elevations, distances) = (
            grid.azimuth.values(),
            grid.elevation.values(),
            grid.distance.values(),
        );
        let ne = elevations.len();
        let line_job = |buffers: &mut Buffers,
                        (n, cache): (usize, &mut Option<Vec<PointCache>>)|
         -> Result<Vec<EnvelopePoint>, EnvelopeError> {
            if progress.is_cancelled() {
                return Err(EnvelopeError::Cancelled);
            }
            let (az, el) = (azimuths[n / ne], elevations[n % ne]);
            if cache.is_none() {
                *cache = Some(line_cache(model, az, el, &distances)?);
            }
            let Some(points) = cache.as_mut() else {
                unreachable!("filled above")
            };
            let out = points
                .iter_mut()
                .map(|p| {
                    let mut point = solve_point(model, &trial, options, buffers, p)?;
                    if let (Some(pop), Some(posture)) = (population, &point.posture) {
                        point.capable = Some(pop.percent_capable(posture, &trial, options)?);
                    }
                    Ok(point)
                })
                .collect::<Result<Vec<_>, EnvelopeError>>()?;
            progress.add(out.len());
            Ok(out)
        };
        // The asked lines' slots, once each, in the order asked.
        let mut asked = vec![false; n_lines];
        let order: Vec<usize> = lines
            .iter()
            .copied()
            .filter(|&n| n < n_lines && !std::mem::replace(&mut asked[n], true))
            .collect();
        let mut by_line: Vec<Option<&mut Option<Vec<PointCache>>>> =
            self.lines.iter_mut().map(Some).collect();
        let slots: Vec<(usize, &mut Option<Vec<PointCache>>)> = order
            .iter()
            .filter_map(|&n| Some((n, by_line[n].take()?)))
            .collect();
        #[cfg(not(target_arch = "wasm32"))]
        let chunks: Vec<Result<Vec<EnvelopePoint>, EnvelopeError>> = {
            use rayon::prelude::*;
            slots
                .into_par_iter()
                .map_init(Buffers::new, line_job)
                .collect()
        };
        #[cfg(target_arch = "wasm32")]
        let chunks: Vec<Result<Vec<EnvelopePoint>, EnvelopeError>> = {
            let mut b = Buffers::new();
            slots.into_iter().map(|s| line_job(&mut b, s)).collect()
        };
        order
            .into_iter()
            .zip(chunks)
            .map(|(n, c)| Ok((n, c?)))
            .collect()
    }
}

/// The hold postures and stages of one line (azimuth `az`, elevation `el`) at `distances`, its
/// d_max computed once.
fn line_cache(
    model: &Model,
    az: f64,
    el: f64,
    distances: &[f64],
) -> Result<Vec<PointCache>, EnvelopeError> {
    let line = Target {
        azimuth_deg: az,
        elevation_deg: el,
        distance_pct: 100.0,
    };
    let d_max = max_reach(model, &line.direction());
    distances
        .iter()
        .map(|&d| {
            let target = Target {
                distance_pct: d,
                ..line
            };
            Ok(match hold_posture_on_line(model, &target, d_max) {
                Ok(h) => PointCache::Hold {
                    target,
                    posture: h.posture,
                    target_point: h.target_point,
                    stages: Box::new(HoldStages::new(model, &h.posture)?),
                },
                Err(ReachError::Unreachable { reason, .. }) => {
                    let tp = (d_max > 0.0 && d_max.is_finite())
                        .then(|| target.direction() * (target.distance_pct / 100.0 * d_max));
                    PointCache::Unreachable(Box::new(EnvelopePoint::unreachable(
                        target, tp, reason,
                    )))
                }
                Err(ReachError::LineOutOfReach { .. }) => {
                    let reason = "no point of this line is within reach".to_string();
                    PointCache::Unreachable(Box::new(EnvelopePoint::unreachable(
                        target, None, reason,
                    )))
                }
                Err(e) => return Err(PipelineError::from(e).into()),
            })
        })
        .collect()
}

/// One point for `trial`'s setting: its hold solved (warm from its last solution, if any) and
/// measured.
fn solve_point(
    model: &Model,
    trial: &Trial,
    options: &SolveOptions,
    b: &mut Buffers,
    p: &mut PointCache,
) -> Result<EnvelopePoint, EnvelopeError> {
    match p {
        PointCache::Unreachable(point) => Ok((**point).clone()),
        PointCache::Hold {
            target,
            posture,
            target_point,
            stages,
        } => {
            let r = stages.solve(
                model,
                trial,
                options,
                &mut b.solver,
                &mut b.problem,
                Start::Own,
            )?;
            Ok(measure(trial, *target, *posture, *target_point, &r))
        }
    }
}

/// The point's values from its solved hold (module docs of [`crate::envelope`], D55).
fn measure(
    trial: &Trial,
    target: Target,
    posture: Posture,
    target_point: Vec3,
    r: &HoldResult,
) -> EnvelopePoint {
    let subject = &trial.subject;
    let f = &r.frame;
    let torque = r.loads.shoulder_torque_nm;
    let tau_n = torque / subject.strength_nm;
    let inputs = EffortInputs {
        tau_n,
        strength_nm: subject.strength_nm,
        stature_m: subject.stature_m,
        elevation_cm: elevation_cm_above_seat(&target_point),
        azimuth_deg: target.azimuth_deg,
        distance_pct: target.distance_pct,
    };
    let solved = f.status.is_solved();
    let finite = |v: f64| (solved && v.is_finite()).then_some(v);
    let top = f
        .nmfp
        .iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1));
    let gh = f.gh_contact_n();
    let reason = (!solved).then(|| {
        let rows: Vec<&str> = f.infeasible_rows.iter().map(|(r, _)| *r).collect();
        if rows.is_empty() {
            format!("the solver stopped ({:?})", f.status)
        } else {
            format!("rows that cannot be met: {}", rows.join(" "))
        }
    });
    EnvelopePoint {
        target,
        status: if solved {
            PointStatus::Solved
        } else {
            PointStatus::NotSolved
        },
        reason,
        target_point: Some(target_point),
        posture: Some(posture),
        load_kg: Some(r.load_kg),
        shoulder_torque_nm: torque.is_finite().then_some(torque),
        effort_eq7: Some(effort_eq7(tau_n)).filter(|v| v.is_finite()),
        effort_eq8: Some(effort_eq8(&inputs)).filter(|v| v.is_finite()),
        max_nmfp: top.and_then(|(_, v)| finite(*v)),
        max_nmfp_element: top.filter(|_| solved).map(|(k, _)| k + 1),
        gh_contact_n: finite(gh),
        // On the limit to the solver's tolerance is on it: no "−4e−16" margins.
        stability_margin: stability_margin(f.gh_force_glenoid, trial.params.stability_multiplier)
            .map(|m| if (-1e-9..0.0).contains(&m) { 0.0 } else { m })
            .and_then(finite),
        capable: None,
    }
}

/// The envelope of `template`'s setting over `grid` (module docs of [`crate::envelope`]), every
/// line on the cores there are (native; serially in the browser), with a fresh cache (so each
/// point is its hold solved on its own). `progress` counts the points done and cancels between
/// lines. Keep an [`EnvelopeCache`] to recompute for other settings quickly.
pub fn compute_envelope(
    template: &Trial,
    asset: &ModelAsset,
    grid: &EnvelopeGrid,
    options: &SolveOptions,
    progress: &EnvelopeProgress,
) -> Result<Envelope, EnvelopeError> {
    EnvelopeCache::new().compute(template, asset, grid, options, progress)
}

/// The points of lines `lines` in grid order, as [`compute_envelope`] computes them, with a
/// fresh cache; a caller that cannot wait for the whole grid (the browser, between frames)
/// computes it a few lines at a time (better with one [`EnvelopeCache`] kept between the calls)
/// and joins the parts with [`envelope_of`].
pub fn compute_lines(
    template: &Trial,
    asset: &ModelAsset,
    grid: &EnvelopeGrid,
    options: &SolveOptions,
    lines: std::ops::Range<usize>,
    progress: &EnvelopeProgress,
) -> Result<Vec<EnvelopePoint>, EnvelopeError> {
    EnvelopeCache::new().compute_lines(template, asset, grid, options, lines, progress)
}
