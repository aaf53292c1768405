//! Tables 4.1-4.3: the mean Knudsen number Kn = lambda_av / d_w of every run of the grid, at
//! nu_av = 0.05, 0.1 and 0.4, beside the thesis's values (copied here). The thesis does not
//! define lambda, so four definitions stand side by side (as Table 2.1's stage does):
//!
//! * `measured`: sqrt(pi T / 2) x the mean free time, T the particle-weighted mean of the local
//!   T(r) and the free time N t / (2 N_col) over the sampling window;
//! * `lab`: the lab-frame rms speed sqrt(2 E) x the same free time (the mean flow included);
//! * `dilute`: the Boltzmann value 1 / (sqrt 2 n d) = pi d / (4 sqrt 2 nu_av);
//! * `Enskog`: the dilute value over the contact value g(nu_av) (Henderson).
//!
//! Claim C4.1 (owned by `tab4_3`, judged on all three tables): our `measured` Kn within
//! [`TOLERANCE`] of the thesis's for the e_n = 0.99 and 1 rows. The e_n = 0.6 rows (Table 4.1:
//! 1.5e-5 to 1.2e-4 at d_w = 75) lie orders below the dilute estimate and are reported beside
//! ours, not judged; Table 4.2's 0.53 (e_n = 0.6, omega_i = 1, d_w = 10) is ten times its neighbours,
//! likely a misprint.

use std::f64::consts::PI;

use anyhow::{Context, Result};
use serde::Serialize;

use super::runs::{Case, TcCommon, ELASTIC, MILD, NARROW, WIDE};
use super::{Couette, Ident, K_SIGMA};
use crate::analysis::curve::matches;
use crate::analysis::radial;
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Estimate, Keyed, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::theory::eos::contact_g;

/// Our Kn over the thesis's within this of 1 (the thesis prints two or three figures and does
/// not define lambda; as Table 2.1's stage).
const TOLERANCE: f64 = 0.25;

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
/// Table 4.3; owns C4.1 over all three tables.
pub const TAB4_3: Table = Table {
    ident: Ident {
        id: "tab4_3",
        title: "Table 4.3: Kn = lambda_av / d_w at nu_av = 0.4",
        owns: true,
    },
    nu: 2,
};

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.1",
    statement: "our Kn = lambda_av / d_w beside the thesis's (Tables 4.1-4.3), several lambda definitions side by side",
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
    steady: bool,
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
        steady: res.transient.plateau_reached,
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
                "e_n = {}, omega_i = {} (thesis {}), d_w = {}: thesis {} | measured {} | lab {} | dilute {} | Enskog {}{}",
                k.e_n,
                k.omega,
                k.thesis_omega,
                k.d_w,
                fmt_sig(k.thesis, 3),
                fmt_sig(k.measured, 3),
                fmt_sig(k.lab, 3),
                fmt_sig(k.dilute, 3),
                fmt_sig(k.enskog, 3),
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
                "Kn definitions (the thesis does not define lambda): measured = sqrt(pi T/2) x mean free time N t / (2 N_col) over the sampling window, T the particle-weighted mean of the local T(r); lab = sqrt(2E) x the same free time (mean flow included); dilute = pi d / (4 sqrt 2 nu_av); Enskog = dilute / g(nu_av) (Henderson). Table 4.2's e_n = 0.99 and 1 rows at omega_i = 0.01 are compared with our lowest omega_i.",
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
                    let ratio = Estimate::new(k.measured / k.thesis, 0.0);
                    let mut t = matches(
                        "our measured Kn / the thesis's",
                        ratio,
                        1.0,
                        TOLERANCE,
                        K_SIGMA,
                    );
                    if !k.steady {
                        t = t.gated(&[format!(
                            "nu_av = {}, e_n = {}, omega_i = {}, d_w = {}",
                            c.nu_av(nu),
                            k.e_n,
                            k.omega,
                            k.d_w
                        )]);
                    }
                    pts.push((
                        format!(
                            "nu_av = {}, e_n = {}, omega_i = {}, d_w = {}",
                            c.nu_av(nu),
                            k.e_n,
                            k.thesis_omega,
                            k.d_w
                        ),
                        Some(fmt_sig(k.thesis, 3)),
                        t,
                    ));
                }
            }
            let claim = Claim::new(&CLAIMS[0]).part(
                "e_n = 0.99 and 1 rows of Tables 4.1-4.3: our measured Kn as the thesis's",
                Test::every(
                    format!("at every e_n >= 0.99 row, our measured Kn over the thesis's within {TOLERANCE} of 1 (a ratio of two exact numbers: decided without error); the e_n = 0.6 rows are reported, not judged"),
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
