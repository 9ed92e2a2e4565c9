//! # gearwear
//!
//! Spur-gear dynamics under progressive tooth-surface wear: the egui application ([`app`]) and
//! the command-line interface ([`cli`]) over the numerical core, the crate [`gearwear_core`].
//! The `gearwear` binary opens the app or, with a subcommand, runs the command-line interface.

#![warn(missing_docs)]

pub mod app;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;

pub use app::GearwearApp;
pub use gearwear_core;
