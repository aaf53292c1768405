//! Fig. 2.11: (a) velocity profiles U(y) at Kn ~ 0.1 (W/d = 549.77, N = 3500 at L/d = 500)
//! for e_n = 0.8, 0.99 and 1 (the runs of `fig2_10` panel (b)); (b) density profiles nu(y) at
//! e_n = 0.8 for Kn = 0.14 and 1.14 ((W/d, N) = (549.77, 3500) and (196.35, 1250)); beta_w = -0.9.
//!
//! Homogeneity of nu(y) is measured by |Delta nu| (2.19), the relative excess of the centreline
//! density over the mean.

use anyhow::Result;
use serde::Deserialize;

use super::channel::{channel_run, kn_sweep_curve, profile_series, ChannelCommon, Dir, Set};
use super::sweep::relative;
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, RunSet};
use crate::observe::stats::MeanErr;
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel};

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

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.11",
    statement: "larger Kn gives a more homogeneous nu(y)",
}];

impl Channel for Fig2_11 {
    type Own = Own;
    const ID: &'static str = "fig2_11";
    const TITLE: &'static str = "Fig. 2.11: U(y) at Kn ~ 0.1 for e_n = 0.8, 0.99, 1; nu(y) at two Kn for e_n = 0.8 (beta_w = -0.9)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        let mut set = p.velocity.runs(c, p.beta_w).tagged("panel", "a");
        let (b, e) = (p.beta_w, p.density_e_n);
        for &(w, n) in &p.density {
            let k = key!(panel = "b", beta_w = b, e_n = e, W = w);
            set.push(k, channel_run(c, w, n, b, e));
        }
        Ok(set.require(key!(panel = "b")))
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let panel = |t: &str| r.select(&key!(panel = t));
        let den = panel("b");
        let abs = |s: &super::channel::ChannelStats| MeanErr {
            mean: s.delta_nu.mean.abs(),
            ..s.delta_nu
        };
        let homog = kn_sweep_curve("|Delta nu| (2.19)", den.iter().map(|(_, x)| &x.s), abs);
        let claim = Claim::new(&CLAIMS[0]).part(
            format!("|Delta nu| falls with Kn at e_n = {}", p.density_e_n),
            homog.monotonic(Dir::Decreasing, K_SIGMA),
        );
        let title = format!("(a) U(y), W/d = {}", p.velocity.width);
        let mut panel_a = Panel::new(title, "y / W", "U / sqrt(gW)");
        for (_, x) in panel("a").iter() {
            let label = format!("e_n = {}, Kn = {:.3}", x.s.e_n, x.s.kn().value);
            panel_a = panel_a.with(profile_series(label, &x.s.profiles.y, &x.s.profiles.u));
        }
        let title = format!("(b) nu(y), e_n = {}", p.density_e_n);
        let mut panel_b = Panel::new(title, "y / W", "nu / nu_av");
        for s in den.iter().map(|(_, x)| &x.s) {
            let label = format!("Kn = {:.3} (W/d = {})", s.kn().value, s.width);
            let nu = relative(&s.profiles.nu, s.nu_av);
            panel_b = panel_b.with(profile_series(label, &s.profiles.y, &nu));
        }
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(super::channel::edge_bins_note(r.all().into_iter().map(|x| &x.s)))
            .assume(format!(
                "Homogeneity measured by |Delta nu| = |nu(0)/nu_av - 1| (our choice; the thesis judges by eye): the magnitude of the batch-means Delta nu, with its error. Table 2.1 has no Kn column for beta_w = {}, so Kn is ours ({:?} lambda). Runs at L/d = {} with N scaled from L/d = 500: velocity (W/d, N) = ({}, {}), density {:?} (the thesis: (549.77, 3500) and (196.35, 1250)).",
                p.beta_w, super::channel::KN_AXIS, c.length, p.velocity.width, p.velocity.n, p.density
            )))
    }
}
