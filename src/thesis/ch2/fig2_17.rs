//! Stage `fig2_17`: temperature profiles for e_n from 1 down to 0.2 in a channel of
//! W/d = 400, L/d = 294.5, N = 1500 (nu_av = 0.01), beta_w = 0; the excess temperature
//! Delta T (2.21) and the centreline temperature T_0 against e_n; and the Tij & Santos (2004)
//! O(g^2) prediction (thesis Fig. 2.17, sec. 2.5.3).
//!
//! The e_n sweep here is shared with `fig2_18` (Delta T/Fr_0^2, Kn_0) and `fig2_19` (density
//! spectra): all three build their runs with [`sweep_runs`], with the density spectrum on, so
//! identical (L, W, N, e_n) give one run.
//!
//! Theory (src/theory/tij_santos.rs, a labelled reconstruction of Tij & Santos's BGK-type
//! model, not their published curve): at the measured Fr_0 (2.25),
//! Delta T = Fr_0^2 A_2^2/(2 beta^2 A_4) with Fr_0 on their mean free path
//! lambda_TS = v_0/nu_0; our lambda_0 is the measured (flight) mean free path, about the dilute
//! Maxwell value, and lambda_TS = (2/sqrt(pi)) lambda_Maxwell for disks, so in our
//! normalisation Delta T/Fr_0^2 = (4/pi) A_2^2/(2 beta^2 A_4) ([`theory_ratio`]).

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use super::channel::{
    self, channel_run_exact, curve_series, fmt_curve, monotonic, Ch2, ChannelStats, Dir, Pt,
};
use super::{Chapter2, K_SIGMA};
use crate::analysis::temperature::{rnd, shape, shape_assumption, Shape};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel, Series, Style};
use crate::scenes::RunConfig;
use crate::theory::tij_santos;
use crate::thesis::{round_sig, ClaimSpec, Estimate, Outcome, StageOutput, Verdict};

/// Dimension of the simulated particles (disks) and of the theory curve compared with them.
const DIM: usize = 2;

/// One channel of the e_n sweep.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Channel length L/d.
    pub length: f64,
    /// Channel width W/d.
    pub width: f64,
    /// Particles (exact, not scaled).
    pub n: usize,
    /// Restitution coefficients.
    pub e_n: Vec<f64>,
}

/// The runs of a sweep at beta_w, with the density spectrum on an nx x ny grid.
pub(super) fn sweep_runs(
    common: &channel::ChannelCommon,
    sw: &Sweep,
    beta_w: f64,
    spectrum: (usize, usize),
) -> Vec<RunConfig> {
    sw.e_n
        .iter()
        .map(|&e| {
            let mut cfg = channel_run_exact(common, sw.length, sw.width, sw.n, beta_w, e);
            cfg.observe.spectrum = Some(spectrum);
            cfg
        })
        .collect()
}

/// Tij & Santos's Delta T/Fr_0^2 in the normalisation with our (measured, Maxwell-like)
/// lambda_0: the module's [`tij_santos::excess_temperature_over_fr0_sq`] times
/// (lambda_TS/lambda_Maxwell)^2 = 4/pi for disks.
pub(super) fn theory_ratio(e: f64) -> f64 {
    tij_santos::excess_temperature_over_fr0_sq(e, DIM)
        * tij_santos::bgk_lambda_over_maxwell(DIM).powi(2)
}

/// The labelled theory assumption shared by `fig2_17` and `fig2_18`.
pub(super) fn theory_assumption() -> String {
    format!(
        "Theory curve: RECONSTRUCTION of the Tij & Santos (2004) BGK-type kinetic model (src/theory/tij_santos.rs; their paper's \
         full text was not available), not the paper's own curve. In the thesis's normalisation (2.25)-(2.26) with their \
         lambda_0 = v_0/nu_0, Delta T/Fr_0^2 = A_2^2/(2 beta^2 A_4) (the thesis's A_2'^2/(4 A_4') with v_0^2 = 2 T_0; using \
         A_2^2/(4 A_4) of the unprimed coefficients would be off by the factor the v_0^2 = 2 T_0 convention carries). Compared \
         with d = {DIM} (disks, the simulated system) and converted to our measured lambda_0 by (lambda_TS/lambda_Maxwell)^2 = 4/pi \
         ({:.3} at e_n = 1); the d = 3 curve (hard spheres, minimum near e_n = 0.41, the trend the thesis quotes) is drawn for \
         reference. The theory assumes Fr_0 << 1 and Kn_0 << 1.",
        theory_ratio(1.0)
    )
}

/// The `fig2_17` stage.
pub struct Fig2_17;

/// Own profile block of `fig2_17` (also the shape of `fig2_19`'s, whose e_n are a subset, so
/// the runs are shared).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughness (the thesis: 0).
    pub beta_w: f64,
    /// The channel and its e_n values (the thesis: 294.5, 400, 1500).
    pub sweep: Sweep,
    /// Density-spectrum grid (n_x, n_y), the same in `fig2_17`, `fig2_18` and `fig2_19`.
    pub spectrum: (usize, usize),
}

impl Own {
    /// The sweep's runs ([`sweep_runs`]).
    pub(super) fn runs(&self, c: &channel::ChannelCommon) -> Vec<RunConfig> {
        sweep_runs(c, &self.sweep, self.beta_w, self.spectrum)
    }
}

#[derive(Serialize)]
struct PointMetrics {
    e_n: f64,
    t0: Estimate,
    delta_t: Estimate,
    y_max: f64,
    fr0: Estimate,
    delta_t_theory: f64,
}

#[derive(Serialize)]
struct Metrics {
    points: Vec<PointMetrics>,
    theory_min_e_d2: f64,
    theory_min_e_d3: f64,
}

/// e_n of the minimum of a theory curve on a 1e-3 grid in (0, 1].
fn theory_minimum(f: impl Fn(f64) -> f64) -> f64 {
    (1..=1000)
        .map(|i| i as f64 / 1000.0)
        .min_by(|a, b| f(*a).total_cmp(&f(*b)))
        .unwrap_or(f64::NAN)
}

/// Shapes of a sweep's runs in e_n order.
pub(super) fn sweep_shapes(sw: &Sweep, runs: &[&Run]) -> Result<Vec<(f64, ChannelStats, Shape)>> {
    if runs.len() != sw.e_n.len() {
        bail!("{} runs for {} e_n values", runs.len(), sw.e_n.len());
    }
    sw.e_n
        .iter()
        .zip(runs)
        .map(|(&e, r)| {
            let s = channel::analyse(r)?;
            let sh = shape(&s)?;
            Ok((e, s, sh))
        })
        .collect()
}

impl Chapter2 for Fig2_17 {
    type Own = Own;
    const ID: &'static str = "fig2_17";
    const TITLE: &'static str = "Temperature profiles, Delta T and T_0 against e_n (W/d = 400, nu_av = 0.01), with Tij & Santos (2004)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.17",
        statement: "Delta T rises monotonically as e_n falls (theory: falls until e_n ~ 0.4-0.5); T_0 falls ~ (1 - e_n^2)",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        Ok(p.own.runs(p.common()))
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let rows = sweep_shapes(&p.own.sweep, runs)?;
        let dt: Vec<Pt> = rows
            .iter()
            .map(|(e, _, sh)| Pt::new(*e, sh.delta_t))
            .collect();
        let t0: Vec<Pt> = rows.iter().map(|(e, _, sh)| Pt::new(*e, sh.t0)).collect();
        // Delta T rises as e_n falls: decreasing in e_n; T_0 falls as e_n falls: increasing.
        let part_dt = monotonic(&dt, Dir::Decreasing, K_SIGMA);
        let part_t0 = monotonic(&t0, Dir::Increasing, K_SIGMA);
        let outcome = Outcome::all_of([part_dt, part_t0]);
        let (e_hi, e_lo) = (
            rows.iter().max_by(|a, b| a.0.total_cmp(&b.0)),
            rows.iter().min_by(|a, b| a.0.total_cmp(&b.0)),
        );
        let head = match (e_hi, e_lo) {
            (Some(h), Some(l)) => l.2.delta_t.minus(h.2.delta_t),
            _ => Estimate::new(f64::NAN, f64::NAN),
        };
        let min2 = theory_minimum(|e| tij_santos::excess_temperature_over_fr0_sq(e, 2));
        let min3 = theory_minimum(|e| tij_santos::excess_temperature_over_fr0_sq(e, 3));
        let points = rows
            .iter()
            .map(|(e, _, sh)| PointMetrics {
                e_n: *e,
                t0: rnd(sh.t0),
                delta_t: rnd(sh.delta_t),
                y_max: round_sig(sh.y_max, 2),
                fr0: rnd(sh.fr0),
                delta_t_theory: round_sig(theory_ratio(*e) * sh.fr0.value.powi(2), 3),
            })
            .collect();

        let mut pa = Panel::new("(a) temperature profiles", "y / W", "T(y) / T_0");
        for (e, s, sh) in &rows {
            let pts = s
                .profiles
                .y
                .iter()
                .zip(&s.profiles.t)
                .filter(|(_, m)| m.mean.is_finite())
                .map(|(&y, m)| (y, m.mean / sh.t0.value, None));
            pa = pa.with(Series::new(format!("e_n = {e}"), Style::Line, pts));
        }
        let theory_at_fr0: Vec<(f64, f64)> = rows
            .iter()
            .map(|(e, _, sh)| (*e, theory_ratio(*e) * sh.fr0.value.powi(2)))
            .collect();
        let pb = Panel::new("(b) excess temperature (2.21)", "e_n", "Delta T")
            .with(curve_series("simulation", &dt))
            .with(Series::new(
                "Tij & Santos reconstruction (d = 2) at measured Fr_0",
                Style::LinePoints,
                theory_at_fr0.into_iter().map(|(x, y)| (x, y, None)),
            ));
        let pc = Panel::new("(c) centreline temperature", "e_n", "T_0 / (g W)")
            .log_y()
            .with(curve_series("simulation", &t0));
        let stats: Vec<&ChannelStats> = rows.iter().map(|r| &r.1).collect();
        let sw = &p.own.sweep;
        Ok(StageOutput::new(&Metrics {
            points,
            theory_min_e_d2: min2,
            theory_min_e_d3: min3,
        })?
        .verdict(
            Verdict::new("C2.17", outcome, "Delta T(lowest e_n) - Delta T(highest e_n)", head)
                .thesis("Delta T rises monotonically as e_n falls (Tij & Santos: falls until e_n ~ 0.4-0.5); T_0 falls with dissipation ~ (1 - e_n^2)")
                .criterion(format!(
                    "all of: Delta T(e_n) decreasing in e_n and T_0(e_n) increasing in e_n, each with no reversal beyond {K_SIGMA} \
                     combined sigma between any two e_n and a net change beyond {K_SIGMA} sigma [Delta T: {part_dt}; T_0: {part_t0}]. \
                     Theory part not simulated: the reconstruction's Delta T/Fr_0^2 has its minimum at e_n = {min3} (d = 3) and {min2} (d = 2)"
                ))
                .detail(format!("Delta T: {}; T_0: {}", fmt_curve(&dt), fmt_curve(&t0))),
        )
        .figure(Figure::new(vec![pa, pb, pc]))
        .assume(shape_assumption())
        .assume(theory_assumption())
        .assume(format!(
            "Channel L/d = {}, W/d = {}, N = {} (nu_av = {:.4}), beta_w = {}; e_n = {:?}. T_0 ~ (1 - e_n^2) is read as 'T_0 falls as \
             dissipation grows' (a literal proportionality would vanish at e_n = 1).",
            sw.length,
            sw.width,
            sw.n,
            std::f64::consts::PI * sw.n as f64 / (4.0 * sw.length * sw.width),
            p.own.beta_w,
            sw.e_n
        ))
        .assume(channel::steady_state_note(&stats)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn theory_in_our_normalisation_is_four_over_pi_times_tij_santos() {
        // d = 2, e = 1: A_2 = 5/4, A_4 = 1/24, beta = 1 -> A_2^2/(2 A_4) = 18.75 on
        // lambda_TS = v_0/nu_0; on the Maxwell mean free path (lambda_TS/lambda_M = 2/sqrt(pi))
        // Fr_0 is smaller by that factor, so Delta T/Fr_0^2 is larger by 4/pi.
        let expect = 18.75 * 4.0 / std::f64::consts::PI;
        assert!((theory_ratio(1.0) - expect).abs() < 1e-12);
        // The reconstruction falls as e_n decreases from 1 (the trend the thesis contradicts).
        assert!(theory_ratio(0.9) < theory_ratio(1.0));
        let e_min = theory_minimum(|e| tij_santos::excess_temperature_over_fr0_sq(e, 3));
        assert!((0.4..0.42).contains(&e_min), "d = 3 minimum at {e_min}");
    }
}
