//! Reading the open reference data: the DAS4 derived tables (markers, joints, muscle elements,
//! wrap objects), the Dickerson-38 mapping and the DAS4 bone meshes, through the one table
//! reader ([`crate::textfile`]).
//!
//! In: the reference directory (`../shared/reference`). Out: the numbers the derivation uses,
//! in DAS4 body coordinates [m] and [N]; every failure names the file, line and column.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use super::error::{err, DeriveError};
use crate::math::Vec3;
use crate::model::vtp::{read_vtp, Mesh};
use crate::textfile::{read_text, Comments, Row, Table, TableFormat};

/// The reference tables: plain CSV with a header line, no comments; the mapping file quotes
/// its notes column.
const REFERENCE_TABLE: TableFormat = TableFormat {
    what: "reference table (is ../shared/reference present?)",
    delimiter: ',',
    comments: Comments::None,
    quotes: true,
    header_rule: "the first line must name the columns",
};

/// Where the reference files lie.
pub(super) struct ReferencePaths {
    pub markers: PathBuf,
    pub joints: PathBuf,
    pub muscles: PathBuf,
    pub wraps: PathBuf,
    pub mapping: PathBuf,
    pub scapula_mesh: PathBuf,
    pub ulna_mesh: PathBuf,
    pub clavicle_mesh: PathBuf,
    /// The DAS4 model file (the thorax, ulna, radius and hand meshes' offset frames).
    pub osim: PathBuf,
    /// The DAS4 mesh folder.
    pub geometry: PathBuf,
    /// The DAS4 bodies table (which body carries which mesh).
    pub bodies: PathBuf,
}

impl ReferencePaths {
    /// The files under the reference directory.
    pub fn new(reference: &Path) -> Self {
        let das = reference.join("das4-aberdeen");
        let derived = das.join("derived");
        let geom = das.join("Geometry");
        Self {
            markers: derived.join("markers.csv"),
            joints: derived.join("joints.csv"),
            muscles: derived.join("muscles.csv"),
            wraps: derived.join("wrap_objects.csv"),
            mapping: reference
                .join("dickerson38-mapping")
                .join("dickerson38_mapping.csv"),
            scapula_mesh: geom.join("rscapula.vtp"),
            ulna_mesh: geom.join("rulna.vtp"),
            clavicle_mesh: geom.join("rclavicle.vtp"),
            osim: das.join("das4_v4.osim"),
            geometry: geom,
            bodies: derived.join("bodies.csv"),
        }
    }
}

/// Read a reference table's text and hand its header and rows to `read`.
fn with_table<T>(
    path: &Path,
    read: impl FnOnce(&Table<'_>) -> Result<T, DeriveError>,
) -> Result<T, DeriveError> {
    let text = read_text(path, REFERENCE_TABLE.what)?;
    let table = Table::parse(&text, &path.display().to_string(), REFERENCE_TABLE)?;
    read(&table)
}

/// A reference cell that is not what the derivation needs.
#[derive(Debug, thiserror::Error)]
pub(super) enum CellError {
    /// A word that must be a number is not one.
    #[error("`{0}` is not a number")]
    NotANumber(String),
    /// A point is not three numbers.
    #[error("expected 3 numbers, got `{0}`")]
    NotThree(String),
    /// A path point without its body.
    #[error("a path point is empty")]
    EmptyPoint,
}

/// Three whitespace-separated numbers (`"0.0014 -0.0152 0.0028"`).
fn parse3(s: &str) -> Result<Vec3, CellError> {
    let v: Vec<f64> = s
        .split_ascii_whitespace()
        .map(|t| {
            t.parse::<f64>()
                .map_err(|_| CellError::NotANumber(t.into()))
        })
        .collect::<Result<_, _>>()?;
    if v.len() != 3 {
        return Err(CellError::NotThree(s.into()));
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// A DAS4 muscle path: `body x y z ; body x y z ; …`.
fn parse_path(s: &str) -> Result<Vec<(String, Vec3)>, CellError> {
    let mut path = Vec::new();
    for seg in s.split(';') {
        let mut it = seg.split_ascii_whitespace();
        let body = it.next().ok_or(CellError::EmptyPoint)?;
        let rest: Vec<&str> = it.collect();
        path.push((body.to_string(), parse3(&rest.join(" "))?));
    }
    Ok(path)
}

/// DAS4 markers (`markers.csv`): name → position in its body's coordinates [m].
pub(super) fn read_markers(path: &Path) -> Result<BTreeMap<String, Vec3>, DeriveError> {
    with_table(path, |table| {
        let mut markers = BTreeMap::new();
        for row in table.rows() {
            let row = row?;
            let p = Vec3::new(row.f64("x")?, row.f64("y")?, row.f64("z")?);
            markers.insert(row.text("marker")?.to_string(), p);
        }
        Ok(markers)
    })
}

/// One DAS4 joint: where its child frame sits in its parent body [m] and its body-fixed XYZ
/// orientation there [rad].
pub(super) struct Joint {
    pub parent_translation: Vec3,
    pub parent_orientation_xyz: Vec3,
    /// The bodies it joins (the bone meshes follow the chain).
    pub parent_body: String,
    pub child_body: String,
}

/// DAS4 joints (`joints.csv`) by name.
pub(super) fn read_joints(path: &Path) -> Result<BTreeMap<String, Joint>, DeriveError> {
    with_table(path, |table| {
        let mut joints = BTreeMap::new();
        for row in table.rows() {
            let row = row?;
            let joint = Joint {
                parent_translation: row.parse_with("parent_translation", parse3)?,
                parent_orientation_xyz: row.parse_with("parent_orientation_xyz", parse3)?,
                parent_body: row.text("parent_body")?.to_string(),
                child_body: row.text("child_body")?.to_string(),
            };
            joints.insert(row.text("joint")?.to_string(), joint);
        }
        Ok(joints)
    })
}

/// One DAS4 muscle element: maximum isometric force [N] and path points (body, point in that
/// body's coordinates [m]) from origin to insertion.
#[derive(Clone, Debug)]
pub(super) struct DasElement {
    pub fmax: f64,
    pub path: Vec<(String, Vec3)>,
}

/// The DAS4 muscle elements named in `wanted` (`muscles.csv`). Only those are parsed: forearm
/// and hand muscles the model does not use may have moving path points.
pub(super) fn read_muscles(
    path: &Path,
    wanted: &BTreeSet<&str>,
) -> Result<BTreeMap<String, DasElement>, DeriveError> {
    with_table(path, |table| {
        let mut elements = BTreeMap::new();
        for row in table.rows() {
            let row = row?;
            let name = row.text("element")?;
            if !wanted.contains(name) {
                continue;
            }
            let element = DasElement {
                fmax: row.f64("max_isometric_force_N")?,
                path: row.parse_with("path(body x y z ; ...)", parse_path)?,
            };
            elements.insert(name.to_string(), element);
        }
        Ok(elements)
    })
}

/// What the derivation takes from the DAS4 wrap objects (`wrap_objects.csv`).
pub(super) struct WrapData {
    /// Radius of the sphere `deltoid` [m].
    pub deltoid_radius: f64,
    /// Radius of the sphere `inf_sup_sub` [m].
    pub cuff_radius: f64,
    /// Radius of the cylinder `elbow` [m].
    pub elbow_radius: f64,
    /// The ulna's cylinder `elbow_circ` (DAS ulna coordinates).
    pub elbow_circ: CylinderData,
    /// The humerus' cylinder `infra_cyl`, DAS4's infraspinatus wrap (DAS humerus coordinates).
    pub infra_cyl: CylinderData,
    /// The humerus' cylinder `ter_min_cyl`, DAS4's teres minor wrap (DAS humerus coordinates).
    pub ter_min_cyl: CylinderData,
    /// Centre of the thorax ellipsoid `serr_ant` (DAS thorax coordinates) [m].
    pub ellipsoid_centre: Vec3,
    /// Semi-axes of `serr_ant` [m].
    pub ellipsoid_radii: Vec3,
}

/// A DAS4 wrap cylinder in its body's coordinates: OpenSim's `WrapCylinder` lies along its own
/// z axis, turned by the body-fixed X-Y-Z rotation `xyz_body_rotation`.
pub(super) struct CylinderData {
    /// Centre [m].
    pub translation: Vec3,
    /// Unit axis.
    pub axis: Vec3,
    /// Radius [m].
    pub radius: f64,
    /// The cylinder's active quadrant (OpenSim `quadrant`, e.g. `-x`: the path may touch the
    /// cylinder only on the side of its own −x axis) as a unit direction in the body's
    /// coordinates; `None` for `all`.
    pub quadrant: Option<Vec3>,
    /// Length along the axis [m] (OpenSim `length`), centred on `translation`.
    pub length: Option<f64>,
}

/// The unit direction an OpenSim quadrant names (`+x`, `-y`, …) in the wrap object's own
/// coordinates; `None` for `all` or anything else.
fn quadrant_axis(q: &str) -> Option<Vec3> {
    let (sign, axis) = match q.trim().as_bytes() {
        [b'+', a] => (1.0, *a),
        [b'-', a] => (-1.0, *a),
        [a] => (1.0, *a),
        _ => return None,
    };
    let v = match axis {
        b'x' => Vec3::x(),
        b'y' => Vec3::y(),
        b'z' => Vec3::z(),
        _ => return None,
    };
    Some(v * sign)
}

/// The wrap objects the derivation uses.
pub(super) fn read_wraps(path: &Path) -> Result<WrapData, DeriveError> {
    with_table(path, |table| {
        let rows: Vec<Row<'_>> = table.rows().collect::<Result<_, _>>()?;
        let wrap_row = |name: &str| -> Result<&Row<'_>, DeriveError> {
            for r in &rows {
                if r.text("wrap")? == name {
                    return Ok(r);
                }
            }
            Err(err(path, format!("wrap object {name} missing")))
        };
        let ell = wrap_row("serr_ant")?;
        let cylinder = |name: &str| -> Result<CylinderData, DeriveError> {
            let r = wrap_row(name)?;
            let o = r.parse_with("xyz_body_rotation", parse3)?;
            let rot = crate::math::rot_x(o.x) * crate::math::rot_y(o.y) * crate::math::rot_z(o.z);
            Ok(CylinderData {
                translation: r.parse_with("translation", parse3)?,
                axis: rot * Vec3::z(),
                radius: r.f64("radius")?,
                quadrant: quadrant_axis(r.text("quadrant")?).map(|q| rot * q),
                length: r
                    .text("cylinder_length")?
                    .trim()
                    .parse::<f64>()
                    .ok()
                    .filter(|l| l.is_finite() && *l > 0.0),
            })
        };
        Ok(WrapData {
            deltoid_radius: wrap_row("deltoid")?.f64("radius")?,
            cuff_radius: wrap_row("inf_sup_sub")?.f64("radius")?,
            elbow_radius: wrap_row("elbow")?.f64("radius")?,
            elbow_circ: cylinder("elbow_circ")?,
            infra_cyl: cylinder("infra_cyl")?,
            ter_min_cyl: cylinder("ter_min_cyl")?,
            ellipsoid_centre: ell.parse_with("translation", parse3)?,
            ellipsoid_radii: ell.parse_with("ellipsoid_dimensions", parse3)?,
        })
    })
}

/// One row of the Dickerson-38 mapping: the element's Appendix F number and the DAS4 elements
/// merged into it (none: estimated by anatomy).
pub(super) struct MappingRow {
    pub number: usize,
    pub das4_elements: Vec<String>,
}

/// The Dickerson-38 mapping, one row per element in Appendix F order.
pub(super) fn read_mapping(path: &Path) -> Result<Vec<MappingRow>, DeriveError> {
    with_table(path, |table| {
        if table.n_rows() != crate::model::asset::N_ELEMENTS {
            return Err(err(
                path,
                format!(
                    "expected {} rows, found {}",
                    crate::model::asset::N_ELEMENTS,
                    table.n_rows()
                ),
            ));
        }
        let mut out = Vec::new();
        for (i, row) in table.rows().enumerate() {
            let row = row?;
            let number = i + 1;
            let id: usize = row.parse_with("dickerson_id", str::parse::<usize>)?;
            if id != number {
                return Err(err(path, format!("row {number}: id {id} out of order")));
            }
            let das4_elements = row
                .text("das4_elements")?
                .split_ascii_whitespace()
                .map(str::to_string)
                .collect();
            out.push(MappingRow {
                number,
                das4_elements,
            });
        }
        Ok(out)
    })
}

/// The DAS4 bone meshes landmarks are read off.
pub(super) struct Meshes {
    pub scapula: Mesh,
    pub ulna: Mesh,
    pub clavicle: Mesh,
}

/// Read the scapula, ulna and clavicle meshes.
pub(super) fn read_meshes(paths: &ReferencePaths) -> Result<Meshes, DeriveError> {
    Ok(Meshes {
        scapula: read_vtp(&paths.scapula_mesh)?,
        ulna: read_vtp(&paths.ulna_mesh)?,
        clavicle: read_vtp(&paths.clavicle_mesh)?,
    })
}
