//! `grainflow bench`: collisions per second on fixed systems, the published comparison systems
//! of issue 2 and the thesis's own. Rates are pair collisions (and events) per second of the
//! simulating thread's CPU time over the sampling window, so they hold under load too.

use crate::scenes::{
    self, CollisionModel, Ends, Init, ObserveConfig, OuterWall, RunConfig, RunLength, SceneConfig,
    WallKind,
};
use anyhow::Result;
use clap::Args;
use serde::Serialize;

/// Run the benchmark systems one after the other on one thread.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Print one JSON array instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Multiply every run length (collisions per particle) by this factor.
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Run only the systems whose name contains this text.
    #[arg(long)]
    pub only: Option<String>,
}

#[derive(Serialize)]
struct BenchRow {
    system: &'static str,
    n: usize,
    collisions: u64,
    events: u64,
    cpu_seconds: f64,
    collisions_per_second: f64,
    events_per_second: f64,
    /// Published rate on the same system (collisions/s per core), where known, and what the
    /// same code did here: FSmallenburg/EDMD at 65a9972 built with its own flags (gcc 12
    /// -Ofast -march=native), FCC start, one thread on an idle 2-core AMD EPYC machine of the
    /// kind CI runs on (2026-12-13; Cell variant 2.52e5 at nu = 0.2, Single 3.55e5-3.62e5 at
    /// nu = 0.49, loop time only).
    reference: Option<(&'static str, f64)>,
    peak_rss_mib: f64,
}

fn config(scene: SceneConfig, e_n: f64, init: Init, transient: f64, sample: f64) -> RunConfig {
    RunConfig {
        scene,
        model: CollisionModel {
            e_n,
            tc: 1e-9,
            dr_tol: None,
            init,
        },
        length: RunLength {
            transient_cpp: transient,
            detect_plateau: false,
            max_transient_cpp: transient,
            sample_cpp: sample,
            snapshot_every_cpp: sample / 2.0,
            batches: 2,
        },
        observe: ObserveConfig::default(),
        replica: 0,
    }
}

type System = (&'static str, RunConfig, Option<(&'static str, f64)>);

fn systems(scale: f64) -> Vec<System> {
    let s = |x: f64| x * scale;
    vec![
        (
            "box3d N=108000 nu=0.2 elastic",
            config(
                SceneConfig::Box {
                    dim: 3,
                    n: 108_000,
                    nu: 0.2,
                },
                1.0,
                Init::Random,
                s(2.0),
                s(6.0),
            ),
            Some((
                "Smallenburg EDMD 2022, cell list, published; 2.5e5 measured on this 2-core EPYC",
                3.9e5,
            )),
        ),
        (
            "box3d N=108000 nu=0.49 elastic",
            config(
                SceneConfig::Box {
                    dim: 3,
                    n: 108_000,
                    nu: 0.49,
                },
                1.0,
                Init::Lattice,
                s(4.0),
                s(6.0),
            ),
            Some((
                "Smallenburg EDMD 2022, neighbour list (Single), published; 3.6e5 measured on this 2-core EPYC",
                5.4e5,
            )),
        ),
        (
            "box2d N=100000 nu=0.4 elastic",
            config(
                SceneConfig::Box {
                    dim: 2,
                    n: 100_000,
                    nu: 0.4,
                },
                1.0,
                Init::Random,
                s(2.0),
                s(6.0),
            ),
            Some(("DynamO, quasi-2D", 1.0e5)),
        ),
        (
            "channel2d N=35000 nu=0.01 W=5497.78 beta_w=-0.95",
            config(
                SceneConfig::Channel2d {
                    n: 35_000,
                    width: 5497.78,
                    length: 500.0,
                    beta_w: -0.95,
                    e_w: 1.0,
                    g: 1.0,
                },
                0.9999,
                Init::Random,
                s(2.0),
                s(4.0),
            ),
            None,
        ),
        (
            "annulus2d N=15000 nu=0.4 R=25..100 e_n=0.6",
            config(
                SceneConfig::Annulus2d {
                    n: 15_000,
                    r_in: 25.0,
                    r_out: 100.0,
                    omega_in: 0.1,
                    t_wall: 1.0,
                    outer: OuterWall::Thermal,
                    omega_out: 0.0,
                    inner: WallKind::Thermal,
                },
                0.6,
                Init::Random,
                s(2.0),
                s(4.0),
            ),
            None,
        ),
        (
            "cylinder3d N=365748 nu=0.2 R=50..75 L=100 e_n=0.9",
            config(
                SceneConfig::Cylinder3d {
                    n: 365_748,
                    r_in: 50.0,
                    r_out: 75.0,
                    length: 100.0,
                    omega_in: 0.1,
                    t_wall: 1.0,
                    ends: Ends::Reflecting,
                    quadrant: false,
                    omega_out: 0.0,
                    inner: WallKind::Thermal,
                    outer: WallKind::Thermal,
                },
                0.9,
                Init::Random,
                s(1.0),
                s(2.0),
            ),
            None,
        ),
        (
            "cylinder3d quadrant N=125000 nu=0.26 R=50..75 L=100 elastic",
            config(
                SceneConfig::Cylinder3d {
                    n: 125_000,
                    r_in: 50.0,
                    r_out: 75.0,
                    length: 100.0,
                    omega_in: 0.1,
                    t_wall: 1.0,
                    ends: Ends::Periodic,
                    quadrant: true,
                    omega_out: 0.0,
                    inner: WallKind::Thermal,
                    outer: WallKind::Thermal,
                },
                1.0,
                Init::Random,
                s(1.0),
                s(2.0),
            ),
            None,
        ),
    ]
}

/// Peak resident memory of this process so far, MiB.
fn peak_rss_mib() -> f64 {
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage fills the struct it is given and has no other effect.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) };
    if rc != 0 {
        return f64::NAN;
    }
    usage.ru_maxrss as f64 / 1024.0
}

pub fn main(args: BenchArgs) -> Result<()> {
    let mut rows = Vec::new();
    for (system, cfg, reference) in systems(args.scale) {
        if args.only.as_deref().is_some_and(|o| !system.contains(o)) {
            continue;
        }
        let r = scenes::run(&cfg, 1, &|_| {})?;
        let c = &r.counters;
        let row = BenchRow {
            system,
            n: c.n,
            collisions: c.collisions,
            events: c.events,
            cpu_seconds: c.cpu_seconds,
            collisions_per_second: c.collisions_per_second,
            events_per_second: c.collisions_per_second * c.events as f64
                / c.collisions.max(1) as f64,
            reference,
            peak_rss_mib: peak_rss_mib(),
        };
        if !args.json {
            println!(
                "{:<52} N={:>7}  {:>9.3e} coll/s  {:>9.3e} events/s  {}  peak RSS {:.0} MiB",
                row.system,
                row.n,
                row.collisions_per_second,
                row.events_per_second,
                row.reference
                    .map(|(who, x)| format!("(ref {x:.1e}: {who})"))
                    .unwrap_or_default(),
                row.peak_rss_mib
            );
        }
        rows.push(row);
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    }
    Ok(())
}
