//! Trial phases (docs/model.md §7, dissertation chapter IV): the hold window and the end of the
//! reach phase.

/// Half-width of the hold window \[s\]: the middle second of a trial is midpoint ± 0.5 s.
pub const HOLD_HALF_WIDTH_S: f64 = 0.5;
/// How long a signal must stay within tolerance to end the reach phase \[s\] (200 ms).
pub const REACH_END_DWELL_S: f64 = 0.2;
/// Slack on time comparisons \[s\], so that 25 Hz sample times (0.04·k, not exact in binary)
/// fall on the window edges they are meant to.
pub const TIME_SLACK_S: f64 = 1e-9;

/// The hold window of a trial: its middle second.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoldWindow {
    /// Start, midpoint − 0.5 s \[s\].
    pub start_s: f64,
    /// End, midpoint + 0.5 s \[s\].
    pub end_s: f64,
    /// Whether the trial covers the whole window (lasts at least 1 s); when false the window
    /// is clipped by the data and its mean uses fewer samples.
    pub covered: bool,
}

impl HoldWindow {
    /// Whether time `t` \[s\] lies in the window (edges included).
    pub fn contains(&self, t: f64) -> bool {
        t >= self.start_s - TIME_SLACK_S && t <= self.end_s + TIME_SLACK_S
    }
}

/// The hold window of a trial with sample times `times_s` \[s\] (increasing): the midpoint is
/// `(t_first + t_last) / 2`, the window midpoint ± 0.5 s. `None` for an empty trial.
pub fn hold_window(times_s: &[f64]) -> Option<HoldWindow> {
    let (first, last) = (*times_s.first()?, *times_s.last()?);
    let mid = 0.5 * (first + last);
    let (start_s, end_s) = (mid - HOLD_HALF_WIDTH_S, mid + HOLD_HALF_WIDTH_S);
    Some(HoldWindow {
        start_s,
        end_s,
        covered: first <= start_s + TIME_SLACK_S && last >= end_s - TIME_SLACK_S,
    })
}

/// Mean of `values` over the samples whose time (`times_s`, same length) lies in `window`
/// (edges included): the plain sample mean, which is the time mean for uniform sampling.
/// `None` when no sample lies in the window.
pub fn mean_in_window(times_s: &[f64], values: &[f64], window: &HoldWindow) -> Option<f64> {
    let (sum, n) = times_s
        .iter()
        .zip(values)
        .filter(|(t, _)| window.contains(**t))
        .fold((0.0, 0usize), |(s, n), (_, v)| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// Mean of a signal in its trial's hold window ([`hold_window`] of `times_s`).
pub fn hold_mean(times_s: &[f64], values: &[f64]) -> Option<f64> {
    mean_in_window(times_s, values, &hold_window(times_s)?)
}

/// The rule that ends the reach phase ([`end_of_reach`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachEndOptions {
    /// How long the signal must stay within tolerance \[s\] (dissertation: 200 ms).
    pub dwell_s: f64,
    /// Tolerance as a fraction of |hold value| \[1\].
    pub relative_tolerance: f64,
    /// Least tolerance, in the signal's unit (N·m for the resultant shoulder torque).
    pub absolute_tolerance: f64,
}

impl Default for ReachEndOptions {
    /// **Decision** (the dissertation does not state the tolerance): 200 ms within
    /// max(5 % of |hold value|, 0.1 N·m) of the hold value.
    fn default() -> Self {
        Self {
            dwell_s: REACH_END_DWELL_S,
            relative_tolerance: 0.05,
            absolute_tolerance: 0.1,
        }
    }
}

impl ReachEndOptions {
    /// The tolerance for a hold value `reference`: `max(absolute, relative · |reference|)`.
    pub fn tolerance(&self, reference: f64) -> f64 {
        self.absolute_tolerance
            .max(self.relative_tolerance * reference.abs())
    }
}

/// Where the reach phase ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachEnd {
    /// Time of the end of reach \[s\].
    pub time_s: f64,
    /// Its sample index.
    pub index: usize,
    /// The hold value the signal settles to (its hold-window mean), in the signal's unit.
    pub reference: f64,
    /// The tolerance used, in the signal's unit.
    pub tolerance: f64,
}

/// End of the reach phase (docs/model.md §7): the first time the signal — the resultant shoulder
/// torque \[N·m\] — stays within a tolerance of its hold value for 200 ms.
///
/// Exact rule:
/// - the hold value `ref` is the signal's mean in the trial's hold window ([`hold_mean`]);
/// - the tolerance is `tol = options.tolerance(ref)` = max(absolute, relative · |ref|);
/// - the end of reach is the first sample time `t_i` such that the trial lasts at least until
///   `t_i + dwell` and every sample `j` with `t_i ≤ t_j ≤ t_i + dwell` has `|s_j − ref| ≤ tol`
///   (the dwell is measured in time, so at 25 Hz it spans 6 samples, 5 intervals).
///
/// `None` when the trial is empty, the lengths differ, or no such time exists.
pub fn end_of_reach(
    times_s: &[f64],
    signal: &[f64],
    options: &ReachEndOptions,
) -> Option<ReachEnd> {
    if times_s.len() != signal.len() {
        return None;
    }
    let reference = hold_mean(times_s, signal)?;
    let tolerance = options.tolerance(reference);
    let last = *times_s.last()?;
    let within = |j: usize| (signal[j] - reference).abs() <= tolerance;
    for i in 0..times_s.len() {
        let until = times_s[i] + options.dwell_s;
        if until > last + TIME_SLACK_S {
            break;
        }
        let stays = (i..times_s.len())
            .take_while(|&j| times_s[j] <= until + TIME_SLACK_S)
            .all(within);
        if stays {
            return Some(ReachEnd {
                time_s: times_s[i],
                index: i,
                reference,
                tolerance,
            });
        }
    }
    None
}
