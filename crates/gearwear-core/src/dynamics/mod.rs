//! The 8-DOF dynamic model (docs/model.md §7): problem, tables, integrator and output; the
//! anti-alias decimation of the output and the modal analysis of the linearised system.

pub mod decimation;
mod eight_dof;
pub mod modal;

pub use eight_dof::*;
