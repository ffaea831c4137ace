//! Subcommands that live in their own files.

#[cfg(feature = "gui")]
pub mod render;
