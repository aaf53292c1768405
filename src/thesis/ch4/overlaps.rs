//! Sec. 4.2, particle overlap and tolerance, at nu_av = 0.4, e_n = 0.6, d_w = 75,
//! omega_i = 0.1 (the thesis's stiffest case): Fig. 4.29, the collision times (3.32)-(3.34)
//! (the shortest per block of N collisions against the collision number, and the distribution
//! of t_col / sigma_col on log-spaced bins), time scaled by 1/omega_i, with sigma_col beside
//! the thesis's 2.3e-3, and the stiffest runs' minimum collision interval, TC-rule activations
//! and overlaps; Fig. 4.30, nu(r) and snapshots with dr_tol = 0 and 1e-12.
//!
//! `fig4_30` owns claim C4.10: dr_tol = 1e-12 removes the overlaps seen at dr_tol = 0 (counted
//! as Table 3.1 counts them: distinct particles found overlapping at any check of the run),
//! the engine's default shows none, and the overlap changes nu(r).

use anyhow::{Context, Result};

use super::runs::{tol_name, Case, TcCommon, DISSIPATIVE, NARROW, WIDE};
use super::{curve, r_tilde, Couette, Ident, K_SIGMA};
use crate::analysis::collision_times::{normalised_distribution, sigma_tcol};
use crate::analysis::exact::{exact, ExactRule};
use crate::analysis::radial;
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Keyed, Needs, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::curves::{annulus_snapshot, profile_series};
use crate::plot::{Figure, Panel, Series, Style};
use crate::scenes::SceneConfig;

/// The thesis's sigma_col for Fig. 4.29 (time scaled by 1/omega_i).
const THESIS_SIGMA: f64 = 2.3e-3;
/// nu(r) with and without tolerance "coincide" within this area fraction; "changes" = not.
const SAME_NU: f64 = 0.02;

/// One figure of sec. 4.2.
pub struct Overlap {
    ident: Ident,
}

pub const FIG4_29: Overlap = Overlap {
    ident: Ident {
        id: "fig4_29",
        title: "Fig. 4.29: collision times, nu_av = 0.4, e_n = 0.6, d_w = 75, omega_i = 0.1",
        owns: false,
    },
};
pub const FIG4_30: Overlap = Overlap {
    ident: Ident {
        id: "fig4_30",
        title: "Fig. 4.30: density and snapshots with and without overlap tolerance, nu_av = 0.4, e_n = 0.6",
        owns: true,
    },
};

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.10",
    statement: "dr_tol = 1e-12 removes overlaps; overlap changes nu(r) (nu_av = 0.4, e_n = 0.6, d_w = 75, omega_i = 0.1)",
}];

fn tolerances(c: &TcCommon) -> [Option<f64>; 3] {
    [None, Some(0.0), Some(c.dr_tol)]
}

fn case(c: &TcCommon, dr_tol: Option<f64>) -> Case {
    let mut k = c.case(2, WIDE, c.e_n[DISSIPATIVE], c.snapshot_omega);
    k.dr_tol = dr_tol;
    k
}

/// The null reference of "overlap changes nu(r)": the dr_tol = 1e-12 run with another seed,
/// so that two runs at equal dr_tol show how far nu(r) differs by chance.
fn null_twin(c: &TcCommon) -> Case {
    Case {
        seed: 1,
        ..case(c, Some(c.dr_tol))
    }
}

/// The stiffest runs: nu_av = 0.4, e_n = 0.6, both gaps, every omega_i.
fn stiffest(c: &TcCommon) -> Vec<Case> {
    let mut v = Vec::new();
    for gap in [WIDE, NARROW] {
        for &w in &c.omega {
            v.push(c.case(2, gap, c.e_n[DISSIPATIVE], w));
        }
    }
    v
}

fn count(what: &str, n: u64, want_zero: bool) -> Test {
    exact(
        if want_zero {
            ExactRule::Zero
        } else {
            ExactRule::Positive
        },
        format!(
            "{what}: {} overlapped particles (an exact count).",
            if want_zero { "no" } else { "some" }
        ),
        "distinct particles found overlapping",
        n as f64,
    )
}

impl Overlap {
    fn times(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let k = case(c, None);
        let run = c.get(r, &k)?;
        let h = run
            .result
            .intervals
            .as_ref()
            .context("run has no collision intervals")?;
        let scale = k.omega;
        let sigma = sigma_tcol(h) * scale;
        let series: Vec<(f64, f64, Option<f64>)> = h
            .block_min
            .iter()
            .enumerate()
            .filter(|(_, &t)| t > 0.0 && t.is_finite())
            .map(|(i, &t)| (((i + 1) as u64 * h.block) as f64, t * scale, None))
            .collect();
        let dist = normalised_distribution(h);
        let panels = vec![
            Panel::new(
                "(a) collision time",
                "pair collisions in the sampling window",
                "shortest t_col omega_i per N collisions",
            )
            .log_y()
            .with(Series::new(
                "simulation (block minima)",
                Style::Points,
                series,
            )),
            Panel::new("(b) distribution", "t_col / sigma_col", "P")
                .log_x()
                .log_y()
                .with(Series::new(
                    "simulation",
                    Style::LinePoints,
                    dist.iter().map(|&(x, y)| (x, y, None)),
                )),
        ];
        let mut rows = Vec::new();
        for s in stiffest(c) {
            let run = c.get(r, &s)?;
            let ct = &run.result.counters;
            rows.push(serde_json::json!({
                "case": c.label(&s),
                "min_collision_interval": ct.min_collision_interval,
                "tc_activations": ct.tc_activations,
                "overlaps": ct.overlaps,
                "overlapped_particles": ct.overlapped_particles,
                "collisions": ct.collisions,
            }));
        }
        let stiff_text = stiffest(c)
            .iter()
            .map(|s| {
                let ct = &c.get(r, s).map(|x| x.result.counters.clone());
                match ct {
                    Ok(ct) => format!(
                        "{}: min interval {}, {} TC-rule activations, {} overlapped particles",
                        c.label(s),
                        fmt_sig(ct.min_collision_interval, 3),
                        ct.tc_activations,
                        ct.overlapped_particles
                    ),
                    Err(_) => String::new(),
                }
            })
            .collect::<Vec<_>>()
            .join("; ");
        let metrics = serde_json::json!({
            "sigma_col_scaled": sigma,
            "thesis_sigma_col": THESIS_SIGMA,
            "stiffest_runs": rows,
        });
        Ok(StageOutput::new(&metrics)?.figure(Figure::new(panels)).assume(format!(
            "{}, engine default (no tolerance), T_w = {}, t_c = {:e}. sigma_col (3.33) x omega_i = {} (the thesis: {THESIS_SIGMA}). The thesis plots every collision's time; the series keeps the shortest per block of N = {} collisions. The stiffest runs (nu_av = 0.4, e_n = 0.6): {stiff_text}.",
            c.label(&k), c.t_wall, c.tc, fmt_sig(sigma, 3), h.block
        )))
    }

    fn tolerance(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut density = Panel::new("(a) density", "r~ = (r - R_i)/d_w", "nu(r)");
        let mut snaps = Vec::new();
        let mut counts = Vec::new();
        let mut profiles = Vec::new();
        for tol in tolerances(c) {
            let k = case(c, tol);
            let run = c.get(r, &k)?;
            let s = radial::analyse(&run.config, &run.result)?;
            density = density.with(profile_series(
                format!("dr_tol = {}", tol_name(tol)),
                &r_tilde(&s),
                &s.profiles.nu,
            ));
            if tol.is_some() {
                let SceneConfig::Annulus2d { r_in, r_out, .. } = run.config.scene else {
                    anyhow::bail!("not an annulus2d run");
                };
                let f = run.result.frames.as_ref().context("run has no frames")?;
                let last = f.positions.len().saturating_sub(1);
                let which = if tol == Some(0.0) {
                    "(b) with overlap, dr_tol = 0"
                } else {
                    "(c) without overlap, dr_tol = 1e-12"
                };
                snaps.push(annulus_snapshot(which.to_string(), f, last, r_in, r_out));
            }
            counts.push((tol, run.result.counters.overlapped_particles));
            profiles.push((tol, s, !run.result.transient.plateau_reached));
        }
        let n_of = |t: Option<f64>| counts.iter().find(|x| x.0 == t).map_or(0, |x| x.1);
        let nu_of = |t: Option<f64>| {
            profiles
                .iter()
                .find(|x| x.0 == t)
                .context("missing tolerance run")
        };
        let (_, zero, g0) = nu_of(Some(0.0))?;
        let (_, tol, g1) = nu_of(Some(c.dr_tol))?;
        let gate: Vec<String> = [(*g0, "dr_tol = 0"), (*g1, "dr_tol = 1e-12")]
            .iter()
            .filter(|x| x.0)
            .map(|x| x.1.to_string())
            .collect();
        let twin_run = c.get(r, &null_twin(c))?;
        let twin = radial::analyse(&twin_run.config, &twin_run.result)?;
        let mut gate = gate;
        if !twin_run.result.transient.plateau_reached {
            gate.push("dr_tol = 1e-12, seed 1".to_string());
        }
        let differ = curve(zero, "nu(r), dr_tol = 0", &zero.profiles.nu).coincides(
            &curve(tol, "nu(r), dr_tol = 1e-12", &tol.profiles.nu),
            SAME_NU,
            K_SIGMA,
        );
        let null = curve(&twin, "nu(r), dr_tol = 1e-12, seed 1", &twin.profiles.nu).coincides(
            &curve(tol, "nu(r), dr_tol = 1e-12", &tol.profiles.nu),
            SAME_NU,
            K_SIGMA,
        );
        let criterion = format!(
            "nu(r) with dr_tol = 0 and with 1e-12 differ (they do not coincide within {SAME_NU}: {}), while two seeds at dr_tol = 1e-12 coincide within it (the null reference: {}); reproduced only then, not reproduced when dr_tol = 0 coincides with 1e-12, inconclusive when the two seeds differ as much; revised 2026-12-23 after review (issue 28: no null reference)",
            differ.outcome, null.outcome
        );
        // "They differ" is the negation of "they coincide"; the two seeds' coincidence is its
        // null reference.
        let mut changes = Test::against_null(criterion, &differ.clone().negated("differ"), &null)
            .rows(differ.rows.clone());
        if let Some(v) = differ.value {
            changes = changes.deciding(differ.quantity.clone(), v);
        }
        let changes = changes
            .needs(Needs::Other(
                "two seeds at equal dr_tol that coincide, and longer runs".into(),
            ))
            .gated(&gate);
        let claim = Claim::new(&CLAIMS[0])
            .part(
                "dr_tol = 0: overlaps appear",
                count("dr_tol = 0", n_of(Some(0.0)), false),
            )
            .part(
                "dr_tol = 1e-12: no overlaps",
                count("dr_tol = 1e-12", n_of(Some(c.dr_tol)), true),
            )
            .part(
                "engine default: no overlaps",
                count("engine default", n_of(None), true),
            )
            .part("overlap changes nu(r)", changes);
        let mut panels = vec![density];
        panels.extend(snaps);
        let metrics: Vec<_> = counts
            .iter()
            .map(|(t, n)| serde_json::json!({"dr_tol": tol_name(*t), "overlapped_particles": n}))
            .collect();
        Ok(StageOutput::new(&metrics)?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume(format!(
                "{} with dr_tol = 0, {:e} and the engine's default (no tolerance). Overlapped particles counted as Table 3.1 does: distinct particles found in an overlapping pair at any snapshot check of the run, transient included. Densities from the same run lengths as the grid.",
                c.label(&case(c, None)),
                c.dr_tol
            )))
    }
}

impl Couette for Overlap {
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn ident(&self) -> &Ident {
        &self.ident
    }

    fn runs(&self, c: &TcCommon) -> Result<RunSet> {
        let mut set = RunSet::new();
        let cases: Vec<Case> = if self.ident.owns {
            let mut v: Vec<Case> = tolerances(c).iter().map(|&t| case(c, t)).collect();
            v.push(null_twin(c));
            v
        } else {
            stiffest(c)
        };
        for k in cases {
            let (key, cfg) = c.run(&k);
            set.push(key, cfg);
        }
        Ok(set)
    }

    fn analyse(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        if self.ident.owns {
            self.tolerance(c, r)
        } else {
            self.times(c, r)
        }
    }
}
