//! Time-varying mesh stiffness by the potential-energy method (docs/model.md §3), one model a file:
//! sliced beam terms, closed-form reference, Sainsot foundation, Hertz, assembly; and the
//! ISO 6336-1 reference values (docs/model.md §9.1).

pub mod beam;
pub mod closed_form;
pub mod faults;
pub mod foundation;
pub mod hertz;
pub mod iso6336;
pub mod mesh;
pub mod quadrature;

pub use beam::{BeamCompliance, BeamTable};
pub use foundation::SainsotCoefficients;
pub use hertz::hertz_stiffness;
pub use mesh::{
    FlankPoint, MeshStiffness, PairCompliance, PairEngagement, ToothCompliance, ToothModel,
    TvmsError, TvmsOptions, TvmsSummary, mesh_stiffness, mesh_stiffness_of,
};
