//! Fig. 5.5: fully developed vortices, periodic ends, L/d_w = 2, 4, 5, elastic, quadrant
//! (C5.3: 2, 4 and 6 vortices).

use anyhow::Result;

use super::{counts, cylinder_stage, with_common, Common, NoOwn};
use crate::analysis::{ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// The `fig5_05` stage.
pub struct Fig5_05;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.3",
    statement: "periodic ends: 2, 4 and 6 vortices at L/d_w = 2, 4 and 5",
}];

cylinder_stage!(
    Fig5_05,
    "fig5_05",
    "Fig. 5.5: fully developed vortices, periodic ends, L/d_w = 2, 4, 5",
    &CLAIMS,
    NoOwn
);

impl Fig5_05 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        for &(a, _) in &c.aspects {
            c.push(&mut set, &c.spec(a, Ends::Periodic, 1.0))?;
        }
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let (claim, panels) = counts(c, Ends::Periodic, &CLAIMS[0], runs)?;
        let mut out = StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(panels));
        out = with_common(out, c, runs);
        Ok(out.assume("Vortex field: the average of (V_r, V_z) over the whole averaging window, one arrow per (r, z) bin."))
    }
}
