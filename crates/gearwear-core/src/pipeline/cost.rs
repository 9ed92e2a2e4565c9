//! What a run will cost, estimated before it starts, so that an absurd one is refused with
//! the estimate and the limit instead of running for hours.

use crate::dynamics::DynamicsOptions;
pub use crate::dynamics::{MAX_INTEGRATION_STEPS, SECONDS_PER_STEP};

/// The estimated cost of a sweep's dynamics (the wear stage takes milliseconds and is not
/// counted).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunCost {
    /// Worn states whose dynamics are simulated [-].
    pub checkpoints: usize,
    /// Integration steps of one state [-].
    pub steps_per_checkpoint: f64,
    /// Integration steps of all states [-].
    pub integration_steps: f64,
    /// Estimated computing time on one core, at [`SECONDS_PER_STEP`] [s].
    pub estimated_seconds: f64,
}

impl RunCost {
    /// The cost of simulating `checkpoints` states with `opts`.
    pub fn new(checkpoints: usize, opts: &DynamicsOptions) -> Self {
        let per = opts.integration_steps();
        let steps = per * checkpoints as f64;
        Self {
            checkpoints,
            steps_per_checkpoint: per,
            integration_steps: steps,
            estimated_seconds: steps * SECONDS_PER_STEP,
        }
    }
}
