//! The chapter-5 stages (`fig5_02` .. `fig5_26`, 3D Taylor-Couette flow in the `cylinder3d`
//! scene) and what they share: the profile's `shared.cylinder` block ([`Common`]), the one
//! constructor of cylinder runs ([`Common::config`], so stages asking for the same case build
//! the same [`RunConfig`] and the pipeline computes it once), the significance [`K_SIGMA`] of
//! every chapter-5 verdict, and the panels the figures are drawn from (vortex arrows, (r, z)
//! contour maps, radial and axial profiles). The sec. 3.5 validation (`fig3_13`, `fig3_14`)
//! uses the same skeleton with its own geometry ([`Hr`]).

use anyhow::{bail, Result};
use serde::Deserialize;

use crate::analysis::cylinder::{field_of, Field, Quantity};
use crate::analysis::multiplicity::{k_family, k_family_t};
use crate::analysis::relaxation::window_mean;
use crate::analysis::{
    fmt_sig, key, Claim, ClaimSpec, Curve, CurvePt, Estimate, Key, Keyed, Needs, Outcome, RunSet,
    Test,
};
use crate::pipeline::{AnyStage, Profile, Run};
use crate::plot::arrows::Arrows;
use crate::plot::{Heatmap, Panel, Series, Style};
use crate::scenes::{
    CollisionModel, Ends, Init, ObserveConfig, RunConfig, RunLength, SceneConfig, WallKind,
};

mod annulus;
mod fig5_02;
mod fig5_04;
mod fig5_05;
mod fig5_07;
mod fig5_08;
mod fig5_12;
mod fig5_14;
mod fig5_15;
mod fig5_19;
mod fig5_25;
mod fig5_26;
mod figures;

/// The chapter-5 stages, in report order.
pub static STAGES: &[&dyn AnyStage] = &[
    &fig5_02::Fig5_02,
    &fig5_04::Fig5_04,
    &fig5_05::Fig5_05,
    &fig5_07::Fig5_07,
    &fig5_08::Fig5_08,
    &figures::FIG5_09,
    &figures::FIG5_10,
    &figures::FIG5_11,
    &fig5_12::Fig5_12,
    &figures::FIG5_13,
    &fig5_14::Fig5_14,
    &fig5_15::Fig5_15,
    &figures::FIG5_16,
    &figures::FIG5_17,
    &figures::FIG5_18,
    &fig5_19::Fig5_19,
    &figures::FIG5_20,
    &figures::FIG5_21,
    &figures::FIG5_22,
    &figures::FIG5_23,
    &figures::FIG5_24,
    &fig5_25::Fig5_25,
    &fig5_26::Fig5_26,
];

/// Standard errors a difference, sign or bin must clear in every chapter-5 and sec. 3.5
/// verdict (before the family correction of rule 5 where a test spans several bins).
pub const K_SIGMA: f64 = 2.0;

/// The aspect ratio L/d_w of sec. 5.2 (the inelastic runs).
pub const INELASTIC_ASPECT: f64 = 4.0;

/// "Steady" for E(t): the means of the two halves of the sampling window agree within this
/// fraction (as for fig2_04's C2.2: a drift of 5 % over the window is no steady state).
pub const STEADY_TOLERANCE: f64 = 0.05;

/// How long a run is, in collisions per particle.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Length {
    /// Minimum transient; extended until E(t) has a plateau, up to `max_transient_cpp`.
    pub transient_cpp: f64,
    /// Longest transient.
    pub max_transient_cpp: f64,
    /// Averaging window.
    pub sample_cpp: f64,
    /// Snapshot spacing (the thesis: 20).
    pub snapshot_every_cpp: f64,
    /// Batches for batch-means errors.
    pub batches: usize,
}

impl Length {
    fn run_length(&self) -> RunLength {
        RunLength {
            transient_cpp: self.transient_cpp,
            detect_plateau: true,
            max_transient_cpp: self.max_transient_cpp,
            sample_cpp: self.sample_cpp,
            snapshot_every_cpp: self.snapshot_every_cpp,
            batches: self.batches,
        }
    }

    /// Collisions per particle of the whole run, at the longest transient.
    pub fn total_cpp(&self) -> f64 {
        self.max_transient_cpp + self.sample_cpp
    }
}

/// The Hirshfeld & Rapaport (1998) validation case of sec. 3.5.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hr {
    /// Inner radius (the thesis: 50).
    pub r_in: f64,
    /// Outer radius (75).
    pub r_out: f64,
    /// Cylinder length (100).
    pub length: f64,
    /// Mean volume fraction (3.2) (0.26).
    pub nu_av: f64,
    /// Radial and axial bins.
    pub bins: (usize, usize),
    /// Periodic axial ends, else reflecting (the thesis does not state them).
    pub periodic: bool,
}

/// The ends a profile's `periodic` flag names.
pub fn ends_of(periodic: bool) -> Ends {
    if periodic {
        Ends::Periodic
    } else {
        Ends::Reflecting
    }
}

/// Settings every chapter-5 run shares at a profile: the profile's `shared` block
/// `"cylinder"`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Common {
    /// Inner radius R_i (the thesis: 50).
    pub r_in: f64,
    /// Outer radius R_o (75).
    pub r_out: f64,
    /// Mean volume fraction (3.2) (0.2).
    pub nu_av: f64,
    /// Inner-wall angular velocity omega_i (0.1).
    pub omega_in: f64,
    /// Temperature of both thermal walls (not stated by the thesis).
    pub t_wall: f64,
    /// Radial bins n_binr (15).
    pub radial_bins: usize,
    /// (L/d_w, n_binz) of sec. 5.1: (2, 35), (4, 80), (5, 100).
    pub aspects: Vec<(f64, usize)>,
    /// The restitution coefficients of sec. 5.2 below 1 (0.99, 0.9).
    pub e_n: Vec<f64>,
    /// Inelastic runs on the quadrant (an assumption; the thesis uses the full annulus).
    pub inelastic_quadrant: bool,
    /// Run the full annulus beside the quadrant on one elastic case (L/d_w = 4, reflecting).
    pub annulus_check: bool,
    /// Where inelastic runs are on the quadrant: the e_n also run on the full annulus at
    /// L/d_w = 4, reflecting ends, with the inelastic run length. Every stage judges those
    /// cases on the full annulus (rule 13); Q2 (`fig5_14`) compares each with its quadrant twin.
    pub full_annulus: Vec<f64>,
    /// Run the inelastic cases with periodic ends too (Fig. 5.13, C5.7's periodic parts).
    /// Off at `quick`: there they would run on the quadrant, which no Q2 checks at periodic
    /// ends, so rule 13 leaves every part resting on them inconclusive; `paper` runs them.
    #[serde(default = "runs_periodic_inelastic")]
    pub periodic_inelastic: bool,
    /// Run the inelastic quadrant cases that no Q2 checks (with reflecting ends: an e_n not in
    /// [`Common::full_annulus`]). Off at `quick`: rule 13 leaves every part resting on them
    /// inconclusive whatever they show, so their time goes to the full annulus; `paper` runs
    /// every inelastic case on the full annulus.
    #[serde(default = "runs_periodic_inelastic")]
    pub unchecked_quadrants: bool,
    /// Elastic run length (the thesis: N x 8000 collisions).
    pub elastic: Length,
    /// Inelastic run length (N x 6000).
    pub inelastic: Length,
    /// The sec. 3.5 validation case.
    pub hr: Hr,
    /// Run the sec. 3.5 case (C3.6, `fig3_13` and `fig3_14`). Off at `quick`: at its elastic
    /// run length the case is still heating when its transient ends (E(t) rising 1.6 % across
    /// the last half at 1300 collisions per particle), so C3.6 would be inconclusive (not
    /// steady) whatever it shows; `paper` runs it.
    #[serde(default = "runs_periodic_inelastic")]
    pub run_hr: bool,
    /// The (omega_i, e_n) grid of Fig. 5.26: C5.11 (`fig5_26`) and C5.7's T_w check
    /// (`fig5_14`) both read it, so its runs are planned alike by both.
    pub grid: Grid,
}

/// What `fig3_13` and `fig3_14` say at a profile that does not run the sec. 3.5 case
/// ([`Common::run_hr`]).
pub const HR_NOT_RUN: &str = "Not run at this profile (shared.cylinder.run_hr): at quick's elastic run length the Hirshfeld & Rapaport case is still heating when its transient ends (E(t) rose 1.6 % across the last half of a 1300-collision-per-particle transient), so C3.6 would be inconclusive, not steady, whatever it showed; the paper profile runs it.";

/// Serde default of the cases a profile may leave out: run them.
fn runs_periodic_inelastic() -> bool {
    true
}

/// The grid of Fig. 5.26 (the thesis only sketches it).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// L/d_w of the grid's runs.
    pub aspect: f64,
    /// Periodic axial ends, else reflecting.
    pub periodic: bool,
    /// Inner-wall angular velocities.
    pub omega: Vec<f64>,
    /// Restitution coefficients.
    pub e_n: Vec<f64>,
    /// Run length of every grid point.
    pub length: Length,
}

/// One case: aspect ratio, ends, e_n, omega_i and domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spec {
    /// L/d_w.
    pub aspect: f64,
    /// Axial ends.
    pub ends: Ends,
    /// Restitution coefficient.
    pub e_n: f64,
    /// Inner-wall angular velocity.
    pub omega: f64,
    /// One quadrant with rotating seams, or the full annulus.
    pub quadrant: bool,
}

/// Name of the ends, for keys and labels.
pub fn ends_name(e: Ends) -> &'static str {
    match e {
        Ends::Periodic => "periodic",
        Ends::Reflecting => "reflecting",
    }
}

impl Spec {
    /// The run's key.
    pub fn key(&self) -> Key {
        key!(
            aspect = self.aspect,
            ends = ends_name(self.ends),
            e_n = self.e_n,
            omega = self.omega,
            domain = if self.quadrant { "quadrant" } else { "annulus" }
        )
    }

    /// Short label, e.g. `L/d_w = 4, reflecting, e_n = 0.99`.
    pub fn label(&self) -> String {
        format!(
            "L/d_w = {}, {}, e_n = {}{}",
            self.aspect,
            ends_name(self.ends),
            self.e_n,
            if self.quadrant { "" } else { ", full annulus" }
        )
    }
}

impl Common {
    /// The case at the thesis's omega_i, on the quadrant when elastic (and when inelastic if
    /// the profile says so).
    pub fn spec(&self, aspect: f64, ends: Ends, e_n: f64) -> Spec {
        Spec {
            aspect,
            ends,
            e_n,
            omega: self.omega_in,
            quadrant: e_n == 1.0 || self.inelastic_quadrant,
        }
    }

    /// The sec. 5.2 cases, elastic first: L/d_w = 4 for e_n = 1 and each inelastic e_n, each
    /// on the domain it is judged on: the full annulus where [`Common::full_annulus`] runs it
    /// (reflecting ends), else as [`Common::spec`]. Only the cases this profile runs
    /// ([`Common::runs_case`]); [`Common::not_run_specs`] lists the others.
    pub fn inelastic_specs(&self, ends: Ends) -> Vec<Spec> {
        self.all_inelastic_specs(ends)
            .into_iter()
            .filter(|s| self.runs_case(s))
            .collect()
    }

    /// The sec. 5.2 cases at these ends that this profile does not run.
    pub fn not_run_specs(&self, ends: Ends) -> Vec<Spec> {
        self.all_inelastic_specs(ends)
            .into_iter()
            .filter(|s| !self.runs_case(s))
            .collect()
    }

    /// Every sec. 5.2 case at these ends, run at this profile or not.
    fn all_inelastic_specs(&self, ends: Ends) -> Vec<Spec> {
        std::iter::once(1.0)
            .chain(self.e_n.iter().copied())
            .map(|e| {
                let s = self.spec(INELASTIC_ASPECT, ends, e);
                Spec {
                    quadrant: s.quadrant && !self.runs_whole(&s),
                    ..s
                }
            })
            .collect()
    }

    /// Whether this profile runs a sec. 5.2 case: elastic cases always; inelastic ones with
    /// periodic ends only under [`Common::periodic_inelastic`], and unchecked quadrant cases
    /// only under [`Common::unchecked_quadrants`].
    pub fn runs_case(&self, s: &Spec) -> bool {
        s.e_n == 1.0
            || ((s.ends == Ends::Reflecting || self.periodic_inelastic)
                && (self.unchecked_quadrants || !self.quadrant_unchecked(s)))
    }

    /// Whether an inelastic case on the quadrant also has its full-annulus twin at this
    /// profile ([`Common::full_annulus`]: L/d_w = 4, reflecting ends).
    pub fn runs_whole(&self, s: &Spec) -> bool {
        s.e_n < 1.0
            && s.aspect == INELASTIC_ASPECT
            && s.ends == Ends::Reflecting
            && self.full_annulus.contains(&s.e_n)
    }

    /// The quadrant twins of the full-annulus cases of [`Common::full_annulus`] (Q2).
    pub fn quadrant_twins(&self) -> Vec<(Spec, Spec)> {
        self.inelastic_specs(Ends::Reflecting)
            .into_iter()
            .filter(|s| !s.quadrant && self.runs_whole(s))
            .map(|full| {
                (
                    Spec {
                        quadrant: true,
                        ..full
                    },
                    full,
                )
            })
            .collect()
    }

    /// The grid's cases, e_n-major.
    pub fn grid_specs(&self) -> Vec<Spec> {
        let g = &self.grid;
        g.e_n
            .iter()
            .flat_map(|&e| {
                g.omega.iter().map(move |&w| Spec {
                    omega: w,
                    ..self.spec(g.aspect, ends_of(g.periodic), e)
                })
            })
            .collect()
    }

    /// Add every grid point, at the grid's run length, to a run set.
    pub fn push_grid(&self, set: &mut RunSet) -> Result<()> {
        for s in self.grid_specs() {
            set.push(s.key(), self.config(&s, &self.grid.length)?);
        }
        Ok(())
    }

    /// Rule 13: whether a case is inelastic on the quadrant at a set-up no Q2 checks (not a
    /// quadrant twin of [`Common::full_annulus`]).
    pub fn quadrant_unchecked(&self, s: &Spec) -> bool {
        s.e_n < 1.0 && s.quadrant && !self.runs_whole(s)
    }

    /// Gap width d_w.
    pub fn gap(&self) -> f64 {
        self.r_out - self.r_in
    }

    /// n_binz for an aspect ratio: the thesis's where listed, else the same bin width as the
    /// longest listed case.
    pub fn axial_bins(&self, aspect: f64) -> Result<usize> {
        if let Some(&(_, n)) = self.aspects.iter().find(|a| a.0 == aspect) {
            return Ok(n);
        }
        let Some(&(a, n)) = self.aspects.last() else {
            bail!("shared.cylinder.aspects is empty");
        };
        Ok(((n as f64 * aspect / a).round() as usize).max(1))
    }

    /// The run length of a case: elastic or inelastic.
    pub fn length_of(&self, s: &Spec) -> &Length {
        if s.e_n == 1.0 {
            &self.elastic
        } else {
            &self.inelastic
        }
    }

    /// The configuration of a case, N from nu_av by (3.2) for the simulated sector.
    pub fn config(&self, s: &Spec, len: &Length) -> Result<RunConfig> {
        let length = s.aspect * self.gap();
        let bins = (self.radial_bins, self.axial_bins(s.aspect)?);
        Ok(cylinder_config(
            (self.r_in, self.r_out, length, self.nu_av),
            bins,
            s,
            self.t_wall,
            len,
        ))
    }

    /// Add a case with its own run length to a run set.
    pub fn push(&self, set: &mut RunSet, s: &Spec) -> Result<()> {
        set.push(s.key(), self.config(s, self.length_of(s))?);
        Ok(())
    }

    /// The Hirshfeld & Rapaport case (elastic, quadrant, omega_i of the profile).
    pub fn hr_spec(&self) -> Spec {
        Spec {
            aspect: self.hr.length / (self.hr.r_out - self.hr.r_in),
            ends: ends_of(self.hr.periodic),
            e_n: 1.0,
            omega: self.omega_in,
            quadrant: true,
        }
    }

    /// The Hirshfeld & Rapaport run.
    pub fn hr_config(&self) -> RunConfig {
        let h = &self.hr;
        cylinder_config(
            (h.r_in, h.r_out, h.length, h.nu_av),
            h.bins,
            &self.hr_spec(),
            self.t_wall,
            &self.elastic,
        )
    }
}

/// N from nu_av by (3.2), nu = N d^3 / (6 (R_o^2 - R_i^2) L) over the full annulus, a quarter of
/// it on the quadrant.
pub fn particles(r_in: f64, r_out: f64, length: f64, nu_av: f64, quadrant: bool) -> usize {
    let sector = if quadrant { 0.25 } else { 1.0 };
    (nu_av * 6.0 * (r_out * r_out - r_in * r_in) * length * sector).round() as usize
}

fn cylinder_config(
    (r_in, r_out, length, nu_av): (f64, f64, f64, f64),
    (nr, nz): (usize, usize),
    s: &Spec,
    t_wall: f64,
    len: &Length,
) -> RunConfig {
    RunConfig {
        scene: SceneConfig::Cylinder3d {
            n: particles(r_in, r_out, length, nu_av, s.quadrant),
            r_in,
            r_out,
            length,
            omega_in: s.omega,
            t_wall,
            ends: s.ends,
            quadrant: s.quadrant,
            omega_out: 0.0,
            inner: WallKind::Thermal,
            outer: WallKind::Thermal,
        },
        model: CollisionModel {
            e_n: s.e_n,
            tc: if s.e_n < 1.0 { 1e-9 } else { 0.0 },
            dr_tol: None,
            init: Init::Random,
        },
        length: len.run_length(),
        observe: ObserveConfig {
            series: true,
            radial_bins: Some(nr),
            axial_bins: Some(nz),
            ..Default::default()
        },
        replica: 0,
    }
}

/// One finished case: its run and its (r, z) field.
pub struct Case<'a> {
    /// The case.
    pub spec: Spec,
    /// The cached run.
    pub run: &'a Run,
    /// Its field over the whole averaging window.
    pub field: Field,
}

impl Case<'_> {
    /// The run's label when it missed the E(t) plateau, for [`Test::gated`].
    pub fn unsteady(&self) -> Vec<String> {
        self.unsteady_label().into_iter().collect()
    }

    /// The run's label when it missed the E(t) plateau, for a curve's points.
    pub fn unsteady_label(&self) -> Option<String> {
        (!self.run.result.transient.plateau_reached).then(|| self.spec.label())
    }
}

/// The finished case `s` among a stage's runs.
pub fn case<'a>(runs: &Keyed<'a, Run>, s: &Spec) -> Result<Case<'a>> {
    let run = runs.one(&s.key())?;
    let field = field_of(&run.result, s.omega, &s.label())?.at_ends(s.ends);
    Ok(Case {
        spec: *s,
        run,
        field,
    })
}

/// A run's E(t) per particle against collisions per particle.
pub fn energy(c: &Case<'_>) -> Result<Vec<(f64, f64)>> {
    let Some(s) = &c.run.result.series else {
        bail!("{}: the run has no E(t) series", c.spec.label());
    };
    Ok(s.cpp
        .iter()
        .copied()
        .zip(s.energy.iter().copied())
        .collect())
}

/// "E(t) is in a statistical steady state": the mean E over the first half of the averaging
/// window matches that over the second within [`STEADY_TOLERANCE`] (errors from block means,
/// [`window_mean`]), gated on the run's own plateau.
pub fn steady(c: &Case<'_>) -> Result<Test> {
    let e = energy(c)?;
    let start = c.run.result.transient.cpp;
    let sampled: Vec<f64> = e.iter().filter(|p| p.0 >= start).map(|p| p.1).collect();
    let (a, b) = sampled.split_at(sampled.len() / 2);
    let (x, y) = (window_mean(a), window_mean(b));
    let gap = x.minus(y).scale(1.0 / y.value);
    let what = "(E over the first half of the window - E over the second) / E over the second";
    Ok(
        crate::analysis::curve::matches(what, gap, 0.0, STEADY_TOLERANCE, K_SIGMA)
            .gated(&c.unsteady()),
    )
}

/// Reduced radius (r - R_i)/d_w of the field's radial bins.
pub fn reduced(f: &Field) -> Vec<f64> {
    f.r.iter().map(|r| (r - f.r_in) / f.gap()).collect()
}

/// The vortex field (V_r, V_z) over (r~, z) as arrows, one per bin.
pub fn vortex_panel(title: &str, f: &Field) -> Panel {
    let (vr, vz) = (f.map(Quantity::Vr), f.map(Quantity::Vz));
    let rr = reduced(f);
    let pts = (0..f.nr * f.nz).map(|i| {
        let (ir, iz) = (i / f.nz, i % f.nz);
        (rr[ir], f.z[iz] / f.gap(), vr[i].value, vz[i].value)
    });
    let arrows = Arrows::new(pts, 1.2 / f.nr as f64).coloured(Quantity::Vr.label());
    let top = arrows.max_norm();
    Panel::new(
        format!("{title} (longest arrow {})", fmt_sig(top, 2)),
        "(r - R_i)/d_w",
        "z / d_w",
    )
    .arrows(arrows)
    .equal_aspect()
}

/// A contour map of `q` over (r~, z/d_w).
pub fn map_panel(title: &str, f: &Field, q: Quantity) -> Panel {
    let v = f.map(q);
    Panel::new(title, "(r - R_i)/d_w", "z / d_w").heatmap(Heatmap {
        label: q.label().into(),
        x_range: (0.0, 1.0),
        y_range: (0.0, f.length / f.gap()),
        nx: f.nr,
        ny: f.nz,
        values: v.iter().map(|e| e.value).collect(),
    })
}

/// A profile as a series with error bars.
pub fn profile(label: impl Into<String>, x: &[f64], y: &[Estimate]) -> Series {
    Series::new(
        label,
        Style::LinePoints,
        x.iter().zip(y).map(|(x, e)| (*x, e.value, Some(e.stderr))),
    )
}

/// Radial profile q(r~) of a case.
pub fn radial_series(label: impl Into<String>, f: &Field, q: Quantity) -> Series {
    profile(label, &reduced(f), &f.radial(q))
}

/// Axial profile q(z/d_w) of a case.
pub fn axial_series(label: impl Into<String>, f: &Field, q: Quantity) -> Series {
    let z: Vec<f64> = f.z.iter().map(|z| z / f.gap()).collect();
    profile(label, &z, &f.axial(q))
}

/// Radial profiles q(r~) at `count` axial bins spread over the length (the thesis's "at
/// different z").
pub fn radial_at_z(title: &str, f: &Field, q: Quantity, count: usize) -> Panel {
    let map = f.map(q);
    let rr = reduced(f);
    let mut panel = Panel::new(title, "(r - R_i)/d_w", q.label());
    for j in 0..count {
        let iz = (j * (f.nz - 1)) / count.saturating_sub(1).max(1);
        let col: Vec<Estimate> = (0..f.nr).map(|ir| map[ir * f.nz + iz]).collect();
        panel = panel.with(profile(format!("z = {}", fmt_sig(f.z[iz], 3)), &rr, &col));
    }
    panel
}

/// Rule 13 (revised 2026-12-23 after review; from thesis line 1409, "the procedure of using
/// only one quadrant is not valid" for inelastic flow): a part that rests on an inelastic
/// quadrant run at a set-up no Q2 checks is "inconclusive: quadrant not checked at this
/// set-up", the quadrant's own outcome shown, leaning as Q2 (`fig5_14`) leans. Parts on
/// checked or elastic cases pass unchanged.
pub fn rule13(c: &Common, specs: &[&Spec], test: Test) -> Test {
    let unchecked: Vec<String> = specs
        .iter()
        .filter(|s| c.quadrant_unchecked(s))
        .map(|s| format!("{}, omega_i = {}", s.label(), s.omega))
        .collect();
    if unchecked.is_empty() {
        return test;
    }
    let mut t = test;
    t.criterion = format!(
        "{} Rule 13 (revised 2026-12-23 after review; from thesis line 1409): inconclusive: quadrant not checked at this set-up ({}); on the quadrant alone this part is {}; it leans as Q2 (fig5_14) leans, and the full-annulus runs at paper decide it.",
        t.criterion,
        unchecked.join("; "),
        outcome_word(t.outcome)
    );
    t.outcome = Outcome::Inconclusive;
    t.needs = Some(Needs::Other(
        "the full annulus at this set-up (paper)".into(),
    ));
    t
}

/// A part that rests on a case this profile does not run ([`Common::runs_case`]):
/// inconclusive, saying which profile field leaves it out and that `paper` runs it.
pub fn not_run(c: &Common, s: &Spec) -> Test {
    let why = if s.ends == Ends::Periodic && !c.periodic_inelastic {
        "the inelastic cases with periodic ends run at paper (shared.cylinder.periodic_inelastic)"
    } else {
        "the inelastic quadrant cases that no Q2 checks run at paper, on the full annulus (shared.cylinder.unchecked_quadrants)"
    };
    let whole = Spec {
        quadrant: false,
        ..*s
    };
    let cost = c
        .config(&whole, c.length_of(s))
        .map(|cfg| crate::pipeline::estimated_cpu_seconds(&cfg))
        .map_or(String::new(), |cpu| {
            format!(
                " On the full annulus at this profile's run length it would take about {} CPU s (estimated, at most {} collisions per particle).",
                fmt_sig(cpu, 2),
                c.length_of(s).total_cpp()
            )
        });
    Test::new(
        Outcome::Inconclusive,
        format!(
            "Not run at this profile ({}): {why}. Here the case would run on the quadrant, which no Q2 checks at this set-up, so rule 13 would leave this part inconclusive anyway.{cost}",
            s.label()
        ),
    )
    .needs(Needs::Other(format!("the paper profile's run of {}", s.label())))
}

/// An outcome in words, for criteria that show a replaced or second reading's verdict.
pub fn outcome_word(o: Outcome) -> &'static str {
    match o {
        Outcome::Reproduced => "reproduced",
        Outcome::NotReproduced => "not reproduced",
        Outcome::Inconclusive => "inconclusive",
    }
}

/// The conjunction of tests: not reproduced when any is, reproduced when all are, else
/// inconclusive; the criteria joined, the first deciding value kept.
pub fn all_of(tests: Vec<Test>, criterion: &str) -> Test {
    let outcome = if tests.iter().any(|t| t.outcome == Outcome::NotReproduced) {
        Outcome::NotReproduced
    } else if tests.iter().all(|t| t.outcome == Outcome::Reproduced) {
        Outcome::Reproduced
    } else {
        Outcome::Inconclusive
    };
    let parts: Vec<String> = tests
        .iter()
        .map(|t| format!("[{}] {}", outcome_word(t.outcome), t.criterion))
        .collect();
    let mut out = tests
        .into_iter()
        .next()
        .unwrap_or_else(|| Test::new(Outcome::Inconclusive, ""));
    out.outcome = outcome;
    out.criterion = format!("{criterion}: {}", parts.join(" AND "));
    out
}

/// Rule 12 for a part the thesis words two ways: the readings' common outcome where they
/// agree, else "inconclusive: thesis ambiguous"; each reading's verdict is shown.
pub fn readings(a: (&str, Test), b: (&str, Test)) -> Test {
    let (oa, ob) = (a.1.outcome, b.1.outcome);
    let shown = format!(
        "Reading {}: {} ({}). Reading {}: {} ({}).",
        a.0,
        outcome_word(oa),
        a.1.criterion,
        b.0,
        outcome_word(ob),
        b.1.criterion
    );
    let mut out = a.1;
    if oa == ob {
        out.criterion = format!("Both readings agree. {shown}");
    } else {
        out.outcome = Outcome::Inconclusive;
        out.criterion = format!("Inconclusive: thesis ambiguous. {shown}");
        out.needs = Some(Needs::Other(
            "the thesis's intended reading (it words this part two ways)".into(),
        ));
    }
    out
}

/// What every chapter-5 stage states about its setting.
pub fn common_assumptions(c: &Common) -> Vec<String> {
    vec![
        format!(
            "Spheres between R_i = {} and R_o = {} (d_w = {}), inner wall rotating at omega_i = {}, both radial walls thermal at T_w = {} (the thesis does not state T_w); N from nu_av = {} by (3.2) over the simulated sector: at L/d_w = 4 the quadrant holds {} spheres. The captions' N = 47295 fits L/d_w = 2 only (46875 by (3.2)); it is taken as a misprint for 4 and 5.",
            c.r_in,
            c.r_out,
            c.gap(),
            c.omega_in,
            c.t_wall,
            c.nu_av,
            particles(c.r_in, c.r_out, 4.0 * c.gap(), c.nu_av, true)
        ),
        format!(
            "The thesis's N = 365748 for the full annulus at L/d_w = 4 (Fig. 5.12's caption, line 1412) is nu_av = {} by (3.2), against its own nu_av = 0.2; every e_n here is run at nu_av = {} (N = {} on the full annulus).",
            fmt_sig(365748.0 / (6.0 * (c.r_out * c.r_out - c.r_in * c.r_in) * 4.0 * c.gap()), 3),
            c.nu_av,
            particles(c.r_in, c.r_out, 4.0 * c.gap(), c.nu_av, false)
        ),
        format!(
            "Rule 13 (revised 2026-12-23 after review; from thesis line 1409): the inelastic quadrant runs of C5.6-C5.10 are judged on the full annulus where it is run (reflecting ends, L/d_w = 4, e_n in {:?}); a part resting on a quadrant run at a set-up no Q2 checks is inconclusive: quadrant not checked at this set-up.",
            c.full_annulus
        ),
        format!(
            "Elastic runs: the quadrant with 90-degree rotating seams, a transient of at least {} collisions per particle (extended to at most {} until E(t) has a plateau), then {} averaged over snapshots every {} in {} batches; inelastic runs: {} + {} (at most {}) on the {}{}. The thesis: N x 8000 and N x 6000 collisions.",
            c.elastic.transient_cpp,
            c.elastic.max_transient_cpp,
            c.elastic.sample_cpp,
            c.elastic.snapshot_every_cpp,
            c.elastic.batches,
            c.inelastic.transient_cpp,
            c.inelastic.sample_cpp,
            c.inelastic.max_transient_cpp,
            if c.inelastic_quadrant { "quadrant" } else { "full annulus" },
            if c.inelastic_quadrant {
                " (an assumption of this profile: the thesis runs the full annulus because inelastic flow need not stay axisymmetric; the quadrant forces axisymmetry with period 90 degrees)"
            } else {
                ""
            }
        ),
        "Profiles average bins over particles (V, T) or over bins (nu, l); every error is the batch-means standard error of the averaged quantity itself, multiplied by the run's blocking factor where merging batches raises it (batches shorter than the flow's correlation time; where merging in fours raises it more than in pairs, the correlation spans several batches and the factor is itself a lower bound). nu(r) is (3.27) as written, which divides each bin's count by the mean bin volume (thesis line 832), so a uniform gas reads rising as r, by 1.46 across the gap; the density from each bin's own volume and from the volume centres can reach (less the half-diameter contact layer at the radial walls and at reflecting ends) are reported beside it. Revised 2026-12-23 after review; from thesis line 832: shape claims (rises, peaks, monotonic) are judged on the own-volume nu over the bins the contact layer does not cut; claims on a wall value keep the wall bin.".into(),
    ]
}

/// Parameters of a chapter-5 stage: its own block plus the profile's `shared.cylinder`.
#[derive(Clone, Debug, Deserialize)]
#[serde(transparent)]
pub struct Ch5<P> {
    /// The stage's own block.
    pub own: P,
    #[serde(skip)]
    common: Option<Common>,
}

impl<P> Ch5<P> {
    /// Attach the profile's `shared.cylinder` block.
    pub fn load(self, profile: &Profile) -> Result<Self> {
        let common: Common = profile.shared("cylinder")?;
        if !common.full_annulus.is_empty() && !common.inelastic_quadrant {
            bail!("shared.cylinder.full_annulus = {:?}: inelastic runs are on the full annulus at this profile (inelastic_quadrant = false); set it to []", common.full_annulus);
        }
        if let Some(e) = common.full_annulus.iter().find(|e| !common.e_n.contains(e)) {
            bail!(
                "shared.cylinder.full_annulus: e_n = {e} is not one of e_n = {:?}",
                common.e_n
            );
        }
        Ok(Ch5 {
            own: self.own,
            common: Some(common),
        })
    }

    /// The shared settings (filled in by [`Ch5::load`]).
    pub fn common(&self) -> &Common {
        self.common
            .as_ref()
            .expect("Ch5::common before Ch5::load: the stage's with_shared must call load")
    }
}

/// The own block of a stage with no settings of its own: `()` in the profile.
#[derive(Clone, Copy, Debug, Deserialize)]
pub struct NoOwn;

/// Implement [`crate::thesis::Stage`] for a chapter-5 stage type with inherent
/// `plan(&self, &Common, &Own) -> Result<RunSet>` and
/// `judge(&self, &Common, &Own, &Keyed<Run>) -> Result<StageOutput>`.
macro_rules! cylinder_stage {
    ($ty:ty, $id:literal, $title:literal, $claims:expr, $own:ty) => {
        impl $crate::thesis::Stage for $ty {
            type Params = $crate::thesis::ch5::Ch5<$own>;
            fn id(&self) -> &'static str {
                $id
            }
            fn title(&self) -> &'static str {
                $title
            }
            fn scene(&self) -> $crate::pipeline::Scene {
                $crate::pipeline::Scene::Cylinder3d
            }
            fn claims(&self) -> &'static [$crate::analysis::ClaimSpec] {
                $claims
            }
            fn with_shared(
                &self,
                p: Self::Params,
                profile: &$crate::pipeline::Profile,
            ) -> anyhow::Result<Self::Params> {
                p.load(profile)
            }
            fn runs(&self, p: &Self::Params) -> anyhow::Result<$crate::analysis::RunSet> {
                self.plan(p.common(), &p.own)
            }
            fn analyse(
                &self,
                p: &Self::Params,
                runs: &$crate::analysis::Keyed<'_, $crate::pipeline::Run>,
            ) -> anyhow::Result<$crate::pipeline::StageOutput> {
                self.judge(p.common(), &p.own, runs)
            }
        }
    };
}
pub(crate) use cylinder_stage;

/// The curve `y_name`(x) of a profile, every point carrying its run's steadiness (`unsteady`:
/// the run's label when it never reached its plateau, as [`Case::unsteady_label`]).
pub fn curve(
    y_name: &str,
    x_name: &str,
    x: &[f64],
    y: &[Estimate],
    unsteady: Option<String>,
) -> Curve {
    let mut c = Curve::new(y_name, x_name);
    for (x, y) in x.iter().zip(y) {
        c.push(CurvePt {
            x: *x,
            ours: None,
            y: *y,
            unsteady: unsteady.clone(),
            at: format!("{x_name} = {}", fmt_sig(*x, 3)),
        });
    }
    c
}

/// Add the shared assumptions to a stage's output, with rule 6's blocking check of every run
/// the stage used ([`crate::analysis::cylinder::Blocking`]).
pub fn with_common(
    mut out: crate::pipeline::StageOutput,
    c: &Common,
    runs: &Keyed<'_, Run>,
) -> crate::pipeline::StageOutput {
    for a in common_assumptions(c) {
        out = out.assume(a);
    }
    let checks: Vec<String> = runs
        .iter()
        .filter_map(|(key, run)| {
            let omega = key.num("omega").unwrap_or(c.omega_in);
            let field = field_of(&run.result, omega, "").ok()?;
            Some(format!("{key}: {}", field.blocking.describe()))
        })
        .collect();
    if checks.is_empty() {
        return out;
    }
    let families: Vec<String> = c
        .aspects
        .iter()
        .map(|&(a, nz)| {
            let dof = c.length_of(&c.spec(a, Ends::Reflecting, 1.0)).batches as f64 - 1.0;
            format!(
                "{nz} bins (L/d_w = {a}): {} normal, {} at {dof} dof, {} at {} dof",
                fmt_sig(k_family(K_SIGMA, nz), 3),
                fmt_sig(k_family_t(K_SIGMA, nz, Some(dof)), 3),
                fmt_sig(
                    k_family_t(K_SIGMA, nz, Some(((dof + 1.0) / 2.0 - 1.0).max(1.0))),
                    3
                ),
                ((dof + 1.0) / 2.0 - 1.0).max(1.0)
            )
        })
        .collect();
    out.assume(format!(
        "Blocking check of the batch means (rule 6), per run: {}.",
        checks.join("; ")
    ))
    .assume(format!(
        "Thresholds are t quantiles at the degrees of freedom of the blocking level each error carries (rule 6; revised 2026-12-24 after review, issue 27): a V_r(z) bin counts towards the vortices when resolved beyond the 2-sigma level corrected for the bins, {} (the second figure where merging batches in pairs raises the error). So fewer bins are resolved than under normal quantiles, and some counts lose their exact bound at this profile; the longer runs of paper restore them.",
        families.join("; ")
    ))
}

/// The thesis's vortex counts at the aspect ratios of sec. 5.1.
pub const THESIS_COUNTS: [(f64, usize); 3] = [(2.0, 2), (4.0, 4), (5.0, 6)];

/// The thesis's vortex count at an aspect ratio of sec. 5.1.
pub fn thesis_count(aspect: f64) -> Option<usize> {
    THESIS_COUNTS.iter().find(|a| a.0 == aspect).map(|a| a.1)
}

/// The vortex-count claim of Figs. 5.5 and 5.7 at every aspect ratio of the profile, with
/// its arrow panels.
pub fn counts(
    c: &Common,
    ends: Ends,
    spec: &'static ClaimSpec,
    runs: &Keyed<'_, Run>,
) -> Result<(Claim, Vec<Panel>)> {
    let mut claim = Claim::new(spec);
    let mut panels = Vec::new();
    for (i, &(aspect, _)) in c.aspects.iter().enumerate() {
        let x = case(runs, &c.spec(aspect, ends, 1.0))?;
        let v = x.field.vortices(ends, K_SIGMA);
        if let Some(n) = thesis_count(aspect) {
            claim = claim.part(
                format!("{n} vortices at {}", x.spec.label()),
                v.count_test(n).gated(&x.unsteady()),
            );
        }
        let title = format!(
            "({}) L/d_w = {aspect}: {} vortices",
            (b'a' + i as u8) as char,
            v.range()
        );
        panels.push(vortex_panel(&title, &x.field));
    }
    for &(aspect, n) in THESIS_COUNTS
        .iter()
        .filter(|t| !c.aspects.iter().any(|a| a.0 == t.0))
    {
        let spec = c.spec(aspect, ends, 1.0);
        let length = c.length_of(&spec);
        let why = format!(
            "L/d_w = {aspect} is not run at this profile; one run is {} spheres on the quadrant for up to {} collisions per particle at this profile's length ({:.1e} collisions), and runs at paper",
            particles(c.r_in, c.r_out, aspect * c.gap(), c.nu_av, true),
            length.total_cpp(),
            particles(c.r_in, c.r_out, aspect * c.gap(), c.nu_av, true) as f64 * length.total_cpp(),
        );
        claim = claim.part(
            format!("{n} vortices at {}", spec.label()),
            crate::analysis::curve::not_run(&why),
        );
    }
    Ok((claim, panels))
}

/// The ten panels of Figs. 5.8 and 5.9: (a, c, e, g, i) radial, (b, d, f, h, j) axial
/// profiles of nu, T, V_theta, V_r, V_z.
pub fn profile_panels(x: &Case<'_>) -> Vec<Panel> {
    let qs = [
        Quantity::Nu,
        Quantity::T,
        Quantity::Vt,
        Quantity::Vr,
        Quantity::Vz,
    ];
    let mut panels = Vec::new();
    for (i, q) in qs.iter().enumerate() {
        let tag = |j: usize| (b'a' + (2 * i + j) as u8) as char;
        let mut radial = Panel::new(
            format!("({}) {}(r)", tag(0), q.label()),
            "(r - R_i)/d_w",
            q.label(),
        )
        .with(radial_series("", &x.field, *q));
        if *q == Quantity::Nu {
            radial = radial
                .with(radial_series("own bin volume", &x.field, Quantity::NuLocal))
                .with(radial_series(
                    "accessible volume",
                    &x.field,
                    Quantity::NuAccessible,
                ));
        }
        panels.push(radial);
        panels.push(
            Panel::new(
                format!("({}) {}(z)", tag(1), q.label()),
                "z / d_w",
                q.label(),
            )
            .with(axial_series("", &x.field, *q)),
        );
    }
    panels
}

/// Delta nu/nu_av (nu_av the nominal mean volume fraction, as the thesis divides by 0.2) or
/// Delta T/T_av (T_av the mean of T(z)) of one case, over the bins the contact layer does not
/// cut (revised 2026-12-23 after review; from thesis line 832: the end bins of reflecting
/// ends read low in nu by their inaccessible half-diameter, which alone inflates Delta nu).
pub fn band(x: &Case<'_>, q: Quantity, nu_av: f64) -> Estimate {
    let c = x.field.axial_contrast_uncut(q);
    match q {
        Quantity::Nu => c.delta.scale(1.0 / nu_av),
        _ => c.relative(),
    }
}

/// The curve of a contrast against e_n.
pub fn band_curve(name: &str, cases: &[Case<'_>], q: Quantity, nu_av: f64) -> Curve {
    let mut c = Curve::new(name, "e_n");
    for x in cases {
        c.push(CurvePt {
            x: x.spec.e_n,
            ours: None,
            y: band(x, q, nu_av),
            unsteady: x.unsteady_label(),
            at: format!("e_n = {}", x.spec.e_n),
        });
    }
    c
}

/// Panels of q(z) for each e_n and the contrast against e_n.
pub fn band_panels(cases: &[Case<'_>], q: Quantity, name: &str, nu_av: f64) -> Vec<Panel> {
    let mut panels = Vec::new();
    for x in cases {
        let title = format!(
            "({}) e_n = {}",
            (b'a' + panels.len() as u8) as char,
            x.spec.e_n
        );
        panels.push(Panel::new(title, "z / d_w", q.label()).with(axial_series("", &x.field, q)));
    }
    let e: Vec<f64> = cases.iter().map(|x| x.spec.e_n).collect();
    let d: Vec<Estimate> = cases.iter().map(|x| band(x, q, nu_av)).collect();
    let title = format!(
        "({}) {name} against e_n",
        (b'a' + panels.len() as u8) as char
    );
    panels.push(Panel::new(title, "e_n", name).with(profile("simulation (± s.e.)", &e, &d)));
    panels
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test(o: Outcome) -> Test {
        Test::new(o, "criterion")
    }

    /// Rule 12: readings that agree give their outcome; readings that disagree give
    /// "inconclusive: thesis ambiguous" with both verdicts in the criterion.
    #[test]
    fn readings_agree_or_are_ambiguous() {
        let same = readings(
            ("A", test(Outcome::Reproduced)),
            ("B", test(Outcome::Reproduced)),
        );
        assert_eq!(same.outcome, Outcome::Reproduced);
        let split = readings(
            ("A", test(Outcome::NotReproduced)),
            ("B", test(Outcome::Reproduced)),
        );
        assert_eq!(split.outcome, Outcome::Inconclusive);
        assert!(split.criterion.contains("thesis ambiguous"));
        assert!(split.criterion.contains("Reading A: not reproduced"));
        assert!(split.criterion.contains("Reading B: reproduced"));
    }

    /// A conjunction fails when a part fails and holds only when every part holds.
    #[test]
    fn all_of_is_a_conjunction() {
        use Outcome::*;
        let o = |v: &[Outcome]| all_of(v.iter().map(|&x| test(x)).collect(), "both").outcome;
        assert_eq!(o(&[Reproduced, Reproduced]), Reproduced);
        assert_eq!(o(&[Reproduced, Inconclusive]), Inconclusive);
        assert_eq!(o(&[Inconclusive, NotReproduced]), NotReproduced);
    }

    /// Rule 13 at quick's set-up: the reflecting e_n = 0.9 case is judged on its full annulus
    /// and passes; e_n = 0.99 and periodic ends would stay on the quadrant, unchecked, and turn
    /// inconclusive whatever the quadrant says; elastic cases are never touched. Quick runs
    /// neither (`periodic_inelastic` and `unchecked_quadrants` off): its run lists hold the
    /// checked cases alone, the rest are listed as not run, and their parts are inconclusive.
    #[test]
    fn rule13_marks_only_unchecked_inelastic_quadrants() {
        let profile = Profile::resolve("quick").unwrap();
        let c: Common = profile.shared("cylinder").unwrap();
        let refl = c.inelastic_specs(Ends::Reflecting);
        let per = c.inelastic_specs(Ends::Periodic);
        let by = |v: &[Spec], e: f64| *v.iter().find(|s| s.e_n == e).unwrap();
        let (e1, e9) = (by(&refl, 1.0), by(&refl, 0.9));
        assert!(!e9.quadrant && e1.quadrant);
        assert_eq!(refl.len(), 2, "{refl:?}");
        let e99 = by(&c.not_run_specs(Ends::Reflecting), 0.99);
        assert!(e99.quadrant && c.quadrant_unchecked(&e99));
        assert_eq!(c.quadrant_twins().len(), 1);
        let pass = |s: &Spec| rule13(&c, &[s], test(Outcome::Reproduced)).outcome;
        assert_eq!(pass(&e1), Outcome::Reproduced);
        assert_eq!(pass(&e9), Outcome::Reproduced);
        assert_eq!(pass(&e99), Outcome::Inconclusive);
        assert_eq!(not_run(&c, &e99).outcome, Outcome::Inconclusive);
        assert_eq!(per.len(), 1, "{per:?}");
        assert_eq!(per[0].e_n, 1.0);
        assert_eq!(c.not_run_specs(Ends::Periodic).len(), 2);
        assert_eq!(
            pass(&c.spec(4.0, Ends::Periodic, 0.9)),
            Outcome::Inconclusive
        );
    }
}
