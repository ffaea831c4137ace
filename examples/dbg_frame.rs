use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::Target;
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::*;
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let subject = if a[6] > 0.0 {
        Subject::female_mean()
    } else {
        Subject::male_mean()
    };
    let mut p = Pipeline::new(Trial::reach(
        subject,
        Target {
            azimuth_deg: a[0],
            elevation_deg: a[1],
            distance_pct: a[2],
        },
        Load::PercentOfStrength(a[3]),
    ))
    .unwrap();
    let mut params = p.trial().params.clone();
    params.stability_multiplier = a[4];
    p.set_params(params).unwrap();
    let i = a[5] as usize;
    let q = p.system(i).unwrap().unwrap();
    let c = solve(&q).unwrap();
    println!(
        "clarabel {:?} obj {} res {:e} polished {} its {} inf {:?}",
        c.status, c.objective, c.relative_residual, c.polished, c.iterations, c.infeasibility
    );
    let mut fs = FastSolver::new();
    let f = fs.solve(&q, &SolveOptions::fast()).unwrap();
    println!(
        "fast cold {:?} {:?} obj {} res {:e} polished {} its {} inf {:?}",
        f.status,
        f.solver,
        f.objective,
        f.relative_residual,
        f.polished,
        f.iterations,
        f.infeasibility
    );
    for j in 0..52 {
        if (f.x[j] - c.x[j]).abs() > 1e-6 {
            println!("{j}: {} vs {}", f.x[j], c.x[j]);
        }
    }
    let mut ws = FastSolver::new();
    for j in (i / 16) * 16..i {
        let qj = p.system(j).unwrap().unwrap();
        ws.solve(&qj, &SolveOptions::fast()).unwrap();
    }
    let w = ws.solve(&q, &SolveOptions::fast()).unwrap();
    println!(
        "fast warm {:?} {:?} obj {} polished {} its {} psteps {}",
        w.status,
        w.solver,
        w.objective,
        w.polished,
        w.iterations,
        ws.last_polish_steps()
    );
    for j in 0..52 {
        if (w.x[j] - c.x[j]).abs() > 1e-6 {
            println!("warm {j}: {} vs {}", w.x[j], c.x[j]);
        }
    }
    let kf = check_kkt(&q, &w, 1e-6).unwrap();
    println!(
        "fast warm kkt stat {:e} passed {}",
        kf.stationarity, kf.passed
    );
    if std::env::var("DUMP").is_ok() {
        let mut out = String::new();
        out.push_str(&format!(
            "{}\n",
            q.a.as_slice()
                .iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        ));
        out.push_str(&format!(
            "{}\n",
            q.b.iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        ));
        out.push_str(&format!(
            "{}\n",
            q.lower
                .iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        ));
        out.push_str(&format!(
            "{}\n",
            q.upper
                .iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        ));
        if let Objective::CubicStress { weights } = &q.objective {
            out.push_str(&format!(
                "{}\n",
                weights
                    .iter()
                    .map(|(_, w)| format!("{w:e}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            ));
        }
        out.push_str(&format!(
            "{}\n",
            c.x.iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        ));
        out.push_str(&format!(
            "{}\n",
            w.x.iter()
                .map(|v| format!("{v:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        ));
        std::fs::write("/tmp/frame_dump.txt", out).unwrap();
    }
    let k = check_kkt(&q, &c, 1e-6).unwrap();
    println!("clarabel kkt stat {:e} passed {}", k.stationarity, k.passed);
}
