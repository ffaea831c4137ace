//! Effort prediction (docs/model.md §6): eqs 7 and 8 against hand-computed values, least-squares
//! fits and stepwise selection on synthetic ratings, and bad ratings files.

use shoulderlab::effort::{
    effort_eq7, effort_eq8, eq8_terms, fit_effort, fit_effort_file, fit_effort_with, fit_terms,
    parse_ratings_csv, read_ratings_csv, BorgEffort, EffortError, EffortInputs, FitError,
    FitOptions, PredictorColumn, RatingsTable, StepAction, Term, EQ8_INTERCEPT,
};

/// SplitMix64: a small seeded generator, so the synthetic ratings are the same on every run.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

// ───────────────────────────── eqs 7 and 8 ─────────────────────────────

#[test]
fn eq8_reproduces_hand_computed_conditions() {
    // Condition 1 (Table 2.1 mean male, target 60 cm high, 45°, 85 % reach, τn = 0.20):
    //   7.2
    //   + 18.1 · 0.20          =  3.62
    //   + 0.1  · 52.3          =  5.23
    //   − 8.6  · 1.82          = −15.652
    //   + 0.014 · 60           =  0.84
    //   + 0.001 · (60 − 41)²   =  0.001 · 361  = 0.361
    //   + 0.005 · 45           =  0.225
    //   + 0.0001 · (45 − 55)²  =  0.0001 · 100 = 0.01
    //   + 0.016 · 85           =  1.36
    //   = 7.2 + 3.62 + 5.23 − 15.652 + 0.84 + 0.361 + 0.225 + 0.01 + 1.36 = 3.194
    let c1 = EffortInputs {
        tau_n: 0.20,
        strength_nm: 52.3,
        stature_m: 1.82,
        elevation_cm: 60.0,
        azimuth_deg: 45.0,
        distance_pct: 85.0,
    };
    assert!(close(effort_eq8(&c1), 3.194, 1e-12), "{}", effort_eq8(&c1));

    // Condition 2 (Table 2.1 mean female, 100 cm high, 90°, 60 % reach, τn = 0.35):
    //   7.2 + 18.1·0.35 (6.335) + 0.1·30 (3.0) − 8.6·1.635 (14.061) + 0.014·100 (1.4)
    //   + 0.001·59² (3.481) + 0.005·90 (0.45) + 0.0001·35² (0.1225) + 0.016·60 (0.96)
    //   = 13.535 + 3.0 − 14.061 + 1.4 + 3.481 + 0.45 + 0.1225 + 0.96 = 8.8875
    let c2 = EffortInputs {
        tau_n: 0.35,
        strength_nm: 30.0,
        stature_m: 1.635,
        elevation_cm: 100.0,
        azimuth_deg: 90.0,
        distance_pct: 60.0,
    };
    assert!(close(effort_eq8(&c2), 8.8875, 1e-12), "{}", effort_eq8(&c2));

    // Condition 3 (a light, low reach across the body: 20 cm high, −30°, 60 %, τn = 0.05,
    // τS 45 N·m, S 1.75 m):
    //   7.2 + 0.905 + 4.5 − 15.05 + 0.28 + 0.001·(−21)² (0.441) + 0.005·(−30) (−0.15)
    //   + 0.0001·(−85)² (0.7225) + 0.96
    //   = 8.105 + 4.5 − 15.05 + 0.28 + 0.441 − 0.15 + 0.7225 + 0.96 = −0.1915
    // Below the scale: eq 8 returns it raw; BorgEffort clamps to 0 and says so.
    let c3 = EffortInputs {
        tau_n: 0.05,
        strength_nm: 45.0,
        stature_m: 1.75,
        elevation_cm: 20.0,
        azimuth_deg: -30.0,
        distance_pct: 60.0,
    };
    let e3 = effort_eq8(&c3);
    assert!(close(e3, -0.1915, 1e-12), "{e3}");
    let b = BorgEffort::from_raw(e3);
    assert_eq!(b.value, 0.0);
    assert!(b.clamped);
    assert_eq!(b.raw, e3);
}

#[test]
fn eq7_reproduces_hand_computed_values() {
    // 15.0 · 0.20 = 3.0; 15.0 · 0.35 = 5.25; 15.0 · 0.05 = 0.75; 15.0 · 0.80 = 12.0.
    assert!(close(effort_eq7(0.20), 3.0, 1e-12));
    assert!(close(effort_eq7(0.35), 5.25, 1e-12));
    assert!(close(effort_eq7(0.05), 0.75, 1e-12));
    let high = effort_eq7(0.80);
    assert!(close(high, 12.0, 1e-12));
    // 12 is above the CR-10 scale: not clamped by eq 7, clamped (and reported) on request.
    let b = BorgEffort::from_raw(high);
    assert_eq!((b.value, b.clamped), (10.0, true));
    assert!(!BorgEffort::from_raw(5.25).clamped);
}

#[test]
fn eq8_terms_match_eq8() {
    // The term table used by the eq 8 fit gives the same value as effort_eq8.
    let x = EffortInputs {
        tau_n: 0.3,
        strength_nm: 40.0,
        stature_m: 1.7,
        elevation_cm: 80.0,
        azimuth_deg: 120.0,
        distance_pct: 85.0,
    };
    let table = table_from_inputs(&[x], &[0.0]);
    let sum: f64 = EQ8_INTERCEPT
        + eq8_terms()
            .iter()
            .map(|(t, b)| b * t.values(&table).expect("column")[0])
            .sum::<f64>();
    assert!(close(sum, effort_eq8(&x), 1e-12));
}

// ───────────────────────────── fits ─────────────────────────────

const EQ8_COLUMNS: [&str; 6] = [
    "tau_n",
    "strength_nm",
    "stature_m",
    "elevation_cm",
    "azimuth_deg",
    "distance_pct",
];

/// A ratings table (bypasses `RatingsTable::new`'s row minimum for the one-row helper use).
fn table_from_inputs(xs: &[EffortInputs], effort: &[f64]) -> RatingsTable {
    let get = |x: &EffortInputs, c: &str| match c {
        "tau_n" => x.tau_n,
        "strength_nm" => x.strength_nm,
        "stature_m" => x.stature_m,
        "elevation_cm" => x.elevation_cm,
        "azimuth_deg" => x.azimuth_deg,
        _ => x.distance_pct,
    };
    RatingsTable {
        source: "synthetic".into(),
        effort: effort.to_vec(),
        subject: None,
        columns: EQ8_COLUMNS
            .iter()
            .map(|c| PredictorColumn {
                name: c.to_string(),
                values: xs.iter().map(|x| get(x, c)).collect(),
            })
            .collect(),
    }
}

/// Trials over the study's grid (5 azimuths × 3 elevations × 2 distances) for 4 subjects, with
/// τn drawn at random: 120 rows.
fn synthetic_inputs(rng: &mut Rng) -> Vec<EffortInputs> {
    let subjects = [(52.3, 1.82), (30.0, 1.635), (45.0, 1.75), (38.0, 1.70)];
    let mut xs = Vec::new();
    for (strength_nm, stature_m) in subjects {
        for azimuth_deg in [-30.0, 0.0, 45.0, 90.0, 120.0] {
            for elevation_cm in [20.0, 60.0, 100.0] {
                for distance_pct in [60.0, 85.0] {
                    xs.push(EffortInputs {
                        tau_n: rng.range(0.05, 0.5),
                        strength_nm,
                        stature_m,
                        elevation_cm: elevation_cm + rng.range(-5.0, 5.0),
                        azimuth_deg,
                        distance_pct,
                    });
                }
            }
        }
    }
    xs
}

#[test]
fn eq8_fit_recovers_coefficients_from_noise_free_data() {
    let mut rng = Rng(7);
    let xs = synthetic_inputs(&mut rng);
    let effort: Vec<f64> = xs.iter().map(effort_eq8).collect();
    let table = table_from_inputs(&xs, &effort);
    let report = fit_effort(&table);
    let fit = report.eq8.as_ref().expect("eq 8 fit");
    assert!(close(fit.r2, 1.0, 1e-10), "r² {}", fit.r2);
    let b0 = fit.coefficient("intercept").expect("intercept").estimate;
    assert!(close(b0, EQ8_INTERCEPT, 1e-7), "intercept {b0}");
    for (term, b) in eq8_terms() {
        let got = fit.coefficient(&term.to_string()).expect("term").estimate;
        assert!(
            close(got, b, 1e-8 * b.abs().max(1.0)),
            "{term}: {got} vs {b}"
        );
    }
    // Noise-free: the standard errors vanish.
    assert!(fit.coefficients.iter().all(|c| c.std_error < 1e-6));
}

#[test]
fn univariate_fits_recover_slope_and_intercept() {
    let mut rng = Rng(11);
    let xs = synthetic_inputs(&mut rng);
    // Through the origin: eq 7's form, slope 15.
    let table = table_from_inputs(
        &xs,
        &xs.iter().map(|x| effort_eq7(x.tau_n)).collect::<Vec<_>>(),
    );
    let report = fit_effort(&table);
    let origin = report.univariate_origin.as_ref().expect("origin fit");
    assert!(!origin.intercept);
    assert_eq!(origin.coefficients.len(), 1);
    assert!(close(origin.coefficients[0].estimate, 15.0, 1e-10));
    // With an intercept: effort = 1.5 + 12 τn.
    let table = table_from_inputs(
        &xs,
        &xs.iter().map(|x| 1.5 + 12.0 * x.tau_n).collect::<Vec<_>>(),
    );
    let fit = fit_effort(&table).univariate.expect("univariate");
    assert!(close(
        fit.coefficient("intercept").expect("b0").estimate,
        1.5,
        1e-10
    ));
    assert!(close(
        fit.coefficient("tau_n").expect("b1").estimate,
        12.0,
        1e-10
    ));
    assert!(close(fit.r2, 1.0, 1e-12));
}

#[test]
fn standard_errors_match_the_textbook_formula() {
    // effort = b0 + b1 x on x = 1..5, y = 2, 4, 5, 4, 5:
    // x̄ = 3, ȳ = 4, Sxx = 10, Sxy = (−2)(−2) + (−1)(0) + 0 + (1)(0) + (2)(1) = 6
    // b1 = 0.6, b0 = 4 − 0.6·3 = 2.2
    // fitted 2.8, 3.4, 4.0, 4.6, 5.2; residuals −0.8, 0.6, 1.0, −0.6, −0.2
    // rss = 0.64 + 0.36 + 1.0 + 0.36 + 0.04 = 2.4; σ² = 2.4 / 3 = 0.8
    // se(b1) = √(0.8 / 10) = √0.08; se(b0) = √(0.8 (1/5 + 9/10)) = √0.88
    // tss = 4 + 0 + 1 + 0 + 1 = 6; r² = 1 − 2.4/6 = 0.6; adj r² = 1 − 0.4·4/3 = 0.4666…
    let table = RatingsTable::new(
        "tiny",
        vec![2.0, 4.0, 5.0, 4.0, 5.0],
        None,
        vec![PredictorColumn {
            name: "x".into(),
            values: vec![1.0, 2.0, 3.0, 4.0, 5.0],
        }],
    )
    .expect("table");
    let fit = fit_terms(&table, "x", &[Term::column("x")], true).expect("fit");
    let b0 = fit.coefficient("intercept").expect("b0");
    let b1 = fit.coefficient("x").expect("b1");
    assert!(close(b1.estimate, 0.6, 1e-12) && close(b0.estimate, 2.2, 1e-12));
    assert!(close(b1.std_error, 0.08f64.sqrt(), 1e-12));
    assert!(close(b0.std_error, 0.88f64.sqrt(), 1e-12));
    assert!(close(fit.rss, 2.4, 1e-12));
    assert!(close(fit.r2, 0.6, 1e-12));
    assert!(close(fit.adj_r2, 1.0 - 0.4 * 4.0 / 3.0, 1e-12));
    assert_eq!(fit.df_resid, 3);
    // t = 0.6 / √0.08 = 2.1213; two-sided p with 3 df = 0.1240 (t tables).
    assert!(close(b1.p, 0.1240, 5e-4), "p {}", b1.p);
}

/// Ratings with noise: effort = 2 + 14 τn + 0.02 D + N(0, 0.3²), and four predictors that do
/// not enter the generating model (stature, elevation, azimuth, a random muscle column).
fn noisy_table(seed: u64) -> RatingsTable {
    let mut rng = Rng(seed);
    let n = 200;
    let mut cols: Vec<(&str, Vec<f64>)> = vec![
        ("tau_n", vec![]),
        ("distance_pct", vec![]),
        ("stature_m", vec![]),
        ("elevation_cm", vec![]),
        ("azimuth_deg", vec![]),
        ("nmfp_20_middle_deltoid", vec![]),
    ];
    let mut effort = Vec::new();
    for _ in 0..n {
        let tau = rng.range(0.05, 0.5);
        let d = if rng.uniform() < 0.5 { 60.0 } else { 85.0 };
        let vals = [
            tau,
            d,
            rng.range(1.55, 1.90),
            rng.range(10.0, 110.0),
            rng.range(-30.0, 120.0),
            rng.uniform(),
        ];
        for (c, v) in cols.iter_mut().zip(vals) {
            c.1.push(v);
        }
        effort.push(2.0 + 14.0 * tau + 0.02 * d + 0.3 * rng.normal());
    }
    RatingsTable::new(
        "noisy",
        effort,
        None,
        cols.into_iter()
            .map(|(name, values)| PredictorColumn {
                name: name.into(),
                values,
            })
            .collect(),
    )
    .expect("table")
}

#[test]
fn stepwise_picks_the_generating_terms_on_noisy_data() {
    let table = noisy_table(2024);
    // Chapter V thresholds: the generating terms enter first, with tiny p-values.
    let report = fit_effort(&table);
    let s = &report.stepwise;
    assert_eq!(s.steps[0].term, "tau_n");
    assert_eq!(s.steps[0].action, StepAction::Enter);
    assert_eq!(s.steps[1].term, "distance_pct");
    assert!(
        s.steps[0].p < 1e-10 && s.steps[1].p < 1e-6,
        "{:?}",
        &s.steps[..2]
    );
    assert!(s.selected.contains(&"tau_n".to_string()));
    assert!(s.selected.contains(&"distance_pct".to_string()));
    // With p = 0.25 a pure-noise term enters with probability ~0.25; with strict thresholds
    // the selection is exactly the generating set (this seed).
    let strict = FitOptions {
        p_enter: 0.01,
        p_remove: 0.01,
        ..FitOptions::default()
    };
    let s = fit_effort_with(&table, &strict).stepwise;
    assert_eq!(
        s.selected,
        vec!["tau_n".to_string(), "distance_pct".to_string()]
    );
    let fit = s.fit.expect("final fit");
    let b = |t: &str| fit.coefficient(t).expect("coefficient").estimate;
    assert!(close(b("tau_n"), 14.0, 0.5), "{}", b("tau_n"));
    assert!(
        close(b("distance_pct"), 0.02, 0.006),
        "{}",
        b("distance_pct")
    );
    assert!(close(b("intercept"), 2.0, 0.5), "{}", b("intercept"));
    // Centred squares of eq 8 are offered as candidates.
    assert!(fit_effort(&table)
        .stepwise
        .candidates
        .contains(&"(azimuth_deg - 55)^2".to_string()));
}

#[test]
fn stepwise_removes_a_term_that_later_terms_make_redundant() {
    // y = x2 + x3 + e (e small); x1 = x2 + x3 + u with u orthogonal to 1, x2, x3 and e. x1
    // correlates best with y, so it enters first; once x2 and x3 are in, x1's partial
    // correlation with y is exactly 0 (F = 0, p = 1) and the backward step removes it.
    let mut rng = Rng(99);
    let n = 60;
    let x2: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let x3: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let e: Vec<f64> = (0..n).map(|_| 0.05 * rng.normal()).collect();
    let mut u: Vec<f64> = (0..n).map(|_| 0.3 * rng.normal()).collect();
    // Gram–Schmidt: an orthogonal basis of span(1, x2, x3, e), then u minus its projection.
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for v in [vec![1.0; n], x2.clone(), x3.clone(), e.clone()] {
        let mut w = v;
        for b in &basis {
            let k = dot(&w, b) / dot(b, b);
            w.iter_mut().zip(b).for_each(|(wi, bi)| *wi -= k * bi);
        }
        basis.push(w);
    }
    for b in &basis {
        let k = dot(&u, b) / dot(b, b);
        u.iter_mut().zip(b).for_each(|(ui, bi)| *ui -= k * bi);
    }
    let x1: Vec<f64> = (0..n).map(|i| x2[i] + x3[i] + u[i]).collect();
    let y: Vec<f64> = (0..n).map(|i| x2[i] + x3[i] + e[i]).collect();
    let col = |name: &str, values: Vec<f64>| PredictorColumn {
        name: name.into(),
        values,
    };
    let table = RatingsTable::new(
        "redundant",
        y,
        None,
        vec![col("x1", x1), col("x2", x2), col("x3", x3)],
    )
    .expect("table");
    let s = fit_effort(&table).stepwise;
    assert_eq!(s.steps[0].term, "x1", "{:?}", s.steps);
    let removal = s
        .steps
        .iter()
        .find(|st| st.action == StepAction::Remove)
        .unwrap_or_else(|| panic!("no removal: {:?}", s.steps));
    assert_eq!(removal.term, "x1");
    assert!(removal.p > 0.99, "{removal:?}");
    let mut sel = s.selected.clone();
    sel.sort();
    assert_eq!(sel, vec!["x2".to_string(), "x3".to_string()]);
}

#[test]
fn models_that_cannot_be_fitted_say_why() {
    // 5 rows: the univariate fits work, the eq 8 set (9 parameters) does not.
    let text = "effort,tau_n,strength_nm,stature_m,elevation_cm,azimuth_deg,distance_pct\n\
                1,0.1,50,1.8,20,0,60\n2,0.2,50,1.8,60,45,85\n3,0.3,30,1.6,100,90,60\n\
                4,0.35,30,1.6,20,120,85\n5,0.4,40,1.7,60,-30,60\n";
    let table = parse_ratings_csv(text, "five.csv").expect("table");
    let r = fit_effort(&table);
    assert!(r.univariate.is_ok());
    assert_eq!(r.eq8, Err(FitError::TooFewRows { rows: 5, params: 9 }));
    // A table without the eq 8 columns: the eq 8 fit names the missing column.
    let text = "effort,total_force\n1,100\n2,210\n3,290\n4,420\n";
    let r = fit_effort(&parse_ratings_csv(text, "force.csv").expect("table"));
    assert_eq!(
        r.univariate,
        Err(FitError::MissingColumn {
            column: "tau_n".into()
        })
    );
    assert_eq!(r.stepwise.selected, vec!["total_force".to_string()]);
    // A constant column is singular.
    let text = "effort,tau_n,c\n1,0.1,5\n2,0.2,5\n3,0.3,5\n4,0.5,5\n";
    let table = parse_ratings_csv(text, "const.csv").expect("table");
    let fit = fit_terms(
        &table,
        "c",
        &[Term::column("tau_n"), Term::column("c")],
        true,
    );
    assert!(
        matches!(fit, Err(FitError::Singular { ref term }) if term == "c"),
        "{fit:?}"
    );
    // A table built by hand with a short column is refused, not a panic.
    let mut short = table.clone();
    short.columns[0].values.pop();
    assert!(matches!(
        fit_terms(&short, "short", &[Term::column("tau_n")], true),
        Err(FitError::ColumnLength {
            rows: 3,
            expected: 4,
            ..
        })
    ));
    assert!(fit_effort(&short)
        .stepwise
        .skipped
        .iter()
        .any(|(t, _)| t == "tau_n"));
    // The report prints, and says it is a fixed-effects fit.
    let shown = fit_effort(&table).to_string();
    assert!(shown.contains("fixed effects"), "{shown}");
    assert!(shown.contains("(c) mixed stepwise"), "{shown}");
}

// ───────────────────────────── ratings files ─────────────────────────────

#[test]
fn ratings_csv_reads_labels_and_predictors() {
    let text = "# rated trials\nsubject,trial,effort,tau_n,total_force\n\
                s01,t1,2.5,0.1,100\n\ns01,t2,4.0,0.2,200\ns02,t1,6.0,0.4,390\n";
    let t = parse_ratings_csv(text, "r.csv").expect("table");
    assert_eq!(t.n_rows(), 3);
    assert_eq!(t.effort, vec![2.5, 4.0, 6.0]);
    assert_eq!(t.n_subjects(), 2);
    assert_eq!(t.column("total_force"), Some(&[100.0, 200.0, 390.0][..]));
    assert_eq!(t.columns.len(), 2);
}

fn parse_err(text: &str) -> EffortError {
    parse_ratings_csv(text, "bad.csv").expect_err("should fail")
}

#[test]
fn bad_ratings_files_give_clear_errors() {
    // Missing `effort`.
    let e = parse_err("rating,tau_n\n1,0.1\n2,0.2\n3,0.3\n");
    assert!(
        matches!(e, EffortError::MissingColumn { ref column, line: 1, .. } if column == "effort")
    );
    assert!(e.to_string().contains("bad.csv, line 1"), "{e}");
    // No predictor.
    let e = parse_err("subject,effort\ns1,1\ns1,2\ns1,3\n");
    assert!(matches!(e, EffortError::NoPredictor { .. }), "{e}");
    // NaN cell: names line and column.
    let e = parse_err("effort,tau_n\n1,0.1\n2,NaN\n3,0.3\n");
    assert!(
        matches!(e, EffortError::Number { line: 3, column: 2, ref field, .. } if field == "tau_n"),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.contains("bad.csv, line 3, column 2 (tau_n)") && msg.contains("NaN"),
        "{msg}"
    );
    // Non-numeric and empty cells.
    let e = parse_err("effort,tau_n\n1,0.1\nhigh,0.2\n3,0.3\n");
    assert!(
        matches!(
            e,
            EffortError::Number {
                line: 3,
                column: 1,
                ..
            }
        ),
        "{e:?}"
    );
    let e = parse_err("effort,tau_n\n1,0.1\n2,\n3,0.3\n");
    assert!(
        matches!(
            e,
            EffortError::Number {
                line: 3,
                column: 2,
                ..
            }
        ),
        "{e:?}"
    );
    // Wrong number of cells.
    let e = parse_err("effort,tau_n\n1,0.1\n2,0.2,7\n3,0.3\n");
    assert!(matches!(e, EffortError::Format { line: 3, .. }), "{e:?}");
    // Fewer rows than the smallest model's parameters + 1.
    let e = parse_err("effort,tau_n\n1,0.1\n2,0.2\n");
    assert!(
        matches!(
            e,
            EffortError::TooFewRows {
                rows: 2,
                needed: 3,
                ..
            }
        ),
        "{e:?}"
    );
    // Duplicate column and empty file.
    let e = parse_err("effort,tau_n,tau_n\n1,0.1,0.1\n");
    assert!(e.to_string().contains("appears twice"), "{e}");
    let e = parse_err("# only a comment\n");
    assert!(matches!(e, EffortError::Format { .. }), "{e:?}");
    // A file that is not there names the path.
    let e =
        read_ratings_csv(std::path::Path::new("/nonexistent/ratings.csv")).expect_err("no file");
    assert!(e.to_string().contains("/nonexistent/ratings.csv"), "{e}");
}

#[test]
fn ratings_csv_from_a_file() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-effort-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("ratings.csv");
    std::fs::write(&path, "effort,tau_n\n1.5,0.1\n3.0,0.2\n4.5,0.3\n6.1,0.4\n").expect("write");
    let t = read_ratings_csv(&path).expect("read");
    assert_eq!(t.n_rows(), 4);
    assert_eq!(t.source, path.display().to_string());
    let report = fit_effort_file(&path).expect("report");
    assert_eq!(report.n, 4);
    assert!(report.to_string().contains("no subject column"));
    let _ = std::fs::remove_dir_all(&dir);
}
