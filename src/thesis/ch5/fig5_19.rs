//! Fig. 5.19: nu(z) for e_n = 1, 0.99 and 0.9 and the vorticity-band contrast Delta nu/nu_av
//! against e_n, reflecting ends, L/d_w = 4; with Fig. 5.20's Delta T/T_av, C5.9: both grow as
//! e_n falls (the vorticity bands strengthen).

use anyhow::Result;

use super::{
    band_curve, band_panels, case, cylinder_stage, not_run, rule13, with_common, Common, NoOwn,
    K_SIGMA,
};
use crate::analysis::cylinder::Quantity;
use crate::analysis::trend::Dir;
use crate::analysis::{Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// The `fig5_19` stage.
pub struct Fig5_19;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.9",
    statement: "Delta nu/nu_av and Delta T/T_av of the axial profiles grow as e_n falls (vorticity bands strengthen), L/d_w = 4, reflecting ends",
}];

cylinder_stage!(
    Fig5_19,
    "fig5_19",
    "Fig. 5.19: nu(z) and Delta nu/nu_av against e_n, reflecting ends, L/d_w = 4",
    &CLAIMS,
    NoOwn
);

impl Fig5_19 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        for s in c.inelastic_specs(Ends::Reflecting) {
            c.push(&mut set, &s)?;
        }
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let cases = c
            .inelastic_specs(Ends::Reflecting)
            .iter()
            .map(|s| case(runs, s))
            .collect::<Result<Vec<_>>>()?;
        let specs: Vec<&super::Spec> = cases.iter().map(|x| &x.spec).collect();
        let dnu = band_curve("Delta nu/nu_av", &cases, Quantity::Nu, c.nu_av);
        let dt = band_curve("Delta T/T_av", &cases, Quantity::T, c.nu_av);
        let mut claim = Claim::new(&CLAIMS[0])
            .part(
                "Delta nu/nu_av grows as e_n falls",
                rule13(c, &specs, dnu.monotonic(Dir::Decreasing, K_SIGMA)),
            )
            .part(
                "Delta T/T_av grows as e_n falls",
                rule13(c, &specs, dt.monotonic(Dir::Decreasing, K_SIGMA)),
            );
        for s in c.not_run_specs(Ends::Reflecting) {
            claim = claim.part(format!("both trends at e_n = {}", s.e_n), not_run(c, &s));
        }
        let mut fig = Figure::new(band_panels(&cases, Quantity::Nu, "Delta nu/nu_av", c.nu_av));
        fig.columns = 2;
        let out = StageOutput::new(&())?.verdict(claim.verdict()).figure(fig);
        Ok(with_common(out, c, runs).assume("Delta q = q_max - q_min of the (r, theta)-averaged axial profile, its bins fixed by the mean profile and its error from batch means of that difference; noise alone gives a positive Delta of a few standard errors of q(z), the same at every e_n when the errors are alike. nu_av = 0.2 as the thesis divides; T_av the mean of T(z)."))
    }
}
