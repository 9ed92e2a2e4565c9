//! Time-varying mesh stiffness by the potential-energy method (physics.md §3): one model a
//! file — sliced beam terms, closed-form reference, Sainsot foundation, Hertz, assembly.

pub mod beam;
pub mod closed_form;
pub mod foundation;
pub mod hertz;
pub mod mesh;

pub use beam::{BeamCompliance, BeamTable};
pub use foundation::SainsotCoefficients;
pub use hertz::hertz_stiffness;
pub use mesh::{
    MeshStiffness, PairCompliance, PairEngagement, ToothCompliance, ToothModel, TvmsError,
    TvmsOptions, TvmsSummary, mesh_stiffness,
};
