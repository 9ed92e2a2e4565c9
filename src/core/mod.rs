//! The numerical core: pure functions on plain data, SI units, no UI and no I/O.
//!
//! Data flow (physics.md, architecture.md): scenario → geometry → stiffness (TVMS) → …

pub mod contact;
pub mod decimation;
pub mod dynamics;
pub mod error;
pub mod export;
pub mod friction;
pub mod geometry;
pub mod indicators;
pub mod iso6336;
pub mod modal;
pub mod pipeline;
pub mod quadrature;
pub mod recording;
pub mod rig;
pub mod scenario;
pub mod spectrum;
pub mod tsa;
pub mod tsa_report;
pub mod tvms;
pub mod wear;

pub use error::{Problem, ScenarioError, Warning};
pub use pipeline::{
    GearwearError, SimulationReport, StiffnessReport, simulate_sweep, stiffness_report, validate,
    wear_run,
};
pub use scenario::Scenario;
