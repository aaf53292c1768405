//! Table 3.1: effects of the overlap tolerance (3.32). The thesis says "parameters are same as
//! in Fig. 3.8" but lists N = 1276, 5280, 6392 (nu_av = 0.0188, 0.34, 0.094), not Fig. 3.8's
//! 1250, 5267, 6320: this stage runs the table's N in Fig. 3.8's annuli (Omega = 6, 3, 6, which
//! give exactly the table's nu_av by (3.3)), each with dr_tol = 0, dr_tol = 1e-8 and the
//! engine's default (no tolerance), and counts as the table does the distinct particles found
//! overlapping at any check of the run (the checks are the sampling snapshots, transient
//! included). It owns claim C3.4, including Fig. 3.10's collision times, judged on the Fig.
//! 3.8(c) run that fig3_10 draws.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::runs::{tol_name, MmCase, MmCommon, Records};
use super::Annulus;
use crate::analysis::collision_times::sigma_tcol;
use crate::analysis::curve::out_of_range;
use crate::analysis::exact::{exact, ExactRule};
use crate::analysis::{
    fmt_sig, key, Claim, ClaimSpec, Estimate, Keyed, Outcome, Row, RunSet, Test,
};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel, Series};
use crate::scenes::RunLength;

/// The collision times "reach ~1e-13" (scaled by d_w / sqrt(T_w)) when the run's shortest lies
/// at or below this: within two decades of the thesis's value, or below it.
const REACH: f64 = 1e-11;
/// The shortest interval of a run is an extreme value, which falls as the run grows; below
/// this many pair collisions a run is too short to judge it (the thesis does not say how long
/// its run was).
const MIN_COLLISIONS: u64 = 1_000_000;

/// One row of the thesis's Table 3.1.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Table31Row {
    /// nu_av as printed.
    pub nu_av: f64,
    /// N.
    pub n: usize,
    /// Omega of the Fig. 3.8 annulus with this nu_av (not in the table).
    pub omega: f64,
    /// e_n.
    pub e_n: f64,
    /// The thesis's sigma_tol (its sigma_tcol (3.33) in units of d_w / sqrt(k_B T / m)).
    pub sigma: f64,
    /// Particles overlapped with dr_tol = 0.
    pub overlapped: u64,
}

/// Table 3.1 as printed (N_o = 0 in every row with dr_tol = 1e-8).
pub const TABLE3_1: [Table31Row; 3] = [
    Table31Row {
        nu_av: 0.0188,
        n: 1276,
        omega: 6.0,
        e_n: 0.92,
        sigma: 2.27e-2,
        overlapped: 0,
    },
    Table31Row {
        nu_av: 0.34,
        n: 5280,
        omega: 3.0,
        e_n: 0.92,
        sigma: 3.02e-2,
        overlapped: 285,
    },
    Table31Row {
        nu_av: 0.094,
        n: 6392,
        omega: 6.0,
        e_n: 0.92,
        sigma: 2.41e-2,
        overlapped: 41,
    },
];

/// The three tolerances run per row.
const TOLERANCES: [Option<f64>; 3] = [Some(0.0), Some(1e-8), None];

/// The `tab3_1` stage.
pub struct Tab3_1;

/// Own block of `tab3_1`: the run length of the table's runs.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Transient, collisions per particle.
    pub transient_cpp: f64,
    /// Sampling window, collisions per particle.
    pub sample_cpp: f64,
    /// Snapshot (overlap check) spacing, collisions per particle.
    pub snapshot_every_cpp: f64,
}

static CLAIMS: [ClaimSpec; 2] = [
    ClaimSpec {
        id: "C3.4",
        statement: "collision times reach ~1e-13 (the thesis's overlap counts of Table 3.1, same claim, are reported as the diagnostic D3.4)",
    },
    ClaimSpec {
        id: "D3.4",
        statement: "diagnostic, not counted: our overlapped-particle counts beside Table 3.1's (0, 285, 41 with dr_tol = 0; 0 with dr_tol = 1e-8), with run length and check interval (the thesis's counts come from its implementation's round-off, and it gives no run length)",
    },
];

/// Overlaps observed in fig3_12's dr_tol = 0 run of state (c) (N = 6320, Omega = 6) at
/// `quick`: 4 overlapped particles in 3.17e7 pair collisions (a stated fact of that run; this
/// stage does not read another stage's runs).
const OBSERVED_RATE: (f64, f64) = (4.0, 3.17e7);

/// Why D3.4's counts are reported, not judged.
const NOT_JUDGED: &str = "the thesis's overlap counts come from its implementation's round-off and it gives no run length for Table 3.1";

impl Own {
    fn length(&self, c: &MmCommon) -> RunLength {
        RunLength {
            transient_cpp: self.transient_cpp,
            detect_plateau: false,
            max_transient_cpp: self.transient_cpp,
            sample_cpp: self.sample_cpp,
            snapshot_every_cpp: self.snapshot_every_cpp,
            batches: c.batches,
        }
    }
}

fn case(row: &Table31Row) -> MmCase {
    MmCase {
        n: row.n,
        omega: row.omega,
    }
}

/// Our numbers for one row.
#[derive(Clone, Debug, Serialize)]
struct Measured {
    n: usize,
    nu_av: f64,
    sigma_scaled: f64,
    overlapped_dr_tol_0: u64,
    overlapped_dr_tol_1e8: u64,
    overlapped_default: u64,
    collisions_dr_tol_0: u64,
    checks: usize,
}

impl Annulus for Tab3_1 {
    type Own = Own;
    const ID: &'static str = "tab3_1";
    const TITLE: &'static str =
        "Table 3.1: overlapped particles with and without the tolerance dr_tol (3.32)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &MmCommon, p: &Own) -> Result<RunSet> {
        let mut set = RunSet::new();
        for row in &TABLE3_1 {
            for tol in TOLERANCES {
                let (k, cfg) = c.run(&case(row), tol, c.t_wall, p.length(c), Records::Counts);
                set.push(k.with("table", "3.1"), cfg);
            }
        }
        let (k, cfg) = c.profile_run(c.state("c")?, None);
        set.push(k.with("state", "c"), cfg);
        Ok(set)
    }

    fn analyse(&self, c: &MmCommon, p: &Own, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut measured = Vec::new();
        for row in &TABLE3_1 {
            let get =
                |tol: Option<f64>| r.one(&key!(table = "3.1", n = row.n, dr_tol = tol_name(tol)));
            let (strict, tol, default) = (get(Some(0.0))?, get(Some(1e-8))?, get(None)?);
            let t_ref = (c.r_out(&case(row)) - c.r_in) / c.t_wall.sqrt();
            let h = tol
                .result
                .intervals
                .as_ref()
                .context("table run has no collision intervals")?;
            let checks = (p.sample_cpp / p.snapshot_every_cpp).round() as usize;
            measured.push(Measured {
                n: row.n,
                nu_av: tol.config.scene.nu_av(),
                sigma_scaled: sigma_tcol(h) / t_ref,
                overlapped_dr_tol_0: strict.result.counters.overlapped_particles,
                overlapped_dr_tol_1e8: tol.result.counters.overlapped_particles,
                overlapped_default: default.result.counters.overlapped_particles,
                collisions_dr_tol_0: strict.result.counters.collisions,
                checks,
            });
        }
        // Collision times of the Fig. 3.8(c) run (Fig. 3.10).
        let case_c = c.state("c")?;
        let run_c = r.one(&key!(state = "c"))?;
        let t_ref = (c.r_out(case_c) - c.r_in) / c.t_wall.sqrt();
        let counters = &run_c.result.counters;
        let shortest = Estimate::new(counters.min_collision_interval / t_ref, 0.0);
        let what = "shortest collision interval / (d_w / sqrt(T_w))";
        let reach = if counters.collisions < MIN_COLLISIONS {
            out_of_range(
                what,
                shortest,
                &format!(
                    "the Fig. 3.8(c) run has {} pair collisions, fewer than the {MIN_COLLISIONS} needed to judge a run's shortest interval",
                    counters.collisions
                ),
            )
        } else {
            exact(
                ExactRule::AtMost(REACH),
                format!(
                    "The run's shortest collision interval, scaled by d_w / sqrt(T_w), at or below {} (two decades above the thesis's 1e-13, or lower), over {} pair collisions; an extreme value of one run, exact.",
                    fmt_sig(REACH, 2),
                    counters.collisions
                ),
                what,
                shortest.value,
            )
        };
        let claim = Claim::new(&CLAIMS[0]).part(
            format!("collision times reach ~1e-13 at {}", c.label(case_c)),
            reach,
        );
        let mut counts = Claim::new(&CLAIMS[1]);
        let length = format!(
            "{} + {} collisions per particle, checked every {} collisions per particle",
            p.transient_cpp, p.sample_cpp, p.snapshot_every_cpp
        );
        for (row, m) in TABLE3_1.iter().zip(&measured) {
            let at = format!("nu_av = {}, N = {} ({length})", row.nu_av, row.n);
            let reported = |what: &str, count: u64, thesis: String| {
                Test::new(
                    Outcome::Inconclusive,
                    format!("{what}: reported beside Table 3.1, not judged (revised 2026-12-23 after review; from thesis lines 894-901): {NOT_JUDGED}."),
                )
                .deciding(what, Estimate::new(count as f64, 0.0))
                .threshold("none: a diagnostic")
                .needs(crate::analysis::Needs::Other(NOT_JUDGED.to_string()))
                .rows(vec![Row {
                    at: at.clone(),
                    value: Estimate::new(count as f64, 0.0),
                    thesis: Some(thesis),
                    outcome: Outcome::Inconclusive,
                }])
                .not_judged()
            };
            counts = counts
                .part(
                    format!("dr_tol = 0 at nu_av = {}, N = {}", row.nu_av, row.n),
                    reported(
                        "particles overlapped with dr_tol = 0",
                        m.overlapped_dr_tol_0,
                        format!("N_o = {}", row.overlapped),
                    ),
                )
                .part(
                    format!("dr_tol = 1e-8 at nu_av = {}, N = {}", row.nu_av, row.n),
                    reported(
                        "particles overlapped with dr_tol = 1e-8",
                        m.overlapped_dr_tol_1e8,
                        "N_o = 0".to_string(),
                    ),
                );
        }
        let state_c_row = measured.iter().find(|m| m.n == TABLE3_1[2].n);
        let predicted = state_c_row.map(|m| {
            (
                m.collisions_dr_tol_0,
                OBSERVED_RATE.0 / OBSERVED_RATE.1 * m.collisions_dr_tol_0 as f64,
                m.overlapped_dr_tol_0,
            )
        });
        let nu: Vec<f64> = measured.iter().map(|m| m.nu_av).collect();
        let panel_a = Panel::new("(a) particles overlapped with dr_tol = 0", "nu_av", "N_o")
            .with(Series::points(
                "simulation",
                nu.iter()
                    .zip(&measured)
                    .map(|(&x, m)| (x, m.overlapped_dr_tol_0 as f64, None)),
            ))
            .with(Series::points(
                "Table 3.1",
                TABLE3_1
                    .iter()
                    .map(|t| (t.nu_av, t.overlapped as f64, None)),
            ))
            .with(Series::points(
                "simulation, dr_tol = 1e-8",
                nu.iter()
                    .zip(&measured)
                    .map(|(&x, m)| (x, m.overlapped_dr_tol_1e8 as f64, None)),
            ));
        let panel_b = Panel::new(
            "(b) sigma_tcol (3.33)",
            "nu_av",
            "sigma_tcol / (d_w / sqrt(T_w))",
        )
        .log_y()
        .with(Series::points(
            "simulation (dr_tol = 1e-8)",
            nu.iter()
                .zip(&measured)
                .map(|(&x, m)| (x, m.sigma_scaled, None)),
        ))
        .with(Series::points(
            "Table 3.1 sigma_tol",
            TABLE3_1.iter().map(|t| (t.nu_av, t.sigma, None)),
        ));
        let default_total: u64 = measured.iter().map(|m| m.overlapped_default).sum();
        let table: Vec<String> = TABLE3_1
            .iter()
            .zip(&measured)
            .map(|(t, m)| {
                format!(
                    "N = {}: sigma_tcol {} (thesis {}), N_o at dr_tol = 0: {} (thesis {}), at 1e-8: {} (thesis 0), engine default: {}",
                    t.n,
                    fmt_sig(m.sigma_scaled, 3),
                    fmt_sig(t.sigma, 3),
                    m.overlapped_dr_tol_0,
                    t.overlapped,
                    m.overlapped_dr_tol_1e8,
                    m.overlapped_default
                )
            })
            .collect();
        Ok(StageOutput::new(&serde_json::json!({
            "thesis": TABLE3_1,
            "measured": measured,
            "shortest_interval_scaled_fig3_8c": shortest.value,
        }))?
        .verdict(claim.verdict())
        .verdict(counts.verdict())
        .figure(Figure::new(vec![panel_a, panel_b]))
        .assume(match predicted {
            Some((collisions, expected, ours)) => format!(
                "Observed overlap rate with dr_tol = 0: {} overlapped particles in {} pair collisions in fig3_12's run of state (c) (N = 6320, Omega = 6). At that rate tab3_1's N = {} run ({collisions} pair collisions) expects {} overlapped particles (Poisson), against our {ours} and the thesis's {}: the counts scale with run length, so Table 3.1's are not comparable without its run length (D3.4 is reported, not judged).",
                OBSERVED_RATE.0,
                fmt_sig(OBSERVED_RATE.1, 3),
                TABLE3_1[2].n,
                fmt_sig(expected, 2),
                TABLE3_1[2].overlapped
            ),
            None => "No N = 6392 row measured.".to_string(),
        })
        .assume(format!(
            "Table 3.1 says its parameters are those of Fig. 3.8 but lists N = 1276, 5280, 6392 (Fig. 3.8: 1250, 5267, 6320); the table's N are run here in Fig. 3.8's annuli, Omega = 6, 3, 6, R_i = {}, which reproduce its nu_av 0.0188, 0.34, 0.094. Runs of {} + {} collisions per particle, overlaps checked at every snapshot ({} in the sampling window, one per {} collisions per particle).",
            c.r_in, p.transient_cpp, p.sample_cpp, measured.first().map_or(0, |m| m.checks), p.snapshot_every_cpp
        ))
        .assume(format!(
            "N_o counts are exact counts of one run each; their size grows with the run's length and the checks' frequency, which the thesis does not give, so they are the diagnostic D3.4, reported and not judged (revised 2026-12-23 after review). Ours: {}.",
            table.join("; ")
        ))
        .assume(format!(
            "The engine's own default (no tolerance: every approaching pair in contact collides) found {default_total} overlapped particles over the three rows (it must find none). sigma_tcol is that of the dr_tol = 1e-8 run; the thesis's sigma_tol is taken as its sigma_tcol (3.33) in units of d_w / sqrt(k_B T/m), T the wall temperature."
        )))
    }
}
