//! The subcommands of the `shoulderlab` command line, one file each; `main.rs` parses the
//! arguments and dispatches. Every subcommand converts its arguments to a
//! [`shoulderlab::scenario::Scenario`] (or the plain inputs it needs), runs the library, and
//! writes through [`shoulderlab::export::Writer`].

pub mod args;
#[cfg(feature = "derive")]
pub mod derive_asset;
pub mod describe;
pub mod evaluate;
pub mod fit_effort;
pub mod pose;
pub mod reach;
#[cfg(feature = "gui")]
pub mod render;
pub mod run;
pub mod study;
pub mod summary;
pub mod torques;
