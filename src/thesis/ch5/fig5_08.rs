//! Fig. 5.8: radial and axial profiles of nu, T, V_theta, V_r and V_z, reflecting ends,
//! L/d_w = 2 (Fig. 5.7(a)); C5.5 is judged on it and on L/d_w = 4 (Fig. 5.9, Fig. 5.7(b)):
//! nu rises linearly with r, T runs opposite to nu, V_r(z) is periodic, V_theta falls with r.

use anyhow::Result;

use super::{
    case, curve, cylinder_stage, profile_panels, reduced, with_common, Common, NoOwn, K_SIGMA,
};
use crate::analysis::cylinder::Quantity;
use crate::analysis::trend::Dir;
use crate::analysis::{Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// The `fig5_08` stage.
pub struct Fig5_08;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.5",
    statement: "elastic, reflecting ends (L/d_w = 2 and 4): nu rises linearly with r; T runs opposite to nu; V_r(z) is periodic; V_theta falls with r",
}];

cylinder_stage!(
    Fig5_08,
    "fig5_08",
    "Fig. 5.8: radial and axial profiles, elastic, reflecting ends, L/d_w = 2",
    &CLAIMS,
    NoOwn
);

impl Fig5_08 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        for a in [2.0, 4.0] {
            c.push(&mut set, &c.spec(a, Ends::Reflecting, 1.0))?;
        }
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut figure = None;
        for a in [2.0, 4.0] {
            let x = case(runs, &c.spec(a, Ends::Reflecting, 1.0))?;
            let unsteady = x.unsteady_label();
            let rr = reduced(&x.field);
            let at = format!("L/d_w = {a}");
            let nu = curve(
                "nu(r) (3.27)",
                "(r - R_i)/d_w",
                &rr,
                &x.field.radial(Quantity::Nu),
                unsteady.clone(),
            );
            let t = curve(
                "T(r)",
                "(r - R_i)/d_w",
                &rr,
                &x.field.radial(Quantity::T),
                unsteady.clone(),
            );
            let vt = curve(
                "V_theta(r)",
                "(r - R_i)/d_w",
                &rr,
                &x.field.radial(Quantity::Vt),
                unsteady.clone(),
            );
            let v = x.field.vortices(Ends::Reflecting, K_SIGMA);
            claim = claim
                .part(
                    format!("nu rises with r at {at}"),
                    nu.monotonic(Dir::Increasing, K_SIGMA),
                )
                .part(
                    format!("T falls with r (opposite to nu) at {at}"),
                    t.monotonic(Dir::Decreasing, K_SIGMA),
                )
                .part(
                    format!("V_r(z) periodic at {at}"),
                    v.at_least_test("V_r(z) oscillates in z", 2)
                        .gated(&x.unsteady()),
                )
                .part(
                    format!("V_theta falls with r at {at}"),
                    vt.monotonic(Dir::Decreasing, K_SIGMA),
                );
            if a == 2.0 {
                figure = Some(Figure::new(profile_panels(&x)));
            }
        }
        let mut out = StageOutput::new(&())?.verdict(claim.verdict());
        if let Some(f) = figure {
            out = out.figure(f);
        }
        Ok(with_common(out, c, runs).assume("\"Linearly\" is not judged: the profile's monotonic rise is; nu(r) is (3.27) as written, whose mean-volume normalisation alone makes a uniform gas rise as r across the gap (the own-volume density is drawn beside it). \"T opposite to nu\" is judged as T(r) falling where nu(r) rises."))
    }
}
