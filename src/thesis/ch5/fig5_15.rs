//! Fig. 5.15: (r, z) contour maps of nu and T for e_n = 1, 0.99 and 0.9, reflecting ends,
//! L/d_w = 4. C5.8: the bulk is colder for e_n < 1; the particles cluster radially at 0.9.

use anyhow::Result;

use super::{
    case, curve, cylinder_stage, map_panel, not_run, rule13, with_common, Common, NoOwn, K_SIGMA,
};
use crate::analysis::curve::sign;
use crate::analysis::cylinder::Quantity;
use crate::analysis::interior_max::interior_max;
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Estimate, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// The bulk: the middle third of the gap, (r - R_i)/d_w in [1/3, 2/3], all z.
const BULK: (f64, f64) = (1.0 / 3.0, 2.0 / 3.0);

/// The `fig5_15` stage.
pub struct Fig5_15;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.8",
    statement: "e_n < 1 gives a lower temperature in the bulk than e_n = 1; at e_n = 0.9 the particles cluster in the radial direction (L/d_w = 4, reflecting ends)",
}];

cylinder_stage!(
    Fig5_15,
    "fig5_15",
    "Fig. 5.15: (r, z) contours of nu and T, e_n = 1, 0.99, 0.9, reflecting ends, L/d_w = 4",
    &CLAIMS,
    NoOwn
);

impl Fig5_15 {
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
        let bulk: Vec<Estimate> = cases
            .iter()
            .map(|x| x.field.band(Quantity::T, BULK.0, BULK.1))
            .collect();
        let mut claim = Claim::new(&CLAIMS[0]);
        for (i, x) in cases.iter().enumerate().skip(1) {
            let what = format!(
                "T_bulk (elastic {}) - T_bulk (e_n = {})",
                fmt_sig(bulk[0].value, 3),
                x.spec.e_n
            );
            let mut u = cases[0].unsteady();
            u.extend(x.unsteady());
            claim = claim.part(
                format!("bulk colder at e_n = {} than elastic", x.spec.e_n),
                rule13(
                    c,
                    &[&x.spec],
                    sign(&what, bulk[0].minus(bulk[i]), true, K_SIGMA).gated(&u),
                ),
            );
        }
        for s in c.not_run_specs(Ends::Reflecting) {
            claim = claim.part(
                format!("bulk colder at e_n = {} than elastic", s.e_n),
                not_run(c, &s),
            );
        }
        if let Some(x) = cases.iter().find(|x| x.spec.e_n == 0.9) {
            let (rr, own) = x.field.radial_uncut(Quantity::NuLocal);
            let nu = curve(
                "nu(r) (own bin volume, uncut bins) at e_n = 0.9",
                "(r - R_i)/d_w",
                &rr,
                &own,
                x.unsteady_label(),
            );
            claim = claim.part(
                "radial cluster at e_n = 0.9",
                rule13(c, &[&x.spec], interior_max(&nu, K_SIGMA)),
            );
        }
        let mut panels = Vec::new();
        for x in &cases {
            for q in [Quantity::Nu, Quantity::T] {
                let title = format!(
                    "({}) {} at e_n = {}",
                    (b'a' + panels.len() as u8) as char,
                    q.label(),
                    x.spec.e_n
                );
                panels.push(map_panel(&title, &x.field, q));
            }
        }
        let mut fig = Figure::new(panels);
        fig.columns = 2;
        let out = StageOutput::new(&bulk)?
            .verdict(claim.verdict())
            .figure(fig);
        Ok(with_common(out, c, runs).assume(format!(
            "Bulk temperature: the particle-weighted mean T over (r - R_i)/d_w in [{:.2}, {:.2}], all z. Radial clustering (revised 2026-12-23 after review; from thesis line 832): an interior maximum of the (z, theta)-averaged own-volume nu(r) over the radial and axial bins the contact layer does not cut, at e_n = 0.9 (before: nu(r) (3.27) over every bin, whose mean-volume normalisation rises as r by itself).",
            BULK.0, BULK.1
        )))
    }
}
