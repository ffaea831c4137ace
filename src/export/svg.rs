//! Orthographic line drawings of a geometry frame (front, side, top) as SVG, so the geometry can
//! be looked at without a GPU: bones as landmark wireframes, muscle paths, wrap surfaces.
//!
//! In: a [`Model`] and its [`GeometryFrame`]. Out: SVG text.

use std::fmt::Write;

use super::pose::WIREFRAME;
use crate::math::Vec3;
use crate::model::asset::{Bone, WrapKind};
use crate::model::geometry::{GeometryFrame, Model};

/// A view: how lab coordinates map to the page (x right, y down) and its title.
#[derive(Clone, Copy)]
struct View {
    title: &'static str,
    /// Page x = a·p, page y = −b·p.
    a: [f64; 3],
    b: [f64; 3],
}

const VIEWS: [View; 3] = [
    // Seen from the front: the subject's right (+x) appears on the left.
    View {
        title: "front (from anterior)",
        a: [-1.0, 0.0, 0.0],
        b: [0.0, 0.0, 1.0],
    },
    // Seen from the subject's right: anterior (+y) to the right.
    View {
        title: "side (from the right)",
        a: [0.0, 1.0, 0.0],
        b: [0.0, 0.0, 1.0],
    },
    // Seen from above: right to the right, anterior up.
    View {
        title: "top (from above)",
        a: [1.0, 0.0, 0.0],
        b: [0.0, 1.0, 0.0],
    },
];

/// Landmarks drawn as labelled dots.
const LABELLED: [(Bone, &str); 8] = [
    (Bone::Thorax, "IJ"),
    (Bone::Thorax, "C7"),
    (Bone::Scapula, "GH"),
    (Bone::Scapula, "AI"),
    (Bone::Scapula, "TS"),
    (Bone::Scapula, "SA"),
    (Bone::Humerus, "EJC"),
    (Bone::Hand, "grip"),
];

/// A colour per element: hue by Appendix F number.
pub fn element_colour(number: usize) -> String {
    let h = ((number as f64 - 1.0) * 137.508) % 360.0;
    format!("hsl({h:.0},70%,42%)")
}

/// The page size: three square panels side by side.
const PANEL: f64 = 420.0;
const MARGIN: f64 = 20.0;

/// One panel of the page: a view, where its centre lies on the page and the common scale.
struct Panel<'v> {
    view: &'v View,
    /// Page position of the drawing's centre [px].
    ox: f64,
    oy: f64,
    /// Page pixels per metre (the same in every panel).
    scale: f64,
    /// The lab point drawn at (ox, oy) [m].
    centre: Vec3,
}

impl Panel<'_> {
    /// Page coordinates of a lab point.
    fn map(&self, p: &Vec3) -> (f64, f64) {
        let v = self.view;
        let d = p - self.centre;
        let x = v.a[0] * d.x + v.a[1] * d.y + v.a[2] * d.z;
        let y = v.b[0] * d.x + v.b[1] * d.y + v.b[2] * d.z;
        (self.ox + self.scale * x, self.oy - self.scale * y)
    }

    /// The left edge of the panel's frame [px].
    fn left(&self) -> f64 {
        self.ox - PANEL / 2.0
    }
}

/// The centre [m] and the scale [px/m] that fit everything drawn (paths and wireframes) into
/// a panel.
fn fit(model: &Model, f: &GeometryFrame) -> (Vec3, f64) {
    let mut pts: Vec<Vec3> = f
        .paths
        .iter()
        .flat_map(|p| p.points.iter().map(|q| q.p))
        .collect();
    for (bone, chains) in WIREFRAME {
        for c in chains {
            for n in *c {
                if let Some(p) = model.landmark(bone, n) {
                    pts.push(f.poses.get(bone).apply(&p));
                }
            }
        }
    }
    let lo = pts
        .iter()
        .fold(Vec3::repeat(f64::INFINITY), |a, p| a.inf(p));
    let hi = pts
        .iter()
        .fold(Vec3::repeat(f64::NEG_INFINITY), |a, p| a.sup(p));
    let centre = (lo + hi) * 0.5;
    let extent = (hi - lo).max().max(1e-3);
    (centre, (PANEL - 40.0) / extent)
}

/// Draw the frame as an SVG document with three panels.
pub fn draw(model: &Model, f: &GeometryFrame, title: &str) -> String {
    let (panel, margin) = (PANEL, MARGIN);
    let width = 3.0 * panel + 4.0 * margin;
    let height = panel + 2.0 * margin + 60.0;
    let (centre, scale) = fit(model, f);

    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{margin}" y="22" font-size="16">{}</text>"#,
        xml(title)
    );
    for (vi, view) in VIEWS.iter().enumerate() {
        let p = Panel {
            view,
            ox: margin + vi as f64 * (panel + margin) + panel / 2.0,
            oy: 40.0 + panel / 2.0,
            scale,
            centre,
        };
        let _ = writeln!(
            out,
            r##"<rect x="{:.1}" y="40" width="{panel}" height="{panel}" fill="none" stroke="#ccc"/>"##,
            p.left()
        );
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{:.1}" font-size="13">{}</text>"#,
            p.left() + 6.0,
            56.0,
            view.title
        );
        wraps(&mut out, &p, model, f);
        bones(&mut out, &p, model, f);
        landmarks(&mut out, &p, model, f);
        muscles(&mut out, &p, model, f);
        // Scale bar: 10 cm.
        let bx = p.left() + 10.0;
        let by = 40.0 + panel - 12.0;
        let _ = writeln!(
            out,
            r##"<line x1="{bx:.1}" y1="{by:.1}" x2="{:.1}" y2="{by:.1}" stroke="#000" stroke-width="2"/><text x="{bx:.1}" y="{:.1}" font-size="11">10 cm</text>"##,
            bx + scale * 0.1,
            by - 4.0
        );
    }
    legend(&mut out, model, height);
    out.push_str("</svg>\n");
    out
}

/// The wrap surfaces: spheres as circles, cylinders by their silhouette over ±2.5 radii.
fn wraps(out: &mut String, p: &Panel, model: &Model, f: &GeometryFrame) {
    let s = p.scale;
    for w in &model.wraps {
        let pose = f.poses.get(w.bone);
        let c = pose.apply(&w.centre);
        match w.kind {
            WrapKind::Sphere => {
                let (x, y) = p.map(&c);
                let _ = writeln!(
                    out,
                    r##"<circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="#f2e6c9" fill-opacity="0.35" stroke="#b89b5e" stroke-dasharray="3,2"/>"##,
                    s * w.radius
                );
            }
            WrapKind::Cylinder => {
                let ax = pose.rot * w.axis;
                let view_n = Vec3::from(p.view.a).cross(&Vec3::from(p.view.b));
                let across = ax.cross(&view_n);
                if across.norm() < 1e-6 {
                    let (x, y) = p.map(&c);
                    let _ = writeln!(
                        out,
                        r##"<circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" fill="none" stroke="#7aa6c2" stroke-dasharray="5,3"/>"##,
                        s * w.radius
                    );
                } else {
                    let across = across.normalize() * w.radius;
                    for sgn in [-1.0, 1.0] {
                        let (x1, y1) = p.map(&(c + across * sgn - ax * 2.5 * w.radius));
                        let (x2, y2) = p.map(&(c + across * sgn + ax * 2.5 * w.radius));
                        let _ = writeln!(
                            out,
                            r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#7aa6c2" stroke-dasharray="5,3"/>"##
                        );
                    }
                }
            }
        }
    }
}

/// The bones as landmark wireframes.
fn bones(out: &mut String, p: &Panel, model: &Model, f: &GeometryFrame) {
    for (bone, chains) in WIREFRAME {
        let pose = f.poses.get(bone);
        for chain in chains {
            let pts: Vec<String> = chain
                .iter()
                .filter_map(|n| model.landmark(bone, n))
                .map(|q| {
                    let (x, y) = p.map(&pose.apply(&q));
                    format!("{x:.1},{y:.1}")
                })
                .collect();
            let _ = writeln!(
                out,
                r##"<polyline points="{}" fill="none" stroke="#555" stroke-width="{}" stroke-linejoin="round"/>"##,
                pts.join(" "),
                if bone == Bone::Thorax { 1.5 } else { 3.0 }
            );
        }
    }
}

/// The key landmarks as labelled dots.
fn landmarks(out: &mut String, p: &Panel, model: &Model, f: &GeometryFrame) {
    for (bone, name) in LABELLED {
        if let Some(q) = model.landmark(bone, name) {
            let (x, y) = p.map(&f.poses.get(bone).apply(&q));
            let _ = writeln!(
                out,
                r##"<circle cx="{x:.1}" cy="{y:.1}" r="2.5" fill="#333"/><text x="{:.1}" y="{:.1}" font-size="9" fill="#333">{name}</text>"##,
                x + 3.0,
                y - 3.0
            );
        }
    }
}

/// The muscle paths, each with its number and name as a tooltip.
fn muscles(out: &mut String, p: &Panel, model: &Model, f: &GeometryFrame) {
    for path in &f.paths {
        let pts: Vec<String> = path
            .points
            .iter()
            .map(|q| {
                let (x, y) = p.map(&q.p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        let _ = writeln!(
            out,
            r#"<polyline points="{}" fill="none" stroke="{}" stroke-width="1.3" stroke-opacity="0.9"><title>{} {}</title></polyline>"#,
            pts.join(" "),
            element_colour(path.number),
            path.number,
            xml(&model.elements[path.number - 1].name)
        );
    }
}

/// The legend: element numbers in their colours and a line that explains the drawing.
fn legend(out: &mut String, model: &Model, height: f64) {
    let margin = MARGIN;
    let mut x = margin;
    let y = height - 26.0;
    for e in &model.elements {
        let _ = writeln!(
            out,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="10" fill="{}">{}</text>"#,
            element_colour(e.number),
            e.number
        );
        x += 22.0;
    }
    let _ = writeln!(
        out,
        r##"<text x="{margin}" y="{:.1}" font-size="11" fill="#333">muscle elements by Appendix F number (hover a path for its name); grey: bones; dashed: humeral-head spheres and ribcage cylinder</text>"##,
        height - 8.0
    );
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
