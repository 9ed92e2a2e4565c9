//! The virtual test rig (docs/model.md §10): a simulated response as an accelerometer and a
//! tachometer on a real rig would record it.

mod virtual_rig;

pub use virtual_rig::*;
