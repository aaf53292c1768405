//! Validation stages (not in the thesis): the engine against known equations of state
//! (`box_eos`), numerical stability on stiff and extreme cases (`stiff`), and statistical
//! error against run time (`conv`), and the exact energy and angular-momentum books of the
//! walls with the torque balance (`identities`).

use crate::pipeline::AnyStage;

mod box_eos;
mod conv;
mod identities;
mod stiff;

/// The validation stages, in report order (`box_eos` first, `stiff` and `conv` last).
pub static FIRST: &[&dyn AnyStage] = &[&box_eos::BoxEos];

/// The engine checks reported after the thesis chapters.
pub static LAST: &[&dyn AnyStage] = &[&stiff::Stiff, &identities::Identities, &conv::Conv];
