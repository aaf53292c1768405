//! Trend tests: turn a curve with error bars into a verdict, significant only beyond `k`
//! combined standard errors ([`monotonic`], [`non_monotonic`], [`extremum`], [`sign_change`],
//! [`above_at_same_x`], [`location_claim`]).

use serde::{Deserialize, Serialize};

use super::multiplicity::normal_equivalent;
use super::{fmt_sig, Estimate, Outcome};

/// A point of a curve: abscissa and measured ordinate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pt {
    /// Abscissa (e.g. Kn); its error is ignored by the trend tests (it only orders points).
    pub x: f64,
    /// Ordinate with its standard error.
    pub y: Estimate,
}

impl Pt {
    /// A point.
    pub fn new(x: f64, y: impl Into<Estimate>) -> Self {
        Pt { x, y: y.into() }
    }
}

/// Significance (in combined standard errors) of y_j - y_i (b - a).
/// Where the difference states degrees of freedom, the normal deviate of the same tail
/// (rule 6, [`normal_equivalent`]), so that comparisons with k are t tests. The one such
/// function: the curve tests use it too.
pub(crate) fn signif(a: Estimate, b: Estimate) -> f64 {
    let d = b.minus(a);
    if d.stderr > 0.0 {
        normal_equivalent(d.value / d.stderr, d.dof)
    } else if d.value == 0.0 {
        0.0
    } else {
        d.value.signum() * f64::INFINITY
    }
}

/// Points sorted by x, non-finite values dropped.
pub(crate) fn sorted(pts: &[Pt]) -> Vec<Pt> {
    let mut p: Vec<Pt> = pts
        .iter()
        .copied()
        .filter(|p| p.x.is_finite() && p.y.value.is_finite() && !p.y.stderr.is_nan())
        .collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x));
    p
}

/// Direction of a trend along x.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Dir {
    /// y rises with x.
    Increasing,
    /// y falls with x.
    Decreasing,
}

impl Dir {
    fn sign(self) -> f64 {
        match self {
            Dir::Increasing => 1.0,
            Dir::Decreasing => -1.0,
        }
    }
}

/// Verdict on "y(x) is monotonic in direction `dir`": not reproduced when some pair of points
/// (x_i < x_j) changes against `dir` by more than `k` combined standard errors; reproduced when
/// none does and some pair changes along `dir` by more than `k` (a net trend); otherwise
/// inconclusive. A reversal smaller than the error bars cannot be excluded.
pub fn monotonic(pts: &[Pt], dir: Dir, k: f64) -> Outcome {
    let p = sorted(pts);
    let (mut along, mut against) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let s = dir.sign() * signif(p[i].y, p[j].y);
            along = along.max(s);
            against = against.max(-s);
        }
    }
    if against > k {
        Outcome::NotReproduced
    } else if along > k {
        Outcome::Reproduced
    } else {
        Outcome::Inconclusive
    }
}

/// Kind of interior extremum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Turn {
    /// Local minimum.
    Min,
    /// Local maximum.
    Max,
}

/// An interior extremum resolved beyond the error bars.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Extremum {
    /// Minimum or maximum.
    pub kind: Turn,
    /// Position (x of the extreme point).
    pub x: f64,
    /// Value there.
    pub y: Estimate,
    /// Significance of the weaker side: the smaller of the largest rise (for a minimum) to its
    /// left and to its right, in combined standard errors.
    pub significance: f64,
}

/// The most significant interior extremum of `kind`: for each interior point m, the largest
/// significance of a point on its left being above it (for a minimum; below it for a maximum)
/// and the same on its right; the point whose weaker side is strongest. Returned only when
/// that weaker side exceeds `k` standard errors.
pub fn extremum(pts: &[Pt], kind: Turn, k: f64) -> Option<Extremum> {
    let p = sorted(pts);
    let s = match kind {
        Turn::Min => 1.0,
        Turn::Max => -1.0,
    };
    let mut best: Option<Extremum> = None;
    for m in 1..p.len().saturating_sub(1) {
        let side = |r: &mut dyn Iterator<Item = &Pt>| {
            r.map(|q| s * signif(p[m].y, q.y))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let left = side(&mut p[..m].iter());
        let right = side(&mut p[m + 1..].iter());
        let weaker = left.min(right);
        if weaker > k && best.is_none_or(|b| weaker > b.significance) {
            best = Some(Extremum {
                kind,
                x: p[m].x,
                y: p[m].y,
                significance: weaker,
            });
        }
    }
    best
}

/// Whether every consecutive step is significant (beyond `k`) in one common direction.
pub(crate) fn strictly_monotonic(p: &[Pt], k: f64) -> bool {
    let steps: Vec<f64> = p.windows(2).map(|w| signif(w[0].y, w[1].y)).collect();
    p.len() >= 2 && (steps.iter().all(|&s| s > k) || steps.iter().all(|&s| s < -k))
}

/// Verdict on "y(x) has an interior extremum of `kind`": reproduced when [`extremum`] finds
/// one; not reproduced when every consecutive step is significant in one direction (the
/// sampled curve is resolved as monotonic); otherwise inconclusive.
pub fn extremum_claim(pts: &[Pt], kind: Turn, k: f64) -> Outcome {
    if extremum(pts, kind, k).is_some() {
        Outcome::Reproduced
    } else if strictly_monotonic(&sorted(pts), k) {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    }
}

/// Verdict on "y(x) is non-monotonic": reproduced when a significant interior minimum or
/// maximum exists, not reproduced when every consecutive step is significant in one
/// direction, otherwise inconclusive.
pub fn non_monotonic(pts: &[Pt], k: f64) -> Outcome {
    let p = sorted(pts);
    if extremum(&p, Turn::Min, k).is_some() || extremum(&p, Turn::Max, k).is_some() {
        Outcome::Reproduced
    } else if strictly_monotonic(&p, k) {
        Outcome::NotReproduced
    } else {
        Outcome::Inconclusive
    }
}

/// Verdict on "y(x) changes sign": reproduced when one point is above zero and another below
/// zero, each beyond `k` standard errors; not reproduced when every point is beyond `k` on the
/// same side; otherwise inconclusive. Also returns the crossing, linearly interpolated in
/// log x (x > 0) or x between the last resolved point of one sign and the first of the other
/// (None unless reproduced).
pub fn sign_change(pts: &[Pt], k: f64) -> (Outcome, Option<f64>) {
    let p = sorted(pts);
    let sign = |q: &Pt| {
        let z = signif(Estimate::new(0.0, 0.0), q.y);
        if z > k {
            1
        } else if z < -k {
            -1
        } else {
            0
        }
    };
    let signs: Vec<i32> = p.iter().map(sign).collect();
    let resolved: Vec<(usize, i32)> = signs
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, s)| *s != 0)
        .collect();
    if let Some(w) = resolved.windows(2).find(|w| w[0].1 != w[1].1) {
        let (a, b) = (p[w[0].0], p[w[1].0]);
        let log = a.x > 0.0 && b.x > 0.0;
        let (xa, xb) = if log {
            (a.x.ln(), b.x.ln())
        } else {
            (a.x, b.x)
        };
        let f = a.y.value / (a.y.value - b.y.value);
        let x = xa + f * (xb - xa);
        return (Outcome::Reproduced, Some(if log { x.exp() } else { x }));
    }
    if !p.is_empty() && (signs.iter().all(|&s| s == 1) || signs.iter().all(|&s| s == -1)) {
        (Outcome::NotReproduced, None)
    } else {
        (Outcome::Inconclusive, None)
    }
}

/// y at `x` by linear interpolation in log x between the two bracketing points (errors
/// interpolated the same way); None outside the sampled range.
pub fn interp_log(pts: &[Pt], x: f64) -> Option<Estimate> {
    let p = sorted(pts);
    let w = p.windows(2).find(|w| w[0].x <= x && x <= w[1].x)?;
    let f = if w[1].x > w[0].x {
        (x.ln() - w[0].x.ln()) / (w[1].x.ln() - w[0].x.ln())
    } else {
        0.0
    };
    Some(Estimate::new(
        w[0].y.value + f * (w[1].y.value - w[0].y.value),
        w[0].y.stderr + f * (w[1].y.stderr - w[0].y.stderr),
    ))
}

/// Verdict on "curve `a` lies above curve `b` at the same x": at every point of `b` inside the
/// range of `a`, `a` is interpolated ([`interp_log`]) and a - b tested. Reproduced when every
/// difference is positive beyond `k`, not reproduced when any is negative beyond `k`,
/// otherwise (or with no overlap) inconclusive. Returns the differences (x, a - b) too.
pub fn above_at_same_x(a: &[Pt], b: &[Pt], k: f64) -> (Outcome, Vec<(f64, Estimate)>) {
    let diffs: Vec<(f64, Estimate)> = sorted(b)
        .iter()
        .filter_map(|q| interp_log(a, q.x).map(|ya| (q.x, ya.minus(q.y))))
        .collect();
    let outcome = Outcome::all_of(diffs.iter().map(|(_, d)| d.sign_test(true, k)));
    (outcome, diffs)
}

/// Verdict on "the extremum lies near `target`": reproduced when a significant extremum
/// exists within a factor `factor` of `target` (in x), not reproduced when it exists but lies
/// outside, inconclusive when none is resolved.
pub fn location_claim(found: Option<Extremum>, target: f64, factor: f64) -> Outcome {
    match found {
        None => Outcome::Inconclusive,
        Some(e) if e.x >= target / factor && e.x <= target * factor => Outcome::Reproduced,
        Some(_) => Outcome::NotReproduced,
    }
}

/// `x: y ± e` list of a curve for verdict details (4 significant figures).
pub fn fmt_curve(pts: &[Pt]) -> String {
    sorted(pts)
        .iter()
        .map(|p| format!("{}: {}", fmt_sig(p.x, 3), p.y))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64, f64)]) -> Vec<Pt> {
        v.iter()
            .map(|&(x, y, e)| Pt::new(x, Estimate::new(y, e)))
            .collect()
    }

    #[test]
    fn monotonic_needs_a_resolved_net_trend_and_no_resolved_reversal() {
        let down = pts(&[(1.0, 3.0, 0.1), (2.0, 2.0, 0.1), (3.0, 1.9, 0.1)]);
        assert_eq!(monotonic(&down, Dir::Decreasing, 2.0), Outcome::Reproduced);
        assert_eq!(
            monotonic(&down, Dir::Increasing, 2.0),
            Outcome::NotReproduced
        );
        let flat = pts(&[(1.0, 1.0, 0.5), (2.0, 1.2, 0.5)]);
        assert_eq!(
            monotonic(&flat, Dir::Decreasing, 2.0),
            Outcome::Inconclusive
        );
    }

    #[test]
    fn extrema_and_non_monotonicity_need_both_sides_resolved() {
        let dip = pts(&[(0.01, 2.0, 0.1), (0.1, 1.0, 0.1), (1.0, 1.8, 0.1)]);
        let e = extremum(&dip, Turn::Min, 2.0).unwrap();
        assert_eq!(e.x, 0.1);
        assert_eq!(non_monotonic(&dip, 2.0), Outcome::Reproduced);
        assert_eq!(location_claim(Some(e), 0.05, 3.0), Outcome::Reproduced);
        assert_eq!(location_claim(Some(e), 2.5, 3.0), Outcome::NotReproduced);
        // One side within the errors: no resolved minimum, not resolved as monotonic either.
        let shallow = pts(&[(0.01, 1.1, 0.1), (0.1, 1.0, 0.1), (1.0, 1.8, 0.1)]);
        assert!(extremum(&shallow, Turn::Min, 2.0).is_none());
        assert_eq!(non_monotonic(&shallow, 2.0), Outcome::Inconclusive);
        let steep = pts(&[(0.01, 3.0, 0.1), (0.1, 2.0, 0.1), (1.0, 1.0, 0.1)]);
        assert_eq!(non_monotonic(&steep, 2.0), Outcome::NotReproduced);
        assert_eq!(
            extremum_claim(&steep, Turn::Max, 2.0),
            Outcome::NotReproduced
        );
    }

    #[test]
    fn curves_compare_at_the_same_x_by_log_interpolation() {
        let a = pts(&[(0.01, 2.0, 0.1), (1.0, 1.0, 0.1)]);
        assert!((interp_log(&a, 0.1).unwrap().value - 1.5).abs() < 1e-12);
        assert!(interp_log(&a, 2.0).is_none());
        let below = pts(&[(0.1, 1.0, 0.1), (5.0, 9.0, 0.1)]);
        let (o, d) = above_at_same_x(&a, &below, 2.0);
        assert_eq!((o, d.len()), (Outcome::Reproduced, 1));
        let above = pts(&[(0.1, 2.5, 0.1)]);
        assert_eq!(above_at_same_x(&a, &above, 2.0).0, Outcome::NotReproduced);
    }

    #[test]
    fn sign_change_interpolates_the_crossing_in_log_x() {
        let p = pts(&[(0.01, -1.0, 0.1), (0.1, -0.5, 0.1), (1.0, 0.5, 0.1)]);
        let (o, x) = sign_change(&p, 2.0);
        assert_eq!(o, Outcome::Reproduced);
        assert!((x.unwrap() - 0.1f64.sqrt()).abs() < 1e-12);
        let neg = pts(&[(0.01, -1.0, 0.1), (1.0, -0.5, 0.1)]);
        assert_eq!(sign_change(&neg, 2.0).0, Outcome::NotReproduced);
        let unclear = pts(&[(0.01, -1.0, 0.1), (1.0, 0.1, 0.1)]);
        assert_eq!(sign_change(&unclear, 2.0).0, Outcome::Inconclusive);
    }
}
