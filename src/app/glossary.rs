//! The app's glossary: what its terms mean, shown on hover where they appear (the ϑ slider,
//! the muscle forces' % of capacity, the effort lines, τS, the exertion window). Each entry
//! names the section of docs/model.md that defines it.
//!
//! In: nothing. Out: hover texts.

/// ϑ, the stability multiplier (docs/model.md §5.4; dissertation eqs 3.16–3.17).
pub const THETA: &str = "θ, the stability multiplier: how far the GH contact force may lean \
    from the glenoid's compression direction, as a fraction of the glenoid's measured \
    stability ratios (Lippitt & Matsen 1993). 1 = the full ratios; smaller narrows the \
    stability cone, and the rotator cuff must press the head in harder. The study used \
    0.40–1.00. (docs/model.md §5.4)";

/// nMFP and % of capacity (docs/model.md §5).
pub const CAPACITY: &str = "% of capacity (nMFP, normalised muscle force prediction): a muscle \
    element's force over the most it can produce (its physiological cross-section times the \
    maximum muscle stress). 100 % is the element at its bound. (docs/model.md §5.3)";

/// Effort, eqs 7 and 8 (docs/model.md §6).
pub const EFFORT: &str = "Predicted effort on the Borg CR-10 scale (0 nothing at all, 10 \
    maximal). Eq 7: 15.0 × τn, τn the mean shoulder torque over the exertion window divided by \
    the strength τS. Eq 8 adds stature, τS and the target's height, azimuth and distance \
    (r squared 0.70). Both are regressions of the dissertation's ratings; a value outside 0–10 is \
    not a rating. (docs/model.md §6)";

/// τS, the shoulder strength (docs/model.md §2.1).
pub const STRENGTH: &str = "τS, the shoulder's torque strength [N·m]: the mean of the peak \
    torques of three standard exertions (flexion, abduction and 45° between them), the arm's \
    own weight included. Torques \"over τS\" are fractions of it. (docs/model.md §2.1)";

/// The exertion window (docs/model.md §2.3.5).
pub const EXERTION_WINDOW: &str = "The exertion window: the part of the trial the summaries \
    (torques, effort) run over — for a synthesized reach from lift-off to the return home \
    (0.5–6.5 s), for a motion file the whole file, unless a window is set. Frames outside \
    are greyed. (docs/model.md §2.3.5)";

/// The shoulder moment's anatomical names (docs/model.md D70).
pub const MOMENT_AXES: &str = "The shoulder moment the muscles must supply, about the lab axes \
    (x right, y forward, z up), named by the motion a positive moment drives in a right arm \
    hanging at the side: x flexion (+) / extension (−), y adduction (+) / abduction (−), z \
    internal (+) / external (−) rotation. In other postures the lab axes and the arm's own \
    axes part. (docs/model.md D70)";
