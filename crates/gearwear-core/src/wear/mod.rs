//! Archard wear of the pinion and gear flanks over revolutions (docs/model.md §5.3).

mod archard;

pub use archard::*;
