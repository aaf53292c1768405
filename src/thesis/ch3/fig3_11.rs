//! Fig. 3.11: the probability distribution of collision times, normalised by sigma_tcol (3.33)
//! and by its area, on log-spaced (variable-width) bins, for the three states of Fig. 3.8. The
//! claim it supports (C3.4) is judged by `tab3_1`, which lists sigma_tcol beside Table 3.1's.

use anyhow::{Context, Result};

use super::runs::{MmCommon, STATE_NAMES};
use super::Annulus;
use crate::analysis::collision_times::{normalised_distribution, sigma_tcol};
use crate::analysis::{key, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel, Series, Style};

/// The `fig3_11` stage.
pub struct Fig3_11;

impl Annulus for Fig3_11 {
    type Own = ();
    const ID: &'static str = "fig3_11";
    const TITLE: &'static str =
        "Fig. 3.11: distribution of collision times for the three states of Fig. 3.8";
    const CLAIMS: &'static [ClaimSpec] = &[];

    fn runs(&self, c: &MmCommon, _: &()) -> Result<RunSet> {
        c.state_runs(None)
    }

    fn analyse(&self, c: &MmCommon, _: &(), r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut panels = Vec::new();
        let mut metrics = Vec::new();
        for name in STATE_NAMES {
            let case = c.state(name)?;
            let run = r.one(&key!(state = name))?;
            let h = run
                .result
                .intervals
                .as_ref()
                .context("run has no collision intervals")?;
            let t_ref = (c.r_out(case) - c.r_in) / c.t_wall.sqrt();
            let sigma = sigma_tcol(h);
            let dist = normalised_distribution(h);
            let peak = dist
                .iter()
                .copied()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map_or(f64::NAN, |p| p.0);
            panels.push(
                Panel::new(
                    format!("({name}) {}", c.label(case)),
                    "t_col / sigma_tcol",
                    "P(t_col / sigma_tcol)",
                )
                .log_x()
                .log_y()
                .with(Series::new(
                    "simulation",
                    Style::LinePoints,
                    dist.iter().map(|&(x, p)| (x, p, None)),
                )),
            );
            metrics.push(serde_json::json!({
                "state": name,
                "collisions": h.n,
                "sigma_tcol_scaled": sigma / t_ref,
                "most_probable_over_sigma": peak,
            }));
        }
        Ok(StageOutput::new(&metrics)?
            .figure(Figure::new(panels))
            .assume(
                "sigma_tcol (3.33) is the root-mean-square deviation of the sampling window's collision intervals; the densities are normalised to unit area over t_col / sigma_tcol on bins a tenth of a decade wide. The intervals are scaled by d_w / sqrt(T_w) in the metrics, as Fig. 3.10's caption scales time.",
            ))
    }
}
