//! Every registered stage, in report order: the validation of the engine, then the thesis's
//! chapters, then the engine's stiff-case and convergence checks.

use std::sync::LazyLock;

use crate::pipeline::AnyStage;
use crate::thesis::{ch2, ch3, ch4, ch5, validation};

/// Every stage, in report order.
pub static REGISTRY: LazyLock<Vec<&'static dyn AnyStage>> = LazyLock::new(|| {
    [
        validation::FIRST,
        ch2::STAGES,
        ch3::STAGES,
        ch4::STAGES,
        ch5::STAGES,
        validation::LAST,
    ]
    .concat()
});

/// Every stage id, in report order.
pub fn ids() -> Vec<&'static str> {
    REGISTRY.iter().map(|s| s.id()).collect()
}

/// Look a stage up by id.
pub fn find(id: &str) -> Option<&'static dyn AnyStage> {
    REGISTRY.iter().copied().find(|s| s.id() == id)
}
