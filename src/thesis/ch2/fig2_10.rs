//! Fig. 2.10: (a) U_slip (2.18) and the centreline velocity U_0 against Kn (2.7) at
//! beta_w = -0.9 for e_n = 0.8 and 1; (b) density profiles nu(y) at W/d = 549.77, N = 3500
//! (L/d = 500) for e_n = 0.8, 0.99 and 1 (runs shared with `fig2_11` and `fig2_13`).

use anyhow::Result;
use serde::Deserialize;

use super::channel::Dir::{Decreasing, Increasing};
use super::channel::{curve_series, profile_series, ChannelCommon, ChannelStats, Set};
use super::{sweep_curve, ChRun, Channel, K_SIGMA};
use crate::analysis::curve::{matches, sign};
use crate::analysis::readings::judged_under;
use crate::analysis::{key, Claim, ClaimSpec, Estimate, Keyed, RunSet, Test};
use crate::observe::stats::MeanErr;
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel};

/// The e_n the claims name: C2.9's two sweeps, C2.10's peaked (0.8) and flat profiles.
const ELASTIC: f64 = 1.0;
const INELASTIC: f64 = 0.8;
const FLAT: [f64; 2] = [0.99, 1.0];
/// |Delta nu| below which a density profile counts as "nearly flat" (the thesis judges by eye).
const FLAT_TOLERANCE: f64 = 0.1;
const DELTA_NU: &str = "Delta nu = nu(0)/nu_av - 1 (2.19)";

/// The narrowest width of C2.9's second reading of "U_slip increases with increasing Kn"
/// (line 506, no range given): up to the Kn of W/d = 62.83, where the beta_w = -0.95 U_slip
/// peaks (line 490), since line 480 calls -0.9's Q(Kn) similar to -0.95's.
const RISE_WIDTH: f64 = 62.83;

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

static CLAIMS: [ClaimSpec; 2] = [
    ClaimSpec {
        id: "C2.9",
        statement: "U_slip rises with Kn at e_n = 1 but falls at e_n = 0.8; lower e_n gives larger U_slip and U_0",
    },
    ClaimSpec {
        id: "C2.10",
        statement: "nu(y) at e_n = 0.8 peaks at the centreline; e_n = 0.99 and 1 nearly flat",
    },
];

impl Channel for Fig2_10 {
    type Own = Own;
    const ID: &'static str = "fig2_10";
    const TITLE: &'static str = "Fig. 2.10: U_slip and U_0 vs Kn for e_n = 0.8 and 1; nu(y) for e_n = 0.8, 0.99, 1 (beta_w = -0.9)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        // A profile run may also be a sweep run (same config, computed once): the panel key
        // tells the two roles apart.
        let sweeps = p.e_n.iter().map(|&e| (p.beta_w, e));
        let mut set = c.kn_sweeps(sweeps)?.tagged("panel", "a");
        set.extend(p.profiles.runs(c, p.beta_w).tagged("panel", "b"));
        let a = [ELASTIC, INELASTIC].map(|e| key!(panel = "a", e_n = e));
        let b = [INELASTIC, FLAT[0], FLAT[1]].map(|e| key!(panel = "b", e_n = e));
        Ok(a.into_iter().chain(b).fold(set, RunSet::require))
    }

    fn analyse(&self, c: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let sweep = |e: f64, y: &str, f: fn(&ChannelStats) -> MeanErr| {
            let (at, name) = (key!(panel = "a", e_n = e), format!("{y} (e_n = {e})"));
            sweep_curve(r, &at, &name, f)
        };
        let us = |e| sweep(e, "U_slip", |s| s.u_slip);
        let u0 = |e| sweep(e, "U_0", |s| s.u0);
        let k = K_SIGMA;
        let rises_to = {
            let at = key!(panel = "a", e_n = ELASTIC);
            let runs = r
                .select(&at)
                .iter()
                .map(|(_, x)| &x.s)
                .filter(|s| s.width >= RISE_WIDTH - 0.01)
                .collect::<Vec<_>>();
            super::channel::kn_sweep_curve(
                &format!("U_slip (e_n = {ELASTIC}) at W/d >= {RISE_WIDTH}"),
                runs,
                |s| s.u_slip,
            )
        };
        let rises = judged_under(vec![
            (
                "A (over the full sweep)".to_string(),
                us(ELASTIC).monotonic(Increasing, k),
            ),
            (
                format!("B (up to the Kn of W/d = {RISE_WIDTH})"),
                rises_to.monotonic(Increasing, k),
            ),
        ]);
        let rises = Test {
            criterion: format!(
                "revised 2026-12-23 after review; from thesis lines 480, 490 and 506 (no range given for the rise; -0.95's U_slip peaks at Kn ~ 2): {}",
                rises.criterion
            ),
            ..rises
        };
        let falls = us(INELASTIC).monotonic(Decreasing, k);
        let slip = us(INELASTIC).above(&us(ELASTIC), k);
        let centre = u0(INELASTIC).above(&u0(ELASTIC), k);
        let c29 = Claim::new(&CLAIMS[0])
            .part("U_slip rises with Kn at e_n = 1", rises)
            .part("U_slip falls with Kn at e_n = 0.8", falls)
            .part("U_slip larger at e_n = 0.8 than at 1", slip)
            .part("U_0 larger at e_n = 0.8 than at 1", centre);

        let profile = |e: f64| r.one(&key!(panel = "b", e_n = e));
        let dn = |x: &ChRun<'_>| Estimate::from(x.s.delta_nu);
        let peak = profile(INELASTIC)?;
        let peaked = sign(DELTA_NU, dn(peak), true, k).gated(&peak.unsteady());
        let mut c210 =
            Claim::new(&CLAIMS[1]).part("nu(y) peaks at the centreline at e_n = 0.8", peaked);
        for e in FLAT {
            let x = profile(e)?;
            let flat = matches(DELTA_NU, dn(x), 0.0, FLAT_TOLERANCE, k).gated(&x.unsteady());
            c210 = c210.part(format!("nu(y) nearly flat at e_n = {e}"), flat);
        }

        let title = format!("(a) beta_w = {}: U_slip and U_0", p.beta_w);
        let mut panel_a = Panel::new(title, "Kn (ours)", "U / sqrt(gW)").log_x();
        for curve in p.e_n.iter().flat_map(|&e| [us(e), u0(e)]) {
            let name = curve.y_name.clone();
            panel_a = panel_a.with(curve_series(name, &curve.on_our_axis("Kn").plain()));
        }
        let title = format!("(b) nu(y), W/d = {}", p.profiles.width);
        let mut panel_b = Panel::new(title, "y / W", "nu");
        for (_, x) in r.select(&key!(panel = "b")).iter() {
            let (label, s) = (format!("e_n = {}", x.s.e_n), &x.s.profiles);
            panel_b = panel_b.with(profile_series(label, &s.y, &s.nu));
        }
        Ok(StageOutput::new(&())?
            .verdict(c29.verdict())
            .verdict(c210.verdict())
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(format!(
                "The sweeps at beta_w = {} are located on {} (see tab2_1). Sweep widths {} at L/d = {} (N scaled from Table 2.1); profile runs at W/d = {}, N = {} at L/d = 500 (scaled to L/d = {}).",
                p.beta_w, us(ELASTIC).x_name, c.widths_note(), c.length, p.profiles.width, p.profiles.n, c.length
            ))
            .assume(super::channel::edge_bins_note(
                r.select(&key!(panel = "b")).iter().map(|(_, x)| &x.s),
            ))
            .assume(format!("\"Nearly flat\" is |Delta nu| < {FLAT_TOLERANCE} (our choice; the thesis judges by eye); \"peaks at the centreline\" is Delta nu (2.19) > 0.")))
    }
}
