//! The virtual test rig (docs/model.md §10): a simulated response as an accelerometer and a
//! tachometer on a real rig would record it.

pub mod transfer;
mod virtual_rig;

pub use transfer::{Sensor, StructuralMode, TransferPath};
pub use virtual_rig::*;
