//! Stage `stiff` (not in the thesis): numerical stability of the engine on stiff and extreme
//! cases. Each case is a validation claim: `reproduced` = pass, `not reproduced` = fail, with
//! its numbers.
//!
//! Most cases are ordinary cached runs. Three kinds run inside `analyse` instead, because
//! their outcome is not a `RunResult` the pipeline could cache:
//! * runs expected to end in `SimError::Collapse` (the executor records a failed run as a
//!   stage failure, and failures are not cached), run with `scenes::run` on fixed seeds;
//! * hand-placed pairs (grazing and touching-after-round-off) and the fast thermal wall, built
//!   with the engine API as `tests/engine_validation.rs` does, because they inspect particle
//!   positions at every step, which no observable records;
//!
//! All of these are small and deterministic except the speed numbers, which are reported in
//! the verdict details only. Memory (S16) is the engine's heap footprint recorded in the
//! cached run (deterministic).

use std::f64::consts::PI;

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use crate::engine::cells::CellGrid;
use crate::engine::pair::PairRule;
use crate::engine::random::rng_from_seed;
use crate::engine::streaming::{Free, Streaming};
use crate::engine::walls::{NoWalls, OuterRule, RadialWalls, Walls};
use crate::engine::{Sim, Vect};
use crate::observe::temperature;
use crate::pipeline::{Profile, Run};
use crate::plot::{Figure, Panel, Series};
use crate::scenes::placement::{place, velocities, Region};
use crate::scenes::{
    self, CollisionModel, Ends, Init, ObserveConfig, OuterWall, RunConfig, RunLength, SceneConfig,
    SimError,
};
use crate::thesis::ch2::channel::{channel_run_exact, ChannelCommon};
use crate::thesis::legacy::Ordered;
use crate::thesis::{fmt_sig, ClaimSpec, Estimate, Outcome, Scene, StageOutput, Verdict};

/// Relative energy drift allowed in elastic closed systems: each collision conserves energy
/// to ~1e-16, so even 1e8 collisions of unbiased round-off stay far below this.
const DRIFT_LIMIT: f64 = 1e-10;
/// Inner-wall speed of the fast-wall case in units of the thermal speed sqrt(T_w).
const FAST_WALL: f64 = 50.0;
/// Memory the largest (thesis-size, N = 365748) system may take: it must fit in 2 GiB.
const BIG_MEMORY_LIMIT: f64 = 2.0 * 1024.0 * 1024.0 * 1024.0;
/// Particles of the thesis-size largest system.
const BIG_N: f64 = 365748.0;

/// The `stiff` stage.
pub struct Stiff;

/// A channel geometry.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelGeom {
    /// W/d.
    pub width: f64,
    /// L/d.
    pub length: f64,
    /// Particles.
    pub n: usize,
}

/// Profile block of `stiff`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Particles of the collapse boxes (2D, nu = 0.4, lattice start).
    pub collapse_box_n: usize,
    /// Channel of the collapse runs (beta_w = 0).
    pub collapse_channel: ChannelGeom,
    /// Sampling length of the collapse runs with the TC-rule, collisions per particle.
    pub collapse_cpp: f64,
    /// Dense annulus radii (R_i, R_o) at nu_av = 0.4, e_n = 0.6.
    pub annulus: (f64, f64),
    /// Sampling length of the dense runs.
    pub dense_cpp: f64,
    /// Particles of the dense 2D box at nu = 0.7.
    pub dense_box_n: usize,
    /// Sampling length of the W/d = 15.71 run (after a 100 cpp transient).
    pub narrow_cpp: f64,
    /// Transient and sampling of the W/d = 5497.78, N = 35000 run.
    pub wide_cpp: (f64, f64),
    /// Longest transient allowed for the e_n = 1, beta_w = -0.95 run to reach its plateau.
    pub slow_max_transient_cpp: f64,
    /// Pair collisions of each elastic closed run.
    pub elastic_collisions: f64,
    /// Particles of each elastic closed run.
    pub elastic_n: usize,
    /// Simulated time the long dilute run must exceed.
    pub long_time: f64,
    /// Length of the largest cylinder3d (R_i = 50, R_o = 75; the thesis: L = 100).
    pub big_length: f64,
    /// Collisions per particle of the largest run.
    pub big_cpp: f64,
    /// Channel settings from `shared.channel`.
    #[serde(skip)]
    common: Option<ChannelCommon>,
}

const CLAIMS: &[ClaimSpec] = &[
    ClaimSpec { id: "S1", statement: "box e_n = 0.2: without the TC-rule the engine stops with a collapse diagnosis; with it the run completes" },
    ClaimSpec { id: "S2", statement: "box e_n = 0.1: as S1" },
    ClaimSpec { id: "S3", statement: "channel e_n = 0.2: as S1 (or completes without tiny intervals when no collapse occurs)" },
    ClaimSpec { id: "S4", statement: "channel e_n = 0.1: as S3" },
    ClaimSpec { id: "S5", statement: "dense annulus (nu_av = 0.4, e_n = 0.6): zero overlaps with the robust default" },
    ClaimSpec { id: "S6", statement: "dense annulus with the thesis's check (3.32): dr_tol = 1e-8 gives zero overlaps (dr_tol = 0 reported)" },
    ClaimSpec { id: "S7", statement: "dense dissipative 2D box at nu = 0.7 (lattice start): zero overlaps" },
    ClaimSpec { id: "S8", statement: "Kn extreme W/d = 15.71, N = 100 (wall-dominated): completes, zero overlaps, finite T" },
    ClaimSpec { id: "S9", statement: "Kn extreme W/d = 5497.78, N = 35000: completes, zero overlaps; transient detection reported" },
    ClaimSpec { id: "S10", statement: "e_n = 1, beta_w = -0.95: steady state detected (E(t) plateau) within the transient allowed" },
    ClaimSpec { id: "S11", statement: "elastic 2D box: relative energy drift < 1e-10 and zero overlaps" },
    ClaimSpec { id: "S12", statement: "elastic 3D box: relative energy drift < 1e-10 and zero overlaps" },
    ClaimSpec { id: "S13", statement: "dilute elastic box run past t = long_time: energy conserved, zero overlaps" },
    ClaimSpec { id: "S14", statement: "nearly grazing and round-off-touching pairs collide exactly when they should, once, and never interpenetrate" },
    ClaimSpec { id: "S15", statement: "thermal inner wall at omega R_i = 50 sqrt(T_w): zero overlaps, no particle outside the walls, finite T" },
    ClaimSpec { id: "S16", statement: "largest system (cylinder3d R_i = 50, R_o = 75, N = 365748 at L = 100): completes, zero overlaps; memory and speed reported" },
];

fn length(transient: f64, sample: f64, snapshots: f64, batches: usize) -> RunLength {
    RunLength {
        transient_cpp: transient,
        detect_plateau: false,
        max_transient_cpp: transient,
        sample_cpp: sample,
        snapshot_every_cpp: sample / snapshots,
        batches,
    }
}

fn model(e_n: f64, tc: f64, dr_tol: Option<f64>, init: Init) -> CollisionModel {
    CollisionModel {
        e_n,
        tc,
        dr_tol,
        init,
    }
}

fn box_run(dim: usize, n: usize, nu: f64, m: CollisionModel, len: RunLength) -> RunConfig {
    RunConfig {
        scene: SceneConfig::Box { dim, n, nu },
        model: m,
        length: len,
        observe: ObserveConfig::default(),
    }
}

/// The largest-system geometry at axial length `length`.
fn big_scene(length: f64) -> SceneConfig {
    let n = (BIG_N * length / 100.0).round() as usize;
    SceneConfig::Cylinder3d {
        n,
        r_in: 50.0,
        r_out: 75.0,
        length,
        omega_in: 0.1,
        t_wall: 1.0,
        ends: Ends::Periodic,
        quadrant: false,
    }
}

impl Params {
    fn common(&self) -> &ChannelCommon {
        self.common
            .as_ref()
            .expect("stiff: with_shared fills the channel settings")
    }

    fn collapse_box(&self, e_n: f64, tc: f64) -> RunConfig {
        box_run(
            2,
            self.collapse_box_n,
            0.4,
            model(e_n, tc, None, Init::Lattice),
            length(0.0, self.collapse_cpp, 20.0, 4),
        )
    }

    fn collapse_channel(&self, e_n: f64, tc: f64) -> RunConfig {
        let g = &self.collapse_channel;
        let mut c = self.common().clone();
        c.tc = tc;
        c.transient_cpp = 0.0;
        c.detect_plateau = false;
        c.max_transient_cpp = 0.0;
        c.sample_cpp = self.collapse_cpp;
        c.snapshot_every_cpp = self.collapse_cpp / 20.0;
        c.batches = 4;
        channel_run_exact(&c, g.length, g.width, g.n, 0.0, e_n)
    }

    fn annulus(&self, dr_tol: Option<f64>) -> RunConfig {
        let (r_in, r_out) = self.annulus;
        let n = (0.4 * 4.0 * (r_out * r_out - r_in * r_in)).round() as usize;
        RunConfig {
            scene: SceneConfig::Annulus2d {
                n,
                r_in,
                r_out,
                omega_in: 0.1,
                t_wall: 1.0,
                outer: OuterWall::Thermal,
            },
            model: model(0.6, 1e-9, dr_tol, Init::Lattice),
            length: length(0.0, self.dense_cpp, 20.0, 4),
            observe: ObserveConfig::default(),
        }
    }

    fn narrow(&self) -> RunConfig {
        let mut c = self.common().clone();
        c.transient_cpp = 100.0;
        c.detect_plateau = false;
        c.max_transient_cpp = 100.0;
        c.sample_cpp = self.narrow_cpp;
        c.snapshot_every_cpp = self.narrow_cpp / 50.0;
        c.batches = 5;
        channel_run_exact(&c, 500.0, 15.71, 100, -0.95, 0.9999)
    }

    fn wide(&self) -> RunConfig {
        let (tr, sa) = self.wide_cpp;
        let mut c = self.common().clone();
        c.transient_cpp = tr;
        c.detect_plateau = true;
        c.max_transient_cpp = tr;
        c.sample_cpp = sa;
        c.snapshot_every_cpp = sa / 4.0;
        c.batches = 2;
        channel_run_exact(&c, 500.0, 5497.78, 35000, -0.95, 0.9999)
    }

    fn slow(&self) -> RunConfig {
        let mut c = self.common().clone();
        c.transient_cpp = 100.0;
        c.detect_plateau = true;
        c.max_transient_cpp = self.slow_max_transient_cpp;
        c.sample_cpp = 100.0;
        c.snapshot_every_cpp = 2.0;
        c.batches = 4;
        channel_run_exact(&c, 500.0, 62.83, 400, -0.95, 1.0)
    }

    fn elastic(&self, dim: usize) -> RunConfig {
        let cpp = self.elastic_collisions / self.elastic_n as f64;
        box_run(
            dim,
            self.elastic_n,
            0.3,
            model(1.0, 0.0, None, Init::Random),
            length(0.0, cpp, 100.0, 4),
        )
    }

    /// A 2D box so dilute that t = long_time takes about 60 collisions per particle.
    fn long(&self) -> RunConfig {
        let (n, nu) = (100, 1e-6);
        // Dilute hard-disk collision frequency 2 n d sqrt(pi T), T = 1 (2D).
        let freq = 2.0 * (4.0 * nu / PI) * PI.sqrt();
        let cpp = 1.5 * freq * self.long_time;
        box_run(
            2,
            n,
            nu,
            model(1.0, 0.0, None, Init::Random),
            length(0.0, cpp, 20.0, 4),
        )
    }

    fn big(&self) -> RunConfig {
        RunConfig {
            scene: big_scene(self.big_length),
            model: model(1.0, 0.0, None, Init::Random),
            length: length(0.0, self.big_cpp, 2.0, 2),
            observe: ObserveConfig::default(),
        }
    }
}

/// Outcome of a pass/fail check.
fn pass(ok: bool) -> Outcome {
    if ok {
        Outcome::Reproduced
    } else {
        Outcome::NotReproduced
    }
}

fn est(x: f64) -> Estimate {
    Estimate::new(x, 0.0)
}

/// A case's numbers, recorded in the metrics.
#[derive(Serialize)]
struct Case {
    claim: &'static str,
    verdict: Outcome,
    /// Deterministic numbers (counts, flags, rounded values).
    numbers: serde_json::Value,
}

/// The no-TC half of a collapse case: `Err(Collapse)` or a completed run with its smallest
/// collision interval.
fn without_tc(cfg: &RunConfig) -> (bool, String, serde_json::Value) {
    match scenes::run(cfg, 7, &|_| {}) {
        Err(SimError::Collapse {
            time, collisions, ..
        }) => (
            true,
            format!(
                "without TC: collapse detected at t = {time:.3e} after {collisions} collisions"
            ),
            serde_json::json!({"collapse": true, "collisions": collisions}),
        ),
        Err(e) => (
            false,
            format!("without TC: unexpected error {e}"),
            serde_json::json!({"error": e.to_string()}),
        ),
        Ok(r) => {
            let c = &r.counters;
            let clean = c.min_collision_interval > 1e-12 && c.overlaps == 0;
            (
                clean,
                format!(
                    "without TC: completed ({} collisions, min interval {:.2e}, {} overlaps)",
                    c.collisions, c.min_collision_interval, c.overlaps
                ),
                serde_json::json!({"collapse": false, "overlaps": c.overlaps}),
            )
        }
    }
}

/// Hand-placed two- and three-disk cases in a periodic box of side 12; returns (ok, detail).
fn round_off_cases(out: &mut Vec<String>) -> bool {
    let side = 12.0;
    let build = |r: Vec<Vect<2>>, v: Vec<Vect<2>>, dr_tol: Option<f64>| {
        let n = r.len();
        let cells = CellGrid::new(
            Vect::<2>::zeros(),
            Vect::<2>::repeat(side),
            [true; 2],
            1.5,
            1.0,
            n,
        );
        Sim::new(
            r,
            v,
            cells,
            Free,
            NoWalls,
            PairRule {
                e_n: 1.0,
                tc: 0.0,
                dr_tol,
            },
            rng_from_seed(1),
        )
    };
    // Step to t_end in small increments, tracking the smallest pair distance seen.
    let follow = |sim: &mut Sim<2, Free, NoWalls>, t_end: f64| {
        let mut min_d = f64::INFINITY;
        let (mut r, mut v) = (Vec::new(), Vec::new());
        let steps = 200;
        for k in 1..=steps {
            let t = t_end * k as f64 / steps as f64;
            sim.run_until(t, u64::MAX, &mut ());
            sim.sync(t);
            sim.state_into(&mut r, &mut v);
            for i in 0..r.len() {
                for j in i + 1..r.len() {
                    min_d = min_d.min(sim.cells.min_image(r[j] - r[i]).norm());
                }
            }
        }
        (min_d, v)
    };
    let v = |x: f64, y: f64| Vect::<2>::new(x, y);
    let mut ok = true;
    let mut case = |name: &str, good: bool, text: String| {
        ok &= good;
        out.push(format!(
            "{name}: {text} [{}]",
            if good { "ok" } else { "FAIL" }
        ));
    };
    // Grazing hit and grazing miss: impact parameter 1 -+ 1e-12 d.
    for (name, b, expect) in [
        ("grazing hit", 1.0 - 1e-12, 1),
        ("grazing miss", 1.0 + 1e-12, 0),
    ] {
        let mut sim = build(
            vec![v(3.0, 6.0), v(6.0, 6.0 + b)],
            vec![v(1.0, 0.0), v(-1.0, 0.0)],
            None,
        );
        let (min_d, _) = follow(&mut sim, 3.0);
        let c = sim.counters.collisions;
        case(
            name,
            c == expect && min_d >= 1.0 - 1e-9,
            format!("{c} collisions (expected {expect}), closest approach {min_d:.15}"),
        );
    }
    // Approaching pair left overlapping by round-off (separation 1 - 1e-14): collides at once.
    let touching = || {
        (
            vec![v(5.0, 6.0), v(6.0 - 1e-14, 6.0)],
            vec![v(0.5, 0.0), v(-0.5, 0.0)],
        )
    };
    let (r, vel) = touching();
    let mut sim = build(r, vel, None);
    let (min_d, vel) = follow(&mut sim, 2.0);
    let c = sim.counters.collisions;
    case(
        "round-off overlap, approaching",
        c == 1 && min_d >= 1.0 - 1e-13 && vel[0][0] < 0.0,
        format!(
            "{c} collision, closest {min_d:.15}, then v_x = {:.3}",
            vel[0][0]
        ),
    );
    // Same pair under the thesis's strict check dr_tol = 0: it is not collided (reported).
    let (r, vel) = touching();
    let mut strict = build(r, vel, Some(0.0));
    let (min_strict, _) = follow(&mut strict, 0.5);
    let strict_line = format!(
        "same pair with dr_tol = 0 (thesis check): {} collisions, closest {min_strict:.6} (passes through: why the default has no tolerance)",
        strict.counters.collisions
    );
    // Exactly touching, receding: never collides.
    let mut sim = build(
        vec![v(5.0, 6.0), v(6.0, 6.0)],
        vec![v(-0.5, 0.0), v(0.5, 0.0)],
        None,
    );
    let (min_d, _) = follow(&mut sim, 2.0);
    let c = sim.counters.collisions;
    case(
        "touching, receding",
        c == 0 && min_d >= 1.0 - 1e-15,
        format!("{c} collisions"),
    );
    // Newton's cradle: A hits the touching pair B-C; B passes the momentum on at zero interval.
    let mut sim = build(
        vec![v(2.0, 6.0), v(4.0, 6.0), v(5.0, 6.0)],
        vec![v(1.0, 0.0), v(0.0, 0.0), v(0.0, 0.0)],
        None,
    );
    let (min_d, vel) = follow(&mut sim, 2.0);
    let c = sim.counters.collisions;
    let final_ok =
        vel[0].norm() < 1e-12 && vel[1].norm() < 1e-12 && (vel[2][0] - 1.0).abs() < 1e-12;
    case(
        "Newton's cradle",
        c == 2 && final_ok && min_d >= 1.0 - 1e-12,
        format!(
            "{c} collisions, final v_x = ({:.2e}, {:.2e}, {:.6})",
            vel[0][0], vel[1][0], vel[2][0]
        ),
    );
    out.push(strict_line);
    ok
}

/// Run `sim` for `steps` chunks of `per_step` collisions, checking at each sync that every
/// centre lies within [a, b] of the axis (radial walls) and counting overlaps.
fn radial_checks<const D: usize, S: Streaming<D>, W: Walls<D>>(
    sim: &mut Sim<D, S, W>,
    a: f64,
    b: f64,
    steps: usize,
    per_step: u64,
) -> (u64, usize, f64) {
    let (mut r, mut v) = (Vec::new(), Vec::new());
    let (mut overlaps, mut outside) = (0, 0);
    let mut t_max: f64 = 0.0;
    for k in 1..=steps {
        sim.run_until(f64::INFINITY, per_step * k as u64, &mut ());
        let t = sim.time();
        sim.sync(t);
        overlaps += sim.count_overlaps();
        sim.state_into(&mut r, &mut v);
        outside += r
            .iter()
            .filter(|p| {
                let rho = p[0].hypot(p[1]);
                rho < a - 1e-9 || rho > b + 1e-9
            })
            .count();
        t_max = t_max.max(temperature(&v));
    }
    (overlaps, outside, t_max)
}

impl Ordered for Stiff {
    type Params = Params;

    fn id(&self) -> &'static str {
        "stiff"
    }

    fn title(&self) -> &'static str {
        "Numerical stability on stiff and extreme cases (engine validation)"
    }

    fn scene(&self) -> Scene {
        Scene::Box
    }

    fn claims(&self) -> &'static [ClaimSpec] {
        CLAIMS
    }

    fn with_shared(&self, mut p: Params, profile: &Profile) -> Result<Params> {
        p.common = Some(profile.shared("channel")?);
        Ok(p)
    }

    fn runs(&self, p: &Params) -> Result<Vec<RunConfig>> {
        Ok(vec![
            p.collapse_box(0.2, 1e-9),
            p.collapse_box(0.1, 1e-9),
            p.collapse_channel(0.2, 1e-9),
            p.collapse_channel(0.1, 1e-9),
            p.annulus(None),
            p.annulus(Some(0.0)),
            p.annulus(Some(1e-8)),
            box_run(
                2,
                p.dense_box_n,
                0.7,
                model(0.6, 1e-9, None, Init::Lattice),
                length(0.0, p.dense_cpp, 20.0, 4),
            ),
            p.narrow(),
            p.wide(),
            p.slow(),
            p.elastic(2),
            p.elastic(3),
            p.long(),
            p.big(),
        ])
    }

    fn analyse(&self, p: &Params, runs: &[&Run]) -> Result<StageOutput> {
        if runs.len() != 15 {
            bail!("stiff: expected 15 runs, got {}", runs.len());
        }
        let mut cases: Vec<(Case, Verdict)> = Vec::new();
        let mut push = |claim: &'static str,
                        ok: bool,
                        quantity: &str,
                        measured: f64,
                        criterion: &str,
                        detail: String,
                        numbers: serde_json::Value| {
            let verdict = pass(ok);
            cases.push((
                Case {
                    claim,
                    verdict,
                    numbers,
                },
                Verdict::new(claim, verdict, quantity, est(measured))
                    .thesis("engine requirement (not a thesis claim)")
                    .criterion(criterion)
                    .detail(detail),
            ));
        };
        let counters = |r: &Run| r.result.counters.clone();

        // S1-S4: collapse with and without the TC-rule.
        let collapse_cases = [
            ("S1", p.collapse_box(0.2, 0.0), runs[0]),
            ("S2", p.collapse_box(0.1, 0.0), runs[1]),
            ("S3", p.collapse_channel(0.2, 0.0), runs[2]),
            ("S4", p.collapse_channel(0.1, 0.0), runs[3]),
        ];
        for (claim, no_tc, with_tc) in collapse_cases {
            let (ok_no, text_no, json_no) = without_tc(&no_tc);
            let c = counters(with_tc);
            let ok_tc = c.overlaps == 0 && with_tc.result.temperature.is_finite();
            push(
                claim,
                ok_no && ok_tc,
                "TC activations in the run with the TC-rule",
                c.tc_activations as f64,
                "without TC: Err(Collapse) (or a clean completed run); with TC (t_c = 1e-9): completes, zero overlaps, finite T",
                format!(
                    "{text_no}; with TC: {} collisions, {} TC activations, min interval {:.2e}, {} overlaps, T = {}",
                    c.collisions, c.tc_activations, c.min_collision_interval, c.overlaps, fmt_sig(with_tc.result.temperature, 3)
                ),
                serde_json::json!({"without_tc": json_no, "tc_activations_positive": c.tc_activations > 0, "overlaps": c.overlaps}),
            );
        }

        // S5-S7: dense packings.
        let (d0, d_strict, d_tol) = (counters(runs[4]), counters(runs[5]), counters(runs[6]));
        push(
            "S5",
            d0.overlaps == 0,
            "overlapping pairs at snapshots",
            d0.overlaps as f64,
            "zero overlaps (r < d (1 - 1e-9)) at every snapshot",
            format!(
                "N = {}, {} collisions, {} TC activations, min interval {:.2e}",
                d0.n, d0.collisions, d0.tc_activations, d0.min_collision_interval
            ),
            serde_json::json!({"n": d0.n, "overlaps": d0.overlaps}),
        );
        push(
            "S6",
            d_tol.overlaps == 0,
            "overlapping pairs with dr_tol = 1e-8",
            d_tol.overlaps as f64,
            "dr_tol = 1e-8: zero overlaps (the thesis's finding); dr_tol = 0 reported",
            format!(
                "dr_tol = 0: {} overlaps; dr_tol = 1e-8: {}; default: {}",
                d_strict.overlaps, d_tol.overlaps, d0.overlaps
            ),
            serde_json::json!({"overlaps_dr_tol_0": d_strict.overlaps, "overlaps_dr_tol_1e-8": d_tol.overlaps}),
        );
        let db = counters(runs[7]);
        push(
            "S7",
            db.overlaps == 0,
            "overlapping pairs at snapshots",
            db.overlaps as f64,
            "zero overlaps at every snapshot",
            format!(
                "N = {}, nu = 0.7, e_n = 0.6, {} collisions, {} TC activations, T_final = {}",
                db.n,
                db.collisions,
                db.tc_activations,
                fmt_sig(runs[7].result.temperature_final, 3)
            ),
            serde_json::json!({"overlaps": db.overlaps}),
        );

        // S8-S10: Kn extremes and slow approach.
        let nr = counters(runs[8]);
        let ok8 = nr.overlaps == 0 && runs[8].result.temperature.is_finite();
        push(
            "S8",
            ok8,
            "wall collisions per pair collision",
            nr.wall_collisions as f64 / nr.collisions.max(1) as f64,
            "completes, zero overlaps, finite T",
            format!(
                "{} pair and {} wall collisions, T = {}",
                nr.collisions,
                nr.wall_collisions,
                fmt_sig(runs[8].result.temperature, 3)
            ),
            serde_json::json!({"overlaps": nr.overlaps, "mostly_walls": nr.wall_collisions > nr.collisions}),
        );
        let wd = counters(runs[9]);
        let plateau9 = runs[9].result.transient.plateau_reached;
        push("S9", wd.overlaps == 0 && runs[9].result.temperature.is_finite(), "collisions per CPU second (sampling)", wd.collisions_per_second,
            "completes, zero overlaps, finite T; plateau flag reported (a few cpp cannot be a steady state)",
            format!("N = {}, {} collisions, {:.1} CPU s, plateau reached: {plateau9} after {} cpp", wd.n, wd.collisions, wd.cpu_seconds, fmt_sig(runs[9].result.transient.cpp, 3)),
            serde_json::json!({"overlaps": wd.overlaps, "plateau_reached": plateau9}));
        let sl = &runs[10].result.transient;
        push(
            "S10",
            sl.plateau_reached,
            "transient length, collisions per particle",
            sl.cpp,
            "the E(t) plateau test passes within slow_max_transient_cpp (detected, not assumed)",
            format!(
                "plateau reached: {} after {} cpp (limit {})",
                sl.plateau_reached,
                fmt_sig(sl.cpp, 3),
                p.slow_max_transient_cpp
            ),
            serde_json::json!({"plateau_reached": sl.plateau_reached}),
        );

        // S11-S13: elastic closed systems and the long run.
        for (claim, run) in [("S11", runs[11]), ("S12", runs[12])] {
            let c = counters(run);
            let drift = run.result.energy_drift.unwrap_or(f64::NAN);
            push(
                claim,
                drift < DRIFT_LIMIT && c.overlaps == 0,
                "relative energy drift",
                drift,
                "drift < 1e-10 and zero overlaps at 100 snapshots",
                format!(
                    "N = {}, {} collisions, {} overlaps",
                    c.n, c.collisions, c.overlaps
                ),
                serde_json::json!({"collisions_at_least": c.collisions >= p.elastic_collisions as u64, "drift_ok": drift < DRIFT_LIMIT, "overlaps": c.overlaps}),
            );
        }
        let lr = counters(runs[13]);
        let drift = runs[13].result.energy_drift.unwrap_or(f64::NAN);
        push("S13", lr.sim_time > p.long_time && drift < DRIFT_LIMIT && lr.overlaps == 0, "final simulated time", lr.sim_time,
            "sim_time > long_time, drift < 1e-10, zero overlaps (the clock is rebased at every snapshot)",
            format!("t = {:.3e}, {} collisions, drift {drift:.2e}, {} overlaps", lr.sim_time, lr.collisions, lr.overlaps),
            serde_json::json!({"past_long_time": lr.sim_time > p.long_time, "drift_ok": drift < DRIFT_LIMIT, "overlaps": lr.overlaps}));

        // S14: hand-placed pairs.
        let mut lines = Vec::new();
        let ok14 = round_off_cases(&mut lines);
        push(
            "S14",
            ok14,
            "cases passed",
            lines.iter().filter(|l| l.ends_with("[ok]")).count() as f64,
            "exact collision counts, closest approach >= d (1 - 1e-9), exact momentum transfer",
            lines.join("; "),
            serde_json::json!({"cases": lines.len()}),
        );

        // S15: fast thermal inner wall, built directly so positions can be checked.
        let (r_in, r_out, n) = (10.0, 20.0, 300);
        let walls = RadialWalls {
            r_in,
            r_out,
            a: r_in + 0.5,
            b: r_out - 0.5,
            omega_in: FAST_WALL / r_in,
            t_wall: 1.0,
            outer: OuterRule::Thermal,
            ends: None,
        };
        let (a, b) = (walls.a, walls.b);
        let lo = Vect::<2>::new(-b, -b);
        let len = Vect::<2>::new(2.0 * b, 2.0 * b);
        let inside = move |q: &Vect<2>| (a * a..=b * b).contains(&(q[0] * q[0] + q[1] * q[1]));
        let region = Region {
            lo,
            len,
            periodic: [false, false],
            inside: &inside,
        };
        let mut rng = rng_from_seed(5);
        let r = place(n, 0.25, Init::Random, &region, &mut rng)?;
        let v = velocities::<2>(n, 1.0, false, &mut rng);
        let cells = CellGrid::new(lo, len, [false, false], 1.5, 1.0, n);
        let mut sim = Sim::new(
            r,
            v,
            cells,
            Free,
            walls,
            PairRule {
                e_n: 0.9,
                tc: 1e-9,
                dr_tol: None,
            },
            rng,
        );
        let (ov, outside, t_max) = radial_checks(&mut sim, a, b, 40, 50 * n as u64);
        push("S15", ov == 0 && outside == 0 && t_max.is_finite(), "particles found outside the walls", outside as f64,
            "zero overlaps, zero centres outside [R_i + d/2, R_o - d/2], finite T, at 40 synchronised checks",
            format!("annulus R_i = {r_in}, R_o = {r_out}, N = {n}, e_n = 0.9, omega R_i = {FAST_WALL} sqrt(T_w): {} pair and {} wall collisions, {ov} overlaps, max T = {}",
                sim.counters.collisions, sim.counters.wall_collisions, fmt_sig(t_max, 3)),
            serde_json::json!({"overlaps": ov, "outside": outside, "t_finite": t_max.is_finite()}));

        // S16: the largest system.
        let big = counters(runs[14]);
        let n_big = big.n;
        let per_particle = big.engine_bytes as f64 / n_big as f64;
        let mem_ok = per_particle * BIG_N <= BIG_MEMORY_LIMIT;
        push("S16", big.overlaps == 0 && mem_ok, "collisions per CPU second (sampling)", big.collisions_per_second,
            "completes with zero overlaps; engine heap per particle x 365748 below 2 GiB (the thesis-size system fits in memory)",
            format!("N = {n_big}: {} collisions in {:.1} CPU s, {} overlaps; engine heap {:.1} MiB ({:.0} B per particle, {:.2} GiB at N = 365748)",
                big.collisions, big.cpu_seconds, big.overlaps, big.engine_bytes as f64 / 1048576.0, per_particle,
                per_particle * BIG_N / 1073741824.0),
            serde_json::json!({"n": n_big, "overlaps": big.overlaps, "engine_bytes_per_particle": per_particle.round(), "memory_ok": mem_ok}));

        let failed: Vec<&str> = cases
            .iter()
            .filter(|(c, _)| c.verdict != Outcome::Reproduced)
            .map(|(c, _)| c.claim)
            .collect();
        let bars = Series::points(
            "1 = pass, 0 = fail",
            cases.iter().enumerate().map(|(i, (c, _))| {
                (
                    (i + 1) as f64,
                    if c.verdict == Outcome::Reproduced {
                        1.0
                    } else {
                        0.0
                    },
                    None,
                )
            }),
        );
        let (metrics, verdicts): (Vec<Case>, Vec<Verdict>) = cases.into_iter().unzip();
        let mut out = StageOutput::new(&serde_json::json!({"cases": metrics, "failed": failed}))?;
        for v in verdicts {
            out = out.verdict(v);
        }
        Ok(out
            .figure(Figure::new(vec![Panel::new("stiff cases S1..S16", "case", "pass").with(bars)]))
            .assume("Runs expected to end in SimError::Collapse (S1-S4 without TC), the hand-placed pairs (S14) and the fast-wall annulus (S15) run inside the analysis on fixed seeds: the pipeline records a failed run as a stage failure and does not cache it, and positions are not in any RunResult.")
            .assume("Overlaps are pairs closer than d (1 - 1e-9) at synchronised snapshots; a transient overlap between snapshots would not be seen.")
            .assume("Memory (S16) is the heap the engine holds (particles, pending events, cell lists and neighbour tables, event tree), recorded in the run; the process's peak resident set adds the observables' buffers and the allocator's slack (`grainflow bench` prints it for the cylinder3d system). Speeds come from the cached run."))
    }
}
