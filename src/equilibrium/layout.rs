//! The layout of the shoulder's equilibrium system (docs/model.md §5.1–§5.2): which column of A is
//! which unknown and which row is which equation, stated once.
//!
//! In: nothing. Out: [`Unknown`] and [`Row`] with their indices (`const fn index`) and the
//! reverse (`from_index`), their names, and the index constants the rest of the crate uses
//! ([`GH`], [`STAB`], …), all defined from the two enums. The tables are in the
//! [`crate::equilibrium`] module docs.

use crate::model::asset::{snake_case, ELEMENT_NAMES, N_ELEMENTS};

/// A lab axis (the components of a force or moment, in the lab frame).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Axis {
    /// Lab x.
    X,
    /// Lab y.
    Y,
    /// Lab z.
    Z,
}

impl Axis {
    /// x, y, z in order (the order of the components in A).
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// 0, 1, 2 for x, y, z (the component of a [`crate::math::Vec3`]).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// `x`, `y` or `z`.
    pub const fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }
}

/// The three joints whose contact forces are unknowns (spherical joints, docs/model.md §5.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Joint {
    /// Glenohumeral: G, the force of the scapula on the humerus.
    Gh,
    /// Acromioclavicular: A, the force of the clavicle on the scapula.
    Ac,
    /// Sternoclavicular: S, the force of the thorax on the clavicle.
    Sc,
}

impl Joint {
    /// GH, AC, SC in order.
    pub const ALL: [Joint; 3] = [Joint::Gh, Joint::Ac, Joint::Sc];

    /// `gh`, `ac` or `sc`.
    pub const fn name(self) -> &'static str {
        match self {
            Joint::Gh => "gh",
            Joint::Ac => "ac",
            Joint::Sc => "sc",
        }
    }
}

/// The three ligaments, in the asset's order (bounded to zero: inactive, dissertation §3.2.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ligament {
    /// Coracoclavicular, conoid part.
    Conoid,
    /// Coracoclavicular, trapezoid part.
    Trapezoid,
    /// Coracohumeral.
    Coracohumeral,
}

impl Ligament {
    /// In the asset's order (`ModelAsset::ligaments`).
    pub const ALL: [Ligament; 3] = [
        Ligament::Conoid,
        Ligament::Trapezoid,
        Ligament::Coracohumeral,
    ];

    /// `conoid`, `trapezoid` or `coracohumeral`.
    pub const fn name(self) -> &'static str {
        match self {
            Ligament::Conoid => "conoid",
            Ligament::Trapezoid => "trapezoid",
            Ligament::Coracohumeral => "coracohumeral",
        }
    }
}

/// The two scapulothoracic contacts, in the asset's order (`ModelAsset::scapulothoracic`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StContact {
    /// The superior contact point.
    Superior,
    /// The inferior contact point.
    Inferior,
}

impl StContact {
    /// Superior, inferior.
    pub const ALL: [StContact; 2] = [StContact::Superior, StContact::Inferior];

    /// `superior` or `inferior`.
    pub const fn name(self) -> &'static str {
        match self {
            StContact::Superior => "superior",
            StContact::Inferior => "inferior",
        }
    }
}

/// Number of GH stability directions S_j (docs/model.md §5.4: one every 45°).
pub const N_STABILITY: usize = 8;

/// One column of A: one unknown of the force distribution problem (docs/model.md §5.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unknown {
    /// Muscle element force f_{i+1} \[N\], tension along the path; `i` = Appendix F number − 1,
    /// `< N_ELEMENTS`.
    Muscle(usize),
    /// A ligament force \[N\] (bounded to zero).
    Ligament(Ligament),
    /// A component of a joint contact force, lab frame \[N\] (free).
    Contact(Joint, Axis),
    /// A scapulothoracic contact force on the scapula along the outward ribcage normal \[N\]
    /// (≥ 0).
    Scapulothoracic(StContact),
    /// GH stability coefficient c_{j+1} \[N\] (≥ 0); `j < N_STABILITY`.
    Stability(usize),
}

/// First ligament column.
const FIRST_LIGAMENT: usize = N_ELEMENTS;
/// First contact column.
const FIRST_CONTACT: usize = FIRST_LIGAMENT + Ligament::ALL.len();
/// First scapulothoracic column.
const FIRST_ST: usize = FIRST_CONTACT + 3 * Joint::ALL.len();
/// First stability column.
const FIRST_STABILITY: usize = FIRST_ST + StContact::ALL.len();

impl Unknown {
    /// The column of A (0-based). An out-of-range muscle or stability number gives a column
    /// outside its block; [`Unknown::from_index`] is the reverse for every valid unknown.
    pub const fn index(self) -> usize {
        match self {
            Unknown::Muscle(i) => i,
            Unknown::Ligament(l) => FIRST_LIGAMENT + l as usize,
            Unknown::Contact(j, a) => FIRST_CONTACT + 3 * (j as usize) + a as usize,
            Unknown::Scapulothoracic(c) => FIRST_ST + c as usize,
            Unknown::Stability(j) => FIRST_STABILITY + j,
        }
    }

    /// The unknown of column `index`, `None` beyond [`N_UNKNOWNS`].
    pub const fn from_index(index: usize) -> Option<Unknown> {
        Some(if index < FIRST_LIGAMENT {
            Unknown::Muscle(index)
        } else if index < FIRST_CONTACT {
            Unknown::Ligament(Ligament::ALL[index - FIRST_LIGAMENT])
        } else if index < FIRST_ST {
            let k = index - FIRST_CONTACT;
            Unknown::Contact(Joint::ALL[k / 3], Axis::ALL[k % 3])
        } else if index < FIRST_STABILITY {
            Unknown::Scapulothoracic(StContact::ALL[index - FIRST_ST])
        } else if index < N_UNKNOWNS {
            Unknown::Stability(index - FIRST_STABILITY)
        } else {
            return None;
        })
    }

    /// What the unknown is, with its unit (docs/model.md §5.1), for the generated tables.
    pub fn meaning(self) -> String {
        match self {
            Unknown::Muscle(i) => match ELEMENT_NAMES.get(i) {
                Some(name) => format!("force of {name} (element {}) along its path [N]", i + 1),
                None => format!("force of element {} [N]", i + 1),
            },
            Unknown::Ligament(l) => format!("{} ligament force [N]", l.name()),
            Unknown::Contact(j, a) => {
                let what = match j {
                    Joint::Gh => "GH contact G: scapula on humerus",
                    Joint::Ac => "AC contact A: clavicle on scapula",
                    Joint::Sc => "SC contact S: thorax on clavicle",
                };
                format!("{what}, lab {} [N]", a.name())
            }
            Unknown::Scapulothoracic(c) => format!(
                "{} scapulothoracic contact, along the outward ribcage normal [N]",
                c.name()
            ),
            Unknown::Stability(j) => format!(
                "GH stability coefficient c_{} (direction S_{} of the cone) [N]",
                j + 1,
                j + 1
            ),
        }
    }

    /// Its bounds as the force problem sets them (docs/model.md §5.3).
    pub const fn bounds(self) -> &'static str {
        match self {
            Unknown::Muscle(_) => "0 ≤ f ≤ σ·PCSA·k_S·s",
            Unknown::Ligament(_) => "= 0 (inactive)",
            Unknown::Contact(..) => "free",
            Unknown::Scapulothoracic(_) | Unknown::Stability(_) => "≥ 0",
        }
    }

    /// The column's name, as `run --dump-system` writes it: `f_01_<element>`, `lig_conoid`,
    /// `gh_x`, `st_superior`, `c_1`.
    pub fn name(self) -> String {
        match self {
            Unknown::Muscle(i) => match ELEMENT_NAMES.get(i) {
                Some(name) => format!("f_{:02}_{}", i + 1, snake_case(name)),
                None => format!("f_{:02}", i + 1),
            },
            Unknown::Ligament(l) => format!("lig_{}", l.name()),
            Unknown::Contact(j, a) => format!("{}_{}", j.name(), a.name()),
            Unknown::Scapulothoracic(c) => format!("st_{}", c.name()),
            Unknown::Stability(j) => format!("c_{}", j + 1),
        }
    }
}

/// Number of unknowns (docs/model.md §5.1).
pub const N_UNKNOWNS: usize = FIRST_STABILITY + N_STABILITY;
/// First ligament unknown.
pub const LIGAMENTS: usize = Unknown::Ligament(Ligament::Conoid).index();
/// First GH contact unknown (x; y and z follow).
pub const GH: usize = Unknown::Contact(Joint::Gh, Axis::X).index();
/// First AC contact unknown (x; y and z follow).
pub const AC: usize = Unknown::Contact(Joint::Ac, Axis::X).index();
/// First SC contact unknown (x; y and z follow).
pub const SC: usize = Unknown::Contact(Joint::Sc, Axis::X).index();
/// First scapulothoracic unknown.
pub const ST: usize = Unknown::Scapulothoracic(StContact::Superior).index();
/// First stability coefficient.
pub const STAB: usize = Unknown::Stability(0).index();

/// A vector equation of the system: three rows, x, y, z in the lab frame (docs/model.md §5.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Equation {
    /// Whole arm (humerus, forearm, hand) force balance.
    ArmForce,
    /// Whole arm torque balance about GH.
    ArmTorque,
    /// Scapula force balance.
    ScapulaForce,
    /// Scapula torque balance about the ACJ.
    ScapulaTorque,
    /// Clavicle force balance.
    ClavicleForce,
    /// Clavicle torque balance about the SCJ.
    ClavicleTorque,
    /// GH stability: the head's force on the glenoid inside the stability cone.
    Stability,
}

impl Equation {
    /// In row order.
    pub const ALL: [Equation; 7] = [
        Equation::ArmForce,
        Equation::ArmTorque,
        Equation::ScapulaForce,
        Equation::ScapulaTorque,
        Equation::ClavicleForce,
        Equation::ClavicleTorque,
        Equation::Stability,
    ];

    /// The equation in the notation of the module docs (docs/model.md §5.2), for the generated
    /// tables of `shoulderlab describe`.
    pub const fn statement(self) -> &'static str {
        match self {
            Equation::ArmForce => "Σ f_i F_i^arm + G = F_shoulder",
            Equation::ArmTorque => "Σ f_i M_i^arm(GH) = M_shoulder",
            Equation::ScapulaForce => "Σ f_i F_i^scap − G + A + Σ_k n_k N_k = 0",
            Equation::ScapulaTorque => {
                "Σ f_i M_i^scap(ACJ) − (GH − ACJ) × G + Σ_k (P_k − ACJ) × N_k n_k = 0"
            }
            Equation::ClavicleForce => "Σ f_i F_i^clav − A + S = 0",
            Equation::ClavicleTorque => "Σ f_i M_i^clav(SCJ) − (ACJ − SCJ) × A = 0",
            Equation::Stability => "J_gh − Σ c_j S_j = 0, J_gh = −G",
        }
    }

    /// The names of its x, y, z rows.
    const fn row_names(self) -> [&'static str; 3] {
        match self {
            Equation::ArmForce => ["arm force x", "arm force y", "arm force z"],
            Equation::ArmTorque => ["arm torque x", "arm torque y", "arm torque z"],
            Equation::ScapulaForce => ["scapula force x", "scapula force y", "scapula force z"],
            Equation::ScapulaTorque => ["scapula torque x", "scapula torque y", "scapula torque z"],
            Equation::ClavicleForce => ["clavicle force x", "clavicle force y", "clavicle force z"],
            Equation::ClavicleTorque => [
                "clavicle torque x",
                "clavicle torque y",
                "clavicle torque z",
            ],
            Equation::Stability => ["GH stability x", "GH stability y", "GH stability z"],
        }
    }
}

/// One row of A: one scalar equilibrium equation (docs/model.md §5.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Row {
    /// Elbow flexion: Σ f_i e_i = τ_elbow.
    ElbowFlexion,
    /// One component of a vector equation.
    Component(Equation, Axis),
}

impl Row {
    /// The row of A (0-based).
    pub const fn index(self) -> usize {
        match self {
            Row::ElbowFlexion => 0,
            Row::Component(e, a) => 1 + 3 * (e as usize) + a as usize,
        }
    }

    /// The row of index `index`, `None` beyond [`N_ROWS`].
    pub const fn from_index(index: usize) -> Option<Row> {
        if index == 0 {
            Some(Row::ElbowFlexion)
        } else if index < N_ROWS {
            let k = index - 1;
            Some(Row::Component(Equation::ALL[k / 3], Axis::ALL[k % 3]))
        } else {
            None
        }
    }

    /// The equation this row is a component of (docs/model.md §5.2).
    pub const fn statement(self) -> &'static str {
        match self {
            Row::ElbowFlexion => "Σ f_i e_i = τ_elbow",
            Row::Component(e, _) => e.statement(),
        }
    }

    /// The row's name, for messages (infeasible rows are reported by it).
    pub const fn name(self) -> &'static str {
        match self {
            Row::ElbowFlexion => "elbow flexion torque",
            Row::Component(e, a) => e.row_names()[a.index()],
        }
    }
}

/// Number of equality rows (docs/model.md §5.2).
pub const N_ROWS: usize = 1 + 3 * Equation::ALL.len();

/// Names of the rows in order ([`Row::name`]), for messages and `run --dump-system`.
pub const ROW_NAMES: [&str; N_ROWS] = {
    let mut names = [""; N_ROWS];
    let mut r = 0;
    while r < N_ROWS {
        if let Some(row) = Row::from_index(r) {
            names[r] = row.name();
        }
        r += 1;
    }
    names
};

/// Names of the unknowns in order ([`Unknown::name`]), for `run --dump-system` and messages.
pub fn unknown_names() -> Vec<String> {
    (0..N_UNKNOWNS)
        .filter_map(Unknown::from_index)
        .map(Unknown::name)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The layout of docs/model.md §5.1–§5.2: 60 unknowns in the documented blocks, 22 rows.
    #[test]
    fn indices_are_the_documented_ones() {
        assert_eq!((N_UNKNOWNS, N_ROWS), (60, 22));
        assert_eq!((LIGAMENTS, GH, AC, SC, ST, STAB), (38, 41, 44, 47, 50, 52));
        assert_eq!(Unknown::Contact(Joint::Sc, Axis::Z).index(), 49);
        assert_eq!(Unknown::Stability(7).index(), 59);
        assert_eq!(Row::Component(Equation::ScapulaForce, Axis::X).index(), 7);
        assert_eq!(Row::Component(Equation::Stability, Axis::Z).index(), 21);
    }

    #[test]
    fn index_and_from_index_are_inverse() {
        for i in 0..N_UNKNOWNS {
            let u = Unknown::from_index(i).expect("in range");
            assert_eq!(u.index(), i, "{u:?}");
        }
        assert_eq!(Unknown::from_index(N_UNKNOWNS), None);
        for r in 0..N_ROWS {
            let row = Row::from_index(r).expect("in range");
            assert_eq!(row.index(), r, "{row:?}");
        }
        assert_eq!(Row::from_index(N_ROWS), None);
    }

    #[test]
    fn names() {
        let names = unknown_names();
        assert_eq!(names.len(), N_UNKNOWNS);
        assert!(names[0].starts_with("f_01_"), "{}", names[0]);
        assert_eq!(
            &names[LIGAMENTS..],
            [
                "lig_conoid",
                "lig_trapezoid",
                "lig_coracohumeral",
                "gh_x",
                "gh_y",
                "gh_z",
                "ac_x",
                "ac_y",
                "ac_z",
                "sc_x",
                "sc_y",
                "sc_z",
                "st_superior",
                "st_inferior",
                "c_1",
                "c_2",
                "c_3",
                "c_4",
                "c_5",
                "c_6",
                "c_7",
                "c_8"
            ]
        );
        assert_eq!(ROW_NAMES[0], "elbow flexion torque");
        assert_eq!(ROW_NAMES[12], "scapula torque z");
        assert_eq!(ROW_NAMES[19], "GH stability x");
        assert!(ROW_NAMES.iter().all(|n| !n.is_empty()));
    }
}
