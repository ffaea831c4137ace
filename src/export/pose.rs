//! Machine- and human-readable reports of a geometry frame (the `pose` command).
//!
//! In: a [`Model`] and its [`GeometryFrame`] (and, for the forces, the posture's
//! [`StaticHoldReport`]). Out: a serialisable [`PoseReport`] and a text table.

use serde::Serialize;

use crate::math::{Euler321, Pose};
use crate::model::asset::Bone;
use crate::model::geometry::{segment_frames, GeometryFrame, Model};
use crate::model::wrap::WrapState;

use super::static_hold::StaticHoldReport;

/// One bone or segment frame in the lab: origin \[m\] and axes (columns of lab_from_segment).
#[derive(Clone, Debug, Serialize)]
pub struct FrameReport {
    /// Segment name.
    pub name: String,
    /// Origin \[m\], lab frame.
    pub origin_m: [f64; 3],
    /// +x, +y, +z axes in the lab frame.
    pub axes: [[f64; 3]; 3],
}

/// One element's geometry.
#[derive(Clone, Debug, Serialize)]
pub struct ElementReport {
    /// Appendix F number.
    pub number: usize,
    /// Name.
    pub name: String,
    /// Path length \[m\].
    pub length_m: f64,
    /// Wrap state.
    pub wrap: WrapState,
    /// Moment arm about GH \[m\], sternum frame x, y, z (null if it does not cross GH).
    pub gh_moment_arm_m: Option<[f64; 3]>,
    /// Elbow flexion moment arm \[m\] (null if it does not cross the elbow).
    pub elbow_moment_arm_m: Option<f64>,
    /// Path polyline \[m\], lab frame.
    pub path_m: Vec<[f64; 3]>,
}

/// The whole `pose` report.
#[derive(Clone, Debug, Serialize)]
pub struct PoseReport {
    /// Scale factor applied to the reference body.
    pub scale: f64,
    /// Rhythm used.
    pub rhythm: String,
    /// Clavicle Euler angles (3, −2, 1) in the sternum frame \[deg\].
    pub clavicle_deg: Option<[f64; 3]>,
    /// Scapula Euler angles (3, −2, 1) in the sternum frame \[deg\], after the ribcage constraint.
    pub scapula_deg: Option<[f64; 3]>,
    /// Ribcage adjustment of the scapular angles \[deg\] (α, β, γ).
    pub ribcage_adjustment_deg: [f64; 3],
    /// True if the ribcage constraint could not be met.
    pub ribcage_unresolved: bool,
    /// Segment frames (docs/model.md §4.1).
    pub frames: Vec<FrameReport>,
    /// The 38 elements.
    pub elements: Vec<ElementReport>,
    /// The posture solved as a static hold (muscle and joint contact forces), when solved for
    /// ([`PoseReport::with_static_hold`]).
    pub static_hold: Option<StaticHoldReport>,
}

fn frame_report(name: &str, p: &Pose) -> FrameReport {
    let col = |i: usize| [p.rot[(0, i)], p.rot[(1, i)], p.rot[(2, i)]];
    FrameReport {
        name: name.to_string(),
        origin_m: [p.origin.x, p.origin.y, p.origin.z],
        axes: [col(0), col(1), col(2)],
    }
}

impl PoseReport {
    /// Build the report.
    pub fn new(model: &Model, f: &GeometryFrame) -> Self {
        let deg3 = |e: &Euler321| e.degrees();
        let frames = segment_frames(model, &f.poses)
            .iter()
            .map(|(n, p)| frame_report(n, p))
            .collect();
        let elements = f
            .paths
            .iter()
            .enumerate()
            .map(|(i, p)| ElementReport {
                number: p.number,
                name: model.elements[i].name.clone(),
                length_m: p.length,
                wrap: p.wrap_state,
                gh_moment_arm_m: f.gh_moment_arms[i].map(|m| [m.x, m.y, m.z]),
                elbow_moment_arm_m: f.elbow_moment_arms[i],
                path_m: p.points.iter().map(|q| [q.p.x, q.p.y, q.p.z]).collect(),
            })
            .collect();
        let adj = f.ribcage_adjustment.delta;
        Self {
            scale: model.scale,
            rhythm: model.rhythm.name(),
            clavicle_deg: f.girdle.map(|g| deg3(&g.clavicle)),
            scapula_deg: f.girdle.map(|g| deg3(&g.scapula)),
            ribcage_adjustment_deg: [
                adj[0].to_degrees(),
                adj[1].to_degrees(),
                adj[2].to_degrees(),
            ],
            ribcage_unresolved: f.ribcage_adjustment.unresolved,
            frames,
            elements,
            static_hold: None,
        }
    }

    /// The report with the posture's forces.
    pub fn with_static_hold(self, hold: Option<StaticHoldReport>) -> Self {
        Self {
            static_hold: hold,
            ..self
        }
    }

    /// A plain-text table for people.
    pub fn to_text(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(s, "scale {:.4}  rhythm {}", self.scale, self.rhythm);
        if let (Some(c), Some(sc)) = (self.clavicle_deg, self.scapula_deg) {
            let _ = writeln!(
                s,
                "clavicle (α, β, γ) = ({:.1}, {:.1}, {:.1})°   scapula = ({:.1}, {:.1}, {:.1})°",
                c[0], c[1], c[2], sc[0], sc[1], sc[2]
            );
        }
        let a = self.ribcage_adjustment_deg;
        let _ = writeln!(
            s,
            "ribcage adjustment of the scapula (α, β, γ) = ({:.2}, {:.2}, {:.2})°{}",
            a[0],
            a[1],
            a[2],
            if self.ribcage_unresolved {
                "  UNRESOLVED"
            } else {
                ""
            }
        );
        let _ = writeln!(s, "\nsegment frames (lab, m):");
        for f in &self.frames {
            let o = f.origin_m;
            let _ = writeln!(
                s,
                "  {:<9} origin ({:+.4}, {:+.4}, {:+.4})  x ({:+.3}, {:+.3}, {:+.3})  z ({:+.3}, {:+.3}, {:+.3})",
                f.name, o[0], o[1], o[2], f.axes[0][0], f.axes[0][1], f.axes[0][2], f.axes[2][0], f.axes[2][1], f.axes[2][2]
            );
        }
        let _ = writeln!(
            s,
            "\n  #  element                           length_mm  wrap               GH arm x/y/z (mm)        elbow (mm)"
        );
        for e in &self.elements {
            let gh = e
                .gh_moment_arm_m
                .map(|m| {
                    format!(
                        "{:+7.1} {:+7.1} {:+7.1}",
                        m[0] * 1e3,
                        m[1] * 1e3,
                        m[2] * 1e3
                    )
                })
                .unwrap_or_else(|| format!("{:>23}", "-"));
            let el = e
                .elbow_moment_arm_m
                .map(|m| format!("{:+7.1}", m * 1e3))
                .unwrap_or_else(|| "      -".into());
            let wrap = serde_json::to_value(e.wrap)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default();
            let _ = writeln!(
                s,
                " {:>2}  {:<33} {:>9.1}  {:<17}  {}  {}",
                e.number,
                e.name,
                e.length_m * 1e3,
                wrap,
                gh,
                el
            );
        }
        if let Some(h) = &self.static_hold {
            s.push_str(&h.to_text());
        }
        s
    }
}

/// Landmark chains drawn as each bone's wireframe.
pub const WIREFRAME: [(Bone, &[&[&str]]); 6] = [
    (
        Bone::Thorax,
        &[
            &["C7", "T8"],
            &["IJ", "PX"],
            &["C7", "IJ"],
            &["T8", "PX"],
            &["SCJ", "IJ"],
        ],
    ),
    (Bone::Clavicle, &[&["SCJ", "ACJ"]]),
    (
        Bone::Scapula,
        &[
            &["ACJ", "AA", "TS"],
            &["SA", "TS", "AI", "glenoid_centre", "SA"],
            &["glenoid_centre", "coracoid"],
            &["ACJ", "GH"],
        ],
    ),
    (Bone::Humerus, &[&["GH", "EJC"], &["EL", "EM"]]),
    (Bone::Forearm, &[&["EJC", "RS", "WJC", "US", "EJC"]]),
    (Bone::Hand, &[&["WJC", "MCP2", "grip", "MCP5", "WJC"]]),
];
