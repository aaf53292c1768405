//! Tables 4.1-4.3: the mean Knudsen number Kn = lambda_av / d_w of every run of the grid, at
//! nu_av = 0.05, 0.1 and 0.4, beside the thesis's values (copied here). The thesis does not
//! define lambda, so five definitions stand side by side (as Table 2.1's stage does):
//!
//! * `Enskog (local)`: the one estimator of chapters 2 and 4
//!   ([`crate::analysis::mean_free_path`]): the Enskog lambda of each radial bin's nu(r),
//!   averaged over the equal-width radial bins across the gap unweighted (a line average over
//!   r, as (2.7) averages over y), over d_w;
//! * `measured`: sqrt(pi T / 2) x the mean free time, T the particle-weighted mean of the local
//!   T(r) and the free time N t / (2 N_col) over the sampling window;
//! * `lab`: the lab-frame rms speed sqrt(2 E) x the same free time (the mean flow included);
//! * `dilute`: the Boltzmann value 1 / (sqrt 2 n d) = pi d / (4 sqrt 2 nu_av);
//! * `Enskog (uniform)`: the dilute value over the contact value g(nu_av) (Henderson).
//!
//! Claim D4.1 (owned by `tab4_3`, reported on all three tables): our local-Enskog Kn over the
//! thesis's for the e_n = 0.99 and 1 rows, each other definition's ratio beside it; inconclusive,
//! since the thesis does not define lambda (revised 2026-12-23 after review; from thesis line
//! 165: "The average Knudsen number is defined as Kn = lambda_av/d_w", lambda_av undefined).
//! The e_n = 0.6 rows (Table 4.1:
//! 1.5e-5 to 1.2e-4 at d_w = 75) lie orders below the dilute estimate and are reported beside
//! ours, not judged; Table 4.2's 0.53 (e_n = 0.6, omega_i = 1, d_w = 10) is ten times its neighbours,
//! likely a misprint.

use std::f64::consts::PI;

use anyhow::{Context, Result};
use serde::Serialize;

use super::runs::{Case, TcCommon, ELASTIC, MILD, NARROW, WIDE};
use super::{Couette, Ident};
use crate::analysis::radial;
use crate::analysis::torque::{torques, Torques};
use crate::analysis::{
    fmt_sig, mean_free_path, Claim, ClaimSpec, Estimate, Keyed, Needs, Outcome, RunSet, Test,
};
use crate::pipeline::{Run, StageOutput};
use crate::theory::eos::contact_g;

/// Why D4.1 cannot be judged.
const NO_LAMBDA: &str = "the thesis does not define lambda";

/// One row of Tables 4.1-4.3 as printed: e_n, omega_i, Kn at d_w = 75 and at d_w = 10.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct KnRow {
    /// e_n.
    pub e_n: f64,
    /// omega_i.
    pub omega: f64,
    /// Kn at d_w = 75.
    pub wide: f64,
    /// Kn at d_w = 10.
    pub narrow: f64,
}

const fn row(e_n: f64, omega: f64, wide: f64, narrow: f64) -> KnRow {
    KnRow {
        e_n,
        omega,
        wide,
        narrow,
    }
}

/// Table 4.1 (nu_av = 0.05, N = 1888 / 396).
pub const TABLE4_1: [KnRow; 12] = [
    row(0.6, 0.05, 0.00016, 0.58),
    row(0.6, 0.1, 0.00082, 0.611),
    row(0.6, 0.5, 0.0045, 0.59),
    row(0.6, 1.0, 0.0073, 0.59),
    row(0.99, 0.05, 0.065, 0.56),
    row(0.99, 0.1, 0.0658, 0.60),
    row(0.99, 0.5, 0.057, 0.67),
    row(0.99, 1.0, 0.051, 0.72),
    row(1.0, 0.05, 0.0656, 0.56),
    row(1.0, 0.1, 0.066, 0.61),
    row(1.0, 0.5, 0.057, 0.678),
    row(1.0, 1.0, 0.052, 0.724),
];

/// Table 4.2 (nu_av = 0.1, N = 3788 / 780); its e_n = 0.99 and 1 rows start at omega_i = 0.01.
pub const TABLE4_2: [KnRow; 12] = [
    row(0.6, 0.05, 0.0000154, 0.07),
    row(0.6, 0.1, 0.000053, 0.067),
    row(0.6, 0.5, 0.000079, 0.053),
    row(0.6, 1.0, 0.000121, 0.53),
    row(0.99, 0.01, 0.031, 0.297),
    row(0.99, 0.1, 0.031, 0.33),
    row(0.99, 0.5, 0.0254, 0.375),
    row(0.99, 1.0, 0.022, 0.395),
    row(1.0, 0.01, 0.031, 0.296),
    row(1.0, 0.1, 0.031, 0.332),
    row(1.0, 0.5, 0.0256, 0.376),
    row(1.0, 1.0, 0.0226, 0.396),
];

/// Table 4.3 (nu_av = 0.4, N = 15072 / 3036).
pub const TABLE4_3: [KnRow; 12] = [
    row(0.6, 0.05, 8.21e-7, 0.0694),
    row(0.6, 0.1, 1.01e-6, 0.067),
    row(0.6, 0.5, 1.91e-6, 0.058),
    row(0.6, 1.0, 2.85e-6, 0.054),
    row(0.99, 0.05, 0.0035, 0.049),
    row(0.99, 0.1, 0.00375, 0.061),
    row(0.99, 0.5, 0.0031, 0.071),
    row(0.99, 1.0, 0.0023, 0.075),
    row(1.0, 0.05, 0.0041, 0.048),
    row(1.0, 0.1, 0.0042, 0.059),
    row(1.0, 0.5, 0.0035, 0.071),
    row(1.0, 1.0, 0.0030, 0.074),
];

/// One Knudsen table.
pub struct Table {
    ident: Ident,
    nu: usize,
}

/// Table 4.1.
pub const TAB4_1: Table = Table {
    ident: Ident {
        id: "tab4_1",
        title: "Table 4.1: Kn = lambda_av / d_w at nu_av = 0.05",
        owns: false,
    },
    nu: 0,
};
/// Table 4.2.
pub const TAB4_2: Table = Table {
    ident: Ident {
        id: "tab4_2",
        title: "Table 4.2: Kn = lambda_av / d_w at nu_av = 0.1",
        owns: false,
    },
    nu: 1,
};
/// Table 4.3; owns D4.1 over all three tables.
pub const TAB4_3: Table = Table {
    ident: Ident {
        id: "tab4_3",
        title: "Table 4.3: Kn = lambda_av / d_w at nu_av = 0.4",
        owns: true,
    },
    nu: 2,
};

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "D4.1",
    statement: "diagnostic, not counted: our Kn = lambda_av / d_w beside the thesis's (Tables 4.1-4.3), several lambda definitions side by side (the thesis does not define lambda, so no part can be reproduced or refuted: rule 11; was C4.1 until 2026-12-24)",
}];

fn thesis(nu: usize) -> &'static [KnRow; 12] {
    match nu {
        0 => &TABLE4_1,
        1 => &TABLE4_2,
        _ => &TABLE4_3,
    }
}

/// Our Kn of one run under each definition.
#[derive(Clone, Debug, Serialize)]
struct OurKn {
    e_n: f64,
    thesis_omega: f64,
    omega: f64,
    d_w: f64,
    thesis: f64,
    measured: f64,
    lab: f64,
    dilute: f64,
    enskog: f64,
    enskog_local: f64,
    steady: bool,
    /// Torques on the two cylinders (issue 29; the `torques` metric lists them per run).
    #[serde(skip)]
    torque: Option<Torques>,
}

/// The run standing for a thesis row: the same omega_i, or the grid's lowest for a thesis
/// omega_i below it (Table 4.2's 0.01); `None` when the grid has no such run.
fn our_omega(c: &TcCommon, w: f64) -> Option<f64> {
    if c.omega.iter().any(|&x| (x - w).abs() < 1e-12) {
        Some(w)
    } else if w < c.omega[0] {
        Some(c.omega[0])
    } else {
        None
    }
}

fn kn(c: &TcCommon, run: &Run, case: &Case, thesis: f64, thesis_omega: f64) -> Result<OurKn> {
    let d_w = c.gaps[case.gap];
    let res = &run.result;
    let n = res.counters.n as f64;
    let dc = res.counters.collisions as f64 - res.transient.cpp * n;
    let dt = res.counters.sim_time - res.transient.time;
    let tau = n * dt / (2.0 * dc);
    let s = radial::analyse(&run.config, res)?;
    let (mut w, mut wt) = (0.0, 0.0);
    for ((nu, t), r) in s.profiles.nu.iter().zip(&s.profiles.t).zip(&s.profiles.r) {
        if nu.mean.is_finite() && t.mean.is_finite() {
            w += nu.mean * r;
            wt += nu.mean * r * t.mean * s.scales.temperature;
        }
    }
    let series = res.series.as_ref().context("grid run has no E(t) series")?;
    let e: Vec<f64> = series
        .cpp
        .iter()
        .zip(&series.energy)
        .filter(|(&cpp, _)| cpp >= res.transient.cpp)
        .map(|(_, &e)| e)
        .collect();
    let e_mean = e.iter().sum::<f64>() / e.len().max(1) as f64;
    let nu_av = c.nu_av(case.nu);
    let dilute = PI / (4.0 * 2f64.sqrt() * nu_av);
    Ok(OurKn {
        e_n: case.e_n,
        thesis_omega,
        omega: case.omega,
        d_w,
        thesis,
        measured: (PI * (wt / w) / 2.0).sqrt() * tau / d_w,
        lab: (2.0 * e_mean).sqrt() * tau / d_w,
        dilute: dilute / d_w,
        enskog: dilute / contact_g(nu_av, 2) / d_w,
        enskog_local: mean_free_path::enskog_kn(
            &s.profiles.nu.iter().map(|m| m.mean).collect::<Vec<_>>(),
            d_w,
        ),
        steady: res.transient.plateau_reached,
        torque: res.wall_exchange.as_ref().and_then(torques),
    })
}

impl Table {
    fn rows(&self, c: &TcCommon, r: &Keyed<'_, Run>, nu: usize) -> Result<Vec<OurKn>> {
        let mut out = Vec::new();
        for t in thesis(nu) {
            let Some(w) = our_omega(c, t.omega) else {
                continue;
            };
            for (gap, value) in [(WIDE, t.wide), (NARROW, t.narrow)] {
                let case = c.case(nu, gap, t.e_n, w);
                out.push(kn(c, c.get(r, &case)?, &case, value, t.omega)?);
            }
        }
        Ok(out)
    }
}

fn text(rows: &[OurKn]) -> String {
    rows.iter()
        .map(|k| {
            format!(
                "e_n = {}, omega_i = {} (thesis {}), d_w = {}: thesis {} | Enskog (local) {} | measured {} | lab {} | dilute {} | Enskog (uniform) {} | torque inner {}{}",
                k.e_n,
                k.omega,
                k.thesis_omega,
                k.d_w,
                fmt_sig(k.thesis, 3),
                fmt_sig(k.enskog_local, 3),
                fmt_sig(k.measured, 3),
                fmt_sig(k.lab, 3),
                fmt_sig(k.dilute, 3),
                fmt_sig(k.enskog, 3),
                k.torque.map_or("not recorded".to_string(), |t| format!(
                    "{}, outer {}",
                    t.inner, t.outer
                )),
                if k.steady { "" } else { " (not steady)" }
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

impl Couette for Table {
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn ident(&self) -> &Ident {
        &self.ident
    }

    fn runs(&self, c: &TcCommon) -> Result<RunSet> {
        let mut set = c.grid(self.nu);
        if self.ident.owns {
            for nu in 0..self.nu {
                set.extend(c.grid(nu));
            }
        }
        Ok(set)
    }

    fn analyse(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let rows = self.rows(c, r, self.nu)?;
        let mut out = StageOutput::new(&rows)?
            .assume(format!("{}: {}", self.ident.title, text(&rows)))
            .assume(
                "Kn definitions (the thesis does not define lambda): Enskog (local) = the one estimator of chapters 2 and 4, <1/(2 sqrt2 n(r) d chi(nu(r)))>_r / d_w, chi = (1 - 7 nu/16)/(1 - nu)^2 (Henderson), n(r) = 4 nu(r)/(pi d^2), nu(r) on each ring's own area, the mean over the equal-width radial bins unweighted (a line average across the gap, as (2.7) averages over y; not area-weighted); measured = sqrt(pi T/2) x mean free time N t / (2 N_col) over the sampling window, T the particle-weighted mean of the local T(r); lab = sqrt(2E) x the same free time (mean flow included); dilute = pi d / (4 sqrt 2 nu_av); Enskog (uniform) = dilute / g(nu_av) (Henderson). Table 4.2's e_n = 0.99 and 1 rows at omega_i = 0.01 are compared with our lowest omega_i.",
            );
        if self.ident.owns {
            let mut pts = Vec::new();
            for nu in 0..=self.nu {
                let all = if nu == self.nu {
                    rows.clone()
                } else {
                    self.rows(c, r, nu)?
                };
                for k in all
                    .iter()
                    .filter(|k| k.e_n == c.e_n[MILD] || k.e_n == c.e_n[ELASTIC])
                {
                    let ratio = Estimate::new(k.enskog_local / k.thesis, 0.0);
                    let mut t = Test::new(Outcome::Inconclusive, "reported, not judged")
                        .deciding("our Enskog (local) Kn / the thesis's", ratio)
                        .threshold("none: the thesis does not define lambda")
                        .needs(Needs::Other(NO_LAMBDA.to_string()))
                        .not_judged();
                    if !k.steady {
                        t.criterion.push_str(" (run not steady)");
                    }
                    pts.push((
                        format!(
                            "nu_av = {}, e_n = {}, omega_i = {}, d_w = {}",
                            c.nu_av(nu),
                            k.e_n,
                            k.thesis_omega,
                            k.d_w
                        ),
                        Some(format!(
                            "{} (our Kn / thesis: measured {}, lab {}, dilute {}, Enskog uniform {})",
                            fmt_sig(k.thesis, 3),
                            fmt_sig(k.measured / k.thesis, 3),
                            fmt_sig(k.lab / k.thesis, 3),
                            fmt_sig(k.dilute / k.thesis, 3),
                            fmt_sig(k.enskog / k.thesis, 3)
                        )),
                        t,
                    ));
                }
            }
            let claim = Claim::new(&CLAIMS[0]).part(
                "e_n = 0.99 and 1 rows of Tables 4.1-4.3: our Kn beside the thesis's",
                Test::every(
                    format!("revised 2026-12-23 after review; from thesis line 165 (Kn = lambda_av/d_w, lambda_av not defined): at every e_n >= 0.99 row, our Enskog (local) Kn over the thesis's is reported beside the other definitions' ratios and not judged: inconclusive, {NO_LAMBDA}. Before, the measured Kn (sqrt(pi T/2) x free time) was matched within 25 %; the e_n = 0.6 rows are reported, not judged"),
                    pts,
                ),
            );
            let dissipative: Vec<f64> = (0..=self.nu)
                .map(|nu| self.rows(c, r, nu))
                .collect::<Result<Vec<_>>>()?
                .into_iter()
                .flatten()
                .filter(|k| k.e_n < c.e_n[MILD])
                .map(|k| k.measured / k.thesis)
                .collect();
            let lo = dissipative.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = dissipative
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            out = out.verdict(claim.verdict()).assume(format!(
                "The thesis's e_n = 0.6 values at d_w = 75 (1e-6 to 1e-2) lie orders below the dilute and Enskog estimates, which ignore clustering; our measured Kn of the e_n = 0.6 runs over the thesis's ranges from {} to {} over the three tables (reported, not judged). Table 4.2's 0.53 (e_n = 0.6, omega_i = 1, d_w = 10) is ten times its neighbours, likely a misprint for 0.053.",
                fmt_sig(lo, 2),
                fmt_sig(hi, 2)
            ));
        }
        Ok(out)
    }
}
