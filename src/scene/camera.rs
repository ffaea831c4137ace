//! The orbit camera and its named views. The lab frame is the model's: x to the subject's
//! right, y anterior, z up, origin at the seat-pan centre \[m\].
//!
//! Matrices follow wgpu's conventions (right-handed view space, clip depth 0–1), as
//! `clip_from_world = clip_from_view · view_from_world`.

use glam::{Mat4, Vec3 as V3};

/// Named views.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum View {
    /// From in front of the subject (looking posterior).
    Front,
    /// From behind the subject (the scapula and the posterior muscles).
    Back,
    /// From the subject's right.
    Side,
    /// From above.
    Top,
    /// From in front, to the right and above: the shoulder's muscles and the arm together.
    #[default]
    Oblique,
}

impl View {
    /// All views, for menus.
    pub const ALL: [View; 5] = [
        View::Front,
        View::Back,
        View::Side,
        View::Top,
        View::Oblique,
    ];

    /// Name for menus and command lines.
    pub fn name(self) -> &'static str {
        match self {
            View::Front => "front",
            View::Back => "back",
            View::Side => "side",
            View::Top => "top",
            View::Oblique => "oblique",
        }
    }

    /// Parse a name as [`View::name`] writes it.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == s)
    }

    /// (yaw, pitch) \[rad\]: yaw 0 looks from +y (anterior), 90° from +x (right).
    pub fn angles(self) -> (f32, f32) {
        let d = |x: f32| x.to_radians();
        match self {
            View::Front => (0.0, d(5.0)),
            View::Back => (d(180.0), d(10.0)),
            View::Side => (d(90.0), d(5.0)),
            View::Top => (0.0, d(89.0)),
            View::Oblique => (d(40.0), d(22.0)),
        }
    }
}

/// Nearest and farthest eye distances a zoom goes to [m].
const MIN_DISTANCE: f32 = 0.1;
const MAX_DISTANCE: f32 = 20.0;

/// The part of the picture a fitted camera frames the points in, in normalised device
/// coordinates (x right, y up, both −1 to 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitFrame {
    /// Left and right edges.
    pub x: (f32, f32),
    /// Bottom and top edges.
    pub y: (f32, f32),
}

impl FitFrame {
    /// The whole picture.
    pub const FULL: Self = Self {
        x: (-1.0, 1.0),
        y: (-1.0, 1.0),
    };

    /// The picture less the strip at the right edge where the colour legend, its title and
    /// ticks are drawn (the app's view and [`super::overlay`]: up to 15 % of the width), and
    /// the line of the frame's time and the warnings at the bottom and top (5 %): the model is
    /// framed beside them, not under them.
    pub const BESIDE_LEGEND: Self = Self {
        x: (-1.0, 0.70),
        y: (-0.90, 0.90),
    };

    fn centre(self) -> glam::Vec2 {
        glam::Vec2::new(0.5 * (self.x.0 + self.x.1), 0.5 * (self.y.0 + self.y.1))
    }

    fn half_size(self) -> glam::Vec2 {
        glam::Vec2::new(
            (0.5 * (self.x.1 - self.x.0)).max(0.05),
            (0.5 * (self.y.1 - self.y.0)).max(0.05),
        )
    }
}

/// An orbit camera about a target point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrbitCamera {
    /// The point looked at \[m\], lab frame.
    pub target: [f32; 3],
    /// Azimuth of the eye about the vertical \[rad\]: 0 = in front (+y), π/2 = to the right (+x).
    pub yaw: f32,
    /// Elevation of the eye above the horizontal \[rad\], within ±89°.
    pub pitch: f32,
    /// Eye distance from the target \[m\].
    pub distance: f32,
    /// Vertical field of view \[rad\].
    pub fov_y: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        let (yaw, pitch) = View::Oblique.angles();
        Self {
            target: [0.15, 0.15, 0.55],
            yaw,
            pitch,
            distance: 1.6,
            fov_y: 30f32.to_radians(),
        }
    }
}

impl OrbitCamera {
    /// A camera looking from `view` at the bounding box (lo, hi): [`OrbitCamera::fit_points`]
    /// on its eight corners.
    pub fn fit(view: View, lo: V3, hi: V3, aspect: f32) -> Self {
        let corners: Vec<V3> = (0..8)
            .map(|c| {
                V3::new(
                    if c & 1 == 0 { lo.x } else { hi.x },
                    if c & 2 == 0 { lo.y } else { hi.y },
                    if c & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        Self::fit_points(view, &corners, aspect)
    }

    /// A camera looking from `view` at `points` \[m\], centred on their image and as close as
    /// keeps them all within 92 % of the frame of aspect `aspect` (width / height). Fitting the
    /// points themselves, not their box, lets the subject fill the picture in every view.
    pub fn fit_points(view: View, points: &[V3], aspect: f32) -> Self {
        Self::fit_points_within(view, points, aspect, FitFrame::FULL)
    }

    /// [`OrbitCamera::fit_points`] into the part `frame` of the picture (e.g.
    /// [`FitFrame::BESIDE_LEGEND`]: the legend's strip left free): the points' image is centred
    /// in it and fills 92 % of its tighter side.
    pub fn fit_points_within(view: View, points: &[V3], aspect: f32, frame: FitFrame) -> Self {
        let (yaw, pitch) = view.angles();
        let fov_y = 30f32.to_radians();
        let aspect = aspect.clamp(0.2, 5.0);
        let finite: Vec<V3> = points.iter().copied().filter(|p| p.is_finite()).collect();
        let (lo, hi) = finite.iter().fold(
            (V3::splat(f32::INFINITY), V3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        if finite.is_empty() {
            return Self::default();
        }
        let centre = (lo + hi) * 0.5;
        let radius = ((hi - lo) * 0.5).length().max(0.05);
        let half_y = fov_y * 0.5;
        let half_x = (half_y.tan() * aspect).atan();
        // Start from the bounding sphere (always fits), then alternately re-centre the image
        // of the points and move in until they fill 92 % of the tighter side.
        let mut cam = Self {
            target: centre.to_array(),
            yaw,
            pitch,
            distance: radius / half_y.min(half_x).sin(),
            fov_y,
        };
        for _ in 0..6 {
            let clip = cam.clip_from_world(aspect);
            let (mut nlo, mut nhi) = (
                glam::Vec2::splat(f32::INFINITY),
                glam::Vec2::splat(f32::NEG_INFINITY),
            );
            for p in &finite {
                let c = clip * p.extend(1.0);
                if c.w <= 1e-6 {
                    return cam;
                }
                let n = glam::Vec2::new(c.x / c.w, c.y / c.w);
                nlo = nlo.min(n);
                nhi = nhi.max(n);
            }
            // Re-centre: move the target across the view by the image's offset from the
            // frame's centre.
            let mid = (nlo + nhi) * 0.5 - frame.centre();
            let eye = cam.eye();
            let fwd = (V3::from(cam.target) - eye).normalize_or(V3::NEG_Y);
            let right = fwd.cross(V3::Z).normalize_or(V3::X);
            let up = right.cross(fwd);
            let half_h = cam.distance * half_y.tan();
            let shift = right * mid.x * half_h * aspect + up * mid.y * half_h;
            cam.target = (V3::from(cam.target) + shift).to_array();
            let extent = ((nhi - nlo) * 0.5 / frame.half_size()).max_element();
            if !extent.is_finite() || extent <= 0.0 {
                break;
            }
            // Perspective: the image's extent scales about inversely with the distance to the
            // points; keep the eye outside the bounding sphere.
            let next = (cam.distance - radius * 0.5) * extent / 0.92 + radius * 0.5;
            cam.distance = next.max(radius * 1.05);
        }
        cam
    }

    /// The same camera seen from another named view.
    pub fn with_view(mut self, view: View) -> Self {
        (self.yaw, self.pitch) = view.angles();
        self
    }

    /// Eye position \[m\], lab frame.
    pub fn eye(&self) -> V3 {
        let pitch = self.pitch.clamp(-89f32.to_radians(), 89f32.to_radians());
        let dir = V3::new(
            pitch.cos() * self.yaw.sin(),
            pitch.cos() * self.yaw.cos(),
            pitch.sin(),
        );
        V3::from(self.target) + dir * self.distance
    }

    /// view_from_world.
    pub fn view_from_world(&self) -> Mat4 {
        glam::camera::rh::view::look_at_mat4(self.eye(), V3::from(self.target), V3::Z)
    }

    /// clip_from_view for an image of `aspect` (width / height).
    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        let near = (self.distance * 0.05).max(0.01);
        let far = self.distance * 4.0 + 2.0;
        glam::camera::rh::proj::directx::perspective(self.fov_y, aspect.max(1e-3), near, far)
    }

    /// clip_from_world for an image of `aspect`.
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// Orbit by (dx, dy) \[rad\] (mouse drag).
    pub fn orbit(&mut self, d_yaw: f32, d_pitch: f32) {
        self.yaw += d_yaw;
        self.pitch = (self.pitch + d_pitch).clamp(-89f32.to_radians(), 89f32.to_radians());
    }

    /// Zoom by a factor (> 1 moves away).
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(MIN_DISTANCE, MAX_DISTANCE);
        }
    }

    /// Dolly by `factor` (> 1 moves away) towards the point under pixel (x, y) of a `width` ×
    /// `height` image: the point of the plane through the target facing the eye that the pixel
    /// shows stays under it (zoom at the cursor). Target and eye move along the line through
    /// that point, so the view turns no more than a plain zoom does.
    pub fn zoom_at(&mut self, factor: f32, x: f32, y: f32, width: f32, height: f32) {
        if !(factor.is_finite() && factor > 0.0) {
            return;
        }
        let factor =
            (self.distance * factor).clamp(MIN_DISTANCE, MAX_DISTANCE) / self.distance.max(1e-6);
        let Some(p) = self.on_target_plane(x, y, width, height) else {
            self.zoom(factor);
            return;
        };
        // The cursor's point p stays where it is on the screen when target and distance scale
        // about it by the same factor (similar triangles through the eye).
        let target = V3::from(self.target);
        self.target = (p + (target - p) * factor).to_array();
        self.distance *= factor;
    }

    /// Pan: move the target (and the eye with it) across the view so that what was under pixel
    /// (x0, y0) is under (x1, y1) (a `width` × `height` image), on the plane through the target
    /// facing the eye.
    pub fn pan(&mut self, from: (f32, f32), to: (f32, f32), width: f32, height: f32) {
        let (Some(a), Some(b)) = (
            self.on_target_plane(from.0, from.1, width, height),
            self.on_target_plane(to.0, to.1, width, height),
        ) else {
            return;
        };
        let target = V3::from(self.target) - (b - a);
        if target.is_finite() {
            self.target = target.to_array();
        }
    }

    /// Where the ray through pixel (x, y) meets the plane through the target facing the eye.
    fn on_target_plane(&self, x: f32, y: f32, width: f32, height: f32) -> Option<V3> {
        let (o, d) = self.ray(x, y, width, height);
        let target = V3::from(self.target);
        let normal = (target - self.eye()).normalize_or(V3::NEG_Y);
        let denom = d.dot(normal);
        if denom.abs() < 1e-6 {
            return None;
        }
        let p = o + d * ((target - o).dot(normal) / denom);
        p.is_finite().then_some(p)
    }

    /// The ray through pixel (x, y) of a `width` × `height` image (origin top left): (origin,
    /// unit direction), lab frame.
    pub fn ray(&self, x: f32, y: f32, width: f32, height: f32) -> (V3, V3) {
        let aspect = width / height.max(1.0);
        let ndc_x = 2.0 * x / width.max(1.0) - 1.0;
        let ndc_y = 1.0 - 2.0 * y / height.max(1.0);
        let inv = self.clip_from_world(aspect).inverse();
        let near = inv.project_point3(V3::new(ndc_x, ndc_y, 0.0));
        let far = inv.project_point3(V3::new(ndc_x, ndc_y, 1.0));
        (near, (far - near).normalize_or(V3::NEG_Y))
    }

    /// Where a lab point lands in a `width` × `height` image: (x, y) \[px\] from the top left, and
    /// whether it is in front of the camera.
    pub fn project(&self, p: V3, width: f32, height: f32) -> (f32, f32, bool) {
        let clip = self.clip_from_world(width / height.max(1.0)) * p.extend(1.0);
        if clip.w <= 0.0 {
            return (0.0, 0.0, false);
        }
        let ndc = clip.truncate() / clip.w;
        (
            (ndc.x + 1.0) * 0.5 * width,
            (1.0 - ndc.y) * 0.5 * height,
            ndc.z >= 0.0 && ndc.z <= 1.0,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_views_look_from_where_they_say() {
        let c = OrbitCamera {
            target: [0.0; 3],
            distance: 2.0,
            ..OrbitCamera::default()
        };
        let front = c.with_view(View::Front).eye();
        assert!(front.y > 1.9);
        let side = c.with_view(View::Side).eye();
        assert!(side.x > 1.9);
        let top = c.with_view(View::Top).eye();
        assert!(top.z > 1.9);
    }

    #[test]
    fn ray_and_projection_agree() {
        let c = OrbitCamera::default();
        let p = V3::new(0.2, 0.1, 0.5);
        let (x, y, visible) = c.project(p, 640.0, 480.0);
        assert!(visible);
        let (o, d) = c.ray(x, y, 640.0, 480.0);
        // p lies on the ray.
        let t = (p - o).dot(d);
        assert!((o + d * t).distance(p) < 1e-4);
    }

    /// Zoom at the cursor: the point under the cursor (on the plane through the target) stays
    /// under it while the eye comes closer; a plain zoom would move it towards the centre.
    #[test]
    fn zoom_at_keeps_the_point_under_the_cursor() {
        let (w, h) = (800.0, 600.0);
        let mut c = OrbitCamera::default();
        let (cx, cy) = (620.0, 150.0);
        let p = c.on_target_plane(cx, cy, w, h).expect("on the plane");
        let before = c.distance;
        c.zoom_at(0.5, cx, cy, w, h);
        assert!((c.distance - 0.5 * before).abs() < 1e-5);
        let (x, y, visible) = c.project(p, w, h);
        assert!(
            visible && (x - cx).abs() < 0.5 && (y - cy).abs() < 0.5,
            "{x} {y}"
        );
        // The far clamp: zooming far out stops at the limit, and the cursor's point stays.
        c.zoom_at(1e6, cx, cy, w, h);
        assert!((c.distance - MAX_DISTANCE).abs() < 1e-3);
        let (x, y, _) = c.project(p, w, h);
        assert!((x - cx).abs() < 1.0 && (y - cy).abs() < 1.0, "{x} {y}");
    }

    /// Pan: what was under one pixel is under the other; the view does not turn.
    #[test]
    fn pan_moves_what_is_under_the_pointer_with_it() {
        let (w, h) = (800.0, 600.0);
        let mut c = OrbitCamera::default();
        let p = c.on_target_plane(300.0, 200.0, w, h).expect("on the plane");
        let (yaw, pitch, distance) = (c.yaw, c.pitch, c.distance);
        c.pan((300.0, 200.0), (360.0, 260.0), w, h);
        let (x, y, _) = c.project(p, w, h);
        assert!(
            (x - 360.0).abs() < 0.5 && (y - 260.0).abs() < 0.5,
            "{x} {y}"
        );
        assert_eq!((c.yaw, c.pitch, c.distance), (yaw, pitch, distance));
    }

    /// Fitted beside the legend: the points' image keeps out of the legend's strip at the
    /// right edge.
    #[test]
    fn fit_beside_the_legend_leaves_its_strip_free() {
        let (lo, hi) = (V3::new(-0.2, -0.3, 0.0), V3::new(0.6, 0.7, 1.0));
        let corners: Vec<V3> = (0..8)
            .map(|c| {
                V3::new(
                    if c & 1 == 0 { lo.x } else { hi.x },
                    if c & 2 == 0 { lo.y } else { hi.y },
                    if c & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        for view in View::ALL {
            let c = OrbitCamera::fit_points_within(view, &corners, 1.6, FitFrame::BESIDE_LEGEND);
            let xs: Vec<f32> = corners
                .iter()
                .map(|p| c.project(*p, 1600.0, 1000.0).0)
                .collect();
            let right = xs.iter().copied().fold(f32::MIN, f32::max);
            let left = xs.iter().copied().fold(f32::MAX, f32::min);
            assert!(right <= 0.85 * 1600.0 + 1.0, "{view:?}: {right}");
            assert!(left >= 0.0, "{view:?}: {left}");
        }
    }

    #[test]
    fn fit_contains_the_box() {
        let (lo, hi) = (V3::new(-0.2, -0.3, 0.0), V3::new(0.6, 0.7, 1.0));
        for view in View::ALL {
            let c = OrbitCamera::fit(view, lo, hi, 16.0 / 9.0);
            for corner in 0..8 {
                let p = V3::new(
                    if corner & 1 == 0 { lo.x } else { hi.x },
                    if corner & 2 == 0 { lo.y } else { hi.y },
                    if corner & 4 == 0 { lo.z } else { hi.z },
                );
                let (x, y, vis) = c.project(p, 1600.0, 900.0);
                assert!(vis && (0.0..=1600.0).contains(&x) && (0.0..=900.0).contains(&y));
            }
        }
    }
}
