//! Fig. 5.14: fully developed vortices at e_n = 0.99 and 0.9, reflecting ends, L/d_w = 4
//! (Fig. 5.13: the same with periodic ends). C5.7: e_n = 0.99 looks like the elastic case;
//! e_n = 0.9 gives weaker vortices. "Like elastic" is judged on the vortex count and where the
//! vortices sit, not on their strength (C5.10 claims Delta V_r is largest at 0.99); "weaker" on
//! Delta V_r.

use anyhow::Result;

use super::{
    annulus, case, cylinder_stage, vortex_panel, with_common, Case, Common, NoOwn, K_SIGMA,
};
use crate::analysis::curve::sign;
use crate::analysis::cylinder::{Quantity, Vortices};
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Estimate, Keyed, Needs, Outcome, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::Figure;
use crate::scenes::Ends;

/// Vortex centres of two runs coincide when they are this fraction of d_w apart or closer:
/// a quarter of a cell of height d_w, a few bins at the thesis's n_binz.
const SHIFT: f64 = 0.25;

/// The `fig5_14` stage.
pub struct Fig5_14;

static CLAIMS: [ClaimSpec; 2] = [
    ClaimSpec {
        id: "C5.7",
        statement: "e_n = 0.99 gives vortices like the elastic ones; e_n = 0.9 gives weaker vortices (L/d_w = 4, periodic and reflecting ends)",
    },
    ClaimSpec {
        id: "Q2",
        statement: "the quadrant with 90-degree rotating seams gives the full annulus's flow at e_n = 0.9, reflecting ends, L/d_w = 4 (the quadrant assumption of the inelastic runs)",
    },
];

cylinder_stage!(
    Fig5_14,
    "fig5_14",
    "Fig. 5.14: vortices at e_n = 0.99 and 0.9, reflecting ends, L/d_w = 4",
    &CLAIMS,
    NoOwn
);

/// "the same count": both bounded exactly and equal.
fn same_count(a: &Vortices, b: &Vortices) -> Test {
    let exact = a.count == a.max_count && b.count == b.max_count;
    let outcome = match (exact, a.count == b.count) {
        (true, true) => Outcome::Reproduced,
        (true, false) => Outcome::NotReproduced,
        _ => Outcome::Inconclusive,
    };
    Test::new(
        outcome,
        "The vortex counts are equal, each bounded exactly (vortices counted as in C5.3).",
    )
    .deciding(
        format!("count at e_n < 1 (elastic {})", b.range()),
        Estimate::new(a.count as f64, 0.0),
    )
    .needs(Needs::Other(
        "longer runs: a count not bounded exactly".into(),
    ))
}

/// "the vortices sit where the elastic ones do": with equal exact counts, every centre
/// within [`SHIFT`] d_w of the elastic one (matched in order); not reproduced when one is
/// further; inconclusive when the counts are not both exact and equal.
fn same_place(a: &Vortices, b: &Vortices, gap: f64) -> Test {
    let crit = format!(
        "With equal, exactly bounded counts, each vortex centre lies within {SHIFT} d_w of the elastic one (matched in order along z)."
    );
    if !(a.count == a.max_count && b.count == b.max_count && a.count == b.count) || a.count == 0 {
        return Test::new(Outcome::Inconclusive, crit).needs(Needs::Other(
            "equal vortex counts, each bounded exactly".into(),
        ));
    }
    let worst = a
        .crossings
        .iter()
        .zip(&b.crossings)
        .map(|(x, y)| (x - y).abs() / gap)
        .fold(0.0, f64::max);
    let outcome = if worst <= SHIFT {
        Outcome::Reproduced
    } else {
        Outcome::NotReproduced
    };
    Test::new(outcome, crit).deciding(
        "largest shift of a vortex centre / d_w",
        Estimate::new(worst, 0.0),
    )
}

/// C5.7's parts at one kind of ends, and the arrow panels of the inelastic runs.
fn parts(claim: Claim, cases: &[Case<'_>], ends: Ends, gap: f64) -> Claim {
    let v: Vec<Vortices> = cases
        .iter()
        .map(|x| x.field.vortices(ends, K_SIGMA))
        .collect();
    let dv: Vec<Estimate> = cases
        .iter()
        .map(|x| x.field.axial_contrast(Quantity::Vr).delta)
        .collect();
    let mut claim = claim;
    let name = super::ends_name(ends);
    let both = |i: usize| {
        let mut u = cases[0].unsteady();
        u.extend(cases[i].unsteady());
        u
    };
    if let Some(i) = cases.iter().position(|x| x.spec.e_n == 0.99) {
        claim = claim
            .part(
                format!("e_n = 0.99 has the elastic vortex count ({name})"),
                same_count(&v[i], &v[0]).gated(&both(i)),
            )
            .part(
                format!("e_n = 0.99 vortices sit where the elastic ones do ({name})"),
                same_place(&v[i], &v[0], gap).gated(&both(i)),
            );
    }
    if let Some(i) = cases.iter().position(|x| x.spec.e_n == 0.9) {
        let weaker = dv[0].minus(dv[i]);
        let what = format!(
            "Delta V_r (elastic {}) - Delta V_r (e_n = 0.9)",
            fmt_sig(dv[0].value, 3)
        );
        claim = claim.part(
            format!("e_n = 0.9 vortices weaker than elastic ({name})"),
            sign(&what, weaker, true, K_SIGMA).gated(&both(i)),
        );
    }
    claim
}

impl Fig5_14 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        for ends in [Ends::Reflecting, Ends::Periodic] {
            for s in c.inelastic_specs(ends) {
                c.push(&mut set, &s)?;
            }
        }
        for (quadrant, _) in c.quadrant_twins() {
            c.push(&mut set, &quadrant)?;
        }
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut panels = Vec::new();
        for ends in [Ends::Reflecting, Ends::Periodic] {
            let cases = c
                .inelastic_specs(ends)
                .iter()
                .map(|s| case(runs, s))
                .collect::<Result<Vec<_>>>()?;
            claim = parts(claim, &cases, ends, c.gap());
            if ends == Ends::Reflecting {
                for x in &cases {
                    let v = x.field.vortices(ends, K_SIGMA);
                    let title = format!(
                        "({}) e_n = {}: {} vortices",
                        (b'a' + panels.len() as u8) as char,
                        x.spec.e_n,
                        v.range()
                    );
                    panels.push(vortex_panel(&title, &x.field));
                }
            }
        }
        let mut q2 = Claim::new(&CLAIMS[1]);
        let mut changes = Vec::new();
        for (qs, fs) in c.quadrant_twins() {
            let (q, f) = (case(runs, &qs)?, case(runs, &fs)?);
            let (check, more, what) = annulus::agreement(&CLAIMS[1], &q, &f);
            q2 = check;
            panels.extend(more);
            changes.push(what);
        }
        if changes.is_empty() {
            q2 = q2.part(
                "same vortex count",
                Test::new(
                    Outcome::Inconclusive,
                    "Not run at this profile: its inelastic runs are on the full annulus, so the quadrant stands in for none of them.",
                )
                .needs(Needs::Other(
                    "a profile that runs inelastic cases on the quadrant (quick)".into(),
                )),
            );
            changes.push("No annulus check at this profile.".into());
        }
        let out = StageOutput::new(&())?
            .verdict(claim.verdict())
            .verdict(q2.verdict())
            .figure(Figure::new(panels));
        Ok(with_common(out, c, runs)
            .assume(format!(
                "Q2 runs the reflecting L/d_w = 4 case at e_n in {:?} on the full annulus as well as on the quadrant, at the inelastic run length: {}. {}",
                c.full_annulus,
                annulus::criteria(),
                changes.join(" ")
            ))
            .assume(format!(
            "Vortex strength: Delta V_r = max - min of the (r, theta)-averaged V_r(z) (sec. 5.2), bins fixed by the mean profile, error from batch means of that difference. \"Like elastic\" compares e_n = 0.99 with the elastic run of the same ends at L/d_w = 4 (elastic run length, quadrant): equal exact counts and centres within {SHIFT} d_w."
        )))
    }
}
