//! Fig. 5.25: V_r(z) for e_n = 1, 0.99 and 0.9 and Delta V_r against e_n, reflecting ends,
//! L/d_w = 4 (C5.10: Delta V_r is largest at e_n = 0.99).

use anyhow::Result;

use super::{
    axial_series, case, cylinder_stage, not_run, profile, rule13, with_common, Common, NoOwn,
    K_SIGMA,
};
use crate::analysis::curve::sign;
use crate::analysis::cylinder::Quantity;
use crate::analysis::{Claim, ClaimSpec, Estimate, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel};
use crate::scenes::Ends;

/// The `fig5_25` stage.
pub struct Fig5_25;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.10",
    statement: "Delta V_r is largest at e_n = 0.99, below it at e_n = 1 and 0.9 (L/d_w = 4, reflecting ends)",
}];

cylinder_stage!(
    Fig5_25,
    "fig5_25",
    "Fig. 5.25: V_r(z) and Delta V_r against e_n, reflecting ends, L/d_w = 4",
    &CLAIMS,
    NoOwn
);

impl Fig5_25 {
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
        let dv: Vec<Estimate> = cases
            .iter()
            .map(|x| x.field.strength(Ends::Reflecting, None).amplitude)
            .collect();
        let old: Vec<Estimate> = cases
            .iter()
            .map(|x| x.field.axial_contrast(Quantity::Vr).delta)
            .collect();
        let mut claim = Claim::new(&CLAIMS[0]);
        if let Some(top) = cases.iter().position(|x| x.spec.e_n == 0.99) {
            for (i, x) in cases.iter().enumerate().filter(|(i, _)| *i != top) {
                let what = format!(
                    "strength (e_n = 0.99) - strength (e_n = {}) (Delta V_r: {} and {})",
                    x.spec.e_n, old[top], old[i]
                );
                let mut u = cases[top].unsteady();
                u.extend(x.unsteady());
                claim = claim.part(
                    format!("vortex strength at 0.99 above e_n = {}", x.spec.e_n),
                    rule13(
                        c,
                        &[&cases[top].spec, &x.spec],
                        sign(&what, dv[top].minus(dv[i]), true, K_SIGMA).gated(&u),
                    ),
                );
            }
        }
        if let Some(top) = c
            .not_run_specs(Ends::Reflecting)
            .into_iter()
            .find(|s| s.e_n == 0.99)
        {
            for x in &cases {
                claim = claim.part(
                    format!("vortex strength at 0.99 above e_n = {}", x.spec.e_n),
                    not_run(c, &top),
                );
            }
        }
        let mut panels = Vec::new();
        for x in &cases {
            let title = format!(
                "({}) e_n = {}",
                (b'a' + panels.len() as u8) as char,
                x.spec.e_n
            );
            panels.push(Panel::new(title, "z / d_w", "V_r").with(axial_series(
                "",
                &x.field,
                Quantity::Vr,
            )));
        }
        let e: Vec<f64> = cases.iter().map(|x| x.spec.e_n).collect();
        let title = format!(
            "({}) Delta V_r against e_n",
            (b'a' + panels.len() as u8) as char
        );
        panels.push(
            Panel::new(title, "e_n", "V_r strength")
                .with(profile("debiased leading-mode amplitude (± s.e.)", &e, &dv))
                .with(profile(
                    "Delta V_r / 2 (± s.e.)",
                    &e,
                    &old.iter().map(|d| d.scale(0.5)).collect::<Vec<_>>(),
                )),
        );
        let mut fig = Figure::new(panels);
        fig.columns = 2;
        let out = StageOutput::new(&dv)?.verdict(claim.verdict()).figure(fig);
        Ok(with_common(out, c, runs).assume("Revised 2026-12-23 after review; from thesis line 1470 (Fig. 5.25's Delta V_r): the vortex strength is rule 6's one estimator, the amplitude of the (r, theta)-averaged V_r(z)'s leading axial mode with its noise bias removed (Delta V_r = max - min over the bins is biased upward by several bin errors, most for the noisiest run; it is drawn beside, halved, as a pure mode's Delta V_r is twice its amplitude); \"largest at 0.99\" needs it above both other values beyond 2 sigma (an intersection of the two comparisons, so no family correction)."))
    }
}
