//! Stage `fig2_20`: first normal stress difference N_1(y) (2.20) and normalised pressure
//! p(y)/p(0), p = (p_xx + p_yy)/2, for e_n = 1 and 0.99 at two Kn (thesis Fig. 2.20,
//! sec. 2.6.2); the runs are `fig2_14`'s.
//!
//! "Bulk" is the central half |y| <= W/4. N_1 in the bulk is the batch means of its per-batch
//! bulk average.
//! Pressure uniformity: the even fit p(y) = a + b (y/W)^2 over the bulk gives the relative
//! change from the centre to y = W/4, delta_p = b/(16 a) (covariance-propagated error);
//! uniform when |delta_p| and its 2-sigma interval lie within [`UNIFORM_TOLERANCE`],
//! non-uniform when the interval lies wholly outside it.

use anyhow::{Context, Result};
use nalgebra::DVector;

use super::channel::{bulk_n1, profile_series, ChannelCommon, ChannelStats, Panels};
use super::sweep::relative;
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::curve::{matches, sign};
use crate::analysis::{Claim, ClaimSpec, Estimate, Keyed, RunSet};
use crate::observe::stats::polyfit_even;
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel};

/// Half-width of the bulk, in units of W.
const BULK: f64 = 0.25;
/// Relative pressure change across the bulk below which p counts as uniform (a visible
/// non-uniformity on a p/p(0) plot is a few per cent).
const UNIFORM_TOLERANCE: f64 = 0.02;

/// The `fig2_20` stage.
pub struct Fig2_20;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.20",
    statement: "N_1 grows with Kn in the bulk; p uniform in the bulk at e_n = 1, Kn = 0.012, not at Kn = 0.11 nor at e_n = 0.99",
}];

impl Channel for Fig2_20 {
    type Own = Panels;
    const ID: &'static str = "fig2_20";
    const TITLE: &'static str = "First normal stress difference N_1(y) and pressure p(y)/p(0), e_n = 1 and 0.99 (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &Panels) -> Result<RunSet> {
        Ok(p.runs(c))
    }

    fn analyse(
        &self,
        c: &ChannelCommon,
        p: &Panels,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let (mut claim, mut n1_panels, mut p_panels) = (Claim::new(&CLAIMS[0]), vec![], vec![]);
        let what = "delta_p = p(W/4)/p(0) - 1";
        for (i, (e, thesis)) in Panels::THESIS.iter().enumerate() {
            let runs = Panels::panel(r, *e)?;
            let (lo, hi) = (runs[0], runs[runs.len() - 1]);
            let at = |x: &ChRun<'_>, k: usize| {
                format!("Kn {} (thesis; here W/d = {})", thesis[k].2, x.s.width)
            };
            let n1 =
                |x: &ChRun<'_>| bulk_n1(&x.run.config, &x.run.result, BULK).map(Estimate::from);
            let both: Vec<String> = lo.unsteady().into_iter().chain(hi.unsteady()).collect();
            let grows = sign(
                "bulk N_1 at the higher Kn minus at the lower Kn",
                n1(hi)?.minus(n1(lo)?),
                true,
                K_SIGMA,
            );
            claim = claim.part(
                format!("e_n = {e}: bulk N_1 grows with Kn"),
                grows.gated(&both),
            );
            for (k, x) in [lo, hi].into_iter().enumerate() {
                let flat = matches(what, pressure(&x.s)?.1, 0.0, UNIFORM_TOLERANCE, K_SIGMA);
                let uniform = *e == 1.0 && k == 0;
                let (word, test) = if uniform {
                    ("uniform", flat)
                } else {
                    ("not uniform", flat.negated(format!("{what} differs from 0 by more than {UNIFORM_TOLERANCE}: its {K_SIGMA}-sigma interval wholly outside the band (refuted when wholly inside).")))
                };
                let name = format!("e_n = {e}: p {word} in the bulk at {}", at(x, k));
                claim = claim.part(name, test.gated(&x.unsteady()));
            }
            let title =
                |q: &str, t: usize| format!("({}) {q}, e_n = {e}", (b'a' + (t + i) as u8) as char);
            let mut pn = Panel::new(title("N_1", 0), "y / W", "N_1 (2.20)");
            let mut pp = Panel::new(title("pressure", 2), "y / W", "p(y) / p(0)");
            for s in runs.iter().map(|x| &x.s) {
                let (label, y) = (format!("Kn = {:.3}", s.kn().value), &s.profiles.y);
                pn = pn.with(profile_series(&label, y, &s.profiles.n1));
                let p0 = pressure(s)?.0;
                pp = pp.with(profile_series(&label, y, &relative(&s.profiles.p, p0)));
            }
            n1_panels.push(pn);
            p_panels.push(pp);
        }
        n1_panels.extend(p_panels);
        let mut fig = Figure::new(n1_panels);
        fig.columns = 2;
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(fig)
            .assume(format!(
                "Bulk = |y| <= {BULK} W. Bulk N_1 = per batch the mean of its bins, then batch means of that average (so the correlation of neighbouring bins is in the error). delta_p = relative change of p from the centre to y = W/4 from the weighted even fit p = a + b (y/W)^2 over the bulk (covariance scaled by max(1, chi2/dof)); the {UNIFORM_TOLERANCE} uniformity tolerance is our choice (the thesis judges by eye). p(0) for the plot is the fit's a."
            ))
            .assume(format!("{} p_ij is the kinetic part rho <C_i C_j> (dilute gas, nu_av = 0.01).", p.versus_thesis(c.length))))
    }
}

/// The even bulk fit's centre pressure a and delta_p = p(W/4)/p(0) - 1 (module
/// documentation).
fn pressure(s: &ChannelStats) -> Result<(f64, Estimate)> {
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
    let (a, b, scale) = (fit.coeffs[0], fit.coeffs[1], BULK * BULK);
    let grad = DVector::from_vec(vec![-b * scale / (a * a), scale / a]);
    let inflate = if fit.dof > 0 {
        (fit.chi2 / fit.dof as f64).max(1.0)
    } else {
        1.0
    };
    let var = (grad.transpose() * &fit.cov * &grad)[(0, 0)] * inflate;
    Ok((a, Estimate::new(b * scale / a, var.max(0.0).sqrt())))
}
