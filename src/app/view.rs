//! The 3D view panel: orbit and zoom, picking (hover a muscle for its force, click to select),
//! the scene drawn through [`super::viewport::Viewport`], the colour legend, warnings and the
//! scene's labels (the highlighted muscle's name and force); in posture mode the hand's drag
//! handle ([`super::posture`]).
//!
//! In: the scene at the cursor and the pointer. Out: camera, hover and selection; the view.
//!
//! The camera holds still unless the user moves it (issue 33 item 6): it is framed once
//! ([`Framing`]: on the points of [`crate::scene::framing_points`], which hold the head and the
//! arm's usual range, beside the legend's strip) and kept as the posture, the time or the trial
//! change; a named view, another subject, the envelope shown or hidden, a much changed aspect
//! or "reset view" frame it again. Drag orbits, right-, middle- or shift-drag pans, the wheel
//! (or a pinch) dollies towards the point under the pointer.

use egui::Color32;

use super::state::Framing;
use super::ShoulderApp;
use crate::model::asset::ELEMENT_NAMES;
use crate::scene::overlay::{place_labels, wrap_text, Area};
use crate::scene::{ItemKind, OrbitCamera, SceneSource};

impl ShoulderApp {
    /// How many times the 3D view has been drawn (None without a GPU): a frame whose picture
    /// is the last one drawn is not drawn again.
    pub fn viewport_draws(&self) -> Option<u64> {
        self.viewport.as_ref().map(|v| v.draws)
    }

    /// The scene the view last drew (its camera, items and labels; for tests).
    pub fn last_scene(&self) -> Option<&crate::scene::Scene> {
        self.last_scene.as_ref()
    }

    /// The camera of the view as last drawn (the fitted one until the user moves it).
    pub fn last_camera(&self) -> Option<crate::scene::OrbitCamera> {
        self.last_scene.as_ref().map(|s| s.camera)
    }

    /// What the view would be framed for now, with a camera fitted to `src` (and the
    /// envelope's points when it is shown) at `aspect`.
    fn framing_for(&self, src: &SceneSource, aspect: f32) -> Framing {
        let view = self.settings.view;
        let mut points = crate::scene::framing_points(src);
        let envelope = match (&self.envelope.result, self.envelope.show) {
            (Some((env, _)), true) => {
                points.extend(
                    env.positions()
                        .iter()
                        .map(|p| glam::Vec3::new(p.x as f32, p.y as f32, p.z as f32)),
                );
                true
            }
            _ => false,
        };
        Framing {
            camera: OrbitCamera::fit_points_within(
                view,
                &points,
                aspect,
                crate::scene::FitFrame::BESIDE_LEGEND,
            ),
            view,
            scale: src.model.scale,
            envelope,
            aspect,
        }
    }

    /// The camera the view shows `src` with: the user's, else the kept framing while it still
    /// serves, else a new framing (kept by the next draw).
    pub(super) fn view_camera(&self, src: &SceneSource, aspect: f32) -> OrbitCamera {
        if let Some(c) = self.camera {
            return c;
        }
        let envelope = self.envelope.show && self.envelope.result.is_some();
        match self.framing {
            Some(f)
                if f.serves(&Framing {
                    view: self.settings.view,
                    scale: src.model.scale,
                    envelope,
                    aspect,
                    ..f
                }) =>
            {
                f.camera
            }
            _ => self.framing_for(src, aspect).camera,
        }
    }

    /// Frame the view again from the named view ("reset view"): the user's camera is dropped.
    pub fn reset_view(&mut self) {
        self.camera = None;
        self.framing = None;
    }

    /// Keep the framing the view was drawn with, when it was a new one.
    fn keep_framing(&mut self, aspect: f32) {
        if self.camera.is_some() {
            return;
        }
        let Some(s) = self.current.as_ref() else {
            return;
        };
        let Some(bones) = self.shown_bones() else {
            return;
        };
        let src = SceneSource {
            model: &s.model,
            evaluation: &s.evaluation,
            bones,
            stability_multiplier: s.scenario.theta,
            first_frame: 0,
        };
        let envelope = self.envelope.show && self.envelope.result.is_some();
        let serves = self.framing.is_some_and(|f| {
            f.serves(&Framing {
                view: self.settings.view,
                scale: src.model.scale,
                envelope,
                aspect,
                ..f
            })
        });
        if !serves {
            self.framing = Some(self.framing_for(&src, aspect));
        }
    }

    pub(super) fn ui_viewport(&mut self, ui: &mut egui::Ui, size: egui::Vec2) {
        let size = egui::vec2(size.x.max(64.0), size.y.max(64.0));
        let ppp = ui.ctx().pixels_per_point();
        let px = [(size.x * ppp).round() as u32, (size.y * ppp).round() as u32];
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        self.viewport_size = [px[0] as f32, px[1] as f32];
        self.viewport_rect = Some(rect);
        self.keep_framing(size.x / size.y);
        let Some(scene) = self.scene(size.x / size.y) else {
            ui.put(rect, egui::Label::new("solving…"));
            return;
        };
        // A drag that starts on the hand's handle poses the arm; any other orbits the view.
        if !self.drag_hand(ui, rect, &response, &scene) {
            self.orbit_and_zoom(ui, rect, &response, scene.camera);
        }
        self.pick(&scene, &response, rect, size);
        // Rebuild only when the hover changed what is highlighted.
        let highlighted = |kinds: &dyn Fn(&ItemKind) -> bool| {
            scene
                .items
                .iter()
                .find(|i| i.flags.highlighted && kinds(&i.kind))
                .map(|i| i.kind.clone())
        };
        let before = (
            highlighted(&|k| matches!(k, ItemKind::Muscle(_))),
            highlighted(&|k| matches!(k, ItemKind::EnvelopePoint(_))),
        );
        let now = (
            self.hovered
                .or(self.hovered_in_list)
                .or(self.selected)
                .map(ItemKind::Muscle),
            self.envelope.hovered.map(ItemKind::EnvelopePoint),
        );
        let scene = if before == now {
            scene
        } else {
            self.scene(size.x / size.y).unwrap_or(scene)
        };
        let texture = match (&self.gpu, &mut self.viewport) {
            (Some(rs), Some(vp)) => vp.draw(rs, &scene, px),
            _ => None,
        };
        match texture {
            Some(id) => {
                ui.painter().image(
                    id,
                    rect,
                    egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                    Color32::WHITE,
                );
            }
            None => {
                ui.put(
                    rect,
                    egui::Label::new("no GPU: the 3D view is not available"),
                );
            }
        }
        self.last_scene = Some(scene);
        let handle = self.hand_handle_pos();
        let Some(scene) = self.last_scene.as_ref() else {
            return;
        };
        let mut taken = paint_legend(&ui.painter_at(rect), rect, scene);
        if let Some(at) = handle {
            let r = super::posture::paint_handle(
                &ui.painter_at(rect),
                at,
                self.hand_drag.is_some(),
                &taken,
            );
            taken.push(r);
        }
        paint_labels(&ui.painter_at(rect), rect, scene, &taken);
        let reset = ui.put(
            egui::Rect::from_min_size(
                rect.left_bottom() + egui::vec2(6.0, -26.0),
                egui::vec2(80.0, 20.0),
            ),
            egui::Button::new("reset view").small(),
        );
        if reset
            .on_hover_text("frame the model again from the named view (View menu)")
            .clicked()
        {
            self.reset_view();
        }
    }

    /// Orbit (drag), pan (right-, middle- or shift-drag) and dolly at the pointer (wheel,
    /// pinch) the view's camera, starting from `default` until the user has moved it.
    fn orbit_and_zoom(
        &mut self,
        ui: &egui::Ui,
        rect: egui::Rect,
        response: &egui::Response,
        default: crate::scene::OrbitCamera,
    ) {
        // While two fingers are down the view only zooms, so a pinch does not also turn it.
        let touch = ui
            .input(|i| i.multi_touch())
            .filter(|t| rect.contains(t.start_pos));
        let (w, h) = (rect.width(), rect.height());
        let local = |p: egui::Pos2| (p.x - rect.min.x, p.y - rect.min.y);
        let shift = ui.input(|i| i.modifiers.shift);
        let panning = response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (shift && response.dragged_by(egui::PointerButton::Primary));
        if response.dragged() && touch.is_none() {
            let d = response.drag_delta();
            let mut cam = self.camera.unwrap_or(default);
            match response.interact_pointer_pos() {
                Some(p) if panning => cam.pan(local(p - d), local(p), w, h),
                _ if panning => {}
                _ => cam.orbit(-d.x * 0.01, d.y * 0.01),
            }
            self.camera = Some(cam);
        }
        let (factor, at) = match touch {
            Some(t) => (1.0 / t.zoom_delta, Some(t.center_pos)),
            None if response.hovered() => (
                ui.input(|i| (-i.smooth_scroll_delta.y * 0.002).exp() / i.zoom_delta()),
                response.hover_pos(),
            ),
            None => (1.0, None),
        };
        if factor != 1.0 {
            let mut cam = self.camera.unwrap_or(default);
            match at {
                Some(p) => {
                    let (x, y) = local(p);
                    cam.zoom_at(factor, x, y, w, h);
                }
                None => cam.zoom(factor),
            }
            self.camera = Some(cam);
        }
    }

    /// The muscle under the pointer is hovered (highlighted, with its force as a tooltip); a
    /// click selects it.
    fn pick(
        &mut self,
        scene: &crate::scene::Scene,
        response: &egui::Response,
        rect: egui::Rect,
        size: egui::Vec2,
    ) {
        // Picking: the muscle under the cursor is highlighted, a click selects it.
        let mut hovered = None;
        let mut point = None;
        if let Some(pos) = response.hover_pos() {
            let local = pos - rect.min;
            if let Some(id) = scene.pick(local.x, local.y, size.x, size.y) {
                match scene.item(id).map(|i| i.kind.clone()) {
                    Some(ItemKind::Muscle(n)) => hovered = Some(n),
                    Some(ItemKind::EnvelopePoint(k)) => point = Some(k),
                    _ => {}
                }
            }
        }
        self.hovered = hovered;
        self.envelope.hovered = point;
        if let Some(k) = point {
            // At the pointer, not at the corner of the view (the view is one big widget).
            if let Some(text) = self.envelope.describe(k) {
                response.clone().on_hover_text_at_pointer(text);
            }
            if response.clicked() {
                self.open_envelope_point(k);
            }
            return;
        }
        if response.clicked() {
            self.selected = hovered;
        }
        if let Some(n) = hovered {
            let f = self.frame().unwrap_or(0);
            if let Some(s) = &self.current {
                let nmfp = s.evaluation.frames[f].nmfp[n - 1];
                response.clone().on_hover_text_at_pointer(format!(
                    "{n} {}: {:.0} N, {:.1} % of capacity",
                    ELEMENT_NAMES[n - 1],
                    nmfp * s.evaluation.fmax_n[n - 1],
                    nmfp * 100.0
                ));
            }
        }
    }
}

fn colour32(c: [f32; 4]) -> Color32 {
    Color32::from_rgb(
        (c[0] * 255.0) as u8,
        (c[1] * 255.0) as u8,
        (c[2] * 255.0) as u8,
    )
}

/// A pale plate under text over the view, so that it reads over the model or the envelope.
fn plate(painter: &egui::Painter, r: egui::Rect) {
    painter.rect_filled(r.expand(2.0), 3.0, Color32::from_white_alpha(200));
}

/// The legend (title, colour bar, its ends, the glyph key) and the warnings in egui text over
/// the view, each on a plate; returns the rectangles they took, which labels and the hand's
/// handle keep clear of.
fn paint_legend(
    painter: &egui::Painter,
    rect: egui::Rect,
    scene: &crate::scene::Scene,
) -> Vec<egui::Rect> {
    let l = &scene.legend;
    let font = egui::FontId::proportional(11.0);
    let ink = Color32::DARK_GRAY;
    let mut taken = Vec::new();
    let text = |at: egui::Pos2, align: egui::Align2, s: &str, colour: Color32| {
        let galley = painter.layout_no_wrap(s.to_owned(), font.clone(), colour);
        let r = align.anchor_size(at, galley.size());
        plate(painter, r);
        painter.galley(r.min, galley, colour);
        r
    };
    let title = text(
        rect.right_top() + egui::vec2(-8.0, 6.0),
        egui::Align2::RIGHT_TOP,
        &l.title,
        ink,
    );
    taken.push(title);
    let bar = egui::Rect::from_min_size(
        egui::pos2(rect.right() - 40.0, title.bottom() + 8.0),
        egui::vec2(14.0, (rect.height() * 0.35).max(60.0)),
    );
    let steps = 32;
    for k in 0..steps {
        let t = 1.0 - k as f64 / (steps - 1) as f64;
        let r = egui::Rect::from_min_size(
            bar.min + egui::vec2(0.0, bar.height() * k as f32 / steps as f32),
            egui::vec2(bar.width(), bar.height() / steps as f32 + 1.0),
        );
        painter.rect_filled(r, 0.0, colour32(l.colormap.at(t)));
    }
    taken.push(bar);
    taken.push(text(
        bar.left_top(),
        egui::Align2::RIGHT_TOP,
        &format!("{:.0} ", l.hi),
        ink,
    ));
    taken.push(text(
        bar.left_bottom(),
        egui::Align2::RIGHT_BOTTOM,
        &format!("{:.0} ", l.lo),
        ink,
    ));
    // The glyph key under the bar.
    for (k, (s, c)) in l.keys.iter().enumerate() {
        let at = bar.right_bottom() + egui::vec2(0.0, 22.0 + 15.0 * k as f32);
        let swatch = egui::Rect::from_min_size(at + egui::vec2(-8.0, -9.0), egui::vec2(8.0, 8.0));
        plate(painter, swatch);
        painter.rect_filled(swatch, 1.0, colour32(*c));
        taken.push(swatch);
        taken.push(text(
            at + egui::vec2(-12.0, 0.0),
            egui::Align2::RIGHT_BOTTOM,
            s,
            ink,
        ));
    }
    // Warnings top left, wrapped to the width left of the legend's title and bar (the
    // envelope's count of points solved ran into the title), one line under another.
    let free = (title.left().min(bar.left() - 30.0) - rect.left() - 16.0).max(120.0);
    let mut y = rect.top() + 6.0;
    for w in &scene.warnings {
        let lines = wrap_text(w, free, &mut |t| {
            painter
                .layout_no_wrap(t.to_owned(), font.clone(), ink)
                .size()
                .x
        });
        for line in lines {
            let r = text(
                egui::pos2(rect.left() + 6.0, y),
                egui::Align2::LEFT_TOP,
                &line,
                Color32::from_rgb(190, 30, 30),
            );
            y = r.bottom() + 2.0;
            taken.push(r);
        }
    }
    taken
}

/// The scene's labels (the highlighted muscle's name and force, the moment arm, the most
/// loaded muscles') placed without overlap and clear of `taken`
/// ([`crate::scene::overlay::place_labels`]), each on a plate, with a leader line when it sits
/// away from its anchor.
fn paint_labels(
    painter: &egui::Painter,
    rect: egui::Rect,
    scene: &crate::scene::Scene,
    taken: &[egui::Rect],
) {
    let font = egui::FontId::proportional(13.0);
    let ink = Color32::from_rgb(30, 30, 36);
    let keep_out: Vec<Area> = taken
        .iter()
        .map(|r| {
            Area {
                x0: r.left() - rect.left(),
                y0: r.top() - rect.top(),
                x1: r.right() - rect.left(),
                y1: r.bottom() - rect.top(),
            }
            .expand(3.0)
        })
        .collect();
    let placed = place_labels(
        &scene.labels,
        &scene.camera,
        rect.width(),
        rect.height(),
        &mut |t| {
            let s = painter
                .layout_no_wrap(t.to_owned(), font.clone(), ink)
                .size();
            (s.x, s.y)
        },
        &keep_out,
    );
    for p in placed {
        let at = rect.min + egui::vec2(p.area.x0, p.area.y0);
        if p.leader {
            let (x, y) = p.area.nearest(p.anchor.0, p.anchor.1);
            painter.line_segment(
                [
                    rect.min + egui::vec2(p.anchor.0, p.anchor.1),
                    rect.min + egui::vec2(x, y),
                ],
                egui::Stroke::new(1.0, Color32::from_gray(90)),
            );
        }
        let galley = painter.layout_no_wrap(scene.labels[p.index].text.clone(), font.clone(), ink);
        plate(
            painter,
            egui::Rect::from_min_size(at, galley.size()).expand(1.0),
        );
        painter.galley(at, galley, ink);
    }
}
