//! Colour maps and the quantities muscles can be coloured by.
//!
//! The default map is viridis (perceptually uniform, readable by people with the common forms
//! of colour-blindness, and monotonic in lightness so it survives greyscale printing).
//! Data: the viridis colormap by Stéfan van der Walt and Nathaniel Smith (2015, CC0), sampled at
//! ten evenly spaced points as published in R's viridisLite (`viridis(10)`); between samples we
//! interpolate linearly in sRGB.

/// An sRGB colour with alpha, each channel 0–1.
pub type Rgba = [f32; 4];

/// viridis at t = 0, 1/9, …, 1 (sRGB, 0–255).
const VIRIDIS: [[u8; 3]; 10] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x28, 0x78],
    [0x3e, 0x4a, 0x89],
    [0x31, 0x68, 0x8e],
    [0x26, 0x82, 0x8e],
    [0x1f, 0x9e, 0x89],
    [0x35, 0xb7, 0x79],
    [0x6d, 0xcd, 0x59],
    [0xb4, 0xde, 0x2c],
    [0xfd, 0xe7, 0x25],
];

/// A blue–white–red diverging map for signed quantities (blue negative), the end colours of
/// ColorBrewer's RdBu (Brewer 2002, Apache-2.0 licensed data) with white in the middle.
const DIVERGING: [[u8; 3]; 3] = [[0x21, 0x66, 0xac], [0xf7, 0xf7, 0xf7], [0xb2, 0x18, 0x2b]];

/// Which colour map.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Colormap {
    /// viridis: dark purple (low) → green → yellow (high).
    #[default]
    Viridis,
    /// Blue (low) → white → red (high).
    BlueRed,
}

impl Colormap {
    /// All maps, for menus.
    pub const ALL: [Colormap; 2] = [Colormap::Viridis, Colormap::BlueRed];

    /// Name for menus and files.
    pub fn name(self) -> &'static str {
        match self {
            Colormap::Viridis => "viridis",
            Colormap::BlueRed => "blue-red",
        }
    }

    /// The colour at `t` ∈ [0, 1] (clamped; NaN maps to 0), opaque sRGB.
    pub fn at(self, t: f64) -> Rgba {
        let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
        let table: &[[u8; 3]] = match self {
            Colormap::Viridis => &VIRIDIS,
            Colormap::BlueRed => &DIVERGING,
        };
        let x = t * (table.len() - 1) as f64;
        let i = (x.floor() as usize).min(table.len() - 2);
        let f = (x - i as f64) as f32;
        let (a, b) = (table[i], table[i + 1]);
        let c = |k: usize| (f32::from(a[k]) * (1.0 - f) + f32::from(b[k]) * f) / 255.0;
        [c(0), c(1), c(2), 1.0]
    }
}

/// What muscle colours show (the one table the scene, the legend and the app's menus share).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ColourSource {
    /// Normalised muscle force f / F_max (nMFP, dissertation eq 4.2) [–].
    #[default]
    NormalisedForce,
    /// Muscle force \[N\].
    Force,
    /// Muscle stress f / PCSA [N/cm²].
    Stress,
    /// Path length \[m\].
    Length,
}

impl ColourSource {
    /// All sources, for menus.
    pub const ALL: [ColourSource; 4] = [
        ColourSource::NormalisedForce,
        ColourSource::Force,
        ColourSource::Stress,
        ColourSource::Length,
    ];

    /// Name for menus, legends and command lines.
    pub fn name(self) -> &'static str {
        match self {
            ColourSource::NormalisedForce => "nmfp",
            ColourSource::Force => "force",
            ColourSource::Stress => "stress",
            ColourSource::Length => "length",
        }
    }

    /// Parse a name as [`ColourSource::name`] writes it.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }

    /// Legend title with unit.
    pub fn title(self) -> &'static str {
        match self {
            ColourSource::NormalisedForce => "muscle force, % of capacity",
            ColourSource::Force => "muscle force [N]",
            ColourSource::Stress => "muscle stress [N/cm2]",
            ColourSource::Length => "muscle length [cm]",
        }
    }

    /// Factor from the quantity's SI value to the legend's unit.
    pub fn display_factor(self) -> f64 {
        match self {
            ColourSource::NormalisedForce => 100.0,
            ColourSource::Force | ColourSource::Stress => 1.0,
            ColourSource::Length => 100.0,
        }
    }
}

/// The value range mapped onto the colour map [in the source's SI unit; nMFP as a fraction].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ColourRange {
    /// Value shown at the low end.
    pub lo: f64,
    /// Value shown at the high end (values above saturate).
    pub hi: f64,
}

impl ColourRange {
    /// Where `v` falls in the range, 0–1 (clamped).
    pub fn normalise(&self, v: f64) -> f64 {
        let span = self.hi - self.lo;
        if !(span.is_finite() && span > 0.0) {
            return 0.0;
        }
        ((v - self.lo) / span).clamp(0.0, 1.0)
    }

    /// The default range for nMFP: 0–50 % of capacity. Sub-maximal reaches rarely load an
    /// element beyond half its capacity, and on 0–50 % a 5 % force sits a tenth of the way up
    /// the map, clearly apart from an idle element (on 0–100 % it would be a twentieth).
    pub const NMFP_DEFAULT: ColourRange = ColourRange { lo: 0.0, hi: 0.5 };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_end_points_and_samples() {
        let c = Colormap::Viridis;
        assert_eq!(c.at(0.0), [68.0 / 255.0, 1.0 / 255.0, 84.0 / 255.0, 1.0]);
        assert_eq!(c.at(1.0), [253.0 / 255.0, 231.0 / 255.0, 37.0 / 255.0, 1.0]);
        let mid = c.at(5.0 / 9.0);
        assert!((mid[1] - 158.0 / 255.0).abs() < 1e-6);
        assert_eq!(c.at(f64::NAN), c.at(0.0));
        assert_eq!(c.at(2.0), c.at(1.0));
    }

    #[test]
    fn viridis_lightness_increases() {
        let luma = |c: Rgba| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        let mut last = -1.0;
        for i in 0..=100 {
            let l = luma(Colormap::Viridis.at(f64::from(i) / 100.0));
            assert!(l > last);
            last = l;
        }
    }

    #[test]
    fn five_percent_is_visible_on_the_default_range() {
        let r = ColourRange::NMFP_DEFAULT;
        let (a, b) = (
            Colormap::Viridis.at(r.normalise(0.0)),
            Colormap::Viridis.at(r.normalise(0.05)),
        );
        let d = (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0f32, f32::max);
        assert!(d > 0.1, "5 % differs from 0 by {d}");
    }

    #[test]
    fn sources_round_trip_names() {
        for s in ColourSource::ALL {
            assert_eq!(ColourSource::from_name(s.name()), Some(s));
        }
    }
}
