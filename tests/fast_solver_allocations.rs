//! The fast solver allocates nothing per iteration (issue 8): once its workspace has the
//! problem's shape, a solve allocates only the returned `Solution` (its `x`), whether it takes
//! the active-set warm start, the interior-point method or a cold start with polishing.
//!
//! A counting global allocator (thread-local counts, so other test threads do not disturb them)
//! measures it; that needs `unsafe`, allowed in this file only.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::Target;
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::{FastSolver, SolveOptions, SolveStatus};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded to the system allocator unchanged; the thread-local counter
// is a `Cell` with a const initialiser (no allocation, no re-entrancy).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = ALLOCATIONS.with(Cell::get);
    let out = f();
    (out, ALLOCATIONS.with(Cell::get) - before)
}

#[test]
fn a_solve_allocates_only_its_solution() {
    let target = Target {
        azimuth_deg: 0.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let mut p = Pipeline::new(Trial::reach(
        Subject::male_mean(),
        target,
        Load::PercentOfStrength(25.0),
    ))
    .expect("pipeline");
    let problems: Vec<_> = (0..175)
        .map(|i| p.system(i).expect("system").expect("frame"))
        .collect();
    let opts = SolveOptions::fast();
    let mut solver = FastSolver::new();
    solver.solve(&problems[0], &opts).expect("valid"); // sizes the workspace
    let mut counts = Vec::new();
    for (i, problem) in problems.iter().enumerate().skip(1) {
        if i % 25 == 0 {
            solver.reset(); // some cold starts too
        }
        let (s, n) = allocations(|| solver.solve(problem, &opts).expect("valid"));
        assert_eq!(s.status, SolveStatus::Solved, "frame {i}");
        counts.push((i, n, s.iterations, solver.last_polish_steps()));
    }
    let worst = counts.iter().max_by_key(|c| c.1).copied();
    assert!(
        counts.iter().all(|c| c.1 == 1),
        "allocations per solve (frame, count, iterations, polish steps), worst {worst:?}"
    );
    // Both paths were exercised: interior-point iterations and warm polishing alone.
    assert!(counts.iter().any(|c| c.2 > 5));
    assert!(counts.iter().any(|c| c.2 == 0 && c.3 > 0));
}
