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
//! `Curve::non_monotonic` and `Curve::sign_change` on flat curves of 5 points; the location
//! tests `Curve::extremum_near`, `Curve::sign_change_near` and
//! `Curve::directed_sign_change_near` on the existence of their feature (a curve flat or zero
//! throughout, and one whose feature vanishes at a single point: a fall or a sign of zero) and
//! on its location (the feature on the window's edge, and for extrema just beyond it and
//! midway to the next point); `Curve::plateau_near` on a straight line in ln x; `Curve::meets`
//! with the far difference on its band's edge; `Curve::departs_from` with points on the band's
//! edge; `curve::among_top` with a tie at the r-th place; and `Curve::saturates`, never
//! refuted, and on a curve that keeps rising by steps on its threshold.
//!
//! Six of these were miscalibrated until 2026-12-24, and their tests record the rates the old
//! criteria gave: the location of an extremum (a grid point, without an error) and of a sign
//! change (interpolated, without an error) on the window's edge; `plateau_near`, whose margins
//! between neighbouring steps left out the point the two steps share; `meets`, whose band edge
//! left out its own error; and the false "reproduced" of `saturates`, which took the absence
//! of a resolved change for a plateau.

use grainflow::analysis::curve::{among_top, matches, sign};
use grainflow::analysis::multiplicity::alpha_of;
use grainflow::analysis::trend::{Dir, Turn};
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

fn assert_calibrated(kind: &str, rates: (f64, f64)) {
    assert_all_calibrated(&[(kind.to_string(), rates)]);
}

/// [`assert_calibrated`] over several configurations, each labelled: every one's rates are
/// printed first (shown with `--nocapture`), so that a failure still reports them all.
fn assert_all_calibrated(results: &[(String, (f64, f64))]) {
    let b = bound();
    for (kind, (r, nr)) in results {
        println!("{kind}: false reproduced {r:.4}, false not reproduced {nr:.4} (bound {b:.4})");
    }
    for (kind, (r, nr)) in results {
        assert!(*r <= b, "{kind}: false reproduced {r:.4} above {b:.4}");
        assert!(
            *nr <= b,
            "{kind}: false not reproduced {nr:.4} above {b:.4}"
        );
    }
}

/// Single rates (kind, which verdict, rate) at or below the bound, for configurations where
/// only one of the two verdicts is wrong; printed first, as in [`assert_all_calibrated`].
fn assert_rates(results: &[(&str, &str, f64)]) {
    let b = bound();
    for (kind, what, rate) in results {
        println!("{kind}: {what} {rate:.4} (bound {b:.4})");
    }
    for (kind, what, rate) in results {
        assert!(*rate <= b, "{kind}: {what} {rate:.4} above {b:.4}");
    }
}

/// The true standard error of one estimate (the mean of `BATCHES` unit-variance batches).
fn sigma() -> f64 {
    1.0 / (BATCHES as f64).sqrt()
}

/// The true standard error of a difference of two independent estimates.
fn sigma_diff() -> f64 {
    sigma() * 2f64.sqrt()
}

/// Log-spaced abscissae target x factor^j for j = -below..=above, built from the target by
/// repeated division and multiplication so that target / factor and target x factor are the
/// window's edges to the bit (the tests compare x with them exactly).
fn log_grid(target: f64, factor: f64, below: usize, above: usize) -> Vec<f64> {
    let mut xs = vec![target];
    for _ in 0..below {
        xs.push(xs[xs.len() - 1] / factor);
    }
    xs.reverse();
    for _ in 0..above {
        xs.push(xs[xs.len() - 1] * factor);
    }
    xs
}

/// A curve with a point at each of `xs` whose true value is the matching one of `means`,
/// each an independent estimate; point i is placed `p{i}` (two such curves pair by place).
fn curve_through(rng: &mut ChaCha8Rng, xs: &[f64], means: &[f64]) -> Curve {
    let mut c = Curve::new("y", "x");
    for (i, (&x, &m)) in xs.iter().zip(means).enumerate() {
        c.push(CurvePt::new(x, estimate(rng, m), format!("p{i}")));
    }
    c
}

/// `n` independent estimates with true values `means`, named `o{i}`.
fn competitors(rng: &mut ChaCha8Rng, means: &[f64]) -> Vec<(String, Estimate)> {
    means
        .iter()
        .enumerate()
        .map(|(i, &m)| (format!("o{i}"), estimate(rng, m)))
        .collect()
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

/// "A maximum near x = 1 within a factor", existence of the feature:
/// * flat (7 points x = 3^-3..3^3, window factor 9, so the window [1/9, 9] holds every
///   interior point and any resolved maximum reproduces: the worst case for a spurious one):
///   a spurious maximum needs a fall beyond k_m (corrected for the 5 interior points) on both
///   sides of one point, and a spurious "missing feature" every one of the 6 steps resolved
///   one way;
/// * a vanishing fall (5 points x = 3^-2..3^2, window factor 3): the true curve rises by 10
///   sigma of a difference per step up to the window's upper edge x = 3 and is flat from
///   there to x = 9, the boundary between a maximum at the edge and none. "Not reproduced"
///   (the missing feature) needs the flat step resolved as a rise beyond k while the others
///   are: the nominal level itself (measured 2.4 %); "reproduced" needs it resolved as a fall
///   beyond k_m (measured 0.8 %).
///
/// Every step of the refutation must hold (intersection-union), so it uses k itself. The
/// location of a resolved maximum is another question (the next test).
#[test]
fn the_extremum_near_test_keeps_its_level_on_its_feature() {
    let flat_x = log_grid(1.0, 3.0, 3, 3);
    assert_calibrated(
        "extremum_near, flat",
        rates(7, |rng| {
            let c = curve_through(rng, &flat_x, &[0.0; 7]);
            c.extremum_near(Turn::Max, 1.0, 9.0, K).outcome
        }),
    );
    let xs = log_grid(1.0, 3.0, 2, 2);
    let rise: Vec<f64> = [0.0, 10.0, 20.0, 30.0, 30.0]
        .iter()
        .map(|v| v * sigma_diff())
        .collect();
    assert_calibrated(
        "extremum_near, a vanishing fall at the window's edge",
        rates(8, |rng| {
            let c = curve_through(rng, &xs, &rise);
            c.extremum_near(Turn::Max, 1.0, 3.0, K).outcome
        }),
    );
}

/// "A maximum near x = 1 within a factor 3", location of the feature. The most significant
/// resolved maximum is located by the parabola (in ln x) through it and its neighbours, whose
/// slope at each window edge is linear in the three ordinates: an exact t test of which side
/// of the edge its vertex lies. On 7 or 8 points x = 3^j, each rate the worst over heights
/// 0.5 to 4 sigma of a difference per grid step (measured 2026-12-24):
/// * a symmetric tent peaked on the window's upper edge x = 3 (j = -2..4), falls of 1.25
///   sigma of a difference per step: false "not reproduced" 1.1 % (2.2 % at 4 sigma);
/// * the tent peaked at the first point beyond it, x = 9 (j = -1..5): false "reproduced"
///   0.04 % (at most 0.13 %);
/// * peaked midway between the two (8 points j = -2..5; its true location 5.2 is outside):
///   false "reproduced" 0.3 % (at most 0.5 %);
/// * a parabola in ln x peaked on the edge x = 3 (1 sigma of a difference at one step from
///   it), where the vertex's side is the threshold both ways: 2.3 % false "reproduced" and
///   2.25 % false "not reproduced", the nominal level.
///
/// Before 2026-12-24 the location was the grid point itself, without an error: 7.1 % false
/// "not reproduced" on the edge, 7.4 % false "reproduced" just beyond it, 46 % midway.
#[test]
fn the_extremum_near_test_locates_a_peak_on_the_window_edge() {
    let tent: Vec<f64> = (0..7)
        .map(|i| -1.25 * sigma_diff() * (i as f64 - 3.0).abs())
        .collect();
    let inside = log_grid(1.0, 3.0, 2, 4);
    let (_, nr) = rates(9, |rng| {
        let c = curve_through(rng, &inside, &tent);
        c.extremum_near(Turn::Max, 1.0, 3.0, K).outcome
    });
    let outside = log_grid(1.0, 3.0, 1, 5);
    let (r, _) = rates(10, |rng| {
        let c = curve_through(rng, &outside, &tent);
        c.extremum_near(Turn::Max, 1.0, 3.0, K).outcome
    });
    let between = log_grid(1.0, 3.0, 2, 5);
    let split: Vec<f64> = (0..8)
        .map(|i| -1.25 * sigma_diff() * (i as f64 - 3.5).abs())
        .collect();
    let (r_between, _) = rates(28, |rng| {
        let c = curve_through(rng, &between, &split);
        c.extremum_near(Turn::Max, 1.0, 3.0, K).outcome
    });
    let parabola: Vec<f64> = inside
        .iter()
        .map(|x| {
            let u = x.ln() / 3f64.ln() - 1.0;
            -sigma_diff() * u * u
        })
        .collect();
    let on_edge = rates(30, |rng| {
        let c = curve_through(rng, &inside, &parabola);
        c.extremum_near(Turn::Max, 1.0, 3.0, K).outcome
    });
    assert_rates(&[
        (
            "extremum_near, peak on the edge",
            "false not reproduced",
            nr,
        ),
        ("extremum_near, peak beyond the edge", "false reproduced", r),
        (
            "extremum_near, peak between the edge and the next point",
            "false reproduced",
            r_between,
        ),
    ]);
    assert_calibrated("extremum_near, a parabola peaked on the edge", on_edge);
}

/// "A plateau near x = 1 within a factor 3" on a true straight line in ln x (10 sigma of a
/// difference per grid step): every step has the same slope, so the window is neither
/// flatter than the sides (the threshold of "reproduced", which needs a side step steeper than
/// every window step beyond k on both sides) nor steeper than either (the threshold of "not
/// reproduced", which needs every step of one side less steep than some window step beyond
/// k_m, corrected for the comparisons). On 5 points x = 3^-2..3^2 (2 window steps, 1 on each
/// side): measured 0 % false "reproduced" and 2.15 % false "not reproduced". Each margin
/// |s_o| - |s_i| is one linear combination of the points, so neighbouring steps that share a
/// point carry its covariance (their difference's error is sqrt(3/2) times the two slopes' in
/// quadrature) and the margin keeps its degrees of freedom. Before 2026-12-24 it did not:
/// 0.05 % and 5.2 %.
#[test]
fn the_plateau_test_keeps_its_level_on_a_straight_line() {
    let xs = log_grid(1.0, 3.0, 2, 2);
    let line: Vec<f64> = xs
        .iter()
        .map(|x| 10.0 * sigma_diff() * x.ln() / 3f64.ln())
        .collect();
    assert_calibrated(
        "plateau_near, straight line",
        rates(11, |rng| {
            let c = curve_through(rng, &xs, &line);
            c.plateau_near(1.0, 3.0, K).outcome
        }),
    );
}

/// "Changes sign near x = 1 within a factor 3" on 5 points x = 3^-2..3^2 (the window and the
/// point just outside it on each side), existence of the feature:
/// * zero everywhere: a spurious change needs one point above zero and one below, each beyond
///   k_m (corrected for the 5 points); a spurious "missing feature" every point beyond k on
///   one side;
/// * touching zero: 10 sigma above zero except 0 at x = 1, the boundary between a change of
///   sign there and none. "Not reproduced" needs that point resolved above zero beyond k, all
///   points being needed (intersection-union: k itself), the nominal level (measured 2.3 %);
///   "reproduced" needs it below zero beyond k_m (measured 0.5 %).
#[test]
fn the_sign_change_near_test_keeps_its_level_on_its_feature() {
    let xs = log_grid(1.0, 3.0, 2, 2);
    assert_calibrated(
        "sign_change_near, zero",
        rates(12, |rng| {
            let c = curve_through(rng, &xs, &[0.0; 5]);
            c.sign_change_near(1.0, 3.0, K).outcome
        }),
    );
    let touch: Vec<f64> = [10.0, 10.0, 0.0, 10.0, 10.0]
        .iter()
        .map(|v| v * sigma())
        .collect();
    assert_calibrated(
        "sign_change_near, touching zero",
        rates(13, |rng| {
            let c = curve_through(rng, &xs, &touch);
            c.sign_change_near(1.0, 3.0, K).outcome
        }),
    );
}

/// "Changes sign near x = 1 within a factor 3", location of the feature: the true curve is a
/// straight line in ln x (10 sigma per grid step, 7 points x = 3^-3..3^3) through zero at the
/// window's upper edge x = 3, so the crossing is on the threshold from both sides, as the true
/// value of `matches` is on its band's edge. The crossing is located between the consecutive
/// resolved points of opposite sign bounding it: reproduced only when both lie in the window,
/// refuted only when both lie beyond one edge. Measured 0.46 % false "reproduced" and 0.40 %
/// false "not reproduced". Before 2026-12-24 the crossing interpolated between them, without
/// an error, decided: 49.6 % and 50.4 %.
#[test]
fn the_sign_change_near_test_locates_a_crossing_on_the_window_edge() {
    let xs = log_grid(1.0, 3.0, 3, 3);
    let line: Vec<f64> = xs
        .iter()
        .map(|x| 10.0 * sigma() * (x.ln() - 3f64.ln()) / 3f64.ln())
        .collect();
    assert_calibrated(
        "sign_change_near, crossing on the edge",
        rates(14, |rng| {
            let c = curve_through(rng, &xs, &line);
            c.sign_change_near(1.0, 3.0, K).outcome
        }),
    );
}

/// "Changes sign from negative to positive near x = 1 within a factor 3" on 5 points
/// x = 3^-2..3^2, existence of the feature:
/// * zero everywhere: a spurious change needs consecutive resolved points, negative then
///   positive, each beyond k_m (corrected for the 5 points); a spurious "missing feature"
///   every point of the window beyond k with none changing sign that way;
/// * touching zero from below: 10 sigma below zero except 0 at x = 1, the boundary between a
///   change that way there and none. "Not reproduced" needs that point resolved below zero
///   beyond k (the nominal level, measured 2.3 %); "reproduced" needs it above zero beyond
///   k_m (measured 0.4 %).
#[test]
fn the_directed_sign_change_near_test_keeps_its_level_on_its_feature() {
    let xs = log_grid(1.0, 3.0, 2, 2);
    assert_calibrated(
        "directed_sign_change_near, zero",
        rates(15, |rng| {
            let c = curve_through(rng, &xs, &[0.0; 5]);
            c.directed_sign_change_near(Dir::Increasing, 1.0, 3.0, K)
                .outcome
        }),
    );
    let touch: Vec<f64> = [-10.0, -10.0, 0.0, -10.0, -10.0]
        .iter()
        .map(|v| v * sigma())
        .collect();
    assert_calibrated(
        "directed_sign_change_near, touching zero from below",
        rates(16, |rng| {
            let c = curve_through(rng, &xs, &touch);
            c.directed_sign_change_near(Dir::Increasing, 1.0, 3.0, K)
                .outcome
        }),
    );
}

/// "Changes sign from negative to positive near x = 1 within a factor 3", location of the
/// feature: a rising straight line in ln x (10 sigma per grid step, 7 points x = 3^-3..3^3)
/// through zero at the window's upper edge x = 3, on the threshold from both sides. Located by
/// the resolved points bounding it, as `sign_change_near`: measured 0.33 % false "reproduced"
/// and 0.41 % false "not reproduced" (49.0 % and 51.0 % before 2026-12-24, from the
/// interpolated crossing).
#[test]
fn the_directed_sign_change_near_test_locates_a_crossing_on_the_window_edge() {
    let xs = log_grid(1.0, 3.0, 3, 3);
    let line: Vec<f64> = xs
        .iter()
        .map(|x| 10.0 * sigma() * (x.ln() - 3f64.ln()) / 3f64.ln())
        .collect();
    assert_calibrated(
        "directed_sign_change_near, crossing on the edge",
        rates(17, |rng| {
            let c = curve_through(rng, &xs, &line);
            c.directed_sign_change_near(Dir::Increasing, 1.0, 3.0, K)
                .outcome
        }),
    );
}

/// "The curves meet at large x": two curves of 2 points paired by place, their true
/// difference 20 sigma (of a difference) at the smallest x, so the gap is resolved, and
/// exactly fraction x 20 sigma at the largest: on the band's edge. The band edge fraction x
/// |low difference| is itself an estimate: the test takes the margins edge -+ far difference,
/// each with both errors (Welch dof), and needs both above zero beyond k to reproduce, one
/// below beyond k to refute. At the thesis's fraction 0.25 (fig2_15) measured 2.23 % false
/// "reproduced" and 2.23 % false "not reproduced"; at 0.5, 2.29 % and 2.13 %. Before
/// 2026-12-24 the edge's error was left out: 2.62 % and 2.52 %, and 3.60 % and 3.45 %.
#[test]
fn the_meets_test_keeps_its_level_on_the_band_edge() {
    let xs = [0.1, 1.0];
    let gap = 20.0 * sigma_diff();
    let results: Vec<(String, (f64, f64))> = [(18, 0.25), (19, 0.5)]
        .into_iter()
        .map(|(seed, fraction)| {
            let measured = rates(seed, |rng| {
                let a = curve_through(rng, &xs, &[gap, fraction * gap]);
                let b = curve_through(rng, &xs, &[0.0, 0.0]);
                a.meets(&b, 0.5, fraction, K).outcome
            });
            (format!("meets, fraction {fraction}"), measured)
        })
        .collect();
    assert_all_calibrated(&results);
}

/// "Departs from the reference 10 beyond a band of 0.3" (the thesis's band) on 5 points: each
/// point counts outside when its k_m-sigma interval (k corrected for the 5 points) lies wholly
/// outside 10 x (1 +- 0.3), inside when wholly inside, and the majority (3) decides:
/// * every point on the band's upper edge 13: a spurious majority either way;
/// * 2 points far outside (13 + 20 sigma) and 3 on the edge: the thesis is false at its
///   boundary (most points not outside) and one edge point counted outside makes the false
///   "reproduced", the worst case for it;
/// * 2 points inside (at 10, resolved inside) and 3 on the edge: one edge point counted
///   inside makes the false "not reproduced", its worst case.
///
/// Each edge point is counted outside (or inside) at the corrected level alpha / (2 x 5), so
/// 3 of them stay within alpha / 2.
#[test]
fn the_departure_test_keeps_its_level_on_the_band_edge() {
    let xs = log_grid(1.0, 3.0, 2, 2);
    let (reference, band) = (10.0, 0.3);
    let edge = reference * (1.0 + band);
    let far = edge + 20.0 * sigma();
    let results = [
        (20, "every point on the edge", [edge; 5]),
        (21, "2 outside, 3 on the edge", [far, far, edge, edge, edge]),
        (
            22,
            "2 inside, 3 on the edge",
            [reference, reference, edge, edge, edge],
        ),
    ]
    .map(|(seed, what, means)| {
        let measured = rates(seed, |rng| {
            let c = curve_through(rng, &xs, &means);
            c.departs_from("ten", |_| reference, band, K).outcome
        });
        (format!("departs_from, {what}"), measured)
    });
    assert_all_calibrated(&results);
}

/// "a is among the 2 largest of itself and 6 others", with a tied with the second largest
/// other (true values equal), the largest other 20 sigma above:
/// * the 4 others left far below (20 sigma): "reproduced" needs the tied one resolved below a
///   beyond k (every other comparison must hold: no correction), the nominal level itself, the
///   worst case for it (more ties would each have to be resolved below);
/// * the 4 others tied with a as well: "not reproduced" needs one of the 5 tied ones resolved
///   above a beyond k_m (corrected for the 6 others), the worst case for it (every tie adds a
///   chance).
#[test]
fn the_among_top_test_keeps_its_level_on_a_tie() {
    let far = 20.0 * sigma();
    let results = [
        (23, "one tie", [far, 0.0, -far, -far, -far, -far]),
        (24, "the rest tied", [far, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ]
    .map(|(seed, what, means)| {
        let measured = rates(seed, |rng| {
            let a = estimate(rng, 0.0);
            let others = competitors(rng, &means);
            among_top("a", a, &others, 2, K).outcome
        });
        (format!("among_top, {what}"), measured)
    });
    assert_all_calibrated(&results);
}

/// "y saturates" is never refuted (a claimed plateau without a location may lie beyond the
/// sampled range): its false "not reproduced" is exactly 0, on a true curve that rises by 10
/// sigma of a difference per step and then is flat over its last 3 points (5 points; there
/// "reproduced" is right, measured 98 %) and on one that keeps rising by k sigma per step.
#[test]
fn the_saturation_test_is_never_refuted() {
    let xs = log_grid(1.0, 3.0, 2, 2);
    let rise_then_flat: Vec<f64> = [0.0, 10.0, 20.0, 20.0, 20.0]
        .iter()
        .map(|v| v * sigma_diff())
        .collect();
    let rising: Vec<f64> = (0..5).map(|i| i as f64 * K * sigma_diff()).collect();
    for (seed, what, means) in [
        (25, "rise then flat", rise_then_flat),
        (26, "keeps rising", rising),
    ] {
        let (r, nr) = rates(seed, |rng| {
            curve_through(rng, &xs, &means).saturates(K).outcome
        });
        println!("saturates, {what}: reproduced {r:.4}, not reproduced {nr:.4}");
        assert!(nr == 0.0, "saturates, {what}: refuted in {nr:.4} of trials");
    }
}

/// "y saturates" on a true curve that keeps rising (5 points), every step exactly k sigma of
/// a difference: the threshold at which a later point "agrees within k" with the plateau's
/// start. Agreement alone is the absence of a resolved change, so a start also needs the curve
/// flatter from it to the last point than from the first point to it, resolved beyond k
/// corrected for the candidate starts. Measured 1.23 % false "reproduced"; before 2026-12-24,
/// without the flattening, 52.9 %.
#[test]
fn the_saturation_test_keeps_its_level_on_a_curve_that_keeps_rising() {
    let xs = log_grid(1.0, 3.0, 2, 2);
    let rising: Vec<f64> = (0..5).map(|i| i as f64 * K * sigma_diff()).collect();
    let (r, _) = rates(27, |rng| {
        curve_through(rng, &xs, &rising).saturates(K).outcome
    });
    assert_rates(&[("saturates, keeps rising", "false reproduced", r)]);
}
