//! Stage `stiff` (not in the thesis): numerical stability of the engine on stiff and extreme
//! cases. Each case is a validation claim: `reproduced` = pass, `not reproduced` = fail, with
//! its numbers.
//!
//! Every case is a cached run found by its key (`case = "S5"`), judged from its result:
//! * the runs without the TC-rule that must collapse (S1-S4) record the collapse as their
//!   outcome ([`ObserveConfig::collapse`]) instead of failing;
//! * the hand-placed pairs (S14) are `placed2d` runs, which check the closest pair distance
//!   at synchronised times and keep the final velocities;
//! * the fast thermal wall (S15) is an annulus2d run whose snapshots count centres found
//!   outside the walls ([`crate::observe::result::Counters::outside_walls`]).
//!
//! All are small and deterministic except the speed numbers (S9, S16), which are timing
//! diagnostics in the verdict details and the runs' timing sidecars only: no verdict and no
//! deciding number rests on them, so the verdict file is the same on every machine. Memory
//! (S16) is the engine's heap footprint recorded in the cached run (deterministic).

use std::f64::consts::PI;

use anyhow::Result;
use serde::{Deserialize, Serialize};

use crate::analysis::{key, Key, Keyed, RunSet};
use crate::pipeline::{Profile, Run};
use crate::plot::{Figure, Panel, Series};
use crate::scenes::{
    CollisionModel, Ends, Init, ObserveConfig, OuterWall, RunConfig, RunLength, SceneConfig,
    WallKind,
};
use crate::thesis::ch2::channel::{channel_run_exact, ChannelCommon};
use crate::thesis::{fmt_sig, ClaimSpec, Estimate, Outcome, Scene, Stage, StageOutput, Verdict};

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
        replica: 0,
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
        omega_out: 0.0,
        inner: WallKind::Thermal,
        outer: WallKind::Thermal,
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
                omega_out: 0.0,
                inner: WallKind::Thermal,
            },
            model: model(0.6, 1e-9, dr_tol, Init::Lattice),
            length: length(0.0, self.dense_cpp, 20.0, 4),
            observe: ObserveConfig::default(),
            replica: 0,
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
            replica: 0,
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

/// A hand-placed round-off case of S14: disks, velocities, tolerance, how long to follow
/// them, and the pair collisions it must show.
struct PlacedCase {
    name: &'static str,
    r: Vec<[f64; 2]>,
    v: Vec<[f64; 2]>,
    dr_tol: Option<f64>,
    t_end: f64,
    collisions: u64,
}

/// Side of the square the S14 pairs sit in.
const PLACED_SIDE: f64 = 12.0;
/// Synchronised checks of the closest approach in each S14 run.
const PLACED_CHECKS: usize = 200;
/// An approaching pair left overlapping by round-off: separation 1 - 1e-14.
const ROUND_OFF: f64 = 1e-14;

/// The S14 cases. The strict one (the thesis's check (3.32) with dr_tol = 0 on the
/// round-off pair) is reported, not judged: it shows why the default has no tolerance.
fn placed_cases() -> Vec<PlacedCase> {
    let case = |name, r, v, dr_tol, t_end, collisions| PlacedCase {
        name,
        r,
        v,
        dr_tol,
        t_end,
        collisions,
    };
    let touching = vec![[5.0, 6.0], [6.0 - ROUND_OFF, 6.0]];
    let closing = vec![[0.5, 0.0], [-0.5, 0.0]];
    vec![
        // Grazing hit and grazing miss: impact parameter 1 -+ 1e-12 d.
        case(
            "grazing hit",
            vec![[3.0, 6.0], [6.0, 6.0 + 1.0 - 1e-12]],
            vec![[1.0, 0.0], [-1.0, 0.0]],
            None,
            3.0,
            1,
        ),
        case(
            "grazing miss",
            vec![[3.0, 6.0], [6.0, 6.0 + 1.0 + 1e-12]],
            vec![[1.0, 0.0], [-1.0, 0.0]],
            None,
            3.0,
            0,
        ),
        case(
            "round-off overlap, approaching",
            touching.clone(),
            closing.clone(),
            None,
            2.0,
            1,
        ),
        case(
            "touching, receding",
            vec![[5.0, 6.0], [6.0, 6.0]],
            vec![[-0.5, 0.0], [0.5, 0.0]],
            None,
            2.0,
            0,
        ),
        // Newton's cradle: A hits the touching pair B-C; B passes the momentum on at once.
        case(
            "Newton's cradle",
            vec![[2.0, 6.0], [4.0, 6.0], [5.0, 6.0]],
            vec![[1.0, 0.0], [0.0, 0.0], [0.0, 0.0]],
            None,
            2.0,
            2,
        ),
        case(
            "round-off pair with dr_tol = 0 (thesis check)",
            touching,
            closing,
            Some(0.0),
            0.5,
            0,
        ),
    ]
}

/// The case the S14 verdict reports without judging.
const STRICT: &str = "round-off pair with dr_tol = 0 (thesis check)";

impl PlacedCase {
    fn config(&self) -> RunConfig {
        RunConfig {
            scene: SceneConfig::Placed2d {
                side: PLACED_SIDE,
                r: self.r.clone(),
                v: self.v.clone(),
                t_end: self.t_end,
                checks: PLACED_CHECKS,
            },
            model: model(1.0, 0.0, self.dr_tol, Init::Random),
            length: RunLength::NONE,
            observe: ObserveConfig::default(),
            replica: 0,
        }
    }

    /// Whether the run shows what the case requires (exact collision count, closest approach
    /// never below d (1 - 1e-9) beyond round-off, and the case's final velocities), with the
    /// line the verdict details show.
    fn judge(&self, run: &Run) -> (bool, String) {
        let c = run.result.counters.collisions;
        let (closest, v) = run
            .result
            .placed
            .as_ref()
            .map_or((f64::NAN, Vec::new()), |p| {
                (p.closest_approach, p.v_final.clone())
            });
        let text = format!(
            "{}: {c} collisions (expected {}), closest approach {closest:.15}",
            self.name, self.collisions
        );
        let ok = match self.name {
            "grazing hit" | "grazing miss" => c == self.collisions && closest >= 1.0 - 1e-9,
            "round-off overlap, approaching" => {
                c == 1 && closest >= 1.0 - 1e-13 && v.first().is_some_and(|u| u[0] < 0.0)
            }
            "touching, receding" => c == 0 && closest >= 1.0 - 1e-15,
            "Newton's cradle" => {
                let at_rest = |u: &[f64; 2]| u[0].hypot(u[1]) < 1e-12;
                let passed = v.len() == 3
                    && at_rest(&v[0])
                    && at_rest(&v[1])
                    && (v[2][0] - 1.0).abs() < 1e-12;
                c == 2 && passed && closest >= 1.0 - 1e-12
            }
            _ => true,
        };
        (ok, text)
    }
}

impl Params {
    /// The same run without the TC-rule, recording the collapse it is expected to end in.
    fn without_tc(&self, with_tc: RunConfig) -> RunConfig {
        let mut cfg = with_tc;
        cfg.model.tc = 0.0;
        cfg.observe.collapse = true;
        cfg
    }

    /// S15: an annulus whose thermal inner wall moves at 50 thermal speeds, followed for 40
    /// snapshots of 50 collisions per particle.
    fn fast_wall(&self) -> RunConfig {
        let r_in = FAST_WALL_R.0;
        RunConfig {
            scene: SceneConfig::Annulus2d {
                n: FAST_WALL_N,
                r_in,
                r_out: FAST_WALL_R.1,
                omega_in: FAST_WALL / r_in,
                t_wall: 1.0,
                outer: OuterWall::Thermal,
                omega_out: 0.0,
                inner: WallKind::Thermal,
            },
            model: model(0.9, 1e-9, None, Init::Random),
            length: length(0.0, 2000.0, 40.0, 4),
            observe: ObserveConfig {
                series: true,
                ..Default::default()
            },
            replica: 0,
        }
    }
}

/// Radii (R_i, R_o) and particles of the fast-wall annulus.
const FAST_WALL_R: (f64, f64) = (10.0, 20.0);
const FAST_WALL_N: usize = 300;

/// A case's key.
fn case(id: &str) -> Key {
    key!(case = id)
}

impl Stage for Stiff {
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

    fn runs(&self, p: &Params) -> Result<RunSet> {
        let mut set = RunSet::new();
        let collapse = [
            ("S1", p.collapse_box(0.2, 1e-9)),
            ("S2", p.collapse_box(0.1, 1e-9)),
            ("S3", p.collapse_channel(0.2, 1e-9)),
            ("S4", p.collapse_channel(0.1, 1e-9)),
        ];
        for (id, cfg) in collapse {
            set.push(case(id).with("tc", "off"), p.without_tc(cfg.clone()));
            set.push(case(id).with("tc", "on"), cfg);
        }
        set.push(case("S5"), p.annulus(None));
        set.push(case("S6").with("dr_tol", 0.0), p.annulus(Some(0.0)));
        set.push(case("S6").with("dr_tol", 1e-8), p.annulus(Some(1e-8)));
        let dense = box_run(
            2,
            p.dense_box_n,
            0.7,
            model(0.6, 1e-9, None, Init::Lattice),
            length(0.0, p.dense_cpp, 20.0, 4),
        );
        set.push(case("S7"), dense);
        set.push(case("S8"), p.narrow());
        set.push(case("S9"), p.wide());
        set.push(case("S10"), p.slow());
        set.push(case("S11"), p.elastic(2));
        set.push(case("S12"), p.elastic(3));
        set.push(case("S13"), p.long());
        for c in placed_cases() {
            set.push(case("S14").with("pair", c.name), c.config());
        }
        set.push(case("S15"), p.fast_wall());
        set.push(case("S16"), p.big());
        Ok(set)
    }

    fn analyse(&self, p: &Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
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
        let one = |id: &str| runs.one(&case(id));
        let counters = |r: &Run| r.result.counters.clone();

        // S1-S4: collapse with and without the TC-rule.
        for claim in ["S1", "S2", "S3", "S4"] {
            let no_tc = runs.one(&case(claim).with("tc", "off"))?;
            let with_tc = runs.one(&case(claim).with("tc", "on"))?;
            let n = counters(no_tc);
            let (ok_no, text_no) = match &no_tc.result.collapse {
                Some(c) => (
                    true,
                    format!(
                        "without TC: collapse detected at t = {:.3e} after {} collisions",
                        c.time, c.collisions
                    ),
                ),
                None => (
                    n.min_collision_interval > 1e-12 && n.overlaps == 0,
                    format!(
                        "without TC: completed ({} collisions, min interval {:.2e}, {} overlaps)",
                        n.collisions, n.min_collision_interval, n.overlaps
                    ),
                ),
            };
            let c = counters(with_tc);
            let ok_tc = c.overlaps == 0 && with_tc.result.temperature.is_finite();
            push(
                claim,
                ok_no && ok_tc,
                "TC activations in the run with the TC-rule",
                c.tc_activations as f64,
                "without TC: the run ends in a detected collapse (or completes cleanly); with TC (t_c = 1e-9): completes, zero overlaps, finite T",
                format!(
                    "{text_no}; with TC: {} collisions, {} TC activations, min interval {:.2e}, {} overlaps, T = {}",
                    c.collisions, c.tc_activations, c.min_collision_interval, c.overlaps, fmt_sig(with_tc.result.temperature, 3)
                ),
                serde_json::json!({
                    "without_tc": {"collapse": no_tc.result.collapse.is_some(), "overlaps": n.overlaps},
                    "tc_activations_positive": c.tc_activations > 0,
                    "overlaps": c.overlaps,
                }),
            );
        }

        // S5-S7: dense packings.
        let d0 = counters(one("S5")?);
        let d_strict = counters(runs.one(&case("S6").with("dr_tol", 0.0))?);
        let d_tol = counters(runs.one(&case("S6").with("dr_tol", 1e-8))?);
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
        let dense = one("S7")?;
        let db = counters(dense);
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
                fmt_sig(dense.result.temperature_final, 3)
            ),
            serde_json::json!({"overlaps": db.overlaps}),
        );

        // S8-S10: Kn extremes and slow approach.
        let narrow = one("S8")?;
        let nr = counters(narrow);
        let ok8 =
            nr.overlaps == 0 && nr.outside_walls == 0 && narrow.result.temperature.is_finite();
        push(
            "S8",
            ok8,
            "wall collisions per pair collision",
            nr.wall_collisions as f64 / nr.collisions.max(1) as f64,
            "completes, zero overlaps, no centre outside the walls, finite T",
            format!(
                "{} pair and {} wall collisions, {} centres outside the walls, T = {}",
                nr.collisions,
                nr.wall_collisions,
                nr.outside_walls,
                fmt_sig(narrow.result.temperature, 3)
            ),
            serde_json::json!({"overlaps": nr.overlaps, "outside_walls": nr.outside_walls, "mostly_walls": nr.wall_collisions > nr.collisions}),
        );
        let wide = one("S9")?;
        let wd = counters(wide);
        let plateau9 = wide.result.transient.plateau_reached;
        push("S9", wd.overlaps == 0 && wd.outside_walls == 0 && wide.result.temperature.is_finite(), "overlaps plus centres outside the walls", (wd.overlaps + wd.outside_walls) as f64,
            "completes, zero overlaps, no centre outside the walls, finite T; plateau flag reported (a few cpp cannot be a steady state); the speed is a timing diagnostic, not judged (revised 2026-12-23 after review: a rate differs between machines, so it cannot be a verdict's deciding number)",
            format!("N = {}, {} collisions, plateau reached: {plateau9} after {} cpp; timing diagnostic (run's timing sidecar): {:.1} CPU s, {} collisions per CPU second", wd.n, wd.collisions, fmt_sig(wide.result.transient.cpp, 3), wd.cpu_seconds, fmt_sig(wd.collisions_per_second, 3)),
            serde_json::json!({"overlaps": wd.overlaps, "outside_walls": wd.outside_walls, "plateau_reached": plateau9}));
        let sl = &one("S10")?.result.transient;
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
        for claim in ["S11", "S12"] {
            let run = one(claim)?;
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
        let long = one("S13")?;
        let lr = counters(long);
        let drift = long.result.energy_drift.unwrap_or(f64::NAN);
        push("S13", lr.sim_time > p.long_time && drift < DRIFT_LIMIT && lr.overlaps == 0, "final simulated time", lr.sim_time,
            "sim_time > long_time, drift < 1e-10, zero overlaps (the clock is rebased at every snapshot)",
            format!("t = {:.3e}, {} collisions, drift {drift:.2e}, {} overlaps", lr.sim_time, lr.collisions, lr.overlaps),
            serde_json::json!({"past_long_time": lr.sim_time > p.long_time, "drift_ok": drift < DRIFT_LIMIT, "overlaps": lr.overlaps}));

        // S14: hand-placed pairs.
        let (mut ok14, mut passed, mut lines, mut strict) = (true, 0, Vec::new(), String::new());
        for c in placed_cases() {
            let run = runs.one(&case("S14").with("pair", c.name))?;
            let (ok, text) = c.judge(run);
            if c.name == STRICT {
                strict = format!("{text} (passes through: why the default has no tolerance)");
                continue;
            }
            ok14 &= ok;
            passed += ok as usize;
            lines.push(format!("{text} [{}]", if ok { "ok" } else { "FAIL" }));
        }
        let judged = lines.len();
        lines.push(strict);
        push(
            "S14",
            ok14,
            "cases passed",
            passed as f64,
            "exact collision counts, closest approach >= d (1 - 1e-9) at 200 checks, exact momentum transfer",
            lines.join("; "),
            serde_json::json!({"cases": judged, "passed": passed}),
        );

        // S15: fast thermal inner wall.
        let fast = one("S15")?;
        let fw = counters(fast);
        let t_max = fast.result.series.as_ref().map_or(f64::NAN, |s| {
            s.temperature.iter().copied().fold(f64::NAN, f64::max)
        });
        push("S15", fw.overlaps == 0 && fw.outside_walls == 0 && t_max.is_finite(), "particles found outside the walls", fw.outside_walls as f64,
            "zero overlaps, zero centres outside [R_i + d/2, R_o - d/2], finite T, at every snapshot",
            format!("annulus R_i = {}, R_o = {}, N = {FAST_WALL_N}, e_n = 0.9, omega R_i = {FAST_WALL} sqrt(T_w): {} pair and {} wall collisions, {} overlaps, max T = {}",
                FAST_WALL_R.0, FAST_WALL_R.1, fw.collisions, fw.wall_collisions, fw.overlaps, fmt_sig(t_max, 3)),
            serde_json::json!({"overlaps": fw.overlaps, "outside": fw.outside_walls, "t_finite": t_max.is_finite()}));

        // S16: the largest system.
        let big = counters(one("S16")?);
        let n_big = big.n;
        let per_particle = big.engine_bytes as f64 / n_big as f64;
        let mem_ok = per_particle * BIG_N <= BIG_MEMORY_LIMIT;
        push("S16", big.overlaps == 0 && mem_ok, "engine heap per particle, bytes", per_particle.round(),
            "completes with zero overlaps; engine heap per particle x 365748 below 2 GiB (the thesis-size system fits in memory); the speed is a timing diagnostic, not judged (revised 2026-12-23 after review: a rate differs between machines, so it cannot be a verdict's deciding number)",
            format!("N = {n_big}: {} collisions, {} overlaps; engine heap {:.1} MiB ({:.0} B per particle, {:.2} GiB at N = 365748); timing diagnostic (run's timing sidecar): {:.1} CPU s, {} collisions per CPU second",
                big.collisions, big.overlaps, big.engine_bytes as f64 / 1048576.0, per_particle,
                per_particle * BIG_N / 1073741824.0, big.cpu_seconds, fmt_sig(big.collisions_per_second, 3)),
            serde_json::json!({"n": n_big, "overlaps": big.overlaps, "engine_bytes_per_particle": per_particle.round(), "memory_ok": mem_ok}));

        let failed: Vec<&str> = cases
            .iter()
            .filter(|(c, _)| c.verdict != Outcome::Reproduced)
            .map(|(c, _)| c.claim)
            .collect();
        let bars = Series::points(
            "1 = pass, 0 = fail",
            cases.iter().enumerate().map(|(i, (c, _))| {
                let pass = c.verdict == Outcome::Reproduced;
                ((i + 1) as f64, if pass { 1.0 } else { 0.0 }, None)
            }),
        );
        let (metrics, verdicts): (Vec<Case>, Vec<Verdict>) = cases.into_iter().unzip();
        let mut out = StageOutput::new(&serde_json::json!({"cases": metrics, "failed": failed}))?;
        for v in verdicts {
            out = out.verdict(v);
        }
        Ok(out
            .figure(Figure::new(vec![Panel::new("stiff cases S1..S16", "case", "pass").with(bars)]))
            .assume("Every case is a cached run with a seed from its configuration: the runs without the TC-rule (S1-S4) record a detected collapse as their outcome; the hand-placed pairs (S14) are placed2d runs in a periodic square of side 12 with 200 synchronised checks of the closest pair distance.")
            .assume("Overlaps are pairs closer than d (1 - 1e-9), and centres outside the walls those beyond a contact surface by more than 1e-9 d, both at synchronised snapshots; a transient overlap between snapshots would not be seen.")
            .assume("Memory (S16) is the heap the engine holds (particles, pending events, cell lists and neighbour tables, event tree), recorded in the run; the process's peak resident set adds the observables' buffers and the allocator's slack (`grainflow bench` prints it for the cylinder3d system). Speeds come from the cached run."))
    }
}
