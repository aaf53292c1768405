//! Table 2.1: the mean Knudsen number (2.7) of each (W/d, N) of the thesis's Knudsen sweeps,
//! at beta_w = -0.95, 0.95, 0 (e_n = 0.9999) and beta_w = 0 at e_n = 0.99, with both local
//! mean-free-path definitions beside the thesis's values.

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::channel::{self, table_row, Ch2, ChannelStats, KnDef, Pt, KN_AXIS};
use super::sweep::refs;
use super::{Chapter2, K_SIGMA};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel, Series};
use crate::scenes::RunConfig;
use crate::thesis::{fmt_sig, round_sig, ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// Relative agreement demanded of each Kn with the thesis's value: the thesis gives Kn to one
/// or two significant figures and does not define lambda(y), so 25 %.
const TOLERANCE: f64 = 0.25;

/// The `tab2_1` stage.
pub struct Tab21;

/// Own block of `tab2_1`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// The table's columns as (beta_w, e_n).
    pub columns: Vec<(f64, f64)>,
}

#[derive(Serialize)]
struct Row {
    width: f64,
    n: usize,
    bins: usize,
    beta_w: f64,
    e_n: f64,
    kn_flight: f64,
    kn_pec: f64,
    kn_lab: f64,
    kn_dilute: f64,
    kn_thesis: Option<f64>,
    ratio_flight: Option<f64>,
    ratio_pec: Option<f64>,
    plateau: bool,
    verdict: Outcome,
}

#[derive(Serialize)]
struct Metrics {
    kn_axis: KnDef,
    rows: Vec<Row>,
}

/// The thesis's Kn of a column, if it lists one.
fn thesis_kn(width: f64, beta_w: f64, e_n: f64) -> Option<f64> {
    let r = table_row(width)?;
    if e_n < 0.995 {
        return (beta_w == 0.0).then_some(r.kn_mixed_099).flatten();
    }
    if beta_w == -0.95 {
        Some(r.kn_smooth)
    } else if beta_w == 0.95 {
        Some(r.kn_rough)
    } else if beta_w == 0.0 {
        r.kn_mixed
    } else {
        None
    }
}

impl Chapter2 for Tab21 {
    type Own = Own;
    const ID: &'static str = "tab2_1";
    const TITLE: &'static str =
        "Table 2.1: mean Knudsen number of each (W/d, N), two mean-free-path definitions";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.1",
        statement: "Table 2.1: Kn (2.7) of each (W/d, N) at nu_av = 0.01, L/d = 500, for beta_w = -0.95, 0.95, 0 (e_n = 0.9999) and beta_w = 0, e_n = 0.99",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        p.common().table_sweeps(p.own.columns.iter().copied())
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let stats = channel::stats_of(runs)?;
        let axis = |s: &ChannelStats| s.kn();
        let mut rows = Vec::new();
        let mut details = Vec::new();
        let mut ratios = Vec::new();
        let mut parts = Vec::new();
        for s in &stats {
            let thesis = thesis_kn(s.width, s.beta_w, s.e_n);
            let ratio = |k: Estimate| thesis.map(|t| k.scale(1.0 / t));
            let rf = ratio(s.kn_flight.into());
            let rp = ratio(s.kn_pec.into());
            let r_axis = ratio(axis(s));
            let verdict = match r_axis {
                Some(r) => {
                    let part =
                        channel::steady_gate_part(r.match_part(1.0, TOLERANCE, K_SIGMA), &[s]);
                    let outcome = part.outcome;
                    if thesis.is_some() {
                        parts.push(part);
                    }
                    outcome
                }
                None => Outcome::Inconclusive,
            };
            if let (Some(t), Some(r)) = (thesis, r_axis) {
                ratios.push(r);
                details.push(format!(
                    "W {} b {} e {}: flight {} pec {} lab {} dilute {} thesis {} (ratio {})",
                    s.width,
                    s.beta_w,
                    s.e_n,
                    Estimate::from(s.kn_flight),
                    Estimate::from(s.kn_pec),
                    Estimate::from(s.kn_lab),
                    fmt_sig(s.kn_dilute, 3),
                    t,
                    r
                ));
            }
            rows.push(Row {
                width: s.width,
                n: s.n,
                bins: s.profiles.y.len(),
                beta_w: s.beta_w,
                e_n: s.e_n,
                kn_flight: round_sig(s.kn_flight.mean, 2),
                kn_pec: round_sig(s.kn_pec.mean, 2),
                kn_lab: round_sig(s.kn_lab.mean, 2),
                kn_dilute: round_sig(s.kn_dilute, 2),
                kn_thesis: thesis,
                ratio_flight: rf.map(|r| round_sig(r.value, 2)),
                ratio_pec: rp.map(|r| round_sig(r.value, 2)),
                plateau: s.plateau_reached,
                verdict,
            });
        }
        let outcome = Part::all_of(parts);
        let worst = ratios
            .iter()
            .copied()
            .max_by(|a, b| (a.value.ln().abs()).total_cmp(&b.value.ln().abs()))
            .unwrap_or(Estimate::new(f64::NAN, f64::NAN));
        let steady = channel::steady_state_note(&refs(&stats));

        let mut panels = Vec::new();
        for (col, &(beta_w, e_n)) in p.own.columns.iter().enumerate() {
            let sel: Vec<&ChannelStats> = stats
                .iter()
                .filter(|s| s.beta_w == beta_w && s.e_n == e_n)
                .collect();
            let pts = |f: &dyn Fn(&ChannelStats) -> Estimate| -> Vec<Pt> {
                sel.iter().map(|s| Pt::new(s.width, f(s))).collect()
            };
            let thesis: Vec<(f64, f64, Option<f64>)> = sel
                .iter()
                .filter_map(|s| thesis_kn(s.width, beta_w, e_n).map(|t| (s.width, t, None)))
                .collect();
            let mut dilute: Vec<(f64, f64)> = sel.iter().map(|s| (s.width, s.kn_dilute)).collect();
            dilute.sort_by(|a, b| a.0.total_cmp(&b.0));
            panels.push(
                Panel::new(
                    format!(
                        "({}) beta_w = {beta_w}, e_n = {e_n}",
                        (b'a' + col as u8) as char
                    ),
                    "W/d",
                    "Kn",
                )
                .log_x()
                .log_y()
                .with(channel::curve_series(
                    "lambda: flight length",
                    &pts(&|s| s.kn_flight.into()),
                ))
                .with(channel::curve_series(
                    "lambda: sqrt(pi T/2) x free time",
                    &pts(&|s| s.kn_pec.into()),
                ))
                .with(channel::curve_series(
                    "lambda: lab rms speed x free time",
                    &pts(&|s| s.kn_lab.into()),
                ))
                .with(Series::line("dilute 1/(2 sqrt2 n d)", dilute))
                .with(Series::points("thesis Table 2.1", thesis)),
            );
        }

        Ok(StageOutput::new(&Metrics { kn_axis: KN_AXIS, rows })?
            .verdict(
                Verdict::of_part("C2.1", outcome, "Kn / Kn_thesis furthest from 1 (axis lambda)", worst)
                    .thesis("Table 2.1 Kn (ratio 1)")
                    .criterion(format!(
                        "every listed (W/d, N, beta_w, e_n) at the E(t) plateau (else inconclusive): Kn/Kn_thesis within {}% of 1 with its {K_SIGMA}-sigma interval (outside: not reproduced); Kn on the axis definition {KN_AXIS:?}",
                        TOLERANCE * 100.0
                    ))
                    .detail(details.join("; ")),
            )
            .figure(Figure::new(panels))
            .assume(format!(
                "Kn axis of every chapter-2 stage: lambda(y) = {KN_AXIS:?} definition, sqrt(pi T(y)/2) x mean free time in the bin \
                 (2D Maxwellian mean peculiar speed times the time between pair collisions; flights binned where they end). The \
                 thesis does not define lambda(y). Reported beside it: the mean lab-frame displacement between successive pair \
                 collisions (Flight; shorter, since flights at Kn >~ 0.1 include wall reflections), the lab-frame rms speed (drift \
                 included) x free time (Lab), and the dilute-gas 1/(2 sqrt2 n d). The peculiar definition matches the thesis's \
                 beta_w = 0 columns; no peculiar-speed definition can reach its beta_w = -0.95 column (up to ~5x the dilute value, \
                 growing with the drift), which suggests the thesis's lambda included the mean flow (compare the Lab column). \
                 Kn = <lambda(y)>_y/W is the unweighted mean over bins (2.7)."
            ))
            .assume(format!(
                "Runs at L/d = {} with N = round(N_500 L/500) so nu_av = 0.01 is kept (the thesis reports that Q curves do not depend on L); \
                 widths at this profile: {:?}. Bins: floor(W/w), w = 4d for W/d >= 60 and 1.2d below; this reproduces Table 2.1's n_bin \
                 except 325 for W/d = 942.48, which does not match its own w = 4d (235 is used).",
                p.common().length, p.common().table_widths
            ))
            .assume("Pressure is kinetic only (rho <C_i C_j>); at nu_av = 0.01 the collisional part is O(nu) and neglected.")
            .assume(steady))
    }
}
