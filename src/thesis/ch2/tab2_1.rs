//! Table 2.1: the mean Knudsen number (2.7) of each (W/d, N) of the thesis's Knudsen sweeps,
//! at beta_w = -0.95, 0.95, 0 (e_n = 0.9999) and beta_w = 0 at e_n = 0.99, with both local
//! mean-free-path definitions beside the thesis's values.

use anyhow::Result;
use serde::Deserialize;

use super::channel::{self, ChannelCommon, ChannelStats, Pt, KN_AXIS};
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::axis::ThesisAxis;
use crate::analysis::curve::matches;
use crate::analysis::{fmt_sig, key, Claim, ClaimSpec, Estimate, Keyed, RunSet, Test};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel, Series};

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

/// The thesis's Kn of a column at a width, if Table 2.1 lists one.
fn thesis_kn(width: f64, beta_w: f64, e_n: f64) -> Option<f64> {
    ThesisAxis::table_2_1(beta_w, e_n)?.at(width)
}

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.1",
    statement: "Table 2.1: Kn (2.7) of each (W/d, N) at nu_av = 0.01, L/d = 500, for beta_w = -0.95, 0.95, 0 (e_n = 0.9999) and beta_w = 0, e_n = 0.99",
}];

impl Channel for Tab21 {
    type Own = Own;
    const ID: &'static str = "tab2_1";
    const TITLE: &'static str =
        "Table 2.1: mean Knudsen number of each (W/d, N), two mean-free-path definitions";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        c.kn_sweeps(p.columns.iter().copied())
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        for &(beta_w, e_n) in &p.columns {
            let mut points = Vec::new();
            for (_, x) in r.select(&key!(beta_w = beta_w, e_n = e_n)).iter() {
                let s = &x.s;
                let Some(t) = thesis_kn(s.width, beta_w, e_n) else {
                    continue;
                };
                let ratio = s.kn().scale(1.0 / t);
                let unsteady: Vec<String> = (!s.plateau_reached)
                    .then(|| s.label())
                    .into_iter()
                    .collect();
                let test =
                    matches("Kn / Kn_thesis", ratio, 1.0, TOLERANCE, K_SIGMA).gated(&unsteady);
                let beside = format!(
                    "{t} (ours: flight {}, lab {}, dilute {})",
                    Estimate::from(s.kn_flight),
                    Estimate::from(s.kn_lab),
                    fmt_sig(s.kn_dilute, 3)
                );
                points.push((
                    format!("W/d = {}, N = {}", s.width, s.n),
                    Some(beside),
                    test,
                ));
            }
            let criterion = format!(
                "at every listed width, our Kn ({KN_AXIS:?} lambda) over the thesis's within {}% of 1 with its {K_SIGMA}-sigma interval (refuted when wholly outside); runs short of the E(t) plateau are inconclusive.",
                TOLERANCE * 100.0
            );
            claim = claim.part(
                format!("Kn at beta_w = {beta_w}, e_n = {e_n}"),
                Test::every(criterion, points),
            );
        }
        let stats: Vec<&ChannelStats> = r.all().into_iter().map(|x| &x.s).collect();
        let steady = channel::steady_state_note(&stats);

        let mut panels = Vec::new();
        for (col, &(beta_w, e_n)) in p.columns.iter().enumerate() {
            let sel: Vec<&ChannelStats> = r
                .select(&key!(beta_w = beta_w, e_n = e_n))
                .iter()
                .map(|(_, x)| &x.s)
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

        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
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
                 widths at this profile: {}. Bins: floor(W/w), w = 4d for W/d >= 60 and 1.2d below; this reproduces Table 2.1's n_bin \
                 except 325 for W/d = 942.48, which does not match its own w = 4d (235 is used).",
                c.length, c.widths_note()
            ))
            .assume("Pressure is kinetic only (rho <C_i C_j>); at nu_av = 0.01 the collisional part is O(nu) and neglected.")
            .assume(steady))
    }
}
