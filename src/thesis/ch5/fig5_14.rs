//! Fig. 5.14: fully developed vortices at e_n = 0.99 and 0.9, reflecting ends, L/d_w = 4
//! (Fig. 5.13: the same with periodic ends). C5.7: e_n = 0.99 looks like the elastic case;
//! e_n = 0.9 gives weaker vortices. "Like elastic" is judged on the vortex count and where the
//! vortices sit, not on their strength (C5.10 claims the strength is largest at 0.99);
//! "weaker" on rule 6's debiased vortex strength. Rule 13 marks the parts on unchecked
//! quadrant runs; the T_w check replays the comparisons on fig5_26's grid. Q2: the reflecting
//! cases of `shared.cylinder.full_annulus` on the full annulus against their quadrant twins.

use anyhow::Result;

use super::{
    annulus, case, cylinder_stage, not_run, rule13, vortex_panel, with_common, Case, Common, NoOwn,
    K_SIGMA,
};
use crate::analysis::centres;
use crate::analysis::curve::sign;
use crate::analysis::cylinder::{Quantity, Vortices};
use crate::analysis::exact::{self, Bounded};
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Keyed, Needs, Outcome, RunSet, Test};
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
    exact::same_count(
        "The vortex counts are equal, each bounded exactly (vortices counted as in C5.3).",
        format!("count at e_n < 1 (elastic {})", b.range()),
        a.bounds(),
        b.bounds(),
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
    let bounds = |v: &Vortices| Bounded {
        count: v.count,
        max: v.max_count,
    };
    centres::same_place(
        crit,
        (bounds(a), &a.crossings),
        (bounds(b), &b.crossings),
        gap,
        SHIFT,
    )
}

/// C5.7's three comparisons of one set of cases (elastic first), by kind, before rule 13:
/// e_n = 0.99 has the elastic count, its vortices sit where the elastic ones do, e_n = 0.9's
/// vortex strength (rule 6, [`crate::analysis::cylinder::Field::strength`]) lies below the
/// elastic one. Each with the index of its inelastic case.
fn comparisons(cases: &[Case<'_>], ends: Ends, gap: f64) -> Vec<(&'static str, usize, Test)> {
    let v: Vec<Vortices> = cases
        .iter()
        .map(|x| x.field.vortices(ends, K_SIGMA))
        .collect();
    let both = |i: usize| {
        let mut u = cases[0].unsteady();
        u.extend(cases[i].unsteady());
        u
    };
    let mut out = Vec::new();
    if let Some(i) = cases.iter().position(|x| x.spec.e_n == 0.99) {
        out.push(("count", i, same_count(&v[i], &v[0]).gated(&both(i))));
        out.push(("place", i, same_place(&v[i], &v[0], gap).gated(&both(i))));
    }
    if let Some(i) = cases.iter().position(|x| x.spec.e_n == 0.9) {
        let (s0, si) = (
            cases[0].field.strength(ends, None),
            cases[i].field.strength(ends, None),
        );
        let (d0, di) = (
            cases[0].field.axial_contrast(Quantity::Vr).delta,
            cases[i].field.axial_contrast(Quantity::Vr).delta,
        );
        let what = format!(
            "vortex strength (elastic {}) - vortex strength (e_n = 0.9) (debiased leading-mode amplitudes; Delta V_r {d0} and {di})",
            fmt_sig(s0.amplitude.value, 3)
        );
        out.push((
            "weaker",
            i,
            sign(&what, s0.amplitude.minus(si.amplitude), true, K_SIGMA).gated(&both(i)),
        ));
    }
    out
}

/// The e_n a comparison's inelastic case has: "count" and "place" compare e_n = 0.99 with
/// elastic, "weaker" e_n = 0.9.
fn e_n_of(kind: &str) -> f64 {
    match kind {
        "count" | "place" => 0.99,
        _ => 0.9,
    }
}

/// The part's name of a comparison.
fn part_name(kind: &str, ends: Ends) -> String {
    let name = super::ends_name(ends);
    match kind {
        "count" => format!("e_n = 0.99 has the elastic vortex count ({name})"),
        "place" => format!("e_n = 0.99 vortices sit where the elastic ones do ({name})"),
        _ => format!("e_n = 0.9 vortices weaker than elastic ({name})"),
    }
}

/// One comparison's T_w check: its kind, whether the outcome changes across the grid, and
/// the outcomes in words.
type TwRow = (&'static str, bool, String);

/// C5.7's T_w check (revised 2026-12-23 after review; from thesis line 1409, where no T_w is
/// given): only omega_i R_i / sqrt(T_w) matters, so the grid's omega_i at T_w = 1 stand for
/// T_w = (omega_i,0 / omega_i)^2 at the thesis's omega_i,0. Per comparison, the outcome at
/// each grid omega_i, and whether it changes.
fn tw_check(c: &Common, runs: &Keyed<'_, Run>) -> Result<Vec<TwRow>> {
    let g = &c.grid;
    let ends = super::ends_of(g.periodic);
    let mut per: Vec<(&'static str, Vec<(f64, Outcome)>)> = Vec::new();
    for &w in &g.omega {
        let mut cases = Vec::new();
        for e in [1.0, 0.99, 0.9] {
            if let Some(s) = c
                .grid_specs()
                .into_iter()
                .find(|s| s.omega == w && s.e_n == e)
            {
                cases.push(case(runs, &s)?);
            }
        }
        if cases.first().is_none_or(|x| x.spec.e_n != 1.0) {
            continue;
        }
        for (kind, _, t) in comparisons(&cases, ends, c.gap()) {
            match per.iter_mut().find(|p| p.0 == kind) {
                Some(p) => p.1.push((w, t.outcome)),
                None => per.push((kind, vec![(w, t.outcome)])),
            }
        }
    }
    Ok(per
        .into_iter()
        .map(|(kind, v)| {
            let changes = v.windows(2).any(|p| p[0].1 != p[1].1);
            let shown: Vec<String> = v
                .iter()
                .map(|(w, o)| {
                    format!(
                        "omega_i = {w} (T_w = {} at omega_i = {}): {}",
                        fmt_sig((c.omega_in / w).powi(2), 2),
                        c.omega_in,
                        super::outcome_word(*o)
                    )
                })
                .collect();
            (kind, changes, shown.join(", "))
        })
        .collect())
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
        c.push_grid(&mut set)?;
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut panels = Vec::new();
        let tw = tw_check(c, runs)?;
        let mut notes = Vec::new();
        for ends in [Ends::Reflecting, Ends::Periodic] {
            let cases = c
                .inelastic_specs(ends)
                .iter()
                .map(|s| case(runs, s))
                .collect::<Result<Vec<_>>>()?;
            for s in c.not_run_specs(ends) {
                for kind in ["count", "place", "weaker"] {
                    if e_n_of(kind) == s.e_n {
                        claim = claim.part(part_name(kind, ends), not_run(c, &s));
                    }
                }
            }
            for (kind, i, t) in comparisons(&cases, ends, c.gap()) {
                let mut t = rule13(c, &[&cases[i].spec], t);
                if let Some((_, true, shown)) = tw.iter().find(|x| x.0 == kind) {
                    t.criterion = format!(
                        "{} Inconclusive: T_w not given (revised 2026-12-23 after review; from thesis line 1409): this comparison is {} here, and its outcome changes with omega_i R_i / sqrt(T_w) on the grid (L/d_w = {}, {} ends): {shown}.",
                        t.criterion,
                        super::outcome_word(t.outcome),
                        c.grid.aspect,
                        super::ends_name(super::ends_of(c.grid.periodic))
                    );
                    t.outcome = Outcome::Inconclusive;
                    t.needs = Some(Needs::Other("the thesis's T_w".into()));
                }
                claim = claim.part(part_name(kind, ends), t);
            }
            if let Some(x) = cases.iter().find(|x| x.spec.e_n == 0.99) {
                let v = x.field.vortices(ends, K_SIGMA);
                notes.push(format!(
                    "{}: {} vortices (the thesis: 4, lines 1418 and 1427)",
                    x.spec.label(),
                    v.range()
                ));
            }

            if ends == Ends::Reflecting {
                for x in &cases {
                    let v = x.field.vortices(ends, K_SIGMA);
                    let title = format!(
                        "({}) {} ends, L/d_w = {}, e_n = {}: {} vortices",
                        (b'a' + panels.len() as u8) as char,
                        super::ends_name(ends),
                        fmt_sig(x.field.length / x.field.gap(), 2),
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
        let find = |ends| {
            c.inelastic_specs(ends)
                .into_iter()
                .find(|s| s.e_n == 0.99)
                .map(|s| case(runs, &s))
                .transpose()
        };
        let reference = match (find(Ends::Reflecting)?, find(Ends::Periodic)?) {
            (Some(r), Some(p)) => {
                let (vr, vp) = (
                    r.field.vortices(Ends::Reflecting, K_SIGMA),
                    p.field.vortices(Ends::Periodic, K_SIGMA),
                );
                format!(
                    "against e_n = 0.99 with periodic ends (line 1427: \"no discernible difference ... comparing Fig. 5.13 with Fig. 5.14\"), the reflecting e_n = 0.99 count comparison is {} ({} against {})",
                    super::outcome_word(same_count(&vr, &vp).outcome),
                    vr.range(),
                    vp.range()
                )
            }
            _ => "no e_n = 0.99 run with periodic ends at this profile".into(),
        };
        let tw_rows: Vec<String> = tw
            .iter()
            .map(|(kind, changes, shown)| {
                format!(
                    "{kind}: {shown}{}",
                    if *changes { " (changes)" } else { "" }
                )
            })
            .collect();
        Ok(with_common(out, c, runs)
            .assume(format!(
                "C5.7's reflecting-end reference is ambiguous: line 1418 compares e_n = 0.99 with the elastic Fig. 5.7(b), line 1427 with e_n = 0.99 at periodic ends; it is judged against elastic, as the claim reads; {reference}."
            ))
            .assume(format!("Vortex counts at e_n = 0.99: {}.", notes.join("; ")))
            .assume(format!(
                "C5.7's T_w check (revised 2026-12-23 after review; from thesis line 1409; the thesis gives no T_w for chapter 5): the same comparisons on fig5_26's grid (L/d_w = {}, {} ends, the grid's run length, on the quadrant when inelastic), where omega_i at T_w = 1 stands for T_w = (omega_i,0/omega_i)^2 at omega_i,0 = {}; a comparison whose outcome changes across the grid makes the matching parts inconclusive: T_w not given. {}.",
                c.grid.aspect,
                super::ends_name(super::ends_of(c.grid.periodic)),
                c.omega_in,
                tw_rows.join("; ")
            ))
            .assume(format!(
                "Q2 runs the reflecting L/d_w = 4 case at e_n in {:?} on the full annulus as well as on the quadrant, at the inelastic run length: {}. {}",
                c.full_annulus,
                annulus::criteria(),
                changes.join(" ")
            ))
            .assume(format!(
            "Vortex strength (revised 2026-12-23 after review; from thesis line 1418, rule 6): the amplitude of the (r, theta)-averaged V_r(z)'s leading axial mode with its noise bias removed, Delta V_r = max - min beside it. \"Like elastic\" compares e_n = 0.99 with the elastic run of the same ends at L/d_w = 4 (elastic run length, quadrant): equal exact counts and centres within {SHIFT} d_w."
        )))
    }
}
