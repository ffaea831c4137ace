//! The reach envelope (docs/model.md §8.1, issue 17): the grid and its validation, each point
//! equal to its hold solved on its own (the same posture as a synthesized trial's hold, the
//! same static solve as `shoulderlab pose`), nothing uncomputed written as a number, the
//! result independent of the thread count, cancellation, and the `envelope` command.

use std::process::Command;

use shoulderlab::envelope::{
    compute_envelope, Envelope, EnvelopeError, EnvelopeGrid, EnvelopeProgress, GridAxis, Measure,
    PointStatus, MAX_ENVELOPE_POINTS,
};
use shoulderlab::equilibrium::GH;
use shoulderlab::export::{envelope_csv, ENVELOPE_COLUMNS};
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::motion::reach::{hold_posture, synthesize_reach, Phase, ReachTiming, Target};
use shoulderlab::pipeline::{Load, MotionSource, Pipeline, Trial};
use shoulderlab::scenario::{HandForce, Scenario};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoulderlab"))
}

/// A small grid across the reachable space: 4 azimuths × 3 elevations × 3 distances.
fn small_grid() -> EnvelopeGrid {
    EnvelopeGrid {
        azimuth: GridAxis::new(-45.0, 135.0, 60.0),
        elevation: GridAxis::new(-30.0, 90.0, 60.0),
        distance: GridAxis::new(40.0, 100.0, 30.0),
    }
}

fn scenario() -> Scenario {
    Scenario {
        load: Load::Kg(1.0),
        hand_force: HandForce::new(0.0, -10.0, 0.0),
        ..Scenario::default()
    }
}

fn envelope(s: &Scenario, grid: &EnvelopeGrid) -> Envelope {
    compute_envelope(
        &s.trial().expect("trial"),
        &ModelAsset::default_asset().expect("asset"),
        grid,
        &s.solve_options(),
        &EnvelopeProgress::new(),
    )
    .expect("envelope")
}

#[test]
fn the_default_grid_is_the_documented_one() {
    let g = EnvelopeGrid::default();
    assert_eq!(g.dims(), [13, 9, 7]);
    assert_eq!(g.len(), 819);
    assert_eq!(g.azimuth.values().first(), Some(&-45.0));
    assert_eq!(g.azimuth.values().last(), Some(&135.0));
    assert_eq!(
        g.elevation.values(),
        (-2..=6).map(|i| 15.0 * i as f64).collect::<Vec<_>>()
    );
    assert_eq!(g.distance.values().last(), Some(&100.0));
    let t = g.targets();
    assert_eq!(t.len(), 819);
    // Grid order: distance fastest, azimuth slowest.
    assert_eq!(t[g.index([1, 2, 3])].azimuth_deg, -30.0);
    assert_eq!(t[g.index([1, 2, 3])].elevation_deg, 0.0);
    assert_eq!(t[g.index([1, 2, 3])].distance_pct, 70.0);
    g.validate().expect("valid");
}

#[test]
fn bad_axes_are_refused_naming_the_axis() {
    for (field, text) in [
        ("azimuth", "0:10"),
        ("azimuth", "a:b:c"),
        ("elevation", "0:90:nan"),
        ("distance", "1:2:3:4"),
    ] {
        let e = GridAxis::parse(field, text).expect_err(text);
        assert!(e.to_string().contains(field), "{e}");
    }
    let with = |f: &dyn Fn(&mut EnvelopeGrid)| {
        let mut g = EnvelopeGrid::default();
        f(&mut g);
        g.validate().map_err(|e| e.to_string())
    };
    type Edit<'a> = &'a dyn Fn(&mut EnvelopeGrid);
    let cases: [(&str, Edit); 6] = [
        ("step", &|g| g.azimuth.step = 0.0),
        ("step", &|g| g.elevation.step = -5.0),
        ("STOP", &|g| g.distance = GridAxis::new(90.0, 40.0, 10.0)),
        ("−30…90", &|g| g.elevation.stop = 95.0),
        ("(0, 100]", &|g| g.distance.start = 0.0),
        ("(0, 100]", &|g| g.distance.stop = 120.0),
    ];
    for (needle, f) in cases {
        let e = with(f).expect_err(needle);
        assert!(e.contains(needle), "{e}");
    }
    let e = with(&|g| {
        g.azimuth.step = 0.1;
        g.elevation.step = 0.1;
    })
    .expect_err("too fine");
    assert!(e.contains(&MAX_ENVELOPE_POINTS.to_string()), "{e}");
    assert!(Measure::parse("effort").is_err());
    for m in Measure::ALL {
        assert_eq!(Measure::parse(m.name()).expect("known"), m);
    }
}

#[test]
fn each_point_is_its_hold_solved_on_its_own() {
    let s = scenario();
    let grid = small_grid();
    let env = envelope(&s, &grid);
    assert_eq!(env.points.len(), grid.len());
    let asset = ModelAsset::default_asset().expect("asset");
    let (solved, _, _) = env.counts();
    assert!(solved >= grid.len() / 2, "{:?}", env.counts());
    // A model scaled to the subject, for the reach synthesis one by one.
    let scaled = Pipeline::with_asset(s.trial().expect("trial"), asset.clone()).expect("pipeline");
    let model = scaled.model();
    for (p, target) in env.points.iter().zip(grid.targets()) {
        assert_eq!(p.target, target);
        let hold = match hold_posture(model, &target) {
            Ok(h) => h,
            Err(_) => {
                assert_eq!(p.status, PointStatus::Unreachable, "{target:?}");
                continue;
            }
        };
        assert_eq!(p.posture, Some(hold.posture), "{target:?}");
        assert_eq!(p.target_point, Some(hold.target_point));
        // The static hold solved on its own, as `shoulderlab pose … --json` does.
        let mut t = Trial::static_posture(s.subject.clone(), hold.posture, s.load);
        t.hand_force = s.hand_force;
        let mut one = Pipeline::with_asset(t, asset.clone()).expect("pipeline");
        one.solve_options = s.solve_options();
        let e = one.evaluate().expect("evaluate");
        let f = &e.frames[0];
        let solved = f.status.is_solved();
        assert_eq!(
            p.status,
            if solved {
                PointStatus::Solved
            } else {
                PointStatus::NotSolved
            }
        );
        let torque = e.dynamics.static_loads[0].shoulder_torque_nm;
        assert_eq!(p.shoulder_torque_nm, Some(torque));
        assert_eq!(p.load_kg, Some(1.0));
        assert_eq!(
            p.effort_eq7,
            Some(shoulderlab::effort::effort_eq7(
                torque / s.subject.strength_nm
            ))
        );
        if solved {
            let max = f.nmfp.iter().copied().fold(0.0, f64::max);
            assert_eq!(p.max_nmfp, Some(max));
            let gh = (f.x[GH].powi(2) + f.x[GH + 1].powi(2) + f.x[GH + 2].powi(2)).sqrt();
            assert!((p.gh_contact_n.expect("gh") - gh).abs() <= 1e-12 * gh.max(1.0));
            let m = p.stability_margin.expect("margin");
            assert!((-1e-9..=1.0).contains(&m), "solved inside the cone: {m}");
        } else {
            assert_eq!(p.max_nmfp, None);
            assert_eq!(p.gh_contact_n, None);
            assert!(p.reason.is_some());
        }
    }
}

#[test]
fn a_point_holds_the_posture_a_synthesized_trial_holds() {
    let s = scenario();
    let target = Target {
        azimuth_deg: 45.0,
        elevation_deg: 30.0,
        distance_pct: 70.0,
    };
    let grid = EnvelopeGrid {
        azimuth: GridAxis::new(45.0, 45.0, 15.0),
        elevation: GridAxis::new(30.0, 30.0, 15.0),
        distance: GridAxis::new(70.0, 70.0, 10.0),
    };
    let env = envelope(&s, &grid);
    assert_eq!(env.points.len(), 1);
    let pipe = Pipeline::new(s.trial().expect("trial")).expect("pipeline");
    let trial = synthesize_reach(pipe.model(), &target, &ReachTiming::default()).expect("reach");
    let held = trial
        .phases
        .iter()
        .position(|ph| *ph == Phase::Hold)
        .expect("a hold");
    assert_eq!(env.points[0].posture, Some(trial.postures[held]));
    assert_eq!(env.points[0].target_point, Some(trial.target_point));
}

#[test]
fn the_envelope_does_not_depend_on_the_thread_count() {
    let s = scenario();
    let grid = small_grid();
    let many = envelope(&s, &grid);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool")
        .install(|| envelope(&s, &grid));
    assert_eq!(many, one);
}

#[test]
fn nothing_uncomputed_is_a_number_and_the_table_has_its_columns() {
    // Elevation 90° straight up at 50 % and, straight behind at seat height, a line no point
    // of which is within reach (d_max 0): every kind of status.
    let grid = EnvelopeGrid {
        azimuth: GridAxis::new(75.0, 180.0, 15.0),
        elevation: GridAxis::new(0.0, 90.0, 15.0),
        distance: GridAxis::new(50.0, 100.0, 10.0),
    };
    let env = envelope(&Scenario::default(), &grid);
    let (_, _, unreachable) = env.counts();
    assert!(unreachable > 0, "{:?}", env.counts());
    let csv = envelope_csv(&env);
    assert!(!csv.to_lowercase().contains("nan") && !csv.contains("inf"));
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(ENVELOPE_COLUMNS.join(",").as_str()));
    let status = ENVELOPE_COLUMNS
        .iter()
        .position(|c| *c == "status")
        .expect("a column");
    let effort = ENVELOPE_COLUMNS
        .iter()
        .position(|c| *c == "effort_eq7")
        .expect("a column");
    let nmfp = ENVELOPE_COLUMNS
        .iter()
        .position(|c| *c == "max_nmfp")
        .expect("a column");
    let mut n = 0;
    for line in lines {
        // No quoted cell here holds a comma, so a plain split is the table's cells.
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), ENVELOPE_COLUMNS.len(), "{line}");
        match cells[status] {
            "unreachable" => assert!(cells[effort].is_empty() && cells[nmfp].is_empty()),
            "not_solved" => assert!(!cells[effort].is_empty() && cells[nmfp].is_empty()),
            "solved" => assert!(cells[nmfp].parse::<f64>().is_ok_and(|v| v.is_finite())),
            other => panic!("status {other}"),
        }
        n += 1;
    }
    assert_eq!(n, grid.len());
    for p in &env.points {
        for m in Measure::ALL {
            assert!(p.value(m).is_none_or(f64::is_finite));
        }
    }
}

#[test]
fn a_cancelled_envelope_says_so() {
    let s = scenario();
    let progress = EnvelopeProgress::new();
    progress.cancel();
    let r = compute_envelope(
        &s.trial().expect("trial"),
        &ModelAsset::default_asset().expect("asset"),
        &EnvelopeGrid::default(),
        &s.solve_options(),
        &progress,
    );
    assert!(matches!(r, Err(EnvelopeError::Cancelled)), "{r:?}");
    assert_eq!(progress.done(), 0);
}

#[test]
fn the_static_posture_source_is_what_the_points_solve() {
    // The envelope's points are static holds (no inertial terms) whatever the template says.
    let mut s = scenario();
    s.dynamic = true;
    let grid = EnvelopeGrid {
        azimuth: GridAxis::new(0.0, 0.0, 15.0),
        elevation: GridAxis::new(30.0, 30.0, 15.0),
        distance: GridAxis::new(80.0, 80.0, 10.0),
    };
    let a = envelope(&s, &grid);
    s.dynamic = false;
    let b = envelope(&s, &grid);
    assert_eq!(a, b);
    let p = &a.points[0];
    let t = Trial::static_posture(s.subject.clone(), p.posture.expect("posture"), s.load);
    assert!(matches!(t.source, MotionSource::Posture(_)) && !t.dynamic);
}

#[test]
fn the_command_writes_the_table_and_refuses_bad_input() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-envelope-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("tmp");
    let out = dir.join("map.csv");
    let run = |args: &[&str]| {
        bin()
            .arg("envelope")
            .args(args)
            .output()
            .expect("run shoulderlab")
    };
    let small = [
        "--azimuth",
        "0:90:45",
        "--elevation",
        "0:60:30",
        "--distance",
        "60:80:20",
    ];
    let o = run(&[
        &small[..],
        &[
            "--out",
            out.to_str().expect("a UTF-8 path"),
            "--load",
            "1kg",
        ],
    ]
    .concat());
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(1),
        "{o:?}"
    );
    assert!(stdout.contains("18 points"), "{stdout}");
    let text = std::fs::read_to_string(&out).expect("table");
    assert_eq!(text.lines().count(), 19);
    // Not over an existing file without --force.
    let o = run(&[&small[..], &["--out", out.to_str().expect("a UTF-8 path")]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read_to_string(&out).expect("kept"), text);
    for (args, needle) in [
        (vec!["--azimuth", "0:90"], "azimuth"),
        (vec!["--distance", "40:140:10"], "distance"),
        (vec!["--measure", "comfort"], "effort-eq7"),
        (vec!["--hand-force", "1e9,0,0"], "--allow-implausible"),
        (
            vec!["--theta", "7"],
            "--theta 7: outside the accepted range, above 0 to 1",
        ),
    ] {
        let o = run(&[
            &args[..],
            &["--out", dir.join("x.csv").to_str().expect("a UTF-8 path")],
        ]
        .concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!dir.join("x.csv").exists());
    }
}

#[test]
fn computed_a_few_lines_at_a_time_it_is_the_same_envelope() {
    use shoulderlab::envelope::{compute_lines, envelope_of};
    let s = scenario();
    let grid = small_grid();
    let whole = envelope(&s, &grid);
    let template = s.trial().expect("trial");
    let asset = ModelAsset::default_asset().expect("asset");
    let lines = grid.dims()[0] * grid.dims()[1];
    let mut points = Vec::new();
    for start in (0..lines).step_by(5) {
        points.extend(
            compute_lines(
                &template,
                &asset,
                &grid,
                &s.solve_options(),
                start..(start + 5).min(lines),
                &EnvelopeProgress::new(),
            )
            .expect("lines"),
        );
    }
    assert_eq!(envelope_of(&template, grid, points), whole);
}

#[test]
fn a_recomputed_envelope_equals_a_fresh_one_to_the_solver_tolerance() {
    use shoulderlab::envelope::EnvelopeCache;
    let s = scenario();
    let grid = small_grid();
    let asset = ModelAsset::default_asset().expect("asset");
    let options = s.solve_options();
    let mut cache = EnvelopeCache::new();
    let first = cache
        .compute(
            &s.trial().expect("trial"),
            &asset,
            &grid,
            &options,
            &EnvelopeProgress::new(),
        )
        .expect("first");
    // A fresh cache is the one-by-one holds (the test above): here, the same as compute_envelope.
    assert_eq!(first, envelope(&s, &grid));
    // Another load and ϑ: the kept stages, each hold warm-started from its last solution.
    let mut t = s.trial().expect("trial");
    t.load = Load::Kg(2.5);
    t.params.stability_multiplier = 0.7;
    let again = cache
        .compute(&t, &asset, &grid, &options, &EnvelopeProgress::new())
        .expect("again");
    let fresh =
        compute_envelope(&t, &asset, &grid, &options, &EnvelopeProgress::new()).expect("fresh");
    assert_eq!(again.points.len(), fresh.points.len());
    for (a, f) in again.points.iter().zip(&fresh.points) {
        assert_eq!(
            (a.status, a.posture, a.load_kg),
            (f.status, f.posture, f.load_kg)
        );
        assert_eq!(a.shoulder_torque_nm, f.shoulder_torque_nm);
        let close = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) => (x - y).abs() <= 1e-6 * (1.0 + y.abs()),
            (None, None) => true,
            _ => false,
        };
        assert!(
            close(a.max_nmfp, f.max_nmfp),
            "{:?} {:?}",
            a.max_nmfp,
            f.max_nmfp
        );
        assert!(close(a.gh_contact_n, f.gh_contact_n));
        assert!(close(a.stability_margin, f.stability_margin));
    }
}

#[test]
fn percent_capable_falls_as_the_load_grows() {
    use shoulderlab::pipeline::{CapablePopulation, PopulationSpec};
    let s = scenario();
    let asset = ModelAsset::default_asset().expect("asset");
    let template = s.trial().expect("trial");
    let model = Pipeline::with_asset(template.clone(), asset.clone()).expect("pipeline");
    let target = Target {
        azimuth_deg: 0.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let hold = hold_posture(model.model(), &target).expect("reachable");
    let spec = PopulationSpec {
        n: 20,
        ..PopulationSpec::default()
    };
    let pop = CapablePopulation::new(&asset, &template, spec);
    let mut last = (100.0, 100.0);
    for kg in [0.0, 4.0, 12.0] {
        let mut t = template.clone();
        t.load = Load::Kg(kg);
        let pc = pop
            .percent_capable(&hold.posture, &t, &s.solve_options())
            .expect("capable");
        assert_eq!(pc.female.subjects + pc.female.excluded, 20);
        assert_eq!(pc.male.subjects + pc.male.excluded, 20);
        assert!(pc.female.subjects >= 15 && pc.male.subjects >= 15, "{pc:?}");
        let now = (
            pc.female.percent().expect("female"),
            pc.male.percent().expect("male"),
        );
        assert!(
            now.0 <= last.0 && now.1 <= last.1,
            "{kg} kg: {now:?} after {last:?}"
        );
        last = now;
    }
    // Not everyone holds 12 kg at 85 % of reach with the arm forward.
    assert!(last.0 < 100.0 && last.1 < 100.0, "{last:?}");
}

/// Percent capable as an envelope measure (docs/model.md §8.1, D76): each posed point's share
/// is percent capable of its hold posture on its own, the measure the lower sex's, the table's
/// columns filled; without it asked for, nothing.
#[test]
fn percent_capable_on_the_envelope_is_each_points_own() {
    use shoulderlab::envelope::EnvelopeCache;
    use shoulderlab::pipeline::{percent_capable, PopulationSpec};
    let s = Scenario {
        load: Load::Kg(4.0),
        ..scenario()
    };
    let grid = EnvelopeGrid {
        azimuth: GridAxis::new(0.0, 90.0, 90.0),
        elevation: GridAxis::new(0.0, 60.0, 60.0),
        distance: GridAxis::new(70.0, 100.0, 30.0),
    };
    let asset = ModelAsset::default_asset().expect("asset");
    let template = s.trial().expect("trial");
    let spec = PopulationSpec {
        n: 8,
        ..PopulationSpec::default()
    };
    let mut cache = EnvelopeCache::new();
    cache.set_capable(Some(spec));
    let env = cache
        .compute(
            &template,
            &asset,
            &grid,
            &s.solve_options(),
            &EnvelopeProgress::new(),
        )
        .expect("envelope");
    let plain = envelope(&s, &grid);
    let mut posed = 0;
    for (p, q) in env.points.iter().zip(&plain.points) {
        // The other measures are those of the envelope without it.
        assert_eq!(
            (p.status, p.max_nmfp, p.effort_eq7),
            (q.status, q.max_nmfp, q.effort_eq7)
        );
        assert!(q.capable.is_none() && q.value(Measure::Capable).is_none());
        match p.posture {
            None => assert!(p.capable.is_none()),
            Some(posture) => {
                posed += 1;
                let own = percent_capable(&asset, &posture, &template, &spec, &s.solve_options())
                    .expect("capable");
                let c = p.capable.expect("computed");
                assert_eq!(
                    (
                        c.female.capable,
                        c.female.subjects,
                        c.male.capable,
                        c.male.subjects
                    ),
                    (
                        own.female.capable,
                        own.female.subjects,
                        own.male.capable,
                        own.male.subjects
                    )
                );
                let lower = c
                    .female
                    .percent()
                    .expect("women")
                    .min(c.male.percent().expect("men"));
                assert_eq!(p.value(Measure::Capable), Some(lower));
            }
        }
    }
    assert!(posed >= 4, "{:?}", env.counts());
    assert!(!Measure::Capable.larger_is_worse() && Measure::Capable.needs_population());
    let csv = envelope_csv(&env);
    let col = |name: &str| {
        ENVELOPE_COLUMNS
            .iter()
            .position(|c| *c == name)
            .expect("column")
    };
    let (female, male) = (col("capable_female_pct"), col("capable_male_pct"));
    for (line, p) in csv.lines().skip(1).zip(&env.points) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[female].is_empty(), p.posture.is_none(), "{line}");
        assert_eq!(cells[male].is_empty(), p.posture.is_none(), "{line}");
    }
}

/// Coarse to fine (the app's order, D77): lines asked for in any order are the envelope's.
#[test]
fn lines_in_any_order_are_the_envelopes() {
    use shoulderlab::envelope::EnvelopeCache;
    let s = scenario();
    let grid = small_grid();
    let whole = envelope(&s, &grid);
    let asset = ModelAsset::default_asset().expect("asset");
    let [na, ne, nd] = grid.dims();
    let order: Vec<usize> = (0..na * ne)
        .rev()
        .step_by(2)
        .chain((0..na * ne).rev())
        .collect();
    let lines = EnvelopeCache::new()
        .compute_line_list(
            &s.trial().expect("trial"),
            &asset,
            &grid,
            &s.solve_options(),
            &order,
            &EnvelopeProgress::new(),
        )
        .expect("lines");
    assert_eq!(lines.len(), na * ne, "each line once");
    for (n, points) in lines {
        assert_eq!(points[..], whole.points[n * nd..(n + 1) * nd], "line {n}");
    }
}
