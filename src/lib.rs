//! ShoulderLab: the biomechanical shoulder model of C. R. Dickerson's 2005 dissertation
//! (University of Michigan), made interactive.
//!
//! Data flow (docs/model.md §0), one trial at a time:
//! ```text
//! ModelAsset (assets/model/shoulder.toml) ── Subject::scale_factor ──▶ Model
//! motion: file (motion::load_motion_file) or synthesized reach (motion::reach) ──▶ Motion
//! Posture per frame ── Model::frame ──▶ GeometryFrame
//!     bone poses (rhythm eqs 3.1–3.2, ribcage constraint)
//!     38 muscle paths (wrapping eqs 3.3–3.7), lengths, moment arms, body loads
//! Motion + Subject + hand load + hand force ── dynamics::inverse_dynamics ──▶ joint loads
//! GeometryFrame + loads ── equilibrium::assemble ──▶ 22 × 60 problem ── solve::FastSolver
//!     (or solve::solve, Clarabel) ──▶ muscle forces, contact forces, stability coefficients
//!     (per frame, warm-started from the previous one; infeasible frames recorded)
//! pipeline::Pipeline: Trial ──▶ Evaluation (cached stages) ── study ──▶ tables; effort eqs 7–8
//! Evaluation + time ── scene::build ──▶ Scene (CPU) ── render (wgpu, `gui`) ──▶ view or image
//! ```
//!
//! Modules, in the layers of ARCHITECTURE.md (lowest first; each imports only lower layers):
//! - [`math`] (aliases, Euler angles), [`textfile`] (reading text and tables, the atomic
//!   write), [`shaders`] (the WGSL sources);
//! - [`solve`]: the generic convex program and its solvers (docs/model.md §5.5; it knows
//!   nothing of muscles);
//! - [`model`]: the geometry model (asset, subjects and scaling, rhythm, muscle paths and
//!   wrapping, moment arms);
//! - [`motion`]: motion input (TRC, C3D, CSV), filtering, postures from landmarks, reach
//!   synthesis;
//! - [`dynamics`]: the external dynamic torque model (docs/model.md §3), the hand load and
//!   hand force;
//! - [`equilibrium`] (the shoulder's 22 × 60 equilibrium system, its unknown and row layout,
//!   docs/model.md §5.1–§5.4), [`analysis`] (hold window, reach end, on/off concordance,
//!   correlation with EMG, docs/model.md §7), [`effort`] (effort regressions eqs 7–8 and
//!   fitting, docs/model.md §6);
//! - [`pipeline`]: a trial through every stage, with caches;
//! - [`scenario`] (the one `Scenario` and its default, which the command line, the app, the
//!   settings file and the share link convert to and from) and [`envelope`] (the reach
//!   envelope, docs/model.md §8.1);
//! - [`export`] (every output file and the one `Writer`) and [`scene`] (what to draw: items,
//!   camera, colours, picking, images; CPU only);
//! - [`study`] (batch tables), [`check`] (users' regression cases: expected numbers and
//!   images with tolerances, the JUnit report) and, with the `gui` feature, `render` (wgpu:
//!   pipelines, offscreen render and readback);
//! - with the `gui` feature, `app` (the egui app) and, in the browser build, `web` (the wasm
//!   entry point, `web/`).

pub mod analysis;
#[cfg(feature = "gui")]
pub mod app;
pub mod check;
pub mod dynamics;
pub mod effort;
pub mod envelope;
pub mod equilibrium;
pub mod export;
pub mod math;
pub mod model;
pub mod motion;
pub mod pipeline;
#[cfg(feature = "gui")]
pub mod render;
pub mod scenario;
pub mod scene;
pub mod shaders;
pub mod solve;
pub mod study;
pub mod textfile;
#[cfg(all(target_arch = "wasm32", feature = "gui"))]
pub mod web;
