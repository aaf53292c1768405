//! Table 2.1: the mean Knudsen number (2.7) of each (W/d, N) of the thesis's Knudsen sweeps,
//! at beta_w = -0.95, 0.95, 0 (e_n = 0.9999) and beta_w = 0 at e_n = 0.99, with both local
//! mean-free-path definitions beside the thesis's values. The axis of every chapter-2 stage is
//! the Enskog local lambda ([`crate::analysis::mean_free_path`]); the thesis does not define its
//! lambda, so D2.1 is reported with each definition's ratio and judged inconclusive.

use anyhow::Result;
use serde::Deserialize;

use super::channel::{self, ChannelCommon, ChannelStats, Pt, KN_AXIS};
use super::{ChRun, Channel};
use crate::analysis::axis::ThesisAxis;
use crate::analysis::{
    fmt_sig, key, Claim, ClaimSpec, Estimate, Keyed, Needs, Outcome, RunSet, Test,
};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel, Series};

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

/// Why D2.1 cannot be judged.
const NO_LAMBDA: &str = "the thesis does not define lambda";

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "D2.1",
    statement: "diagnostic, not counted: Table 2.1's Kn (2.7) of each (W/d, N) at nu_av = 0.01, L/d = 500, for beta_w = -0.95, 0.95, 0 (e_n = 0.9999) and beta_w = 0, e_n = 0.99, beside ours under several lambda definitions (the thesis does not define lambda, so no part can be reproduced or refuted: rule 11; was C2.1 until 2026-12-24)",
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
                let r = |m: crate::observe::stats::MeanErr| Estimate::from(m).scale(1.0 / t);
                let mut test = Test::new(Outcome::Inconclusive, "reported, not judged")
                    .deciding("Kn (Enskog) / Kn_thesis", ratio)
                    .threshold("none: the thesis does not define lambda")
                    .needs(Needs::Other(NO_LAMBDA.to_string()))
                    .not_judged();
                if !s.plateau_reached {
                    test.criterion.push_str(" (run short of the E(t) plateau)");
                }
                let beside = format!(
                    "{t} (our Kn / thesis: Enskog {}, peculiar {}, flight {}, lab {}, dilute {})",
                    r(s.kn_enskog),
                    r(s.kn_pec),
                    r(s.kn_flight),
                    r(s.kn_lab),
                    fmt_sig(s.kn_dilute / t, 3)
                );
                points.push((
                    format!("W/d = {}, N = {}", s.width, s.n),
                    Some(beside),
                    test,
                ));
            }
            let criterion = format!(
                "revised 2026-12-23 after review; from thesis line 380 (lambda varies across the channel; its definition is not given): at every listed width, our Kn on the {KN_AXIS:?} lambda over the thesis's is reported beside the ratios of the other definitions, and not judged: inconclusive, {NO_LAMBDA}. Before, our Kn was matched within 25 % of the thesis's on a definition chosen by comparing with Table 2.1."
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
                    "lambda: Enskog 1/(2 sqrt2 n d chi(nu)) (axis)",
                    &pts(&|s| s.kn_enskog.into()),
                ))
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
                "Kn axis of every chapter-2 stage (revised 2026-12-23 after review; from thesis lines 380-382): lambda(y) = {KN_AXIS:?}, \
                 the local Enskog mean free path of hard disks 1/(2 sqrt2 n(y) d chi(nu(y))), chi = (1 - 7 nu/16)/(1 - nu)^2 (Henderson), \
                 n(y) = 4 nu(y)/(pi d^2), fixed from kinetic theory (mean speed over the Enskog collision frequency), not from Table 2.1; \
                 Kn = <lambda(y)>_y/W is the unweighted mean over bins (2.7), per batch, empty bins left out. The thesis does not define \
                 lambda(y), so D2.1 is inconclusive with the ratios shown. Before this revision the axis was the peculiar definition \
                 sqrt(pi T(y)/2) x mean free time, chosen after comparing definitions with Table 2.1 (commit a5e6600). Reported beside \
                 it: peculiar; the mean lab-frame displacement between successive pair collisions (Flight; flights binned where they \
                 end); the lab-frame rms speed (drift included) x free time (Lab); the dilute-gas 1/(2 sqrt2 n d) (Dilute). Features \
                 of other stages are located on W/d and mapped through Table 2.1 where it has a column (rule 1); our Kn is shown \
                 beside."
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
