//! Scratch: compare the fast solver with Clarabel on one trial.
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::Target;
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::{solve_with, FastSolver, SolveOptions};
use std::time::Instant;

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (az, el, dist, load, theta) = if args.len() == 5 {
        (args[0], args[1], args[2], args[3], args[4])
    } else {
        (0.0, 35.0, 85.0, 25.0, 1.0)
    };
    let mut p = Pipeline::new(Trial::reach(
        Subject::male_mean(),
        Target {
            azimuth_deg: az,
            elevation_deg: el,
            distance_pct: dist,
        },
        Load::PercentOfStrength(load),
    ))
    .unwrap();
    let mut params = p.trial().params.clone();
    params.stability_multiplier = theta;
    p.set_params(params).unwrap();
    let n = p.evaluate().unwrap().frames.len();
    let probs: Vec<_> = (0..n).map(|i| p.system(i).unwrap().unwrap()).collect();
    if std::env::var("PROFILE").is_ok() {
        let fopts = SolveOptions::fast();
        let mut fs = FastSolver::new();
        let t = Instant::now();
        let mut its = 0;
        let reps: usize = std::env::var("PROFILE").unwrap().parse().unwrap_or(20);
        for _ in 0..reps {
            fs.reset();
            for q in &probs {
                its += fs.solve(q, &fopts).unwrap().iterations;
            }
        }
        let dt = t.elapsed().as_secs_f64();
        println!(
            "fast warm {:.1} us/frame, {:.2} us/iteration",
            1e6 * dt / (reps * n) as f64,
            1e6 * dt / its as f64
        );
        return;
    }
    if let Ok(f) = std::env::var("TRACE_FRAME") {
        let f: usize = f.parse().unwrap();
        let mut fs = FastSolver::new();
        let fopts = SolveOptions::fast();
        for q in &probs[..f] {
            fs.solve(q, &fopts).unwrap();
        }
        if std::env::var("TRACE_COLD").is_ok() {
            fs.reset();
        }
        std::env::set_var("FAST_TRACE", "1");
        let s = fs.solve(&probs[f], &fopts).unwrap();
        println!("{:?} {:?} it {}", s.status, s.solver, s.iterations);
        return;
    }
    let opts = SolveOptions::default();
    let t = Instant::now();
    let refs: Vec<_> = probs
        .iter()
        .map(|q| solve_with(q, &opts).unwrap())
        .collect();
    let t_cl = t.elapsed().as_secs_f64();
    let fopts = SolveOptions::fast();
    let mut fs = FastSolver::new();
    let t = Instant::now();
    let mut psteps = 0;
    let warm: Vec<_> = probs
        .iter()
        .map(|q| {
            let s = fs.solve(q, &fopts).unwrap();
            psteps += fs.last_polish_steps();
            s
        })
        .collect();
    println!(
        "warm polish steps per frame {:.2}",
        psteps as f64 / n as f64
    );
    let t_w = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let cold: Vec<_> = probs
        .iter()
        .map(|q| {
            fs.reset();
            fs.solve(q, &fopts).unwrap()
        })
        .collect();
    let t_c = t.elapsed().as_secs_f64();
    println!(
        "clarabel {:.3} ms/frame, fast warm {:.3}, cold {:.3}",
        1e3 * t_cl / n as f64,
        1e3 * t_w / n as f64,
        1e3 * t_c / n as f64
    );
    for (name, sols) in [("warm", &warm), ("cold", &cold)] {
        let (mut mo, mut mf, mut mc, mut it, mut fb) = (0.0f64, 0.0f64, 0.0f64, 0u32, 0);
        let mut inf = (0, 0);
        for (i, (r, s)) in refs.iter().zip(sols.iter()).enumerate() {
            if !r.status.is_solved() {
                inf.0 += 1;
            }
            if !s.status.is_solved() {
                inf.1 += 1;
            }
            if r.status.is_solved() != s.status.is_solved() {
                println!("{name} frame {i}: status {:?} vs {:?}", r.status, s.status);
            }
            if s.solver != shoulderlab::solve::SolverKind::Fast {
                fb += 1;
            }
            it = it.max(s.iterations);
            if !r.status.is_solved() {
                continue;
            }
            let ro = (r.objective - s.objective).abs() / r.objective.abs().max(1e-300);
            mo = mo.max(ro);
            for j in 0..52 {
                let d = (r.x[j] - s.x[j]).abs();
                if d > 1e-5 {
                    println!(
                        "{name} frame {i} unknown {j}: {} vs {} (polished {})",
                        r.x[j], s.x[j], r.polished
                    );
                }
                mf = mf.max(d);
            }
            for j in 52..60 {
                mc = mc.max((r.x[j] - s.x[j]).abs());
            }
            if (0..52).any(|j| (r.x[j] - s.x[j]).abs() > 1e-5) {
                let kr = shoulderlab::solve::check_kkt_at(&probs[i], &r.x, 1e-6).unwrap();
                let ks = shoulderlab::solve::check_kkt_at(&probs[i], &s.x, 1e-6).unwrap();
                println!("  frame {i}: clarabel obj {:.15e} stat {:.1e} res {:.1e} | fast obj {:.15e} stat {:.1e} res {:.1e}", r.objective, kr.stationarity, kr.equality_relative_residual, s.objective, ks.stationarity, ks.equality_relative_residual);
            }
            if ro > 1e-6 {
                println!(
                    "{name} frame {i}: obj {} vs {} it {}",
                    r.objective, s.objective, s.iterations
                );
            }
        }
        let its: Vec<u32> = sols.iter().map(|s| s.iterations).collect();
        let retried: Vec<usize> = (0..n).filter(|&i| its[i] > 80).collect();
        println!(
            "{name} retried {retried:?} polished {}",
            sols.iter().filter(|s| s.polished).count()
        );
        println!("{name} its {its:?}");
        println!("{name}: max obj rel {mo:.2e}, max force diff {mf:.2e} N, stab diff {mc:.2e}, max it {it}, mean it {:.1}, fallbacks {fb}, infeasible {inf:?}", its.iter().sum::<u32>() as f64 / n as f64);
    }
}
#[allow(dead_code)]
fn unused() {}
