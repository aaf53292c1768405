//! Errors a run can end with: bad configuration (named field and allowed range), impossible
//! packing, or a physical breakdown the engine detected (inelastic collapse).

use thiserror::Error;

#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    #[error("invalid {field} = {value}: allowed {allowed}")]
    Invalid {
        field: &'static str,
        value: String,
        allowed: &'static str,
    },
    #[error("cannot place {n} particles at packing fraction {nu:.4} with --init {init}: {why}")]
    Packing {
        n: usize,
        nu: f64,
        init: &'static str,
        why: String,
    },
    /// The run stopped on request right after writing checkpoint `checkpoint` (a test's
    /// stand-in for a kill); rerunning resumes from it.
    #[error("run stopped after writing checkpoint {checkpoint}")]
    Interrupted { checkpoint: u64 },
    /// A continued run's final state is missing, damaged or from another run.
    #[error("cannot continue from final state {path}: {why}; remove the file to compute the run from an earlier final state or from its start")]
    FinalState { path: String, why: String },
    #[error("inelastic collapse detected at t = {time:.6e} after {collisions} collisions: {why}")]
    Collapse {
        time: f64,
        collisions: u64,
        why: String,
    },
}

impl SimError {
    pub fn invalid(
        field: &'static str,
        value: impl std::fmt::Display,
        allowed: &'static str,
    ) -> Self {
        SimError::Invalid {
            field,
            value: value.to_string(),
            allowed,
        }
    }
}
