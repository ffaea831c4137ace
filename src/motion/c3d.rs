//! C3D motion-capture files (docs/model.md §2.3), read through the `c3dio` crate into [`MarkerData`].
//!
//! - Markers are the 3-D points, named by `POINT:LABELS` (blank labels become `POINT<n>`,
//!   1-based; duplicate labels are refused).
//! - Units from `POINT:UNITS` (`mm`, `cm`, `m`); coordinates are converted to metres.
//! - Sample rate from the file's point rate; the time of frame `i` (0-based) is
//!   `(first_frame − 1 + i) / rate`, so a trial that starts at frame 1 starts at t = 0.
//! - A point whose residual is negative (the C3D convention for "invalid", which is how `c3dio`
//!   returns it) is a missing sample (`None`). A valid point with a NaN or infinite coordinate is
//!   an error naming the frame and marker.
//!
//! Before the bytes are handed to `c3dio` the header is checked here (the `0x50` magic byte,
//! block pointers inside the file, processor type, frame range, enough data for the frames the
//! header declares), so that a wrong or truncated file gets a clear message; any failure inside
//! `c3dio` (including a panic on malformed parameters) is reported as a [`MotionError::C3d`].

use std::collections::BTreeMap;
use std::path::Path;

pub use super::error::C3dError;
use super::{parse_unit, read_bytes, MarkerData, MotionError};
use crate::math::Vec3;

/// The C3D block size \[bytes\].
const BLOCK: usize = 512;
/// The second byte of every C3D file.
const MAGIC: u8 = 0x50;

/// Reads a C3D file's 3-D points.
pub fn read_c3d(path: &Path) -> Result<MarkerData, MotionError> {
    let bytes = read_bytes(path)?;
    parse_c3d_bytes(&bytes, &path.display().to_string())
}

/// Parses C3D bytes; `source` names the file in messages.
pub fn parse_c3d_bytes(bytes: &[u8], source: &str) -> Result<MarkerData, MotionError> {
    let file = source;
    let err = |reason: C3dError| MotionError::C3d {
        file: file.to_string(),
        reason,
    };
    precheck(bytes).map_err(err)?;

    // c3dio indexes slices with header-derived offsets; a malformed parameter section can make
    // it panic. Contain that and report it as a refused file.
    let parsed =
        std::panic::catch_unwind(|| c3dio::C3d::from_bytes(bytes).map_err(|e| format!("{e:?}")));
    let c3d = match parsed {
        Ok(Ok(c3d)) => c3d,
        Ok(Err(e)) => return Err(err(C3dError::C3dio(e))),
        Err(_) => return Err(err(C3dError::C3dioPanic)),
    };

    let points = &c3d.points;
    let rate = f64::from(points.frame_rate);
    if !(rate.is_finite() && rate > 0.0) {
        return Err(err(C3dError::BadRate(rate)));
    }
    let unit_text: String = points.units.iter().collect();
    let unit = parse_unit(unit_text.trim_matches(|c: char| c.is_whitespace() || c == '\0'))
        .ok_or_else(|| MotionError::Units {
            file: file.to_string(),
            message: format!(
                "POINT:UNITS is `{}`, not one of mm, cm, m; fix the parameter in the C3D file",
                unit_text.trim()
            ),
        })?;
    let scale = unit.to_metres();

    let frames = points.rows();
    let count = points.cols();
    let mut names = Vec::with_capacity(count);
    for j in 0..count {
        let label = points
            .labels
            .get(j)
            .map(|l| l.trim().to_string())
            .filter(|l| !l.is_empty())
            .unwrap_or_else(|| format!("POINT{}", j + 1));
        if names.contains(&label) {
            return Err(MotionError::Invalid {
                file: file.to_string(),
                message: format!(
                    "point label `{label}` appears twice in POINT:LABELS; rename one of them"
                ),
            });
        }
        names.push(label);
    }
    let first = f64::from(points.first_frame.saturating_sub(1));
    let times_s: Vec<f64> = (0..frames).map(|i| (first + i as f64) / rate).collect();
    let mut markers = BTreeMap::new();
    for (j, name) in names.into_iter().enumerate() {
        let mut track = Vec::with_capacity(frames);
        for i in 0..frames {
            let p = points.get(i, j).ok_or_else(|| {
                err(C3dError::MissingPoint {
                    point: j + 1,
                    frame: i + 1,
                })
            })?;
            if p.residual < 0.0 {
                track.push(None);
                continue;
            }
            let v = Vec3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
            if !v.iter().all(|c| c.is_finite()) {
                return Err(MotionError::NonFinite {
                    file: file.to_string(),
                    at: super::frame_at(i),
                    marker: name,
                });
            }
            track.push(Some(v * scale));
        }
        markers.insert(name, track);
    }
    let data = MarkerData {
        source: source.to_string(),
        sample_rate_hz: rate,
        times_s,
        markers,
    };
    data.validate()?;
    Ok(data)
}

/// Header checks that `c3dio` does not make (or makes by panicking).
fn precheck(bytes: &[u8]) -> Result<(), C3dError> {
    if bytes.len() < BLOCK {
        return Err(C3dError::ShortHeader(bytes.len()));
    }
    if bytes[1] != MAGIC {
        return Err(C3dError::WrongMagic(bytes[1]));
    }
    let param_block = usize::from(bytes[0]);
    if param_block == 0 {
        return Err(C3dError::NoParameterPointer);
    }
    let param_start = BLOCK * (param_block - 1);
    if bytes.len() < param_start + BLOCK {
        return Err(C3dError::ParametersPastEnd {
            block: param_block,
            bytes: bytes.len(),
        });
    }
    let processor = bytes[param_start + 3];
    let big_endian = match processor {
        0x54 | 0x55 => false,
        0x56 => true,
        other => return Err(C3dError::UnknownProcessor(other)),
    };
    let word = |i: usize| {
        let b = [bytes[2 * i], bytes[2 * i + 1]];
        usize::from(if big_endian {
            u16::from_be_bytes(b)
        } else {
            u16::from_le_bytes(b)
        })
    };
    // Header words (0-based): 1 points, 2 analog samples/frame, 3 first frame, 4 last frame,
    // 8 data start block.
    let num_points = word(1);
    let analog_per_frame = word(2);
    let first_frame = word(3);
    let last_frame = word(4);
    let data_block = word(8);
    if data_block <= param_block {
        return Err(C3dError::DataBeforeParameters {
            data_block,
            param_block,
        });
    }
    if bytes.len() < BLOCK * data_block {
        return Err(C3dError::DataPastEnd {
            block: data_block,
            bytes: bytes.len(),
        });
    }
    if last_frame < first_frame {
        return Err(C3dError::FrameRange {
            first: first_frame,
            last: last_frame,
        });
    }
    // The sign of the scale factor (header words 7–8, a float in the processor's format) says
    // integer (> 0: 8 bytes a point, 2 an analog sample) or float (≤ 0: 16 and 4) samples.
    let sign_byte = match processor {
        0x54 => bytes[15],
        0x55 => bytes[13],
        _ => bytes[12],
    };
    let integer = sign_byte & 0x80 == 0 && bytes[12..16].iter().any(|b| *b != 0);
    let (point_bytes, analog_bytes) = if integer { (8, 2) } else { (16, 4) };
    let frames = last_frame - first_frame + 1;
    let per_frame = num_points * point_bytes + analog_per_frame * analog_bytes;
    let available = bytes.len() - BLOCK * (data_block - 1);
    let needed = frames.saturating_mul(per_frame);
    if needed > available {
        return Err(C3dError::DataTruncated {
            frames,
            points: num_points,
            needed,
            available,
        });
    }
    // The parameter section: every record must fit in it, and the counts c3dio sizes its
    // buffers by (POINT:USED, POINT:FRAMES, ANALOG:USED) must fit the data that follows, so
    // that a crafted file cannot make it allocate gigabytes (found by fuzz_c3d).
    // c3dio parses the parameter records from byte 512 up to the data section, whatever the
    // header's parameter pointer says; scan exactly those bytes.
    let params = scan_parameters(&bytes[BLOCK..BLOCK * (data_block - 1)], big_endian)?;
    let count = |group: &str, name: &str| {
        params
            .iter()
            .find(|p| p.0 == group && p.1 == name)
            .map(|p| p.2)
    };
    let used = count("POINT", "USED").unwrap_or(0).max(num_points);
    let frames = count("POINT", "FRAMES").unwrap_or(0).max(frames);
    let analog = count("ANALOG", "USED").unwrap_or(0);
    let needed = frames.saturating_mul(
        used.saturating_mul(point_bytes)
            .saturating_add(analog.saturating_mul(analog_bytes)),
    );
    if needed > available.saturating_mul(4).max(1 << 20) {
        return Err(C3dError::ParameterCountsTooLarge {
            frames,
            points: used,
            analog,
            needed,
            available,
        });
    }
    Ok(())
}

/// Walk the parameter records (C3D format: per record, signed name length, signed group id,
/// name, 2-byte offset to the next record; parameters then carry type, dimensions and data) and
/// return (group, name, first integer value) for scalar integer parameters. Every record must
/// lie inside the section and every parameter's data must fit before the next record.
fn scan_parameters(sec: &[u8], big_endian: bool) -> Result<Vec<(String, String, usize)>, C3dError> {
    let u16_at = |i: usize| -> Option<usize> {
        let b = [*sec.get(i)?, *sec.get(i + 1)?];
        Some(usize::from(if big_endian {
            u16::from_be_bytes(b)
        } else {
            u16::from_le_bytes(b)
        }))
    };
    let mut groups: Vec<(i8, String)> = Vec::new();
    let mut params: Vec<(i8, String, usize)> = Vec::new();
    let mut pos = 4;
    let bad = C3dError::Malformed;
    // The walk c3dio 0.8 makes (`parse_parameters`): a record starts at `pos`; a group id of 0,
    // or a record starting in the section's last byte, ends the section; the next record
    // starts at the offset word plus `offset` bytes.
    // Every step moves forward, so the walk ends.
    while pos + 1 < sec.len() {
        let id = sec[pos + 1] as i8;
        if id == 0 {
            break;
        }
        // A name length of -128 has no absolute value in an i8: c3dio's `abs()` panics on it
        // (debug) or wraps and walks backwards for ever (release). Found by fuzz_c3d.
        if sec[pos] == 0x80 {
            return Err(bad("a record's name length is -128"));
        }
        let n = usize::from((sec[pos] as i8).unsigned_abs());
        let name_end = pos + 2 + n;
        let name: String = sec
            .get(pos + 2..name_end)
            .ok_or_else(|| bad("a name runs past its end"))?
            .iter()
            .map(|b| char::from(*b))
            .collect();
        let offset = u16_at(name_end).ok_or_else(|| bad("a record runs past its end"))?;
        // For messages: printable characters only, at most 40.
        let shown: String = name
            .chars()
            .filter(|c| c.is_ascii_graphic() || *c == ' ')
            .take(40)
            .collect();
        let next = name_end + offset;
        if next > sec.len() {
            return Err(C3dError::RecordPastEnd {
                name: shown.trim().to_string(),
                offset,
            });
        }
        // Bytes after the offset word: groups carry a description; parameters a type,
        // dimensions, data and a description.
        let mut at = name_end + 2;
        if id > 0 {
            let ty = *sec.get(at).ok_or_else(|| bad("a parameter has no type"))? as i8;
            if !matches!(ty, -1 | 1 | 2 | 4) {
                return Err(C3dError::BadType { name: shown, ty });
            }
            let ndims = usize::from(
                *sec.get(at + 1)
                    .ok_or_else(|| bad("a parameter has no dimensions"))?,
            );
            let dims = sec
                .get(at + 2..at + 2 + ndims)
                .ok_or_else(|| bad("dimensions run past the section"))?;
            // Multiplied in order, as c3dio does: an overflow before a zero dimension is refused.
            let elems = dims
                .iter()
                .try_fold(1usize, |a, d| a.checked_mul(usize::from(*d)))
                .ok_or_else(|| C3dError::DimensionsOverflow(shown.clone()))?;
            let size = elems
                .checked_mul(usize::from(ty.unsigned_abs()))
                .ok_or_else(|| C3dError::SizeOverflow(shown.clone()))?;
            let data = at + 2 + ndims;
            if data.saturating_add(size) >= sec.len() {
                return Err(C3dError::DataPastSection { name: shown, size });
            }
            let value = match ty {
                2 if elems >= 1 => u16_at(data).unwrap_or(0),
                1 if elems >= 1 => usize::from(sec[data]),
                _ => 0,
            };
            params.push((id, name.trim().to_ascii_uppercase(), value));
            at = data + size;
        } else {
            groups.push((-id, name.trim().to_ascii_uppercase()));
        }
        let described = usize::from(
            *sec.get(at)
                .ok_or_else(|| bad("a description length runs past the section"))?,
        );
        if at + 1 + described > sec.len() {
            return Err(C3dError::DescriptionPastEnd(shown.trim().to_string()));
        }
        pos = next;
    }
    Ok(params
        .into_iter()
        .filter_map(|(g, n, v)| {
            groups
                .iter()
                .find(|(id, _)| *id == g)
                .map(|(_, gn)| (gn.clone(), n, v))
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_file_refused() {
        let e = parse_c3d_bytes(&[0u8; 100], "x.c3d")
            .expect_err("must be refused")
            .to_string();
        assert!(e.contains("x.c3d") && e.contains("truncated"), "{e}");
    }

    #[test]
    fn wrong_magic_refused() {
        let mut b = vec![0u8; 2048];
        b[0] = 2;
        b[1] = 0x51;
        let e = parse_c3d_bytes(&b, "x.c3d")
            .expect_err("must be refused")
            .to_string();
        assert!(e.contains("magic"), "{e}");
    }
}
