//! Reachability (rule 11): can a recorded trend test reach both verdicts? Each [`Spec`] is
//! replayed three times on constructed ordinates, its abscissae, errors and degrees of freedom
//! kept: far inside what the test asks (expected reproduced), far outside it (expected not
//! reproduced) and on its threshold (inconclusive where the test admits it). "Far" is
//! [`FAR`] times the curve's largest standard error, beyond any family-corrected quantile, so
//! the replays test the part's design (its grid, window, band and thresholds), not its data.
//! A part whose tests cannot reach one of the two verdicts on any profile is a defect of the
//! criterion, not a finding about the thesis.

use serde::{Deserialize, Serialize};

use super::exact::ExactRule;
use super::spec::{Join, Kind, Spec};
use super::trend::{Dir, Turn};
use super::vortex_count::VortexRule;
use super::Outcome;

/// "Far" in standard errors: beyond any threshold a test applies (k_family stays below 10 for
/// the largest families, thousands of points).
pub const FAR: f64 = 1000.0;

/// Where the constructed ordinates lie relative to what the test asks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// Far inside: the feature, sign or band the test asks for, resolved.
    Inside,
    /// Far outside: its opposite, resolved.
    Outside,
    /// On the threshold: a flat curve, an estimate on the band's edge.
    OnThreshold,
}

/// The outcomes of the three replays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Reach {
    /// Far inside.
    pub inside: Outcome,
    /// Far outside.
    pub outside: Outcome,
    /// On the threshold.
    pub on: Outcome,
}

/// What a spec can reach.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Reachability {
    /// Both reproduced and not reproduced.
    Both,
    /// Never reproduced.
    NeverReproduced,
    /// Never not reproduced.
    NeverRefuted,
    /// Inconclusive whatever the ordinates, because the profile's grid does not reach the
    /// feature's location (rule 2): decided on another profile's grid, not a defect here.
    OutOfRange,
    /// Inconclusive whatever the ordinates, for a reason of the test's design.
    Neither,
}

impl Reach {
    fn all(&self) -> [Outcome; 3] {
        [self.inside, self.outside, self.on]
    }

    /// Some replay is reproduced.
    pub fn reproducible(&self) -> bool {
        self.all().contains(&Outcome::Reproduced)
    }

    /// Some replay is not reproduced.
    pub fn refutable(&self) -> bool {
        self.all().contains(&Outcome::NotReproduced)
    }

    /// What the three replays reach; `out_of_range` when some replay was inconclusive because
    /// the grid misses the feature's location.
    pub fn reachability(&self, out_of_range: bool) -> Reachability {
        match (self.reproducible(), self.refutable()) {
            (true, true) => Reachability::Both,
            _ if out_of_range => Reachability::OutOfRange,
            (false, false) => Reachability::Neither,
            (true, false) => Reachability::NeverRefuted,
            (false, true) => Reachability::NeverReproduced,
        }
    }
}

impl std::fmt::Display for Reachability {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Reachability::Both => "reaches both verdicts",
            Reachability::NeverReproduced => "can never be reproduced",
            Reachability::NeverRefuted => "can never be refuted",
            Reachability::OutOfRange => "out of range at this profile's grid",
            Reachability::Neither => "can reach neither verdict",
        })
    }
}

/// The largest finite positive standard error of a curve's points (1 where none is: exact
/// values, judged on any positive scale).
fn unit(c: &[super::spec::Point]) -> f64 {
    let u = c
        .iter()
        .map(|p| p.y.stderr)
        .filter(|e| e.is_finite() && *e > 0.0)
        .fold(0.0, f64::max);
    if u > 0.0 {
        u
    } else {
        1.0
    }
}

/// A position along x relative to `target`: ln(x / target) where both are positive, x -
/// target otherwise.
fn from_target(x: f64, target: f64) -> f64 {
    if x > 0.0 && target > 0.0 {
        (x / target).ln()
    } else {
        x - target
    }
}

/// A ramp through zero at `target`, linear in [`from_target`], scaled so its farthest point is
/// `far`.
fn ramp(xs: &[f64], target: f64, far: f64) -> Vec<f64> {
    let d: Vec<f64> = xs.iter().map(|&x| from_target(x, target)).collect();
    let span = d
        .iter()
        .map(|v| v.abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    d.iter().map(|v| far * v / span).collect()
}

/// Where a located feature near `target` (within `factor`) is placed for "far inside": a
/// crossing between two consecutive points both in the window is bounded inside it, so the
/// ramp crosses zero midway (in [`from_target`]) between the pair of them nearest the target;
/// with no such pair (a grid too coarse for the window) at the target itself.
fn inside_zero(xs: &[f64], target: f64, factor: f64) -> f64 {
    let (lo, hi) = (target / factor, target * factor);
    let mid = |i: usize| {
        if xs[i] > 0.0 && xs[i + 1] > 0.0 {
            (xs[i] * xs[i + 1]).sqrt()
        } else {
            0.5 * (xs[i] + xs[i + 1])
        }
    };
    (0..xs.len().saturating_sub(1))
        .filter(|&i| xs[i] >= lo && xs[i + 1] <= hi)
        .map(mid)
        .min_by(|a, b| {
            from_target(*a, target)
                .abs()
                .total_cmp(&from_target(*b, target).abs())
        })
        .unwrap_or(target)
}

/// The interior point an extremum near `target` (within `factor`) is placed at for "far
/// inside": the nearest the target whose neighbours both lie in the window (an extremum is
/// located between the points it is resolved against), or the nearest the target when none
/// has (a grid too coarse for the window).
fn inside_peak(xs: &[f64], target: f64, factor: f64) -> Option<usize> {
    let (lo, hi) = (target / factor, target * factor);
    let n = xs.len();
    let nearest = |pick: &dyn Fn(usize) -> bool| {
        (1..n.saturating_sub(1))
            .filter(|&i| pick(i))
            .min_by(|&i, &j| {
                from_target(xs[i], target)
                    .abs()
                    .total_cmp(&from_target(xs[j], target).abs())
            })
    };
    nearest(&|i| xs[i - 1] >= lo && xs[i + 1] <= hi).or_else(|| nearest(&|_| true))
}

/// The ordinates of each curve of `spec` at `placement`; None where the test's shape has no
/// construction (too few points for it).
pub fn construct(spec: &Spec, placement: Placement) -> Option<Vec<Vec<f64>>> {
    use Placement::*;
    let a = spec.curves.first()?;
    let n = a.len();
    let far = FAR * unit(a);
    let xs: Vec<f64> = a.iter().map(|p| p.x).collect();
    let flat = |c: &[super::spec::Point], v: f64| vec![v; c.len()];
    let steps = |s: f64| (0..n).map(|i| s * far * i as f64).collect::<Vec<f64>>();
    let sgn = |positive: bool| if positive { 1.0 } else { -1.0 };
    let dir = |d: Dir| match d {
        Dir::Increasing => 1.0,
        Dir::Decreasing => -1.0,
    };
    let one = |v: f64| Some(vec![vec![v]]);
    Some(match (&spec.kind, placement) {
        (Kind::Sign { positive }, p) => {
            return one(match p {
                Inside => sgn(*positive) * far,
                Outside => -sgn(*positive) * far,
                OnThreshold => 0.0,
            })
        }
        (Kind::Beyond { threshold, above }, p) => {
            return one(match p {
                Inside => threshold + sgn(*above) * far,
                Outside => threshold - sgn(*above) * far,
                OnThreshold => *threshold,
            })
        }
        (
            Kind::Matches {
                reference,
                tolerance,
            },
            p,
        ) => {
            return one(match p {
                Inside => *reference,
                Outside => reference + tolerance + far,
                OnThreshold => reference + tolerance,
            })
        }
        (Kind::AmongTop { .. }, p) => {
            let others = spec.curves.get(1)?;
            let far = FAR * unit(a).max(unit(others));
            let ranks: Vec<f64> = (0..others.len()).map(|i| far * i as f64).collect();
            match p {
                Inside => vec![vec![far * (others.len() + 1) as f64], ranks],
                Outside => vec![vec![-far], ranks],
                OnThreshold => vec![vec![0.0], flat(others, 0.0)],
            }
        }
        (Kind::Monotonic { dir: d }, p) => vec![match p {
            Inside => steps(dir(*d)),
            Outside => steps(-dir(*d)),
            OnThreshold => flat(a, 0.0),
        }],
        (Kind::Rise, p) => vec![match p {
            Inside => steps(1.0),
            Outside => steps(-1.0),
            OnThreshold => flat(a, 0.0),
        }],
        // A peak in the middle: an interior extremum, and an interior maximum.
        (Kind::NonMonotonic, p) | (Kind::InteriorMax, p) => {
            if n < 3 {
                return None;
            }
            let mid = (n / 2) as f64;
            vec![match p {
                Inside => (0..n).map(|i| -far * (i as f64 - mid).abs()).collect(),
                Outside => steps(1.0),
                OnThreshold => flat(a, 0.0),
            }]
        }
        (Kind::Saturates, p) => {
            if n < 3 {
                return None;
            }
            let knee = ((n - 1) / 2).max(1);
            vec![match p {
                Inside => (0..n).map(|i| far * i.min(knee) as f64).collect(),
                Outside => steps(1.0),
                OnThreshold => flat(a, 0.0),
            }]
        }
        (
            Kind::ExtremumNear {
                turn,
                target,
                factor,
            },
            p,
        ) => {
            let interior = inside_peak(&xs, *target, *factor)?;
            let s = match turn {
                Turn::Max => -1.0,
                Turn::Min => 1.0,
            };
            vec![match p {
                Inside => (0..n)
                    .map(|i| s * far * (i as f64 - interior as f64).abs())
                    .collect(),
                Outside => steps(1.0),
                OnThreshold => flat(a, 0.0),
            }]
        }
        (Kind::PlateauNear { target, factor }, p) => {
            let (lo, hi) = (target / factor, target * factor);
            let in_window = |i: usize| {
                let (x0, x1) = (xs[i], xs[i + 1]);
                let mid = if x0 > 0.0 && x1 > 0.0 {
                    (x0 * x1).sqrt()
                } else {
                    0.5 * (x0 + x1)
                };
                (lo..=hi).contains(&mid)
            };
            let climb = |window_rises: bool| {
                let mut y = vec![0.0; n];
                for i in 1..n {
                    let rises = in_window(i - 1) == window_rises;
                    y[i] = y[i - 1] + if rises { far } else { 0.0 };
                }
                y
            };
            vec![match p {
                Inside => climb(false),
                Outside => climb(true),
                OnThreshold => flat(a, 0.0),
            }]
        }
        (Kind::SignChange, p) => vec![match p {
            Inside => (0..n)
                .map(|i| far * (i as f64 + 0.5 - n as f64 / 2.0))
                .collect(),
            Outside => flat(a, far),
            OnThreshold => flat(a, 0.0),
        }],
        (Kind::SignChangeNear { target, factor }, p) => vec![match p {
            Inside => ramp(&xs, inside_zero(&xs, *target, *factor), far),
            Outside => flat(a, far),
            OnThreshold => flat(a, 0.0),
        }],
        (
            Kind::DirectedSignChangeNear {
                dir: d,
                target,
                factor,
            },
            p,
        ) => vec![match p {
            Inside => ramp(&xs, inside_zero(&xs, *target, *factor), dir(*d) * far),
            Outside => flat(a, far),
            OnThreshold => flat(a, 0.0),
        }],
        (Kind::Signed { positive }, p) | (Kind::OfSign { positive }, p) => vec![match p {
            Inside => flat(a, sgn(*positive) * far),
            Outside => flat(a, -sgn(*positive) * far),
            OnThreshold => flat(a, 0.0),
        }],
        (Kind::CoMoves, p) => {
            let b = spec.curves.get(1)?;
            let far = FAR * unit(a).max(unit(b));
            let up = |m: usize, s: f64| (0..m).map(|i| s * far * i as f64).collect::<Vec<_>>();
            match p {
                Inside => vec![up(n, 1.0), up(b.len(), 1.0)],
                Outside => vec![up(n, 1.0), up(b.len(), -1.0)],
                OnThreshold => vec![flat(a, 0.0), flat(b, 0.0)],
            }
        }
        (Kind::Above, p) => {
            let b = spec.curves.get(1)?;
            let far = FAR * unit(a).max(unit(b));
            match p {
                Inside => vec![flat(a, far), flat(b, 0.0)],
                Outside => vec![flat(a, -far), flat(b, 0.0)],
                OnThreshold => vec![flat(a, 0.0), flat(b, 0.0)],
            }
        }
        (Kind::Coincides { tolerance }, p) => {
            let b = spec.curves.get(1)?;
            let far = FAR * unit(a).max(unit(b));
            match p {
                Inside => vec![flat(a, 0.0), flat(b, 0.0)],
                Outside => vec![flat(a, tolerance + far), flat(b, 0.0)],
                OnThreshold => vec![flat(a, *tolerance), flat(b, 0.0)],
            }
        }
        (Kind::Meets { fraction, .. }, p) => {
            let b = spec.curves.get(1)?;
            let far = FAR * unit(a).max(unit(b));
            let closing = |end: f64| {
                (0..n)
                    .map(|i| {
                        let t = if n > 1 {
                            i as f64 / (n - 1) as f64
                        } else {
                            0.0
                        };
                        far * (1.0 - t) + end * t
                    })
                    .collect::<Vec<f64>>()
            };
            match p {
                Inside => vec![closing(0.0), flat(b, 0.0)],
                Outside => vec![flat(a, far), flat(b, 0.0)],
                OnThreshold => vec![closing(fraction * far), flat(b, 0.0)],
            }
        }
        (Kind::Exact { rule }, p) => return one(exact_value(*rule, p, far)),
        (Kind::SameCount, p) => {
            let n = super::exact::Bounded::of_points(spec.curves.get(1)?).count as f64;
            let a = match p {
                Inside => vec![n, n],
                Outside => vec![n + 2.0, n + 2.0],
                OnThreshold => vec![n, n + 2.0],
            };
            vec![a, vec![n, n]]
        }
        (Kind::SeedRatio { .. }, p) => vec![seed_scatter(a, p)],
        (Kind::Agrees { within }, p) => {
            return one(match p {
                Inside => 0.0,
                Outside => far,
                OnThreshold => within * unit(a),
            })
        }
        (Kind::Plateau { limit, .. }, p) => vec![vec![
            match p {
                Inside => limit * 1e-3,
                Outside => limit * 1e3,
                OnThreshold => *limit,
            },
            1.0,
        ]],
        (Kind::SameSteps { .. }, p) => {
            let b = spec.curves.get(1)?;
            let far = FAR * unit(a).max(unit(b));
            match p {
                Inside => vec![flat(a, far), flat(b, far)],
                Outside => vec![flat(a, far), flat(b, -far)],
                OnThreshold => vec![flat(a, 0.0), flat(b, 0.0)],
            }
        }
        // The brackets disjoint upward, disjoint downward, or no bound found at all.
        (Kind::Rises { .. }, p) => match p {
            Inside => vec![vec![1.0, 2.0], vec![3.0, 4.0]],
            Outside => vec![vec![3.0, 4.0], vec![1.0, 2.0]],
            OnThreshold => vec![vec![f64::NAN; 2], vec![f64::NAN; 2]],
        },
        // The ratio as [`Kind::Matches`] places it about 1; the window's start kept.
        (Kind::WindowFlat { tolerance, .. }, p) => {
            let start = spec.curves.get(1)?.first()?.y.value;
            vec![
                vec![match p {
                    Inside => 1.0,
                    Outside => 1.0 + tolerance + far,
                    OnThreshold => 1.0 + tolerance,
                }],
                vec![start],
            ]
        }
        // Its curves change length with the count: built by [`constructed`].
        (Kind::Vortices { .. } | Kind::Periodic { .. } | Kind::SamePlace { .. }, _) => return None,
        (Kind::DepartsFrom { band, reference }, p) => {
            let edge = |r: f64| r + band * r.abs();
            // Far below the band rather than far above it: with relative errors (see
            // [`constructed`]) a value far above stays within 1 / (relative error) sigma of
            // the band, while one near zero is resolved below it.
            vec![match p {
                Inside => reference.iter().map(|&r| r * 1e-3).collect(),
                Outside => reference.clone(),
                OnThreshold => reference.iter().map(|&r| edge(r)).collect(),
            }]
        }
    })
}

/// An exact value far inside `rule`, far outside it, or on its edge: a count of zero or
/// `far`, the least positive count (1) on the edge; a limit divided or multiplied by
/// [`FAR`] (moved by `far` where it is not positive), or the limit itself.
fn exact_value(rule: ExactRule, p: Placement, far: f64) -> f64 {
    use Placement::*;
    match (rule, p) {
        (ExactRule::Zero, Inside) | (ExactRule::Positive, Outside) => 0.0,
        (ExactRule::Zero, Outside) | (ExactRule::Positive, Inside) => far,
        (ExactRule::Zero | ExactRule::Positive, OnThreshold) => 1.0,
        (ExactRule::AtMost(l), Inside) if l > 0.0 => l / FAR,
        (ExactRule::AtMost(l), Outside) if l > 0.0 => l * FAR,
        (ExactRule::AtMost(l), Inside) => l - far,
        (ExactRule::AtMost(l), Outside) => l + far,
        (ExactRule::AtMost(l), OnThreshold) => l,
    }
}

/// Replica values about their mean whose seed variance S^2 equals the mean batch variance V
/// (F = 1: inside), [`FAR`]^2 times it (outside), or none at all (F = 0, the two-sided
/// test's lower side: it has no inconclusive edge).
fn seed_scatter(a: &[super::spec::Point], p: Placement) -> Vec<f64> {
    let r = a.len();
    let ok: Vec<f64> = a
        .iter()
        .map(|q| q.y.stderr)
        .filter(|e| e.is_finite() && *e > 0.0)
        .collect();
    let v = ok.iter().map(|e| e * e).sum::<f64>() / ok.len().max(1) as f64;
    let finite: Vec<f64> = a
        .iter()
        .map(|q| q.y.value)
        .filter(|x| x.is_finite())
        .collect();
    let mean = finite.iter().sum::<f64>() / finite.len().max(1) as f64;
    let d: Vec<f64> = (0..r).map(|i| i as f64 - (r as f64 - 1.0) / 2.0).collect();
    let s2 = d.iter().map(|x| x * x).sum::<f64>() / (r as f64 - 1.0).max(1.0);
    let scale = match p {
        Placement::Inside => (v / s2).sqrt(),
        Placement::Outside => FAR * (v / s2).sqrt(),
        Placement::OnThreshold => 0.0,
    };
    d.iter().map(|x| mean + scale * x).collect()
}

/// A vortex-count spec with its bounds at the count its rule asks for, resolved cells
/// alternating (inside); at a count the rule refutes (outside); or bounded one either side of
/// it with unresolved cells (on the threshold).
fn vortex_counts(spec: &Spec, rule: VortexRule, p: Placement) -> Spec {
    let t = rule.target();
    let far = FAR * spec.curves.get(1).map_or(1.0, |c| unit(c));
    let wrong = match rule {
        VortexRule::Exactly(n) => n + 2,
        VortexRule::Even => 3,
        VortexRule::AtLeast(n) => n.saturating_sub(1),
    };
    match p {
        Placement::Inside => super::vortex_count::with_count(spec, t, t, far),
        Placement::Outside => super::vortex_count::with_count(spec, wrong, wrong, far),
        Placement::OnThreshold => {
            super::vortex_count::with_count(spec, t.saturating_sub(1), t + 1, 0.0)
        }
    }
}

/// `spec` with the ordinates of [`construct`] at `placement` (a vortex count's bounds and
/// cells from [`vortex_counts`]). A band relative to a reference
/// ([`Kind::DepartsFrom`]) is a test of a positive quantity whose error is relative to its
/// value, so there each point keeps its relative error at its new value; elsewhere errors are
/// kept as recorded.
pub fn constructed(spec: &Spec, placement: Placement) -> Option<Spec> {
    if let Kind::Vortices { rule, .. } = spec.kind {
        return Some(vortex_counts(spec, rule, placement));
    }
    if matches!(spec.kind, Kind::Periodic { .. } | Kind::SamePlace { .. }) {
        return super::centres::constructed(
            spec,
            placement == Placement::Inside,
            placement == Placement::OnThreshold,
            FAR,
        );
    }
    let ys = construct(spec, placement)?;
    let mut s = spec.with_values(&ys);
    if matches!(spec.kind, Kind::DepartsFrom { .. }) {
        for (p, q) in s
            .curves
            .iter_mut()
            .flatten()
            .zip(spec.curves.iter().flatten())
        {
            if q.y.value != 0.0 && q.y.value.is_finite() {
                p.y.stderr = q.y.stderr * (p.y.value / q.y.value).abs();
            }
        }
    }
    Some(s)
}

/// The three replays of `spec`; None where its shape has no construction.
pub fn reach(spec: &Spec) -> Option<(Reach, Reachability)> {
    let mut out_of_range = false;
    let mut run = |p: Placement| -> Option<Outcome> {
        let t = constructed(spec, p)?.replay();
        let c = t.criterion.to_lowercase();
        out_of_range |=
            c.contains("out of range at this profile") || c.contains("too coarse at this profile");
        Some(t.outcome)
    };
    let r = Reach {
        inside: run(Placement::Inside)?,
        outside: run(Placement::Outside)?,
        on: run(Placement::OnThreshold)?,
    };
    Some((r, r.reachability(out_of_range)))
}

/// What one part's recorded tests can reach.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartReach {
    /// Recorded specs.
    pub specs: usize,
    /// Every spec can be reproduced (a part holds only when each of its tests does).
    pub reproducible: bool,
    /// Some spec can be refuted.
    pub refutable: bool,
    /// Specs inconclusive whatever the ordinates because the grid misses the feature.
    pub out_of_range: usize,
    /// Specs with no construction (too few points for their shape).
    pub unconstructed: usize,
    /// Specs whose replay on the recorded numbers differs from the recorded outcome (a
    /// replay defect: the spec misses something the outcome depends on).
    pub mismatched: usize,
}

impl PartReach {
    /// Replay each of `specs`, joined into the part by `join`, with its errors scaled by
    /// `error_factor` (1 for the profile that recorded them; below 1 for a longer profile's
    /// runs of the same systems). The part can be reproduced when every spec can (whatever
    /// the join); refuted when some spec can, or, for readings of an ambiguous thesis (which
    /// refute only when they agree), when every spec can.
    pub fn of(specs: &[Spec], join: Join, error_factor: f64) -> PartReach {
        let all = join == Join::Readings;
        let mut r = PartReach {
            specs: specs.len(),
            reproducible: !specs.is_empty(),
            refutable: all && !specs.is_empty(),
            ..PartReach::default()
        };
        for (i, s) in specs.iter().enumerate() {
            // Against a null reference only the first spec's refutation refutes the part.
            let refutes = join != Join::AgainstNull || i == 0;
            if s.outcome.is_some_and(|o| s.replay().outcome != o) {
                r.mismatched += 1;
            }
            match reach(&s.with_errors_scaled(error_factor)) {
                None => {
                    r.unconstructed += 1;
                    r.reproducible = false;
                    r.refutable &= !all;
                }
                Some((reach, what)) => {
                    r.reproducible &= reach.reproducible();
                    r.refutable = if all {
                        r.refutable && reach.refutable()
                    } else {
                        r.refutable || (refutes && reach.refutable())
                    };
                    if what == Reachability::OutOfRange {
                        r.out_of_range += 1;
                    }
                }
            }
        }
        r
    }

    /// Whether the part can reach both verdicts.
    pub fn decides(&self) -> bool {
        self.reproducible && self.refutable
    }

    /// In words: what the part can reach.
    pub fn describe(&self) -> String {
        let mut s = match (self.reproducible, self.refutable) {
            (true, true) => "reaches both verdicts".to_string(),
            (true, false) => "can never be refuted".to_string(),
            (false, true) => "can never be reproduced".to_string(),
            (false, false) => "can reach neither verdict".to_string(),
        };
        if self.out_of_range > 0 {
            s += &format!(
                " ({} of {} tests out of range of this grid)",
                self.out_of_range, self.specs
            );
        }
        if self.unconstructed > 0 {
            s += &format!(" ({} with too few points)", self.unconstructed);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::curve::{self, Curve, CurvePt};
    use crate::analysis::Estimate;

    fn curve(n: usize) -> Curve {
        let mut c = Curve::new("Q", "Kn");
        for i in 0..n {
            let x = 0.01 * 3f64.powi(i as i32);
            c.push(CurvePt::new(
                x,
                Estimate::new(1.0, 0.01).with_dof(19.0),
                format!("Kn = {x}"),
            ));
        }
        c
    }

    /// Every kind, on a well-designed grid, reaches both verdicts, and its on-threshold replay
    /// is inconclusive, except saturation, which by design is never refuted (it has no
    /// location to refute at). A located extremum or crossing needs the points bounding it in
    /// its window, so those windows (a factor 3.5) hold the grid's neighbours (a factor 3).
    #[test]
    fn every_kind_reaches_both_verdicts_on_a_good_grid() {
        let c = curve(8);
        let b = curve(8);
        let target = 0.01 * 3f64.powi(4);
        let tests = [
            curve::sign("y", Estimate::new(1.0, 0.1), true, 2.0),
            curve::beyond("y", Estimate::new(1.0, 0.1), 0.5, true, 2.0),
            curve::matches("y", Estimate::new(1.0, 0.01), 1.0, 0.1, 2.0),
            curve::among_top(
                "y",
                Estimate::new(1.0, 0.1),
                &[
                    ("a".into(), Estimate::new(0.5, 0.1)),
                    ("b".into(), Estimate::new(0.2, 0.1)),
                ],
                1,
                2.0,
            ),
            c.monotonic(Dir::Decreasing, 2.0),
            c.non_monotonic(2.0),
            c.rise(2.0),
            c.extremum_near(Turn::Max, target, 3.5, 2.0),
            c.plateau_near(target, 2.0, 2.0),
            c.sign_change(2.0),
            c.sign_change_near(target, 3.5, 2.0),
            c.directed_sign_change_near(Dir::Decreasing, target, 3.5, 2.0),
            c.signed(true, 2.0),
            c.of_sign(false, 2.0),
            c.co_moves(&b, 2.0),
            c.above(&b, 2.0),
            c.coincides(&b, 0.5, 2.0),
            c.meets(&b, 0.1, 0.5, 2.0),
            c.departs_from("one", |_| 1.0, 0.1, 2.0),
        ];
        for t in &tests {
            let s = &t.specs[0];
            let (r, what) = reach(s).expect("constructed");
            assert_eq!(what, Reachability::Both, "{}: {r:?}", s.kind.name());
            assert_eq!(r.on, Outcome::Inconclusive, "{}: {r:?}", s.kind.name());
        }
        let (r, what) = reach(&c.saturates(2.0).specs[0]).unwrap();
        assert_eq!(what, Reachability::NeverRefuted, "{r:?}");
    }

    /// Vortices bounded at `count..=max`, each cell's circulation resolved and alternating.
    fn vortices(count: usize, max: usize, periodic: bool) -> crate::analysis::cylinder::Vortices {
        crate::analysis::cylinder::Vortices {
            count,
            max_count: max,
            crossings: (0..count).map(|i| 10.0 * (i as f64 + 0.5)).collect(),
            cells: Vec::new(),
            circulation: (0..count)
                .map(|i| Estimate::new(if i % 2 == 0 { 1.0 } else { -1.0 }, 0.1))
                .collect(),
            k: 2.0,
            km: 3.0,
            periodic,
            resolved: 20,
            nz: 40,
        }
    }

    /// Every kind of the tests once built by hand (exact values, bounded counts, vortex
    /// counts, seed ratios, agreement, the E(t) plateau) reaches both verdicts on a good
    /// input, and its replay on the recorded numbers gives the recorded outcome.
    #[test]
    fn every_exact_kind_reaches_both_verdicts_on_a_good_input() {
        use crate::analysis::exact::{exact, same_count, Bounded, ExactRule};
        use crate::analysis::seed_ratio::{judged, ReplicaValue};
        let b = |count, max| Bounded { count, max };
        let replicas: Vec<ReplicaValue> = [1.0, 1.2, 0.9, 1.1, 0.8, 1.05]
            .iter()
            .map(|&value| ReplicaValue {
                value,
                stderr: 0.1,
                batches: 20,
            })
            .collect();
        let v = vortices(4, 4, true);
        let tests = [
            exact(ExactRule::Zero, "c", "n", 0.0),
            exact(ExactRule::Positive, "c", "n", 5.0),
            exact(ExactRule::AtMost(1e-11), "c", "t", 3e-12),
            same_count("c", "n".into(), b(4, 4), b(4, 4)),
            v.count_test(4),
            v.even_test(),
            v.at_least_test("oscillates", 2),
            vortices(3, 5, false).count_test(4),
            judged(&replicas, 2.0, "Q").unwrap().1,
            crate::analysis::agreement::agreement(
                "x",
                Estimate::new(1.0, 0.1),
                Estimate::new(1.1, 0.1),
                3.0,
            ),
            crate::analysis::plateau::plateau_within(true, 300.0, 1000.0, 5000.0),
            crate::analysis::step_agreement::same_shape(
                &[
                    (
                        "a".into(),
                        Estimate::new(5.0, 1.0),
                        Estimate::new(4.0, 1.0),
                        vec![],
                    ),
                    (
                        "b".into(),
                        Estimate::new(-3.0, 1.0),
                        Estimate::new(-6.0, 1.0),
                        vec![],
                    ),
                ],
                (100.0, 200.0),
                2.0,
            ),
        ];
        for t in &tests {
            let s = &t.specs[0];
            assert_eq!(s.replay().outcome, t.outcome, "{}: replay", s.kind.name());
            let (r, what) = reach(s).expect("constructed");
            assert_eq!(what, Reachability::Both, "{}: {r:?}", s.kind.name());
        }
    }

    /// The harness catches a criterion that cannot decide: a band narrower than the k-sigma
    /// interval can never be reproduced; an extremum whose target lies beyond the grid is out
    /// of range; a grid with no point outside the window cannot place a maximum outside it
    /// and has no step across it to refute with, only the interior.
    #[test]
    fn the_harness_catches_parts_that_cannot_decide() {
        let narrow = curve::matches("y", Estimate::new(1.0, 0.1), 1.0, 0.05, 2.0);
        assert_eq!(
            reach(&narrow.specs[0]).unwrap().1,
            Reachability::NeverReproduced
        );
        let c = curve(6);
        let beyond = c.extremum_near(Turn::Max, 100.0, 2.0, 2.0);
        assert_eq!(reach(&beyond.specs[0]).unwrap().1, Reachability::OutOfRange);
        let negated = c.monotonic(Dir::Increasing, 2.0).negated("not rising");
        let (r, what) = reach(&negated.specs[0]).unwrap();
        assert_eq!(what, Reachability::Both);
        assert_eq!(
            r.inside,
            Outcome::NotReproduced,
            "negation kept in the replay"
        );
    }
}
