//! The project's segment frames (docs/model.md §4.1) built on the DAS4 reference body, and the
//! landmarks read off it: thorax, clavicle, scapula (markers corrected onto the bone, SOURCE.md
//! defects 1–2), humerus, forearm (carrying angle removed) and hand.
//!
//! In: the DAS4 markers and joints, the scapula and ulna meshes. Out: a [`Skeleton`]: the
//! [`Frames`] that move DAS4 body coordinates into segment frames, and the landmarks [m].

use std::collections::BTreeMap;

use super::error::{err, DeriveError};
use super::reference::{Joint, Meshes, ReferencePaths};
use crate::math::{rot_axis, rot_y, Rot, Vec3};
use crate::model::asset::Bone;

/// das3 corrections of the DAS4 joint centres (reference/das4-aberdeen/SOURCE.md, defect 1).
const DAS3_SC_IN_CLAVICLE: [f64; 3] = [0.0236, 0.022, 0.0033];
const DAS3_AC_IN_CLAVICLE: [f64; 3] = [0.1811, 0.022, 0.0033];
const DAS3_AC_IN_SCAPULA: [f64; 3] = [0.0015, 0.0228, -0.0359];

/// DAS4 thorax coordinates (X right, Y up, Z posterior) → lab-axis coordinates (x right,
/// y anterior, z up).
pub(super) fn lab_axes(p: &Vec3) -> Vec3 {
    Vec3::new(p.x, -p.z, p.y)
}

/// Everything needed to move DAS4 body coordinates into the project's segment frames.
pub(super) struct Frames {
    pub sc_in_thorax_lab: Vec3,
    pub sc_in_clavicle: Vec3,
    pub ac_in_scapula: Vec3,
    pub scapula_from_das: Rot,
    pub humerus_from_das: Rot,
    /// Ulna and radius origins in DAS humerus coordinates (elbow extended, DAS zero angles).
    pub ulna_in_humerus: Vec3,
    pub radius_in_ulna: Vec3,
    pub ejc_in_humerus_das: Vec3,
    /// Rotation removing the carrying angle, humerus frame.
    pub carry: Rot,
    /// forearm_from_humerus rotation (at zero flexion the two x axes coincide by definition).
    pub forearm_from_humerus: Rot,
}

impl Frames {
    /// A point of a DAS4 body → (bone, point in the bone's frame); `None` for a body the
    /// model does not have.
    pub fn to_bone(&self, das_body: &str, p: &Vec3) -> Option<(Bone, Vec3)> {
        Some(match das_body {
            "thorax" => (Bone::Thorax, lab_axes(p) - self.sc_in_thorax_lab),
            "clavicle_r" => (Bone::Clavicle, lab_axes(&(p - self.sc_in_clavicle))),
            "scapula_r" => (
                Bone::Scapula,
                self.scapula_from_das * (p - self.ac_in_scapula),
            ),
            "humerus_r" => (Bone::Humerus, self.humerus_from_das * p),
            "ulna_r" => (
                Bone::Forearm,
                self.forearm_point(&(self.ulna_in_humerus + p)),
            ),
            "radius_r" => (
                Bone::Forearm,
                self.forearm_point(&(self.ulna_in_humerus + self.radius_in_ulna + p)),
            ),
            _ => return None,
        })
    }

    /// A point in DAS humerus coordinates (elbow extended) → forearm frame.
    pub fn forearm_point(&self, p_in_humerus_das: &Vec3) -> Vec3 {
        let rel = self.humerus_from_das * (p_in_humerus_das - self.ejc_in_humerus_das);
        self.forearm_from_humerus * (self.carry * rel)
    }

    /// A point in DAS clavicle coordinates → clavicle frame.
    pub fn clavicle_point(&self, p: &Vec3) -> Vec3 {
        lab_axes(&(p - self.sc_in_clavicle))
    }

    /// A point in DAS scapula coordinates → scapula frame.
    pub fn scapula_point(&self, p: &Vec3) -> Vec3 {
        self.scapula_from_das * (p - self.ac_in_scapula)
    }
}

/// The reference body: its frames and landmarks.
pub(super) struct Skeleton {
    pub frames: Frames,
    /// The SC joint centre in DAS thorax coordinates [m].
    pub sc_thorax_das: Vec3,
    /// Thorax landmarks in the thorax (lab-axis) frame, origin SCJ [m].
    pub ij: Vec3,
    pub c7: Vec3,
    pub t8: Vec3,
    pub px: Vec3,
    /// The AC joint centre in DAS clavicle coordinates [m].
    pub ac_in_clavicle: Vec3,
    /// Scapula landmarks in DAS scapula coordinates [m].
    pub scapula: ScapulaPoints,
    /// Unit glenoid normal in the scapula frame.
    pub glenoid_normal: Vec3,
    /// Epicondyles and elbow joint centre in DAS humerus coordinates [m].
    pub el: Vec3,
    pub em: Vec3,
    pub ejc_das: Vec3,
    /// Styloids, wrist centre, metacarpophalangeal joints and olecranon in the forearm frame [m].
    pub us_f: Vec3,
    pub rs_f: Vec3,
    pub wjc_f: Vec3,
    pub mcp2: Vec3,
    pub mcp3: Vec3,
    pub mcp5: Vec3,
    pub olecranon: Vec3,
    /// The DAS4 carrying angle that was removed [rad].
    pub carry_angle: f64,
}

/// Scapula landmarks in DAS scapula coordinates [m].
pub(super) struct ScapulaPoints {
    pub aa: Vec3,
    pub ts: Vec3,
    pub ai: Vec3,
    pub sa: Vec3,
    pub coracoid: Vec3,
    pub gh: Vec3,
    pub glenoid: Vec3,
}

/// Markers and joints by name, with the files they came from (for messages).
pub(super) struct Lookup<'a> {
    pub paths: &'a ReferencePaths,
    pub markers: &'a BTreeMap<String, Vec3>,
    pub joints: &'a BTreeMap<String, Joint>,
}

impl Lookup<'_> {
    /// A marker's position in its body's DAS coordinates.
    fn m(&self, name: &str) -> Result<Vec3, DeriveError> {
        self.markers
            .get(name)
            .copied()
            .ok_or_else(|| err(&self.paths.markers, format!("marker {name} missing")))
    }

    /// A joint by name.
    fn joint(&self, name: &str) -> Result<&Joint, DeriveError> {
        self.joints
            .get(name)
            .ok_or_else(|| err(&self.paths.joints, format!("joint {name} missing")))
    }

    /// A joint's parent translation.
    fn jt(&self, name: &str) -> Result<Vec3, DeriveError> {
        Ok(self.joint(name)?.parent_translation)
    }
}

impl Skeleton {
    /// Build the frames and read the landmarks off the reference body.
    pub fn build(look: &Lookup<'_>, meshes: &Meshes) -> Result<Self, DeriveError> {
        // SC joint centre (SOURCE.md defect 1): das3 puts it at the clavicle's SC marker. With
        // zero SC angles the DAS4 clavicle frame is parallel to the thorax frame (CustomJoint
        // with zero orientation offsets), so that marker lies at sc1 + SC in thorax coordinates.
        let sc_in_clavicle = Vec3::from(DAS3_SC_IN_CLAVICLE);
        let sc_thorax_das = look.jt("sc1")? + sc_in_clavicle;
        let sc_in_thorax_lab = lab_axes(&sc_thorax_das);
        let ij = lab_axes(&look.m("IJ")?) - sc_in_thorax_lab;
        let c7 = lab_axes(&look.m("C7")?) - sc_in_thorax_lab;
        let t8 = lab_axes(&look.m("T8")?) - sc_in_thorax_lab;
        let px = lab_axes(&look.m("PX")?) - sc_in_thorax_lab;

        let ac_in_scapula = Vec3::from(DAS3_AC_IN_SCAPULA);
        let scapula = scapula_points(look, meshes)?;
        // Scapula frame (docs/model.md §4.1): origin ACJ, +x to AI, superior angle in the first
        // quadrant.
        let scapula_in_das =
            crate::math::frame_from_points(&ac_in_scapula, &scapula.ai, &scapula.sa)
                .ok_or_else(|| err(&look.paths.markers, "scapula landmarks are collinear"))?;
        let scapula_from_das = scapula_in_das.transpose();
        let glenoid_normal = (scapula_from_das * (scapula.glenoid - scapula.gh)).normalize();

        // Humerus: origin GH (DAS humerus origin), +x to EJC, +z lateral (epicondyle axis).
        let el = look.m("EL")?;
        let em = look.m("EM")?;
        let ejc_das = 0.5 * (el + em);
        let hx = ejc_das.normalize();
        let lat = el - em;
        let hz = (lat - hx * lat.dot(&hx)).normalize();
        let hy = hz.cross(&hx);
        let humerus_from_das = Rot::from_columns(&[hx, hy, hz]).transpose();

        let forearm = forearm_frame(look, &humerus_from_das, &ejc_das)?;
        let frames = Frames {
            sc_in_thorax_lab,
            sc_in_clavicle,
            ac_in_scapula,
            scapula_from_das,
            humerus_from_das,
            ulna_in_humerus: forearm.ulna_in_humerus,
            radius_in_ulna: forearm.radius_in_ulna,
            ejc_in_humerus_das: ejc_das,
            carry: forearm.carry,
            forearm_from_humerus: forearm.forearm_from_humerus,
        };
        let hand = hand_points(look, &frames, &forearm)?;
        // Olecranon: the most posterior vertex of the proximal ulna mesh (DAS ulna y > −1 cm).
        let olecranon_das = meshes
            .ulna
            .vertices
            .iter()
            .filter(|v| v.y > -0.01)
            .max_by(|a, b| a.z.total_cmp(&b.z))
            .copied()
            .ok_or_else(|| err(&look.paths.ulna_mesh, "no proximal ulna vertices"))?;
        let olecranon = frames.forearm_point(&(frames.ulna_in_humerus + olecranon_das));
        Ok(Self {
            frames,
            sc_thorax_das,
            ij,
            c7,
            t8,
            px,
            ac_in_clavicle: Vec3::from(DAS3_AC_IN_CLAVICLE),
            scapula,
            glenoid_normal,
            el,
            em,
            ejc_das,
            us_f: hand.us_f,
            rs_f: hand.rs_f,
            wjc_f: hand.wjc_f,
            mcp2: hand.mcp2,
            mcp3: hand.mcp3,
            mcp5: hand.mcp5,
            olecranon,
            carry_angle: forearm.carry_angle,
        })
    }
}

/// The point of the mesh's surface nearest `p`.
fn nearest_on_surface(mesh: &crate::model::vtp::Mesh, p: &Vec3) -> Option<Vec3> {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.vertices[i as usize]);
            crate::math::closest_point_on_triangle(p, &a, &b, &c)
        })
        .min_by(|q, r| (q - p).norm().total_cmp(&(r - p).norm()))
}

/// The scapula's landmarks: AA, TS, AI corrected onto the posterior bone surface (SOURCE.md
/// defect 2), the superior angle, the coracoid tip, GH and the glenoid centre.
fn scapula_points(look: &Lookup<'_>, meshes: &Meshes) -> Result<ScapulaPoints, DeriveError> {
    let scap_mesh = &meshes.scapula;
    let mesh_path = &look.paths.scapula_mesh;
    let on_posterior_surface = |p: &Vec3| -> Result<Vec3, DeriveError> {
        // The markers' DAS z is meaningless (all three at +0.0313): the most posterior (largest
        // DAS z) mesh vertex within 8 mm of the marker in the DAS xy plane gives the depth of
        // the posterior surface there.
        let z = scap_mesh
            .vertices
            .iter()
            .filter(|v| ((v.x - p.x).powi(2) + (v.y - p.y).powi(2)).sqrt() < 0.008)
            .map(|v| v.z)
            .fold(f64::NEG_INFINITY, f64::max);
        if z.is_finite() {
            Ok(Vec3::new(p.x, p.y, z))
        } else {
            Err(err(
                mesh_path,
                format!("no mesh vertex near marker at {p:?}"),
            ))
        }
    };
    // AA: the marker's x, y lie 5 mm below the acromial angle's edge, so the lifted point
    // floats above the corner; it is moved to the nearest point of the bone's surface. AA only
    // places drawings (the procedural acromion, the pose figure). TS and AI lie within 1.3 mm
    // of the surface as lifted and are kept there: AI defines the scapula frame (+x) and is the
    // inferior scapulothoracic contact, and moving it by that millimetre turns the frame by
    // 0.35°, which changes every result (assets/model/README.md step 3).
    let lifted_aa = on_posterior_surface(&look.m("AA")?)?;
    let aa = nearest_on_surface(scap_mesh, &lifted_aa)
        .ok_or_else(|| err(mesh_path, "the scapula mesh has no triangles"))?;
    let ts = on_posterior_surface(&look.m("TS")?)?;
    let ai = on_posterior_surface(&look.m("AI")?)?;
    // Superior angle: not in DAS4; read off the mesh as the highest vertex of the medial half.
    let medial_limit = 0.5 * (ts.x + aa.x);
    let sa = scap_mesh
        .vertices
        .iter()
        .filter(|v| v.x < medial_limit)
        .max_by(|a, b| a.y.total_cmp(&b.y))
        .copied()
        .ok_or_else(|| err(mesh_path, "empty mesh"))?;
    // Coracoid tip: the most anterior (smallest DAS z) vertex of the scapula mesh.
    let coracoid = scap_mesh
        .vertices
        .iter()
        .min_by(|a, b| a.z.total_cmp(&b.z))
        .copied()
        .ok_or_else(|| err(mesh_path, "empty mesh"))?;
    let gh = look.jt("gh1")?;
    // Glenoid: centroid of the mesh vertices within 30 mm of the GH centre (the fossa that
    // faces the head); n_g points from the GH centre to it.
    let cup: Vec<Vec3> = scap_mesh
        .vertices
        .iter()
        .filter(|v| (*v - gh).norm() < 0.030)
        .copied()
        .collect();
    if cup.len() < 10 {
        return Err(err(mesh_path, "too few vertices near the glenoid"));
    }
    let glenoid = cup.iter().sum::<Vec3>() / cup.len() as f64;
    Ok(ScapulaPoints {
        aa,
        ts,
        ai,
        sa,
        coracoid,
        gh,
        glenoid,
    })
}

/// The forearm frame with the elbow extended at DAS zero angles, the carrying angle removed.
struct Forearm {
    ulna_in_humerus: Vec3,
    radius_in_ulna: Vec3,
    /// Styloids in DAS humerus coordinates [m].
    us_h: Vec3,
    rs_h: Vec3,
    carry: Rot,
    carry_angle: f64,
    forearm_from_humerus: Rot,
}

/// Forearm: +x from EJC to WJC (the midpoint of the styloids), +z = humerus +z.
fn forearm_frame(
    look: &Lookup<'_>,
    humerus_from_das: &Rot,
    ejc_das: &Vec3,
) -> Result<Forearm, DeriveError> {
    let ulna_in_humerus = look.jt("hu")?;
    let radius_in_ulna = look.jt("ur")?;
    let us_h = ulna_in_humerus + look.m("US")?;
    let rs_h = ulna_in_humerus + radius_in_ulna + look.m("RS")?;
    let wjc_h = 0.5 * (us_h + rs_h);
    let w = humerus_from_das * (wjc_h - ejc_das);
    let w_flat = Vec3::new(w.x, w.y, 0.0);
    let carry_axis = w.cross(&w_flat);
    let carry_angle = w
        .normalize()
        .dot(&w_flat.normalize())
        .clamp(-1.0, 1.0)
        .acos();
    let carry = if carry_axis.norm() > 1e-12 {
        rot_axis(&carry_axis, carry_angle)
    } else {
        Rot::identity()
    };
    let fx = (carry * w).normalize();
    let fz = Vec3::z();
    let fy = fz.cross(&fx);
    let forearm_from_humerus = Rot::from_columns(&[fx, fy, fz]).transpose();
    Ok(Forearm {
        ulna_in_humerus,
        radius_in_ulna,
        us_h,
        rs_h,
        carry,
        carry_angle,
        forearm_from_humerus,
    })
}

/// Wrist and hand landmarks in the forearm frame.
struct HandPoints {
    us_f: Vec3,
    rs_f: Vec3,
    wjc_f: Vec3,
    mcp2: Vec3,
    mcp3: Vec3,
    mcp5: Vec3,
}

/// Hand: radiocarpal chain at zero angles (body-fixed XYZ orientation (0, −1.57, 0)).
fn hand_points(
    look: &Lookup<'_>,
    frames: &Frames,
    forearm: &Forearm,
) -> Result<HandPoints, DeriveError> {
    let rc_t = look.jt("radiocarpal")?;
    let rc_o = look.joint("radiocarpal")?.parent_orientation_xyz;
    let rc_r = crate::math::rot_x(rc_o.x) * rot_y(rc_o.y) * crate::math::rot_z(rc_o.z);
    let palm_t = look.jt("proximal_distal")?;
    let hand_point = |p_in_palm: &Vec3| -> Vec3 {
        let in_radius = rc_t + rc_r * (palm_t + p_in_palm);
        frames.forearm_point(&(forearm.ulna_in_humerus + forearm.radius_in_ulna + in_radius))
    };
    let mcp2 = hand_point(&look.jt("2MCP")?);
    let mcp3 = hand_point(&look.jt("3MCP")?);
    let mcp5 = hand_point(&look.jt("5MCP")?);
    let us_f = frames.forearm_point(&forearm.us_h);
    let rs_f = frames.forearm_point(&forearm.rs_h);
    let wjc_f = 0.5 * (us_f + rs_f);
    Ok(HandPoints {
        us_f,
        rs_f,
        wjc_f,
        mcp2,
        mcp3,
        mcp5,
    })
}
