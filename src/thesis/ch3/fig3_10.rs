//! Fig. 3.10: the collision time against the number of collisions, for the dense annulus of
//! Fig. 3.8(c), time scaled by d_w / sqrt(T_w). The engine records the shortest interval in
//! each block of N consecutive pair collisions of the sampling window (a collision interval
//! is the shorter of the two partners' times since their previous collision). The claim that
//! these reach ~1e-13 (C3.4) is judged by `tab3_1`.

use anyhow::{Context, Result};

use super::runs::MmCommon;
use super::Annulus;
use crate::analysis::{fmt_sig, key, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel, Series, Style};

/// The `fig3_10` stage.
pub struct Fig3_10;

impl Annulus for Fig3_10 {
    type Own = ();
    const ID: &'static str = "fig3_10";
    const TITLE: &'static str =
        "Fig. 3.10: collision time against collision number, dense annulus of Fig. 3.8(c)";
    const CLAIMS: &'static [ClaimSpec] = &[];

    fn runs(&self, c: &MmCommon, _: &()) -> Result<RunSet> {
        let (k, cfg) = c.profile_run(c.state("c")?, None);
        Ok(RunSet::new().with(k.with("state", "c"), cfg))
    }

    fn analyse(&self, c: &MmCommon, _: &(), r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let case = c.state("c")?;
        let run = r.one(&key!(state = "c"))?;
        let h = run
            .result
            .intervals
            .as_ref()
            .context("run has no collision intervals")?;
        let d_w = c.r_out(case) - c.r_in;
        let t_ref = d_w / c.t_wall.sqrt();
        let pts: Vec<(f64, f64, Option<f64>)> = h
            .block_min
            .iter()
            .enumerate()
            .filter(|(_, &t)| t > 0.0 && t.is_finite())
            .map(|(k, &t)| (((k + 1) as u64 * h.block) as f64, t / t_ref, None))
            .collect();
        let smallest = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        let counters = &run.result.counters;
        let run_min = counters.min_collision_interval / t_ref;
        let panel = Panel::new(
            format!("{}, T_w = {}", c.label(case), c.t_wall),
            "pair collisions in the sampling window",
            "shortest collision time per N collisions, t / (d_w / sqrt(T_w))",
        )
        .log_y()
        .with(Series::new(
            "simulation (block minima)",
            Style::Points,
            pts.iter().copied(),
        ));
        let metrics = serde_json::json!({
            "blocks": pts.len(),
            "block_collisions": h.block,
            "smallest_block_minimum_scaled": smallest,
            "run_minimum_scaled": run_min,
            "tc_activations": counters.tc_activations,
            "collisions": counters.collisions,
        });
        Ok(StageOutput::new(&metrics)?
            .figure(Figure::new(vec![panel]))
            .assume(format!(
                "The thesis plots every collision's time; the series here keeps the shortest in each block of N = {} collisions of the sampling window. Shortest scaled interval of the whole run: {} ({} TC-rule activations at t_c = {:e}, i.e. {} in these units).",
                h.block,
                fmt_sig(run_min, 3),
                counters.tc_activations,
                c.tc,
                fmt_sig(c.tc / t_ref, 3)
            )))
    }
}
