//! The subcommands of the `shoulderlab` command line, one file each; `main.rs` parses the
//! arguments and dispatches. Every subcommand converts its arguments to a
//! [`shoulderlab::scenario::Scenario`] (or the plain inputs it needs), checks every output it
//! will write, runs the library, writes through [`shoulderlab::export::Writer`] and only then
//! prints (so a closed pipe never costs a file).
//!
//! # Exit status
//! | status | meaning |
//! |---|---|
//! | 0 | finished; every frame solved |
//! | 1 | finished and every file written, but some frames were not solved ([`Status::Unsolved`]; the summary says which and what to change; for `pose`, the static hold was not solved; for `render` of one image, the frame it draws); for `check`, some case failed its tolerances ([`Status::Failed`]) |
//! | 2 | error: nothing was computed or nothing was written (bad arguments, unreadable input, a refused output); for `check`, some case could not be checked |
//! | 141 | standard output was closed by its reader (`shoulderlab … \| head`): the files were written, the printing stopped quietly (as a program killed by SIGPIPE) |

pub mod args;
pub mod check;
#[cfg(feature = "derive")]
pub mod derive_asset;
pub mod describe;
pub mod envelope;
pub mod evaluate;
pub mod fit_effort;
pub mod moment_arms;
pub mod pose;
pub mod reach;
#[cfg(feature = "gui")]
pub mod render;
pub mod run;
pub mod study;
pub mod summary;
pub mod torques;

/// How a subcommand that did not fail finished.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Everything asked for was computed.
    Done,
    /// Finished, but this many frames (of all trials) were not solved.
    Unsolved(usize),
    /// `check`: this many cases failed their tolerances.
    Failed(usize),
}

impl Status {
    /// [`Status::Unsolved`] when `frames` > 0.
    pub fn unsolved(frames: usize) -> Self {
        if frames == 0 {
            Status::Done
        } else {
            Status::Unsolved(frames)
        }
    }

    /// The process exit status (module docs).
    pub fn code(self) -> u8 {
        match self {
            Status::Done => EXIT_OK,
            Status::Unsolved(_) | Status::Failed(_) => EXIT_UNSOLVED,
        }
    }
}

/// Exit status: finished, every frame solved.
pub const EXIT_OK: u8 = 0;
/// Exit status: finished, but some frames not solved (`check`: some case failed).
pub const EXIT_UNSOLVED: u8 = 1;
/// Exit status: error.
pub const EXIT_ERROR: u8 = 2;
/// Exit status: standard output closed by its reader.
pub const EXIT_BROKEN_PIPE: u8 = 141;

/// Where a command's messages go: standard output, or standard error when standard output
/// carries a file (`--csv -`).
#[derive(Clone, Copy, Debug)]
pub struct Console {
    to_stderr: bool,
}

impl Console {
    /// Messages on standard output.
    pub fn stdout() -> Self {
        Self { to_stderr: false }
    }

    /// Messages on standard error when `stdout_taken` (a file goes to standard output).
    pub fn new(stdout_taken: bool) -> Self {
        Self {
            to_stderr: stdout_taken,
        }
    }

    /// Print one line; a closed pipe is an error (`main` ends quietly on it), not a panic.
    pub fn line(&self, args: std::fmt::Arguments<'_>) -> std::io::Result<()> {
        use std::io::Write as _;
        if self.to_stderr {
            writeln!(std::io::stderr().lock(), "{args}")
        } else {
            writeln!(std::io::stdout().lock(), "{args}")
        }
    }
}

/// `println!` through a [`Console`], returning the I/O error: `say!(console, "…", …)?`.
macro_rules! say {
    ($c:expr, $($t:tt)*) => {
        $c.line(format_args!($($t)*))
    };
}
pub(crate) use say;

/// Whether `e` (or a cause of it) is standard output closed by its reader.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            || c.downcast_ref::<shoulderlab::export::WriteError>()
                .is_some_and(|w| w.is_broken_pipe())
    })
}

/// The error and its causes on one line, each once: a cause that a message already quotes
/// (`…: No such file or directory (os error 2)`) is not repeated.
pub fn one_cause_each(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let c = cause.to_string();
        if text.contains(&c) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&c);
    }
    text
}
