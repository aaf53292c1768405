//! Fig. 3.14: the final vortex field of the Hirshfeld & Rapaport (1998) validation case, drawn
//! as arrows of (V_r, V_z) over (r, z); the claim on these runs (C3.6) is judged in fig3_13.

use anyhow::Result;

use crate::analysis::{ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::thesis::ch5::{case, cylinder_stage, vortex_panel, Common, NoOwn, HR_NOT_RUN, K_SIGMA};

/// The `fig3_14` stage.
pub struct Fig3_14;

static CLAIMS: [ClaimSpec; 0] = [];

cylinder_stage!(
    Fig3_14,
    "fig3_14",
    "Fig. 3.14: final vortex field, validation against Hirshfeld & Rapaport (1998)",
    &CLAIMS,
    NoOwn
);

impl Fig3_14 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        if !c.run_hr {
            return Ok(RunSet::new());
        }
        Ok(RunSet::new().with(c.hr_spec().key(), c.hr_config()))
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        if !c.run_hr {
            return Ok(StageOutput::new(&())?.assume(HR_NOT_RUN));
        }
        let s = c.hr_spec();
        let x = case(runs, &s)?;
        let v = x.field.vortices(s.ends, K_SIGMA);
        let title = format!(
            "(b) present simulation, omega_i = {}: {} vortices",
            s.omega,
            v.range()
        );
        Ok(StageOutput::new(&())?
            .figure(Figure::new(vec![vortex_panel(&title, &x.field)]))
            .assume("The vortex field averaged over the whole averaging window, as the thesis's (b); Hirshfeld & Rapaport's (a) averages windows of 5000 steps. The claim on this run (C3.6) is judged in fig3_13."))
    }
}
