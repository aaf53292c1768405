//! Fig. 2.9: phase diagram in the (beta_w, 1 - e_n) plane of Delta Q (2.17), the
//! Knudsen-paradox rise Q_max(Kn != 0) - Q_min of Q(Kn), on a small grid (runs shared with
//! fig2_07 and fig2_08 where the grid points coincide).

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2, Dir, Pt};
use super::sweep::refs;
use super::{Chapter2, K_SIGMA};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel, Series};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// The thesis's boundaries: Delta Q > 0 only for e_n above this ...
const E_N_EDGE: f64 = 0.989;
/// ... and beta_w below this.
const BETA_EDGE: f64 = -0.6;

/// The `fig2_09` stage.
pub struct Fig2_09;

/// Own block of `fig2_09`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughnesses of the grid.
    pub beta_w: Vec<f64>,
    /// Restitution coefficients of the grid.
    pub e_n: Vec<f64>,
}

#[derive(Serialize)]
struct Cell {
    beta_w: f64,
    e_n: f64,
    predicted_rise: bool,
    delta_q: f64,
    verdict: Outcome,
}

#[derive(Serialize)]
struct Metrics {
    cells: Vec<Cell>,
}

/// Delta Q (2.17): the largest Q at Kn above the minimum's Kn minus the minimum of the sampled
/// curve, with the two points' combined error (0 with its error when the minimum is the last
/// point).
fn delta_q(pts: &[Pt]) -> Estimate {
    let mut p: Vec<Pt> = pts
        .iter()
        .copied()
        .filter(|p| p.y.value.is_finite())
        .collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x));
    let Some((i, min)) = p
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.y.value.total_cmp(&b.1.y.value))
    else {
        return Estimate::new(f64::NAN, f64::NAN);
    };
    match p[i + 1..]
        .iter()
        .max_by(|a, b| a.y.value.total_cmp(&b.y.value))
    {
        Some(max) => max.y.minus(min.y),
        None => Estimate::new(0.0, min.y.stderr),
    }
}

impl Chapter2 for Fig2_09 {
    type Own = Own;
    const ID: &'static str = "fig2_09";
    const TITLE: &'static str = "Fig. 2.9: phase diagram of Delta Q in the (beta_w, 1 - e_n) plane";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.8",
        statement: "Delta Q > 0 (Knudsen minimum) only for e_n > ~0.989 and beta_w < ~-0.6",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        let grid = p
            .own
            .beta_w
            .iter()
            .flat_map(|&b| p.own.e_n.iter().map(move |&e| (b, e)));
        p.common().table_sweeps(grid)
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let stats = channel::stats_of(runs)?;
        let m = p.common().table_widths.len().max(1);
        let mut cells = Vec::new();
        let mut details = Vec::new();
        let mut inset = Panel::new("Q vs Kn on the grid", "Kn", "Q").log_x();
        let (mut rise_pts, mut mono_pts, mut open_pts) = (Vec::new(), Vec::new(), Vec::new());
        let mut n_rise_resolved = 0usize;
        let mut gates = Vec::new();
        for (g, (b, e)) in stats.chunks(m).zip(
            p.own
                .beta_w
                .iter()
                .flat_map(|&b| p.own.e_n.iter().map(move |&e| (b, e))),
        ) {
            let q = channel::kn_curve(g, |s| s.q);
            let dq = delta_q(&q);
            let predicted = e > E_N_EDGE && b < BETA_EDGE;
            let raw = if predicted {
                channel::non_monotonic(&q, K_SIGMA)
            } else {
                channel::monotonic(&q, Dir::Decreasing, K_SIGMA)
            };
            let gated = channel::steady_gate_part(Part::new(raw), &refs(g));
            let verdict = gated.outcome;
            gates.push(gated);
            let resolved_rise = channel::non_monotonic(&q, K_SIGMA) == Outcome::Reproduced;
            if resolved_rise {
                n_rise_resolved += 1;
            }
            let y = 1.0 - e;
            match (
                resolved_rise,
                channel::monotonic(&q, Dir::Decreasing, K_SIGMA),
            ) {
                (true, _) => rise_pts.push((b, y)),
                (false, Outcome::Reproduced) => mono_pts.push((b, y)),
                _ => open_pts.push((b, y)),
            }
            details.push(format!(
                "beta_w {b}, e_n {e}: Delta Q {dq}, predicted {}, {verdict}; Q(Kn): {}",
                if predicted {
                    "Delta Q > 0"
                } else {
                    "monotonic"
                },
                channel::fmt_curve(&q)
            ));
            inset = inset.with(channel::curve_series(
                format!("beta_w = {b}, e_n = {e}"),
                &q,
            ));
            cells.push(Cell {
                beta_w: b,
                e_n: e,
                predicted_rise: predicted,
                delta_q: crate::analysis::round_sig(dq.value, 1),
                verdict,
            });
        }
        let outcome = Part::all_of(gates);
        let mut phase = Panel::new(
            "Phase diagram: Delta Q > 0 (resolved non-monotonic Q) vs monotonic",
            "beta_w",
            "1 - e_n",
        )
        .log_y();
        for (label, pts) in [
            ("Delta Q > 0 (resolved)", rise_pts),
            ("monotonic (resolved)", mono_pts),
            ("unresolved", open_pts),
        ] {
            if !pts.is_empty() {
                phase = phase.with(Series::points(
                    label,
                    pts.into_iter().map(|(x, y)| (x, y, None)),
                ));
            }
        }
        phase = phase
            .with(Series::line(
                format!("thesis boundary e_n = {E_N_EDGE}"),
                [(-1.0, 1.0 - E_N_EDGE), (BETA_EDGE, 1.0 - E_N_EDGE)],
            ))
            .with(Series::line(
                format!("thesis boundary beta_w = {BETA_EDGE}"),
                [(BETA_EDGE, 1e-5), (BETA_EDGE, 1.0 - E_N_EDGE)],
            ));
        Ok(StageOutput::new(&Metrics { cells })?
            .verdict(
                Verdict::of_part("C2.8", outcome, "grid cells with a resolved Knudsen minimum (Delta Q > 0)", Estimate::new(n_rise_resolved as f64, 0.0))
                    .thesis("Delta Q > 0 for e_n > 0.989 and beta_w < -0.6; Delta Q = 0 elsewhere")
                    .criterion(format!(
                        "every grid cell at the E(t) plateau (else inconclusive) and as predicted beyond {K_SIGMA} sigma: cells with e_n > {E_N_EDGE} and beta_w < {BETA_EDGE} non-monotonic Q(Kn) (a resolved interior extremum), all others monotonically decreasing (no resolved reversal, resolved net fall). Delta Q (2.17) is reported per cell (biased upward by noise: it picks extremes)"
                    ))
                    .detail(details.join("; ")),
            )
            .figure(Figure::new(vec![phase, inset]))
            .assume(format!(
                "Grid beta_w {:?} x e_n {:?}, widths {:?} at L/d = {}. Delta Q > 0 is judged through the non-monotonic trend test, not the Delta Q point estimate.",
                p.own.beta_w,
                p.own.e_n,
                p.common().table_widths,
                p.common().length
            ))
            .assume(channel::steady_state_note(&refs(&stats))))
    }
}
