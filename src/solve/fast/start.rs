//! Starting points of the fast solver (module docs of `fast/`, "Warm start"): the cold start
//! inside the bounds, and the warm start from the previous frame's solution, which is kept in
//! the problem's units so that a new scaling does not invalidate it (docs/model.md §5.5: "the
//! previous frame's solution may seed the next").
//!
//! In: a [`Structure`] and, for the warm start, the saved [`WarmStart`]. Out: a starting
//! [`Point`]; after a converged solve, the saved solution. No allocation once sized.

use super::kernels::fit;
use super::newton::{Ipm, Point};
use super::structure::{Role, Structure};

/// Warm start: smallest slack to a bound, in scaled units (the force scale).
pub const WARM_SLACK: f64 = 1e-4;

/// Warm start: smallest complementarity product `s · z`, in scaled units.
pub const WARM_MU: f64 = 1e-5;

/// Cold start: distance of the first iterate from a lower bound (scaled units), or half the box
/// when that is narrower.
const COLD_OFFSET: f64 = 0.5;

/// The last converged solution in the problem's units (lengths n, n, n, m), for the next
/// solve of a problem with the same structure.
#[derive(Clone, Debug, Default)]
pub(crate) struct WarmStart {
    /// Whether a solution is saved.
    pub valid: bool,
    /// The unknowns [units of x].
    pub x: Vec<f64>,
    /// Lower-bound multipliers.
    pub zl: Vec<f64>,
    /// Upper-bound multipliers.
    pub zu: Vec<f64>,
    /// Row multipliers.
    pub y: Vec<f64>,
    /// The structure it was solved with (rows, exponent, role of each unknown): a problem of
    /// another structure starts cold.
    pub shape: (usize, i32, Vec<Role>),
}

impl WarmStart {
    /// Whether `s` (after its setup for the next problem) has the structure this was saved from.
    pub(super) fn fits(&self, s: &Structure) -> bool {
        self.valid && self.shape.0 == s.m && self.shape.1 == s.power && self.shape.2 == s.role
    }
}

impl WarmStart {
    /// Moves the saved solution onto the bounded unknowns of `s` as the starting point `pt`
    /// (module docs of `fast/`, "Warm start"): clamped into the bounds for the active-set
    /// start, or moved into the interior (`interior`) for the interior-point method. `tmp` is
    /// row scratch.
    pub(super) fn restore(
        &self,
        s: &Structure,
        pt: &mut Point,
        tmp: &mut Vec<f64>,
        interior: bool,
    ) {
        let fs = s.fs;
        // z̃ = z · fs / obj_scale (the scaled objective's gradient is fs / obj_scale · ∇f).
        let zscale = fs / s.obj_scale;
        for (c, &j) in s.b_idx.iter().enumerate() {
            let (l, u) = (s.lo[c], s.hi[c]);
            let mut x = self.x[j] / fs;
            let (mut zl, mut zu) = (self.zl[j] * zscale, self.zu[j] * zscale);
            if interior {
                let gap = WARM_SLACK.min(0.25 * (u - l));
                if l.is_finite() {
                    x = x.max(l + gap);
                    zl = zl.max(WARM_MU / (x - l));
                }
                if u.is_finite() {
                    x = x.min(u - gap);
                    zu = zu.max(WARM_MU / (u - x));
                }
            } else {
                x = x.clamp(l, u);
            }
            pt.x[c] = x;
            pt.zl[c] = if l.is_finite() { zl } else { 0.0 };
            pt.zu[c] = if u.is_finite() { zu } else { 0.0 };
        }
        // y: unscaled y_k = row_scale_k · y̆_k · obj_scale / fs, then ȳ = (Qᵀ y̆)[rank..].
        let m = s.m;
        let t = tmp;
        fit(t, m);
        for ((t, y), rs) in t.iter_mut().zip(&self.y).zip(&s.row_scale) {
            *t = y * zscale / rs;
        }
        s.apply_q(t, true);
        let r = s.rank;
        pt.y.copy_from_slice(&t[r..m]);
    }

    /// Keeps the converged point `pt` of `s`, in the problem's units, for the next warm start.
    /// `tmp` is row scratch.
    pub(super) fn save(&mut self, s: &Structure, pt: &Point, tmp: &mut Vec<f64>) {
        let (m, n) = (s.m, s.n);
        let fs = s.fs;
        let zscale = s.obj_scale / fs;
        fit(&mut self.x, n);
        fit(&mut self.zl, n);
        fit(&mut self.zu, n);
        for (c, &j) in s.b_idx.iter().enumerate() {
            self.x[j] = pt.x[c] * fs;
            self.zl[j] = pt.zl[c] * zscale;
            self.zu[j] = pt.zu[c] * zscale;
        }
        // y̆ = Q [0; ȳ], y_k = row_scale_k · y̆_k · obj_scale / fs.
        let r = s.rank;
        let t = tmp;
        fit(t, m);
        t[r..m].copy_from_slice(&pt.y);
        s.apply_q(t, false);
        fit(&mut self.y, m);
        for ((y, t), rs) in self.y.iter_mut().zip(t.iter()).zip(&s.row_scale) {
            *y = t * rs * zscale;
        }
        self.shape.0 = s.m;
        self.shape.1 = s.power;
        self.shape.2.clone_from(&s.role);
        self.valid = true;
    }
}

impl Ipm {
    /// Cold start: each bounded unknown [`COLD_OFFSET`] inside its bound (half the box when
    /// narrower), `z = 1 / s`, `y = 0`.
    pub(super) fn cold_point(&mut self, s: &Structure) {
        for c in 0..self.pt.x.len() {
            let (l, u) = (s.lo[c], s.hi[c]);
            let x = match (l.is_finite(), u.is_finite()) {
                (true, true) => l + COLD_OFFSET.min(0.5 * (u - l)),
                (true, false) => l + COLD_OFFSET,
                (false, true) => u - COLD_OFFSET,
                (false, false) => 0.0,
            };
            self.pt.x[c] = x;
            self.pt.zl[c] = if l.is_finite() { 1.0 / (x - l) } else { 0.0 };
            self.pt.zu[c] = if u.is_finite() { 1.0 / (u - x) } else { 0.0 };
        }
        self.pt.y.iter_mut().for_each(|v| *v = 0.0);
    }
}
