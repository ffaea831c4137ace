//! The forces of one static posture (`shoulderlab pose … --json`, the `static_hold` member):
//! the solved muscle forces and the joint contact forces of a posture held still against the
//! static loads (docs/model.md §3.4: "a static posture (one frame, no inertial terms) is a
//! trial of its own"; §5 for the solve).
//!
//! In: the [`Trial`] (a [`MotionSource::Posture`](crate::pipeline::MotionSource::Posture)
//! solved with static loads) and its [`Evaluation`]. Out: a serialisable [`StaticHoldReport`]
//! and its text. Every frame of such a trial is the same posture; the report reads the first,
//! which is solved cold (no warm start).
//!
//! A posture that is not solved has `status = "not solved"`, the rows that cannot be met and
//! what to change (`unsolved`), and `null` where forces would be: never a NaN or a number that
//! was not solved for (docs/model.md §5.5.5).

use serde::Serialize;

use crate::equilibrium::{Axis, Joint, StContact, Unknown};
use crate::model::asset::{ELEMENT_NAMES, N_ELEMENTS};
use crate::pipeline::{Evaluation, PercentCapable, Trial};
use crate::scenario::{explain_unsolved_in, Surface};

/// One element's solved force.
#[derive(Clone, Debug, Serialize)]
pub struct ElementForce {
    /// Appendix F number.
    pub number: usize,
    /// Name.
    pub name: &'static str,
    /// Upper bound F_max \[N\] (0 for a disabled element).
    pub fmax_n: f64,
    /// Force along the path \[N\] (null when not solved).
    pub force_n: Option<f64>,
    /// nMFP, the force as a fraction of F_max (null when not solved).
    pub nmfp: Option<f64>,
}

/// The joint reaction unknowns of the equilibrium system (docs/model.md §5.1), solved.
#[derive(Clone, Debug, Serialize)]
pub struct ContactForces {
    /// GH contact G, the scapula's force on the humerus, lab x, y, z \[N\].
    pub gh_n: Option<[f64; 3]>,
    /// |G| \[N\].
    pub gh_resultant_n: Option<f64>,
    /// The humeral head's force on the glenoid (−G) in glenoid coordinates \[N\]: compression
    /// along n_g, superior shear, anterior shear.
    pub gh_on_glenoid_n: Option<[f64; 3]>,
    /// AC contact A, the clavicle's force on the scapula, lab \[N\].
    pub ac_n: Option<[f64; 3]>,
    /// SC contact S, the thorax's force on the clavicle, lab \[N\].
    pub sc_n: Option<[f64; 3]>,
    /// Superior scapulothoracic contact, along the outward ribcage normal \[N\] (≥ 0).
    pub scapulothoracic_superior_n: Option<f64>,
    /// Inferior scapulothoracic contact \[N\] (≥ 0).
    pub scapulothoracic_inferior_n: Option<f64>,
}

/// Why a posture was not solved, and what to change.
#[derive(Clone, Debug, Serialize)]
pub struct UnsolvedPosture {
    /// The equilibrium rows that cannot be met.
    pub rows: Vec<String>,
    /// What to change.
    pub advice: String,
    /// The whole sentence.
    pub message: String,
}

/// The forces of one static posture (module docs).
#[derive(Clone, Debug, Serialize)]
pub struct StaticHoldReport {
    /// `solved` or `not solved`.
    pub status: &'static str,
    /// The solver's own status (`Solved`, `AlmostSolved`, `Infeasible`, …).
    pub solver_status: String,
    /// Relative equilibrium residual (null when not solved).
    pub relative_residual: Option<f64>,
    /// Why it was not solved (null when solved).
    pub unsolved: Option<UnsolvedPosture>,
    /// Hand load \[kg\].
    pub load_kg: f64,
    /// External force on the hand at the grip \[N\], lab frame (docs/model.md §3.4).
    pub hand_force_n: [f64; 3],
    /// Stability multiplier ϑ.
    pub stability_multiplier: f64,
    /// The static shoulder load the muscles and contacts balance (docs/model.md §3.4, §5.2):
    /// force of the proximal side on the arm at GH, lab \[N\].
    pub shoulder_force_n: [f64; 3],
    /// Its moment about GH, lab [N·m].
    pub shoulder_moment_nm: [f64; 3],
    /// |moment| [N·m].
    pub shoulder_torque_nm: f64,
    /// External elbow flexion torque [N·m] (positive: the flexors must supply it).
    pub elbow_flexion_torque_nm: f64,
    /// The 38 elements.
    pub elements: Vec<ElementForce>,
    /// The joint contact forces.
    pub contacts: ContactForces,
    /// Percent capable (docs/model.md §8.2): per sex the subjects sampled, how many can hold
    /// the posture with this load and hand force, the percentage; null when not computed
    /// ([`StaticHoldReport::with_capable`]).
    pub capable: Option<PercentCapable>,
}

impl StaticHoldReport {
    /// The report of `eval`'s first frame; `None` for an evaluation without frames. An
    /// unsolved posture's advice names the options of `pose`.
    pub fn new(trial: &Trial, eval: &Evaluation) -> Option<Self> {
        Self::new_in(trial, eval, Surface::Pose)
    }

    /// As [`StaticHoldReport::new`], the advice naming the options or controls of `surface`.
    pub fn new_in(trial: &Trial, eval: &Evaluation, surface: Surface) -> Option<Self> {
        let f = eval.frames.first()?;
        let loads = eval.dynamics.static_loads.first()?;
        let solved = f.status.is_solved();
        let value = |v: f64| (solved && v.is_finite()).then_some(v);
        let x = |u: Unknown| value(f.x[u.index()]);
        let vec3 = |j: Joint| -> Option<[f64; 3]> {
            let [a, b, c] = Axis::ALL.map(|ax| x(Unknown::Contact(j, ax)));
            Some([a?, b?, c?])
        };
        let gh = vec3(Joint::Gh);
        let glenoid = f.gh_force_glenoid;
        // The report of the trial's unsolved frames, read for this one (all are this posture).
        let unsolved = explain_unsolved_in(trial, eval, surface)
            .filter(|_| !solved)
            .map(|u| {
                let rows: Vec<String> = u.rows.iter().map(|(r, _)| r.clone()).collect();
                let mut message = "the posture is not solved".to_string();
                if !rows.is_empty() {
                    message.push_str(&format!("; rows that cannot be met: {}", rows.join(", ")));
                }
                message.push_str(&format!(". {}", u.advice));
                UnsolvedPosture {
                    rows,
                    advice: u.advice,
                    message,
                }
            });
        let v3 = |v: crate::math::Vec3| [v.x, v.y, v.z];
        Some(Self {
            status: if solved { "solved" } else { "not solved" },
            solver_status: format!("{:?}", f.status),
            relative_residual: value(f.relative_residual),
            unsolved,
            load_kg: eval.summary.load_kg,
            hand_force_n: trial.hand_force.lab_n,
            stability_multiplier: trial.params.stability_multiplier,
            shoulder_force_n: v3(loads.shoulder.force_lab),
            shoulder_moment_nm: v3(loads.shoulder.moment_lab),
            shoulder_torque_nm: loads.shoulder_torque_nm,
            elbow_flexion_torque_nm: loads.elbow_flexion_torque_nm,
            elements: (0..N_ELEMENTS)
                .map(|i| ElementForce {
                    number: i + 1,
                    name: ELEMENT_NAMES[i],
                    fmax_n: eval.fmax_n[i],
                    force_n: x(Unknown::Muscle(i)),
                    nmfp: value(f.nmfp[i]),
                })
                .collect(),
            contacts: ContactForces {
                gh_resultant_n: gh.map(|g| g.iter().map(|c| c * c).sum::<f64>().sqrt()),
                gh_n: gh,
                gh_on_glenoid_n: match glenoid.map(value) {
                    [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                    _ => None,
                },
                ac_n: vec3(Joint::Ac),
                sc_n: vec3(Joint::Sc),
                scapulothoracic_superior_n: x(Unknown::Scapulothoracic(StContact::Superior)),
                scapulothoracic_inferior_n: x(Unknown::Scapulothoracic(StContact::Inferior)),
            },
            capable: None,
        })
    }

    /// The report with the posture's percent capable.
    pub fn with_capable(self, capable: Option<PercentCapable>) -> Self {
        Self { capable, ..self }
    }

    /// A plain-text summary for people: the loads, the contact forces and the working
    /// elements, highest nMFP first.
    pub fn to_text(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let [fx, fy, fz] = self.hand_force_n;
        let m = self.shoulder_moment_nm;
        let _ = writeln!(
            s,
            "\nstatic hold (one frame, static loads): load {} kg, hand force ({fx}, {fy}, {fz}) N, \
             θ = {}",
            crate::math::eng(self.load_kg),
            self.stability_multiplier
        );
        let _ = writeln!(
            s,
            "  shoulder moment ({:+.3}, {:+.3}, {:+.3}) N·m, |M| {:.3} N·m; elbow flexion torque {:.3} N·m",
            m[0], m[1], m[2], self.shoulder_torque_nm, self.elbow_flexion_torque_nm
        );
        if let Some(c) = &self.capable {
            let _ = writeln!(s, "  {}", capable_text(c));
        }
        if let Some(u) = &self.unsolved {
            let _ = writeln!(s, "  not solved ({}): {}", self.solver_status, u.message);
            return s;
        }
        let c = &self.contacts;
        let show = |name: &str, v: Option<[f64; 3]>| match v {
            Some(v) => format!(
                "  {name:<5} ({:+8.1}, {:+8.1}, {:+8.1}) N\n",
                v[0], v[1], v[2]
            ),
            None => String::new(),
        };
        let _ = writeln!(s, "  joint contact forces (lab):");
        s.push_str(&show("GH", c.gh_n));
        s.push_str(&show("AC", c.ac_n));
        s.push_str(&show("SC", c.sc_n));
        if let (Some(sup), Some(inf)) = (c.scapulothoracic_superior_n, c.scapulothoracic_inferior_n)
        {
            let _ = writeln!(
                s,
                "  scapulothoracic superior {sup:.1} N, inferior {inf:.1} N"
            );
        }
        if let Some(g) = c.gh_on_glenoid_n {
            let _ = writeln!(
                s,
                "  GH on the glenoid: compression {:.1} N, superior shear {:+.1} N, anterior shear {:+.1} N",
                g[0], g[1], g[2]
            );
        }
        let mut working: Vec<&ElementForce> = self
            .elements
            .iter()
            .filter(|e| e.nmfp.is_some_and(|v| v >= 1e-3))
            .collect();
        working.sort_by(|a, b| b.nmfp.unwrap_or(0.0).total_cmp(&a.nmfp.unwrap_or(0.0)));
        let _ = writeln!(
            s,
            "  muscle forces, highest nMFP first ({} of {N_ELEMENTS} above 0.1 %):",
            working.len()
        );
        for e in working {
            let _ = writeln!(
                s,
                "   {:>2} {:<34} {:8.1} N {:6.1} %",
                e.number,
                e.name,
                e.force_n.unwrap_or(0.0),
                100.0 * e.nmfp.unwrap_or(0.0)
            );
        }
        s
    }
}

/// One line for people: "percent capable: women 93 % (186 of 200), men 99 % (…)", with the
/// subjects left out (outside the body-segment regressions) where there are any.
pub fn capable_text(c: &PercentCapable) -> String {
    let share = |name: &str, s: crate::pipeline::CapableShare| {
        let pct = s
            .percent()
            .map_or_else(|| "—".to_string(), |p| format!("{p:.0} %"));
        let left = if s.excluded > 0 {
            format!(", {} left out", s.excluded)
        } else {
            String::new()
        };
        format!("{name} {pct} ({} of {}{left})", s.capable, s.subjects)
    };
    format!(
        "percent capable (can hold it; {} sampled per sex, seed {}): {}, {}",
        c.population.n,
        c.population.seed,
        share("women", c.female),
        share("men", c.male)
    )
}
