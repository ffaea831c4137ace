//! Assembly of one frame's force problem (docs/model.md §5.2–§5.3, dissertation Table 3.2): the
//! 22 × 60 matrix A, the right-hand side b, the bounds and the objective.
//!
//! In: the [`Model`], its [`GeometryFrame`], the frame's [`ExternalLoads`] (inverse dynamics)
//! and [`SystemParameters`]. Out: a [`ForceProblem`] for [`crate::solve`]; every row and column
//! is addressed through the layout ([`Row`], [`Unknown`]).

use nalgebra::{DMatrix, DVector};

use super::glenoid::{glenoid_frame, GlenoidFrame};
use super::layout::{
    Axis, Equation, Joint, Ligament, Row, StContact, Unknown, N_ROWS, N_STABILITY, N_UNKNOWNS,
};
use super::params::{ObjectiveKind, SystemParameters};
use crate::math::Vec3;
use crate::model::asset::{Bone, N_ELEMENTS};
use crate::model::geometry::{GeometryFrame, Model};
use crate::solve::{ForceProblem, Objective};

/// The external loads of one frame that the muscles must balance (inverse dynamics).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalLoads {
    /// Force the proximal side must exert on the arm at GH, lab \[N\].
    pub shoulder_force: Vec3,
    /// Moment about GH the proximal side must exert on the arm, lab [N·m].
    pub shoulder_moment: Vec3,
    /// External elbow flexion torque [N·m], positive = the flexors must supply it.
    pub elbow_flexion_torque: f64,
}

/// The part of a frame's system that depends on its geometry alone (docs/model.md §5.2): every
/// column of A except the stability cone, and the glenoid frame. A pipeline computes it once
/// per frame and completes the system for each load and parameter set with
/// [`assemble_from`], so that changing ϑ, a bound or the load re-assembles nothing geometric.
#[derive(Clone, Debug, PartialEq)]
pub struct GeometrySystem {
    /// A [`N_ROWS` × `N_UNKNOWNS`] with the [`Unknown::Stability`] columns zero (they depend
    /// on ϑ).
    pub a: DMatrix<f64>,
    /// The glenoid frame (its `directions` for ϑ = 1).
    pub glenoid: GlenoidFrame,
}

/// `a[(row(eq, axis), col)] += v[axis]` for the three rows of `eq`.
fn add3(a: &mut DMatrix<f64>, eq: Equation, col: Unknown, v: &Vec3) {
    let col = col.index();
    for axis in Axis::ALL {
        a[(Row::Component(eq, axis).index(), col)] += v[axis.index()];
    }
}

/// The unit vector along a lab axis.
fn unit(axis: Axis) -> Vec3 {
    Vec3::from_fn(|r, _| if r == axis.index() { 1.0 } else { 0.0 })
}

/// The geometric part of a frame's system (module docs of [`crate::equilibrium`]: muscle
/// columns by the force-on-bodies rule, ligament, joint contact and scapulothoracic columns).
pub fn geometry_system(model: &Model, frame: &GeometryFrame) -> GeometrySystem {
    let mut a = DMatrix::<f64>::zeros(N_ROWS, N_UNKNOWNS);
    let poses = &frame.poses;
    let gh = poses.get(Bone::Humerus).origin;
    let acj = poses.get(Bone::Scapula).origin;
    let scj = poses.get(Bone::Clavicle).origin;
    // Muscle columns by the force-on-bodies rule.
    for (i, path) in frame.paths.iter().enumerate() {
        let col = Unknown::Muscle(i);
        let l = path.body_loads();
        let arm = [Bone::Humerus, Bone::Forearm, Bone::Hand];
        let f_arm: Vec3 = arm.iter().map(|b| l[b.index()].force()).sum();
        let m_arm: Vec3 = arm.iter().map(|b| l[b.index()].moment_about(&gh)).sum();
        a[(Row::ElbowFlexion.index(), col.index())] = frame.elbow_moment_arms[i].unwrap_or(0.0);
        add3(&mut a, Equation::ArmForce, col, &f_arm);
        add3(&mut a, Equation::ArmTorque, col, &m_arm);
        let scapula = &l[Bone::Scapula.index()];
        add3(&mut a, Equation::ScapulaForce, col, &scapula.force());
        add3(
            &mut a,
            Equation::ScapulaTorque,
            col,
            &scapula.moment_about(&acj),
        );
        let clavicle = &l[Bone::Clavicle.index()];
        add3(&mut a, Equation::ClavicleForce, col, &clavicle.force());
        add3(
            &mut a,
            Equation::ClavicleTorque,
            col,
            &clavicle.moment_about(&scj),
        );
    }
    // Ligament columns (bounded to zero; kept so that activating them is a bound change).
    for (&ligament, lig) in Ligament::ALL.iter().zip(&model.asset.ligaments) {
        let col = Unknown::Ligament(ligament);
        let pts: Vec<(Bone, Vec3)> = lig
            .path
            .iter()
            .map(|p| (p.bone, poses.get(p.bone).apply(&(p.p() * model.scale))))
            .collect();
        for w in pts.windows(2) {
            let ((ba, pa), (bb, pb)) = (w[0], w[1]);
            if ba == bb {
                continue;
            }
            let u = (pb - pa).normalize();
            for (bone, p, f) in [(ba, pa, u), (bb, pb, -u)] {
                match bone {
                    Bone::Humerus | Bone::Forearm | Bone::Hand => {
                        add3(&mut a, Equation::ArmForce, col, &f);
                        add3(&mut a, Equation::ArmTorque, col, &(p - gh).cross(&f));
                    }
                    Bone::Scapula => {
                        add3(&mut a, Equation::ScapulaForce, col, &f);
                        add3(&mut a, Equation::ScapulaTorque, col, &(p - acj).cross(&f));
                    }
                    Bone::Clavicle => {
                        add3(&mut a, Equation::ClavicleForce, col, &f);
                        add3(&mut a, Equation::ClavicleTorque, col, &(p - scj).cross(&f));
                    }
                    Bone::Thorax => {}
                }
            }
        }
    }
    // Joint contacts (spherical joints: forces through the joint centres).
    let gh_arm = gh - acj;
    let ac_arm = acj - scj;
    for axis in Axis::ALL {
        let e = unit(axis);
        let g = Unknown::Contact(Joint::Gh, axis);
        let ac = Unknown::Contact(Joint::Ac, axis);
        let sc = Unknown::Contact(Joint::Sc, axis);
        // G on the humerus (+) and the scapula (−).
        add3(&mut a, Equation::ArmForce, g, &e);
        add3(&mut a, Equation::ScapulaForce, g, &(-e));
        add3(&mut a, Equation::ScapulaTorque, g, &(-gh_arm.cross(&e)));
        // A on the scapula (+) and the clavicle (−).
        add3(&mut a, Equation::ScapulaForce, ac, &e);
        add3(&mut a, Equation::ClavicleForce, ac, &(-e));
        add3(&mut a, Equation::ClavicleTorque, ac, &(-ac_arm.cross(&e)));
        // S on the clavicle.
        add3(&mut a, Equation::ClavicleForce, sc, &e);
        // Stability rows: J_gh = −G.
        add3(&mut a, Equation::Stability, g, &(-e));
    }
    // Scapulothoracic contacts: outward ribcage normals at the contact points.
    if let Some(cyl) = model.ribcage() {
        let th = poses.get(Bone::Thorax);
        let p0 = th.apply(&cyl.centre);
        let ax = th.rot * cyl.axis;
        for (&contact, c) in StContact::ALL.iter().zip(&model.asset.scapulothoracic) {
            let col = Unknown::Scapulothoracic(contact);
            let p = poses
                .get(Bone::Scapula)
                .apply(&(Vec3::from(c.point) * model.scale));
            let d = p - p0;
            let n = (d - ax * d.dot(&ax)).normalize();
            add3(&mut a, Equation::ScapulaForce, col, &n);
            add3(&mut a, Equation::ScapulaTorque, col, &(p - acj).cross(&n));
        }
    }
    GeometrySystem {
        a,
        glenoid: glenoid_frame(model, frame, 1.0),
    }
}

/// An empty problem of the shoulder's shape, to be filled by [`assemble_from`].
pub fn empty_problem() -> ForceProblem {
    ForceProblem {
        a: DMatrix::zeros(N_ROWS, N_UNKNOWNS),
        b: DVector::zeros(N_ROWS),
        lower: vec![0.0; N_UNKNOWNS],
        upper: vec![0.0; N_UNKNOWNS],
        objective: Objective::CubicStress {
            weights: Vec::with_capacity(N_ELEMENTS),
        },
    }
}

/// Completes a frame's system in `out` (its buffers reused, no allocation once they have the
/// shoulder's shape): A from `system` with the [`Unknown::Stability`] columns for ϑ (−S_j in
/// the [`Equation::Stability`] rows), b from the loads (the elbow and arm rows), the bounds of
/// docs/model.md §5.3 and the objective.
pub fn assemble_from(
    model: &Model,
    system: &GeometrySystem,
    loads: &ExternalLoads,
    params: &SystemParameters,
    out: &mut ForceProblem,
) {
    if out.a.shape() == system.a.shape() {
        out.a.copy_from(&system.a);
    } else {
        out.a = system.a.clone();
    }
    // Stability cone.
    let s = system
        .glenoid
        .with_multiplier(params.stability_multiplier)
        .directions;
    for (j, sj) in s.iter().enumerate() {
        let col = Unknown::Stability(j).index();
        for axis in Axis::ALL {
            let row = Row::Component(Equation::Stability, axis).index();
            out.a[(row, col)] += -sj[axis.index()];
        }
    }
    // Right-hand side.
    if out.b.len() != N_ROWS {
        out.b = DVector::zeros(N_ROWS);
    }
    out.b.fill(0.0);
    out.b[Row::ElbowFlexion.index()] = loads.elbow_flexion_torque;
    for axis in Axis::ALL {
        let k = axis.index();
        out.b[Row::Component(Equation::ArmForce, axis).index()] = loads.shoulder_force[k];
        out.b[Row::Component(Equation::ArmTorque, axis).index()] = loads.shoulder_moment[k];
    }
    assemble_bounds(model, params, out);
    assemble_objective(model, params, &mut out.objective);
}

/// The bounds of docs/model.md §5.3: 0 ≤ f_i ≤ F_max,i (0 when disabled), ligaments fixed at 0,
/// contact forces free, scapulothoracic contacts and stability coefficients ≥ 0.
fn assemble_bounds(model: &Model, params: &SystemParameters, out: &mut ForceProblem) {
    out.lower.clear();
    out.lower.resize(N_UNKNOWNS, f64::NEG_INFINITY);
    out.upper.clear();
    out.upper.resize(N_UNKNOWNS, f64::INFINITY);
    for (i, e) in model.elements.iter().enumerate() {
        let j = Unknown::Muscle(i).index();
        out.lower[j] = 0.0;
        out.upper[j] = if params.disabled[i] {
            0.0
        } else {
            params.max_force_n(i, e.pcsa_cm2)
        };
    }
    for l in Ligament::ALL {
        let j = Unknown::Ligament(l).index();
        out.lower[j] = 0.0;
        out.upper[j] = 0.0;
    }
    for c in StContact::ALL {
        out.lower[Unknown::Scapulothoracic(c).index()] = 0.0;
    }
    for j in 0..N_STABILITY {
        out.lower[Unknown::Stability(j).index()] = 0.0;
    }
}

/// The objective of docs/model.md §5.5 over the muscle unknowns, in `objective` (its buffers
/// reused when the kind is unchanged).
fn assemble_objective(model: &Model, params: &SystemParameters, objective: &mut Objective) {
    let weights = |w: &mut Vec<(usize, f64)>| {
        w.clear();
        w.extend(
            model
                .elements
                .iter()
                .enumerate()
                .map(|(i, e)| (Unknown::Muscle(i).index(), 1.0 / e.pcsa_cm2)),
        );
    };
    let muscles = || (0..N_ELEMENTS).map(|i| Unknown::Muscle(i).index());
    match (params.objective, &mut *objective) {
        (ObjectiveKind::Cubic, Objective::CubicStress { weights: w })
        | (ObjectiveKind::SquaredStress, Objective::SquaredStress { weights: w }) => weights(w),
        (ObjectiveKind::SquaredForce, Objective::SquaredForce { indices }) => {
            indices.clear();
            indices.extend(muscles());
        }
        (kind, objective) => {
            let mut w = Vec::with_capacity(N_ELEMENTS);
            weights(&mut w);
            *objective = match kind {
                ObjectiveKind::Cubic => Objective::CubicStress { weights: w },
                ObjectiveKind::SquaredStress => Objective::SquaredStress { weights: w },
                ObjectiveKind::SquaredForce => Objective::SquaredForce {
                    indices: muscles().collect(),
                },
            };
        }
    }
}

/// Assemble the frame's force problem (module docs): [`geometry_system`] then
/// [`assemble_from`].
pub fn assemble(
    model: &Model,
    frame: &GeometryFrame,
    loads: &ExternalLoads,
    params: &SystemParameters,
) -> ForceProblem {
    let system = geometry_system(model, frame);
    let mut out = empty_problem();
    assemble_from(model, &system, loads, params, &mut out);
    out
}
