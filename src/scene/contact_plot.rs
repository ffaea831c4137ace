//! The contact-force comparison ([`crate::analysis::contact`]) as a PNG without a GPU: the same
//! plot as the SVG ([`crate::export::contact_svg`]) drawn into an [`RgbaImage`] on the CPU:
//! the frame, grid lines at the SVG's ticks, the measured magnitude in grey and the predicted
//! in blue (unsolved frames break its line), a colour key top right. The numbers and labels are
//! in the SVG and the console line; this image has none (no font rasteriser in the CPU path).
//!
//! In: a [`ContactComparison`]. Out: an [`RgbaImage`] (`to_png` gives the file's bytes).

use super::image::RgbaImage;
use crate::analysis::contact::ContactComparison;

const GREY: [u8; 4] = [136, 136, 136, 255];
const BLUE: [u8; 4] = [31, 95, 191, 255];
const GRID: [u8; 4] = [221, 221, 221, 255];
const INK: [u8; 4] = [68, 68, 68, 255];

/// A line of width ~2 px from (x0, y0) to (x1, y1) (page pixels), by sampling at half-pixel
/// steps.
fn line(img: &mut RgbaImage, (x0, y0): (f64, f64), (x1, y1): (f64, f64), c: [u8; 4], w: i64) {
    let n = ((x1 - x0).abs().max((y1 - y0).abs()) * 2.0).ceil().max(1.0) as usize;
    for i in 0..=n {
        let s = i as f64 / n as f64;
        let (x, y) = (x0 + (x1 - x0) * s, y0 + (y1 - y0) * s);
        for dx in 0..w {
            for dy in 0..w {
                img.blend(x.round() as i64 + dx, y.round() as i64 + dy, c);
            }
        }
    }
}

/// The plot (module docs), `width` × `height` pixels (at least 200 × 120).
pub fn contact_plot(c: &ContactComparison, width: u32, height: u32) -> RgbaImage {
    let (width, height) = (width.max(200), height.max(120));
    let mut img = RgbaImage::filled(width, height, [255, 255, 255, 255]);
    let (w, h) = (f64::from(width), f64::from(height));
    let (l, r, t, b) = (0.08 * w, 0.03 * w, 0.08 * h, 0.1 * h);
    let t0 = c.rows.first().map_or(0.0, |r| r.time_s);
    let t1 = c.rows.last().map_or(1.0, |r| r.time_s).max(t0 + 1e-6);
    let fmax = c.peak_predicted_n.max(c.peak_measured_n).max(1.0) * 1.1;
    let x = |tt: f64| l + (tt - t0) / (t1 - t0) * (w - l - r);
    let y = |f: f64| h - b - f / fmax * (h - t - b);
    let step = crate::math::nice_step(fmax / 5.0);
    let mut f = step;
    while f <= fmax {
        line(&mut img, (l, y(f)), (w - r, y(f)), GRID, 1);
        f += step;
    }
    for (p, q) in [
        ((l, t), (w - r, t)),
        ((w - r, t), (w - r, h - b)),
        ((w - r, h - b), (l, h - b)),
        ((l, h - b), (l, t)),
    ] {
        line(&mut img, p, q, INK, 1);
    }
    for (measured, colour, key_y) in [(true, GREY, t + 12.0), (false, BLUE, t + 24.0)] {
        let mut prev: Option<(f64, f64)> = None;
        for row in &c.rows {
            let v = if measured {
                row.measured_n
            } else {
                row.predicted_n
            };
            match v {
                Some(p) => {
                    let here = (x(row.time_s), y(p.norm()));
                    if let Some(a) = prev {
                        line(&mut img, a, here, colour, 2);
                    }
                    prev = Some(here);
                }
                None => prev = None,
            }
        }
        line(
            &mut img,
            (w - r - 40.0, key_y),
            (w - r - 12.0, key_y),
            colour,
            3,
        );
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::contact::{compare_contact, ContactFrame, MeasuredContact};
    use crate::math::Vec3;

    #[test]
    fn both_lines_are_drawn() {
        let times: Vec<f64> = (0..50).map(|i| i as f64 * 0.02).collect();
        let m = MeasuredContact {
            source: "m".into(),
            times_s: times.clone(),
            force_n: times
                .iter()
                .map(|t| Some(Vec3::new(0.0, 0.0, 100.0 + 100.0 * t)))
                .collect(),
            frame: ContactFrame::Glenoid,
            default_offset_s: 0.0,
            offset_note: String::new(),
        };
        let pred: Vec<Option<Vec3>> = times
            .iter()
            .map(|t| Some(Vec3::new(0.0, 50.0 * t, 80.0)))
            .collect();
        let c = compare_contact(&times, &pred, &m, 0.0, 800.0).expect("compared");
        let img = contact_plot(&c, 400, 240);
        let count = |c: [u8; 4]| img.pixels.chunks(4).filter(|p| *p == c).count();
        assert!(
            count(BLUE) > 300 && count(GREY) > 300,
            "{} {}",
            count(BLUE),
            count(GREY)
        );
        assert_eq!(img.to_png()[1..4], *b"PNG");
    }
}
