//! Fig. 3.6: the radial density of the Minguito & Meerson (2007) annulus, N = 1250,
//! e_n = 0.92, R_i = 22, Omega = R_o/R_i = 2 (nu_av = 0.215), both cylinders at rest, the inner
//! wall thermal at T_w, the outer wall elastic. Their data are not here, so the claim is judged
//! on the shape the thesis names: dense near the outer wall. A second run at another wall
//! temperature shows what the choice of T_w changes.

use anyhow::Result;
use serde::Deserialize;

use super::runs::{MmCase, MmCommon, Records};
use super::states::unsteady;
use super::{Annulus, K_SIGMA};
use crate::analysis::curve::sign;
use crate::analysis::radial::{self, RadialStats};
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Estimate, Keyed, Outcome, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel, Series};

/// The bands compared: fifths of the gap, the inner wall's first.
const FIFTHS: [(f64, f64); 5] = [(0.0, 0.2), (0.2, 0.4), (0.4, 0.6), (0.6, 0.8), (0.8, 1.0)];
/// nu(r) at the second wall temperature equals the first within this (area fraction): at rest
/// T_w only sets the time scale, so the profiles agree up to the TC-rule's absolute t_c.
const T_W_TOLERANCE: f64 = 0.02;
/// Hexagonal close packing number density n_c = 2/(sqrt 3 d^2), Fig. 3.6's density unit.
const N_C: f64 = 1.1547005383792515;

/// The `fig3_06` stage.
pub struct Fig3_06;

/// Own block of `fig3_06`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// The annulus (the thesis: N = 1250, Omega = 2).
    pub case: MmCase,
    /// A second wall temperature, run to show what T_w changes.
    pub t_wall_check: f64,
}

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C3.1",
    statement: "radial density profile shape as in Minguito & Meerson (dense near the outer wall)",
}];

/// Number density over n_c from an area fraction: n = 4 nu / pi.
fn over_nc(nu: f64) -> f64 {
    4.0 * nu / std::f64::consts::PI / N_C
}

fn density_series(label: String, s: &RadialStats) -> Series {
    Series::new(
        label,
        crate::plot::Style::LinePoints,
        s.profiles
            .r
            .iter()
            .zip(&s.profiles.nu)
            .map(|(&r, m)| (r, over_nc(m.mean), Some(over_nc(m.stderr)))),
    )
}

fn temperature_series(label: String, s: &RadialStats) -> Series {
    Series::new(
        label,
        crate::plot::Style::LinePoints,
        s.profiles
            .r
            .iter()
            .zip(&s.profiles.t)
            .filter(|(_, m)| m.mean.is_finite())
            .map(|(&r, m)| (r, m.mean, m.stderr.is_finite().then_some(m.stderr))),
    )
}

impl Annulus for Fig3_06 {
    type Own = Own;
    const ID: &'static str = "fig3_06";
    const TITLE: &'static str =
        "Fig. 3.6: radial density of the Minguito & Meerson annulus (N = 1250, Omega = 2, e_n = 0.92)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &MmCommon, p: &Own) -> Result<RunSet> {
        let mut set = RunSet::new();
        for t in [c.t_wall, p.t_wall_check] {
            let (k, cfg) = c.run(&p.case, None, t, c.length(), Records::Profiles);
            set.push(k, cfg);
        }
        Ok(set)
    }

    fn analyse(&self, c: &MmCommon, p: &Own, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let at = |t: f64| -> Result<(&Run, RadialStats)> {
            let (k, _) = c.run(&p.case, None, t, c.length(), Records::Profiles);
            let run = r.one(&k)?;
            Ok((run, radial::analyse(&run.config, &run.result)?))
        };
        let (run, s) = at(c.t_wall)?;
        let (run2, s2) = at(p.t_wall_check)?;
        let gate = unsteady(run, &c.label(&p.case));
        let outer = FIFTHS[4];
        let contrast = Estimate::from(s.band_contrast(outer, FIFTHS[0]));
        let rises = sign("nu(outer fifth) - nu(inner fifth)", contrast, true, K_SIGMA).gated(&gate);
        let points = FIFTHS[..4]
            .iter()
            .map(|&b| {
                let d = Estimate::from(s.band_contrast(outer, b));
                let what = format!("nu(outer fifth) - nu({}-{} of the gap)", b.0, b.1);
                (
                    format!("{}-{} of the gap", b.0, b.1),
                    None,
                    sign(&what, d, true, K_SIGMA),
                )
            })
            .collect();
        let densest = Test::every(
            format!(
                "The outer fifth of the gap is denser than each other fifth, each difference (batch means of the per-batch difference) above zero beyond {K_SIGMA} sigma; all must hold."
            ),
            points,
        )
        .gated(&gate);
        let claim = Claim::new(&CLAIMS[0])
            .part("denser at the outer wall than at the inner", rises)
            .part("the outer fifth of the gap is the densest", densest);
        let check = s2
            .curve("nu(r) at the second T_w", &s2.profiles.nu)
            .coincides(&s.curve("nu(r)", &s.profiles.nu), T_W_TOLERANCE, K_SIGMA)
            .gated(&unsteady(run2, "second T_w"));
        let label = |t: f64| format!("T_w = {t}");
        let panel_a = Panel::new("(a) density", "r / d_w", "n / n_c")
            .with(density_series(label(c.t_wall), &s))
            .with(density_series(label(p.t_wall_check), &s2));
        let panel_b = Panel::new("(b) temperature", "r / d_w", "T / T_w")
            .with(temperature_series(label(c.t_wall), &s))
            .with(temperature_series(label(p.t_wall_check), &s2));
        let metrics = serde_json::json!({
            "nu_av": s.nu_av,
            "outer_minus_inner_fifth": contrast,
            "fifths": FIFTHS.iter().map(|b| Estimate::from(s.band_nu(b.0, b.1))).collect::<Vec<_>>(),
            "t_wall_check": { "t_wall": p.t_wall_check, "profiles_agree": check.outcome.to_string(), "largest_difference": check.value },
        });
        Ok(StageOutput::new(&metrics)?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(format!(
                "{}, R_i = {}, e_n = {}, T_w = {} (the thesis gives no T_0; with both walls at rest T_w only sets the time scale), t_c = {:e}; radial bins {} d wide. Minguito & Meerson's profile is not in the thesis, so 'shape as in' is judged on what the thesis says of it: dense near the outer wall.",
                c.label(&p.case), c.r_in, c.e_n, c.t_wall, c.tc, c.bin_width
            ))
            .assume(format!(
                "What T_w changes: the same annulus at T_w = {} against T_w = {}: {} ({} Largest difference: {}.) At rest T_w sets only the time scale; the TC-rule's t_c is an absolute time, so the two can differ only through it.",
                p.t_wall_check,
                c.t_wall,
                match check.outcome {
                    Outcome::Reproduced => "the profiles agree",
                    Outcome::NotReproduced => "the profiles differ",
                    Outcome::Inconclusive => "undecided",
                },
                check.criterion,
                check.value.map_or("none".to_string(), |v| v.to_string())
            ))
            .assume(format!(
                "nu(r) is the area fraction of each ring (its own area, not (3.19)'s mean bin area); n/n_c = 4 nu / (pi n_c), n_c = 2/(sqrt 3 d^2) = {}.",
                fmt_sig(N_C, 4)
            )))
    }
}
