//! # gearwear-core
//!
//! The numerical core of gearwear: spur-gear dynamics under progressive tooth-surface wear.
//! Pure numerics and file formats on plain data, SI units, no user interface. The chain, one
//! folder a stage, each depending only on the stages before it:
//!
//! ```text
//! scenario ─► geometry ─► stiffness ─► contact ─► wear ─► dynamics ─► signal ─► rig, io
//! ```
//!
//! * [`scenario`]: every parameter of a run, presets, validation.
//! * [`geometry`]: the involute pair, line of action, flank points, tooth outlines.
//! * [`stiffness`]: potential-energy tooth compliances, Sainsot foundation, Hertz, the mesh
//!   stiffness, ISO 6336-1 reference values.
//! * [`contact`]: quasi-static load sharing, Hertz pressure, sliding; EHL friction.
//! * [`wear`]: Archard wear of the flanks over revolutions.
//! * [`dynamics`]: the 8-DOF model, its integrator, decimation and modal analysis.
//! * [`signal`]: spectra, mesh harmonics, time synchronous averaging, condition indicators.
//! * [`rig`]: the virtual test rig (a simulated response as an accelerometer would record it).
//! * [`io`]: recordings (CSV, WAV, PHM 2009) and CSV exports.
//! * [`pipeline`]: the stages chained for a scenario, as the CLI and the app run them.
//!
//! The model, its equations and sources are described in `docs/model.md` of the repository;
//! the doc comments cite its sections as `docs/model.md §N`.

#![deny(missing_docs)]

pub mod contact;
pub mod dynamics;
pub mod error;
pub mod geometry;
pub mod io;
pub mod pipeline;
pub mod rig;
pub mod scenario;
pub mod signal;
pub mod stiffness;
pub mod timing;
pub mod wear;

pub use error::{Problem, ScenarioError, Warning};
pub use pipeline::{
    GearwearError, SimulationReport, StiffnessReport, simulate_sweep, stiffness_report, validate,
    wear_run,
};
pub use scenario::Scenario;
