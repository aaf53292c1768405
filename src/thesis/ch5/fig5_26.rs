//! Fig. 5.26: the phase diagram of Taylor-like vortices in (omega_i, e_n), computed on the grid
//! of `shared.cylinder.grid` (the thesis only sketches it). At each point rule 6's debiased
//! vortex strength, Delta V_r beside it, and whether vortices are present: present when the
//! count says so (see [`crate::analysis::cylinder::Vortices::at_least_test`]), absent only by
//! an equivalence test (the strength's upper 2-sigma bound below [`DELTA`] times the elastic
//! strength at the profile's omega_i), otherwise undecided. The critical omega_i at each e_n
//! lies between the largest omega_i without vortices and the smallest with them. C5.11 (a
//! conjecture of the thesis, line 1499): the critical omega_i rises as e_n falls. Q2, the
//! quadrant check, is in `fig5_14`.

use anyhow::Result;
use serde::Serialize;

use super::{case, cylinder_stage, ends_of, with_common, Common, NoOwn, K_SIGMA};
use crate::analysis::bracket::{rises, Bracket};
use crate::analysis::cylinder::{Field, Quantity, Strength};
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Estimate, Keyed, Outcome, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Heatmap, Panel, Series};

/// The `fig5_26` stage.
pub struct Fig5_26;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C5.11",
    statement: "the critical omega_i for Taylor-like vortices rises as e_n falls",
}];

cylinder_stage!(
    Fig5_26,
    "fig5_26",
    "Fig. 5.26: phase diagram of Taylor-like vortices in (omega_i, e_n), computed",
    &CLAIMS,
    NoOwn
);

/// C5.11's equivalence margin (revised 2026-12-23 after review; from thesis line 1499):
/// "without vortices" when the debiased strength's upper 2-sigma bound lies below this
/// fraction of the elastic strength at the profile's omega_i, the tolerance Q2 uses
/// ([`super::annulus::ANNULUS_TOLERANCE`]), fixed before the grid was read.
pub const DELTA: f64 = 0.25;

/// One grid point's result.
#[derive(Clone, Debug, Serialize)]
struct Point {
    omega: f64,
    e_n: f64,
    delta_vr: Estimate,
    /// Rule 6's debiased vortex strength ([`Field::strength`]).
    strength: Strength,
    /// Vortices present (Reproduced), absent (NotReproduced) or undecided.
    present: Outcome,
    /// The same over the first half of the averaging window.
    present_half: Outcome,
}

impl Fig5_26 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        let mut set = RunSet::new();
        c.push_grid(&mut set)?;
        Ok(set)
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let p = &c.grid;
        let ends = ends_of(p.periodic);
        let Some(reference) = c
            .grid_specs()
            .into_iter()
            .find(|s| s.e_n == 1.0 && s.omega == c.omega_in)
        else {
            anyhow::bail!(
                "shared.cylinder.grid: C5.11's equivalence test needs the elastic point at omega_i = {}",
                c.omega_in
            );
        };
        let elastic = case(runs, &reference)?.field.strength(ends, None);
        let margin = DELTA * elastic.amplitude.value;
        // Present: the vortex count says so; absent: the equivalence test says so (revised
        // 2026-12-23 after review; from thesis line 1499); otherwise undecided.
        let present = |f: &Field| {
            let v = f.vortices(ends, K_SIGMA);
            if v.at_least_test("vortices", v.minimum()).outcome == Outcome::Reproduced {
                Outcome::Reproduced
            } else if f.strength(ends, None).upper(K_SIGMA) < margin {
                Outcome::NotReproduced
            } else {
                Outcome::Inconclusive
            }
        };
        let mut points = Vec::new();
        let mut unsteady = Vec::new();
        for s in c.grid_specs() {
            let x = case(runs, &s)?;
            unsteady.extend(
                x.unsteady_label()
                    .map(|l| format!("{l}, omega_i = {}", s.omega)),
            );
            let half = x.field.window(0..x.field.batches() / 2)?;
            points.push(Point {
                omega: s.omega,
                e_n: s.e_n,
                delta_vr: x.field.axial_contrast(Quantity::Vr).delta,
                strength: x.field.strength(ends, None),
                present: present(&x.field),
                present_half: present(&half),
            });
        }
        let brackets = |half: bool| -> Vec<(f64, Bracket)> {
            p.e_n
                .iter()
                .map(|&e| {
                    let col: Vec<(f64, Outcome)> = points
                        .iter()
                        .filter(|q| q.e_n == e)
                        .map(|q| (q.omega, if half { q.present_half } else { q.present }))
                        .collect();
                    (e, Bracket::of(&col))
                })
                .collect()
        };
        let (full, half) = (brackets(false), brackets(true));
        let by_e = |b: &[(f64, Bracket)]| {
            let hi = b.iter().max_by(|a, c| a.0.total_cmp(&c.0)).copied();
            let lo = b.iter().min_by(|a, c| a.0.total_cmp(&c.0)).copied();
            (hi, lo)
        };
        let n = super::particles(
            c.r_in,
            c.r_out,
            p.aspect * c.gap(),
            c.nu_av,
            c.inelastic_quadrant,
        );
        let point_cost = format!(
            "{:.1e} collisions a point here",
            n as f64 * p.length.total_cpp()
        );
        let mut claim = Claim::new(&CLAIMS[0]);
        if let (Some(h), Some(l)) = by_e(&full) {
            if h.0 != l.0 {
                claim = claim.part(
                    format!("omega_c rises from e_n = {} to {}", h.0, l.0),
                    rises(h.1, l.1, h.0, l.0, &point_cost, &unsteady),
                );
            }
        }
        let moves: Vec<String> = full
            .iter()
            .zip(&half)
            .map(|((e, b), (_, bh))| {
                format!(
                    "e_n = {e}: {} (first half of the window: {})",
                    b.describe(),
                    bh.describe()
                )
            })
            .collect();
        let (nw, ne) = (p.omega.len(), p.e_n.len());
        let values: Vec<f64> = (0..nw)
            .flat_map(|iw| {
                let pts = &points;
                (0..ne).map(move |ie| {
                    pts.iter()
                        .find(|q| q.omega == p.omega[iw] && q.e_n == p.e_n[ie])
                        .map_or(f64::NAN, |q| q.strength.amplitude.value)
                })
            })
            .collect();
        let mark = |o: Outcome| {
            points
                .iter()
                .filter(move |q| q.present == o)
                .map(|q| (q.omega, q.e_n))
        };
        let index = |v: &[f64], x: f64| v.iter().position(|&y| y == x).unwrap_or(0) as f64;
        let cell = |q: (f64, f64)| (index(&p.omega, q.0), index(&p.e_n, q.1), None);
        let names = |v: &[f64]| -> Vec<(f64, String)> {
            v.iter()
                .enumerate()
                .map(|(i, x)| (i as f64, x.to_string()))
                .collect()
        };
        let panel = Panel::new(
            "(a) debiased vortex strength over the (omega_i, e_n) grid",
            "omega_i (inner-wall angular velocity; one column per grid value)",
            "e_n (one row per grid value)",
        )
        .named_ticks(names(&p.omega), names(&p.e_n))
        .heatmap(Heatmap {
            label: "vortex strength (debiased leading-mode amplitude of V_r(z))".into(),
            x_range: (-0.5, nw as f64 - 0.5),
            y_range: (-0.5, ne as f64 - 0.5),
            nx: nw,
            ny: ne,
            values,
        })
        .with(Series::points(
            "vortices present",
            mark(Outcome::Reproduced).map(cell),
        ))
        .with(Series::points(
            "vortices absent",
            mark(Outcome::NotReproduced).map(cell),
        ))
        .with(Series::points(
            "undecided",
            mark(Outcome::Inconclusive).map(cell),
        ));
        let rows: Vec<String> = points
            .iter()
            .map(|q| {
                format!(
                    "omega_i = {}, e_n = {}: strength {} (mode {}, upper 2-sigma bound {}), Delta V_r = {}, vortices {}",
                    q.omega,
                    q.e_n,
                    q.strength.amplitude,
                    q.strength.mode,
                    fmt_sig(q.strength.upper(K_SIGMA), 3),
                    q.delta_vr,
                    match q.present {
                        Outcome::Reproduced => "present",
                        Outcome::NotReproduced => "absent",
                        Outcome::Inconclusive => "undecided",
                    }
                )
            })
            .collect();
        let panels = vec![panel];
        let out = StageOutput::new(&points)?
            .verdict(claim.verdict())
            .figure(Figure::new(panels));
        Ok(with_common(out, c, runs)
            .assume(format!(
                "C5.11 is offered by the thesis as a conjecture (line 1499: \"it can be expected that the critical omega_i ... might increase\"); it is judged as stated. Revised 2026-12-23 after review; from thesis line 1499: a grid point is with vortices when its count says so (at least {} resolved sign changes, circulations alternating) and without them only by an equivalence test: the upper {K_SIGMA}-sigma bound of its debiased strength (rule 6: the amplitude of V_r(z)'s leading axial mode, noise bias removed) below delta = {DELTA} times the elastic strength at omega_i = {} ({}, mode {}), i.e. below {}; otherwise undecided. Every grid point keeps the grid's own run length.",
                if p.periodic { 2 } else { 1 },
                c.omega_in,
                elastic.amplitude,
                elastic.mode,
                fmt_sig(margin, 3)
            ))
            .assume(format!(
                "Grid: L/d_w = {}, {} ends, omega_i in {:?}, e_n in {:?}; each point {} + {} (at most {}) collisions per particle, on the {}.",
                p.aspect,
                super::ends_name(ends_of(p.periodic)),
                p.omega,
                p.e_n,
                p.length.transient_cpp,
                p.length.sample_cpp,
                p.length.max_transient_cpp,
                if c.inelastic_quadrant { "quadrant" } else { "quadrant when elastic, full annulus when not" }
            ))
            .assume(format!("Grid points: {}.", rows.join("; ")))
            .assume(format!(
                "Grid runs that miss the E(t) plateau need the transients of the chapter's main runs, {}-{} collisions per particle: the grid at their length is {} points x {n} spheres x {} collisions per particle, {:.1e} collisions.",
                c.elastic.transient_cpp,
                c.elastic.max_transient_cpp,
                p.omega.len() * p.e_n.len(),
                c.elastic.total_cpp(),
                (p.omega.len() * p.e_n.len() * n) as f64 * c.elastic.total_cpp()
            ))
            .assume(format!(
                "Critical omega_i by e_n, and how it moves with run length (the same test on the first half of the averaging window): {}.",
                moves.join("; ")
            )))
    }
}
