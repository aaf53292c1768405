//! Fig. 5.7: fully developed vortices, reflecting ends, L/d_w = 2, 4, 5, elastic, quadrant
//! (C5.4: 2, 4 and 6 vortices); and the project's check that the quadrant with rotating seams
//! agrees with the full annulus on one elastic case (Q1).

use anyhow::Result;

use super::{
    case, common_assumptions, counts, cylinder_stage, vortex_panel, Common, NoOwn, Spec, K_SIGMA,
};
use crate::analysis::curve::{matches, out_of_range};
use crate::analysis::cylinder::Quantity;
use crate::analysis::{Claim, ClaimSpec, Estimate, Keyed, Outcome, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// Relative agreement asked of the full annulus's Delta V_r with the quadrant's: the vortex
/// strength is read off one profile, so a quarter is the scale of a real difference.
const ANNULUS_TOLERANCE: f64 = 0.25;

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

fn annulus(c: &Common) -> Spec {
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
            c.push(&mut set, &annulus(c))?;
        }
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let (claim, mut panels) = counts(c, Ends::Reflecting, &CLAIMS[0], runs)?;
        let quadrant = case(runs, &c.spec(4.0, Ends::Reflecting, 1.0))?;
        let vq = quadrant.field.vortices(Ends::Reflecting, K_SIGMA);
        let dq = quadrant.field.axial_contrast(Quantity::Vr).delta;
        let check = if c.annulus_check {
            let full = case(runs, &annulus(c))?;
            let vf = full.field.vortices(Ends::Reflecting, K_SIGMA);
            let df = full.field.axial_contrast(Quantity::Vr).delta;
            let exact = vq.count == vq.max_count && vf.count == vf.max_count;
            let outcome = match (exact, vq.count == vf.count) {
                (true, true) => Outcome::Reproduced,
                (true, false) => Outcome::NotReproduced,
                _ => Outcome::Inconclusive,
            };
            let mut unsteady = quadrant.unsteady();
            unsteady.extend(full.unsteady());
            let count = Test::new(
                outcome,
                "The vortex counts of the quadrant and the full annulus agree, each bounded exactly (see C5.4 for how vortices are counted).",
            )
            .deciding(
                format!("annulus count (quadrant {})", vq.range()),
                Estimate::new(vf.count as f64, 0.0),
            )
            .needs(crate::analysis::Needs::Other("longer runs: a count not bounded exactly".into()))
            .gated(&unsteady);
            let ratio = df.ratio(dq);
            let strength = matches(
                "Delta V_r (annulus) / Delta V_r (quadrant) - 1",
                Estimate::new(ratio.value - 1.0, ratio.stderr),
                0.0,
                ANNULUS_TOLERANCE,
                K_SIGMA,
            )
            .gated(&unsteady);
            panels.push(vortex_panel(
                &format!("(d) full annulus, L/d_w = 4: {} vortices", vf.range()),
                &full.field,
            ));
            Claim::new(&CLAIMS[1])
                .part("same vortex count", count)
                .part("same Delta V_r", strength)
        } else {
            Claim::new(&CLAIMS[1]).part(
                "same vortex count",
                out_of_range(
                    "quadrant vortex count",
                    Estimate::new(vq.count as f64, 0.0),
                    "the full-annulus run (4 x N, N x 8000 collisions at paper) runs at the paper profile only",
                ),
            )
        };
        let mut out = StageOutput::new(&())?
            .verdict(claim.verdict())
            .verdict(check.verdict())
            .figure(Figure::new(panels));
        for a in common_assumptions(c) {
            out = out.assume(a);
        }
        Ok(out.assume(format!(
            "Reflecting ends: c_z' = -c_z at z = 0 and L (5.2)-(5.4). Q1 compares the quadrant with the full annulus at L/d_w = 4: the same vortex count, and Delta V_r within {ANNULUS_TOLERANCE} (relative)."
        )))
    }
}
