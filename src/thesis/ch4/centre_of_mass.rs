//! The centre-of-mass series (4.3)-(4.4) at nu_av = 0.4, d_w = 75: r_cm(t) and theta_cm(t)
//! for e_n = 0.6 at omega_i = 0.1 (Fig. 4.17) and 1 (Fig. 4.19), e_n = 0.99 at 0.1 (Fig. 4.21)
//! and 1 (Fig. 4.23), each from the initial state over the profile's run length (the thesis:
//! N x 40000 collisions).
//!
//! `fig4_17` owns claim C4.9, judged on all four series by the difference of the mean r_cm
//! over the two halves of a stretch of the series ([`halves_drift`]): e_n = 0.6,
//! omega_i = 0.1: r_cm drifts (rises); e_n = 0.6, omega_i = 1: quasi-steady after t = 150;
//! e_n = 0.99: fluctuates about a mean (after the first [`SKIP`] of the series).

use anyhow::{Context, Result};

use super::runs::{add_new, Case, TcCommon, DISSIPATIVE, MILD, WIDE};
use super::wall_temperature::{judged_at_both, low, sweep_runs, Sweep};
use super::{Couette, Ident, K_SIGMA};
use crate::analysis::centre_of_mass::{halves_drift, polar};
use crate::analysis::curve::{matches, out_of_range, sign};
use crate::analysis::readings::judged_under;
use crate::analysis::relaxation::BLOCKS;
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Estimate, Keyed, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel, Series, Style};

/// The thesis's "quasi-steady state after t = 150" (e_n = 0.6, omega_i = 1).
const QUASI_T: f64 = 150.0;
/// Steady: the halves' mean r_cm within this many particle diameters (a symmetric state
/// has r_cm of order R_o / sqrt(N) ~ 1 d; a cluster off-centre moves it by tens of d).
const STILL: f64 = 2.0;
/// Fraction of the series (by time) left out as the start-up before "fluctuates about a mean".
const SKIP: f64 = 0.2;

/// One centre-of-mass figure.
pub struct CmFigure {
    ident: Ident,
    e: usize,
    high: bool,
}

pub const FIG4_17: CmFigure = CmFigure {
    ident: Ident {
        id: "fig4_17",
        title: "Fig. 4.17: r_cm(t), theta_cm(t), nu_av = 0.4, e_n = 0.6, omega_i = 0.1",
        owns: true,
    },
    e: DISSIPATIVE,
    high: false,
};
pub const FIG4_19: CmFigure = CmFigure {
    ident: Ident {
        id: "fig4_19",
        title: "Fig. 4.19: r_cm(t), theta_cm(t), nu_av = 0.4, e_n = 0.6, omega_i = 1",
        owns: false,
    },
    e: DISSIPATIVE,
    high: true,
};
pub const FIG4_21: CmFigure = CmFigure {
    ident: Ident {
        id: "fig4_21",
        title: "Fig. 4.21: r_cm(t), theta_cm(t), nu_av = 0.4, e_n = 0.99, omega_i = 0.1",
        owns: false,
    },
    e: MILD,
    high: false,
};
pub const FIG4_23: CmFigure = CmFigure {
    ident: Ident {
        id: "fig4_23",
        title: "Fig. 4.23: r_cm(t), theta_cm(t), nu_av = 0.4, e_n = 0.99, omega_i = 1",
        owns: false,
    },
    e: MILD,
    high: true,
};

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.9",
    statement: "e_n = 0.6, omega_i = 0.1: r_cm drifts; omega_i = 1: quasi-steady after t ~ 150; e_n = 0.99: r_cm fluctuates about a mean (nu_av = 0.4, d_w = 75)",
}];

fn case(c: &TcCommon, e: usize, high: bool) -> Case {
    let w = if high { c.cm.omega[1] } else { c.cm.omega[0] };
    c.case(2, WIDE, c.e_n[e], w)
}

fn series(c: &TcCommon, r: &Keyed<'_, Run>, k: &Case) -> Result<Vec<(f64, f64, f64)>> {
    let run = r.one(&c.cm_run(k).0)?;
    let cm = run
        .result
        .centre_of_mass
        .as_ref()
        .context("centre-of-mass run has no centre-of-mass series")?;
    Ok(polar(cm))
}

fn steady(what: &str, d: Option<Estimate>, why: &str) -> Test {
    match d {
        Some(d) => matches(what, d, 0.0, STILL, K_SIGMA),
        None => out_of_range(what, Estimate::new(f64::NAN, f64::NAN), why),
    }
}

/// "r_cm drifts" (thesis line 1150: "a continual movement of the cluster towards the outer
/// wall") under its two readings (rule 12): (A) any resolved outward change of the mean r_cm;
/// (B) an outward change beyond [`STILL`] d, the scale that "fluctuates about a mean" allows,
/// so that the two statements cannot both hold of one series. The thesis gives no size.
fn drifts(what: &str, d: Estimate) -> Test {
    judged_under(vec![
        (
            "A, any resolved outward movement".into(),
            sign(what, d, true, K_SIGMA),
        ),
        (
            format!("B, outward beyond the {STILL} d a steady state allows"),
            sign(
                &format!("{what} minus {STILL}"),
                d.minus(Estimate::new(STILL, 0.0)),
                true,
                K_SIGMA,
            ),
        ),
    ])
}

/// C4.9's four parts at wall temperature `t_wall`. "Drifts" and "fluctuates about a mean"
/// are judged on the same window (after the first [`SKIP`] of the series) with matched
/// criteria: the halves' difference beyond [`STILL`] d against within it.
fn parts_at(c: &TcCommon, r: &Keyed<'_, Run>, t_wall: f64) -> Result<[Test; 4]> {
    let what = "mean r_cm, second half - first half (d)";
    let at = |e, high| c.at_t_wall(&case(c, e, high), t_wall);
    let a = series(c, r, &at(DISSIPATIVE, false))?;
    let from = SKIP * a.last().map_or(0.0, |p| p.0);
    let drift = match halves_drift(&a, from) {
        Some(d) => drifts(what, d),
        None => out_of_range(what, Estimate::new(f64::NAN, f64::NAN), "too few points"),
    };
    let b = series(c, r, &at(DISSIPATIVE, true))?;
    let t_end = b.last().map_or(0.0, |p| p.0);
    let quasi = steady(
        what,
        halves_drift(&b, QUASI_T).filter(|_| t_end >= 2.0 * QUASI_T),
        &format!("the series ends at t = {t_end:.1}, before 2 x {QUASI_T}"),
    );
    let mut fl = Vec::new();
    for high in [false, true] {
        let s = series(c, r, &at(MILD, high))?;
        let from = SKIP * s.last().map_or(0.0, |p| p.0);
        fl.push(steady(what, halves_drift(&s, from), "too few points"));
    }
    let [f0, f1]: [Test; 2] = fl.try_into().map_err(|_| anyhow::anyhow!("two series"))?;
    Ok([drift, quasi, f0, f1])
}

fn claim(c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Claim> {
    let main = parts_at(c, r, c.t_wall)?;
    let low = parts_at(c, r, c.t_wall_low)?;
    let sweep = Sweep::measure(c, r)?;
    let names = [
        format!(
            "e_n = {}, omega_i = {}: r_cm drifts outward",
            c.e_n[DISSIPATIVE], c.cm.omega[0]
        ),
        format!(
            "e_n = {}, omega_i = {}: quasi-steady after t = {QUASI_T}",
            c.e_n[DISSIPATIVE], c.cm.omega[1]
        ),
        format!(
            "e_n = {}, omega_i = {}: r_cm fluctuates about a mean",
            c.e_n[MILD], c.cm.omega[0]
        ),
        format!(
            "e_n = {}, omega_i = {}: r_cm fluctuates about a mean",
            c.e_n[MILD], c.cm.omega[1]
        ),
    ];
    let mut claim = Claim::new(&CLAIMS[0]);
    for ((name, m), l) in names.into_iter().zip(main).zip(low) {
        claim = claim.part(name, judged_at_both(c, &sweep, m, l));
    }
    Ok(claim)
}

impl Couette for CmFigure {
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn ident(&self) -> &Ident {
        &self.ident
    }

    fn runs(&self, c: &TcCommon) -> Result<RunSet> {
        let mut set = RunSet::new();
        let all = [
            (DISSIPATIVE, false),
            (DISSIPATIVE, true),
            (MILD, false),
            (MILD, true),
        ];
        for (e, high) in all {
            if self.ident.owns || (e, high) == (self.e, self.high) {
                let (k, cfg) = c.cm_run(&case(c, e, high));
                set.push(k, cfg);
            }
            if self.ident.owns {
                let (k, cfg) = c.cm_run(&low(c, &case(c, e, high)));
                add_new(&mut set, RunSet::new().with(k, cfg));
            }
        }
        if self.ident.owns {
            add_new(&mut set, sweep_runs(c));
        }
        Ok(set)
    }

    fn analyse(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let k = case(c, self.e, self.high);
        let p = series(c, r, &k)?;
        let made = {
            let run = r.one(&c.cm_run(&k).0)?;
            run.result.counters.collisions as f64 / run.result.counters.n as f64
        };
        let panels = vec![
            Panel::new("(a) radial", "t", "r_cm / d").with(Series::new(
                "simulation",
                Style::Line,
                p.iter().map(|q| (q.0, q.1, None)),
            )),
            Panel::new("(b) azimuthal", "t", "theta_cm").with(Series::new(
                "simulation",
                Style::Line,
                p.iter().map(|q| (q.0, q.2, None)),
            )),
        ];
        let metrics = serde_json::json!({
            "case": c.label(&k),
            "points": p.len(),
            "t_end": p.last().map(|q| q.0),
            "drift_whole_series": halves_drift(&p, 0.0),
        });
        let mut out = StageOutput::new(&metrics)?.figure(Figure::new(panels)).assume(format!(
            "{}: the centre of mass (4.3) of all disks (equal masses) at every snapshot from the initial state, about every {} collisions per particle, over {} + {} = {} collisions per particle planned (the thesis: N x 40000 collisions); this run made {} collisions per particle (the sampling window's snapshot spacing is a fixed time, set from the collision rate at the end of the first part, and the rate moves as the system heats or cools). t in the engine's units (d = 1, T_w = {}).",
            c.label(&k),
            c.cm.snapshot_every_cpp,
            c.cm.transient_cpp,
            c.cm.sample_cpp,
            c.cm.transient_cpp + c.cm.sample_cpp,
            fmt_sig(made, 3),
            c.t_wall
        ));
        if self.ident.owns {
            out = out.verdict(claim(c, r)?.verdict()).assume(Sweep::measure(c, r)?.statement(c)).assume(format!(
                "C4.9's numbers: the mean r_cm over the second half of a stretch of the series minus over its first half ({BLOCKS} blocks per half for the errors). Drift (thesis line 1150: 'a continual movement of the cluster towards the outer wall', no size given) is judged under two readings (rule 12): A, that difference above zero beyond {K_SIGMA} sigma; B, above {STILL} d beyond {K_SIGMA} sigma, the scale 'fluctuates about a mean' allows; where they disagree the part is inconclusive (revised 2026-12-23 after review, twice: first from 'above zero over the whole series' to reading B alone, then to both readings, since the {STILL} d scale is ours, not the thesis's). Fluctuating about a mean = within {STILL} d of zero. Both over the series after its first {SKIP}; quasi-steady (after t = {QUASI_T}) = within {STILL} d of zero after t = {QUASI_T}. Judged at T_w = {} and at T_w = {} (the T_w sweep, fig4_01).", c.t_wall, c.t_wall_low
            ));
        }
        Ok(out)
    }
}
