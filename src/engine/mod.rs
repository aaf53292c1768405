//! The event-driven core, generic over the dimension `D` (2 or 3) through nalgebra's
//! `SVector<f64, D>`.
//!
//! Roles are split as in DynamO: [`streaming`] says how a particle moves between events (free
//! flight or constant gravity), [`pair`] what a colliding pair does (rule (2.1), the TC-rule,
//! the thesis's overlap tolerance (3.32)), [`walls`] the single-particle boundaries, [`cells`]
//! the cell grid whose crossings are the global events (or, in dense boxes, [`lists`], the
//! neighbour lists whose rebuilds replace them), and [`queue`] the event scheduler.
//! As in Smallenburg's EDMD each particle holds its own pending event and local clock, and
//! stale events are detected by collision counters instead of being deleted. [`sim::Sim`] ties
//! them together with static dispatch only: no trait objects, and no allocation in the hot
//! path except when a neighbour list outgrows its slots (every list's capacity then doubles).

pub mod cells;
pub mod clock;
pub mod hugepages;
pub mod lists;
pub mod pair;
pub mod queue;
pub mod random;
pub mod records;
pub mod roots;
pub mod sim;
pub mod streaming;
pub mod walls;

pub use sim::{EngineCounters, Observer, Sim};

/// A position or velocity in `D` dimensions.
pub type Vect<const D: usize> = nalgebra::SVector<f64, D>;

/// Heap bytes a vector holds (its capacity), for the engine's memory footprint.
pub(crate) fn vec_bytes<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

/// Hint the cache to fetch the line at `x` (x86_64; a no-op elsewhere). A hint never
/// dereferences, so `x` may be any address.
#[inline(always)]
pub(crate) fn prefetch<T>(x: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch is a hint; it reads nothing and cannot fault.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(x as *const i8)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

/// A 64-bit linear congruential generator (Knuth's MMIX constants) for unit tests that want
/// many reproducible pseudo-random inputs without an RNG dependency: each call returns the
/// next state.
#[cfg(test)]
pub(crate) fn test_lcg(seed: u64) -> impl FnMut() -> u64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        state
    }
}
