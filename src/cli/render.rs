//! `shoulderlab render`: offscreen pictures of a trial — one image at a time, a frame-exact
//! image sequence (one image per sample), or a video through ffmpeg.
//!
//! One image coloured by nMFP (the default) solves only the warm-start chunk of frames that
//! holds it (the motion and the inverse dynamics run over the whole trial, and the camera is
//! fitted to the whole trial's bone poses), so that a frame of a long motion file does not
//! solve the rest; its exit status says whether that frame was solved. Other colours span the
//! trial's extremes and a sequence draws every frame: they solve the whole trial.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;

use shoulderlab::envelope::Measure;
use shoulderlab::model::asset::Bone;
use shoulderlab::model::geometry::BonePoses;
use shoulderlab::motion::reach::Phase;
use shoulderlab::pipeline::{Evaluation, Pipeline, PopulationSpec};
use shoulderlab::render::Offscreen;
use shoulderlab::scene::envelope::{add_envelope, EnvelopeView};
use shoulderlab::scene::{
    self, meshio, BoneMeshes, BoneStyle, Colormap, ColourSource, OrbitCamera, SceneOptions,
    SceneSource, View,
};

use super::args::TrialArgs;
use shoulderlab::export::Writer;

#[derive(Args, Clone)]
pub struct RenderArgs {
    #[command(flatten)]
    pub trial: TrialArgs,
    /// Time [s] of the frame to draw (the nearest sample); default: the middle of the hold for
    /// a synthesized reach, the middle of the trial for a file.
    #[arg(long)]
    pub time: Option<f64>,
    /// `all`: write every frame (one image per sample) into --out-dir.
    #[arg(long)]
    pub frames: Option<String>,
    /// Output PNG (single image; `-`: standard output, the summary then on standard error).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite existing outputs (the PNG, the video, the frames of an earlier --out-dir).
    #[arg(long)]
    pub force: bool,
    /// Output directory for --frames all (frame_00001.png, …).
    #[arg(long)]
    pub out_dir: Option<PathBuf>,
    /// Also encode the sequence as a video (needs ffmpeg on the PATH).
    #[arg(long)]
    pub video: Option<PathBuf>,
    /// View: front, back, side, top, oblique.
    #[arg(long, default_value = "oblique")]
    pub view: String,
    /// Image size WIDTHxHEIGHT [px].
    #[arg(long, default_value = "1280x720")]
    pub size: String,
    /// Muscle colours: nmfp, force, stress, length.
    #[arg(long, default_value = "nmfp")]
    pub colour_by: String,
    /// Colour map: viridis or blue-red.
    #[arg(long, default_value = "viridis")]
    pub colormap: String,
    /// Draw the wrapping surfaces.
    #[arg(long)]
    pub wraps: bool,
    /// Label the muscles.
    #[arg(long)]
    pub labels: bool,
    /// No legend, time or warnings on the image.
    #[arg(long)]
    pub plain: bool,
    /// 4× multisampling (smoother edges; snapshots use none).
    #[arg(long)]
    pub msaa: bool,
    /// Bone meshes: anatomical (derived from the DAS4 meshes; skull and jaw muted) or
    /// procedural (shapes built from the model's landmarks).
    #[arg(long, value_enum, default_value = "anatomical")]
    pub bones: BonesArg,
    /// Replace a bone's mesh with a file: BONE=FILE (.vtp, .stl, .obj, in the bone's frame),
    /// e.g. humerus=rhumerus.vtp. Repeat for more bones.
    #[arg(long)]
    pub bone_mesh: Vec<String>,
    /// Metres per unit of the --bone-mesh files (0.001 for millimetres).
    #[arg(long, default_value_t = 1.0)]
    pub mesh_units: f32,
    /// Also draw the reach envelope of the same subject, load, hand force and model settings
    /// around the subject (docs/model.md §8.1; what `shoulderlab envelope` computes): one point
    /// per target coloured by --envelope-measure, grey where not solved, × out of reach.
    #[arg(long)]
    pub envelope: bool,
    /// What the envelope's points show: effort-eq7, effort-eq8, max-nmfp, gh-contact,
    /// stability-margin.
    #[arg(long, default_value = "effort-eq7")]
    pub envelope_measure: String,
    /// Draw the envelope's iso-surface at this level of the measure, in its shown unit (Borg
    /// CR-10 for effort, % of capacity for max-nmfp, N, the margin 0–1): the boundary of the
    /// region where the measure is better.
    #[arg(long, allow_negative_numbers = true)]
    pub envelope_level: Option<f64>,
    /// The envelope's azimuths START:STOP:STEP [deg].
    #[arg(long, default_value = "-45:135:15", allow_hyphen_values = true)]
    pub envelope_azimuth: String,
    /// The envelope's elevations START:STOP:STEP [deg].
    #[arg(long, default_value = "-30:90:15", allow_hyphen_values = true)]
    pub envelope_elevation: String,
    /// The envelope's distances START:STOP:STEP [% of maximum reach].
    #[arg(long, default_value = "40:100:10")]
    pub envelope_distance: String,
    /// Emphasise one muscle element: its Appendix F number (1–38) or its name as in EMG
    /// columns (e.g. 20 or middle_deltoid): outlined and labelled with its force.
    #[arg(long)]
    pub highlight: Option<String>,
    /// With --highlight: draw the element's moment arm about GH as arrows (the vector, and its
    /// x, y, z in the thorax frame), labelled in cm.
    #[arg(long)]
    pub moment_arms: bool,
    /// Draw each element's origin (dark red) and insertion (dark blue) as dots.
    #[arg(long)]
    pub attachments: bool,
    /// Leave out the study's room (the seat, the workbench and the floor).
    #[arg(long)]
    pub no_room: bool,
}

/// `--highlight`: an Appendix F number or an element's name.
fn parse_highlight(s: &str) -> Result<usize> {
    let s = s.trim();
    if let Ok(k) = s.parse::<usize>() {
        anyhow::ensure!(
            (1..=shoulderlab::model::asset::N_ELEMENTS).contains(&k),
            "--highlight {k}: muscle elements are numbered 1–38 (`shoulderlab describe` lists them)"
        );
        return Ok(k);
    }
    shoulderlab::analysis::muscle_names::muscle_from_name(
        &s.to_lowercase().replace([' ', '-'], "_"),
    )
    .map_err(|e| anyhow::anyhow!("--highlight {s:?}: {e}"))
}

/// `--bones`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum BonesArg {
    /// The meshes derived from the DAS4 bone meshes.
    Anatomical,
    /// The procedural shapes.
    Procedural,
}

impl From<BonesArg> for BoneStyle {
    fn from(b: BonesArg) -> Self {
        match b {
            BonesArg::Anatomical => BoneStyle::Anatomical,
            BonesArg::Procedural => BoneStyle::Procedural,
        }
    }
}

fn parse_size(s: &str) -> Result<(u32, u32)> {
    let (w, h) = s
        .split_once(['x', 'X', '×'])
        .with_context(|| format!("--size {s:?}: write WIDTHxHEIGHT, e.g. 1280x720"))?;
    let (w, h): (u32, u32) = (
        w.trim()
            .parse()
            .with_context(|| format!("--size {s:?}: width is not a whole number"))?,
        h.trim()
            .parse()
            .with_context(|| format!("--size {s:?}: height is not a whole number"))?,
    );
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        bail!("--size {s:?}: each side must be 16–8192 pixels");
    }
    Ok((w, h))
}

/// The middle of the hold for a synthesized reach; the middle of the trial otherwise.
pub fn default_time(times_s: &[f64], phases: Option<&[Phase]>) -> f64 {
    if let Some(phases) = phases {
        let hold: Vec<f64> = times_s
            .iter()
            .zip(phases)
            .filter(|(_, p)| **p == Phase::Hold)
            .map(|(t, _)| *t)
            .collect();
        if let (Some(a), Some(b)) = (hold.first(), hold.last()) {
            return 0.5 * (a + b);
        }
    }
    match (times_s.first(), times_s.last()) {
        (Some(a), Some(b)) => 0.5 * (a + b),
        _ => 0.0,
    }
}

/// What `render` evaluated: the whole trial, or for one image coloured by nMFP only the frames
/// around it ([`Pipeline::evaluate_frames`]: the warm-start chunk that holds it; the motion and
/// the dynamics are the whole trial's), so that a frame of a long file does not solve the rest.
struct Drawn {
    evaluation: Evaluation,
    /// The trial's frame (0-based) that is the evaluation's first.
    first: usize,
    /// The evaluation's frame to draw (one image).
    frame: usize,
    /// The bone poses of every frame of the trial when only a window was evaluated (the camera
    /// is fitted to them); None when the evaluation is the whole trial.
    trial_poses: Option<Vec<BonePoses>>,
}

/// Evaluate what `render` draws. Force, stress and length colours span the trial's own extremes
/// ([`scene::default_range`]), so they (and `--frames all`) evaluate the whole trial.
fn evaluate(
    pipeline: &mut Pipeline,
    time: Option<f64>,
    all: bool,
    colour_by: ColourSource,
) -> Result<Drawn> {
    if all || colour_by != ColourSource::NormalisedForce {
        let evaluation = pipeline.evaluate()?;
        let t =
            time.unwrap_or_else(|| default_time(&evaluation.times_s, evaluation.phases.as_deref()));
        let frame = scene::frame_at_time(&evaluation.times_s, t)?;
        return Ok(Drawn {
            evaluation,
            first: 0,
            frame,
            trial_poses: None,
        });
    }
    let times = pipeline.motion()?.times_s.clone();
    let t = match time {
        Some(t) => t,
        None => default_time(&times, pipeline.phases()?),
    };
    let f = scene::frame_at_time(&times, t)?;
    let w = pipeline.evaluate_frames(f..f + 1)?;
    let trial_poses = Some(pipeline.bone_poses()?);
    Ok(Drawn {
        frame: f - w.first,
        first: w.first,
        evaluation: w.evaluation,
        trial_poses,
    })
}

fn bone_by_name(s: &str) -> Option<Bone> {
    Bone::ALL
        .into_iter()
        .find(|b| format!("{b:?}").eq_ignore_ascii_case(s))
}

pub fn render(a: &RenderArgs) -> Result<super::Status> {
    let (width, height) = parse_size(&a.size)?;
    let highlight = a.highlight.as_deref().map(parse_highlight).transpose()?;
    anyhow::ensure!(
        !a.moment_arms || highlight.is_some(),
        "--moment-arms draws the moment arm of one element: name it with --highlight N"
    );
    let view = View::from_name(&a.view)
        .with_context(|| format!("--view {:?}: use front, back, side, top or oblique", a.view))?;
    let colour_by = ColourSource::from_name(&a.colour_by).with_context(|| {
        format!(
            "--colour-by {:?}: use nmfp, force, stress or length",
            a.colour_by
        )
    })?;
    let colormap = Colormap::ALL
        .into_iter()
        .find(|c| c.name() == a.colormap)
        .with_context(|| format!("--colormap {:?}: use viridis or blue-red", a.colormap))?;
    let all = match a.frames.as_deref() {
        None => false,
        Some("all") => true,
        Some(other) => bail!("--frames {other:?}: the only value is `all`"),
    };
    if all && a.out_dir.is_none() && a.video.is_none() {
        bail!("--frames all needs --out-dir DIR (and optionally --video FILE)");
    }
    if all && a.envelope {
        bail!("--envelope draws one image: leave out --frames all");
    }
    let envelope_view = if a.envelope {
        let measure = Measure::parse(&a.envelope_measure).context("--envelope-measure")?;
        if a.envelope_level.is_some_and(|l| !l.is_finite()) {
            bail!("--envelope-level: give a finite number");
        }
        let grid = super::envelope::grid_from(
            &a.envelope_azimuth,
            &a.envelope_elevation,
            &a.envelope_distance,
        )?;
        Some((measure, grid))
    } else {
        None
    };
    if !all && a.out.is_none() {
        bail!("give --out FILE.png (one image) or --frames all --out-dir DIR");
    }
    if let Some(v) = &a.video {
        if which("ffmpeg").is_none() {
            bail!(
                "--video {}: ffmpeg is not on the PATH. Install it (Debian: `apt-get install \
                 ffmpeg`) or write the frames with --frames all --out-dir DIR and encode them \
                 yourself",
                v.display()
            );
        }
    }
    let scenario = a.trial.scenario()?;
    let mut writer = Writer::new(a.force).protect_all(super::args::inputs(&scenario));
    for spec in &a.bone_mesh {
        if let Some((_, file)) = spec.split_once('=') {
            writer = writer.protect(Path::new(file));
        }
    }
    for out in [&a.out, &a.video].into_iter().flatten() {
        writer.check(out)?;
    }
    if let Some(dir) = &a.out_dir {
        writer.check_folder(dir)?;
    }

    let theta = scenario.theta;
    let mut pipeline = scenario.pipeline()?;
    super::args::check_rate(&mut pipeline, a.trial.scenario.allow_implausible)?;
    let drawn = evaluate(&mut pipeline, a.time, all, colour_by)?;
    let eval = &drawn.evaluation;
    let model = pipeline.model();
    let (mut bones, mesh_error) = BoneMeshes::of_style(model, a.bones.into());
    if let Some(e) = mesh_error {
        eprintln!(
            "warning: the anatomical bone meshes cannot be read ({e}); drawing the procedural ones"
        );
    }
    for spec in &a.bone_mesh {
        let (name, file) = spec
            .split_once('=')
            .with_context(|| format!("--bone-mesh {spec:?}: write BONE=FILE"))?;
        let bone = bone_by_name(name).with_context(|| {
            format!(
                "--bone-mesh {spec:?}: bones are thorax, clavicle, scapula, humerus, forearm, hand"
            )
        })?;
        let mesh = meshio::read_mesh(Path::new(file), a.mesh_units)?;
        bones.set(bone, mesh);
    }
    let src = SceneSource {
        model,
        evaluation: eval,
        bones: &bones,
        stability_multiplier: theta,
        first_frame: drawn.first,
    };
    let aspect = width as f32 / height as f32;
    // Only a window was evaluated: the camera is still fitted to the whole trial, as when it
    // is all evaluated, so that the picture is the same.
    let camera = drawn.trial_poses.as_ref().map(|poses| {
        let points = scene::trial_points_of_poses(model, &bones, poses, eval.target_point);
        OrbitCamera::fit_points_within(view, &points, aspect, scene::FitFrame::BESIDE_LEGEND)
    });
    let options = SceneOptions {
        camera,
        colour_by,
        colormap,
        wrap_surfaces: a.wraps,
        labels: a.labels,
        view,
        aspect,
        highlight,
        moment_arms: a.moment_arms,
        attachments: a.attachments,
        room: !a.no_room,
        ..SceneOptions::default()
    };
    let mut offscreen = if a.msaa {
        Offscreen::with_msaa(4)?
    } else {
        Offscreen::new()?
    };
    offscreen.annotate = !a.plain;

    if !all {
        let mut scene = scene::build(&src, drawn.frame, &options)?;
        let drawn_solved = eval
            .frames
            .get(drawn.frame)
            .is_some_and(|f| f.status.is_solved());
        if let Some((measure, grid)) = &envelope_view {
            let env = super::envelope::compute(
                &scenario,
                grid,
                measure.needs_population().then(PopulationSpec::default),
            )?;
            let view = EnvelopeView {
                colormap,
                level: a.envelope_level.map(|l| l / measure.display_factor()),
                ..EnvelopeView::new(*measure)
            };
            add_envelope(
                &mut scene,
                &env,
                &view,
                Some((options.view, options.aspect)),
            );
        }
        let image = offscreen.render(&scene, width, height)?;
        let out = a.out.as_deref().context("--out")?;
        writer.write(out, &image.to_png())?;
        for w in &scene.warnings {
            eprintln!("warning: {w}");
        }
        let c = super::Console::new(shoulderlab::export::write::is_stdout(out));
        super::say!(
            c,
            "wrote {} ({width}×{height}, frame {} at {:.2} s, {} view, {})",
            out.display(),
            scene.frame + 1,
            scene.time_s,
            view.name(),
            offscreen.gpu.describe()
        )?;
        // One image: its frame solved or not (the frames beside it in its warm-start chunk were
        // solved with it but are not drawn).
        return Ok(super::Status::unsolved(usize::from(!drawn_solved)));
    }

    let dir = match &a.out_dir {
        Some(d) => d.clone(),
        None => std::env::temp_dir().join(format!("shoulderlab-frames-{}", std::process::id())),
    };
    let n = eval.times_s.len();
    let names: Vec<String> = (0..n).map(|f| format!("frame_{:05}.png", f + 1)).collect();
    writer.check_set(&dir, names.iter().map(String::as_str))?;
    // The sequence is one set: every image to a temporary, then all renamed.
    let mut set = writer.set(&dir)?;
    let bar = indicatif::ProgressBar::new(n as u64);
    // One image per sample, whatever the rendering speed: the camera is fitted to the whole
    // trial once, so it does not move between frames.
    let points = scene::trial_points(&src);
    let options = SceneOptions {
        camera: Some(scene::OrbitCamera::fit_points_within(
            view,
            &points,
            options.aspect,
            options.fit_frame,
        )),
        ..options
    };
    for (f, name) in names.iter().enumerate() {
        let scene = scene::build(&src, f, &options)?;
        let image = offscreen.render(&scene, width, height)?;
        set.add(name, &image.to_png())?;
        bar.inc(1);
    }
    set.commit()?;
    bar.finish_and_clear();
    let c = super::Console::stdout();
    super::say!(c, "wrote {n} frames (one per sample) to {}", dir.display())?;
    if let Some(video) = &a.video {
        let rate = if n > 1 {
            (n - 1) as f64 / (eval.times_s[n - 1] - eval.times_s[0])
        } else {
            25.0
        };
        let status = std::process::Command::new("ffmpeg")
            .args(["-y", "-loglevel", "error", "-framerate"])
            .arg(format!("{rate:.6}"))
            .arg("-i")
            .arg(dir.join("frame_%05d.png"))
            .args([
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-pix_fmt",
                "yuv420p",
            ])
            .arg(video)
            .status()
            .context("cannot start ffmpeg")?;
        if !status.success() {
            bail!(
                "ffmpeg failed ({status}); the frames are in {}",
                dir.display()
            );
        }
        super::say!(c, "wrote {} ({rate:.2} frames/s)", video.display())?;
        if a.out_dir.is_none() {
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    Ok(super::Status::unsolved(eval.summary.infeasible_frames))
}

fn which(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(program))
        .find(|p| p.is_file())
}
