//! The exertion window (docs/model.md §2.3, §8): the span of a trial over which its per-trial
//! torque summaries (max, mean, integral; raw and over τS) and effort (eqs 7, 8) run. The
//! dissertation recorded from the moment the hand (or load) left the home position on the
//! bench to its return there, so a synthesized reach's window runs from lift-off to return and
//! its rest frames lie outside; a motion file's window is the whole file unless the user gives
//! one (`--window START:END`).
//!
//! In: a window as text (`START:END`, seconds) or numbers. Out: a validated [`TimeWindow`].

use std::fmt;
use std::str::FromStr;

use super::window::TIME_SLACK_S;

/// A time window \[s\], edges included.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeWindow {
    /// Start \[s\].
    pub start_s: f64,
    /// End \[s\].
    pub end_s: f64,
}

/// A window that is not one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WindowError {
    /// Not `START:END`.
    #[error("window `{text}` is not START:END in seconds (e.g. 0.5:6.5)")]
    Syntax {
        /// The text given.
        text: String,
    },
    /// Not finite, negative, or END not after START.
    #[error("window {start_s}:{end_s} s: give finite times, 0 ≤ START < END")]
    Order {
        /// Start \[s\].
        start_s: f64,
        /// End \[s\].
        end_s: f64,
    },
}

impl TimeWindow {
    /// A checked window: finite, 0 ≤ start < end.
    pub fn new(start_s: f64, end_s: f64) -> Result<Self, WindowError> {
        if !(start_s.is_finite() && end_s.is_finite() && start_s >= 0.0 && end_s > start_s) {
            return Err(WindowError::Order { start_s, end_s });
        }
        Ok(Self { start_s, end_s })
    }

    /// Whether time `t` \[s\] lies in the window (edges included, with the sample-time slack).
    pub fn contains(&self, t: f64) -> bool {
        t >= self.start_s - TIME_SLACK_S && t <= self.end_s + TIME_SLACK_S
    }

    /// The indices of `times_s` inside the window.
    pub fn indices(&self, times_s: &[f64]) -> Vec<usize> {
        (0..times_s.len())
            .filter(|&i| self.contains(times_s[i]))
            .collect()
    }
}

impl FromStr for TimeWindow {
    type Err = WindowError;
    /// `START:END` in seconds.
    fn from_str(text: &str) -> Result<Self, WindowError> {
        let syntax = || WindowError::Syntax {
            text: text.to_string(),
        };
        let (a, b) = text.split_once(':').ok_or_else(syntax)?;
        let a: f64 = a.trim().parse().map_err(|_| syntax())?;
        let b: f64 = b.trim().parse().map_err(|_| syntax())?;
        Self::new(a, b)
    }
}

impl fmt::Display for TimeWindow {
    /// `START:END` (shortest round-trip numbers), what [`FromStr`] reads.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.start_s, self.end_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints_start_end() {
        let w: TimeWindow = "0.5:6.5".parse().expect("window");
        assert_eq!(w, TimeWindow::new(0.5, 6.5).expect("window"));
        assert_eq!(w.to_string(), "0.5:6.5");
        assert_eq!(w.to_string().parse::<TimeWindow>(), Ok(w));
        assert!(matches!(
            "1-2".parse::<TimeWindow>(),
            Err(WindowError::Syntax { .. })
        ));
        assert!(matches!(
            "2:1".parse::<TimeWindow>(),
            Err(WindowError::Order { .. })
        ));
        assert!(matches!(
            "-1:1".parse::<TimeWindow>(),
            Err(WindowError::Order { .. })
        ));
        assert!(matches!(
            "nan:1".parse::<TimeWindow>(),
            Err(WindowError::Order { .. })
        ));
        assert_eq!(w.indices(&[0.0, 0.5, 3.0, 6.5, 7.0]), vec![1, 2, 3]);
    }
}
