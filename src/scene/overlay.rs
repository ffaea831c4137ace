//! 2D annotations composited onto a rendered image on the CPU: the colour legend with its
//! title, ticks and glyph key, the frame's time, warnings and labels, each on a pale plate, and
//! the placement of labels without overlap that the app's view uses too.
//!
//! In: an image, its [`Scene`] and a [`TextPainter`] (the renderer's draws with the app's own
//! font through egui's text layout, `render::text`; [`PixelFont`], a 5 × 7 capitals font of our
//! own, is the fallback where no font is at hand). Out: the annotated image.
//!
//! Labels ([`place_labels`]): the highlighted muscle's first, then a drawing aid's (the moment
//! arm), then the most loaded muscles', each at the first place round its anchor (right above,
//! right below, left above, left below, then farther out with a leader line) that overlaps no
//! label placed before, no part of the legend or the warnings, and stays in the picture; a
//! muscle's label with no free place is left out, the highlighted one and the aid's take the
//! place that overlaps least.

use super::image::RgbaImage;
use super::types::{Label, LabelKind, Legend, Scene};

/// An axis-aligned rectangle on the image \[px\], x right, y down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Area {
    /// Left.
    pub x0: f32,
    /// Top.
    pub y0: f32,
    /// Right.
    pub x1: f32,
    /// Bottom.
    pub y1: f32,
}

impl Area {
    /// The rectangle at (x, y) of size (w, h).
    pub fn at(x: f32, y: f32, w: f32, h: f32) -> Self {
        Self {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + h,
        }
    }

    /// Grown by `d` on every side.
    pub fn expand(self, d: f32) -> Self {
        Self {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    /// The area two rectangles share \[px²\].
    pub fn overlap(&self, o: &Area) -> f32 {
        let w = (self.x1.min(o.x1) - self.x0.max(o.x0)).max(0.0);
        let h = (self.y1.min(o.y1) - self.y0.max(o.y0)).max(0.0);
        w * h
    }

    /// Whether it lies within a `width` × `height` image, `margin` from its edges.
    pub fn inside(&self, width: f32, height: f32, margin: f32) -> bool {
        self.x0 >= margin
            && self.y0 >= margin
            && self.x1 <= width - margin
            && self.y1 <= height - margin
    }

    /// The point of the rectangle nearest (x, y).
    pub fn nearest(&self, x: f32, y: f32) -> (f32, f32) {
        (x.clamp(self.x0, self.x1), y.clamp(self.y0, self.y1))
    }
}

/// A label given its place: which of the scene's labels, its anchor on the image, its text's
/// rectangle, and whether it sits away from its anchor (then a leader line joins them).
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedLabel {
    /// Index into the scene's labels.
    pub index: usize,
    /// The anchor's image position \[px\].
    pub anchor: (f32, f32),
    /// Where the text goes \[px\].
    pub area: Area,
    /// Placed away from the anchor: draw a leader line.
    pub leader: bool,
}

/// Gap between an anchor and its label, and between labels [px].
const LABEL_GAP: f32 = 6.0;

/// Place `labels` (module docs) on a `width` × `height` image seen through `camera`, `size`
/// giving a text's width and height \[px\], keeping clear of `keep_out` (the legend, warnings,
/// the hand's handle …). The result is in placing order.
pub fn place_labels(
    labels: &[Label],
    camera: &super::OrbitCamera,
    width: f32,
    height: f32,
    size: &mut dyn FnMut(&str) -> (f32, f32),
    keep_out: &[Area],
) -> Vec<PlacedLabel> {
    let mut order: Vec<usize> = (0..labels.len()).collect();
    order.sort_by_key(|&k| labels[k].kind);
    let mut placed: Vec<PlacedLabel> = Vec::new();
    let pad = 3.0;
    for k in order {
        let label = &labels[k];
        let (ax, ay, visible) = camera.project(glam::Vec3::from(label.anchor), width, height);
        if !visible || !(0.0..=width).contains(&ax) || !(0.0..=height).contains(&ay) {
            continue;
        }
        let (w, h) = size(&label.text);
        let mut best: Option<(f32, Area, bool)> = None;
        'rings: for ring in 0..6 {
            let r = ring as f32;
            let dx = LABEL_GAP * (1.0 + 2.0 * r);
            let dy = LABEL_GAP + r * (h + LABEL_GAP);
            let candidates = [
                (ax + dx, ay - dy - h),
                (ax + dx, ay + dy),
                (ax - dx - w, ay - dy - h),
                (ax - dx - w, ay + dy),
            ];
            for (x, y) in candidates {
                let area = Area::at(x, y, w, h);
                if !area.expand(pad).inside(width, height, 0.0) {
                    continue;
                }
                let plate = area.expand(pad);
                let cost: f32 = keep_out
                    .iter()
                    .map(|o| plate.overlap(o))
                    .chain(placed.iter().map(|p| plate.overlap(&p.area.expand(pad))))
                    .sum();
                if best.as_ref().is_none_or(|b| cost < b.0) {
                    best = Some((cost, area, ring > 0));
                }
                if cost <= 0.0 {
                    break 'rings;
                }
            }
        }
        let Some((cost, area, leader)) = best else {
            continue;
        };
        if cost > 0.0 && label.kind == LabelKind::Muscle {
            continue;
        }
        placed.push(PlacedLabel {
            index: k,
            anchor: (ax, ay),
            area,
            leader,
        });
    }
    placed
}

/// How text is measured and drawn onto an image.
pub trait TextPainter {
    /// Width and height \[px\] of `text` at font size `size_px`.
    fn measure(&mut self, text: &str, size_px: f32) -> (f32, f32);
    /// Draw `text` with its top-left corner at (x, y) \[px\].
    fn draw(
        &mut self,
        img: &mut RgbaImage,
        x: f32,
        y: f32,
        text: &str,
        size_px: f32,
        rgba: [u8; 4],
    );
}

/// A 5 × 7 pixel font of our own glyphs (capitals only: lower case is drawn as capitals),
/// scaled by whole pixels: the fallback [`TextPainter`] where no font is at hand.
pub struct PixelFont;

/// Glyph rows, top to bottom, 5 bits each (bit 4 = leftmost column).
fn glyph(c: char) -> [u8; 7] {
    match c.to_ascii_uppercase() {
        'A' => [0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11],
        'B' => [0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e],
        'C' => [0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e],
        'D' => [0x1e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1e],
        'E' => [0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f],
        'F' => [0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10],
        'G' => [0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f],
        'H' => [0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11],
        'I' => [0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e],
        'J' => [0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c],
        'K' => [0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f],
        'M' => [0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11],
        'N' => [0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11],
        'O' => [0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e],
        'P' => [0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10],
        'Q' => [0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d],
        'R' => [0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11],
        'S' => [0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e],
        'T' => [0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e],
        'V' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04],
        'W' => [0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a],
        'X' => [0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11],
        'Y' => [0x11, 0x11, 0x0a, 0x04, 0x04, 0x04, 0x04],
        'Z' => [0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f],
        '0' => [0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e],
        '1' => [0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e],
        '2' => [0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f],
        '3' => [0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e],
        '4' => [0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02],
        '5' => [0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e],
        '6' => [0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e],
        '7' => [0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e],
        '9' => [0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c],
        '.' => [0, 0, 0, 0, 0, 0x0c, 0x0c],
        ',' => [0, 0, 0, 0, 0x0c, 0x04, 0x08],
        ':' => [0, 0x0c, 0x0c, 0, 0x0c, 0x0c, 0],
        '-' => [0, 0, 0, 0x1f, 0, 0, 0],
        '+' => [0, 0x04, 0x04, 0x1f, 0x04, 0x04, 0],
        '=' => [0, 0, 0x1f, 0, 0x1f, 0, 0],
        '/' => [0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10],
        '%' => [0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03],
        '(' => [0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02],
        ')' => [0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08],
        '[' => [0x0e, 0x08, 0x08, 0x08, 0x08, 0x08, 0x0e],
        ']' => [0x0e, 0x02, 0x02, 0x02, 0x02, 0x02, 0x0e],
        '_' => [0, 0, 0, 0, 0, 0, 0x1f],
        '°' => [0x0c, 0x12, 0x12, 0x0c, 0, 0, 0],
        'Θ' | 'ϑ' => [0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x0e],
        ' ' => [0; 7],
        // Anything else: a hollow box, so a missing glyph is visible rather than silent.
        _ => [0x1f, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1f],
    }
}

impl PixelFont {
    /// Font pixels per image pixel at `size_px` (a 5 × 7 glyph in a 10-pixel line at 1).
    fn scale(size_px: f32) -> i64 {
        ((size_px / 10.0).round() as i64).max(1)
    }
}

impl TextPainter for PixelFont {
    fn measure(&mut self, text: &str, size_px: f32) -> (f32, f32) {
        let s = Self::scale(size_px) as f32;
        (text.chars().count() as f32 * 6.0 * s, 7.0 * s)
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
        let s = Self::scale(size_px);
        let (x, y) = (x.round() as i64, y.round() as i64);
        for (k, c) in text.chars().enumerate() {
            let rows = glyph(c);
            let x0 = x + k as i64 * 6 * s;
            for (r, bits) in rows.iter().enumerate() {
                for col in 0..5 {
                    if bits & (0x10 >> col) != 0 {
                        fill(img, x0 + col * s, y + r as i64 * s, s, s, rgba);
                    }
                }
            }
        }
    }
}

fn fill(img: &mut RgbaImage, x: i64, y: i64, w: i64, h: i64, rgba: [u8; 4]) {
    for yy in y..y + h {
        for xx in x..x + w {
            img.blend(xx, yy, rgba);
        }
    }
}

fn fill_area(img: &mut RgbaImage, a: Area, rgba: [u8; 4]) {
    let (x0, y0) = (a.x0.round() as i64, a.y0.round() as i64);
    let (x1, y1) = (a.x1.round() as i64, a.y1.round() as i64);
    fill(img, x0, y0, x1 - x0, y1 - y0, rgba);
}

/// A line of `rgba` from (x0, y0) to (x1, y1), one pixel wide.
fn line(img: &mut RgbaImage, (x0, y0): (f32, f32), (x1, y1): (f32, f32), rgba: [u8; 4]) {
    let n = (x1 - x0).abs().max((y1 - y0).abs()).ceil().max(1.0) as i64;
    for k in 0..=n {
        let t = k as f32 / n as f32;
        img.blend(
            (x0 + (x1 - x0) * t).round() as i64,
            (y0 + (y1 - y0) * t).round() as i64,
            rgba,
        );
    }
}

fn to_u8(c: [f32; 4]) -> [u8; 4] {
    c.map(|x| (x.clamp(0.0, 1.0) * 255.0).round() as u8)
}

/// Ink of the annotations' text.
const INK: [u8; 4] = [40, 40, 48, 255];
/// Ink of warnings.
const WARNING_INK: [u8; 4] = [180, 30, 30, 255];
/// The pale plate under text, so that it reads over the model, the envelope's points or the
/// floor.
const PLATE: [u8; 4] = [250, 250, 252, 200];

/// The layout of the annotations of a `width` × `height` image: font size, margins, and the
/// rectangles the legend takes (labels keep clear of them).
struct Layout {
    /// Font size [px].
    font: f32,
    /// Unit of spacing [px] (1 below 600 px of height, 2 from there).
    s: f32,
    margin: f32,
}

impl Layout {
    fn of(img: &RgbaImage) -> Self {
        let s = if img.height >= 600 { 2.0 } else { 1.0 };
        Self {
            font: 11.0 * s,
            s,
            margin: 8.0 * s,
        }
    }
}

/// Draw `text` on a plate at (x, y) (top left); returns its rectangle.
fn plated(
    img: &mut RgbaImage,
    text: &mut dyn TextPainter,
    (x, y): (f32, f32),
    s: &str,
    font: f32,
    ink: [u8; 4],
) -> Area {
    let (w, h) = text.measure(s, font);
    let area = Area::at(x, y, w, h);
    fill_area(img, area.expand(2.0), PLATE);
    text.draw(img, x, y, s, font, ink);
    area
}

/// Draw the legend at the right edge: its title at the top right, a vertical colour bar below
/// it with the range's ends and middle as ticks, and the glyph key in the bottom right corner
/// (not on images under 480 px high, where it would cover the arm). Returns the rectangles it
/// took.
pub fn draw_legend(img: &mut RgbaImage, legend: &Legend, text: &mut dyn TextPainter) -> Vec<Area> {
    let l = Layout::of(img);
    let (w, h) = (img.width as f32, img.height as f32);
    let mut taken = Vec::new();
    let (tw, th) = text.measure(&legend.title, l.font);
    let title_x = (w - l.margin - tw).max(0.0);
    taken.push(plated(
        img,
        text,
        (title_x, l.margin),
        &legend.title,
        l.font,
        INK,
    ));
    let fmt = |v: f64| {
        if v.abs() >= 100.0 || v == v.round() {
            format!("{v:.0}")
        } else {
            format!("{v:.1}")
        }
    };
    let ticks = [
        (0.0, legend.lo),
        (0.5, 0.5 * (legend.lo + legend.hi)),
        (1.0, legend.hi),
    ];
    let widest_tick = ticks
        .iter()
        .map(|(_, v)| text.measure(&fmt(*v), l.font).0)
        .fold(0.0f32, f32::max);
    let bar_w = 12.0 * l.s;
    let bar_h = (h * 0.4).max(40.0).round();
    let x = (w - l.margin - widest_tick - 5.0 * l.s - bar_w).round();
    let y = (l.margin + th + 6.0 * l.s).round();
    let bar = Area::at(x - 1.0, y - 1.0, bar_w + 2.0, bar_h + 2.0);
    fill_area(img, bar, INK);
    let (xi, yi, bwi, bhi) = (x as i64, y as i64, bar_w as i64, bar_h as i64);
    for row in 0..bhi {
        let t = 1.0 - row as f64 / (bhi - 1).max(1) as f64;
        fill(img, xi, yi + row, bwi, 1, to_u8(legend.colormap.at(t)));
    }
    taken.push(bar);
    for (t, v) in ticks {
        let yy = y + ((1.0 - t) * (bar_h - 1.0) as f64) as f32;
        fill(
            img,
            xi + bwi,
            yy.round() as i64,
            (3.0 * l.s) as i64,
            l.s as i64,
            INK,
        );
        let label = fmt(v);
        let (_, lh) = text.measure(&label, l.font);
        taken.push(plated(
            img,
            text,
            (x + bar_w + 5.0 * l.s, yy - 0.5 * lh),
            &label,
            l.font,
            INK,
        ));
    }
    let keys: &[(String, crate::scene::Rgba)] = if img.height >= 480 { &legend.keys } else { &[] };
    let row_h = text.measure("Ag", l.font).1 + 4.0 * l.s;
    let mut ky = h - l.margin - row_h * keys.len() as f32;
    for (label, colour) in keys {
        let (kw, kh) = text.measure(label, l.font);
        let tx = (w - l.margin - kw).max(0.0);
        let swatch = Area::at(
            tx - 10.0 * l.s,
            ky + 0.5 * (kh - 7.0 * l.s),
            7.0 * l.s,
            7.0 * l.s,
        );
        fill_area(img, swatch.expand(2.0), PLATE);
        fill_area(img, swatch, to_u8(*colour));
        taken.push(swatch);
        taken.push(plated(img, text, (tx, ky), label, l.font, INK));
        ky += row_h;
    }
    taken
}

/// `text` broken at spaces into lines no wider than `max_px` (a word longer than that stays
/// whole on its own line).
pub fn wrap_text(text: &str, max_px: f32, width_of: &mut dyn FnMut(&str) -> f32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for word in text.split(' ') {
        let candidate = if current.is_empty() {
            word.to_string()
        } else {
            format!("{current} {word}")
        };
        if width_of(&candidate) <= max_px || current.is_empty() {
            current = candidate;
        } else {
            lines.push(std::mem::replace(&mut current, word.to_string()));
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    lines
}

/// Draw the legend, the frame's time, any warnings and the labels (placed by
/// [`place_labels`]), in `text`'s font.
pub fn annotate(img: &mut RgbaImage, scene: &Scene, text: &mut dyn TextPainter) {
    let l = Layout::of(img);
    let (w, h) = (img.width as f32, img.height as f32);
    let mut taken = draw_legend(img, &scene.legend, text);
    let time = format!("t = {:.2} s   frame {}", scene.time_s, scene.frame + 1);
    let (_, th) = text.measure(&time, l.font);
    taken.push(plated(
        img,
        text,
        (l.margin, h - l.margin - th),
        &time,
        l.font,
        INK,
    ));
    // Warnings top left, wrapped to the width left of the legend's title and bar, one line
    // under another: they never run into the title.
    let legend_left = taken
        .iter()
        .filter(|a| a.y0 < h * 0.5)
        .map(|a| a.x0)
        .fold(w, f32::min);
    let free = (legend_left - 2.0 * l.margin).max(60.0 * l.s);
    let mut y = l.margin;
    for warning in &scene.warnings {
        let font = l.font;
        for part in wrap_text(warning, free, &mut |t| text.measure(t, font).0) {
            let a = plated(img, text, (l.margin, y), &part, l.font, WARNING_INK);
            y = a.y1 + 2.0 * l.s;
            taken.push(a);
        }
    }
    let font = l.font;
    let placed = place_labels(
        &scene.labels,
        &scene.camera,
        w,
        h,
        &mut |t| text.measure(t, font),
        &taken.iter().map(|a| a.expand(2.0)).collect::<Vec<_>>(),
    );
    for p in &placed {
        if p.leader {
            line(img, p.anchor, p.area.nearest(p.anchor.0, p.anchor.1), INK);
        }
        fill_area(img, p.area.expand(2.0), PLATE);
        text.draw(
            img,
            p.area.x0,
            p.area.y0,
            &scene.labels[p.index].text,
            l.font,
            INK,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Colormap, ItemId, OrbitCamera};

    #[test]
    fn warnings_wrap_to_the_width_they_are_given() {
        let mut width = |t: &str| PixelFont.measure(t, 10.0).0;
        let lines = wrap_text("FRAME 88 WAS NOT SOLVED: THE ELBOW ROW", 60.0, &mut width);
        assert!(lines.len() > 1, "{lines:?}");
        assert!(lines.iter().all(|l| width(l) <= 60.0 || !l.contains(' ')));
        assert_eq!(lines.join(" "), "FRAME 88 WAS NOT SOLVED: THE ELBOW ROW");
    }

    #[test]
    fn text_marks_pixels_and_legend_shows_the_map() {
        let mut img = RgbaImage::filled(200, 120, [255, 255, 255, 255]);
        PixelFont.draw(&mut img, 2.0, 2.0, "NMFP 5%", 10.0, [0, 0, 0, 255]);
        let dark = img.pixels.chunks_exact(4).filter(|p| p[0] == 0).count();
        assert!(dark > 30, "{dark}");
        let legend = Legend {
            title: "force".into(),
            colormap: Colormap::Viridis,
            lo: 0.0,
            hi: 50.0,
            keys: vec![("GH contact force".into(), [0.85, 0.22, 0.12, 1.0])],
        };
        let taken = draw_legend(&mut img, &legend, &mut PixelFont);
        // The bar holds both ends of the map.
        let top = to_u8(Colormap::Viridis.at(1.0));
        let low = to_u8(Colormap::Viridis.at(0.0));
        let has = |c: [u8; 4]| img.pixels.chunks_exact(4).any(|p| p == c);
        assert!(has(top) && has(low));
        // Title, bar and three ticks (no key on a small image), none overlapping.
        assert_eq!(taken.len(), 5, "{taken:?}");
        for (i, a) in taken.iter().enumerate() {
            for b in &taken[i + 1..] {
                assert!(a.overlap(b) <= 0.0, "{a:?} {b:?}");
            }
        }
    }

    /// Forty labels anchored at one point (the muscles round the shoulder): the placed ones
    /// overlap neither each other nor the kept-out area; the highlighted one is always placed,
    /// first, and muscles without a free place are left out.
    #[test]
    fn labels_at_one_point_are_placed_without_overlap() {
        let camera = OrbitCamera::default();
        let anchor = camera.target;
        let mut labels: Vec<Label> = (0..40)
            .map(|k| Label {
                text: format!("muscle element number {k}"),
                anchor,
                item: ItemId(100 + k),
                kind: LabelKind::Muscle,
            })
            .collect();
        labels.push(Label {
            text: "the selected one, 120 N".into(),
            anchor,
            item: ItemId(99),
            kind: LabelKind::Highlight,
        });
        let keep_out = [Area::at(400.0, 0.0, 240.0, 200.0)];
        let placed = place_labels(
            &labels,
            &camera,
            640.0,
            480.0,
            &mut |t| PixelFont.measure(t, 10.0),
            &keep_out,
        );
        assert_eq!(placed[0].index, 40, "the highlighted label first");
        assert!(
            placed.len() > 4 && placed.len() < labels.len(),
            "{}",
            placed.len()
        );
        for (i, a) in placed.iter().enumerate() {
            assert!(a.area.inside(640.0, 480.0, 0.0));
            assert!(a.area.overlap(&keep_out[0]) <= 0.0, "{a:?}");
            for b in &placed[i + 1..] {
                assert!(a.area.overlap(&b.area) <= 0.0, "{a:?} {b:?}");
            }
        }
    }
}
