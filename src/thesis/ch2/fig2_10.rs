//! Fig. 2.10: (a) U_slip (2.18) and the centreline velocity U_0 against Kn (2.7) at
//! beta_w = -0.9 for e_n = 0.8 and 1; (b) density profiles nu(y) at W/d = 549.77, N = 3500
//! (L/d = 500) for e_n = 0.8, 0.99 and 1.
//!
//! The profile runs of panel (b) ([`Set`]) are also those of `fig2_11` (U(y)) and `fig2_13`
//! (N_1(y)), so they are computed once.

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2, ChannelCommon, ChannelStats, Dir, Pt};
use super::sweep::{fmt_parts, gate_parts, kn_values, refs, Keyed};
use super::{Chapter2, K_SIGMA};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// |Delta nu| below which a density profile counts as "nearly flat".
const FLAT_TOLERANCE: f64 = 0.1;

/// A set of profile runs at one (W/d, N_500) for several e_n.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Set {
    /// Channel width W/d.
    pub width: f64,
    /// Particle number at L/d = 500 (scaled to the profile's L).
    pub n: usize,
    /// Restitution coefficients.
    pub e_n: Vec<f64>,
}

impl Set {
    /// Runs of the set, one per e_n, in order.
    pub fn configs(&self, c: &ChannelCommon, beta_w: f64) -> Vec<RunConfig> {
        self.e_n
            .iter()
            .map(|&e| channel::channel_run(c, self.width, self.n, beta_w, e))
            .collect()
    }
}

/// The `fig2_10` stage.
pub struct Fig2_10;

/// Own block of `fig2_10`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughness (the thesis: -0.9).
    pub beta_w: f64,
    /// Restitution coefficients of the Kn sweeps of panel (a) (the thesis: 0.8, 1).
    pub e_n: Vec<f64>,
    /// Profile runs of panel (b) (the thesis: W/d = 549.77, N = 3500, e_n = 0.8, 0.99, 1).
    pub profiles: Set,
}

#[derive(Serialize)]
struct SweepMetrics {
    e_n: f64,
    kn: Vec<f64>,
    u_slip: Vec<Estimate>,
    u0: Vec<Estimate>,
}

#[derive(Serialize)]
struct ProfileMetrics {
    e_n: f64,
    kn: Estimate,
    delta_nu: Estimate,
}

#[derive(Serialize)]
struct Metrics {
    sweeps: Vec<SweepMetrics>,
    profiles: Vec<ProfileMetrics>,
    verdicts: Vec<(String, Outcome)>,
}

impl Chapter2 for Fig2_10 {
    type Own = Own;
    const ID: &'static str = "fig2_10";
    const TITLE: &'static str = "Fig. 2.10: U_slip and U_0 vs Kn for e_n = 0.8 and 1; nu(y) for e_n = 0.8, 0.99, 1 (beta_w = -0.9)";
    const CLAIMS: &'static [ClaimSpec] = &[
        ClaimSpec {
            id: "C2.9",
            statement: "U_slip rises with Kn at e_n = 1 but falls at e_n = 0.8; lower e_n gives larger U_slip and U_0",
        },
        ClaimSpec {
            id: "C2.10",
            statement: "nu(y) at e_n = 0.8 peaks at the centreline; e_n = 0.99 and 1 nearly flat",
        },
    ];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        let c = p.common();
        let mut runs = c.table_sweeps(p.own.e_n.iter().map(|&e| (p.own.beta_w, e)))?;
        runs.extend(p.own.profiles.configs(c, p.own.beta_w));
        Ok(runs)
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let c = p.common();
        let stats = channel::stats_of(runs)?;
        let m = c.table_widths.len();
        let n_sweep = p.own.e_n.len() * m;
        if stats.len() != n_sweep + p.own.profiles.e_n.len() {
            bail!("fig2_10: unexpected number of runs");
        }
        let (sweep, prof) = stats.split_at(n_sweep);
        let sweeps = Keyed::new(&p.own.e_n, sweep, m);
        let by_e = |e: f64| sweeps.get(e);
        let us = |g: &[ChannelStats]| channel::kn_curve(g, |s| s.u_slip);
        let u0 = |g: &[ChannelStats]| channel::kn_curve(g, |s| s.u0);

        // C2.9.
        let mut parts9: Vec<(String, Outcome)> = Vec::new();
        let mut details9 = Vec::new();
        let elastic = by_e(1.0);
        let inelastic = by_e(0.8);
        match elastic {
            Some(g) => parts9.push((
                "U_slip rises with Kn at e_n = 1".into(),
                channel::monotonic(&us(g), Dir::Increasing, K_SIGMA),
            )),
            None => parts9.push(("no e_n = 1 sweep".into(), Outcome::Inconclusive)),
        }
        match inelastic {
            Some(g) => parts9.push((
                "U_slip falls with Kn at e_n = 0.8".into(),
                channel::monotonic(&us(g), Dir::Decreasing, K_SIGMA),
            )),
            None => parts9.push(("no e_n = 0.8 sweep".into(), Outcome::Inconclusive)),
        }
        let mut head9 = Estimate::new(f64::NAN, f64::NAN);
        if let (Some(el), Some(inel)) = (elastic, inelastic) {
            for (name, f) in [
                (
                    "U_slip",
                    (|g: &[ChannelStats]| channel::kn_curve(g, |s| s.u_slip))
                        as fn(&[ChannelStats]) -> Vec<Pt>,
                ),
                ("U_0", |g: &[ChannelStats]| channel::kn_curve(g, |s| s.u0)),
            ] {
                let (o, d) = channel::above_at_same_x(&f(inel), &f(el), K_SIGMA);
                if name == "U_slip" {
                    if let Some((_, e)) = d.first() {
                        head9 = *e;
                    }
                }
                parts9.push((format!("{name}(e_n 0.8) > {name}(e_n 1)"), o));
                details9.push(format!(
                    "{name}(0.8) - {name}(1) at Kn: {}",
                    d.iter()
                        .map(|(x, e)| format!("{}: {e}", crate::analysis::fmt_sig(*x, 3)))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
        }
        for (e, g) in sweeps.iter() {
            details9.push(format!(
                "e_n {e}: U_slip(Kn) {}; U_0(Kn) {}",
                channel::fmt_curve(&us(g)),
                channel::fmt_curve(&u0(g))
            ));
        }
        let c29 = gate_parts(&parts9, &refs(sweep));

        // C2.10.
        let mut parts10: Vec<(String, Outcome)> = Vec::new();
        let mut tests10 = Vec::new();
        let mut details10 = Vec::new();
        let mut head10 = Estimate::new(f64::NAN, f64::NAN);
        for (e, s) in p.own.profiles.e_n.iter().zip(prof) {
            let dn = Estimate::from(s.delta_nu);
            details10.push(format!("e_n {e}: Kn {}, Delta nu {dn}", s.kn()));
            if *e <= 0.8 {
                head10 = dn;
                tests10.push(dn.sign_part(true, K_SIGMA));
                parts10.push((
                    format!("e_n {e}: centreline peak (Delta nu > 0)"),
                    tests10[tests10.len() - 1].outcome,
                ));
            } else {
                tests10.push(dn.match_part(0.0, FLAT_TOLERANCE, K_SIGMA));
                parts10.push((
                    format!("e_n {e}: nearly flat (|Delta nu| < {FLAT_TOLERANCE})"),
                    tests10[tests10.len() - 1].outcome,
                ));
            }
        }
        let c210 = channel::steady_gate_part(Part::all_of(tests10), &refs(prof));

        // Figure.
        let mut panel_a = Panel::new(
            format!("(a) beta_w = {}: U_slip and U_0", p.own.beta_w),
            "Kn",
            "U / sqrt(gW)",
        )
        .log_x();
        let mut sweep_metrics = Vec::new();
        for (e, g) in sweeps.iter() {
            panel_a = panel_a
                .with(channel::curve_series(format!("U_slip, e_n = {e}"), &us(g)))
                .with(channel::curve_series(format!("U_0, e_n = {e}"), &u0(g)));
            sweep_metrics.push(SweepMetrics {
                e_n: e,
                kn: kn_values(g),
                u_slip: g.iter().map(|s| channel::rounded(s.u_slip, 2)).collect(),
                u0: g.iter().map(|s| channel::rounded(s.u0, 2)).collect(),
            });
        }
        let mut panel_b = Panel::new(
            format!("(b) nu(y), W/d = {}", p.own.profiles.width),
            "y / W",
            "nu",
        );
        let mut profiles = Vec::new();
        for (e, s) in p.own.profiles.e_n.iter().zip(prof) {
            panel_b = panel_b.with(channel::profile_series(
                format!("e_n = {e}"),
                &s.profiles.y,
                &s.profiles.nu,
            ));
            profiles.push(ProfileMetrics {
                e_n: *e,
                kn: crate::analysis::temperature::rnd(s.kn()),
                delta_nu: channel::rounded(s.delta_nu, 2),
            });
        }
        let mut verdicts = parts9.clone();
        verdicts.extend(parts10.clone());
        Ok(StageOutput::new(&Metrics {
            sweeps: sweep_metrics,
            profiles,
            verdicts,
        })?
        .verdict(
            Verdict::of_part("C2.9", c29, "U_slip(e_n 0.8) - U_slip(e_n 1) at the smallest common Kn", head9)
                .thesis("U_slip increases with Kn at e_n = 1, decreases at e_n = 0.8; U_slip and U_0 larger at e_n = 0.8")
                .criterion(format!(
                    "runs at the E(t) plateau (else inconclusive) and all parts, differences beyond {K_SIGMA} sigma: monotonic = no resolved reversal and a resolved net change; larger = e_n = 0.8 curve (interpolated in log Kn) above the e_n = 1 curve at every common Kn. {}",
                    fmt_parts(&parts9)
                ))
                .detail(details9.join("; ")),
        )
        .verdict(
            Verdict::of_part("C2.10", c210, "Delta nu (2.19) at e_n = 0.8", head10)
                .thesis("density maximum at the centreline for e_n = 0.8; nearly uniform nu(y) for e_n = 0.99 and 1")
                .criterion(format!(
                    "runs at the E(t) plateau (else inconclusive); e_n <= 0.8: Delta nu > 0 beyond {K_SIGMA} sigma; other e_n: |Delta nu| within {FLAT_TOLERANCE} with its {K_SIGMA}-sigma interval. {}",
                    fmt_parts(&parts10)
                ))
                .detail(details10.join("; ")),
        )
        .figure(Figure::new(vec![panel_a, panel_b]))
        .assume(format!(
            "Kn on the {:?} definition (see tab2_1). Sweep widths {:?} at L/d = {} (N scaled from Table 2.1); profile runs at W/d = {}, N = {} at L/d = 500 (scaled to L/d = {}).",
            channel::KN_AXIS, c.table_widths, c.length, p.own.profiles.width, p.own.profiles.n, c.length
        ))
        .assume(format!("\"Nearly flat\" is |Delta nu| < {FLAT_TOLERANCE} (our choice; the thesis judges by eye). Delta nu = nu(0)/nu_av - 1 (2.19)."))
        .assume(channel::steady_state_note(&refs(&stats))))
    }
}
