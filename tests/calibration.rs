//! Rule 11's calibration, per test kind: a seeded Monte Carlo experiment with the true value on
//! the test's threshold, 20000 trials, each estimate the batch mean of 20 Gaussian batches
//! with its own standard error and 19 degrees of freedom, as the stages' batch means carry.
//! The false "reproduced" and false "not reproduced" rates must each stay at or below the
//! nominal one-sided level alpha/2 = 1 - Phi(2) = 2.28 % plus 3 standard errors of a rate
//! over 20000 trials (0.32 %). At 19 dof a normal 2-sigma threshold would give 2.99 % each
//! way, which the first test shows beyond that bound: the check can fail.
//!
//! Kinds covered here: the single-estimate sign and equivalence tests (`curve::sign`,
//! `curve::matches`) and the family tests `Curve::monotonic`, `Curve::of_sign`,
//! `Curve::non_monotonic` and `Curve::sign_change` on flat curves of 5 points. The location
//! tests (extremum and sign change near a location, plateau, meets, saturates) are not yet
//! calibrated (docs/VERDICTS.md, "Not yet in the code").

use grainflow::analysis::curve::{matches, sign};
use grainflow::analysis::multiplicity::alpha_of;
use grainflow::analysis::trend::Dir;
use grainflow::analysis::{Curve, CurvePt, Estimate, Outcome};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TRIALS: usize = 20_000;
const BATCHES: usize = 20;
const K: f64 = 2.0;

/// A standard normal draw (Box-Muller).
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u: f64 = rng.random_range(f64::EPSILON..1.0);
    let v: f64 = rng.random();
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// The batch mean of `BATCHES` draws of N(mean, 1), with its batch-means error and dof.
fn estimate(rng: &mut ChaCha8Rng, mean: f64) -> Estimate {
    let b: Vec<f64> = (0..BATCHES).map(|_| mean + normal(rng)).collect();
    Estimate::from_batches(&b)
}

/// A curve of 5 points at x = 1..5 whose true values are all 0.
fn flat_curve(rng: &mut ChaCha8Rng) -> Curve {
    let mut c = Curve::new("y", "x");
    for i in 0..5 {
        c.push(CurvePt::new(
            i as f64 + 1.0,
            estimate(rng, 0.0),
            format!("x = {i}"),
        ));
    }
    c
}

/// The rates of (reproduced, not reproduced) over `TRIALS` seeded trials of `trial`.
fn rates(seed: u64, mut trial: impl FnMut(&mut ChaCha8Rng) -> Outcome) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut r, mut nr) = (0usize, 0usize);
    for _ in 0..TRIALS {
        match trial(&mut rng) {
            Outcome::Reproduced => r += 1,
            Outcome::NotReproduced => nr += 1,
            Outcome::Inconclusive => {}
        }
    }
    (r as f64 / TRIALS as f64, nr as f64 / TRIALS as f64)
}

/// The nominal one-sided level plus 3 standard errors of a rate at that level.
fn bound() -> f64 {
    let p = alpha_of(K) / 2.0;
    p + 3.0 * (p * (1.0 - p) / TRIALS as f64).sqrt()
}

fn assert_calibrated(kind: &str, (r, nr): (f64, f64)) {
    let b = bound();
    assert!(r <= b, "{kind}: false reproduced {r:.4} above {b:.4}");
    assert!(nr <= b, "{kind}: false not reproduced {nr:.4} above {b:.4}");
}

/// "positive" with the true value 0: each side errs at the t level; a normal 2-sigma
/// threshold on the same estimates errs beyond the bound (the check has the power to fail).
#[test]
fn the_sign_test_keeps_its_level_at_19_dof() {
    assert_calibrated(
        "sign",
        rates(1, |rng| sign("x", estimate(rng, 0.0), true, K).outcome),
    );
    let (above, _) = rates(1, |rng| {
        let e = estimate(rng, 0.0);
        if e.value > K * e.stderr {
            Outcome::Reproduced
        } else {
            Outcome::Inconclusive
        }
    });
    assert!(
        above > bound(),
        "normal quantiles at 19 dof should err beyond {:.4}: {above:.4}",
        bound()
    );
}

/// "equals 0 within 0.5" with the true value on the band's edge (0.5): its interval must lie
/// inside the band to reproduce, wholly outside to refute.
#[test]
fn the_equivalence_test_keeps_its_level_on_the_band_edge() {
    let tol = 0.5;
    assert_calibrated(
        "matches",
        rates(2, |rng| {
            matches("x", estimate(rng, tol), 0.0, tol, K).outcome
        }),
    );
}

/// A flat curve of 5 points: "rises" is on its threshold (no trend either way); both its
/// false rates stay within the level after the family correction over the 10 pairs.
#[test]
fn the_monotonic_test_keeps_its_level_on_a_flat_curve() {
    assert_calibrated(
        "monotonic",
        rates(3, |rng| {
            let c = flat_curve(rng);
            c.monotonic(Dir::Increasing, K).outcome
        }),
    );
}

/// "positive at every point" with every true value 0: a refutation by any of the 5 points is
/// corrected for them.
#[test]
fn the_sign_at_every_point_keeps_its_level() {
    assert_calibrated(
        "of_sign",
        rates(4, |rng| {
            let c = flat_curve(rng);
            c.of_sign(true, K).outcome
        }),
    );
}

/// "non-monotonic" on a flat curve of 5 points (no interior extremum, no trend): a spurious
/// interior extremum resolved on both sides, corrected for the interior points, stays within
/// the level, and so does a spurious "every step resolved one way".
#[test]
fn the_non_monotonic_test_keeps_its_level_on_a_flat_curve() {
    assert_calibrated(
        "non_monotonic",
        rates(5, |rng| {
            let c = flat_curve(rng);
            c.non_monotonic(K).outcome
        }),
    );
}

/// "changes sign" on a curve that is 0 everywhere: a spurious resolved change of sign stays
/// within the level.
#[test]
fn the_sign_change_test_keeps_its_level_on_a_zero_curve() {
    assert_calibrated(
        "sign_change",
        rates(6, |rng| {
            let c = flat_curve(rng);
            c.sign_change(K).outcome
        }),
    );
}
