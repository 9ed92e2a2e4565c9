//! # gearwear
//!
//! Spur-gear dynamics under progressive tooth-surface wear. The [`core`] module holds the
//! numerics (geometry, potential-energy mesh stiffness, ISO 6336 reference); [`app`] is the
//! egui user interface over it; the `gearwear` binary opens the app or, with a subcommand,
//! runs the command-line interface in [`cli`].

#![warn(missing_docs)]

pub mod app;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod core;
pub mod timing;

pub use app::GearwearApp;
