//! Fig. 2.18 (sec. 2.5.4): normalised excess temperature Delta T/Fr_0^2 (2.26) against e_n
//! with the Tij & Santos (2004) prediction (a labelled reconstruction), and the centreline
//! Knudsen number Kn_0 = lambda_0/W against e_n, for nu_av = 0.01 (W/d = 400) and
//! nu_av = 0.005 (W/d = 400 and 800), beta_w = 0; Fr_0 = Kn_0/(2 T_0) (2.25).

use anyhow::{bail, Result};
use serde::Deserialize;

use super::channel::{
    en_curve, needs_seeds, steady_state_note, unsteady, without_seeded, ChannelCommon, Sweep, Turn,
    SEEDED_E_N,
};
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::curve::{matches, out_of_range};
use crate::analysis::temperature::{shape_assumption, tij_santos_assumption, Quantity, Shaped};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, Needs, Outcome, RunSet, Test};
use crate::pipeline::StageOutput;
use crate::plot::curves::curve_series;
use crate::plot::{Figure, Panel, Series};
use crate::theory::tij_santos::{excess_temperature_over_fr0_sq, ratio_on_maxwell_lambda};

/// Relative band about the theory within which a point "agrees": covers the uncertainty of
/// the lambda_0 definition (flight length versus Tij & Santos's v_0/nu_0).
const THEORY_BAND: f64 = 0.3;
/// Why the Kn_0 value part is reported, not judged (as Table 2.1's Kn in `tab2_1`).
const NO_LAMBDA: &str = "the thesis does not define lambda";
/// Kn_0 near e_n = 1 "~ 0.05": within +-0.025 (shown beside the value, not judged).
const KN0_ELASTIC: (f64, f64) = (0.05, 0.025);
/// The Kn_0 maximum "near e_n = 0.7": within this factor in e_n.
const KN0_MAX_FACTOR: f64 = 1.3;
/// The channel (L/d, W/d, N) the thesis's Kn_0 values are for.
const THESIS_CHANNEL: (f64, f64, usize) = (294.5, 400.0, 1500);

/// The `fig2_18` stage.
pub struct Fig2_18;

/// Own profile block of `fig2_18`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughness (the thesis: 0).
    pub beta_w: f64,
    /// Data sets; the first is the thesis's squares (nu_av = 0.01, W/d = 400; `fig2_17`'s).
    pub sets: Vec<Sweep>,
    /// Density-spectrum grid, as `fig2_17` (so the first set's runs are shared).
    pub spectrum: (usize, usize),
}

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.18",
    statement: "simulation disagrees with theory; Kn_0 ~ 0.05 near e_n = 1, max ~ 0.12 near e_n = 0.7, then falls",
}];

impl Channel for Fig2_18 {
    type Own = Own;
    const ID: &'static str = "fig2_18";
    const TITLE: &'static str =
        "Delta T/Fr_0^2 against e_n with Tij & Santos (2004); centreline Kn_0 against e_n";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Own) -> Result<RunSet> {
        if p.sets.is_empty() {
            bail!("fig2_18 needs at least one data set");
        }
        let mut set = RunSet::new();
        p.sets
            .iter()
            .for_each(|sw| set.extend(c.en_sweep(sw, p.beta_w, p.spectrum)));
        Ok(set)
    }

    fn analyse(&self, _: &ChannelCommon, p: &Own, r: &Keyed<'_, ChRun<'_>>) -> Result<StageOutput> {
        let shaped = r.derive(|_, x| Shaped::of(&x.s))?;
        let sh = shaped.keyed();
        let of = |sw: &Sweep| {
            sh.select(&key!(L = sw.length, W = sw.width, N = sw.n))
                .all()
        };
        let (first, rows) = (&p.sets[0], of(&p.sets[0]));
        let kn0 = en_curve("Kn_0", rows.iter().copied(), |x| x.sh.kn0);
        let elastic = rows.iter().max_by(|a, b| a.s.e_n.total_cmp(&b.s.e_n));
        let near_one = match elastic {
            None => Test::new(Outcome::Inconclusive, "no run in the first set"),
            Some(x) if first.is(THESIS_CHANNEL) => {
                let (v, tol) = KN0_ELASTIC;
                let what = format!("Kn_0 at e_n = {}", x.s.e_n);
                let enskog = matches(&what, x.sh.kn0, v, tol, K_SIGMA).gated(&unsteady([x.s]));
                Test::new(
                    Outcome::Inconclusive,
                    format!(
                        "reported, not judged: the thesis does not define lambda (revised \
                         2026-12-23 after review; from thesis lines 382 and 615, as Table 2.1's \
                         Kn); matched to {v} +- {tol} on the Enskog lambda it would read {}",
                        enskog.outcome
                    ),
                )
                .deciding(&what, x.sh.kn0)
                .threshold(NO_LAMBDA)
                .needs(Needs::Other(NO_LAMBDA.to_string()))
                .not_judged()
            }
            Some(x) => out_of_range(
                &format!("Kn_0 at e_n = {} (W/d = {})", x.s.e_n, first.width),
                x.sh.kn0,
                &format!(
                    "Kn_0 ~ 0.05 is the thesis's value for (L/d, W/d, N) = {THESIS_CHANNEL:?}, \
                     the first set here is ({}, {}, {})",
                    first.length, first.width, first.n
                ),
            ),
        };
        let theory = |e: f64| ratio_on_maxwell_lambda(e, 2);
        let ratio = en_curve("Delta T/Fr_0^2", rows.iter().copied(), |x| x.sh.delta_t_fr0);
        let seeded = rows.iter().find(|x| (x.s.e_n - SEEDED_E_N).abs() < 1e-9);
        let judged = |with: Test, without: Test| match seeded {
            Some(x) => needs_seeds(with, Some(without), x.s),
            None => with,
        };
        let departs = |c: &crate::analysis::Curve| {
            c.departs_from("Tij & Santos (d = 2)", theory, THEORY_BAND, K_SIGMA)
        };
        let peak =
            |c: &crate::analysis::Curve| c.extremum_near(Turn::Max, 0.7, KN0_MAX_FACTOR, K_SIGMA);
        let claim = Claim::new(&CLAIMS[0])
            .part(
                "simulation disagrees with theory",
                judged(departs(&ratio), departs(&without_seeded(&ratio))),
            )
            .part("Kn_0 ~ 0.05 near e_n = 1", near_one)
            .part(
                "Kn_0 maximum near e_n = 0.7, then falls",
                judged(peak(&kn0), peak(&without_seeded(&kn0))),
            );

        let quantities: [(&str, &str, Quantity); 3] = [
            (
                "(a) normalised excess temperature (2.26)",
                "Delta T / Fr_0^2",
                |s| s.delta_t_fr0,
            ),
            (
                "(b) centreline Knudsen number",
                "Kn_0 = lambda_0 / W",
                |s| s.kn0,
            ),
            ("(c) centreline Froude number (2.25)", "Fr_0", |s| s.fr0),
        ];
        let mut panels: Vec<Panel> = quantities
            .iter()
            .map(|&(title, y, f)| {
                p.sets
                    .iter()
                    .fold(Panel::new(title, "e_n", y), |panel, sw| {
                        let label = format!("nu_av = {:.3}, W/d = {}", sw.nu_av(), sw.width);
                        panel.with(curve_series(
                            label,
                            &en_curve("", of(sw), |x| f(&x.sh)).plain(),
                        ))
                    })
            })
            .collect();
        for (name, d, ours) in [
            ("Tij & Santos reconstruction, d = 2, our lambda_0", 2, true),
            ("same, their lambda_0 = v_0/nu_0", 2, false),
            ("same, d = 3 (spheres), their lambda_0", 3, false),
        ] {
            let f = |e| match ours {
                true => ratio_on_maxwell_lambda(e, d),
                false => excess_temperature_over_fr0_sq(e, d),
            };
            let pts = (1..=100).map(|i| i as f64 / 100.0).map(|e| (e, f(e)));
            panels[0].series.push(Series::line(name, pts));
        }
        let stats: Vec<_> = r.all().into_iter().map(|x| &x.s).collect();
        let sets: Vec<String> = p
            .sets
            .iter()
            .map(|s| format!("({}, {}, {}, {:?})", s.length, s.width, s.n, s.e_n))
            .collect();
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume(shape_assumption())
            .assume(tij_santos_assumption())
            .assume(format!(
                "Data sets (L/d, W/d, N, e_n): {}; the claim is judged on the first (the thesis's squares), the others are plotted. \
                 The thesis gives L/d only for the first; the others use the same L/d. The maximum's value (0.12) is not judged.",
                sets.join("; ")
            ))
            .assume(steady_state_note(&stats)))
    }
}
