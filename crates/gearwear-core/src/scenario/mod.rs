//! The scenario: every parameter of a gearwear run in SI units, presets and validation.

mod definition;

pub use definition::*;
