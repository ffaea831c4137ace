//! The app's fonts: egui's default text font (Ubuntu Light) and its icon font, for proportional
//! and monospace text alike.
//!
//! In: nothing. Out: the [`egui::FontDefinitions`] the app sets on its context at creation
//! ([`super::ShoulderApp::new`]), on the desktop, in the browser and in the app's tests.
//!
//! egui's own default definitions (eframe's `default_fonts` feature, not enabled) add Hack,
//! 309 kB, for monospace text. The app shows none (only egui_plot's hover coordinates would, and
//! the app does not turn them on), so monospace text falls back to Ubuntu Light and the browser
//! module is that much smaller (issue 18). The font bytes and their tweaks are egui's
//! (`epaint_default_fonts`, unmodified; Ubuntu Font Licence 1.0 and, for the icons, MIT, as
//! shipped with egui).

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily, FontTweak};

/// Ubuntu Light for both families, egui's icons as the fallback (as in egui's defaults).
pub fn definitions() -> FontDefinitions {
    let mut defs = FontDefinitions::empty();
    defs.font_data.insert(
        "Ubuntu-Light".to_owned(),
        Arc::new(FontData::from_static(epaint_default_fonts::UBUNTU_LIGHT)),
    );
    // The handful of icons in `egui::special_emojis`, tweaked as egui tweaks them.
    defs.font_data.insert(
        "egui-icons".to_owned(),
        Arc::new(
            FontData::from_static(epaint_default_fonts::EGUI_ICONS).tweak(FontTweak {
                scale: 0.90,
                ..Default::default()
            }),
        ),
    );
    let family = vec!["Ubuntu-Light".to_owned(), "egui-icons".to_owned()];
    defs.families
        .insert(FontFamily::Proportional, family.clone());
    defs.families.insert(FontFamily::Monospace, family);
    defs
}
