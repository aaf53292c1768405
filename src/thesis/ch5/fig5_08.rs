//! Fig. 5.8: radial and axial profiles of nu, T, V_theta, V_r and V_z, reflecting ends,
//! L/d_w = 2 (Fig. 5.7(a)); C5.5 is judged on it and on L/d_w = 4 (Fig. 5.9, Fig. 5.7(b)):
//! nu rises linearly with r, T runs opposite to nu, V_r(z) is periodic, V_theta falls with r.

use anyhow::Result;

use super::{
    all_of, case, curve, cylinder_stage, profile_panels, readings, reduced, with_common, Common,
    NoOwn, K_SIGMA,
};
use crate::analysis::curve::sign;
use crate::analysis::cylinder::Quantity;
use crate::analysis::trend::Dir;
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Keyed, RunSet};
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
        let mut densities = Vec::new();
        for a in [2.0, 4.0] {
            let x = case(runs, &c.spec(a, Ends::Reflecting, 1.0))?;
            let unsteady = x.unsteady_label();
            let rr = reduced(&x.field);
            let at = format!("L/d_w = {a}");
            let (ru, own) = x.field.radial_uncut(Quantity::NuLocal);
            let nu = curve(
                "nu(r) (own bin volume, uncut bins)",
                "(r - R_i)/d_w",
                &ru,
                &own,
                unsteady.clone(),
            );
            let (_, tu) = x.field.radial_uncut(Quantity::T);
            let t = curve(
                "T(r) (uncut bins)",
                "(r - R_i)/d_w",
                &ru,
                &tu,
                unsteady.clone(),
            );
            let vt = curve(
                "V_theta(r)",
                "(r - R_i)/d_w",
                &rr,
                &x.field.radial(Quantity::Vt),
                unsteady.clone(),
            );
            let axial = || {
                sign(
                    &format!(
                        "correlation of T(z) with own-volume nu(z) over the uncut bins at {at}"
                    ),
                    x.field.axial_correlation(Quantity::T, Quantity::NuLocal),
                    false,
                    K_SIGMA,
                )
                .gated(&x.unsteady())
            };
            let v = x.field.vortices(Ends::Reflecting, K_SIGMA);
            claim = claim.part(
                format!("nu rises with r at {at}"),
                nu.monotonic(Dir::Increasing, K_SIGMA),
            );
            if a == 2.0 {
                let radial = t.monotonic(Dir::Decreasing, K_SIGMA);
                claim = claim.part(
                    format!("T opposite to nu at {at}"),
                    readings(
                        (
                            "A (radially and axially, line 1329 \"as shown in Fig. 5.8(c, d)\")",
                            all_of(
                                vec![radial, axial()],
                                "T(r) falls and T(z) anti-correlates with nu(z)",
                            ),
                        ),
                        ("B (axially only; 5.8(c) is the axial velocity)", axial()),
                    ),
                );
            } else {
                claim = claim.part(
                    format!(
                        "T opposite to nu along z at {at} (line 1358: of the axial panel only)"
                    ),
                    axial(),
                );
            }
            claim = claim
                .part(
                    format!("V_r(z) periodic at {at}"),
                    v.at_least_test("V_r(z) oscillates in z", 2)
                        .gated(&x.unsteady()),
                )
                .part(
                    format!("V_theta falls with r at {at}"),
                    vt.monotonic(Dir::Decreasing, K_SIGMA),
                );
            let ends_of_gap = |q: Quantity| {
                let p = x.field.radial(q);
                format!(
                    "{} {} at the inner bin, {} at the outer",
                    q.label(),
                    fmt_sig(p[0].value, 3),
                    fmt_sig(p[p.len() - 1].value, 3)
                )
            };
            densities.push(format!(
                "{at}: {}; {}; {}",
                ends_of_gap(Quantity::Nu),
                ends_of_gap(Quantity::NuLocal),
                ends_of_gap(Quantity::NuAccessible)
            ));
            if a == 2.0 {
                figure = Some(Figure::new(profile_panels(&x)));
            }
        }
        let mut out = StageOutput::new(&())?.verdict(claim.verdict());
        if let Some(f) = figure {
            out = out.figure(f);
        }
        Ok(with_common(out, c, runs)
            .assume("\"Linearly\" is not judged: the profile's monotonic rise is. Revised 2026-12-23 after review; from thesis line 832: \"nu rises\" and T(r)'s shape are judged on the bins the half-diameter contact layer does not cut (the first and last radial bins, and the end axial bins at reflecting ends, are left out), nu from each bin's own volume; (3.27)'s mean-volume normalisation alone makes a uniform gas rise 1.46 times across the gap.")
            .assume("Revised 2026-12-23 after review; from thesis lines 1329 and 1358: \"T opposite to nu\" is worded two ways at L/d_w = 2. Line 1329 says \"as shown in Fig. 5.8(c, d)\", yet the same paragraph calls 5.8(c) the axial velocity. Reading A: T opposite to nu radially (T(r) falls over the uncut bins) and axially; reading B: axially only. Along z, opposite is a negative correlation of T(z) with nu(z) over the uncut bins beyond 2 sigma (jackknife over batches). Where the readings disagree the part is inconclusive: thesis ambiguous, each reading's verdict shown. At L/d_w = 4 the thesis says \"opposite\" of the axial panel only (line 1358) and gives T(r) an interior maximum (line 1453): only the axial part is judged there.")
            .assume(format!(
                "nu by (3.27), by own bin volume and by accessible volume: {}.",
                densities.join("; ")
            )))
    }
}
