//! Fig. 5.7: fully developed vortices, reflecting ends, L/d_w = 2, 4, 5, elastic, quadrant
//! (C5.4: 2, 4 and 6 vortices); and the project's check that the quadrant with rotating seams
//! agrees with the full annulus on one elastic case (Q1).

use anyhow::Result;

use super::{annulus, case, counts, cylinder_stage, with_common, Common, NoOwn, Spec, K_SIGMA};
use crate::analysis::curve::out_of_range;
use crate::analysis::{Claim, ClaimSpec, Estimate, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// The `fig5_07` stage.
pub struct Fig5_07;

static CLAIMS: [ClaimSpec; 2] = [
    ClaimSpec {
        id: "C5.4",
        statement: "reflecting ends: 2, 4 and 6 vortices at L/d_w = 2, 4 and 5",
    },
    ClaimSpec {
        id: "Q1",
        statement: "the quadrant with 90-degree rotating seams gives the full annulus's vortices (elastic, reflecting ends, L/d_w = 4)",
    },
];

cylinder_stage!(
    Fig5_07,
    "fig5_07",
    "Fig. 5.7: fully developed vortices, reflecting ends, L/d_w = 2, 4, 5",
    &CLAIMS,
    NoOwn
);

fn full_annulus(c: &Common) -> Spec {
    Spec {
        quadrant: false,
        ..c.spec(4.0, Ends::Reflecting, 1.0)
    }
}

impl Fig5_07 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        for &(a, _) in &c.aspects {
            c.push(&mut set, &c.spec(a, Ends::Reflecting, 1.0))?;
        }
        if c.annulus_check {
            c.push(&mut set, &full_annulus(c))?;
        }
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let (claim, mut panels) = counts(c, Ends::Reflecting, &CLAIMS[0], runs)?;
        let quadrant = case(runs, &c.spec(4.0, Ends::Reflecting, 1.0))?;
        let mut changes = None;
        let check = if c.annulus_check {
            let full = case(runs, &full_annulus(c))?;
            let (check, more, what) = annulus::agreement(&CLAIMS[1], &quadrant, &full);
            panels.extend(more);
            changes = Some(what);
            check
        } else {
            Claim::new(&CLAIMS[1]).part(
                "same vortex count",
                out_of_range(
                    "quadrant vortex count",
                    Estimate::new(
                        quadrant.field.vortices(Ends::Reflecting, K_SIGMA).count as f64,
                        0.0,
                    ),
                    "the full-annulus run (4 x N, N x 8000 collisions at paper) runs at the paper profile only",
                ),
            )
        };
        let mut out = StageOutput::new(&())?
            .verdict(claim.verdict())
            .verdict(check.verdict())
            .figure(Figure::new(panels));
        out = with_common(out, c, runs);
        out = out.assume(format!(
            "Reflecting ends: c_z' = -c_z at z = 0 and L (5.2)-(5.4). Q1 compares the quadrant with the full annulus at L/d_w = 4: {}.",
            annulus::criteria()
        ));
        Ok(match changes {
            Some(what) => out.assume(what),
            None => out,
        })
    }
}
