//! The radial-profile figures of chapter 4: density nu(r) (Figs. 4.2, 4.9, 4.16), azimuthal
//! velocity V_theta(r) (Figs. 4.6, 4.12, 4.25), angular momentum l(r) and angular velocity
//! omega(r) (4.1)-(4.2) (Figs. 4.7, 4.13, 4.26) and temperature T(r) (Figs. 4.8, 4.14, 4.27),
//! each in six panels (rows e_n = 0.6, 0.99, 1; columns d_w = 75, 10), one curve per omega_i;
//! and the density-temperature pairs at e_n = 0.99 (Figs. 4.15, 4.28). Axes are the thesis's
//! (3.23)-(3.26): r~ = (r - R_i)/d_w, velocities over d_w omega_i, T over (d_w omega_i)^2.
//!
//! Claims: C4.3 (density; owned by `fig4_16`), C4.5 (V_theta; `fig4_06`), C4.6 (l and omega;
//! `fig4_07`), C4.7 (T; `fig4_27`), C4.8 (T minimum at the density maximum; `fig4_28`).

use anyhow::Result;

use super::runs::{add_new, unsteady, Case, TcCommon, DISSIPATIVE, ELASTIC, MILD, NARROW, WIDE};
use super::shape::{same_maximum, same_slopes};
use super::wall_temperature::{high_omegas, judged_at_both, low, sweep_runs, Sweep, HIGH_OMEGA};
use super::{at_fraction, curve, r_tilde, Couette, Ident, K_SIGMA};
use crate::analysis::curve::{matches, out_of_range, sign};
use crate::analysis::radial::{self, Field as Profile, RadialStats};
use crate::analysis::trend::Dir;
use crate::analysis::{Claim, ClaimSpec, Curve, CurvePt, Estimate, Keyed, Outcome, RunSet, Test};
use crate::observe::stats::{batch_means, MeanErr};
use crate::pipeline::{Run, StageOutput};
use crate::plot::curves::profile_series;
use crate::plot::{Figure, Panel};

/// The profile a figure shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Field {
    /// nu(r).
    Density,
    /// V_theta(r).
    Velocity,
    /// l(r) (4.2) and omega(r) (4.1).
    Momentum,
    /// T(r).
    Temperature,
}

/// The claim an instance owns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Owns {
    /// Only shows its figure.
    Nothing,
    /// C4.3, density peaks.
    Density,
    /// C4.5, V_theta shape and slip.
    Velocity,
    /// C4.6, omega(r) and l(r).
    Momentum,
    /// C4.7, temperature.
    Temperature,
    /// C4.8, temperature minimum at the density maximum (a [`Kind::Pair`] figure).
    Minimum,
}

/// Six panels of one field, or the e_n = 0.99 density-temperature pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// Rows e_n, columns d_w, one curve per omega_i.
    Grid(Field),
    /// nu(r) and T(r) at e_n = 0.99, d_w = 75, lowest and highest omega_i.
    Pair,
}

/// One profile figure.
pub struct Profiles {
    ident: Ident,
    nu: usize,
    kind: Kind,
    owns: Owns,
}

const fn grid(id: &'static str, title: &'static str, nu: usize, f: Field, owns: Owns) -> Profiles {
    Profiles {
        ident: Ident {
            id,
            title,
            owns: !matches!(owns, Owns::Nothing),
        },
        nu,
        kind: Kind::Grid(f),
        owns,
    }
}

pub const FIG4_02: Profiles = grid(
    "fig4_02",
    "Fig. 4.2: radial density, nu_av = 0.05",
    0,
    Field::Density,
    Owns::Nothing,
);
pub const FIG4_06: Profiles = grid(
    "fig4_06",
    "Fig. 4.6: azimuthal velocity, nu_av = 0.05",
    0,
    Field::Velocity,
    Owns::Velocity,
);
pub const FIG4_07: Profiles = grid(
    "fig4_07",
    "Fig. 4.7: angular momentum and angular velocity, nu_av = 0.05",
    0,
    Field::Momentum,
    Owns::Momentum,
);
pub const FIG4_08: Profiles = grid(
    "fig4_08",
    "Fig. 4.8: granular temperature, nu_av = 0.05",
    0,
    Field::Temperature,
    Owns::Nothing,
);
pub const FIG4_09: Profiles = grid(
    "fig4_09",
    "Fig. 4.9: radial density, nu_av = 0.1",
    1,
    Field::Density,
    Owns::Nothing,
);
pub const FIG4_12: Profiles = grid(
    "fig4_12",
    "Fig. 4.12: azimuthal velocity, nu_av = 0.1",
    1,
    Field::Velocity,
    Owns::Nothing,
);
pub const FIG4_13: Profiles = grid(
    "fig4_13",
    "Fig. 4.13: angular momentum and angular velocity, nu_av = 0.1",
    1,
    Field::Momentum,
    Owns::Nothing,
);
pub const FIG4_14: Profiles = grid(
    "fig4_14",
    "Fig. 4.14: granular temperature, nu_av = 0.1",
    1,
    Field::Temperature,
    Owns::Nothing,
);
pub const FIG4_15: Profiles = Profiles {
    ident: Ident {
        id: "fig4_15",
        title: "Fig. 4.15: density and temperature at e_n = 0.99, nu_av = 0.1, lowest and highest omega_i",
        owns: false,
    },
    nu: 1,
    kind: Kind::Pair,
    owns: Owns::Nothing,
};
pub const FIG4_16: Profiles = grid(
    "fig4_16",
    "Fig. 4.16: radial density, nu_av = 0.4",
    2,
    Field::Density,
    Owns::Density,
);
pub const FIG4_25: Profiles = grid(
    "fig4_25",
    "Fig. 4.25: azimuthal velocity, nu_av = 0.4",
    2,
    Field::Velocity,
    Owns::Nothing,
);
pub const FIG4_26: Profiles = grid(
    "fig4_26",
    "Fig. 4.26: angular momentum and angular velocity, nu_av = 0.4",
    2,
    Field::Momentum,
    Owns::Nothing,
);
pub const FIG4_27: Profiles = grid(
    "fig4_27",
    "Fig. 4.27: granular temperature, nu_av = 0.4",
    2,
    Field::Temperature,
    Owns::Temperature,
);
pub const FIG4_28: Profiles = Profiles {
    ident: Ident {
        id: "fig4_28",
        title: "Fig. 4.28: density and temperature at e_n = 0.99, nu_av = 0.4, lowest and highest omega_i",
        owns: true,
    },
    nu: 2,
    kind: Kind::Pair,
    owns: Owns::Minimum,
};

static C4_3: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.3",
    statement: "for d_w = 75 a density peak inside the gap that moves outward as omega_i rises, maximal at the outer wall at omega_i = 1; for d_w = 10 at nu_av = 0.05 profiles independent of e_n; at nu_av = 0.4 the peak moves inward as dissipation grows",
}];
static C4_5: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.5",
    statement: "V_theta ~ 1/r decay in the wide gap, linear in the narrow gap; outer-wall slip near zero for e_n = 1, finite for e_n < 1",
}];
static C4_6: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.6",
    statement: "omega(r) falls with r; l(r) independent of e_n at d_w = 10, nu_av = 0.05",
}];
static C4_7: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.7",
    statement: "lower T for e_n = 0.6; e_n = 0.99 close to elastic at low density; bimodal T(r) at nu_av = 0.4, e_n = 0.99, low omega_i",
}];
static C4_8: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.8",
    statement: "the temperature minimum sits at the density maximum (e_n = 0.99, omega_i lowest and highest)",
}];

/// nu(e_n = 0.6) and nu(e_n = 1) in the narrow gap coincide within this fraction of nu_av.
const SAME_PROFILE: f64 = 0.1;
/// l(r) at two e_n coincide within this fraction of the elastic profile's largest |l|.
const SAME_L: f64 = 0.1;
/// V_theta linear: the second difference V(0.2) + V(0.8) - 2 V(0.5) within this fraction of
/// the inner wall's speed omega_i R_i.
const LINEAR: f64 = 0.02;
/// Outer-wall slip "near zero": V_theta in the outermost bin within this fraction of the
/// inner wall's speed; "finite": above it.
const SLIP: f64 = 0.05;
/// e_n = 0.99 "close to elastic": mean T over T(e_n = 1) within this of 1.
const CLOSE_T: f64 = 0.1;
/// The temperature minimum "sits at" the density maximum: within this fraction of the gap.
const AT_MAXIMUM: f64 = 0.15;
/// Fifths of the gap, inner wall's first.
const FIFTHS: [(f64, f64); 5] = [(0.0, 0.2), (0.2, 0.4), (0.4, 0.6), (0.6, 0.8), (0.8, 1.0)];

/// Profiles of one run with its steadiness gate.
struct Got {
    s: RadialStats,
    gate: Vec<String>,
    label: String,
}

fn got(c: &TcCommon, r: &Keyed<'_, Run>, case: &Case) -> Result<Got> {
    let run = c.get(r, case)?;
    let label = c.label(case);
    Ok(Got {
        s: radial::analyse(&run.config, &run.result)?,
        gate: unsteady(run, &label),
        label,
    })
}

/// Mean of a profile over its finite bins, errors of independent bins combined.
fn profile_mean(v: &[MeanErr]) -> Estimate {
    let f: Vec<&MeanErr> = v
        .iter()
        .filter(|m| m.mean.is_finite() && m.stderr.is_finite())
        .collect();
    let n = f.len() as f64;
    Estimate::new(
        f.iter().map(|m| m.mean).sum::<f64>() / n,
        f.iter().map(|m| m.stderr * m.stderr).sum::<f64>().sqrt() / n,
    )
}

fn every(criterion: &str, pts: Vec<(String, Test)>) -> Test {
    Test::every(
        criterion.to_string(),
        pts.into_iter().map(|(a, t)| (a, None, t)).collect(),
    )
}

impl Profiles {
    fn claim(&self) -> &'static [ClaimSpec] {
        match self.owns {
            Owns::Nothing => &[],
            Owns::Density => &C4_3,
            Owns::Velocity => &C4_5,
            Owns::Momentum => &C4_6,
            Owns::Temperature => &C4_7,
            Owns::Minimum => &C4_8,
        }
    }

    fn panels(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Vec<Panel>> {
        let letters = ["a", "b", "c", "d", "e", "f"];
        let mut panels = Vec::new();
        match self.kind {
            Kind::Grid(field) => {
                let sets: &[(&str, &str)] = match field {
                    Field::Density => &[("nu", "nu(r)")],
                    Field::Velocity => &[("v", "V_theta / (d_w omega_i)")],
                    Field::Momentum => &[
                        ("l", "l(r) / (d_w^2 omega_i)"),
                        ("omega", "omega(r) / omega_i"),
                    ],
                    Field::Temperature => &[("t", "T / (d_w omega_i)^2")],
                };
                for &(which, y) in sets {
                    let mut k = 0;
                    for &e in &c.e_n {
                        for gap in [WIDE, NARROW] {
                            let mut p = Panel::new(
                                format!("({}) d_w = {}, e_n = {e}", letters[k], c.gaps[gap]),
                                "r~ = (r - R_i)/d_w",
                                y,
                            );
                            for &w in &c.omega {
                                let g = got(c, r, &c.case(self.nu, gap, e, w))?;
                                let p_ = &g.s.profiles;
                                let v = match which {
                                    "nu" => &p_.nu,
                                    "v" => &p_.v_theta,
                                    "l" => &p_.l,
                                    "omega" => &p_.omega,
                                    _ => &p_.t,
                                };
                                p = p.with(profile_series(
                                    format!("omega_i = {w}"),
                                    &r_tilde(&g.s),
                                    v,
                                ));
                            }
                            panels.push(p);
                            k += 1;
                        }
                    }
                }
            }
            Kind::Pair => {
                let (lo, hi) = (c.omega[0], c.omega[c.omega.len() - 1]);
                for (i, w) in [lo, hi].into_iter().enumerate() {
                    let g = got(c, r, &c.case(self.nu, WIDE, c.e_n[MILD], w))?;
                    let x = r_tilde(&g.s);
                    panels.push(
                        Panel::new(
                            format!("({}) density, {}", letters[2 * i], g.label),
                            "r~",
                            "nu(r)",
                        )
                        .with(profile_series(
                            "simulation",
                            &x,
                            &g.s.profiles.nu,
                        )),
                    );
                    panels.push(
                        Panel::new(
                            format!("({}) temperature, {}", letters[2 * i + 1], g.label),
                            "r~",
                            "T / (d_w omega_i)^2",
                        )
                        .with(profile_series(
                            "simulation",
                            &x,
                            &g.s.profiles.t,
                        )),
                    );
                }
            }
        }
        Ok(panels)
    }

    /// C4.3 on nu_av = 0.05 (index 0) and 0.4 (index 2). The T_w-dependent parts (omega_i >=
    /// 0.5) are judged at T_w and at [`TcCommon::t_wall_low`] ([`judged_at_both`]).
    fn density(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Claim> {
        let sweep = Sweep::measure(c, r)?;
        let main = self.density_parts(c, r, c.t_wall, &c.omega)?;
        let high = high_omegas(c);
        let lo = self.density_parts(c, r, c.t_wall_low, &high)?;
        let low = got(c, r, &c.case(0, WIDE, c.e_n[DISSIPATIVE], c.omega[0]))?;
        let band = |g: &Got, b: (f64, f64)| Estimate::from(g.s.band_nu(b.0, b.1));
        let peak = FIFTHS[1..4]
            .iter()
            .copied()
            .max_by(|a, b| band(&low, *a).value.total_cmp(&band(&low, *b).value))
            .unwrap_or(FIFTHS[2]);
        let cut = low.s.bin_fraction();
        let inside = every(
            "the densest interior fifth of the gap is denser than both wall fifths without their cut wall bins (batch means of the per-batch difference), each beyond K sigma; wall bins left out revised 2026-12-23 after review (issue 28: the contact layer lowers their own-volume nu)",
            [(FIFTHS[0].0 + cut, FIFTHS[0].1), (FIFTHS[4].0, FIFTHS[4].1 - cut)]
                .iter()
                .map(|&w| {
                    let d = Estimate::from(low.s.band_contrast(peak, w));
                    (
                        format!("{}-{} against {}-{}", peak.0, peak.1, w.0, w.1),
                        sign("nu(peak fifth) - nu(wall fifth)", d, true, K_SIGMA).gated(&low.gate),
                    )
                })
                .collect(),
        );
        let top = *c.omega.last().unwrap_or(&1.0);
        let [o_m, out_m, n_m, i_m] = main;
        let [o_l, out_l, n_l, i_l] = lo;
        Ok(Claim::new(&C4_3[0])
            .part(
                format!("d_w = {}, nu_av = {}: the density peak moves outward as omega_i rises (every e_n)", c.gaps[WIDE], c.nu_av(0)),
                judged_at_both(c, &sweep, o_m, o_l),
            )
            .part(
                format!("d_w = {}, nu_av = {}, e_n = {}, omega_i = {}: a peak inside the gap", c.gaps[WIDE], c.nu_av(0), c.e_n[DISSIPATIVE], c.omega[0]),
                inside,
            )
            .part(
                format!("d_w = {}, nu_av = {}, omega_i = {top}: densest at the outer wall (e_n = 0.99, 1)", c.gaps[WIDE], c.nu_av(0)),
                judged_at_both(c, &sweep, out_m, out_l),
            )
            .part(
                format!("d_w = {}, nu_av = {}: nu(r) independent of e_n", c.gaps[NARROW], c.nu_av(0)),
                judged_at_both(c, &sweep, n_m, n_l),
            )
            .part(
                format!("d_w = {}, nu_av = {}: the density peak sits further in at e_n = 0.6 than at 0.99", c.gaps[WIDE], c.nu_av(2)),
                judged_at_both(c, &sweep, i_m, i_l),
            ))
    }

    /// C4.3's T_w-dependent parts at wall temperature `t_wall` over the omega_i `ws`: the peak
    /// moving outward, densest at the outer wall (at the highest omega_i, if in `ws`), the
    /// narrow gap's e_n independence, the peak further in at e_n = 0.6 (nu_av = 0.4).
    fn density_parts(
        &self,
        c: &TcCommon,
        r: &Keyed<'_, Run>,
        t_wall: f64,
        ws: &[f64],
    ) -> Result<[Test; 4]> {
        let at = |nu, gap, e, w| c.at_t_wall(&c.case(nu, gap, e, w), t_wall);
        let peak = |g: &Got| {
            g.s.extremum(Profile::Nu, true)
                .map_or(Estimate::new(f64::NAN, f64::NAN), |l| Estimate::from(l.at))
        };
        let mut outward = Vec::new();
        for &e in &c.e_n {
            let mut cur = Curve::new("location of the density maximum (gap fraction)", "omega_i");
            for &w in ws {
                let g = got(c, r, &at(0, WIDE, e, w))?;
                cur.push(CurvePt {
                    x: w,
                    ours: None,
                    y: peak(&g),
                    unsteady: g.gate.first().cloned(),
                    at: g.label,
                });
            }
            outward.push((
                format!("e_n = {e}, T_w = {t_wall}"),
                cur.monotonic(Dir::Increasing, K_SIGMA),
            ));
        }
        let top = *c.omega.last().unwrap_or(&1.0);
        let mut outer = Vec::new();
        for e in [c.e_n[MILD], c.e_n[ELASTIC]] {
            let g = got(c, r, &at(0, WIDE, e, top))?;
            for &b in &FIFTHS[..4] {
                let d = Estimate::from(g.s.band_contrast(FIFTHS[4], b));
                outer.push((
                    format!(
                        "e_n = {e}, T_w = {t_wall}, outer fifth against {}-{}",
                        b.0, b.1
                    ),
                    sign("nu(outer fifth) - nu(other fifth)", d, true, K_SIGMA).gated(&g.gate),
                ));
            }
        }
        let mut narrow = Vec::new();
        let mut inward = Vec::new();
        for &w in ws {
            let a = got(c, r, &at(0, NARROW, c.e_n[DISSIPATIVE], w))?;
            let b = got(c, r, &at(0, NARROW, c.e_n[ELASTIC], w))?;
            let gate = [a.gate.clone(), b.gate.clone()].concat();
            let (na, nb) = (&a.s.profiles.nu, &b.s.profiles.nu);
            narrow.push((
                format!("omega_i = {w}, T_w = {t_wall}: slopes"),
                same_slopes("nu(r), e_n = 0.6 against 1", na, nb, a.s.uncut(), K_SIGMA)
                    .gated(&gate),
            ));
            narrow.push((
                format!("omega_i = {w}, T_w = {t_wall}: maximum"),
                same_maximum(
                    "nu(r), e_n = 0.6 against 1",
                    &a.s,
                    &b.s,
                    Profile::Nu,
                    K_SIGMA,
                )
                .gated(&gate),
            ));
            let d = got(c, r, &at(2, WIDE, c.e_n[DISSIPATIVE], w))?;
            let m = got(c, r, &at(2, WIDE, c.e_n[MILD], w))?;
            inward.push((
                format!("omega_i = {w}, T_w = {t_wall}"),
                sign(
                    "location of the density maximum, e_n = 0.99 minus e_n = 0.6 (gap fraction)",
                    peak(&m).minus(peak(&d)),
                    true,
                    K_SIGMA,
                )
                .gated(&[d.gate, m.gate].concat()),
            ));
        }
        Ok([
            every("the location of the density maximum (top of the parabola through the three densest uncut bins of the own-volume nu, per batch; batch-means error) rises with omega_i at every e_n; revised 2026-12-23 after review; from thesis lines 976 and 1122 (a peak, not a mean radius)", outward),
            every("the outer fifth (wall bin kept: a claim about the wall value) denser than each other fifth, each beyond K sigma", outer),
            every("same shape, not a 10 % band: the same sign of slope at every resolved step and the maximum within a bin, at every omega_i; revised 2026-12-23 after review; from thesis line 981 (\"similar behaviour, independent of dissipation\": no number)", narrow),
            every("the located density maximum further out at e_n = 0.99 than at e_n = 0.6 beyond K sigma at every omega_i; revised 2026-12-23 after review; from thesis lines 976 and 1122 (a peak, not a mean radius)", inward),
        ])
    }

    /// The equally spaced stencil of three uncut bins spanning the uncut range (first, middle,
    /// last), so that the steep inner region is inside it.
    fn stencil(s: &RadialStats) -> [usize; 3] {
        let (lo, hi) = s.uncut();
        let step = (hi.saturating_sub(lo)) / 2;
        [lo, lo + step, lo + 2 * step]
    }

    /// C4.5 on nu_av = 0.05.
    fn velocity(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Claim> {
        let sweep = Sweep::measure(c, r)?;
        let (mut convex, mut still, mut slips) = (vec![], vec![], vec![]);
        let second = |g: &Got, gap: usize| {
            let v = &g.s.profiles.v_theta;
            // V_theta / (d_w omega_i) over the wall speed omega_i R_i.
            let per_wall = c.gaps[gap] / g.s.r_in;
            let [a, m, b] = Self::stencil(&g.s);
            if a > b || b >= v.len() {
                // No uncut bins to span (a run whose profile does not fit its gap): undefined.
                return Estimate::new(f64::NAN, f64::NAN);
            }
            Estimate::from(v[a])
                .minus(Estimate::from(v[m]).scale(2.0))
                .minus(Estimate::from(v[b]).scale(-1.0))
                .scale(per_wall)
        };
        let linear = |t_wall: f64| -> Result<Vec<(String, Test)>> {
            let mut out = Vec::new();
            for &e in &c.e_n {
                for &w in &c.omega {
                    let g = got(c, r, &c.at_t_wall(&c.case(0, NARROW, e, w), t_wall))?;
                    out.push((
                        format!("e_n = {e}, omega_i = {w}, T_w = {t_wall}"),
                        matches(
                            "V(first) + V(last) - 2 V(middle uncut bin) over omega_i R_i",
                            second(&g, NARROW),
                            0.0,
                            LINEAR,
                            K_SIGMA,
                        )
                        .gated(&g.gate),
                    ));
                }
            }
            Ok(out)
        };
        for &w in &c.omega {
            for &e in &c.e_n {
                let g = got(c, r, &c.case(0, WIDE, e, w))?;
                let at = format!("e_n = {e}, omega_i = {w}");
                convex.push((
                    at.clone(),
                    sign(
                        "V(first) + V(last) - 2 V(middle uncut bin) over omega_i R_i",
                        second(&g, WIDE),
                        true,
                        K_SIGMA,
                    )
                    .gated(&g.gate),
                ));
            }
            let el = got(c, r, &c.case(0, WIDE, c.e_n[ELASTIC], w))?;
            let per_wall = c.gaps[WIDE] / el.s.r_in;
            let slip_el = at_fraction(&el.s.profiles.v_theta, 1.0).scale(per_wall);
            still.push((
                format!("omega_i = {w}"),
                matches(
                    "outer-bin V_theta / (omega_i R_i)",
                    slip_el,
                    0.0,
                    SLIP,
                    K_SIGMA,
                )
                .gated(&el.gate),
            ));
            let d = got(c, r, &c.case(0, WIDE, c.e_n[DISSIPATIVE], w))?;
            let slip_d = at_fraction(&d.s.profiles.v_theta, 1.0).scale(per_wall);
            slips.push((
                format!("omega_i = {w}"),
                sign(
                    "outer-bin V_theta / (omega_i R_i), e_n = 0.6 minus e_n = 1",
                    slip_d.minus(slip_el),
                    true,
                    K_SIGMA,
                )
                .gated(&[d.gate, el.gate].concat()),
            ));
        }
        let linear_test = |pts| {
            every(&format!("second difference over the stencil of the first, middle and last uncut bins within {LINEAR} omega_i R_i of zero, every e_n and omega_i; stencil revised 2026-12-23 after review; from thesis line 1077 (the linear fall across the narrow gap)"), pts)
        };
        Ok(Claim::new(&C4_5[0])
            .part(
                format!("d_w = {}: V_theta(r) convex, as ~1/r", c.gaps[WIDE]),
                every("second difference V(first) + V(last) - 2 V(middle) over the first, middle and last uncut bins (the steep inner region inside the stencil) above zero beyond K sigma, every e_n and omega_i; stencil revised 2026-12-23 after review; from thesis line 1003 (V_theta ~ 1/r)", convex),
            )
            .part(
                format!("d_w = {}: V_theta(r) linear", c.gaps[NARROW]),
                judged_at_both(c, &sweep, linear_test(linear(c.t_wall)?), linear_test(linear(c.t_wall_low)?)),
            )
            .part(
                format!("d_w = {}, e_n = 1: outer-wall slip near zero", c.gaps[WIDE]),
                every(&format!("outer-bin V_theta (wall bin kept: a wall value) within {SLIP} omega_i R_i of zero at every omega_i"), still),
            )
            .part(
                format!("d_w = {}, e_n = {}: outer-wall slip finite", c.gaps[WIDE], c.e_n[DISSIPATIVE]),
                every("outer-bin V_theta (wall bin kept) at e_n = 0.6 above that at e_n = 1, beyond K sigma, at every omega_i; revised 2026-12-23 after review; from thesis line 1005 (slip compared with the elastic case, not an absolute cut)", slips),
            ))
    }

    /// C4.6 on nu_av = 0.05.
    fn momentum(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Claim> {
        let (mut falls, mut same) = (vec![], vec![]);
        for &w in &c.omega {
            for gap in [WIDE, NARROW] {
                for &e in &c.e_n {
                    let g = got(c, r, &c.case(0, gap, e, w))?;
                    falls.push((
                        format!("d_w = {}, e_n = {e}, omega_i = {w}", c.gaps[gap]),
                        curve(&g.s, "omega(r)", &g.s.profiles.omega)
                            .monotonic(Dir::Decreasing, K_SIGMA)
                            .gated(&g.gate),
                    ));
                }
            }
            let a = got(c, r, &c.case(0, NARROW, c.e_n[DISSIPATIVE], w))?;
            let b = got(c, r, &c.case(0, NARROW, c.e_n[ELASTIC], w))?;
            let gate = [a.gate.clone(), b.gate.clone()].concat();
            same.push((
                format!("omega_i = {w}: slopes"),
                same_slopes(
                    "l(r), e_n = 0.6 against 1",
                    &a.s.profiles.l,
                    &b.s.profiles.l,
                    a.s.uncut(),
                    K_SIGMA,
                )
                .gated(&gate),
            ));
            same.push((
                format!("omega_i = {w}: maximum"),
                same_maximum("l(r), e_n = 0.6 against 1", &a.s, &b.s, Profile::L, K_SIGMA)
                    .gated(&gate),
            ));
        }
        Ok(Claim::new(&C4_6[0])
            .part(
                "omega(r) falls with r (every gap, e_n and omega_i)",
                every("omega(r) monotonically decreasing in every run", falls),
            )
            .part(
                format!("d_w = {}, nu_av = {}: l(r) independent of e_n", c.gaps[NARROW], c.nu_av(0)),
                every("same shape, not a 10 % band: the same sign of slope at every resolved step and the maximum within a bin, over the uncut bins, at every omega_i; revised 2026-12-23 after review; from thesis line 1013 (\"nearly independent of e_n\": no number)", same),
            ))
    }

    /// C4.7's parts on nu_av = 0.05 at wall temperature `t_wall` over the omega_i `ws`: T lower
    /// at e_n = 0.6, and e_n = 0.99 shaped as the elastic T(r).
    fn temperature_parts(
        &self,
        c: &TcCommon,
        r: &Keyed<'_, Run>,
        t_wall: f64,
        ws: &[f64],
    ) -> Result<[Test; 2]> {
        let at = |gap, e, w| c.at_t_wall(&c.case(0, gap, e, w), t_wall);
        let (mut lower, mut close) = (vec![], vec![]);
        for &w in ws {
            let d = got(c, r, &at(WIDE, c.e_n[DISSIPATIVE], w))?;
            let el = got(c, r, &at(WIDE, c.e_n[ELASTIC], w))?;
            let diff = profile_mean(&el.s.profiles.t).minus(profile_mean(&d.s.profiles.t));
            lower.push((
                format!("omega_i = {w}, T_w = {t_wall}"),
                sign("mean T(e_n = 1) - mean T(e_n = 0.6)", diff, true, K_SIGMA)
                    .gated(&[d.gate, el.gate].concat()),
            ));
            for gap in [WIDE, NARROW] {
                let m = got(c, r, &at(gap, c.e_n[MILD], w))?;
                let el = got(c, r, &at(gap, c.e_n[ELASTIC], w))?;
                let gate = [m.gate.clone(), el.gate.clone()].concat();
                let where_ = format!("d_w = {}, omega_i = {w}, T_w = {t_wall}", c.gaps[gap]);
                close.push((
                    format!("{where_}: slopes"),
                    same_slopes(
                        "T(r), e_n = 0.99 against 1",
                        &m.s.profiles.t,
                        &el.s.profiles.t,
                        m.s.uncut(),
                        K_SIGMA,
                    )
                    .gated(&gate),
                ));
                close.push((
                    format!("{where_}: maximum"),
                    same_maximum(
                        "T(r), e_n = 0.99 against 1",
                        &m.s,
                        &el.s,
                        Profile::T,
                        K_SIGMA,
                    )
                    .gated(&gate),
                ));
            }
        }
        Ok([
            every("mean T over the bins lower at e_n = 0.6, beyond K sigma, at every omega_i", lower),
            every("same shape, not a 10 % band on the ratio of means: the same sign of slope at every resolved step and the maximum within a bin, over the uncut bins, both gaps, every omega_i; revised 2026-12-23 after review; from thesis line 1022 (\"does not affect the temperature\": no number)", close),
        ])
    }

    /// C4.7 on nu_av = 0.05 and 0.4; its omega_i >= 0.5 parts judged at T_w and at
    /// [`TcCommon::t_wall_low`].
    fn temperature(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Claim> {
        let sweep = Sweep::measure(c, r)?;
        let low_ws: Vec<f64> = c
            .omega
            .iter()
            .copied()
            .filter(|w| *w < HIGH_OMEGA)
            .collect();
        let high = high_omegas(c);
        let [lower_lo, close_lo] = self.temperature_parts(c, r, c.t_wall, &low_ws)?;
        let [lower_hi, close_hi] = self.temperature_parts(c, r, c.t_wall, &high)?;
        let [lower_tw, close_tw] = self.temperature_parts(c, r, c.t_wall_low, &high)?;
        let b = got(c, r, &c.case(2, WIDE, c.e_n[MILD], c.omega[0]))?;
        let t = &b.s.profiles.t;
        let n = t.len();
        let min = (1..n.saturating_sub(1))
            .filter(|&i| t[i].mean.is_finite())
            .min_by(|&i, &j| t[i].mean.total_cmp(&t[j].mean))
            .unwrap_or(0);
        let bimodal = every(
            "T in the first and in the last bin (wall bins kept: wall values) above the interior minimum, each beyond K sigma",
            [0, n - 1]
                .iter()
                .map(|&i| {
                    let d = Estimate::from(t[i]).minus(Estimate::from(t[min]));
                    (
                        format!("bin {i} against bin {min}"),
                        sign("T(wall bin) - T(interior minimum)", d, true, K_SIGMA).gated(&b.gate),
                    )
                })
                .collect(),
        );
        let nu0 = c.nu_av(0);
        Ok(Claim::new(&C4_7[0])
            .part(format!("d_w = {}, nu_av = {nu0}, omega_i < {HIGH_OMEGA}: T lower at e_n = 0.6 than at e_n = 1", c.gaps[WIDE]), lower_lo)
            .part(format!("d_w = {}, nu_av = {nu0}, omega_i >= {HIGH_OMEGA}: T lower at e_n = 0.6 than at e_n = 1", c.gaps[WIDE]), judged_at_both(c, &sweep, lower_hi, lower_tw))
            .part(format!("nu_av = {nu0}, omega_i < {HIGH_OMEGA}: e_n = 0.99 close to elastic"), close_lo)
            .part(format!("nu_av = {nu0}, omega_i >= {HIGH_OMEGA}: e_n = 0.99 close to elastic"), judged_at_both(c, &sweep, close_hi, close_tw))
            .part(
                format!(
                    "nu_av = {}, d_w = {}, e_n = 0.99, omega_i = {}: bimodal T(r)",
                    c.nu_av(2),
                    c.gaps[WIDE],
                    c.omega[0]
                ),
                bimodal,
            ))
    }

    /// C4.8 on nu_av = 0.1 (Fig. 4.15) and 0.4 (Fig. 4.28).
    fn minimum(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Claim> {
        let mut pts = Vec::new();
        for nu in [1, 2] {
            for w in [c.omega[0], c.omega[c.omega.len() - 1]] {
                let g = got(c, r, &c.case(nu, WIDE, c.e_n[MILD], w))?;
                let at = format!("nu_av = {}, omega_i = {w}", c.nu_av(nu));
                let what = "location of the T minimum minus that of the nu maximum (gap fraction)";
                let test = match (
                    g.s.extremum(Profile::T, false),
                    g.s.extremum(Profile::Nu, true),
                ) {
                    (Some(t), Some(n)) => {
                        // Both located in the same batches of one run: the per-batch difference.
                        let d: Vec<f64> = t
                            .batches
                            .iter()
                            .zip(&n.batches)
                            .map(|(a, b)| a - b)
                            .collect();
                        let d = Estimate::from(batch_means(&d));
                        matches(what, d, 0.0, g.s.bin_fraction(), K_SIGMA)
                    }
                    _ => out_of_range(
                        what,
                        Estimate::new(f64::NAN, f64::NAN),
                        "fewer than three uncut bins",
                    ),
                };
                pts.push((at, test.gated(&g.gate)));
            }
        }
        Ok(Claim::new(&C4_8[0]).part(
            format!(
                "d_w = {}, e_n = 0.99: T minimum at the density maximum",
                c.gaps[WIDE]
            ),
            every("at nu_av = 0.1 and 0.4, lowest and highest omega_i: the T minimum and the nu maximum, each the top of the parabola through the three extreme uncut bins of its own-volume profile per batch, at the same place within one bin (batch means of the per-batch difference); revised 2026-12-23 after review; from thesis line 1208 (\"sits at\": no number; was the arg-max bins within 0.15 of the gap, no error)", pts),
        ))
    }

    /// The runs of the T_w-dependent parts this figure judges, at [`TcCommon::t_wall_low`]:
    /// C4.3 and C4.7 at omega_i >= 0.5, C4.5's narrow-gap part at every omega_i.
    fn low_cases(&self, c: &TcCommon) -> Vec<Case> {
        let high = high_omegas(c);
        let mut cases = Vec::new();
        let mut add = |nu: usize, gap: usize, es: &[f64], ws: &[f64]| {
            for &e in es {
                for &w in ws {
                    cases.push(low(c, &c.case(nu, gap, e, w)));
                }
            }
        };
        let (d, m, el) = (c.e_n[DISSIPATIVE], c.e_n[MILD], c.e_n[ELASTIC]);
        match self.owns {
            Owns::Density => {
                add(0, WIDE, &c.e_n, &high);
                add(0, NARROW, &[d, el], &high);
                add(2, WIDE, &[d, m], &high);
            }
            Owns::Velocity => add(0, NARROW, &c.e_n, &c.omega),
            Owns::Temperature => {
                add(0, WIDE, &c.e_n, &high);
                add(0, NARROW, &[m, el], &high);
            }
            Owns::Nothing | Owns::Momentum | Owns::Minimum => {}
        }
        cases
    }

    /// The T_w check on Fig. 4.2: nu(r) at (T_w', omega_i) against (T_w, omega_i sqrt(T_w/T_w')),
    /// the same drive omega_i R_i / sqrt(T_w).
    fn t_wall_check(&self, c: &TcCommon) -> Option<(Case, Case)> {
        if self.ident.id != "fig4_02" {
            return None;
        }
        let w = c.snapshot_omega * (c.t_wall / c.t_wall_check).sqrt();
        let same = c.omega.iter().any(|&x| (x - w).abs() < 1e-12);
        same.then(|| {
            let mut hot = c.case(0, WIDE, c.e_n[MILD], c.snapshot_omega);
            hot.t_wall = c.t_wall_check;
            (hot, c.case(0, WIDE, c.e_n[MILD], w))
        })
    }
}

impl Couette for Profiles {
    /// Profile figures judge several kinds of claim, by [`Owns`], not one set.
    const CLAIMS: &'static [ClaimSpec] = &[];

    fn ident(&self) -> &Ident {
        &self.ident
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        self.claim()
    }

    fn runs(&self, c: &TcCommon) -> Result<RunSet> {
        let mut set = c.grid(self.nu);
        if matches!(self.owns, Owns::Density | Owns::Temperature) {
            set.extend(c.grid(0));
        }
        if self.owns == Owns::Minimum {
            set.extend(c.grid(1));
        }
        if let Some((hot, _)) = self.t_wall_check(c) {
            let (k, cfg) = c.run(&hot);
            set.push(k, cfg);
        }
        if matches!(
            self.owns,
            Owns::Density | Owns::Velocity | Owns::Temperature
        ) {
            add_new(&mut set, sweep_runs(c));
        }
        for case in self.low_cases(c) {
            let (k, cfg) = c.run(&case);
            add_new(&mut set, RunSet::new().with(k, cfg));
        }
        Ok(set)
    }

    fn analyse(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut panels = self.panels(c, r)?;
        let mut metrics = serde_json::Map::new();
        for gap in [WIDE, NARROW] {
            for &e in &c.e_n {
                for &w in &c.omega {
                    let g = got(c, r, &c.case(self.nu, gap, e, w))?;
                    let peak = g.s.extremum(Profile::Nu, true);
                    let mut m = serde_json::json!({
                        "mean_radius": Estimate::from(g.s.mean_radius()),
                        "density_maximum": peak.map(|l| serde_json::json!({"at": Estimate::from(l.at), "edge_of_uncut_bins": l.edge})),
                        "mean_T": profile_mean(&g.s.profiles.t),
                        "steady": g.gate.is_empty(),
                    });
                    if self.kind == Kind::Grid(Field::Density) {
                        let means = |v: &[MeanErr]| v.iter().map(|x| x.mean).collect::<Vec<_>>();
                        m["nu_3_27_mean_bin_area"] =
                            serde_json::json!(means(&g.s.nu_mean_bin_area()));
                        m["nu_own_volume"] = serde_json::json!(means(&g.s.profiles.nu));
                        m["nu_accessible_volume"] = serde_json::json!(means(&g.s.nu_accessible()));
                        m["uncut_bins"] = serde_json::json!(g.s.uncut());
                    }
                    metrics.insert(g.label.clone(), m);
                }
            }
        }
        let mut out_assume = Vec::new();
        if let Some((hot, same)) = self.t_wall_check(c) {
            let a = got(c, r, &hot)?;
            let b = got(c, r, &same)?;
            let test = curve(&a.s, "nu(r) at T_w'", &a.s.profiles.nu).coincides(
                &curve(&b.s, "nu(r)", &b.s.profiles.nu),
                SAME_PROFILE * c.nu_av(0),
                K_SIGMA,
            );
            let x = r_tilde(&a.s);
            panels.push(
                Panel::new(
                    format!(
                        "(g) T_w check, d_w = {}, e_n = {}",
                        c.gaps[WIDE], c.e_n[MILD]
                    ),
                    "r~",
                    "nu(r)",
                )
                .with(profile_series(
                    format!("T_w = {}, omega_i = {}", hot.t_wall, hot.omega),
                    &x,
                    &a.s.profiles.nu,
                ))
                .with(profile_series(
                    format!("T_w = {}, omega_i = {}", same.t_wall, same.omega),
                    &r_tilde(&b.s),
                    &b.s.profiles.nu,
                )),
            );
            metrics.insert(
                "t_wall_check".into(),
                serde_json::json!({"outcome": test.outcome.to_string(), "largest_difference": test.value}),
            );
            out_assume.push(format!(
                "What T_w changes: the drive is omega_i R_i / sqrt(T_w), so T_w = {} at omega_i = {} is the run T_w = {} at omega_i = {} rescaled (up to the absolute t_c). Their nu(r) {} within {} nu_av (panel g; {}).",
                hot.t_wall, hot.omega, same.t_wall, same.omega,
                match test.outcome { Outcome::Reproduced => "coincide", Outcome::NotReproduced => "differ", Outcome::Inconclusive => "are undecided" },
                SAME_PROFILE, test.criterion
            ));
        }
        let claim = match self.owns {
            Owns::Nothing => None,
            Owns::Density => Some(self.density(c, r)?),
            Owns::Velocity => Some(self.velocity(c, r)?),
            Owns::Momentum => Some(self.momentum(c, r)?),
            Owns::Temperature => Some(self.temperature(c, r)?),
            Owns::Minimum => Some(self.minimum(c, r)?),
        };
        let mut out = StageOutput::new(&metrics)?.figure(Figure::new(panels));
        if matches!(
            self.owns,
            Owns::Density | Owns::Velocity | Owns::Temperature
        ) {
            out = out.assume(Sweep::measure(c, r)?.statement(c));
        }
        if self.kind == Kind::Grid(Field::Density) {
            out = out.assume(format!(
                "nu(r) three ways (metrics, per run): (3.27) as printed, each bin's count over the mean bin area (thesis line 832: a uniform gas reads rising in r, by R_o/R_i-like factors across a wide gap); the bin's own-area nu (3.19), drawn here; and the nu over the part of each bin that centres can reach (r in [R_i + d/2, R_o - d/2]: the edge bins' own-area nu reads low by the contact layer alone). Shape claims (peaks, slopes, maxima) are judged on the own-area nu over the bins the contact layer does not cut (bins {}-{} across d_w = {}, {}-{} across d_w = {}); claims about the wall value keep the wall bin; revised 2026-12-23 after review (issue 28).",
                1, c.bins[WIDE] - 2, c.gaps[WIDE], 1, c.bins[NARROW] - 2, c.gaps[NARROW]
            ));
        }
        if let Some(cl) = claim {
            out = out.verdict(cl.verdict());
        }
        for a in out_assume {
            out = out.assume(a);
        }
        if self.kind == Kind::Pair {
            out = out.assume(format!(
                "The caption's omega_i = 0.05 is run for the lowest rotation (Table 4.2 lists 0.01 for the e_n = 0.99 rows); lowest and highest omega_i run here: {} and {}.",
                c.omega[0],
                c.omega[c.omega.len() - 1]
            ));
        }
        Ok(out.assume(format!(
            "R_o = {}, both walls thermal at T_w = {} (the thesis gives no T_w; the drive is omega_i R_i / sqrt(T_w)), t_c = {:e}, {} radial bins across d_w = {} and {} across d_w = {} (wider than a particle, line 803); runs {} to {} collisions per particle of transient (until the E(t) plateau) and {} sampled in {} batches; errors are batch means. Thresholds fixed before the runs: {SAME_PROFILE} nu_av (same density profile), {SAME_L} of max |l| (same l), {LINEAR} omega_i R_i (linear V_theta), {SLIP} omega_i R_i (slip), {CLOSE_T} (close temperatures), {AT_MAXIMUM} of the gap (minimum at maximum).",
            c.r_out, c.t_wall, c.tc, c.bins[WIDE], c.gaps[WIDE], c.bins[NARROW], c.gaps[NARROW], c.transient_cpp, c.max_transient_cpp, c.sample_cpp, c.batches
        )))
    }
}
