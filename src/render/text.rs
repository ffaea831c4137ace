//! Text on offscreen images in the app's own font: egui's text layout (shaping, kerning,
//! hinting) and its glyph rasteriser over the bundled Ubuntu Light, the glyphs' coverage
//! blended from egui's font atlas into the image on the CPU. `shoulderlab render`, the docs'
//! pictures, `check`'s images and the app's exported PNG draw their annotations with it
//! ([`crate::scene::overlay::annotate`]), so they read as the app does.
//!
//! In: text, a font size \[px\], a colour. Out: pixels blended into an
//! [`RgbaImage`].

use std::sync::Arc;

use egui::epaint::text::{FontDefinitions, Fonts, TextOptions};
use egui::{Color32, FontData, FontFamily, FontId};

use crate::scene::image::RgbaImage;
use crate::scene::overlay::TextPainter;

/// The browser build's text font: Ubuntu Light's Latin, Greek and symbol blocks
/// (`assets/fonts/ubuntu-light-web.ttf`, `app::fonts` says how it is cut). Ubuntu Font Licence
/// 1.0 (`assets/fonts/UFL.txt`), renamed as its condition 2c asks. Defined once here, for the
/// app's fonts and the images' alike, so that the module carries it once.
pub const WEB_TEXT_FONT: &[u8] = include_bytes!("../../assets/fonts/ubuntu-light-web.ttf");

/// The text font of this build: the whole of Ubuntu Light on the desktop, the subset in the
/// browser (as the app's own text).
#[cfg(not(target_arch = "wasm32"))]
pub const TEXT_FONT: &[u8] = epaint_default_fonts::UBUNTU_LIGHT;
/// The text font of this build: the whole of Ubuntu Light on the desktop, the subset in the
/// browser (as the app's own text).
#[cfg(target_arch = "wasm32")]
pub const TEXT_FONT: &[u8] = WEB_TEXT_FONT;

/// A [`TextPainter`] over egui's fonts with [`TEXT_FONT`].
pub struct EguiText {
    fonts: Fonts,
}

impl Default for EguiText {
    fn default() -> Self {
        Self::new()
    }
}

impl EguiText {
    /// The painter with this build's text font.
    pub fn new() -> Self {
        let mut defs = FontDefinitions::empty();
        defs.font_data.insert(
            "Ubuntu-Light".to_owned(),
            Arc::new(FontData::from_static(TEXT_FONT)),
        );
        defs.families
            .insert(FontFamily::Proportional, vec!["Ubuntu-Light".to_owned()]);
        Self {
            fonts: Fonts::new(TextOptions::default(), defs),
        }
    }

    fn galley(&mut self, text: &str, size_px: f32) -> Arc<egui::Galley> {
        self.fonts.with_pixels_per_point(1.0).layout_no_wrap(
            text.to_owned(),
            FontId::proportional(size_px),
            Color32::WHITE,
        )
    }
}

impl TextPainter for EguiText {
    fn measure(&mut self, text: &str, size_px: f32) -> (f32, f32) {
        let g = self.galley(text, size_px);
        (g.size().x.ceil(), g.size().y.ceil())
    }

    fn draw(
        &mut self,
        img: &mut RgbaImage,
        x: f32,
        y: f32,
        text: &str,
        size_px: f32,
        rgba: [u8; 4],
    ) {
        let galley = self.galley(text, size_px);
        let atlas = self.fonts.texture_atlas().image();
        let [aw, ah] = atlas.size;
        let (x, y) = (x.round(), y.round());
        for row in &galley.rows {
            for g in &row.row.glyphs {
                let uv = g.uv_rect;
                if uv.is_nothing() {
                    continue;
                }
                let left = (x + row.pos.x + g.pos.x + uv.offset.x).round() as i64;
                let top = (y + row.pos.y + g.pos.y + uv.offset.y).round() as i64;
                for ty in uv.min[1]..uv.max[1] {
                    for tx in uv.min[0]..uv.max[0] {
                        let (tx, ty) = (tx as usize, ty as usize);
                        if tx >= aw || ty >= ah {
                            continue;
                        }
                        let coverage = atlas.pixels[ty * aw + tx].a();
                        if coverage == 0 {
                            continue;
                        }
                        let a = (u32::from(coverage) * u32::from(rgba[3]) / 255) as u8;
                        img.blend(
                            left + (tx - uv.min[0] as usize) as i64,
                            top + (ty - uv.min[1] as usize) as i64,
                            [rgba[0], rgba[1], rgba[2], a],
                        );
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The font draws lower case as lower case, in proportional widths: "ill" is narrower than
    /// "mmm", and the pixels it marks are anti-aliased (coverage between 0 and 255).
    #[test]
    fn text_is_drawn_in_the_apps_font() {
        let mut t = EguiText::new();
        let (narrow, h) = t.measure("ill", 13.0);
        let (wide, _) = t.measure("mmm", 13.0);
        assert!(narrow < 0.6 * wide, "{narrow} {wide}");
        assert!((10.0..=20.0).contains(&h), "{h}");
        let mut img = RgbaImage::filled(80, 24, [255, 255, 255, 255]);
        t.draw(&mut img, 2.0, 2.0, "Deltoid 12 N", 13.0, [0, 0, 0, 255]);
        let greys: Vec<u8> = img.pixels.chunks_exact(4).map(|p| p[0]).collect();
        let dark = greys.iter().filter(|&&g| g < 128).count();
        let between = greys.iter().filter(|&&g| g > 20 && g < 235).count();
        assert!(dark > 20, "{dark}");
        assert!(between > 10, "anti-aliased: {between}");
    }
}
