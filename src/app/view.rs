//! The 3D view panel: orbit and zoom, picking (hover a muscle for its force, click to select),
//! the scene drawn through [`super::viewport::Viewport`], the colour legend, warnings and the
//! scene's labels (the highlighted muscle's name and force); in posture mode the hand's drag
//! handle ([`super::posture`]).
//!
//! In: the scene at the cursor and the pointer. Out: camera, hover and selection; the view.

use egui::Color32;

use super::ShoulderApp;
use crate::model::asset::ELEMENT_NAMES;
use crate::scene::ItemKind;

impl ShoulderApp {
    /// How many times the 3D view has been drawn (None without a GPU): a frame whose picture
    /// is the last one drawn is not drawn again.
    pub fn viewport_draws(&self) -> Option<u64> {
        self.viewport.as_ref().map(|v| v.draws)
    }

    /// The camera of the view as last drawn (the fitted one until the user moves it).
    pub fn last_camera(&self) -> Option<crate::scene::OrbitCamera> {
        self.last_scene.as_ref().map(|s| s.camera)
    }

    pub(super) fn ui_viewport(&mut self, ui: &mut egui::Ui, size: egui::Vec2) {
        let size = egui::vec2(size.x.max(64.0), size.y.max(64.0));
        let ppp = ui.ctx().pixels_per_point();
        let px = [(size.x * ppp).round() as u32, (size.y * ppp).round() as u32];
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        self.viewport_size = [px[0] as f32, px[1] as f32];
        self.viewport_rect = Some(rect);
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
        paint_overlay(&ui.painter_at(rect), rect, &scene);
        self.last_scene = Some(scene);
        if let Some(at) = self.hand_handle_pos() {
            super::posture::paint_handle(&ui.painter_at(rect), at, self.hand_drag.is_some());
        }
    }

    /// Orbit (drag) and zoom (wheel, pinch) the view's camera, starting from `default` until
    /// the user has moved it.
    fn orbit_and_zoom(
        &mut self,
        ui: &egui::Ui,
        rect: egui::Rect,
        response: &egui::Response,
        default: crate::scene::OrbitCamera,
    ) {
        // Orbit (drag: mouse or one finger) and zoom (wheel; a pinch that starts in the view, or
        // ctrl + wheel). While two fingers are down the view only zooms, so a pinch does not
        // also turn it.
        let touch = ui
            .input(|i| i.multi_touch())
            .filter(|t| rect.contains(t.start_pos));
        if response.dragged() && touch.is_none() {
            let d = response.drag_delta();
            let mut cam = self.camera.unwrap_or(default);
            cam.orbit(-d.x * 0.01, d.y * 0.01);
            self.camera = Some(cam);
        }
        let factor = match touch {
            Some(t) => 1.0 / t.zoom_delta,
            None if response.hovered() => {
                ui.input(|i| (-i.smooth_scroll_delta.y * 0.002).exp() / i.zoom_delta())
            }
            None => 1.0,
        };
        if factor != 1.0 {
            let mut cam = self.camera.unwrap_or(default);
            cam.zoom(factor);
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
            if let Some(text) = self.envelope.describe(k) {
                response.clone().on_hover_text(text);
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
                response.clone().on_hover_text(format!(
                    "{n} {}: {:.0} N, {:.1} % of capacity",
                    ELEMENT_NAMES[n - 1],
                    nmfp * s.evaluation.fmax_n[n - 1],
                    nmfp * 100.0
                ));
            }
        }
    }
}

/// The legend, the glyph key, warnings and labels in egui text over the view.
fn paint_overlay(painter: &egui::Painter, rect: egui::Rect, scene: &crate::scene::Scene) {
    // Legend and warnings in egui text over the view.
    let l = &scene.legend;
    let bar = egui::Rect::from_min_size(
        rect.right_top() + egui::vec2(-40.0, 30.0),
        egui::vec2(14.0, (rect.height() * 0.35).max(60.0)),
    );
    let steps = 32;
    for k in 0..steps {
        let t = 1.0 - k as f64 / (steps - 1) as f64;
        let c = l.colormap.at(t);
        let r = egui::Rect::from_min_size(
            bar.min + egui::vec2(0.0, bar.height() * k as f32 / steps as f32),
            egui::vec2(bar.width(), bar.height() / steps as f32 + 1.0),
        );
        painter.rect_filled(
            r,
            0.0,
            Color32::from_rgb(
                (c[0] * 255.0) as u8,
                (c[1] * 255.0) as u8,
                (c[2] * 255.0) as u8,
            ),
        );
    }
    let font = egui::FontId::proportional(11.0);
    painter.text(
        bar.right_top() + egui::vec2(0.0, -14.0),
        egui::Align2::RIGHT_BOTTOM,
        &l.title,
        font.clone(),
        Color32::DARK_GRAY,
    );
    painter.text(
        bar.left_top(),
        egui::Align2::RIGHT_TOP,
        format!("{:.0} ", l.hi),
        font.clone(),
        Color32::DARK_GRAY,
    );
    painter.text(
        bar.left_bottom(),
        egui::Align2::RIGHT_BOTTOM,
        format!("{:.0} ", l.lo),
        font.clone(),
        Color32::DARK_GRAY,
    );
    // The glyph key under the bar.
    for (k, (text, c)) in l.keys.iter().enumerate() {
        let at = bar.right_bottom() + egui::vec2(0.0, 22.0 + 14.0 * k as f32);
        let swatch = egui::Rect::from_min_size(at + egui::vec2(-8.0, -9.0), egui::vec2(8.0, 8.0));
        let col = Color32::from_rgb(
            (c[0] * 255.0) as u8,
            (c[1] * 255.0) as u8,
            (c[2] * 255.0) as u8,
        );
        painter.rect_filled(swatch, 1.0, col);
        painter.text(
            at + egui::vec2(-12.0, 0.0),
            egui::Align2::RIGHT_BOTTOM,
            text,
            font.clone(),
            Color32::DARK_GRAY,
        );
    }
    for (k, w) in scene.warnings.iter().enumerate() {
        painter.text(
            rect.left_top() + egui::vec2(6.0, 6.0 + 14.0 * k as f32),
            egui::Align2::LEFT_TOP,
            w,
            font.clone(),
            Color32::from_rgb(190, 30, 30),
        );
    }
    // Labels (the highlighted muscle's name and force), on a pale plate for legibility.
    for label in &scene.labels {
        let (x, y, visible) =
            scene
                .camera
                .project(glam::Vec3::from(label.anchor), rect.width(), rect.height());
        if visible {
            let at = rect.min + egui::vec2(x + 6.0, y - 6.0);
            let galley = painter.layout_no_wrap(
                label.text.clone(),
                egui::FontId::proportional(13.0),
                Color32::from_rgb(30, 30, 36),
            );
            let plate = egui::Rect::from_min_size(at, galley.size()).expand(3.0);
            painter.rect_filled(plate, 3.0, Color32::from_white_alpha(215));
            painter.galley(at, galley, Color32::from_rgb(30, 30, 36));
        }
    }
}
