//! Stage `fig2_20`: first normal stress difference N_1(y) (2.20) and normalised pressure
//! p(y)/p(0), p = (p_xx + p_yy)/2, for e_n = 1 and 0.99 at two Kn (thesis Fig. 2.20,
//! sec. 2.6.2); the runs are `fig2_14`'s.
//!
//! "Bulk" is the central half |y| <= W/4. N_1 in the bulk is the mean of the bin values there.
//! Pressure uniformity: the even fit p(y) = a + b (y/W)^2 over the bulk gives the relative
//! change from the centre to y = W/4, delta_p = b/(16 a) (covariance-propagated error);
//! uniform when |delta_p| and its 2-sigma interval lie within [`UNIFORM_TOLERANCE`],
//! non-uniform when the interval lies wholly outside it.

use anyhow::{bail, Context, Result};
use nalgebra::DVector;
use serde::Serialize;

use super::channel::{profile_series, Ch2, ChannelStats};
use super::fig2_14::Own;
use super::sweep::{bulk_mean, relative};
use super::{Chapter2, K_SIGMA};
use crate::analysis::temperature::rnd;
use crate::observe::stats::polyfit_even;
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// Half-width of the bulk, in units of W.
const BULK: f64 = 0.25;
/// Relative pressure change across the bulk below which p counts as uniform (a visible
/// non-uniformity on a p/p(0) plot is a few per cent).
const UNIFORM_TOLERANCE: f64 = 0.02;

/// The `fig2_20` stage.
pub struct Fig2_20;

#[derive(Serialize)]
struct RunMetrics {
    e_n: f64,
    width: f64,
    kn: Estimate,
    n1_bulk: Estimate,
    delta_p: Estimate,
    uniform: Outcome,
}

#[derive(Serialize)]
struct Metrics {
    runs: Vec<RunMetrics>,
}

/// delta_p = p(W/4)/p(0) - 1 from the even bulk fit (module documentation).
fn pressure_change(s: &ChannelStats) -> Result<Estimate> {
    let (mut x, mut y, mut w) = (Vec::new(), Vec::new(), Vec::new());
    for (&yy, m) in s.profiles.y.iter().zip(&s.profiles.p) {
        if yy.abs() <= BULK && m.mean.is_finite() && m.stderr > 0.0 {
            x.push(yy);
            y.push(m.mean);
            w.push(1.0 / (m.stderr * m.stderr));
        }
    }
    let fit = polyfit_even(&x, &y, Some(&w), 1)
        .with_context(|| format!("bulk pressure fit of {}", s.label()))?;
    let (a, b) = (fit.coeffs[0], fit.coeffs[1]);
    let scale = BULK * BULK;
    let value = b * scale / a;
    let grad = DVector::from_vec(vec![-b * scale / (a * a), scale / a]);
    let inflate = if fit.dof > 0 {
        (fit.chi2 / fit.dof as f64).max(1.0)
    } else {
        1.0
    };
    let var = (grad.transpose() * &fit.cov * &grad)[(0, 0)] * inflate;
    Ok(Estimate::new(value, var.max(0.0).sqrt()))
}

impl Chapter2 for Fig2_20 {
    type Own = Own;
    const ID: &'static str = "fig2_20";
    const TITLE: &'static str = "First normal stress difference N_1(y) and pressure p(y)/p(0), e_n = 1 and 0.99 (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.20",
        statement: "N_1 grows with Kn in the bulk; p uniform in the bulk at e_n = 1, Kn = 0.012, not at Kn = 0.11 nor at e_n = 0.99",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        Ok(p.own.configs(p))
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let groups = p.own.grouped(runs)?;
        if groups.len() != 2 || groups.iter().any(|(_, s)| s.len() < 2) {
            bail!("fig2_20 needs two panels (e_n = 1 and 0.99) of at least two widths each");
        }
        let mut metrics = Metrics { runs: Vec::new() };
        let (mut n1_panels, mut p_panels) = (Vec::new(), Vec::new());
        let (mut parts_n1, mut parts_p) = (Vec::new(), Vec::new());
        let mut details = Vec::new();
        let mut head = Estimate::new(f64::NAN, f64::NAN);
        for (i, (e, stats)) in groups.iter().enumerate() {
            let mut pn = Panel::new(
                format!("({}) N_1, e_n = {e}", ["a", "b"][i]),
                "y / W",
                "N_1 (2.20)",
            );
            let mut pp = Panel::new(
                format!("({}) pressure, e_n = {e}", ["c", "d"][i]),
                "y / W",
                "p(y) / p(0)",
            );
            let mut n1s = Vec::new();
            for s in stats {
                let kn = s.kn();
                let label = format!("Kn = {:.3}", kn.value);
                pn = pn.with(profile_series(&label, &s.profiles.y, &s.profiles.n1));
                let p0 = bulk_centre(s);
                pp = pp.with(profile_series(
                    &label,
                    &s.profiles.y,
                    &relative(&s.profiles.p, p0),
                ));
                let n1 = bulk_mean(s, &s.profiles.n1, BULK);
                let dp = pressure_change(s)?;
                let uniform = dp.match_part(0.0, UNIFORM_TOLERANCE, K_SIGMA);
                details.push(format!(
                    "e_n = {e}, Kn = {:.3}: bulk N_1 = {n1}, delta_p = {dp}",
                    kn.value
                ));
                metrics.runs.push(RunMetrics {
                    e_n: *e,
                    width: s.width,
                    kn: rnd(kn),
                    n1_bulk: rnd(n1),
                    delta_p: rnd(dp),
                    uniform: uniform.outcome,
                });
                n1s.push((n1, uniform));
            }
            // N_1 grows with Kn: highest-Kn run minus lowest-Kn run.
            let growth = n1s[n1s.len() - 1].0.minus(n1s[0].0);
            parts_n1.push(growth.sign_part(true, K_SIGMA));
            if *e == 1.0 {
                head = growth;
                parts_p.push(n1s[0].1.clone());
                parts_p.push(n1s[n1s.len() - 1].1.clone().negated());
            } else {
                parts_p.extend(n1s.iter().map(|x| x.1.clone().negated()));
            }
            n1_panels.push(pn);
            p_panels.push(pp);
        }
        let part_n1 = Part::all_of(parts_n1);
        let part_p = Part::all_of(parts_p);
        let (o_n1, o_p) = (part_n1.outcome, part_p.outcome);
        let outcome = Part::all_of([part_n1, part_p]);
        n1_panels.extend(p_panels);
        let mut fig = Figure::new(n1_panels);
        fig.columns = 2;
        Ok(StageOutput::new(&metrics)?
            .verdict(
                Verdict::of_part("C2.20", outcome, "bulk N_1(higher Kn) - N_1(lower Kn) at e_n = 1", head)
                    .thesis("N_1 grows with Kn in the bulk; p uniform in the bulk for e_n = 1, Kn = 0.012; non-uniform at Kn = 0.11 and at e_n = 0.99 (Kn = 0.011, 0.12)")
                    .criterion(format!(
                        "all of: (a) bulk N_1 at the higher Kn exceeds that at the lower Kn beyond {K_SIGMA} sigma, for each e_n [{o_n1}]; \
                         (b) e_n = 1 lower Kn: |delta_p| within {UNIFORM_TOLERANCE} with its {K_SIGMA}-sigma interval; e_n = 1 higher Kn and \
                         both e_n = 0.99 runs: the interval wholly outside {UNIFORM_TOLERANCE} [{o_p}]"
                    ))
                    .detail(details.join("; ")),
            )
            .figure(fig)
            .assume(format!(
                "Bulk = |y| <= {BULK} W. Bulk N_1 = mean of its bins (bin errors combined as independent). delta_p = relative change of p \
                 from the centre to y = W/4 from the weighted even fit p = a + b (y/W)^2 over the bulk (covariance scaled by \
                 max(1, chi2/dof)); the {UNIFORM_TOLERANCE} uniformity tolerance is our choice (the thesis judges by eye). p(0) for the \
                 plot is the fit's a."
            ))
            .assume("Runs as fig2_14 (same profile block, shared runs); p_ij is the kinetic part rho <C_i C_j> (dilute gas, nu_av = 0.01)."))
    }
}

/// The pressure at the centre for normalising the plot: the even bulk fit's constant, or
/// the middle bin if the fit fails.
fn bulk_centre(s: &ChannelStats) -> f64 {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (&yy, m) in s.profiles.y.iter().zip(&s.profiles.p) {
        if yy.abs() <= BULK && m.mean.is_finite() {
            x.push(yy);
            y.push(m.mean);
        }
    }
    polyfit_even(&x, &y, None, 1)
        .map(|f| f.coeffs[0])
        .unwrap_or_else(|_| s.profiles.p[s.profiles.p.len() / 2].mean)
}
