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
//! (`epaint_default_fonts`; Ubuntu Font Licence 1.0 and, for the icons, MIT, as shipped with
//! egui).
//!
//! The browser build draws with a subset of Ubuntu Light instead ([`WEB_TEXT_FONT`],
//! `assets/fonts/ubuntu-light-web.ttf`, derived by `scripts/subset-web-font`, 135 kB against
//! 362 kB): Latin (Basic, Latin-1, Extended-A), Greek and the punctuation, arrow, mathematical
//! and shape blocks, hinting and kerning kept, so a kept character is drawn as on the desktop;
//! Cyrillic, Latin Extended-B and the rest are dropped (a file name in those scripts shows
//! egui's replacement glyph in the page). tests/app.rs checks that it has every character the
//! app's own text uses, with the desktop font's advances.

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily, FontTweak};

/// The browser build's text font: Ubuntu Light's Latin, Greek and symbol blocks (module docs).
/// Ubuntu Font Licence 1.0 (`assets/fonts/UFL.txt`), renamed as its condition 2c asks.
pub const WEB_TEXT_FONT: &[u8] = crate::render::text::WEB_TEXT_FONT;

/// The text font of this build: the whole of Ubuntu Light on the desktop, the subset in the
/// browser.
const TEXT_FONT: &[u8] = crate::render::text::TEXT_FONT;

/// Ubuntu Light for both families, egui's icons as the fallback (as in egui's defaults).
pub fn definitions() -> FontDefinitions {
    definitions_with(TEXT_FONT)
}

/// The same definitions with `text_font` (the bytes of a TrueType font) for the text: the
/// browser's, [`WEB_TEXT_FONT`], in the desktop's tests.
pub fn definitions_with(text_font: &'static [u8]) -> FontDefinitions {
    let mut defs = FontDefinitions::empty();
    // Under egui's own name for it, so that egui treats it as its built-in font.
    defs.font_data.insert(
        "Ubuntu-Light".to_owned(),
        Arc::new(FontData::from_static(text_font)),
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
