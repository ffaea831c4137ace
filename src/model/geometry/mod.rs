//! The geometry model of one frame (dissertation §3.2.1, docs/model.md §4): posture → bone poses
//! (rhythm, ribcage constraint) → 38 muscle paths with wrapping → lengths, lines of action,
//! moment arms, and the force each path applies to each body.
//!
//! In: a [`Model`] (asset scaled to a subject) and a [`Posture`]. Out: a [`GeometryFrame`].

pub mod elements;
pub mod frame;
pub mod posture;

pub use elements::{BonePoses, Element, ElementWrap, RibcageAdjustment, WrapSurface};
pub use frame::{
    element_path, posed_attachments, wrapped_segment, BodyLoad, GeometryFrame, MusclePath,
    PathPoint, SplitPath,
};
pub use posture::{Posture, PostureError, Torso, POSTURE_RANGES};

use crate::math::{deg, rot_x, rot_z, Pose, Rot, Vec3};
use crate::model::asset::{Bone, ModelAsset, WrapKind, N_ELEMENTS};
use crate::model::rhythm::{DickersonRhythm, Girdle, ShoulderRhythm};

/// The model: the asset scaled to a subject, plus the rhythm.
#[derive(Debug)]
pub struct Model {
    /// The unscaled asset.
    pub asset: ModelAsset,
    /// Uniform scale factor (subject over reference; docs/model.md §4.2).
    pub scale: f64,
    /// The 38 elements, scaled.
    pub elements: Vec<Element>,
    /// Wrapping surfaces, scaled.
    pub wraps: Vec<WrapSurface>,
    /// Shoulder rhythm.
    pub rhythm: Box<dyn ShoulderRhythm>,
    /// Apply the ribcage constraint after the rhythm (default true).
    pub ribcage_constraint: bool,
    /// Joint landmarks used on every frame, scaled (looked up once).
    joints: Joints,
}

/// Landmarks the chain needs on every frame [m], each in its bone's frame, scaled.
#[derive(Clone, Copy, Debug)]
struct Joints {
    l5s1_in_thorax: Vec3,
    acj_in_clavicle: Vec3,
    gh_in_scapula: Vec3,
    sa_in_scapula: Vec3,
    ai_in_scapula: Vec3,
    ejc_in_humerus: Vec3,
    wjc_in_forearm: Vec3,
}

/// The thorax's orientation in the lab (lab_from_thorax) for a lean of `lean` \[rad\] towards
/// the azimuth `azimuth` \[rad\] (0 = forward, positive to the right) and a twist of `twist`
/// \[rad\] about the thorax's own long axis, positive = turning right: the twist first, then the
/// lean, which turns +z towards d = (sin az, cos az, 0) by a rotation of −lean about
/// d × z = (cos az, −sin az, 0) (for az = 0, about +x: forward flexion).
pub fn torso_rotation(lean: f64, azimuth: f64, twist: f64) -> Rot {
    let lean_rot = if azimuth == 0.0 {
        rot_x(-lean)
    } else {
        crate::math::rot_axis(&Vec3::new(azimuth.cos(), -azimuth.sin(), 0.0), -lean)
    };
    if twist == 0.0 {
        lean_rot
    } else {
        lean_rot * rot_z(-twist)
    }
}

/// The lean, its azimuth and the twist \[rad\] of a thorax orientation (lab_from_thorax): the
/// inverse of [`torso_rotation`]. The azimuth is 0 when the thorax does not lean (below 1e-9
/// rad); the twist is then the turn about the vertical.
pub fn torso_angles(rot: &Rot) -> (f64, f64, f64) {
    let z = rot.column(2).into_owned();
    let lean = z.z.clamp(-1.0, 1.0).acos();
    let azimuth = if lean > 1e-9 { z.x.atan2(z.y) } else { 0.0 };
    let q = torso_rotation(lean, azimuth, 0.0).transpose() * rot;
    (lean, azimuth, -q[(1, 0)].atan2(q[(0, 0)]))
}

impl Model {
    /// Scale the asset uniformly by `scale` and use the default Dickerson rhythm.
    pub fn new(asset: ModelAsset, scale: f64) -> Self {
        let names: Vec<String> = asset.wraps.keys().cloned().collect();
        let wraps = asset
            .wraps
            .iter()
            .map(|(name, w)| WrapSurface {
                name: name.clone(),
                kind: w.kind,
                bone: w.bone,
                centre: Vec3::from(w.centre) * scale,
                axis: w.axis.map(Vec3::from).unwrap_or_else(Vec3::z).normalize(),
                radius: w.radius * scale,
                half_length: w.length.map_or(f64::INFINITY, |l| 0.5 * l * scale),
            })
            .collect();
        let elements = asset
            .elements
            .iter()
            .map(|e| Element {
                number: e.number,
                name: e.name.clone(),
                pcsa_cm2: e.pcsa_cm2,
                path: e.path.iter().map(|a| (a.bone, a.p() * scale)).collect(),
                wrap: e.wrap.as_ref().and_then(|w| {
                    let surface = names.iter().position(|n| n == w)?;
                    Some(ElementWrap {
                        surface,
                        side: Vec3::from(e.wrap_side.unwrap_or([0.0, 0.0, 1.0])).normalize(),
                        winding: None,
                    })
                }),
            })
            .collect();
        let lm = |b: Bone, n: &str| asset.landmark(b, n).unwrap_or_else(Vec3::zeros) * scale;
        let joints = Joints {
            l5s1_in_thorax: lm(Bone::Thorax, "L5S1"),
            acj_in_clavicle: lm(Bone::Clavicle, "ACJ"),
            gh_in_scapula: lm(Bone::Scapula, "GH"),
            sa_in_scapula: lm(Bone::Scapula, "SA"),
            ai_in_scapula: lm(Bone::Scapula, "AI"),
            ejc_in_humerus: lm(Bone::Humerus, "EJC"),
            wjc_in_forearm: lm(Bone::Forearm, "WJC"),
        };
        let mut model = Self {
            asset,
            scale,
            elements,
            wraps,
            rhythm: Box::new(DickersonRhythm::default()),
            ribcage_constraint: true,
            joints,
        };
        model.fix_windings();
        model
    }

    /// Fix each cylinder-wrapping element's sense round the axis at the reference posture (all
    /// angles zero: arm hanging, elbow extended): the sense whose arc faces the designated side
    /// there (docs/model.md §4.5.4). Kept in every posture, it makes the path continuous through
    /// the whole range, where a side chosen afresh in each posture flips as the bones turn.
    fn fix_windings(&mut self) {
        let Ok(reference) = Posture::from_degrees(0.0, 0.0, 0.0, 0.0, 0.0, 0.0) else {
            return;
        };
        let (poses, _, _) = self.pose(&reference);
        for e in &mut self.elements {
            let Some(ew) = e.wrap.as_mut() else { continue };
            let w = &self.wraps[ew.surface];
            if w.kind != WrapKind::Cylinder {
                continue;
            }
            let points = posed_attachments(&e.path, &poses);
            let Some(k) = wrapped_segment(&points, w.bone) else {
                continue;
            };
            let wp = poses.get(w.bone);
            ew.winding = Some(crate::model::wrap::winding_toward(
                &wp.apply(&w.centre),
                &(wp.rot * w.axis),
                w.radius,
                &points[k].p,
                &points[k + 1].p,
                &(wp.rot * ew.side),
            ));
        }
    }

    /// A landmark of a bone, scaled \[m\], bone frame. Panics never: unknown names give `None`.
    pub fn landmark(&self, bone: Bone, name: &str) -> Option<Vec3> {
        self.asset.landmark(bone, name).map(|p| p * self.scale)
    }

    fn lm(&self, bone: Bone, name: &str) -> Vec3 {
        // Required landmarks are checked when the asset is validated.
        self.landmark(bone, name).unwrap_or_else(Vec3::zeros)
    }

    /// The ribcage cylinder, if the asset has one.
    pub fn ribcage(&self) -> Option<&WrapSurface> {
        self.wraps
            .iter()
            .find(|w| w.kind == WrapKind::Cylinder && w.bone == Bone::Thorax)
    }

    /// Bone poses for a posture (rhythm and ribcage constraint applied).
    pub fn pose(&self, posture: &Posture) -> (BonePoses, Girdle, RibcageAdjustment) {
        let girdle = self.rhythm.girdle(&posture.humerus);
        let thorax = self.thorax_pose(&posture.torso());
        let (girdle, adj) = if self.ribcage_constraint {
            self.apply_ribcage_constraint(&thorax, girdle)
        } else {
            (girdle, RibcageAdjustment::default())
        };
        (self.chain(&thorax, &girdle, posture), girdle, adj)
    }

    /// lab_from_thorax for a torso's lean, its direction and twist ([`torso_rotation`]),
    /// pivoting about L5/S1.
    pub fn thorax_pose(&self, torso: &Torso) -> Pose {
        let l5_lab = Vec3::from(self.asset.reference.l5s1_in_lab) * self.scale;
        let l5_th = self.joints.l5s1_in_thorax;
        let rot = torso_rotation(torso.lean, torso.azimuth, torso.twist);
        Pose {
            rot,
            origin: l5_lab - rot * l5_th,
        }
    }

    fn scapula_pose(&self, thorax: &Pose, girdle: &Girdle) -> (Pose, Pose) {
        let clav = Pose {
            rot: thorax.rot * girdle.clavicle.to_rot(),
            origin: thorax.origin,
        };
        let acj = clav.apply(&self.joints.acj_in_clavicle);
        let scap = Pose {
            rot: thorax.rot * girdle.scapula.to_rot(),
            origin: acj,
        };
        (clav, scap)
    }

    /// docs/model.md §4.3: adjust the scapular Euler angles in sequence (α, then β, then γ) by the
    /// smallest change that brings both angles of the scapula outside the ribcage.
    fn apply_ribcage_constraint(
        &self,
        thorax: &Pose,
        girdle: Girdle,
    ) -> (Girdle, RibcageAdjustment) {
        let mut g = girdle;
        let mut adj = RibcageAdjustment::default();
        let Some(cyl) = self.ribcage() else {
            return (g, adj);
        };
        // Penetration depth [m] of the superior and inferior angles into the ribcage (0 if
        // outside). Only the scapular angles change below: the clavicle, the AC joint and the
        // ribcage stay where they are, so each trial angle costs one scapular rotation.
        let (clav, _) = self.scapula_pose(thorax, &g);
        let acj = clav.apply(&self.joints.acj_in_clavicle);
        let p0 = thorax.apply(&cyl.centre);
        let ax = thorax.rot * cyl.axis;
        let corners = [self.joints.sa_in_scapula, self.joints.ai_in_scapula];
        let penetration = |g: &Girdle| -> f64 {
            let scap = Pose {
                rot: thorax.rot * g.scapula.to_rot(),
                origin: acj,
            };
            corners
                .iter()
                .map(|p| {
                    let d = scap.apply(p) - p0;
                    (cyl.radius - (d - ax * d.dot(&ax)).norm()).max(0.0)
                })
                .fold(0.0, f64::max)
        };
        if penetration(&g) <= 0.0 {
            return (g, adj);
        }
        let set = |g: &Girdle, k: usize, d: f64| {
            let mut h = *g;
            match k {
                0 => h.scapula.alpha += d,
                1 => h.scapula.beta += d,
                _ => h.scapula.gamma += d,
            }
            h
        };
        for k in 0..3 {
            // Smallest |δ| ≤ 30° on either side that clears; bisection on the boundary.
            let mut best: Option<f64> = None;
            for sign in [1.0, -1.0] {
                // Doubling search from 0.05° to 30°, then bisection on the boundary.
                let mut lo = 0.0;
                let mut hi = None;
                let mut d = sign * deg(0.05);
                // Once this side's search has passed the change already found on the other
                // side, its boundary cannot be smaller: stop (the answer is the same).
                let beaten = |lo: f64| best.is_some_and(|b: f64| lo.abs() >= b.abs());
                while d.abs() <= deg(30.0) * 1.0001 && !beaten(lo) {
                    if penetration(&set(&g, k, d)) <= 0.0 {
                        hi = Some(d);
                        break;
                    }
                    lo = d;
                    d = (d * 2.0).clamp(-deg(30.0), deg(30.0));
                    if d == lo {
                        break;
                    }
                }
                if let Some(mut hi) = hi {
                    for _ in 0..50 {
                        let mid = 0.5 * (lo + hi);
                        if penetration(&set(&g, k, mid)) <= 0.0 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    if best.is_none_or(|b: f64| hi.abs() < b.abs()) {
                        best = Some(hi);
                    }
                }
            }
            if let Some(d) = best {
                g = set(&g, k, d);
                adj.delta[k] += d;
                return (g, adj);
            }
            // This angle alone cannot clear: take the change that helps most, go on.
            let mut best_d = 0.0;
            let mut best_p = penetration(&g);
            for i in -30..=30 {
                let d = deg(i as f64);
                let p = penetration(&set(&g, k, d));
                if p < best_p {
                    best_p = p;
                    best_d = d;
                }
            }
            g = set(&g, k, best_d);
            adj.delta[k] += best_d;
        }
        adj.unresolved = penetration(&g) > 0.0;
        (g, adj)
    }

    /// Chain the bone poses from the thorax, girdle angles and the distal posture.
    pub fn chain(&self, thorax: &Pose, girdle: &Girdle, posture: &Posture) -> BonePoses {
        let (clav, scap) = self.scapula_pose(thorax, girdle);
        let gh = scap.apply(&self.joints.gh_in_scapula);
        let hum = Pose {
            rot: thorax.rot * posture.humerus.to_rot(),
            origin: gh,
        };
        let ejc = hum.apply(&self.joints.ejc_in_humerus);
        let fore = Pose {
            rot: hum.rot * rot_z(posture.elbow_flexion),
            origin: ejc,
        };
        // The hand turns about forearm +x through WJC; its points are stored in forearm
        // coordinates at zero rotation.
        let wjc_f = self.joints.wjc_in_forearm;
        let hrot = fore.rot * rot_x(posture.forearm_rotation);
        let hand = Pose {
            rot: hrot,
            origin: fore.origin + fore.rot * wjc_f - hrot * wjc_f,
        };
        BonePoses {
            lab_from: [*thorax, clav, scap, hum, fore, hand],
        }
    }

    /// The whole geometry of one frame.
    pub fn frame(&self, posture: &Posture) -> GeometryFrame {
        let (poses, girdle, adj) = self.pose(posture);
        let mut f = self.frame_at(&poses);
        f.girdle = Some(girdle);
        f.ribcage_adjustment = adj;
        f
    }

    /// Geometry for given bone poses (used directly by finite-difference checks).
    pub fn frame_at(&self, poses: &BonePoses) -> GeometryFrame {
        let paths: Vec<MusclePath> = self
            .elements
            .iter()
            .map(|e| element_path(e, &self.wraps, poses))
            .collect();
        let gh = poses.get(Bone::Humerus).origin;
        let ejc = poses.get(Bone::Forearm).origin;
        let flex_axis = poses.get(Bone::Humerus).rot.column(2).into_owned();
        let sternum = poses.get(Bone::Thorax).rot;
        let mut gh_arms = Vec::with_capacity(N_ELEMENTS);
        let mut elbow_arms = Vec::with_capacity(N_ELEMENTS);
        for p in &paths {
            let crosses_gh = p.points.iter().any(|q| q.bone <= Bone::Scapula)
                && p.points.iter().any(|q| q.bone >= Bone::Humerus);
            let crosses_elbow = p.points.iter().any(|q| q.bone <= Bone::Humerus)
                && p.points.iter().any(|q| q.bone >= Bone::Forearm);
            // Moment per unit tension on the distal group of bodies about a joint centre, by the
            // force-on-bodies rule (see MusclePath::body_loads), without allocating.
            let moment_on = |distal: Bone, o: &Vec3| -> Vec3 {
                let mut m = Vec3::zeros();
                for (a, b, u) in p.pulls() {
                    if a.bone >= distal {
                        m += (a.p - o).cross(&u);
                    }
                    if b.bone >= distal {
                        m -= (b.p - o).cross(&u);
                    }
                }
                m
            };
            // About GH on the whole arm (humerus, forearm, hand), in the sternum frame.
            gh_arms.push(crosses_gh.then(|| sternum.transpose() * moment_on(Bone::Humerus, &gh)));
            elbow_arms.push(crosses_elbow.then(|| moment_on(Bone::Forearm, &ejc).dot(&flex_axis)));
        }
        GeometryFrame {
            poses: poses.clone(),
            girdle: None,
            ribcage_adjustment: RibcageAdjustment::default(),
            paths,
            gh_moment_arms: gh_arms,
            elbow_moment_arms: elbow_arms,
        }
    }
}

/// Segment frames of docs/model.md §4.1 in the lab, for reports: (name, lab_from_segment).
pub fn segment_frames(model: &Model, poses: &BonePoses) -> Vec<(&'static str, Pose)> {
    let th = poses.get(Bone::Thorax);
    // Torso frame: the sternum frame tilted about +x so that its xy plane contains C7/T1.
    let c7 = model.lm(Bone::Thorax, "C7");
    let tilt = (-c7.z).atan2(-c7.y);
    let torso = Pose {
        rot: th.rot * rot_x(tilt),
        origin: th.origin,
    };
    let hand = poses.get(Bone::Hand);
    let wjc = hand.apply(&model.lm(Bone::Hand, "WJC"));
    let grip = hand.apply(&model.lm(Bone::Hand, "grip"));
    let ulnar =
        hand.apply(&model.lm(Bone::Hand, "MCP5")) - hand.apply(&model.lm(Bone::Hand, "MCP2"));
    let hx = (grip - wjc).normalize();
    let hy = (ulnar - hx * ulnar.dot(&hx)).normalize();
    let hand_frame = Pose {
        rot: Rot::from_columns(&[hx, hy, hx.cross(&hy)]),
        origin: wjc,
    };
    vec![
        ("sternum", *th),
        ("torso", torso),
        ("clavicle", *poses.get(Bone::Clavicle)),
        ("scapula", *poses.get(Bone::Scapula)),
        ("humerus", *poses.get(Bone::Humerus)),
        ("forearm", *poses.get(Bone::Forearm)),
        ("hand", hand_frame),
    ]
}
