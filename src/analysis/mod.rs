//! The analysis layer: estimates with standard errors, verdict types, trend tests and the
//! profile analysis of each geometry. It sits between the simulation (engine, observe,
//! scenes) and the thesis stages, and knows nothing of the pipeline or of plots.

pub mod agreement;
pub mod axis;
pub mod blocking;
pub mod bracket;
pub mod centre_of_mass;
pub mod centres;
pub mod channel;
pub mod claim;
pub mod clusters;
pub mod collision_times;
pub mod curve;
pub mod cylinder;
pub mod drift;
pub mod exact;
pub mod influence;
pub mod interior_max;
pub mod key;
pub mod lean;
pub mod mean_free_path;
pub mod multiplicity;
pub mod plateau;
pub mod radial;
pub mod reach;
pub mod readings;
pub mod relaxation;
pub mod seed_ratio;
pub mod spec;
pub mod spectrum;
pub mod steadiness;
pub mod step_agreement;
pub mod temperature;
pub mod torque;
pub mod trend;
pub mod verdict;
pub mod vortex_count;

pub use crate::key;
pub use claim::{Claim, Row, Test};
pub use curve::{Curve, CurvePt};
pub use key::{Key, Keyed, RunSet};
pub use verdict::{fmt_sig, round_sig, Estimate, Needs, Outcome, Part, Verdict};

/// A published claim (or a validation claim) judged by a stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct ClaimSpec {
    /// Claim id, e.g. `C2.5` (`V1` for validation claims).
    pub id: &'static str,
    /// The claim as the thesis states it.
    pub statement: &'static str,
}
