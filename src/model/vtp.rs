//! A reader for ASCII VTK PolyData (`.vtp`) meshes as OpenSim ships them: points and polygons.
//!
//! In: a `.vtp` file path. Out: vertex positions \[m\] in the file's frame and triangles (polygons
//! fanned). Binary or compressed data arrays are refused with a message.

use std::path::Path;

use crate::math::Vec3;

/// A triangle mesh read from a file.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    /// Vertex positions, in the file's frame.
    pub vertices: Vec<Vec3>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// A mesh file that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// File.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The content is not what the reader understands.
    #[error("{file}: {message}")]
    Format {
        /// File.
        file: String,
        /// What is wrong.
        message: String,
    },
}

fn data_array<'a>(text: &'a str, after: &str, name: Option<&str>) -> Option<(&'a str, &'a str)> {
    // Returns (opening tag, body) of the first DataArray after `after` (and with Name=name).
    let start = text.find(after)?;
    let mut rest = &text[start..];
    loop {
        let i = rest.find("<DataArray")?;
        rest = &rest[i..];
        let close = rest.find('>')?;
        let tag = &rest[..close];
        let end = rest.find("</DataArray>")?;
        let body = &rest[close + 1..end];
        let ok = match name {
            None => true,
            Some(n) => tag.contains(&format!("Name=\"{n}\"")),
        };
        if ok {
            return Some((tag, body));
        }
        rest = &rest[end..];
    }
}

fn numbers<T: std::str::FromStr>(file: &str, what: &str, body: &str) -> Result<Vec<T>, MeshError> {
    body.split_ascii_whitespace()
        .map(|t| {
            t.parse::<T>().map_err(|_| MeshError::Format {
                file: file.to_string(),
                message: format!("{what}: {t:?} is not a number"),
            })
        })
        .collect()
}

/// Read an ASCII `.vtp` file.
pub fn read_vtp(path: &Path) -> Result<Mesh, MeshError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| MeshError::Io {
        file: file.clone(),
        source,
    })?;
    parse_vtp(&text, &file)
}

/// Parse the text of an ASCII `.vtp` file; `file` names it in messages.
pub fn parse_vtp(text: &str, file: &str) -> Result<Mesh, MeshError> {
    let fmt_err = |m: &str| MeshError::Format {
        file: file.to_string(),
        message: m.to_string(),
    };
    let (tag, body) =
        data_array(text, "<Points>", None).ok_or_else(|| fmt_err("no <Points> data array"))?;
    if !tag.contains("format=\"ascii\"") {
        return Err(fmt_err(
            "only ASCII data arrays are supported; re-save the mesh as ASCII VTP",
        ));
    }
    let xyz: Vec<f64> = numbers(file, "Points", body)?;
    if xyz.len() % 3 != 0 {
        return Err(fmt_err(
            "the number of point coordinates is not a multiple of 3",
        ));
    }
    let vertices: Vec<Vec3> = xyz.chunks(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    if vertices.iter().any(|v| !v.iter().all(|x| x.is_finite())) {
        return Err(fmt_err("a point coordinate is not finite"));
    }
    let mut triangles = Vec::new();
    if let (Some((_, conn)), Some((_, offs))) = (
        data_array(text, "<Polys>", Some("connectivity")),
        data_array(text, "<Polys>", Some("offsets")),
    ) {
        let conn: Vec<u32> = numbers(file, "connectivity", conn)?;
        let offs: Vec<usize> = numbers(file, "offsets", offs)?;
        let mut start = 0usize;
        for &end in &offs {
            if end < start || end > conn.len() {
                return Err(fmt_err(
                    "polygon offsets are not increasing or exceed the connectivity",
                ));
            }
            let poly = &conn[start..end];
            for k in 1..poly.len().saturating_sub(1) {
                let t = [poly[0], poly[k], poly[k + 1]];
                if t.iter().any(|&i| i as usize >= vertices.len()) {
                    return Err(fmt_err("a polygon refers to a point that does not exist"));
                }
                triangles.push(t);
            }
            start = end;
        }
    }
    Ok(Mesh {
        vertices,
        triangles,
    })
}
