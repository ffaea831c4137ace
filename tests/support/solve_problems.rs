//! Seeded random force problems for tests/solve.rs and benches/solve.rs (no RNG crate needed).

#![allow(dead_code)]

use nalgebra::{DMatrix, DVector};
use shoulderlab::solve::{ForceProblem, Objective};

/// SplitMix64: small, seeded, reproducible on every platform.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform integer in [lo, hi] inclusive.
    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u64() % (hi - lo + 1) as u64) as usize
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.unit().max(1e-300);
        let u2 = self.unit();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// A small random cubic-stress problem, feasible by construction (`b = a x*` with `x*` in the
/// box): n = 6–12 muscles with PCSA 1–25 cm² and bounds [0, 88·PCSA] (some unbounded above),
/// m = 2–4 rows with moment-arm-like coefficients, plus (every other seed) one free unpenalised
/// unknown in row 0, like a joint contact force.
pub fn small_problem(seed: u64, objective_power: u32) -> (ForceProblem, DVector<f64>) {
    let mut rng = Rng::new(seed);
    let n_mus = rng.int(6, 12);
    let m = rng.int(2, 4);
    let with_free = seed % 2 == 1;
    let n = n_mus + usize::from(with_free);
    let pcsa: Vec<f64> = (0..n_mus).map(|_| rng.range(1.0, 25.0)).collect();
    let mut a = DMatrix::from_fn(m, n, |_, _| 0.05 * rng.normal());
    if with_free {
        for k in 0..m {
            a[(k, n - 1)] = if k == 0 { 1.0 } else { 0.0 };
        }
    }
    let mut lower = vec![0.0; n];
    let mut upper: Vec<f64> = pcsa
        .iter()
        .map(|p| {
            if rng.unit() < 0.25 {
                f64::INFINITY
            } else {
                88.0 * p
            }
        })
        .collect();
    if with_free {
        lower[n - 1] = f64::NEG_INFINITY;
        upper.push(f64::INFINITY);
    }
    let x_star = DVector::from_fn(n, |j, _| {
        if j < n_mus {
            if rng.unit() < 0.3 {
                0.0
            } else {
                rng.range(0.0, 0.4) * 88.0 * pcsa[j]
            }
        } else {
            rng.range(-300.0, 300.0)
        }
    });
    let b = &a * &x_star;
    let weights: Vec<(usize, f64)> = (0..n_mus).map(|j| (j, 1.0 / pcsa[j])).collect();
    let objective = match objective_power {
        3 => Objective::CubicStress { weights },
        _ => Objective::SquaredStress { weights },
    };
    (
        ForceProblem {
            a,
            b,
            lower,
            upper,
            objective,
        },
        x_star,
    )
}

/// A random 22 × 60 problem shaped like the shoulder system of docs/model.md §5: unknowns 0–37
/// muscles (cubic stress, bounds [0, 88·PCSA], PCSA 1–25 cm²), 38–40 ligaments (fixed 0),
/// 41–49 GH/AC/SC contact components (free), 50–51 scapulothoracic (≥ 0), 52–59 stability
/// coefficients (≥ 0). Rows: 0 elbow, 1–3/4–6 humerus force/torque, 7–9/10–12 scapula,
/// 13–15/16–18 clavicle, 19–21 GH stability. Feasible by construction (`b = a x*`).
pub fn shoulder_shaped(seed: u64) -> ForceProblem {
    let mut rng = Rng::new(seed);
    let (m, n) = (22, 60);
    let mut a = DMatrix::zeros(m, n);
    let pcsa: Vec<f64> = (0..38).map(|_| rng.range(1.0, 25.0)).collect();
    // Muscles: each spans some bodies; force rows get unit-direction components, torque rows
    // moment arms of a few cm.
    for j in 0..38 {
        let dir = [rng.normal(), rng.normal(), rng.normal()];
        let norm = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        if j >= 31 {
            a[(0, j)] = 0.03 * rng.normal();
        }
        for body in 0..3 {
            if j >= 34 && body > 0 {
                continue;
            }
            if rng.unit() < 0.5 || (j < 34 && body == 0 && j % 3 == 0) {
                let sign = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
                for c in 0..3 {
                    a[(1 + 6 * body + c, j)] = sign * dir[c] / norm;
                    a[(4 + 6 * body + c, j)] = 0.03 * rng.normal();
                }
            }
        }
    }
    // Contact forces: GH on humerus (+) and scapula (−), AC on scapula (+) and clavicle (−),
    // SC on clavicle (+). Their moments about each body's reference point are small.
    let contact = |a: &mut DMatrix<f64>, rng: &mut Rng, col0: usize, body: usize, sign: f64| {
        for c in 0..3 {
            a[(1 + 6 * body + c, col0 + c)] = sign;
            for r in 0..3 {
                a[(4 + 6 * body + r, col0 + c)] = 0.01 * rng.normal();
            }
        }
    };
    contact(&mut a, &mut rng, 41, 0, 1.0);
    contact(&mut a, &mut rng, 41, 1, -1.0);
    contact(&mut a, &mut rng, 44, 1, 1.0);
    contact(&mut a, &mut rng, 44, 2, -1.0);
    contact(&mut a, &mut rng, 47, 2, 1.0);
    for c in 0..3 {
        a[(19 + c, 41 + c)] = 1.0;
    }
    // Scapulothoracic contacts on the scapula.
    for j in 50..52 {
        for c in 0..3 {
            a[(7 + c, j)] = rng.normal();
            a[(10 + c, j)] = 0.05 * rng.normal();
        }
    }
    // Stability: J_gh − Σ c_i S_i = 0, S_i = n_g + ϑ r_i d_i.
    let ratios = [0.51, 0.33, 0.29, 0.40, 0.56, 0.43, 0.30, 0.35];
    for (i, r) in ratios.iter().enumerate() {
        let ang = std::f64::consts::FRAC_PI_4 * i as f64;
        let s = [0.8 * r * ang.cos(), 0.8 * r * ang.sin(), 1.0];
        for c in 0..3 {
            a[(19 + c, 52 + i)] = -s[c];
        }
    }
    let mut lower = vec![0.0; n];
    let mut upper = vec![f64::INFINITY; n];
    for j in 0..38 {
        upper[j] = 88.0 * pcsa[j];
    }
    for u in upper.iter_mut().take(41).skip(38) {
        *u = 0.0; // ligaments, inactive (docs/model.md §4.6)
    }
    for l in lower.iter_mut().take(50).skip(41) {
        *l = f64::NEG_INFINITY;
    }
    let mut x_star = DVector::zeros(n);
    for j in 0..38 {
        x_star[j] = if rng.unit() < 0.3 {
            0.0
        } else {
            rng.range(0.0, 0.25) * upper[j]
        };
    }
    for j in 41..50 {
        x_star[j] = rng.range(-600.0, 600.0);
    }
    for j in 50..60 {
        x_star[j] = rng.range(0.0, 200.0);
    }
    let b = &a * &x_star;
    let weights = (0..38).map(|j| (j, 1.0 / pcsa[j])).collect();
    ForceProblem {
        a,
        b,
        lower,
        upper,
        objective: Objective::CubicStress { weights },
    }
}
