//! The 8-DOF dynamic model (docs/model.md §7): the problem (equations of motion, state), the
//! mesh tables of a worn state, the integrator and what it records; the anti-alias decimation
//! of the output and the modal analysis of the linearised system.

pub mod decimation;
mod integrator;
pub mod modal;
mod output;
mod periodic;
mod problem;
mod tables;
mod train;

pub use integrator::*;
pub use output::*;
pub use periodic::*;
pub use problem::*;
pub use tables::*;
pub use train::*;
