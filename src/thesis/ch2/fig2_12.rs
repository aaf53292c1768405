//! Fig. 2.12: density profiles nu(y) and the excess centreline density Delta nu (2.19)
//! against Kn (2.7) at beta_w = 0 for e_n = 1 and 0.99 (the Kn sweeps of fig2_15 and fig2_16,
//! computed once).

use anyhow::Result;

use super::channel::{explained, profile_series, ChannelCommon};
use super::sweep::relative;
use super::{sweep_curve, ChRun, Channel, ENSweeps, K_SIGMA};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::curves::curve_series;
use crate::plot::{Figure, Panel};

/// The thesis's Kn of the e_n = 1 sign change and of the e_n = 0.99 / coincidence split.
const KN_SPLIT: f64 = 0.2;
/// "Near Kn ~ 0.2": within this factor (Table 2.1's Kn grid steps by a factor 2-5).
const NEAR: f64 = 3.0;
/// |Delta nu(0.99) - Delta nu(1)| within which the two curves "coincide".
const COINCIDE: f64 = 0.05;
/// The two restitutions of the figure.
const ELASTIC: f64 = 1.0;
/// See [`ELASTIC`].
const DISSIPATIVE: f64 = 0.99;

/// The `fig2_12` stage.
pub struct Fig2_12;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.12",
    statement: "e_n = 1: Delta nu changes sign near Kn ~ 0.2; e_n = 0.99: Delta nu > 0 for Kn < 0.2; the two coincide for Kn >= 0.2",
}];

impl Channel for Fig2_12 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_12";
    const TITLE: &'static str =
        "Fig. 2.12: nu(y) and Delta nu vs Kn for e_n = 1 and 0.99 (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &ENSweeps) -> Result<RunSet> {
        Ok(c.kn_sweeps(p.e_n.iter().map(|&e| (p.beta_w, e)))?
            .require(key!(e_n = ELASTIC))
            .require(key!(e_n = DISSIPATIVE)))
    }

    fn analyse(
        &self,
        c: &ChannelCommon,
        p: &ENSweeps,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let dn = |e| {
            sweep_curve(r, &key!(e_n = e), &format!("Delta nu (e_n = {e})"), |s| {
                s.delta_nu
            })
        };
        let (elastic, dissipative) = (dn(ELASTIC), dn(DISSIPATIVE));
        let claim = Claim::new(&CLAIMS[0])
            .part(
                format!("Delta nu changes sign near Kn {KN_SPLIT} at e_n = {ELASTIC}"),
                explained(elastic.sign_change_near(KN_SPLIT, NEAR, K_SIGMA), K_SIGMA),
            )
            .part(
                format!("Delta nu > 0 for Kn < {KN_SPLIT} at e_n = {DISSIPATIVE}"),
                explained(
                    dissipative
                        .between(f64::NEG_INFINITY, KN_SPLIT)
                        .signed(true, K_SIGMA),
                    K_SIGMA,
                ),
            )
            .part(
                format!("e_n = {DISSIPATIVE} and {ELASTIC} coincide for Kn >= {KN_SPLIT}"),
                explained(
                    dissipative.coincides(
                        &elastic.between(KN_SPLIT, f64::INFINITY),
                        COINCIDE,
                        K_SIGMA,
                    ),
                    K_SIGMA,
                ),
            );
        let mut panel_a = Panel::new(
            format!("(a) nu(y) / nu_av, e_n = {ELASTIC}"),
            "y / W",
            "nu / nu_av",
        );
        for s in r.select(&key!(e_n = ELASTIC)).iter().map(|(_, x)| &x.s) {
            let nu = relative(&s.profiles.nu, s.nu_av);
            panel_a = panel_a.with(profile_series(
                format!("W/d = {}", s.width),
                &s.profiles.y,
                &nu,
            ));
        }
        let mut panel_b = Panel::new(
            format!("(b) Delta nu vs Kn, beta_w = {}", p.beta_w),
            "Kn (Table 2.1)",
            "Delta nu = nu(0)/nu_av - 1",
        )
        .log_x();
        for &e in &p.e_n {
            panel_b = panel_b.with(curve_series(format!("e_n = {e}"), &dn(e).plain()));
        }
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(super::channel::edge_bins_note(r.all().into_iter().map(|x| &x.s)))
            .assume(format!(
                "Widths {} at L/d = {} (N scaled from Table 2.1). Kn is Table 2.1's beta_w = 0 column for each e_n (e_n = 0.99 has its own), read at the run's width, our Kn beside it. The curves are compared at e_n = 1's points with Kn >= {KN_SPLIT}, e_n = 0.99 interpolated in log Kn; the tolerance {COINCIDE} in Delta nu is our reading of 'coincide' (the thesis judges by eye).",
                c.widths_note(), c.length
            )))
    }
}
