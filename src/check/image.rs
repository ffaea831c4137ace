//! The expected images of a check case (module docs of [`crate::check`]): what to draw and how
//! closely the drawing must match.
//!
//! In: an [`ImageSpec`] from the expectation file, the expected image and the one drawn now.
//! Out: an [`ImageOutcome`] (and, for a failure, the diff image, [`RgbaImage::diff_image`]).
//! The drawing is the caller's (the renderer is a layer above); it draws as `shoulderlab render`
//! does, with the settings here.

use crate::envelope::{GridAxis, Measure};
use crate::scene::image::{ImageDiff, RgbaImage};
use crate::scene::{ColourSource, View};

/// A pixel differs when one of its channels differs by more than this (0–255): rasterisers
/// may round a shaded colour differently by a step or two. The project's golden images
/// (`tests/support/snapshot.rs`) use the same.
pub const GOLDEN_CHANNEL_TOLERANCE: u8 = 24;

/// At most this fraction of an image's pixels may differ: 3 pixels of a 320 × 240 image. The
/// project's goldens come from the same deterministic software rasteriser (llvmpipe) that CI
/// uses, so the tolerance can be this tight; a muscle element in view covers more.
pub const GOLDEN_MAX_DIFFERING: f64 = 0.00005;

/// One expected image (module docs of [`crate::check`]): `NAME.IMAGE.png` beside the case's
/// scenario file.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageSpec {
    /// The image's name, a plain word (letters, digits, `_`, `-`): the file `NAME.IMAGE.png`.
    pub name: String,
    /// View: front, back, side, top or oblique.
    #[serde(default = "default_view")]
    pub view: String,
    /// Width \[px\].
    #[serde(default = "default_width")]
    pub width: u32,
    /// Height \[px\].
    #[serde(default = "default_height")]
    pub height: u32,
    /// The frame to draw (1-based); with neither it nor `time_s`, the middle of the hold for a
    /// synthesized reach, the middle of the trial otherwise (as `render`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<usize>,
    /// The time \[s\] of the frame to draw (the nearest sample).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_s: Option<f64>,
    /// Muscle colours: nmfp, force, stress or length.
    #[serde(default = "default_colour_by")]
    pub colour_by: String,
    /// Draw the wrapping surfaces.
    #[serde(default, skip_serializing_if = "is_false")]
    pub wraps: bool,
    /// No legend, time or warnings on the image.
    #[serde(default, skip_serializing_if = "is_false")]
    pub plain: bool,
    /// Also draw the reach envelope (as `render --envelope`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope: Option<EnvelopeImage>,
    /// A pixel differs when a channel differs by more than this (0–255).
    #[serde(default = "default_channel")]
    pub channel_tolerance: u8,
    /// The largest fraction of pixels that may differ (0–1).
    #[serde(default = "default_fraction")]
    pub max_differing_fraction: f64,
    /// The GPU adapter that drew the expected image (written by `--update`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adapter: Option<String>,
}

/// The reach envelope on an image (`render --envelope`, docs/model.md §8.1).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvelopeImage {
    /// What the points show: effort-eq7, effort-eq8, max-nmfp, gh-contact, stability-margin.
    #[serde(default = "default_measure")]
    pub measure: String,
    /// The iso-surface's level in the measure's shown unit, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub level: Option<f64>,
    /// Azimuths START:STOP:STEP \[deg\].
    #[serde(default = "default_azimuth")]
    pub azimuth: String,
    /// Elevations START:STOP:STEP \[deg\].
    #[serde(default = "default_elevation")]
    pub elevation: String,
    /// Distances START:STOP:STEP [% of maximum reach].
    #[serde(default = "default_distance")]
    pub distance: String,
}

fn default_view() -> String {
    "oblique".into()
}
fn default_width() -> u32 {
    320
}
fn default_height() -> u32 {
    240
}
fn default_colour_by() -> String {
    "nmfp".into()
}
fn default_channel() -> u8 {
    GOLDEN_CHANNEL_TOLERANCE
}
fn default_fraction() -> f64 {
    GOLDEN_MAX_DIFFERING
}
fn default_measure() -> String {
    "effort-eq7".into()
}
fn default_azimuth() -> String {
    "-45:135:15".into()
}
fn default_elevation() -> String {
    "-30:90:15".into()
}
fn default_distance() -> String {
    "40:100:10".into()
}
fn is_false(b: &bool) -> bool {
    !*b
}

impl ImageSpec {
    /// An image of this name with every other setting at its default.
    pub fn named(name: &str) -> Self {
        Self {
            name: name.to_string(),
            view: default_view(),
            width: default_width(),
            height: default_height(),
            frame: None,
            time_s: None,
            colour_by: default_colour_by(),
            wraps: false,
            plain: false,
            envelope: None,
            channel_tolerance: default_channel(),
            max_differing_fraction: default_fraction(),
            adapter: None,
        }
    }

    /// The view.
    pub fn view(&self) -> Result<View, String> {
        View::from_name(&self.view).ok_or_else(|| {
            format!(
                "view {:?}: use front, back, side, top or oblique",
                self.view
            )
        })
    }

    /// The muscle colours.
    pub fn colour_source(&self) -> Result<ColourSource, String> {
        ColourSource::from_name(&self.colour_by).ok_or_else(|| {
            format!(
                "colour_by {:?}: use nmfp, force, stress or length",
                self.colour_by
            )
        })
    }

    /// Whether the settings are usable; the message names the setting and its range.
    pub fn validate(&self) -> Result<(), String> {
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(format!(
                "name {:?}: a plain word of letters, digits, _ and - (the file NAME.IMAGE.png)",
                self.name
            ));
        }
        self.view()?;
        self.colour_source()?;
        for (k, v) in [("width", self.width), ("height", self.height)] {
            if !(16..=8192).contains(&v) {
                return Err(format!("{k} = {v}: each side is 16–8192 pixels"));
            }
        }
        if self.frame == Some(0) {
            return Err("frame = 0: frames are numbered from 1".into());
        }
        if self.frame.is_some() && self.time_s.is_some() {
            return Err("give frame or time_s, not both".into());
        }
        if self.time_s.is_some_and(|t| !t.is_finite()) {
            return Err("time_s: not a finite number".into());
        }
        if !(self.max_differing_fraction.is_finite()
            && (0.0..=1.0).contains(&self.max_differing_fraction))
        {
            return Err(format!(
                "max_differing_fraction = {}: a fraction 0–1",
                self.max_differing_fraction
            ));
        }
        if let Some(e) = &self.envelope {
            e.validate()?;
        }
        Ok(())
    }
}

impl EnvelopeImage {
    /// The measure.
    pub fn measure(&self) -> Result<Measure, String> {
        Measure::parse(&self.measure).map_err(|e| format!("envelope.measure: {e}"))
    }

    /// Whether the settings are usable.
    pub fn validate(&self) -> Result<(), String> {
        self.measure()?;
        for (field, text) in [
            ("azimuth", &self.azimuth),
            ("elevation", &self.elevation),
            ("distance", &self.distance),
        ] {
            GridAxis::parse(field, text).map_err(|e| format!("envelope.{e}"))?;
        }
        if self.level.is_some_and(|l| !l.is_finite()) {
            return Err("envelope.level: not a finite number".into());
        }
        Ok(())
    }
}

/// How a drawn image compares with its expected one.
#[derive(Clone, Debug, PartialEq)]
pub enum ImageOutcome {
    /// Within the tolerance.
    Same(ImageDiff),
    /// More pixels differ than the tolerance allows.
    Differs(ImageDiff),
    /// The sizes differ: (expected, actual) \[px\].
    Size((u32, u32), (u32, u32)),
}

impl ImageOutcome {
    /// Whether the image passes.
    pub fn passes(&self) -> bool {
        matches!(self, ImageOutcome::Same(_))
    }

    /// What differs, for the report: `412 of 76800 pixels differ by more than 24 (largest 187;
    /// at most 3 may)`.
    pub fn describe(&self, spec: &ImageSpec) -> String {
        match self {
            ImageOutcome::Same(d) | ImageOutcome::Differs(d) => format!(
                "{} of {} pixels differ by more than {} (largest {}; at most {} may)",
                d.differing,
                d.total,
                spec.channel_tolerance,
                d.max_channel,
                allowed(spec, d.total)
            ),
            ImageOutcome::Size((ew, eh), (aw, ah)) => {
                format!("the image is {aw}×{ah}, the expected one {ew}×{eh}")
            }
        }
    }
}

/// The number of pixels of `total` that may differ.
fn allowed(spec: &ImageSpec, total: usize) -> usize {
    (spec.max_differing_fraction * total as f64).floor() as usize
}

/// Compare `actual` with `expected` under `spec`'s tolerance (module docs of
/// [`crate::check`]).
pub fn compare_images(spec: &ImageSpec, expected: &RgbaImage, actual: &RgbaImage) -> ImageOutcome {
    match expected.diff(actual, spec.channel_tolerance) {
        None => ImageOutcome::Size(
            (expected.width, expected.height),
            (actual.width, actual.height),
        ),
        Some(d) if d.differing <= allowed(spec, d.total) => ImageOutcome::Same(d),
        Some(d) => ImageOutcome::Differs(d),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_image_fails_past_its_share_of_differing_pixels() {
        let spec = ImageSpec {
            max_differing_fraction: 0.1,
            ..ImageSpec::named("hold")
        };
        let a = RgbaImage::filled(10, 10, [100, 100, 100, 255]);
        let mut b = a.clone();
        // Within the channel tolerance: not a differing pixel.
        b.blend(0, 0, [120, 100, 100, 255]);
        for x in 0..10 {
            b.blend(x, 5, [200, 100, 100, 255]);
        }
        assert!(
            compare_images(&spec, &a, &b).passes(),
            "10 of 100 may differ"
        );
        b.blend(0, 6, [200, 100, 100, 255]);
        let o = compare_images(&spec, &a, &b);
        assert!(!o.passes());
        assert_eq!(
            o.describe(&spec),
            "11 of 100 pixels differ by more than 24 (largest 100; at most 10 may)"
        );
        let small = RgbaImage::filled(5, 10, [0, 0, 0, 255]);
        assert!(matches!(
            compare_images(&spec, &a, &small),
            ImageOutcome::Size((10, 10), (5, 10))
        ));
    }

    #[test]
    fn settings_out_of_range_are_named() {
        let bad = |s: ImageSpec| s.validate().expect_err("refused");
        assert!(bad(ImageSpec::named("a b")).contains("plain word"));
        assert!(bad(ImageSpec {
            view: "below".into(),
            ..ImageSpec::named("a")
        })
        .contains("oblique"));
        assert!(bad(ImageSpec {
            width: 8,
            ..ImageSpec::named("a")
        })
        .contains("16–8192"));
        assert!(bad(ImageSpec {
            frame: Some(2),
            time_s: Some(1.0),
            ..ImageSpec::named("a")
        })
        .contains("not both"));
        let env = EnvelopeImage {
            measure: "effort-eq7".into(),
            level: None,
            azimuth: "0:90".into(),
            elevation: default_elevation(),
            distance: default_distance(),
        };
        assert!(bad(ImageSpec {
            envelope: Some(env),
            ..ImageSpec::named("a")
        })
        .contains("azimuth"));
        assert!(ImageSpec::named("hold_oblique-2").validate().is_ok());
    }
}
