//! Keyboard shortcuts and playback of the timeline.
//!
//! In: egui's input and clock. Out: the time cursor and the playing state ([`super::Playback`]).

use super::ShoulderApp;

impl ShoulderApp {
    pub(super) fn handle_keys(&mut self, ctx: &egui::Context) {
        // Shortcuts only when no text field has focus.
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        ctx.input(|i| {
            if i.key_pressed(egui::Key::Space) {
                self.playback.toggle();
            }
            if i.key_pressed(egui::Key::F1) {
                self.help = !self.help;
            }
        });
        let (right, left, home) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::ArrowRight),
                i.key_pressed(egui::Key::ArrowLeft),
                i.key_pressed(egui::Key::Home),
            )
        });
        // A posture has one frame: no stepping.
        if self.settings.scenario.is_posture() {
            return;
        }
        if right {
            self.step(1);
        }
        if left {
            self.step(-1);
        }
        if home {
            self.set_time(0.0);
        }
    }

    /// Move the cursor on the app's clock ([`super::Playback::advance`]): at every speed the
    /// trial runs at that factor of the clock, however long a frame takes (slow frames skip
    /// samples).
    pub(super) fn advance_playback(&mut self, ctx: &egui::Context) {
        let now = ctx.input(|i| i.time);
        // A posture is one frame: nothing to play.
        if self
            .current
            .as_ref()
            .is_some_and(|c| c.scenario.is_posture())
        {
            self.playback.playing = false;
        }
        let Some(s) = &self.current else {
            return;
        };
        let ts = &s.evaluation.times_s;
        let (Some(a), Some(b)) = (ts.first().copied(), ts.last().copied()) else {
            return;
        };
        if self
            .playback
            .advance(now, self.settings.speed, (a, b), self.settings.looping)
        {
            ctx.request_repaint();
        }
    }
}
