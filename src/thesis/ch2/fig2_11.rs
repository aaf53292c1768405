//! Fig. 2.11: (a) velocity profiles U(y) at Kn ~ 0.1 (W/d = 549.77, N = 3500 at L/d = 500)
//! for e_n = 0.8, 0.99 and 1 (the runs of `fig2_10` panel (b)); (b) density profiles nu(y) at
//! e_n = 0.8 for Kn = 0.14 and 1.14 ((W/d, N) = (549.77, 3500) and (196.35, 1250)); beta_w = -0.9.
//!
//! Homogeneity of nu(y) is measured by |Delta nu| (2.19), the relative excess of the centreline
//! density over the mean.

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2, ChannelStats};
use super::runs::Set;
use super::sweep::{fmt_parts, refs, relative, with_profiles};
use super::{Chapter2, K_SIGMA};
use crate::analysis::temperature::rnd;
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// The `fig2_11` stage.
pub struct Fig2_11;

/// Own block of `fig2_11`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughness (the thesis: -0.9).
    pub beta_w: f64,
    /// Velocity-profile runs of panel (a) (as `fig2_10`'s `profiles`).
    pub velocity: Set,
    /// Restitution coefficient of panel (b) (the thesis: 0.8).
    pub density_e_n: f64,
    /// (W/d, N at L/d = 500) of panel (b), two or more Kn.
    pub density: Vec<(f64, usize)>,
}

#[derive(Serialize)]
struct RunMetrics {
    e_n: f64,
    width: f64,
    kn: Estimate,
    u0: Estimate,
    u_slip: Estimate,
    delta_nu: Estimate,
}

#[derive(Serialize)]
struct Metrics {
    velocity: Vec<RunMetrics>,
    density: Vec<RunMetrics>,
    verdicts: Vec<(String, Outcome)>,
}

fn metrics(s: &ChannelStats) -> RunMetrics {
    RunMetrics {
        e_n: s.e_n,
        width: s.width,
        kn: rnd(s.kn()),
        u0: channel::rounded(s.u0, 2),
        u_slip: channel::rounded(s.u_slip, 2),
        delta_nu: channel::rounded(s.delta_nu, 2),
    }
}

fn abs(e: Estimate) -> Estimate {
    Estimate::new(e.value.abs(), e.stderr)
}

impl Chapter2 for Fig2_11 {
    type Own = Own;
    const ID: &'static str = "fig2_11";
    const TITLE: &'static str = "Fig. 2.11: U(y) at Kn ~ 0.1 for e_n = 0.8, 0.99, 1; nu(y) at two Kn for e_n = 0.8 (beta_w = -0.9)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.11",
        statement: "larger Kn gives a more homogeneous nu(y)",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        let c = p.common();
        let mut runs = p.own.velocity.configs(c, p.own.beta_w);
        runs.extend(
            p.own
                .density
                .iter()
                .map(|&(w, n)| channel::channel_run(c, w, n, p.own.beta_w, p.own.density_e_n)),
        );
        Ok(runs)
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let c = p.common();
        let stats = channel::stats_of(runs)?;
        let nv = p.own.velocity.e_n.len();
        if stats.len() != nv + p.own.density.len() || p.own.density.len() < 2 {
            bail!("fig2_11 needs its velocity runs and at least two density runs");
        }
        let (vel, den) = stats.split_at(nv);

        // C2.11: |Delta nu| falls from each Kn to the next larger one.
        let mut sorted: Vec<&ChannelStats> = den.iter().collect();
        sorted.sort_by(|a, b| a.kn().value.total_cmp(&b.kn().value));
        let mut parts: Vec<(String, Outcome)> = Vec::new();
        let mut tests = Vec::new();
        let mut head = Estimate::new(f64::NAN, f64::NAN);
        for w in sorted.windows(2) {
            let d = abs(w[0].delta_nu.into()).minus(abs(w[1].delta_nu.into()));
            if head.value.is_nan() {
                head = d;
            }
            parts.push((
                format!(
                    "|Delta nu|(Kn {}) - |Delta nu|(Kn {}) = {d}",
                    crate::analysis::fmt_sig(w[0].kn().value, 3),
                    crate::analysis::fmt_sig(w[1].kn().value, 3)
                ),
                d.sign_test(true, K_SIGMA),
            ));
            tests.push(d.sign_part(true, K_SIGMA));
        }
        let outcome = channel::steady_gate_part(Part::all_of(tests), &refs(den));

        let panel_a = with_profiles(
            Panel::new(
                format!("(a) U(y), W/d = {}", p.own.velocity.width),
                "y / W",
                "U / sqrt(gW)",
            ),
            vel,
            |s| format!("e_n = {}, Kn = {:.3}", s.e_n, s.kn().value),
            |s| &s.profiles.u,
        );
        let mut panel_b = Panel::new(
            format!("(b) nu(y), e_n = {}", p.own.density_e_n),
            "y / W",
            "nu / nu_av",
        );
        for s in den {
            panel_b = panel_b.with(channel::profile_series(
                format!("Kn = {:.3} (W/d = {})", s.kn().value, s.width),
                &s.profiles.y,
                &relative(&s.profiles.nu, s.nu_av),
            ));
        }
        Ok(StageOutput::new(&Metrics {
            velocity: vel.iter().map(metrics).collect(),
            density: den.iter().map(metrics).collect(),
            verdicts: parts.clone(),
        })?
        .verdict(
            Verdict::of_part("C2.11", outcome, "|Delta nu|(smaller Kn) - |Delta nu|(larger Kn)", head)
                .thesis("nu(y) more homogeneous at Kn = 1.14 than at Kn = 0.14 (e_n = 0.8)")
                .criterion(format!(
                    "density runs at the E(t) plateau (else inconclusive); |Delta nu| (2.19) at each Kn exceeds that at the next larger Kn beyond {K_SIGMA} sigma. {}",
                    fmt_parts(&parts)
                )),
        )
        .figure(Figure::new(vec![panel_a, panel_b]))
        .assume(format!(
            "Homogeneity measured by |Delta nu| = |nu(0)/nu_av - 1| (our choice; the thesis judges by eye). Kn on the {:?} definition. Runs at L/d = {} with N scaled from L/d = 500: velocity (W/d, N) = ({}, {}), density {:?}.",
            channel::KN_AXIS, c.length, p.own.velocity.width, p.own.velocity.n, p.own.density
        ))
        .assume(channel::steady_state_note(&refs(&stats))))
    }
}
