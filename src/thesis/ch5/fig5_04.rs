//! Fig. 5.4: the vortex field building up under the running time average (5.1), periodic
//! ends, L/d_w = 2, elastic, quadrant (C5.2: two vortices develop from the time average).

use anyhow::Result;

use super::{case, cylinder_stage, vortex_panel, with_common, Common, NoOwn, K_SIGMA};
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// Fewest batches in a window of the running average: with fewer, the batch-means error has
/// too few degrees of freedom for a k-sigma test.
const MIN_BATCHES: usize = 4;

/// The `fig5_04` stage.
pub struct Fig5_04;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.2",
    statement: "two vortices develop from the running time average (5.1), periodic ends, L/d_w = 2",
}];

cylinder_stage!(
    Fig5_04,
    "fig5_04",
    "Fig. 5.4: vortex field building up, running time average (5.1), periodic ends, L/d_w = 2",
    &CLAIMS,
    NoOwn
);

impl Fig5_04 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        c.push(&mut set, &c.spec(2.0, Ends::Periodic, 1.0))?;
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let x = case(runs, &c.spec(2.0, Ends::Periodic, 1.0))?;
        let nb = x.field.batches();
        let per_batch = c.elastic.sample_cpp / nb as f64;
        // Windows [0, tau) of a quarter, half, three quarters and all of the batches, each of
        // at least MIN_BATCHES (fewer give no usable batch-means error).
        let mut ends: Vec<usize> = vec![nb / 4, nb / 2, 3 * nb / 4, nb];
        ends.retain(|&k| k >= MIN_BATCHES);
        ends.dedup();
        let mut panels = Vec::new();
        let mut rows = Vec::new();
        for (i, &k) in ends.iter().enumerate() {
            let w = x.field.window(0..k)?;
            let v = w.vortices(Ends::Periodic, K_SIGMA);
            let tau = fmt_sig(k as f64 * per_batch, 3);
            rows.push(format!("tau = {tau} cpp: {}", v.range()));
            let title = format!(
                "({}) tau = {tau} collisions per particle, {} vortices",
                (b'a' + i as u8) as char,
                v.range()
            );
            panels.push(vortex_panel(&title, &w));
        }
        let v = x.field.vortices(Ends::Periodic, K_SIGMA);
        let claim = Claim::new(&CLAIMS[0]).part(
            format!(
                "two vortices in the average (5.1) over the whole window, {}",
                x.spec.label()
            ),
            v.count_test(2).gated(&x.unsteady()),
        );
        let mut fig = Figure::new(panels);
        fig.columns = 4.min(ends.len()).max(1);
        let mut out = StageOutput::new(&rows)?
            .verdict(claim.verdict())
            .figure(fig);
        out = with_common(out, c, runs);
        Ok(out.assume(format!(
            "The running average (5.1) starts when the averaging window starts (after the transient), not at N x 500 collisions as the thesis's does; its stages are the windows of the first quarter, half, three quarters and all of the {nb} batches (windows of fewer than {MIN_BATCHES} batches are left out). Vortex counts along the way: {}.",
            rows.join("; ")
        )))
    }
}
