//! The chapter-3 stages of the 3D validation against Hirshfeld & Rapaport (1998), sec. 3.5
//! (`fig3_13`, `fig3_14`), on the chapter-5 skeleton ([`super::ch5`]).

use crate::pipeline::AnyStage;

mod fig3_13;
mod fig3_14;

/// The chapter-3 stages, in report order.
pub static STAGES: &[&dyn AnyStage] = &[&fig3_13::Fig3_13, &fig3_14::Fig3_14];
