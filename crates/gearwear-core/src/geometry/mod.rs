//! Involute spur-gear geometry (docs/model.md §2): radii, line of action, contact ratio, flank points,
//! tooth outlines and the worn profile.

mod involute;

pub use involute::*;
