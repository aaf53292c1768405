//! Fig. 2.7: (a) mass-flow rate Q (2.16) against Kn (2.7) for several wall roughnesses at
//! e_n = 0.9999, with e_n = 1 at beta_w = -0.9 at two channel lengths; (b) U_slip (2.18) and
//! the centreline velocity U_0 against Kn at beta_w = -0.95.

use anyhow::Result;
use serde::Deserialize;

use super::channel::{
    channel_run, channel_run_scaled, kn_sweep_curve, table_row, ChannelCommon, ChannelStats, Dir,
    Turn,
};
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::step_agreement::same_shape;
use crate::analysis::{fmt_sig, key, Claim, ClaimSpec, Curve, Estimate, Keyed, RunSet};
use crate::observe::stats::MeanErr;
use crate::pipeline::{estimated_collisions, estimated_cpu_seconds, StageOutput};
use crate::plot::curves::curve_series;
use crate::plot::{Figure, Panel};

/// An extremum is "near" the thesis's Kn within this factor (the Table 2.1 Kn grid steps by a
/// factor 2-5).
const NEAR: f64 = 3.0;
/// The roughness whose extrema the thesis locates.
const SMOOTH: f64 = -0.95;
/// Table 2.1's widest channel, the one point below the thesis's Kn ~ 0.01 minimum.
const WIDEST: f64 = 5497.78;
/// Collisions per particle W/d = 5497.78 takes to settle from rest: E(t) overshoots its plateau
/// by 19 % and stays within 5 % of it after ~11000 collisions per particle at beta_w = -0.95
/// (7000 at -0.9; profiles/measure/relax-5497.78.ron, L/d = 20).
const WIDEST_SETTLING_CPP: f64 = 15000.0;

/// The `fig2_07` stage.
pub struct Fig2_07;

/// Own block of `fig2_07`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughnesses of panel (a).
    pub beta_w: Vec<f64>,
    /// Their restitution coefficient (0.9999).
    pub e_n: f64,
    /// Roughness of the elastic (e_n = 1) curves.
    pub elastic_beta_w: f64,
    /// Channel lengths of the elastic curves (the thesis: 500 and 1000).
    pub elastic_lengths: Vec<f64>,
}

static CLAIMS: [ClaimSpec; 2] = [
    ClaimSpec {
        id: "C2.5",
        statement: "Q(Kn) non-monotonic for beta_w = -0.95, -0.9, -0.8 (min near Kn ~ 0.01, max near Kn ~ 2.5 for -0.95), monotonic for beta_w > -0.6; Q falls as beta_w rises at fixed Kn; shape independent of L",
    },
    ClaimSpec {
        id: "C2.6",
        statement: "U_slip peaks near Kn ~ 2 for beta_w = -0.95; U_0 follows Q",
    },
];

impl Channel for Fig2_07 {
    type Own = Own;
    const ID: &'static str = "fig2_07";
    const TITLE: &'static str =
        "Fig. 2.7: Knudsen paradox, Q(Kn) for several beta_w; U_slip and U_0 at beta_w = -0.95";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        let mut set = c.kn_sweeps(p.beta_w.iter().map(|&b| (b, p.e_n)))?;
        for &l in &p.elastic_lengths {
            for (w, n) in c.table_pairs()? {
                let key = key!(beta_w = p.elastic_beta_w, e_n = 1.0, W = w, L = l);
                set.push(key, channel_run_scaled(c, l, w, n, p.elastic_beta_w, 1.0));
            }
        }
        Ok(set.require(key!(beta_w = SMOOTH, e_n = p.e_n)))
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let q = |b: f64| curve(r, b, p.e_n, "Q", |s| s.q);
        let mut c25 = Claim::new(&CLAIMS[0]);
        for &b in p.beta_w.iter().filter(|&&b| b != -0.6) {
            c25 = if b < -0.6 {
                c25.part(
                    format!("Q non-monotonic at beta_w = {b}"),
                    q(b).non_monotonic(K_SIGMA),
                )
            } else {
                c25.part(
                    format!("Q falls with Kn at beta_w = {b}"),
                    q(b).monotonic(Dir::Decreasing, K_SIGMA),
                )
            };
        }
        let q95 = q(SMOOTH);
        c25 = c25
            .part(
                "Q min near Kn 0.01",
                q95.extremum_near(Turn::Min, 0.01, NEAR, K_SIGMA),
            )
            .part(
                "Q max near Kn 2.5",
                q95.extremum_near(Turn::Max, 2.5, NEAR, K_SIGMA),
            );
        let mut sorted = p.beta_w.clone();
        sorted.sort_by(f64::total_cmp);
        for w in sorted.windows(2) {
            let (lo, hi) = (
                q(w[0]).on_our_axis("Kn (ours)"),
                q(w[1]).on_our_axis("Kn (ours)"),
            );
            c25 = c25.part(
                format!("Q(beta_w = {}) above Q(beta_w = {})", w[0], w[1]),
                lo.above(&hi, K_SIGMA),
            );
        }
        if let [l1, l2, ..] = p.elastic_lengths[..] {
            let mut pairs = Vec::new();
            for (w, _) in c.table_pairs()? {
                let at = |l: f64| r.one(&key!(beta_w = p.elastic_beta_w, e_n = 1.0, W = w, L = l));
                pairs.push((w, at(l1)?, at(l2)?));
            }
            pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
            let steps: Vec<(String, Estimate, Estimate, Vec<String>)> = pairs
                .windows(2)
                .map(|x| {
                    let step =
                        |a: &ChRun<'_>, b: &ChRun<'_>| Estimate::from(b.s.q).minus(a.s.q.into());
                    let unsteady = [x[0].1, x[0].2, x[1].1, x[1].2]
                        .iter()
                        .filter(|r| !r.s.plateau_reached)
                        .map(|r| r.s.label())
                        .collect();
                    (
                        format!("W/d = {} to {}", x[0].0, x[1].0),
                        step(x[0].1, x[1].1),
                        step(x[0].2, x[1].2),
                        unsteady,
                    )
                })
                .collect();
            c25 = c25.part(
                format!("Q(Kn) has the same shape at L/d = {l1} and {l2}"),
                same_shape(&steps, (l1, l2), K_SIGMA),
            );
        }
        let us = curve(r, SMOOTH, p.e_n, "U_slip", |s| s.u_slip);
        let u0 = curve(r, SMOOTH, p.e_n, "U_0", |s| s.u0);
        let c26 = Claim::new(&CLAIMS[1])
            .part(
                "U_slip max near Kn 2",
                us.extremum_near(Turn::Max, 2.0, NEAR, K_SIGMA),
            )
            .part("U_0 follows Q", q95.co_moves(&u0, K_SIGMA));

        let mut panel_a = Panel::new("(a) Q vs Kn", "Kn (ours)", "Q").log_x();
        for &b in &p.beta_w {
            panel_a = panel_a.with(curve_series(
                format!("beta_w = {b}, e_n = {}", p.e_n),
                &q(b).on_our_axis("Kn").plain(),
            ));
        }
        for &l in &p.elastic_lengths {
            let el = kn_sweep_curve(
                "Q",
                r.select(&key!(e_n = 1.0, L = l)).iter().map(|(_, x)| &x.s),
                |s| s.q,
            );
            panel_a = panel_a.with(curve_series(
                format!("beta_w = {}, e_n = 1, L/d = {l}", p.elastic_beta_w),
                &el.on_our_axis("Kn").plain(),
            ));
        }
        let panel_b = Panel::new(
            "(b) beta_w = -0.95: U_slip and U_0",
            "Kn (ours)",
            "U / sqrt(gW)",
        )
        .log_x()
        .with(curve_series("U_slip", &us.on_our_axis("Kn").plain()))
        .with(curve_series(
            "U_0 (inset in the thesis)",
            &u0.on_our_axis("Kn").plain(),
        ));
        let widest = c
            .sweep_pairs(SMOOTH, p.e_n)?
            .into_iter()
            .fold(0.0, |a, (w, _)| f64::max(a, w));
        let smallest = table_row(widest).map_or(f64::NAN, |r| r.kn_smooth);
        let widest_needed = match table_row(WIDEST) {
            Some(row) if widest < WIDEST => {
                let mut cfg = channel_run(c, WIDEST, row.n, SMOOTH, p.e_n);
                let l = &mut cfg.length;
                l.transient_cpp = l.transient_cpp.max(WIDEST_SETTLING_CPP);
                l.max_transient_cpp = l.max_transient_cpp.max(l.transient_cpp);
                let q_here = q95.sorted().first().map(|pt| pt.y);
                format!(
                    "The Kn ~ 0.01 minimum of Q at beta_w = -0.95 (C2.5) is out of range here: it needs W/d = {WIDEST} (Table 2.1 Kn {}) beside the widest run. At L/d = {} that run has N = {} and settles after ~{WIDEST_SETTLING_CPP} collisions per particle (measured), so it costs ~{:.1e} collisions, ~{:.0} CPU s at the assumed rate; the minimum must then be resolved beyond {K_SIGMA} sigma on both sides, against a standard error of Q of {} at the widest run here. The paper profile runs it.",
                    row.kn_smooth,
                    c.length,
                    cfg.scene.n(),
                    estimated_collisions(&cfg),
                    estimated_cpu_seconds(&cfg),
                    q_here.map_or("unknown".to_string(), |e| fmt_sig(e.stderr, 2))
                )
            }
            _ => String::new(),
        };
        Ok(StageOutput::new(&())?
            .verdict(c25.verdict())
            .verdict(c26.verdict())
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(format!(
                "Extrema are located on W/d and read on Table 2.1's Kn for beta_w = -0.95 (rule 1); comparisons between roughnesses use our Kn (see tab2_1). Widths {} at L/d = {} (N scaled from Table 2.1); the thesis's L/d = 500 and 1000 elastic check is run at L/d = {:?}. The widest channel run here has Table 2.1 Kn = {smallest} at beta_w = -0.95.",
                c.widths_note(), c.length, p.elastic_lengths
            ))
            .assume("beta_w = -0.6 is the thesis's boundary and is plotted but not judged.")
            .assume(widest_needed))
    }
}

/// The (beta_w, e_n) sweep's curve of `f` against Kn, on the thesis's axis where it has one.
fn curve(
    r: &Keyed<'_, ChRun<'_>>,
    beta_w: f64,
    e_n: f64,
    name: &str,
    f: fn(&ChannelStats) -> MeanErr,
) -> Curve {
    kn_sweep_curve(
        name,
        r.select(&key!(beta_w = beta_w, e_n = e_n))
            .iter()
            .map(|(_, x)| &x.s),
        f,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Outcome;

    fn step(v: f64) -> Estimate {
        Estimate::new(v, 1.0)
    }

    /// The same-shape test can hold (same signs, or flat at both), fail (opposite resolved
    /// signs beyond the Bonferroni threshold) and stay open (resolved at one length only).
    #[test]
    fn same_shape_holds_fails_and_stays_open() {
        let s = |a: f64, b: f64| (String::from("w"), step(a), step(b), vec![]);
        let l = (100.0, 200.0);
        assert_eq!(
            same_shape(&[s(5.0, 4.0), s(-3.0, -6.0)], l, 2.0).outcome,
            Outcome::Reproduced
        );
        assert_eq!(
            same_shape(&[s(0.5, -0.3), s(5.0, 4.0)], l, 2.0).outcome,
            Outcome::Reproduced
        );
        assert_eq!(
            same_shape(&[s(5.0, -4.0), s(5.0, 4.0)], l, 2.0).outcome,
            Outcome::NotReproduced
        );
        assert_eq!(
            same_shape(&[s(5.0, 0.5), s(5.0, 4.0)], l, 2.0).outcome,
            Outcome::Inconclusive
        );
    }
}
