#[path = "../tests/support/solve_problems.rs"]
mod support;
use shoulderlab::solve::*;
fn main() {
    let seed: u64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let p = support::shoulder_shaped(seed);
    let c = solve(&p).unwrap();
    let mut fs = FastSolver::new();
    let f = fs.solve(&p, &SolveOptions::fast()).unwrap();
    println!("polished {} its {}", f.polished, f.iterations);
    for j in 0..52 {
        if (f.x[j] - c.x[j]).abs() > 1e-7 {
            println!("{j}: {} vs {}", f.x[j], c.x[j]);
        }
    }
    println!("obj {} vs {}", f.objective, c.objective);
}
