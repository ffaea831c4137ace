//! RGBA images: what the offscreen renderer reads back, what PNG files hold, and the one
//! comparison golden-image tests use.

use std::path::Path;

/// An 8-bit sRGB RGBA image, rows top to bottom, no padding.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RgbaImage {
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// width × height × 4 bytes.
    pub pixels: Vec<u8>,
}

/// Errors reading or writing images.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// File system.
    #[error("{file}: {source}")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// PNG coding.
    #[error("{file}: not a readable PNG: {reason}")]
    Png {
        /// File.
        file: String,
        /// Why the bytes were refused.
        reason: PngError,
    },
}

/// Why PNG bytes could not be decoded into an [`RgbaImage`].
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    /// The `png` crate refused the bytes.
    #[error("{0}")]
    Decode(png::DecodingError),
    /// The decoded image would not fit in memory.
    #[error("image too large")]
    TooLarge,
    /// Not 8 bits per channel.
    #[error("{0:?} bits per channel; expected 8")]
    BitDepth(png::BitDepth),
    /// Neither RGB nor RGBA.
    #[error("colour type {0:?}; expected RGB or RGBA")]
    ColourType(png::ColorType),
}

/// How two images differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageDiff {
    /// Pixels whose largest channel difference exceeds the threshold.
    pub differing: usize,
    /// Largest channel difference anywhere (0–255).
    pub max_channel: u8,
    /// Pixels compared.
    pub total: usize,
}

impl RgbaImage {
    /// A `width` × `height` image filled with `rgba`.
    pub fn filled(width: u32, height: u32, rgba: [u8; 4]) -> Self {
        let n = width as usize * height as usize;
        Self {
            width,
            height,
            pixels: rgba.iter().copied().cycle().take(n * 4).collect(),
        }
    }

    /// The pixel at (x, y).
    pub fn get(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }

    /// Blend `rgba` (straight alpha) over the pixel at (x, y); outside the image is ignored.
    pub fn blend(&mut self, x: i64, y: i64, rgba: [u8; 4]) {
        if x < 0 || y < 0 || x >= i64::from(self.width) || y >= i64::from(self.height) {
            return;
        }
        let i = 4 * (y as usize * self.width as usize + x as usize);
        let a = u32::from(rgba[3]);
        for (dst, src) in self.pixels[i..i + 3].iter_mut().zip(rgba) {
            let (s, d) = (u32::from(src), u32::from(*dst));
            *dst = ((s * a + d * (255 - a) + 127) / 255) as u8;
        }
        self.pixels[i + 3] = 255;
    }

    /// Encode as PNG bytes.
    pub fn to_png(&self) -> Vec<u8> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width, self.height);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            // Encoding into memory cannot fail for a well-formed image.
            if let Ok(mut w) = enc.write_header() {
                let _ = w.write_image_data(&self.pixels);
            }
        }
        out
    }

    /// Write a PNG file (atomically: a temporary file renamed over the target).
    pub fn write_png(&self, path: &Path) -> Result<(), ImageError> {
        crate::textfile::write_atomic(path, &self.to_png()).map_err(|source| ImageError::Io {
            file: path.display().to_string(),
            source,
        })
    }

    /// Read an 8-bit RGBA or RGB PNG file.
    pub fn read_png(path: &Path) -> Result<Self, ImageError> {
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| ImageError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_png(&bytes).map_err(|reason| ImageError::Png { file, reason })
    }

    /// Decode PNG bytes (8-bit RGBA or RGB).
    pub fn from_png(bytes: &[u8]) -> Result<Self, PngError> {
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec.read_info().map_err(PngError::Decode)?;
        let mut buf = vec![0; reader.output_buffer_size().ok_or(PngError::TooLarge)?];
        let info = reader.next_frame(&mut buf).map_err(PngError::Decode)?;
        if info.bit_depth != png::BitDepth::Eight {
            return Err(PngError::BitDepth(info.bit_depth));
        }
        let data = &buf[..info.buffer_size()];
        let pixels = match info.color_type {
            png::ColorType::Rgba => data.to_vec(),
            png::ColorType::Rgb => data
                .chunks_exact(3)
                .flat_map(|c| [c[0], c[1], c[2], 255])
                .collect(),
            other => return Err(PngError::ColourType(other)),
        };
        Ok(Self {
            width: info.width,
            height: info.height,
            pixels,
        })
    }

    /// Compare with another image of the same size: pixels whose largest channel difference
    /// exceeds `threshold`. None when the sizes differ.
    pub fn diff(&self, other: &RgbaImage, threshold: u8) -> Option<ImageDiff> {
        if (self.width, self.height) != (other.width, other.height) {
            return None;
        }
        let mut differing = 0;
        let mut max_channel = 0u8;
        for (a, b) in self
            .pixels
            .chunks_exact(4)
            .zip(other.pixels.chunks_exact(4))
        {
            let d = (0..4).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
            max_channel = max_channel.max(d);
            if d > threshold {
                differing += 1;
            }
        }
        Some(ImageDiff {
            differing,
            max_channel,
            total: self.pixels.len() / 4,
        })
    }

    /// An image of where two images differ (red where they differ, faded original elsewhere),
    /// for looking at a failed comparison.
    pub fn diff_image(&self, other: &RgbaImage, threshold: u8) -> Option<RgbaImage> {
        if (self.width, self.height) != (other.width, other.height) {
            return None;
        }
        let mut out = self.clone();
        for (o, (a, b)) in out.pixels.chunks_exact_mut(4).zip(
            self.pixels
                .chunks_exact(4)
                .zip(other.pixels.chunks_exact(4)),
        ) {
            let d = (0..4).map(|k| a[k].abs_diff(b[k])).max().unwrap_or(0);
            if d > threshold {
                o.copy_from_slice(&[255, 0, 0, 255]);
            } else {
                for k in 0..3 {
                    o[k] = 192 + a[k] / 4;
                }
            }
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip() {
        let mut img = RgbaImage::filled(7, 5, [10, 20, 30, 255]);
        img.blend(3, 2, [255, 0, 0, 255]);
        let back = RgbaImage::from_png(&img.to_png()).expect("decode");
        assert_eq!(back, img);
        assert_eq!(back.get(3, 2), [255, 0, 0, 255]);
    }

    #[test]
    fn diff_counts_pixels_over_threshold() {
        let a = RgbaImage::filled(4, 4, [100, 100, 100, 255]);
        let mut b = a.clone();
        b.blend(0, 0, [110, 100, 100, 255]);
        b.blend(1, 0, [200, 100, 100, 255]);
        let d = a.diff(&b, 16).expect("same size");
        assert_eq!((d.differing, d.max_channel, d.total), (1, 100, 16));
        assert!(a.diff(&RgbaImage::filled(3, 4, [0; 4]), 0).is_none());
    }
}
