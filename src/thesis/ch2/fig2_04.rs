//! Fig. 2.4: kinetic energy per particle E(t) (2.15) for smooth (beta_w = -0.95) and rough
//! (beta_w = 0.95) walls at two Kn each, e_n = 0.9999.

use std::iter::zip;

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use super::channel::ChannelCommon;
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::curve::matches;
use crate::analysis::relaxation::settling;
use crate::analysis::relaxation::window_mean;
use crate::analysis::{key, Claim, ClaimSpec, Estimate, Keyed, Needs, Outcome, RunSet, Test};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel, Series};

/// "A few hundred collisions per particle": E is compared over [EARLY_CPP, 2 EARLY_CPP].
const EARLY_CPP: f64 = 300.0;
/// Relative agreement of that early mean with the sampling-window mean.
const TOLERANCE: f64 = 0.05;

/// The `fig2_04` stage.
pub struct Fig2_04;

/// Own block of `fig2_04`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughnesses (panels).
    pub beta_w: Vec<f64>,
    /// Two Table 2.1 widths per panel.
    pub widths: Vec<f64>,
    /// Restitution coefficient.
    pub e_n: f64,
}

/// Band about the plateau E(t) must stay in to count as settled (the relaxation metric).
const SETTLED: f64 = 0.05;

/// One run's relaxation: where E(t) settles on its plateau.
#[derive(Serialize)]
struct Relaxation {
    beta_w: f64,
    width: f64,
    /// Collisions per particle after which E stays within 5 % of its plateau (None: not
    /// settled within the record).
    settled_cpp: Option<f64>,
}

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.2",
    statement:
        "E(t) reaches a statistical steady state after a few hundred collisions per particle",
}];

impl Channel for Fig2_04 {
    type Own = Own;
    const ID: &'static str = "fig2_04";
    const TITLE: &'static str = "Fig. 2.4: E(t) per particle, smooth and rough walls";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        let mut set = RunSet::new();
        for &b in &p.beta_w {
            set.extend(c.width_sweep(b, p.e_n, &p.widths)?);
        }
        Ok(set)
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let (mut claim, mut panels) = (Claim::new(&CLAIMS[0]), Vec::new());
        let mut relaxation = Vec::new();
        for (i, &b) in p.beta_w.iter().enumerate() {
            let title = format!("({}) beta_w = {b}", (b'a' + i as u8) as char);
            let mut panel = Panel::new(title, "collisions per particle", "E(t) / (g W)");
            for (_, x) in r.select(&key!(beta_w = b)).iter() {
                let e = energy(x, c.g)?;
                relaxation.push(Relaxation {
                    beta_w: b,
                    width: x.s.width,
                    settled_cpp: settling(&e, SETTLED).map(|t| t.round()),
                });
                let name = format!("E steady at beta_w = {b}, W/d = {}", x.s.width);
                claim = claim.part(name, steady(&e, x));
                let label = format!("W/d = {} (Kn = {:.3})", x.s.width, x.s.kn().value);
                panel = panel.with(Series::line(label, e));
            }
            panels.push(panel);
        }
        Ok(StageOutput::new(&relaxation)?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume("Metrics: each run's relaxation, the collisions per particle after which every one of 100 block means of E(t) stays within 5 % of E_inf, the mean of the last 15 % of the record (wide channels overshoot their plateau before settling). It is what sets each width's transient.")
            .assume("Initial state: the particles start from a Maxwellian at temperature T_0 = max(gW, 1) (d = m = 1; the channel scene's initial velocities), so E(0) = T_0 / (gW) in the scaled units of E(t); the thesis does not give its initial temperature.")
            .assume("E(t) = sum (c_x^2 + c_y^2)/(2N) in the lab frame (2.15), scaled by gW. Each run is judged on its own: the engine's plateau detector (two halves of the last half of E(t) agree) gates it, and its mean E over 300-600 collisions per particle must match its sampling-window mean (errors from 5 block means of each window). Every run must hold (an intersection of tests), so no family correction applies (rule 5)."))
    }
}

/// A run's E(t) (2.15) scaled by gW, against collisions per particle.
fn energy(x: &ChRun<'_>, g: f64) -> Result<Vec<(f64, f64)>> {
    let Some(s) = &x.run.result.series else {
        bail!("fig2_04: run {} has no E(t) series", x.s.label());
    };
    let scale = 1.0 / (g * x.s.width);
    Ok(zip(&s.cpp, &s.energy)
        .map(|(t, e)| (*t, e * scale))
        .collect())
}

/// One run's test on its E(t) record `e`: the early-window mean against the sampling window's
/// (errors from block means, [`window_mean`]), gated on the run's own plateau.
fn steady(e: &[(f64, f64)], x: &ChRun<'_>) -> Test {
    let (lo, hi) = (EARLY_CPP, 2.0 * EARLY_CPP);
    let what = format!("(E over {lo}-{hi} cpp - E sampled) / E sampled");
    let window = |a: f64, b: f64| -> Vec<f64> {
        e.iter()
            .filter(|p| p.0 >= a && p.0 < b)
            .map(|p| p.1)
            .collect()
    };
    let (early, late) = (window(lo, hi), window(x.s.transient_cpp, f64::INFINITY));
    let end = e.last().map_or(0.0, |p| p.0);
    let test = if end < hi {
        let why = format!("out of range at this profile: E(t) to {hi} collisions per particle (the run ends at {end:.0})");
        let crit = format!("{what} within {TOLERANCE} needs {why}.");
        let recorded = Estimate::new(end.round(), 0.0);
        Test::new(Outcome::Inconclusive, crit)
            .deciding("collisions per particle recorded", recorded)
            .needs(Needs::Other(why))
    } else {
        let (a, b) = (window_mean(&early), window_mean(&late));
        matches(
            &what,
            a.minus(b).scale(1.0 / b.value),
            0.0,
            TOLERANCE,
            K_SIGMA,
        )
    };
    test.gated(&x.unsteady())
}
