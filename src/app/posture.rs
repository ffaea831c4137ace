//! Posture mode in the app: the mode switch, the angle sliders, the "from the trial's hold"
//! button, and the hand posed by dragging its handle in the 3D view (the reach synthesis' arm
//! IK puts the grip where the pointer is, in the camera's view plane through the grip; the
//! sliders follow).
//!
//! In: the scenario being edited, the shown result's model, the pointer over the view. Out: a
//! new scenario (mode, angles), the handle drawn over the view.

use egui::Color32;
use glam::Vec3 as V3;

use super::state::HandDrag;
use super::ShoulderApp;
use crate::math::Vec3;
use crate::model::geometry::Model;
use crate::motion::reach::{grip_position, solve_arm_continuing, within_ranges};
use crate::scenario::posture::ANGLE_FIELDS;
use crate::scenario::{Mode, PostureAngles, Scenario};
use crate::scene::Scene;

/// Decimals of the angle sliders. egui's slider rounds a value it shows to them on the next
/// frame, so every posture the app sets is rounded first ([`on_slider_steps`]): otherwise an
/// exact angle is solved, then rounded and solved again, and which of the two becomes the
/// plots' "previous" ghost depends on when the first solve finished.
const SLIDER_DECIMALS: usize = 1;

/// `a` with every angle rounded to the sliders' step.
pub(super) fn on_slider_steps(mut a: PostureAngles) -> PostureAngles {
    let k = 10f64.powi(SLIDER_DECIMALS as i32);
    for v in a.values_mut() {
        *v = (*v * k).round() / k;
    }
    a
}

/// Radius of the hand's drag handle [points]; a press within [`HANDLE_GRAB`] of its centre
/// grabs it.
const HANDLE_RADIUS: f32 = 8.0;
/// How near the handle a press grabs it [points].
const HANDLE_GRAB: f32 = 14.0;

/// What the hints of the angle sliders say, in [`ANGLE_FIELDS`] order.
const ANGLE_HINTS: [&str; 8] = [
    "the plane the arm is raised in: 0° abduction (frontal plane), 90° forward flexion",
    "the arm's elevation: 0° hanging, 90° horizontal, 180° overhead",
    "humeral axial rotation γ_h (positive: external)",
    "elbow flexion: 0° extended",
    "forearm rotation about its long axis: 0° palm forward with the arm hanging",
    "torso lean about L5/S1 towards the lean direction (negative: away)",
    "direction of the torso lean: 0° forward, 90° to the right",
    "torso twist about its long axis: positive turns the chest to the right",
];

/// Posture presets one click away (a class's usual postures): (name, plane of elevation,
/// elevation, elbow flexion) [deg], the rest upright with no rotation.
pub const POSTURE_PRESETS: [(&str, f64, f64, f64); 5] = [
    ("hanging", 90.0, 0.0, 0.0),
    ("90° abduction", 0.0, 90.0, 0.0),
    ("90° flexion", 90.0, 90.0, 0.0),
    ("overhead", 90.0, 150.0, 0.0),
    ("reach forward", 90.0, 80.0, 15.0),
];

/// The angles of preset `k` of [`POSTURE_PRESETS`] (within the sliders' ranges).
pub fn posture_preset(k: usize) -> PostureAngles {
    let (_, plane, elevation, elbow) = POSTURE_PRESETS[k.min(POSTURE_PRESETS.len() - 1)];
    PostureAngles {
        plane_deg: plane,
        elevation_deg: elevation,
        rotation_deg: 0.0,
        elbow_deg: elbow,
        forearm_deg: 0.0,
        torso_deg: 0.0,
        lean_azimuth_deg: 0.0,
        twist_deg: 0.0,
    }
    .clamped()
}

/// The presets as buttons; the one clicked poses `s` (posture mode).
pub(super) fn ui_posture_presets(ui: &mut egui::Ui, s: &mut Scenario) {
    ui.horizontal_wrapped(|ui| {
        for (k, (name, ..)) in POSTURE_PRESETS.iter().enumerate() {
            if ui.button(*name).clicked() {
                s.mode = Mode::Posture;
                s.posture = on_slider_steps(posture_preset(k));
            }
        }
    });
}

impl ShoulderApp {
    /// The trial / posture switch at the top of the scenario panel.
    pub(super) fn ui_mode(&self, ui: &mut egui::Ui, s: &mut Scenario) {
        ui.horizontal(|ui| {
            ui.label("mode");
            ui.radio_value(&mut s.mode, Mode::Trial, "trial")
                .on_hover_text("the timed trial: the synthesized reach, or the motion file");
            ui.radio_value(&mut s.mode, Mode::Posture, "posture")
                .on_hover_text(
                    "one posture held still (static loads), posed by the angles or by dragging \
                     the hand in the 3D view, solved on every change",
                );
        });
    }

    /// The angles of posture mode, the button that takes the reach's hold, and a hint about
    /// the handle.
    pub(super) fn ui_posture_angles(&mut self, ui: &mut egui::Ui, s: &mut Scenario) {
        ui_posture_presets(ui, s);
        let values = s.posture.values_mut();
        for ((f, v), hint) in ANGLE_FIELDS.iter().zip(values).zip(ANGLE_HINTS) {
            ui.add(
                egui::Slider::new(v, f.range.inclusive())
                    .text(format!("{} [°]", f.name))
                    .fixed_decimals(SLIDER_DECIMALS),
            )
            .on_hover_text(hint);
        }
        let r = ui
            .button("from the trial's hold")
            .on_hover_text("start from the posture the synthesized reach holds at its target");
        if r.clicked() {
            match self.reach_hold_angles(s) {
                Some(a) => s.posture = on_slider_steps(a),
                None => {
                    self.error = Some(
                        "the reach's target is out of reach for this subject: no hold posture"
                            .into(),
                    )
                }
            }
        }
        ui.label("or drag the hand's handle (the ring at the grip) in the 3D view");
    }

    /// Switch between trial and posture mode, keeping everything else (tests and the panel).
    pub fn set_mode(&mut self, mode: Mode) {
        let mut s = self.settings.scenario.clone();
        s.mode = mode;
        self.set_scenario(s);
    }

    /// Pose posture mode at the synthesized reach's hold ("from the trial's hold"); false when
    /// the target is out of reach.
    pub fn posture_from_reach_hold(&mut self) -> bool {
        let mut s = self.settings.scenario.clone();
        let Some(a) = self.reach_hold_angles(&s) else {
            return false;
        };
        s.posture = on_slider_steps(a);
        self.set_scenario(s);
        true
    }

    /// The hold posture of `s`'s reach target, for its subject.
    fn reach_hold_angles(&self, s: &Scenario) -> Option<PostureAngles> {
        let model = self.model_for(s)?;
        PostureAngles::of_reach_hold(&model, &s.target)
    }

    /// The model of `s`'s subject: the shown result's when it is the same subject and rhythm,
    /// else built from the asset.
    fn model_for(&self, s: &Scenario) -> Option<std::sync::Arc<Model>> {
        if let Some(c) = &self.current {
            if c.scenario.subject == s.subject && c.scenario.alpha_c == s.alpha_c {
                return Some(c.model.clone());
            }
        }
        let asset = crate::model::asset::ModelAsset::default_asset().ok()?;
        let scale = s.subject.scale_factor(&asset);
        let mut m = Model::new(asset, scale);
        m.rhythm = Box::new(crate::model::rhythm::DickersonRhythm { alpha_c: s.alpha_c });
        Some(std::sync::Arc::new(m))
    }

    /// Where the hand's handle is drawn [points, screen]: the grip of the posture being edited,
    /// seen by the view's camera; `None` outside posture mode or before a solve.
    pub fn hand_handle_pos(&self) -> Option<egui::Pos2> {
        let (rect, scene) = (self.viewport_rect?, self.last_scene.as_ref()?);
        let grip = self.edited_grip()?;
        project(scene, rect, grip)
    }

    /// The grip [m] (lab) of the posture being edited, in posture mode with a model shown.
    fn edited_grip(&self) -> Option<V3> {
        let s = &self.settings.scenario;
        let c = self.current.as_ref()?;
        if !s.is_posture() || c.scenario.subject != s.subject {
            return None;
        }
        let g = grip_position(&c.model, &s.posture.posture());
        Some(V3::new(g.x as f32, g.y as f32, g.z as f32))
    }

    /// Drag the hand's handle (posture mode): a press on it starts a drag that moves the grip
    /// in the camera's view plane and re-poses the arm by the reach IK; returns whether the
    /// handle has the pointer (then the view does not orbit).
    pub(super) fn drag_hand(
        &mut self,
        ui: &egui::Ui,
        rect: egui::Rect,
        response: &egui::Response,
        scene: &Scene,
    ) -> bool {
        let Some(grip) = self.edited_grip() else {
            self.hand_drag = None;
            return false;
        };
        let near = |p: Option<egui::Pos2>| {
            p.zip(project(scene, rect, grip))
                .is_some_and(|(p, h)| p.distance(h) <= HANDLE_GRAB)
        };
        if response.drag_started() && near(ui.input(|i| i.pointer.press_origin())) {
            let cam = scene.camera;
            self.camera = Some(cam);
            self.hand_drag = Some(HandDrag {
                origin: grip,
                normal: (V3::from(cam.target) - cam.eye()).normalize_or(V3::NEG_Y),
            });
        }
        if !response.dragged() {
            self.hand_drag = None;
            if near(response.hover_pos()) {
                ui.ctx().set_cursor_icon(egui::CursorIcon::Grab);
            }
            return false;
        }
        // A drag that started elsewhere orbits the view.
        let Some(drag) = self.hand_drag else {
            return false;
        };
        ui.ctx().set_cursor_icon(egui::CursorIcon::Grabbing);
        if let Some(p) = response.interact_pointer_pos() {
            let local = p - rect.min;
            let (o, d) = scene
                .camera
                .ray(local.x, local.y, rect.width(), rect.height());
            let denom = d.dot(drag.normal);
            if denom.abs() > 1e-6 {
                let t = (drag.origin - o).dot(drag.normal) / denom;
                let on_plane = o + d * t;
                let at = self.on_reach_sphere(o, d, on_plane).unwrap_or(on_plane);
                self.move_hand_to(Vec3::new(at.x as f64, at.y as f64, at.z as f64));
            }
        }
        true
    }

    /// The point under the pointer (the ray `o` + t `d`) that needs the smallest change of
    /// posture (issue 33 item 7, D74): where the ray meets the sphere about GH through the grip
    /// (the elbow kept), the meeting point nearer `near` (the drag plane's point); past the
    /// sphere's outline, the ray's point nearest GH (the elbow straightens only as far as the
    /// pointer asks). `None` without a posture being edited.
    fn on_reach_sphere(&self, o: V3, d: V3, near: V3) -> Option<V3> {
        let c = self.current.as_ref()?;
        let posture = self.settings.scenario.posture.posture();
        let gh = c
            .model
            .pose(&posture)
            .0
            .get(crate::model::asset::Bone::Humerus)
            .origin;
        let gh = V3::new(gh.x as f32, gh.y as f32, gh.z as f32);
        let r = self.edited_grip()?.distance(gh);
        let closest = (gh - o).dot(d);
        let miss2 = (o + d * closest).distance_squared(gh);
        if miss2 >= r * r {
            return Some(o + d * closest);
        }
        let half = (r * r - miss2).sqrt();
        let (a, b) = (o + d * (closest - half), o + d * (closest + half));
        Some(if a.distance(near) <= b.distance(near) {
            a
        } else {
            b
        })
    }

    /// Re-pose the arm so that the grip is at `target` [m] (lab) by the reach IK continuing the
    /// posture being edited (its torso lean and forearm rotation kept); a point the arm cannot
    /// reach, a posture outside the joint ranges the reach synthesis keeps to (elbow, clinical
    /// axial rotation, torso: [`within_ranges`]) or outside the sliders' ranges leaves the
    /// posture as it was and says so in the status line. Returns whether the posture moved.
    pub fn move_hand_to(&mut self, target: Vec3) -> bool {
        let mut s = self.settings.scenario.clone();
        let Some(model) = self.model_for(&s) else {
            return false;
        };
        let start = s.posture.posture();
        // The smallest change of posture that puts the grip there: the swivel the posture has
        // is continued, not replaced by the reach synthesis' rule (issue 33 item 7).
        let Some(sol) = solve_arm_continuing(&model, &target, start.torso(), &start) else {
            self.status = "the hand cannot reach there".into();
            return false;
        };
        if let Err((joint, v)) = within_ranges(&sol.posture).or_else(|e| no_farther_out(e, &start))
        {
            self.status = format!(
                "there the {joint} would be {v:.0}°, outside the joint ranges the reach \
                 synthesis keeps to"
            );
            return false;
        }
        let angles = PostureAngles::of_posture(&sol.posture);
        if !angles.within_ranges() {
            self.status = "there the arm would leave the sliders' ranges".into();
            return false;
        }
        s.posture = on_slider_steps(angles);
        self.set_scenario(s);
        true
    }
}

/// A posture outside the reach synthesis' joint ranges at `joint` (angle `v` [deg]) is still
/// taken by the hand drag when the posture it starts from is as far outside or farther (the
/// app's default posture, rotation 0° at 60° of flexion, is 90° of internal rotation, past the
/// 70° the synthesis keeps to): the drag may keep or lessen what the user set, not add to it.
fn no_farther_out(
    (joint, v): (&'static str, f64),
    start: &crate::model::geometry::Posture,
) -> Result<(), (&'static str, f64)> {
    use crate::motion::reach::{axial_rotation, AXIAL_ROTATION_RANGE_DEG, ELBOW_RANGE_DEG};
    let (range, before) = match joint {
        "rotation" => (AXIAL_ROTATION_RANGE_DEG, axial_rotation(start).to_degrees()),
        "elbow" => (ELBOW_RANGE_DEG, start.elbow_flexion.to_degrees()),
        _ => return Err((joint, v)),
    };
    let out = |x: f64| (range.0 - x).max(x - range.1).max(0.0);
    if out(v) <= out(before) + 1e-6 {
        Ok(())
    } else {
        Err((joint, v))
    }
}

/// Where a lab point lands on the screen over the view [points].
fn project(scene: &Scene, rect: egui::Rect, p: V3) -> Option<egui::Pos2> {
    let (x, y, visible) = scene.camera.project(p, rect.width(), rect.height());
    visible.then(|| rect.min + egui::vec2(x, y))
}

/// The handle over the view: a ring at the grip, filled while dragged, and its hint on the
/// side (right, else left) where it covers none of `taken` (the legend, the warnings).
/// Returns the rectangle the handle and its hint take.
pub(super) fn paint_handle(
    painter: &egui::Painter,
    at: egui::Pos2,
    dragging: bool,
    taken: &[egui::Rect],
) -> egui::Rect {
    let ring = Color32::from_rgb(230, 120, 20);
    let fill = if dragging {
        ring
    } else {
        Color32::from_white_alpha(160)
    };
    painter.circle(at, HANDLE_RADIUS, fill, egui::Stroke::new(2.5, ring));
    let ink = Color32::from_rgb(150, 70, 10);
    let galley = painter.layout_no_wrap(
        "drag the hand".into(),
        egui::FontId::proportional(11.0),
        ink,
    );
    let gap = HANDLE_RADIUS + 4.0;
    let right = egui::Align2::LEFT_CENTER.anchor_size(at + egui::vec2(gap, 0.0), galley.size());
    let left = egui::Align2::RIGHT_CENTER.anchor_size(at - egui::vec2(gap, 0.0), galley.size());
    let clear = |r: &egui::Rect| {
        painter.clip_rect().contains_rect(*r) && !taken.iter().any(|t| t.intersects(*r))
    };
    let hint = if clear(&right) || !clear(&left) {
        right
    } else {
        left
    };
    painter.rect_filled(hint.expand(2.0), 3.0, Color32::from_white_alpha(200));
    painter.galley(hint.min, galley, ink);
    hint.union(egui::Rect::from_center_size(
        at,
        egui::Vec2::splat(2.0 * HANDLE_RADIUS + 4.0),
    ))
}
