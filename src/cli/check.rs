//! `shoulderlab check DIR`: a folder of regression cases (`shoulderlab::check` has the layout
//! and the file formats), each solved and compared with its expected numbers and images; one
//! line per case, the actual results and a diff image for every failure, a JUnit XML report
//! with `--junit FILE`, and `--update` to write the expectations.
//!
//! Exit status: 0 every case passed (or was updated), 1 some case failed its tolerances, 2 a
//! case could not be checked (its files, the trial, no GPU adapter for its images) or the
//! folder has no case. The report and the actual results are written after every case has run.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Args;

use shoulderlab::check::{
    compare_images, find_cases, junit_xml, values_of, Case, CaseOutcome, CaseResult, Expected,
    ImageSpec, ACTUAL_FOLDER,
};
use shoulderlab::export::Writer;
use shoulderlab::pipeline::{Evaluation, Pipeline};
use shoulderlab::scenario::Scenario;
use shoulderlab::scene::image::RgbaImage;

use super::{say, Console, Status};

#[derive(Args, Clone)]
pub struct CheckArgs {
    /// The folder of cases: every NAME.toml under it is a scenario file, compared with
    /// NAME.expected.json (and its images NAME.IMAGE.png) beside it.
    pub dir: PathBuf,
    /// Write the expectations (values, images) from this build instead of comparing; an
    /// existing expectation is replaced only with --force.
    #[arg(long)]
    pub update: bool,
    /// With --update: replace existing expectation files and images.
    #[arg(long)]
    pub force: bool,
    /// Also write a JUnit XML report of the cases to FILE (replaced on every run).
    #[arg(long)]
    pub junit: Option<PathBuf>,
    /// Folder for the actual results and diff images of failed cases (replaced on every run;
    /// default: DIR/actual).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Compare the numbers only: images are neither drawn nor compared (each case says how
    /// many it left out).
    #[arg(long)]
    pub no_images: bool,
}

pub fn check(a: &CheckArgs) -> Result<Status> {
    if a.force && !a.update {
        bail!("--force replaces expectations: it goes with --update");
    }
    if !a.dir.is_dir() {
        bail!(
            "{}: not a folder of cases (give the folder that holds the NAME.toml scenario files)",
            a.dir.display()
        );
    }
    let out = a.out.clone().unwrap_or_else(|| a.dir.join(ACTUAL_FOLDER));
    let cases = find_cases(&a.dir, Some(&out))?;
    // Every case's files are inputs: no report or actual result may replace one.
    let inputs: Vec<PathBuf> = cases
        .iter()
        .flat_map(|c| [c.scenario.clone(), c.expected.clone()])
        .collect();
    let reports = Writer::new(true).protect_all(inputs.iter().map(PathBuf::as_path));
    if let Some(j) = &a.junit {
        reports.check(j)?;
    }
    reports.check_folder(&out)?;

    let c = Console::stdout();
    let mut painter = Painter::default();
    let mut results = Vec::new();
    for case in &cases {
        let started = Instant::now();
        let mut notes = Vec::new();
        let outcome = match run_case(a, case, &out, &mut painter, &mut notes) {
            Ok(o) => o,
            Err(e) => CaseOutcome::Error(super::one_cause_each(&e)),
        };
        let r = CaseResult {
            name: case.name.clone(),
            outcome,
            seconds: started.elapsed().as_secs_f64(),
            notes,
        };
        say!(c, "{}", r.line())?;
        for d in r.details() {
            say!(c, "        {d}")?;
        }
        results.push(r);
    }
    let failed = results.iter().filter(|r| r.failed()).count();
    let errors = results.iter().filter(|r| r.errored()).count();
    let updated = results
        .iter()
        .filter(|r| matches!(r.outcome, CaseOutcome::Updated { .. }))
        .count();
    let passed = results.len() - failed - errors - updated;
    if let Some(j) = &a.junit {
        let suite = a.dir.display().to_string();
        reports.write(j, junit_xml(&suite, &results).as_bytes())?;
    }
    say!(
        c,
        "{passed} passed, {failed} failed, {errors} not checked{} ({} cases in {}){}",
        if a.update {
            format!(", {updated} updated")
        } else {
            String::new()
        },
        results.len(),
        a.dir.display(),
        if failed > 0 {
            format!("; actual results and diff images in {}", out.display())
        } else {
            String::new()
        }
    )?;
    if errors > 0 {
        bail!(
            "{errors} of {} cases could not be checked (their ERROR lines say why)",
            results.len()
        );
    }
    Ok(if failed > 0 {
        Status::Failed(failed)
    } else {
        Status::Done
    })
}

/// Read a case's scenario file (`shoulderlab::scenario::file`, docs/scenario.md): a relative
/// motion file or landmark map is relative to the scenario file's folder.
fn read_scenario(case: &Case) -> Result<Scenario> {
    let s = shoulderlab::scenario::file::from_file(&case.scenario)?;
    s.validate()
        .with_context(|| format!("{}", case.scenario.display()))?;
    Ok(s)
}

/// Check (or update) one case; the outcome, or an error for a case that cannot be checked.
fn run_case(
    a: &CheckArgs,
    case: &Case,
    out: &Path,
    painter: &mut Painter,
    notes: &mut Vec<String>,
) -> Result<CaseOutcome> {
    let scenario = read_scenario(case)?;
    let expected = if case.expected.exists() {
        Expected::read(&case.expected)?
    } else if a.update {
        Expected::default()
    } else {
        bail!(
            "{}: no expectation file; `shoulderlab check {} --update` writes it from this build",
            case.expected.display(),
            a.dir.display()
        );
    };
    let mut pipeline = scenario
        .pipeline()
        .with_context(|| format!("{}", case.scenario.display()))?;
    let eval = pipeline
        .evaluate()
        .with_context(|| format!("{}", case.scenario.display()))?;
    let values = values_of(&eval);
    let images: &[ImageSpec] = if a.no_images {
        if !expected.images.is_empty() {
            notes.push(format!(
                "{} image(s) not drawn (--no-images)",
                expected.images.len()
            ));
        }
        &[]
    } else {
        &expected.images
    };
    let mut drawn = Vec::new();
    for spec in images {
        let image = painter
            .draw(&scenario, &pipeline, &eval, spec)
            .with_context(|| format!("image {:?}", spec.name))?;
        drawn.push(image);
    }

    if a.update {
        let mut new = expected.updated(&values);
        if !a.no_images {
            for spec in &mut new.images {
                spec.adapter = painter.adapter.clone();
            }
        }
        let writer = Writer::new(a.force).protect(&case.scenario);
        let writer = match &scenario.file {
            Some(f) => writer.protect(f),
            None => writer,
        };
        let stem = case.stem();
        let mut names = vec![format!("{stem}{}", shoulderlab::check::EXPECTED_SUFFIX)];
        names.extend(images.iter().map(|s| format!("{stem}.{}.png", s.name)));
        writer.check_set(case.folder(), names.iter().map(String::as_str))?;
        let mut set = writer.set(case.folder())?;
        set.add(&names[0], new.to_json().as_bytes())?;
        for (name, image) in names[1..].iter().zip(&drawn) {
            set.add(name, &image.to_png())?;
        }
        set.commit()?;
        return Ok(CaseOutcome::Updated {
            values: new.values.len(),
            images: drawn.len(),
        });
    }

    let mut failures: Vec<String> = expected
        .compare(&values)
        .iter()
        .map(ToString::to_string)
        .collect();
    // The actual results of a failed case: its values as an expectation file (to compare or
    // to adopt), each image drawn and, where an expected one exists, the diff.
    let stem = case.stem();
    let mut actual_files: Vec<(String, Vec<u8>)> = vec![(
        format!("{stem}.actual.json"),
        expected.updated(&values).to_json().into_bytes(),
    )];
    for (spec, image) in images.iter().zip(&drawn) {
        let file = case.image_file(&spec.name);
        let actual_name = format!("{stem}.{}.actual.png", spec.name);
        let golden = match RgbaImage::read_png(&file) {
            Ok(g) => g,
            Err(e) => {
                failures.push(format!(
                    "image {}: the expected image cannot be read ({e}); `--update` draws it",
                    spec.name
                ));
                actual_files.push((actual_name, image.to_png()));
                continue;
            }
        };
        let outcome = compare_images(spec, &golden, image);
        if !outcome.passes() {
            let mut line = format!("image {}: {}", spec.name, outcome.describe(spec));
            if let (Some(then), Some(now)) = (&spec.adapter, &painter.adapter) {
                if then != now {
                    line.push_str(&format!(
                        "; the expected image was drawn on {then}, this one on {now}: pixels \
                         differ between adapters (docs/regression.md)"
                    ));
                }
            }
            failures.push(line);
            actual_files.push((actual_name, image.to_png()));
            if let Some(d) = golden.diff_image(image, spec.channel_tolerance) {
                actual_files.push((format!("{stem}.{}.diff.png", spec.name), d.to_png()));
            }
        }
    }
    // The case's folder inside `out` (a case in a subfolder keeps it there).
    let folder = out.join(&case.name);
    let folder = folder.parent().unwrap_or(out).to_path_buf();
    let values_n = expected.values.len();
    if failures.is_empty() {
        remove_stale(&folder, &stem);
        return Ok(CaseOutcome::Pass {
            values: values_n,
            images: drawn.len(),
        });
    }
    let writer = Writer::new(true)
        .protect(&case.scenario)
        .protect(&case.expected);
    let mut set = writer.set(&folder)?;
    for (name, bytes) in &actual_files {
        set.add(name, bytes)?;
    }
    set.commit()?;
    Ok(CaseOutcome::Fail {
        failures,
        values: values_n,
        images: drawn.len(),
    })
}

/// Remove the actual results an earlier run left for a case that passes now (only the files a
/// failure writes: `STEM.actual.json`, `STEM.*.actual.png`, `STEM.*.diff.png`).
fn remove_stale(folder: &Path, stem: &str) {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let ours = name == format!("{stem}.actual.json")
            || (name.starts_with(&format!("{stem}."))
                && (name.ends_with(".actual.png") || name.ends_with(".diff.png"))
                && name[stem.len() + 1..].matches('.').count() == 2);
        if ours && e.path().is_file() {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// Draws the cases' images: one offscreen renderer, made at the first image.
#[derive(Default)]
struct Painter {
    #[cfg(feature = "gui")]
    offscreen: Option<shoulderlab::render::Offscreen>,
    /// The adapter that draws (once one has drawn).
    adapter: Option<String>,
}

impl Painter {
    /// `spec` drawn from the evaluated trial as `shoulderlab render` draws it.
    #[cfg(feature = "gui")]
    fn draw(
        &mut self,
        scenario: &Scenario,
        pipeline: &Pipeline,
        eval: &Evaluation,
        spec: &ImageSpec,
    ) -> Result<RgbaImage> {
        use shoulderlab::scene::envelope::{add_envelope, EnvelopeView};
        use shoulderlab::scene::{self, BoneMeshes, BoneStyle, SceneOptions, SceneSource};

        let view = spec.view().map_err(anyhow::Error::msg)?;
        let colour_by = spec.colour_source().map_err(anyhow::Error::msg)?;
        let n = eval.times_s.len();
        let frame = match (spec.frame, spec.time_s) {
            (Some(f), _) if f > n => bail!("frame {f}: the trial has frames 1–{n}"),
            (Some(f), _) => f - 1,
            (None, t) => scene::frame_at_time(
                &eval.times_s,
                t.unwrap_or_else(|| {
                    super::render::default_time(&eval.times_s, eval.phases.as_deref())
                }),
            )?,
        };
        if self.offscreen.is_none() {
            let o = shoulderlab::render::Offscreen::new()?;
            self.adapter = Some(o.gpu.describe());
            self.offscreen = Some(o);
        }
        let Some(offscreen) = self.offscreen.as_mut() else {
            bail!("no offscreen renderer");
        };
        let model = pipeline.model();
        let (bones, mesh_error) = BoneMeshes::of_style(model, BoneStyle::Anatomical);
        if let Some(e) = mesh_error {
            bail!("the anatomical bone meshes cannot be read ({e})");
        }
        let src = SceneSource {
            model,
            evaluation: eval,
            bones: &bones,
            stability_multiplier: scenario.theta,
            first_frame: 0,
        };
        let options = SceneOptions {
            colour_by,
            wrap_surfaces: spec.wraps,
            view,
            aspect: spec.width as f32 / spec.height as f32,
            ..SceneOptions::default()
        };
        let mut scene = scene::build(&src, frame, &options)?;
        if let Some(e) = &spec.envelope {
            let measure = e.measure().map_err(anyhow::Error::msg)?;
            let grid = super::envelope::grid_from(&e.azimuth, &e.elevation, &e.distance)?;
            let env = super::envelope::compute(
                scenario,
                &grid,
                measure
                    .needs_population()
                    .then(shoulderlab::pipeline::PopulationSpec::default),
            )?;
            let shown = EnvelopeView {
                level: e.level.map(|l| l / measure.display_factor()),
                ..EnvelopeView::new(measure)
            };
            add_envelope(&mut scene, &env, &shown, Some((view, options.aspect)));
        }
        offscreen.annotate = !spec.plain;
        Ok(offscreen.render(&scene, spec.width, spec.height)?)
    }

    /// Built without the `gui` feature: no renderer.
    #[cfg(not(feature = "gui"))]
    fn draw(
        &mut self,
        _scenario: &Scenario,
        _pipeline: &Pipeline,
        _eval: &Evaluation,
        _spec: &ImageSpec,
    ) -> Result<RgbaImage> {
        bail!(
            "this shoulderlab was built without the `gui` feature and cannot draw images: \
             build it with the default features, or pass --no-images to compare the numbers only"
        )
    }
}
