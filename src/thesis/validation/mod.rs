//! Validation stages (not in the thesis): the engine against known equations of state
//! (`box_eos`), numerical stability on stiff and extreme cases (`stiff`), the exact energy and
//! angular-momentum books of the walls with the torque balance (`identities`), independent
//! seeds against batch-means errors (`seeds`), and statistical error against run time
//! (`conv`). The box runs are built in [`boxes`], shared by `box_eos` and `seeds`; the seed replicas'
//! systems and metrics in [`replicas`], shared by `seeds` and `conv`.

use crate::pipeline::AnyStage;

pub mod boxes;
pub mod replicas;

mod box_eos;
mod conv;
mod identities;
mod seeds;
mod stiff;

/// The validation stages, in report order (`box_eos` first, `stiff`, `seeds` and `conv`
/// last).
pub static FIRST: &[&dyn AnyStage] = &[&box_eos::BoxEos];

/// The engine checks reported after the thesis chapters.
pub static LAST: &[&dyn AnyStage] = &[
    &stiff::Stiff,
    &identities::Identities,
    &seeds::Seeds,
    &conv::Conv,
];
