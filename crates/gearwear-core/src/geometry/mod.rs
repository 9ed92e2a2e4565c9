//! Involute spur-gear geometry (docs/model.md §2): radii, line of action, contact ratio, flank points,
//! tooth outlines, the worn profile, and tip and root relief (§16).

mod involute;
mod relief;

pub use involute::*;
pub use relief::{PairRelief, ToothRelief};
