//! The settings remembered between runs ([`Settings`]), kept by the app itself: as JSON in a
//! file on the desktop (`$XDG_CONFIG_HOME/shoulderlab/settings.json`, else
//! `~/.config/shoulderlab/settings.json`) and in the page's local storage in the browser
//! (key `shoulderlab.settings.json`), through [`super::platform::load_settings`] and
//! [`super::platform::save_settings`]. (eframe's own persistence would bring RON and serde
//! for all of egui's state into the browser's module, which remembers nothing else.)
//!
//! In: the stored text at start-up; the settings after every frame. Out: the settings to start
//! from (or the defaults, with a sentence for the status line when the stored ones could not be
//! read: those are set aside, never silently overwritten), and the text written back at most
//! once a second after a change, and when the app closes.

use std::time::Duration;

use super::platform::{self, Instant};
use super::state::Settings;

/// The shortest time between two writes.
const SAVE_EVERY: Duration = Duration::from_secs(1);

/// What was last written, and since when a change waits.
pub struct SettingsStore {
    /// The settings last written or read (None: none yet), compared after every frame; they are
    /// serialized only to be written.
    written: Option<Settings>,
    waiting_since: Option<Instant>,
}

impl SettingsStore {
    /// The remembered settings (None: nothing stored, or unreadable) and a sentence for the
    /// status line if something went wrong, with the store that keeps them from now on.
    pub fn open() -> (Option<Settings>, Option<String>, Self) {
        let (settings, note) = match platform::load_settings() {
            Ok(None) => (None, None),
            Ok(Some(stored)) => match serde_json::from_str::<Settings>(&stored.text) {
                Ok(s) => (Some(s), None),
                Err(e) => {
                    let kept = platform::set_settings_aside(&stored.text);
                    let kept = match kept {
                        Ok(place) => format!("kept as {place}"),
                        Err(e) => format!("and could not be set aside: {e}"),
                    };
                    (
                        None,
                        Some(format!(
                            "the remembered settings in {} could not be read ({e}), {kept}; \
                             starting from the defaults",
                            stored.place
                        )),
                    )
                }
            },
            Err(e) => (
                None,
                Some(format!(
                    "the remembered settings could not be read ({e}); starting from the defaults"
                )),
            ),
        };
        let written = settings.clone();
        (
            settings,
            note,
            Self {
                written,
                waiting_since: None,
            },
        )
    }

    /// After a frame: write `settings` if they changed and the last write is a second old (else
    /// `ctx` is asked for a frame when it will be).
    pub fn keep(&mut self, settings: &Settings, ctx: &egui::Context) {
        if self.written.as_ref() == Some(settings) {
            self.waiting_since = None;
            return;
        }
        let since = *self.waiting_since.get_or_insert_with(Instant::now);
        let waited = since.elapsed();
        if waited < SAVE_EVERY {
            ctx.request_repaint_after(SAVE_EVERY - waited);
            return;
        }
        self.write(settings);
    }

    /// Write `settings` now if they changed (the app is closing).
    pub fn flush(&mut self, settings: &Settings) {
        if self.written.as_ref() != Some(settings) {
            self.write(settings);
        }
    }

    fn write(&mut self, settings: &Settings) {
        let saved = serde_json::to_string_pretty(settings)
            .map_err(|e| e.to_string())
            .and_then(|text| platform::save_settings(&text));
        if let Err(e) = saved {
            platform::warn(&format!("the settings could not be remembered: {e}"));
        }
        // Not retried at every frame when the place cannot be written.
        self.written = Some(settings.clone());
        self.waiting_since = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nothing stored: the defaults, quietly; settings written come back; an unreadable file is
    /// set aside with a sentence naming it, not overwritten unseen. (One test: it points
    /// `XDG_CONFIG_HOME` at a folder of its own.)
    #[test]
    fn settings_are_remembered_and_an_unreadable_file_is_set_aside() {
        let dir = std::env::temp_dir().join(format!("shoulderlab-settings-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::env::set_var("XDG_CONFIG_HOME", &dir);
        let file = dir.join("shoulderlab").join("settings.json");

        let (none, note, mut store) = SettingsStore::open();
        assert!(none.is_none() && note.is_none(), "{note:?}");
        let mut s = Settings::default();
        s.scenario.theta = 0.55;
        s.wraps = !s.wraps;
        // A change waits a second before it is written; closing writes it at once.
        store.keep(&s, &egui::Context::default());
        assert!(!file.exists(), "written at once");
        store.flush(&s);
        let (back, note, _) = SettingsStore::open();
        assert_eq!(back.as_ref(), Some(&s), "{note:?}");

        std::fs::write(&file, "{ this is not JSON").expect("write");
        let (none, note, _) = SettingsStore::open();
        assert!(none.is_none());
        let note = note.expect("a sentence");
        assert!(
            note.contains(&file.display().to_string()) && note.contains("settings.json.unreadable"),
            "{note}"
        );
        assert_eq!(
            std::fs::read_to_string(file.with_extension("json.unreadable")).expect("set aside"),
            "{ this is not JSON"
        );
        assert!(!file.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
