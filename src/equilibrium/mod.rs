//! The shoulder's equilibrium system of one frame (docs/model.md §5.1–§5.4, dissertation Table 3.2,
//! eqs 3.16–3.17): the 22 × 60 matrix A, the right-hand side b, the bounds and the objective
//! of the muscle force prediction.
//!
//! In: the [`Model`](crate::model::geometry::Model), its
//! [`GeometryFrame`](crate::model::geometry::GeometryFrame), the frame's external loads
//! (inverse dynamics) and [`SystemParameters`]. Out: a [`ForceProblem`](crate::solve::ForceProblem)
//! for the generic solver layer [`crate::solve`], which knows nothing of muscles; the names and
//! indices of its rows and unknowns ([`Row`], [`Unknown`]) for whoever reads the solution.
//!
//! - `layout.rs`: the typed layout below ([`Unknown`], [`Row`]) and the index constants
//!   ([`GH`], [`STAB`], [`N_UNKNOWNS`], …) defined from it;
//! - `params.rs`: [`SystemParameters`] (ϑ, k_S, bound scales, disabled elements, objective) and
//!   the force bound F_max,i = σ·PCSA_i·k_S·s_i ([`SystemParameters::max_force_n`]);
//! - `glenoid.rs`: the glenoid frame and the stability cone ([`glenoid_frame`]);
//! - `system.rs`: the assembly ([`geometry_system`], [`assemble_from`], [`assemble`]).
//!
//! # Unknowns (60; the ordering, stated once in [`Unknown::index`])
//! | index | unknown | bounds |
//! |---|---|---|
//! | 0–37 | [`Unknown::Muscle`]: muscle element forces f_1…f_38 \[N\] (tension along the path) | 0 ≤ f_i ≤ σ·PCSA_i·k_S·s_i |
//! | 38–40 | [`Unknown::Ligament`]: conoid, trapezoid, coracohumeral \[N\] | = 0 (inactive, §3.2.3) |
//! | 41–43 | [`Unknown::Contact`]`(Gh, ·)`: GH contact G, force of the scapula on the humerus, lab x, y, z \[N\] | free |
//! | 44–46 | [`Unknown::Contact`]`(Ac, ·)`: AC contact A, force of the clavicle on the scapula, lab \[N\] | free |
//! | 47–49 | [`Unknown::Contact`]`(Sc, ·)`: SC contact S, force of the thorax on the clavicle, lab \[N\] | free |
//! | 50–51 | [`Unknown::Scapulothoracic`] (superior, inferior): force on the scapula along the outward ribcage normal \[N\] | ≥ 0 |
//! | 52–59 | [`Unknown::Stability`]: GH stability coefficients c_1…c_8 \[N\] | ≥ 0 |
//!
//! # Rows (22; stated once in [`Row::index`])
//! | row | [`Row`] | equation |
//! |---|---|---|
//! | 0 | `ElbowFlexion` | elbow: Σ f_i e_i = τ_elbow (e_i the elbow flexion moment arm; τ_elbow the external flexion torque) |
//! | 1–3 | `Component(ArmForce, ·)` | whole arm force: Σ f_i F_i^arm + G = F_shoulder |
//! | 4–6 | `Component(ArmTorque, ·)` | whole arm torque about GH: Σ f_i M_i^arm(GH) = M_shoulder |
//! | 7–9 | `Component(ScapulaForce, ·)` | scapula force: Σ f_i F_i^scap − G + A + Σ_k n_k N_k = 0 |
//! | 10–12 | `Component(ScapulaTorque, ·)` | scapula torque about ACJ: Σ f_i M_i^scap(ACJ) − (GH − ACJ) × G + Σ_k (P_k − ACJ) × N_k n_k = 0 |
//! | 13–15 | `Component(ClavicleForce, ·)` | clavicle force: Σ f_i F_i^clav − A + S = 0 |
//! | 16–18 | `Component(ClavicleTorque, ·)` | clavicle torque about SCJ: Σ f_i M_i^clav(SCJ) − (ACJ − SCJ) × A = 0 |
//! | 19–21 | `Component(Stability, ·)` | GH stability: J_gh − Σ c_j S_j = 0 with J_gh = −G (the head's force on the glenoid) |
//!
//! F_shoulder, M_shoulder are the load the proximal side must exert on the arm at GH
//! ([`crate::dynamics::JointLoad`] convention), lab frame. Every muscle column comes from the
//! force-on-bodies rule ([`crate::model::geometry::MusclePath::body_loads`]); the arm columns
//! sum the humerus, forearm and hand, so muscles that cross only the elbow cancel there and
//! appear in the elbow row alone (docs/model.md §5.2).
//!
//! # Stability cone (docs/model.md §5.4)
//! S_j = n_g + ϑ r_j d_j, with n_g the unit compression direction into the glenoid (asset,
//! scapula frame), d_j the unit shear direction at compass angle 45°·(j − 1) in the glenoid
//! plane: 0° superior (towards the acromion, away from the inferior angle), 90° anterior, 180°
//! inferior, 270° posterior, r_j the Lippitt & Matsen (1993) ratios of the dissertation
//! ([`STABILITY_RATIOS`]).
//!
//! ```
//! use shoulderlab::equilibrium::{Axis, Joint, Row, Unknown, GH, ROW_NAMES, STAB};
//!
//! assert_eq!(Unknown::Contact(Joint::Gh, Axis::Y).index(), GH + 1);
//! assert_eq!(Unknown::from_index(STAB + 2), Some(Unknown::Stability(2)));
//! assert_eq!(ROW_NAMES[Row::ElbowFlexion.index()], "elbow flexion torque");
//! ```

mod glenoid;
mod layout;
mod params;
mod system;

pub use glenoid::{
    glenoid_frame, stability_directions, stability_margin, GlenoidFrame, STABILITY_RATIOS,
};
pub use layout::{
    unknown_names, Axis, Equation, Joint, Ligament, Row, StContact, Unknown, AC, GH, LIGAMENTS,
    N_ROWS, N_STABILITY, N_UNKNOWNS, ROW_NAMES, SC, ST, STAB,
};
pub use params::{ObjectiveKind, ParameterError, SystemParameters, REFERENCE_STRENGTH_NM};
pub use system::{
    assemble, assemble_from, empty_problem, geometry_system, ExternalLoads, GeometrySystem,
};

/// Specific tension σ [N/cm²] (Wood 1989), defined in the model layer
/// ([`crate::model::asset::SPECIFIC_TENSION_N_PER_CM2`]).
pub use crate::model::asset::SPECIFIC_TENSION_N_PER_CM2;
