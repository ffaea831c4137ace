//! The anatomical bone-mesh asset (`assets/model/bones.slbm`): triangle meshes derived from the
//! DAS4 bone meshes (Chadwick et al. 2014, MIT; notice in `assets/model/LICENSE-DAS4`), already
//! moved into the model's segment frames of the **reference** body (docs/model.md §4.1), so
//! that a subject's meshes are the reference ones times the model's uniform scale factor, the
//! same factor its landmarks get (docs/model.md §4.2). `model::derive` writes the file
//! (`shoulderlab derive-asset`); the scene reads it. CPU only: no GPU types here.
//!
//! In: the bytes of a `.slbm` file. Out: a [`BoneMeshAsset`], a list of [`BonePart`]s (positions
//! \[m\], unit normals, triangles), each fixed to one [`Bone`].
//!
//! # The format, version 1 (all numbers little-endian)
//!
//! ```text
//! header   "SLBM" · u16 version (1) · u16 part count
//! part     u8 name length · name (UTF-8) · u8 bone (index in Bone::ALL) · u8 flags
//!          (bit 0: context — drawn muted, e.g. the skull) · u32 vertex count V · u32 triangle
//!          count T · f32×3 box origin [m] · f32×3 box extent [m]
//!          V × u16×3 positions: p = origin + extent · q / 65535 (bone frame, reference body)
//!          V × i8×2 normals, octahedral (Cigolle et al. 2014, "A survey of efficient
//!          representations for independent unit vectors"), snorm: n = oct⁻¹(e / 127)
//!          T × 3 indices, u16 when V ≤ 65536, u32 otherwise; counter-clockwise seen from outside
//! trailer  "END!"
//! ```
//!
//! A position is exact to extent / 131070 (≈ 4 µm for a 50 cm box), a normal to about 1°.

use crate::model::asset::Bone;

/// The file's magic bytes.
const MAGIC: &[u8; 4] = b"SLBM";
/// The trailer that closes a complete file.
const TRAILER: &[u8; 4] = b"END!";
/// The format version this reader and writer speak.
pub const FORMAT_VERSION: u16 = 1;

/// The anatomical bone meshes shipped with the program (`assets/model/bones.slbm`). Native
/// builds embed them; the browser build fetches the file beside its module instead, so the
/// wasm does not carry them.
#[cfg(not(target_arch = "wasm32"))]
pub const DEFAULT_BONE_MESHES: &[u8] = include_bytes!("../../assets/model/bones.slbm");

/// One mesh fixed to a bone, in the bone's frame of the reference body \[m\].
#[derive(Clone, Debug, PartialEq)]
pub struct BonePart {
    /// What it is (e.g. `humerus`, `ribs`, `skull`).
    pub name: String,
    /// The bone it moves with.
    pub bone: Bone,
    /// Context only (skull, jaw): drawn muted so that the shoulder stands out.
    pub context: bool,
    /// Vertex positions \[m\].
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, three indices each, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl BonePart {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// Every part of the anatomical skeleton.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BoneMeshAsset {
    /// The parts, in file order.
    pub parts: Vec<BonePart>,
}

/// A bone-mesh file that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoneMeshError {
    /// The file does not start with `SLBM`.
    #[error("not a ShoulderLab bone-mesh file (no SLBM magic)")]
    NotSlbm,
    /// A version this reader does not speak.
    #[error("bone-mesh format version {0} is not supported (this program reads version {FORMAT_VERSION})")]
    Version(u16),
    /// The file ends early.
    #[error("bone-mesh file truncated at byte {0} ({1})")]
    Truncated(usize, &'static str),
    /// A field has a value the format does not allow.
    #[error("bone-mesh part {part}: {message}")]
    Invalid {
        /// Part index (0-based).
        part: usize,
        /// What is wrong.
        message: String,
    },
}

impl BoneMeshAsset {
    /// Total triangles over all parts.
    pub fn triangle_count(&self) -> usize {
        self.parts.iter().map(BonePart::triangle_count).sum()
    }

    /// The parts of one bone.
    pub fn parts_of(&self, bone: Bone) -> impl Iterator<Item = &BonePart> {
        self.parts.iter().filter(move |p| p.bone == bone)
    }

    /// The shipped meshes (native builds).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn shipped() -> Result<Self, BoneMeshError> {
        Self::decode(DEFAULT_BONE_MESHES)
    }

    /// Encode in the format of the module docs.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(self.parts.len() as u16).to_le_bytes());
        for p in &self.parts {
            encode_part(p, &mut out);
        }
        out.extend_from_slice(TRAILER);
        out
    }

    /// Decode a file of the format of the module docs; every index is checked.
    pub fn decode(bytes: &[u8]) -> Result<Self, BoneMeshError> {
        let mut r = Reader { bytes, at: 0 };
        if r.take(4, "magic")? != MAGIC {
            return Err(BoneMeshError::NotSlbm);
        }
        let version = r.u16("version")?;
        if version != FORMAT_VERSION {
            return Err(BoneMeshError::Version(version));
        }
        let n = r.u16("part count")? as usize;
        let parts = (0..n)
            .map(|k| decode_part(&mut r, k))
            .collect::<Result<Vec<_>, _>>()?;
        if r.take(4, "trailer")? != TRAILER {
            return Err(BoneMeshError::Invalid {
                part: n,
                message: "no END! trailer after the last part".into(),
            });
        }
        Ok(Self { parts })
    }
}

fn encode_part(p: &BonePart, out: &mut Vec<u8>) {
    let name = p.name.as_bytes();
    let name = &name[..name.len().min(255)];
    out.push(name.len() as u8);
    out.extend_from_slice(name);
    out.push(Bone::ALL.iter().position(|b| *b == p.bone).unwrap_or(0) as u8);
    out.push(u8::from(p.context));
    let nv = p.positions.len();
    out.extend_from_slice(&(nv as u32).to_le_bytes());
    out.extend_from_slice(&(p.triangle_count() as u32).to_le_bytes());
    let (lo, hi) = bounds(&p.positions);
    let extent = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    for v in lo.iter().chain(extent.iter()) {
        out.extend_from_slice(&v.to_le_bytes());
    }
    for q in &p.positions {
        for k in 0..3 {
            let t = if extent[k] > 0.0 {
                (q[k] - lo[k]) / extent[k]
            } else {
                0.0
            };
            let u = (t.clamp(0.0, 1.0) * 65535.0).round() as u16;
            out.extend_from_slice(&u.to_le_bytes());
        }
    }
    for n in &p.normals {
        let e = oct_encode(*n);
        out.extend_from_slice(&[e[0] as u8, e[1] as u8]);
    }
    let wide = nv > 65536;
    for &i in &p.indices[..p.triangle_count() * 3] {
        if wide {
            out.extend_from_slice(&i.to_le_bytes());
        } else {
            out.extend_from_slice(&(i as u16).to_le_bytes());
        }
    }
}

fn decode_part(r: &mut Reader<'_>, part: usize) -> Result<BonePart, BoneMeshError> {
    let invalid = |message: String| BoneMeshError::Invalid { part, message };
    let len = r.u8("name length")? as usize;
    let name = std::str::from_utf8(r.take(len, "name")?)
        .map_err(|_| invalid("the name is not UTF-8".into()))?
        .to_string();
    let bone_index = r.u8("bone")? as usize;
    let bone = *Bone::ALL
        .get(bone_index)
        .ok_or_else(|| invalid(format!("bone index {bone_index} is not 0–5")))?;
    let flags = r.u8("flags")?;
    let nv = r.u32("vertex count")? as usize;
    let nt = r.u32("triangle count")? as usize;
    // Bound the counts by what the rest of the file can hold before allocating.
    let index_size = if nv > 65536 { 4 } else { 2 };
    let need = nv
        .checked_mul(8)
        .and_then(|a| nt.checked_mul(3 * index_size).map(|b| a + b + 24));
    if need.is_none_or(|n| n > r.bytes.len() - r.at) {
        return Err(BoneMeshError::Truncated(r.at, "part data"));
    }
    let mut f = [0f32; 6];
    for v in &mut f {
        *v = f32::from_le_bytes(r.array("box")?);
    }
    let positions = (0..nv)
        .map(|_| {
            let mut p = [0f32; 3];
            for (k, c) in p.iter_mut().enumerate() {
                let q = u16::from_le_bytes(r.array("position")?) as f32 / 65535.0;
                *c = f[k] + f[3 + k] * q;
            }
            Ok(p)
        })
        .collect::<Result<Vec<_>, BoneMeshError>>()?;
    let normals = (0..nv)
        .map(|_| {
            let e: [u8; 2] = r.array("normal")?;
            Ok(oct_decode([e[0] as i8, e[1] as i8]))
        })
        .collect::<Result<Vec<_>, BoneMeshError>>()?;
    let indices = (0..nt * 3)
        .map(|_| {
            let i = if index_size == 4 {
                u32::from_le_bytes(r.array("index")?)
            } else {
                u16::from_le_bytes(r.array("index")?) as u32
            };
            if i as usize >= nv {
                return Err(invalid(format!("index {i} ≥ vertex count {nv}")));
            }
            Ok(i)
        })
        .collect::<Result<Vec<_>, BoneMeshError>>()?;
    Ok(BonePart {
        name,
        bone,
        context: flags & 1 != 0,
        positions,
        normals,
        indices,
    })
}

/// A cursor over the file's bytes.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], BoneMeshError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|e| *e <= self.bytes.len())
            .ok_or(BoneMeshError::Truncated(self.at, what))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    fn array<const N: usize>(&mut self, what: &'static str) -> Result<[u8; N], BoneMeshError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }

    fn u8(&mut self, what: &'static str) -> Result<u8, BoneMeshError> {
        Ok(self.array::<1>(what)?[0])
    }

    fn u16(&mut self, what: &'static str) -> Result<u16, BoneMeshError> {
        Ok(u16::from_le_bytes(self.array(what)?))
    }

    fn u32(&mut self, what: &'static str) -> Result<u32, BoneMeshError> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
}

/// Axis-aligned bounds (min, max); zeros for no points.
fn bounds(points: &[[f32; 3]]) -> ([f32; 3], [f32; 3]) {
    if points.is_empty() {
        return ([0.0; 3], [0.0; 3]);
    }
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Octahedral encoding of a unit vector into two snorm8 values.
fn oct_encode(n: [f32; 3]) -> [i8; 2] {
    let l1 = n[0].abs() + n[1].abs() + n[2].abs();
    if l1 <= f32::EPSILON || !l1.is_finite() {
        return [0, 127];
    }
    let (mut x, mut y) = (n[0] / l1, n[1] / l1);
    if n[2] < 0.0 {
        let (ox, oy) = (x, y);
        x = (1.0 - oy.abs()) * ox.signum();
        y = (1.0 - ox.abs()) * oy.signum();
    }
    let q = |v: f32| (v.clamp(-1.0, 1.0) * 127.0).round() as i8;
    [q(x), q(y)]
}

/// The unit vector of an octahedral snorm8 pair.
fn oct_decode(e: [i8; 2]) -> [f32; 3] {
    let x = (e[0] as f32 / 127.0).clamp(-1.0, 1.0);
    let y = (e[1] as f32 / 127.0).clamp(-1.0, 1.0);
    let z = 1.0 - x.abs() - y.abs();
    let (x, y) = if z < 0.0 {
        ((1.0 - y.abs()) * x.signum(), (1.0 - x.abs()) * y.signum())
    } else {
        (x, y)
    };
    let l = (x * x + y * y + z * z).sqrt();
    [x / l, y / l, z / l]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part() -> BonePart {
        BonePart {
            name: "tetra".into(),
            bone: Bone::Humerus,
            context: true,
            positions: vec![
                [0.0, 0.0, 0.0],
                [0.1, 0.0, 0.0],
                [0.0, 0.2, 0.0],
                [0.0, 0.0, -0.3],
            ],
            normals: vec![
                [0.0, 0.0, 1.0],
                [1.0, 0.0, 0.0],
                [0.0, -1.0, 0.0],
                [0.0, 0.6, -0.8],
            ],
            indices: vec![0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3],
        }
    }

    #[test]
    fn round_trip_within_quantisation() {
        let a = BoneMeshAsset {
            parts: vec![part()],
        };
        let b = BoneMeshAsset::decode(&a.encode()).expect("decodes");
        let (p, q) = (&a.parts[0], &b.parts[0]);
        assert_eq!(
            (q.name.as_str(), q.bone, q.context),
            ("tetra", Bone::Humerus, true)
        );
        assert_eq!(p.indices, q.indices);
        for (x, y) in p.positions.iter().zip(&q.positions) {
            for k in 0..3 {
                assert!((x[k] - y[k]).abs() < 5e-6, "{x:?} {y:?}");
            }
        }
        for (x, y) in p.normals.iter().zip(&q.normals) {
            let dot: f32 = (0..3).map(|k| x[k] * y[k]).sum();
            assert!(dot > 0.999, "{x:?} {y:?}");
        }
    }

    #[test]
    fn hostile_bytes_are_refused_not_panicked_on() {
        let good = BoneMeshAsset {
            parts: vec![part()],
        }
        .encode();
        assert_eq!(BoneMeshAsset::decode(b"nope"), Err(BoneMeshError::NotSlbm));
        for cut in 0..good.len() {
            assert!(BoneMeshAsset::decode(&good[..cut]).is_err(), "cut at {cut}");
        }
        let mut bad_index = good.clone();
        let n = bad_index.len();
        bad_index[n - 6] = 9; // the last index → 9 ≥ 4 vertices
        assert!(matches!(
            BoneMeshAsset::decode(&bad_index),
            Err(BoneMeshError::Invalid { .. })
        ));
        let mut huge = good.clone();
        // Vertex count → u32::MAX: refused before allocating.
        let at = 4 + 2 + 2 + 1 + 5 + 1 + 1;
        huge[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(
            BoneMeshAsset::decode(&huge),
            Err(BoneMeshError::Truncated(..))
        ));
    }
}
