//! Inverse kinematics of the arm (docs/model.md §2.3): the posture that puts the grip on a point for
//! a given torso lean, with the elbow swivel set by a continuous, path-independent rule.
//!
//! In: a [`Model`], a grip target \[m\] (lab) and a torso posture. Out: an [`ArmSolution`] (or
//! `None` when the arm cannot get there within the elbow range).
//!
//! Method:
//! 1. Elbow flexion θ from the shoulder–grip distance, in closed form: in the humerus frame
//!    the grip lies at v(θ) = e + Rz(θ)·g (e = EJC in the humerus, g = grip in the forearm
//!    frame), and |v(θ)|² = |e|² + |g|² + 2 e·Rz(θ)g = const + 2ρ cos(θ − φ).
//! 2. Humerus orientation: the rotation that takes v(θ) onto the thorax-frame vector GH → grip
//!    target u and the (component normal to v of the) elbow flexion axis z_h onto the swivel
//!    rule's axis n(u). The flexion axis is used rather than the elbow's offset from the
//!    shoulder–grip line because it stays defined for a straight elbow: the old "elbow down"
//!    rule, set through that offset, turned the humerus by over 100° near full extension.
//! 3. GH moves with the humerus through the rhythm: steps 1–2 repeat to a fixed point of GH.
//!
//! **Swivel rule (Decision, docs/model.md §2.3).** The swivel angle is the rotation of the arm's
//! plane about the shoulder–wrist axis (Kim et al. 2012, IEEE Trans Biomed Eng 59(6):1770).
//! Here n(u) = R(s → u)·n₀: the flexion axis n₀ of a reference reach s (horizontal, 45°
//! between forward and lateral in the thorax frame, elbow straight below the shoulder–grip
//! line) carried to the reach direction u by the least rotation that takes s onto u, then
//! swung out about u by [`swivel_out`] for reaches to the side and behind. It depends on u
//! alone (target and torso posture, not the path taken), is continuous everywhere except at
//! u = −s (reaching behind the body to the left, outside every envelope a right arm reaches),
//! and gives: the elbow down for forward and cross-body horizontal reaches, lifting towards
//! lateral-back reaches, pointing forward-lateral for a reach straight up and backward for the
//! hanging arm. Kim et al. (2012) predict the swivel from "the palm points to the head", Kang,
//! Shimansky & He (2002) found it to vary by about 25° with the target; neither gives
//! coefficients we could use, so this rule is ours (docs/model.md §2.3 Decision).

use crate::math::{rot_z, Euler321, Rot, Vec3};
use crate::model::asset::Bone;
use crate::model::geometry::{Model, Posture, Torso};

use super::limits::{ELBOW_RANGE_DEG, IK_TOLERANCE_M};
use super::types::ArmSolution;

/// Largest elbow swivel out of the "elbow down" plane \[deg\], for a horizontal reach straight
/// lateral-back ([`swivel_out`]).
pub const SWIVEL_OUT_MAX_DEG: f64 = 80.0;

/// Reference reach direction s of the swivel rule (thorax frame: x right, y forward, z up).
fn swivel_reference() -> Vec3 {
    Vec3::new(1.0, 1.0, 0.0).normalize()
}

/// Elbow swivel out of the "elbow down" plane \[rad\] for a reach along `u` (thorax frame):
/// [`SWIVEL_OUT_MAX_DEG`] × the reach's component b along the horizontal lateral-back direction,
/// fading linearly with the reach's upward component: ψ = ψ_max · max(0, b) · (1 − max(0, u_z))
/// (0 for forward and cross-body reaches and straight up; D59). Reaching to the side and
/// behind, the elbow lifts and the humerus turns inwards: without it the forearm would point up
/// and the humerus would rotate externally by up to 135°, beyond the 90° AAOS limit, and a
/// lateral reach at shoulder height would hold the humerus about 85° externally rotated, where
/// the model's muscles cannot hold half the subject's strength (docs/model.md §2.3.4, D59).
pub fn swivel_out(u: &Vec3) -> f64 {
    let back_lateral = Vec3::new(1.0, -1.0, 0.0).normalize();
    let share = u.dot(&back_lateral).max(0.0) * (1.0 - u.z.max(0.0));
    SWIVEL_OUT_MAX_DEG.to_radians() * share
}

/// The swivel rule's elbow flexion axis for a reach along the unit vector `u` (thorax frame).
pub fn swivel_axis(u: &Vec3) -> Vec3 {
    let s = swivel_reference();
    // Elbow below the line s: the flexion axis is s × z (forearm rising to the grip).
    let n0 = s.cross(&Vec3::z());
    // Least rotation s → u (Rodrigues with v = s × u, c = s·u): singular only at u = −s.
    let v = s.cross(u);
    let c = s.dot(u).max(-1.0 + 1e-9);
    let n = n0 + v.cross(&n0) + v.cross(&v.cross(&n0)) / (1.0 + c);
    let n = (n - u * n.dot(u)).normalize();
    // The elbow swings out (lateral-back, up) about u: the axis turns by −ψ about u.
    crate::math::rot_axis(u, -swivel_out(u)) * n
}

/// The arm's fixed geometry in the humerus frame: EJC and the grip (forearm frame, zero
/// forearm rotation).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ArmChain {
    ejc: Vec3,
    grip: Vec3,
}

impl ArmChain {
    pub(crate) fn of(model: &Model) -> Self {
        Self {
            ejc: model.landmark(Bone::Humerus, "EJC").unwrap_or_default(),
            grip: model.landmark(Bone::Hand, "grip").unwrap_or_default(),
        }
    }

    /// Grip in the humerus frame at elbow flexion θ [rad].
    fn grip_at(&self, theta: f64) -> Vec3 {
        self.ejc + rot_z(theta) * self.grip
    }

    /// Distance [m] from GH to the grip at elbow flexion θ [rad].
    pub(crate) fn reach(&self, theta: f64) -> f64 {
        self.grip_at(theta).norm()
    }

    /// Elbow flexion [rad] that puts the grip `dist` [m] from GH, `None` outside the range.
    fn flexion_for(&self, dist: f64) -> Option<f64> {
        let (e, g) = (self.ejc, self.grip);
        // e·Rz(θ)g = cosθ (e_x g_x + e_y g_y) + sinθ (e_y g_x − e_x g_y) + e_z g_z.
        let (p, q) = (e.x * g.x + e.y * g.y, e.y * g.x - e.x * g.y);
        let (rho, phi) = (p.hypot(q), q.atan2(p));
        let k = (dist * dist - e.norm_squared() - g.norm_squared() - 2.0 * e.z * g.z) / (2.0 * rho);
        let (lo, hi) = (
            ELBOW_RANGE_DEG.0.to_radians(),
            ELBOW_RANGE_DEG.1.to_radians(),
        );
        // A little slack: the GH iteration may pass just beyond reach on its way to a point
        // at d_max; the final grip error decides.
        if !(-1.0 - 1e-6..=1.0 + 1e-6).contains(&k) {
            return None;
        }
        // |v| decreases with θ on [0, π] when φ ≈ 0 (the forearm continues the humerus).
        let theta = k.clamp(-1.0, 1.0).acos() + phi;
        (lo - 1e-9..=hi + 1e-9)
            .contains(&theta)
            .then(|| theta.clamp(lo, hi))
    }

    /// Humerus orientation in the thorax frame putting the grip along `u` (unit) at flexion θ.
    pub(crate) fn humerus_rot(&self, theta: f64, u: &Vec3) -> Rot {
        self.humerus_rot_about(theta, u, &swivel_axis(u))
    }

    /// [`ArmChain::humerus_rot`] with the elbow flexion axis (its component normal to u)
    /// along `n` instead of the swivel rule's.
    fn humerus_rot_about(&self, theta: f64, u: &Vec3, n: &Vec3) -> Rot {
        let (a, b) = self.reach_frame(theta);
        let n = n.normalize();
        let from = Rot::from_columns(&[a, b, a.cross(&b)]);
        let to = Rot::from_columns(&[*u, n, u.cross(&n)]);
        to * from.transpose()
    }

    /// In the humerus frame at flexion θ: the unit vector GH → grip and the flexion axis z's
    /// component normal to it (unit).
    fn reach_frame(&self, theta: f64) -> (Vec3, Vec3) {
        let a = self.grip_at(theta).normalize();
        let z = Vec3::z();
        (a, (z - a * z.dot(&a)).normalize())
    }
}

/// The elbow flexion axis for a reach along `u` that continues `start`'s arm (thorax frame):
/// `start`'s reach direction u₀ and flexion axis n₀ (normal to u₀), n₀ carried to u by the
/// least rotation that takes u₀ onto u (Rodrigues, as [`swivel_axis`] carries its reference),
/// made normal to u. The arm's plane turns no more than the reach direction does, so the swivel
/// the user posed is kept; `None` where u is opposite to u₀.
fn continued_axis(chain: &ArmChain, start: &Posture, u: &Vec3) -> Option<Vec3> {
    let r0 = start.humerus.to_rot();
    let (a, b) = chain.reach_frame(start.elbow_flexion);
    let (u0, n0) = (r0 * a, r0 * b);
    let v = u0.cross(u);
    let c = u0.dot(u);
    if c <= -1.0 + 1e-6 {
        return None;
    }
    let n = n0 + v.cross(&n0) + v.cross(&v.cross(&n0)) / (1.0 + c);
    let n = n - u * n.dot(u);
    (n.norm() > 1e-9).then(|| n.normalize())
}

/// How the humerus is turned about the reach direction: by the swivel rule, or continuing a
/// posture's swivel.
#[derive(Clone, Copy)]
enum Swivel<'a> {
    Rule,
    From(&'a Posture),
}

impl ArmChain {
    fn humerus_rot_by(&self, theta: f64, u: &Vec3, swivel: Swivel) -> Rot {
        match swivel {
            Swivel::Rule => self.humerus_rot(theta, u),
            Swivel::From(p) => match continued_axis(self, p, u) {
                Some(n) => self.humerus_rot_about(theta, u, &n),
                None => self.humerus_rot(theta, u),
            },
        }
    }
}

/// Grip position \[m\] (lab) of a posture.
pub fn grip_position(model: &Model, posture: &Posture) -> Vec3 {
    let (poses, _, _) = model.pose(posture);
    poses
        .get(Bone::Hand)
        .apply(&model.landmark(Bone::Hand, "grip").unwrap_or_default())
}

/// The posture that puts the grip at `target` \[m\] (lab) with the torso in `torso` (lean, its
/// direction, twist; module docs), or `None` if the grip cannot get there with the elbow inside
/// its range. Forearm rotation stays 0.
pub fn solve_arm(model: &Model, target: &Vec3, torso: Torso) -> Option<ArmSolution> {
    solve_arm_from(model, target, torso, &Posture::hanging())
}

/// [`solve_arm`] with the fixed-point iteration on GH started from `start`'s arm (a
/// neighbouring frame's posture saves iterations; the answer, the unique fixed point, is the
/// same to 1e-11 m).
pub fn solve_arm_from(
    model: &Model,
    target: &Vec3,
    torso: Torso,
    start: &Posture,
) -> Option<ArmSolution> {
    solve_arm_with(model, target, torso, start, Swivel::Rule)
}

/// The posture that puts the grip at `target` \[m\] (lab) with the smallest change from `start`
/// (the app's hand drag, issue 33 item 7): the elbow flexion the distance asks for, and the
/// arm's plane carried from `start`'s by the least rotation of the reach direction instead of
/// being set by the swivel rule — so a posture the user set (any axial rotation) is continued
/// rather than replaced by the rule's, which turned the humerus by up to 100° on the first
/// step of a drag. `torso` and `start`'s forearm rotation are kept. `None` as for
/// [`solve_arm`].
pub fn solve_arm_continuing(
    model: &Model,
    target: &Vec3,
    torso: Torso,
    start: &Posture,
) -> Option<ArmSolution> {
    solve_arm_with(model, target, torso, start, Swivel::From(start))
}

fn solve_arm_with(
    model: &Model,
    target: &Vec3,
    torso: Torso,
    start: &Posture,
    swivel: Swivel,
) -> Option<ArmSolution> {
    let chain = ArmChain::of(model);
    let thorax = model.thorax_pose(&torso);
    let to_thorax = thorax.rot.transpose();
    let base = start.with_torso(torso);
    // The arm for a given GH (pointing at the target, the elbow flexion clamped to its range
    // where GH is still too far or too close), and the GH that arm puts the humeral head at.
    let arm_for = |gh: &Vec3| -> Option<Posture> {
        let w = to_thorax * (target - gh);
        let theta = chain.flexion_for(w.norm()).unwrap_or_else(|| {
            if w.norm() > chain.reach(0.0) {
                0.0
            } else {
                ELBOW_RANGE_DEG.1.to_radians()
            }
        });
        let u = w.normalize();
        let r = chain.humerus_rot_by(theta, &u, swivel);
        // α is defined except at the gimbal lock (arm straight up or down): there the hint
        // (the reach direction's azimuth in the thorax frame) keeps it a function of u.
        Some(Posture {
            humerus: Euler321::from_rot_near(&r, u.y.atan2(u.x)),
            elbow_flexion: theta,
            ..base
        })
    };
    let grip_local = model.landmark(Bone::Hand, "grip").unwrap_or_default();
    let gh_of = |p: &Posture| model.pose(p).0.get(Bone::Humerus).origin;
    // The residual GH(arm(gh)) − gh, the arm, and the grip where that arm puts it.
    let residual = |gh: &Vec3| {
        arm_for(gh).map(|p| {
            let (poses, _, _) = model.pose(&p);
            let grip = poses.get(Bone::Hand).apply(&grip_local);
            (poses.get(Bone::Humerus).origin - gh, p, grip)
        })
    };
    // Fixed-point iteration on GH (the rhythm moves GH little as the arm turns, a contraction
    // away from the hanging arm); near the hanging arm, where the plane of elevation and so the
    // rhythm turn fast, Newton steps on the same residual with a difference Jacobian.
    let mut gh = gh_of(&base);
    let mut posture = base;
    let mut converged = false;
    let mut grip = Vec3::repeat(f64::INFINITY);
    for _ in 0..12 {
        let (r, p, g) = residual(&gh)?;
        posture = p;
        grip = g;
        if r.norm() < 1e-10 {
            converged = true;
            break;
        }
        gh += r;
    }
    // Far out of reach (the clamped arm misses by more than 5 cm): no Newton steps.
    let misses = (grip - target).norm() > 0.05;
    for _ in 0..if converged || misses { 0 } else { 30 } {
        let (r, p, g) = residual(&gh)?;
        posture = p;
        grip = g;
        if r.norm() < 1e-10 {
            break;
        }
        let h = 1e-7;
        let mut j = crate::math::Rot::zeros();
        for k in 0..3 {
            let mut g = gh;
            g[k] += h;
            let (rk, _, _) = residual(&g)?;
            j.set_column(k, &((rk - r) / h));
        }
        let Some(step) = j.lu().solve(&(-r)) else {
            break;
        };
        gh += step;
    }
    let mut error_m = (grip - target).norm();
    if error_m >= IK_TOLERANCE_M && !misses {
        // Near full extension θ(GH) turns so fast that GH iterations cycle: solve for θ
        // instead (below).
        if let Some(p) = solve_by_flexion(model, &chain, target, &to_thorax, &base, gh, swivel) {
            posture = p;
            error_m = (grip_position(model, &posture) - target).norm();
        }
    }
    (error_m < IK_TOLERANCE_M).then_some(ArmSolution { posture, error_m })
}

/// The arm posture with elbow flexion θ pointing the grip at `target` from its own GH (the
/// GH fixed point for a fixed θ, a strong contraction), and that GH.
#[allow(clippy::too_many_arguments)] // the chain, the target, the thorax, the posture and how it swivels
fn arm_at_flexion(
    model: &Model,
    chain: &ArmChain,
    target: &Vec3,
    to_thorax: &Rot,
    base: &Posture,
    mut gh: Vec3,
    theta: f64,
    swivel: Swivel,
) -> (Posture, Vec3) {
    let mut posture = *base;
    for _ in 0..30 {
        let u = (to_thorax * (target - gh)).normalize();
        let r = chain.humerus_rot_by(theta, &u, swivel);
        posture = Posture {
            humerus: Euler321::from_rot_near(&r, u.y.atan2(u.x)),
            elbow_flexion: theta,
            ..*base
        };
        let next = model.pose(&posture).0.get(Bone::Humerus).origin;
        let done = (next - gh).norm() < 1e-12;
        gh = next;
        if done {
            break;
        }
    }
    (posture, gh)
}

/// The GH fixed point solved through θ: the root of f(θ) = |target − GH(θ)| − |v(θ)| on the
/// elbow range by the Illinois method (f is smooth; |v| falls with θ), `None` without a root.
fn solve_by_flexion(
    model: &Model,
    chain: &ArmChain,
    target: &Vec3,
    to_thorax: &Rot,
    base: &Posture,
    gh0: Vec3,
    swivel: Swivel,
) -> Option<Posture> {
    let mut gh = gh0;
    let mut f = |theta: f64| {
        let (p, g) = arm_at_flexion(model, chain, target, to_thorax, base, gh, theta, swivel);
        gh = g;
        ((target - g).norm() - chain.reach(theta), p)
    };
    let (mut a, mut b) = (
        ELBOW_RANGE_DEG.0.to_radians(),
        ELBOW_RANGE_DEG.1.to_radians(),
    );
    let (mut fa, pa) = f(a);
    let (mut fb, _) = f(b);
    if fa > 0.0 || fb < 0.0 {
        return None;
    }
    let mut best = pa;
    let mut side = 0;
    for _ in 0..100 {
        let t = (a * fb - b * fa) / (fb - fa);
        let (ft, p) = f(t);
        best = p;
        if ft.abs() < 1e-12 || (b - a).abs() < 1e-13 {
            break;
        }
        if ft < 0.0 {
            a = t;
            fa = ft;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = t;
            fb = ft;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    Some(best)
}
