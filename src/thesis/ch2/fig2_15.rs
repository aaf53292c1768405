//! Stage `fig2_15`: excess temperature Delta T (2.21) and centreline curvature T''(0) (2.22)
//! against Kn (2.7) at beta_w = 0 for e_n = 1, 0.9997, 0.9995, 0.99 (thesis Fig. 2.15,
//! sec. 2.5.1).
//!
//! This file also holds the temperature-shape analysis of sec. 2.5 ([`shape`]) that
//! `fig2_14`, `fig2_16`, `fig2_17` and `fig2_18` use:
//!
//! * T''(0) (2.22): weighted even fit T/(gW) = c_0 + c_1 (y/W)^2 + c_2 (y/W)^4 over the
//!   centreline window |y| <= W/4 ([`FIT_HALF_WINDOW`]), weights 1/sigma^2 of the bin
//!   batch-means errors, coefficient covariance scaled by max(1, chi^2/dof) so that a poor fit
//!   widens the error; T''(0) = 2 c_1 in units of g/W (d^2 (T/gW)/d(y/W)^2), T_0 = c_0.
//! * Delta T (2.21) = (T_max - T_0)/T_0 with T_max the largest value of the profile
//!   symmetrised about y = 0 and averaged into at most [`COARSE_HALF_BINS`] coarse bins per
//!   half-channel (coarse bins keep the noise-driven upward bias of a maximum small). It is
//!   negative when the centre is the hottest point, i.e. Delta T = 0 in the thesis's
//!   convention within the errors.
//! * lambda_0 and Kn_0 = lambda_0/W: the local Kn(y) of `channel` averaged over
//!   |y| <= W/20 ([`LAMBDA0_HALF_WINDOW`]); Fr_0 = Kn_0/(2 T_0) (2.25), T_0 in units of gW.
//! * bimodality (a local minimum of T at y = 0, (2.22)) is resolved when T''(0) > 0 beyond
//!   [`K_SIGMA`](super::chapter2::K_SIGMA) standard errors; a resolved T''(0) < 0 is a unimodal (centre-maximum)
//!   profile; otherwise the shape is unresolved.

use anyhow::{Context, Result};
use serde::Serialize;

use super::channel::{self, curve_series, fmt_curve, sign_change, Ch2, ChannelStats, Pt};
use super::{Chapter2, ENSweeps, K_SIGMA};
use crate::observe::stats::{polyfit_even, MeanErr};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{round_sig, ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// Half-width of the centreline window of the T''(0) fit, in units of W.
pub(super) const FIT_HALF_WINDOW: f64 = 0.25;
/// Half-degree of the even fit: T = c_0 + c_1 y^2 + c_2 y^4.
const FIT_HALF_DEGREE: u32 = 2;
/// Largest number of coarse bins per half-channel for T_max.
const COARSE_HALF_BINS: usize = 10;
/// Half-width of the window over which lambda_0 is averaged, in units of W.
const LAMBDA0_HALF_WINDOW: f64 = 0.05;

/// Shape of one run's temperature profile (sec. 2.5.1); temperatures in units of gW.
#[derive(Clone, Copy, Debug, Serialize)]
pub(super) struct Shape {
    /// Kn (2.7), the channel-wide mean.
    pub kn: Estimate,
    /// Centreline temperature T_0 = c_0 of the even fit.
    pub t0: Estimate,
    /// T''(0) = 2 c_1 (2.22), d^2 (T/gW)/d(y/W)^2.
    pub t2: Estimate,
    /// Excess temperature (2.21).
    pub delta_t: Estimate,
    /// |y|/W of T_max (coarse-bin centre).
    pub y_max: f64,
    /// Centreline Knudsen number Kn_0 = lambda_0/W.
    pub kn0: Estimate,
    /// Centreline Froude number Fr_0 = Kn_0/(2 T_0) (2.25).
    pub fr0: Estimate,
    /// chi^2/dof of the even fit.
    pub fit_chi2_dof: f64,
}

/// Classification of a profile by the sign of T''(0) (2.22).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub(super) enum Modality {
    /// T''(0) > 0 resolved: local minimum at the centre.
    Bimodal,
    /// T''(0) < 0 resolved: maximum at the centre.
    Unimodal,
    /// Neither sign resolved.
    Unresolved,
}

impl Shape {
    /// Sign of T''(0) beyond [`K_SIGMA`](super::chapter2::K_SIGMA).
    pub fn modality(&self) -> Modality {
        match self.t2.sign_test(true, K_SIGMA) {
            Outcome::Reproduced => Modality::Bimodal,
            Outcome::NotReproduced => Modality::Unimodal,
            Outcome::Inconclusive => Modality::Unresolved,
        }
    }
}

/// Value and error rounded for snapshot metrics (3 and 2 significant figures).
pub(super) fn rnd(e: Estimate) -> Estimate {
    Estimate::new(round_sig(e.value, 3), round_sig(e.stderr, 2))
}

fn est(m: MeanErr) -> Estimate {
    Estimate::new(m.mean, m.stderr)
}

/// Mean of bin estimates (errors combined as independent).
fn mean_of(v: &[Estimate]) -> Estimate {
    let n = v.len() as f64;
    let value = v.iter().map(|e| e.value).sum::<f64>() / n;
    let var = v.iter().map(|e| e.stderr * e.stderr).sum::<f64>();
    Estimate::new(value, var.sqrt() / n)
}

/// The profile folded about y = 0: (|y|/W, mean of the two mirror bins), centre outwards.
pub(super) fn symmetrised(y: &[f64], v: &[MeanErr]) -> Vec<(f64, Estimate)> {
    let m = v.len();
    (m / 2..m)
        .map(|i| {
            let j = m - 1 - i;
            let pair = if i == j {
                vec![est(v[i])]
            } else {
                vec![est(v[i]), est(v[j])]
            };
            (y[i].abs(), mean_of(&pair))
        })
        .filter(|(_, e)| e.value.is_finite() && e.stderr.is_finite())
        .collect()
}

/// Sec. 2.5.1 shape analysis of one run (module documentation).
pub(super) fn shape(s: &ChannelStats) -> Result<Shape> {
    let pr = &s.profiles;
    let (mut x, mut t, mut w) = (Vec::new(), Vec::new(), Vec::new());
    for (&y, m) in pr.y.iter().zip(&pr.t) {
        if y.abs() <= FIT_HALF_WINDOW && m.mean.is_finite() && m.stderr > 0.0 {
            x.push(y);
            t.push(m.mean);
            w.push(1.0 / (m.stderr * m.stderr));
        }
    }
    let fit = polyfit_even(&x, &t, Some(&w), FIT_HALF_DEGREE)
        .with_context(|| format!("T''(0) fit of {}", s.label()))?;
    let chi2_dof = if fit.dof > 0 {
        fit.chi2 / fit.dof as f64
    } else {
        f64::NAN
    };
    let inflate = if chi2_dof.is_finite() {
        chi2_dof.max(1.0).sqrt()
    } else {
        1.0
    };
    let c0 = fit.deriv_with_err(0.0, 0);
    let c2 = fit.deriv_with_err(0.0, 2);
    let t0 = Estimate::new(c0.mean, c0.stderr * inflate);
    let t2 = Estimate::new(c2.mean, c2.stderr * inflate);

    let half = symmetrised(&pr.y, &pr.t);
    let group = half.len().div_ceil(COARSE_HALF_BINS).max(1);
    let coarse: Vec<(f64, Estimate)> = half
        .chunks(group)
        .map(|c| {
            let ys = c.iter().map(|p| p.0).sum::<f64>() / c.len() as f64;
            let vs: Vec<Estimate> = c.iter().map(|p| p.1).collect();
            (ys, mean_of(&vs))
        })
        .collect();
    let (y_max, t_max) = coarse
        .iter()
        .copied()
        .max_by(|a, b| a.1.value.total_cmp(&b.1.value))
        .context("empty temperature profile")?;
    let delta_t = t_max.ratio(t0).minus(Estimate::new(1.0, 0.0));

    let kn_prof = s.kn_profile();
    let bin_half = 0.5 / pr.y.len() as f64;
    let central: Vec<Estimate> =
        pr.y.iter()
            .zip(kn_prof)
            .filter(|(y, m)| y.abs() <= LAMBDA0_HALF_WINDOW.max(bin_half) && m.mean.is_finite())
            .map(|(_, m)| est(*m))
            .collect();
    let kn0 = mean_of(&central);
    let fr0 = kn0.ratio(t0).scale(0.5);
    Ok(Shape {
        kn: s.kn(),
        t0,
        t2,
        delta_t,
        y_max,
        kn0,
        fr0,
        fit_chi2_dof: chi2_dof,
    })
}

/// Assumption text describing [`shape`], shared by the stages that use it.
pub(super) fn shape_assumption() -> String {
    format!(
        "T''(0) (2.22): weighted even fit T/(gW) = c0 + c1 (y/W)^2 + c2 (y/W)^4 over |y| <= {FIT_HALF_WINDOW} W \
         (covariance scaled by max(1, chi2/dof)); T''(0) = 2 c1 in units of g/W, T_0 = c0. Delta T (2.21) = \
         (T_max - T_0)/T_0 with T_max the largest value of the profile folded about y = 0 and averaged into at \
         most {COARSE_HALF_BINS} coarse bins per half (negative: the centre is the hottest point, Delta T = 0 in \
         the thesis's convention). A profile is bimodal when T''(0) > {K_SIGMA} sigma, unimodal when \
         T''(0) < -{K_SIGMA} sigma, otherwise unresolved; the Navier-Stokes limit (2.23) has T''(0) = 0 and so \
         reads as unresolved, not unimodal. lambda_0 = W x mean local Kn(y) over |y| <= {LAMBDA0_HALF_WINDOW} W \
         (flight-length lambda of the shared channel analysis); Fr_0 = Kn_0/(2 T_0) (2.25)."
    )
}

/// The `fig2_15` stage.
pub struct Fig2_15;

#[derive(Serialize)]
struct PointMetrics {
    e_n: f64,
    width: f64,
    n: usize,
    kn: Estimate,
    delta_t: Estimate,
    t2: Estimate,
    modality: Modality,
}

#[derive(Serialize)]
struct Metrics {
    points: Vec<PointMetrics>,
    kn_c_elastic: Option<f64>,
}

/// One e_n curve of the sweep: e_n and the (statistics, shape) of each width, as run.
pub(super) type Curve = (f64, Vec<(ChannelStats, Shape)>);

/// Shapes of the sweep grouped by e_n (in profile order), each in the run order of widths.
pub(super) fn sweep_shapes(e_n: &[f64], widths: usize, runs: &[&Run]) -> Result<Vec<Curve>> {
    e_n.iter()
        .zip(runs.chunks(widths))
        .map(|(&e, chunk)| {
            let rows = chunk
                .iter()
                .map(|r| {
                    let s = channel::analyse(r)?;
                    let sh = shape(&s)?;
                    Ok((s, sh))
                })
                .collect::<Result<Vec<_>>>()?;
            Ok((e, rows))
        })
        .collect()
}

/// Tolerance for "the curves meet": the difference at the largest Kn must lie within this
/// fraction of the difference at the smallest Kn.
const MEET_FRACTION: f64 = 0.25;
/// Kn_c within this factor of the thesis's 0.01 counts as "~ 0.01".
const KN_C_FACTOR: f64 = 3.0;

/// "The e_n = 0.99 and e_n = 1 curves of q coincide at the largest Kn": the difference there
/// must lie within [`MEET_FRACTION`] of the (resolved) difference at the smallest Kn. While
/// the small-Kn difference is unresolved, resolving it is what decides.
fn meet_test(low: Estimate, high: Estimate) -> Part {
    let gap = low.sign_part(low.value > 0.0, K_SIGMA);
    if gap.outcome != Outcome::Reproduced {
        return Part {
            outcome: Outcome::Inconclusive,
            ..gap
        };
    }
    high.match_part(0.0, MEET_FRACTION * low.value.abs(), K_SIGMA)
}

impl Chapter2 for Fig2_15 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_15";
    const TITLE: &'static str =
        "Excess temperature Delta T and T''(0) against Kn for four e_n (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.15",
        statement: "e_n = 1 turns bimodal at Kn_c ~ 0.01; e_n <= 0.9995 bimodal at every Kn; the curves meet at Kn ~ O(1)",
    }];

    fn runs(&self, p: &Ch2<ENSweeps>) -> Result<Vec<RunConfig>> {
        p.own.runs(p.common())
    }

    fn analyse(&self, p: &Ch2<ENSweeps>, runs: &[&Run]) -> Result<StageOutput> {
        let widths = p.common().table_widths.len();
        let sweep = sweep_shapes(&p.own.e_n, widths, runs)?;
        let curve = |rows: &[(ChannelStats, Shape)], f: fn(&Shape) -> Estimate| -> Vec<Pt> {
            rows.iter()
                .map(|(_, sh)| Pt::new(sh.kn.value, f(sh)))
                .collect()
        };
        let find = |e: f64| sweep.iter().find(|(x, _)| *x == e).map(|(_, r)| r);

        // (a) e_n = 1: T''(0) changes sign along Kn, near 0.01.
        let (part_a, kn_c, detail_a) = match find(1.0) {
            Some(rows) => {
                let pts = curve(rows, |s| s.t2);
                let (o, x) = sign_change(&pts, K_SIGMA);
                let o = match (o, x) {
                    (Outcome::Reproduced, Some(x))
                        if !(0.01 / KN_C_FACTOR..=0.01 * KN_C_FACTOR).contains(&x) =>
                    {
                        Outcome::NotReproduced
                    }
                    (o, _) => o,
                };
                (o, x, format!("e_n = 1 T''(0): {}", fmt_curve(&pts)))
            }
            None => (Outcome::Inconclusive, None, "no e_n = 1 sweep".into()),
        };
        // (b) every e_n <= 0.9995: T''(0) > 0 at every Kn.
        let mut parts_b = Vec::new();
        let mut detail_b = Vec::new();
        for (e, rows) in sweep.iter().filter(|(e, _)| *e <= 0.9995) {
            parts_b.extend(rows.iter().map(|(_, sh)| sh.t2.sign_part(true, K_SIGMA)));
            detail_b.push(format!(
                "e_n = {e} T''(0): {}",
                fmt_curve(&curve(rows, |s| s.t2))
            ));
        }
        let part_b = Part::all_of(parts_b);
        // (c) the e_n = 0.99 and e_n = 1 curves meet at the largest Kn (same widths).
        let (part_c, detail_c) = match (find(0.99), find(1.0)) {
            (Some(d), Some(el)) if !d.is_empty() && d.len() == el.len() => {
                let pick = |rows: &[(ChannelStats, Shape)], i: usize, f: fn(&Shape) -> Estimate| {
                    f(&rows[i].1)
                };
                // Sweep order follows the profile's width list; find smallest and largest Kn.
                let order: Vec<usize> = {
                    let mut idx: Vec<usize> = (0..d.len()).collect();
                    idx.sort_by(|&a, &b| el[a].1.kn.value.total_cmp(&el[b].1.kn.value));
                    idx
                };
                let (lo, hi) = (order[0], order[order.len() - 1]);
                let mut parts = Vec::new();
                let mut text = Vec::new();
                for (name, f) in [
                    ("Delta T", (|s: &Shape| s.delta_t) as fn(&Shape) -> Estimate),
                    ("T''(0)", |s: &Shape| s.t2),
                ] {
                    let low = pick(d, lo, f).minus(pick(el, lo, f));
                    let high = pick(d, hi, f).minus(pick(el, hi, f));
                    parts.push(meet_test(low, high));
                    text.push(format!(
                        "{name}(0.99) - {name}(1): {low} at Kn {}, {high} at Kn {}",
                        round_sig(el[lo].1.kn.value, 3),
                        round_sig(el[hi].1.kn.value, 3)
                    ));
                }
                (Part::all_of(parts), text.join("; "))
            }
            _ => (
                Part::new(Outcome::Inconclusive),
                "needs e_n = 0.99 and 1 on the same widths".into(),
            ),
        };
        let (o_b, o_c) = (part_b.outcome, part_c.outcome);
        let outcome = Part::all_of([Part::new(part_a), part_b, part_c]);
        let kn_c_est = Estimate::new(kn_c.unwrap_or(f64::NAN), f64::NAN);

        let points = sweep
            .iter()
            .flat_map(|(e, rows)| {
                rows.iter().map(move |(s, sh)| PointMetrics {
                    e_n: *e,
                    width: s.width,
                    n: s.n,
                    kn: rnd(sh.kn),
                    delta_t: rnd(sh.delta_t),
                    t2: rnd(sh.t2),
                    modality: sh.modality(),
                })
            })
            .collect();
        let metrics = Metrics {
            points,
            kn_c_elastic: kn_c.map(|x| round_sig(x, 2)),
        };
        let mut panel_a = Panel::new("(a) excess temperature (2.21)", "Kn", "Delta T").log_x();
        let mut panel_b =
            Panel::new("(b) centreline curvature (2.22)", "Kn", "T''(0) [g/W]").log_x();
        for (e, rows) in &sweep {
            panel_a = panel_a.with(curve_series(
                format!("e_n = {e}"),
                &curve(rows, |s| s.delta_t),
            ));
            panel_b = panel_b.with(curve_series(format!("e_n = {e}"), &curve(rows, |s| s.t2)));
        }
        let stats: Vec<&ChannelStats> = sweep
            .iter()
            .flat_map(|(_, r)| r.iter().map(|x| &x.0))
            .collect();
        Ok(StageOutput::new(&metrics)?
            .verdict(
                Verdict::of_part("C2.15", outcome, "Kn_c of e_n = 1 (T''(0) sign change)", kn_c_est)
                    .thesis("Kn_c ~ 0.01 for e_n = 1; Delta T, T''(0) > 0 at every Kn for e_n <= 0.9995; curves coincide at Kn ~ O(1)")
                    .criterion(format!(
                        "all of: (a) e_n = 1 T''(0) changes sign beyond {K_SIGMA} sigma along Kn, crossing (log-interpolated) within a factor {KN_C_FACTOR} of 0.01 [{part_a}]; \
                         (b) T''(0) > {K_SIGMA} sigma at every Kn for every e_n <= 0.9995 [{o_b}]; \
                         (c) for Delta T and T''(0), the e_n = 0.99 minus e_n = 1 difference at the largest Kn lies within {MEET_FRACTION} of the \
                         (resolved) difference at the smallest Kn, with its {K_SIGMA}-sigma interval [{o_c}]"
                    ))
                    .detail(format!("{detail_a}; {}; {detail_c}", detail_b.join("; "))),
            )
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(shape_assumption())
            .assume(format!(
                "Kn sweep: the Table 2.1 widths of the profile's shared channel block with N scaled to L/d = {} (nu_av = 0.01 kept), beta_w = {}. \
                 Kn on the axis is the shared channel analysis's (2.7).",
                p.common().length,
                p.own.beta_w
            ))
            .assume(
                "Relaxation of the widest channels takes O(1/Kn^2) collisions per particle (momentum and heat diffuse across W); \
                 at short profiles their profiles may not be steady (see the steady-state note), which mostly affects the smallest-Kn points.",
            )
            .assume(channel::steady_state_note(&stats)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(mean: f64, stderr: f64) -> MeanErr {
        MeanErr {
            mean,
            stderr,
            n: 10,
        }
    }

    #[test]
    fn folding_averages_mirror_bins_centre_outwards() {
        // Four bins at y = -0.375 .. 0.375: the fold pairs (1, 2) then (0, 3), errors of a mean
        // of two independent values (sqrt(2) e / 2).
        let y = [-0.375, -0.125, 0.125, 0.375];
        let v = [m(1.0, 0.2), m(2.0, 0.2), m(4.0, 0.2), m(3.0, 0.2)];
        let f = symmetrised(&y, &v);
        assert_eq!(f.len(), 2);
        assert_eq!(f[0].0, 0.125);
        assert!((f[0].1.value - 3.0).abs() < 1e-12 && (f[1].1.value - 2.0).abs() < 1e-12);
        assert!((f[0].1.stderr - 0.2 / 2f64.sqrt()).abs() < 1e-12);
        // An odd count keeps the centre bin alone.
        let f = symmetrised(
            &[-0.25, 0.0, 0.25],
            &[m(1.0, 0.1), m(5.0, 0.1), m(3.0, 0.1)],
        );
        assert_eq!((f[0].0, f[0].1.value), (0.0, 5.0));
        assert!((f[1].1.value - 2.0).abs() < 1e-12);
    }

    #[test]
    fn curves_meet_only_relative_to_a_resolved_low_kn_gap() {
        // Gap 1.0 +- 0.1 at small Kn: 0.05 +- 0.05 at large Kn is within 25 % (with 2 sigma).
        let low = Estimate::new(1.0, 0.1);
        assert_eq!(
            meet_test(low, Estimate::new(0.05, 0.05)).outcome,
            Outcome::Reproduced
        );
        assert_eq!(
            meet_test(low, Estimate::new(0.8, 0.1)).outcome,
            Outcome::NotReproduced
        );
        // No resolved gap at small Kn: nothing to compare with.
        let unresolved = Estimate::new(0.1, 0.1);
        assert_eq!(
            meet_test(unresolved, Estimate::new(0.0, 0.01)).outcome,
            Outcome::Inconclusive
        );
    }
}
