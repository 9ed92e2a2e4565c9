//! The scenario: every parameter of a gearwear run in SI units, presets and validation.

// each file uses only files that do not use it back: definition uses auto; fields, train,
// presets use definition (and auto); edit uses definition, fields and auto
mod auto;
mod definition;
mod edit;
pub mod fields;
mod presets;
pub mod train;

pub use auto::{AUTO_WORD, AutoValue, GearMasses};
pub use definition::*;
pub use fields::{FIELDS, Field, Group, field};
pub use presets::{FZG_LOAD_STAGES_NM, PRESETS, Preset, preset_spectraquest};
pub use train::{MAX_STAGES, SHAFT_DAMPING_RANGE, SHAFT_STIFFNESS_RANGE};
