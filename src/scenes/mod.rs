//! Scenes: each assembles only what its geometry needs (streaming, walls, cell grid, probes)
//! and runs the engine under the run driver. [`run`] is the single entry point the pipeline
//! calls.

pub mod checkpoint;
mod config;
mod driver;
mod error;
pub mod final_state;
mod placed;
pub mod placement;

pub use checkpoint::Checkpoints;
pub use config::*;
pub use error::SimError;
pub use final_state::Continuation;

use crate::engine::cells::CellGrid;
use crate::engine::pair::PairRule;
use crate::engine::random::{rng_from_seed, EngineRng};
use crate::engine::streaming::{Free, Gravity};
use crate::engine::walls::{ChannelWalls, NoWalls, RadialWalls, WallRule};
use crate::engine::{Sim, Vect};
use crate::observe::channel::ChannelProbe;
use crate::observe::intervals::IntervalProbe;
use crate::observe::probe::Both;
use crate::observe::radial::RadialProbe;
use crate::observe::result::RunResult;
use crate::observe::virial::VirialProbe;
use crate::observe::wall_exchange::WallExchangeProbe;
use driver::Driver;
use nalgebra::SVector;
use placement::{place, velocities, Region};
use std::f64::consts::PI;

/// Mean number of particles per cell the grid aims at (cells are never narrower than d),
/// measured best in `grainflow bench`: small cells in dense systems (few candidates per
/// prediction), larger ones in dilute flows, where cell crossings dominate the event count.
/// 0.35 puts the 3D benchmark boxes at nu = 0.2 at width-1 cells, 5 % faster than 0.5
/// (3.16e5 -> 3.32e5 collisions/s); 2D boxes at nu = 0.1 and 0.25 measured the same within
/// 4 % either way.
fn cell_occupancy(nu: f64) -> f64 {
    if nu < 0.05 {
        2.0
    } else {
        0.35
    }
}

/// Run one simulation to completion. Deterministic: the same `(cfg, seed)` gives the same
/// result bit for bit. `progress` receives the completed fraction in [0, 1].
pub fn run(
    cfg: &RunConfig,
    seed: u64,
    progress: &(dyn Fn(f64) + Sync),
) -> Result<RunResult, SimError> {
    run_checkpointed(cfg, seed, progress, None)
}

/// [`run`], writing checkpoints as `checkpoints` says and continuing from the newest readable
/// one it finds. The result is the same bit for bit with or without checkpoints, and whether
/// or not the run was resumed.
pub fn run_checkpointed(
    cfg: &RunConfig,
    seed: u64,
    progress: &(dyn Fn(f64) + Sync),
    checkpoints: Option<Checkpoints<'_>>,
) -> Result<RunResult, SimError> {
    run_continued(cfg, seed, progress, checkpoints, Continuation::default())
}

/// [`run_checkpointed`], sampling `continuation.extensions` further windows after the run's
/// own (each of its length and batch count, merged into one result), starting from the final
/// state `continuation.start` when given and keeping the final state at `continuation.keep`.
/// The result is the same bit for bit whether the windows are run at once or continued from
/// a final state, with or without checkpoints.
pub fn run_continued(
    cfg: &RunConfig,
    seed: u64,
    progress: &(dyn Fn(f64) + Sync),
    checkpoints: Option<Checkpoints<'_>>,
    continuation: Continuation<'_>,
) -> Result<RunResult, SimError> {
    cfg.validate()?;
    if continuation.extensions > 0 && matches!(cfg.scene, SceneConfig::Placed2d { .. }) {
        return Err(SimError::invalid(
            "extensions",
            continuation.extensions,
            "0 for a placed2d scene (it has no sampling window to continue)",
        ));
    }
    let mut rng = rng_from_seed(seed);
    let rule = PairRule {
        e_n: cfg.model.e_n,
        tc: cfg.model.tc,
        dr_tol: cfg.model.dr_tol,
    };
    let conservative = cfg.model.e_n == 1.0 && matches!(cfg.scene, SceneConfig::Box { .. });
    let driver = Driver {
        cfg,
        seed,
        progress,
        conservative,
        checkpoints,
        continuation,
    };
    let nb = cfg.length.batches;
    let intervals = cfg
        .observe
        .collision_intervals
        .then(|| IntervalProbe::new(cfg.scene.n(), nb));
    let nu = cfg.scene.nu_av();
    match cfg.scene {
        SceneConfig::Box { dim: 2, n, .. } => {
            let sim = periodic_box::<2>(n, nu, cfg.model.init, rule, &mut rng)?;
            driver.run(sim, Both(VirialProbe::new(n, nb), intervals))
        }
        SceneConfig::Box { n, .. } => {
            let sim = periodic_box::<3>(n, nu, cfg.model.init, rule, &mut rng)?;
            driver.run(sim, Both(VirialProbe::new(n, nb), intervals))
        }
        SceneConfig::Channel2d {
            n,
            width,
            length,
            beta_w,
            e_w,
            g,
        } => {
            let walls = ChannelWalls {
                y_contact: 0.5 * width - 0.5,
                beta_w,
                e_w,
            };
            let channel = Channel {
                n,
                width,
                length,
                g,
                walls,
            };
            run_channel(&driver, channel, rule, rng, intervals)
        }
        SceneConfig::Annulus2d {
            n,
            r_in,
            r_out,
            omega_in,
            t_wall,
            outer,
            omega_out,
            inner,
        } => {
            let walls = radial_walls(
                (r_in, r_out),
                (omega_in, omega_out),
                t_wall,
                (inner, outer),
                None,
            );
            let (b, a) = (walls.b, walls.a);
            let lo = SVector::<f64, 2>::new(-b, -b);
            let len = SVector::<f64, 2>::new(2.0 * b, 2.0 * b);
            let inside = move |p: &Vect<2>| (a * a..=b * b).contains(&(p[0] * p[0] + p[1] * p[1]));
            let region = Region {
                lo,
                len,
                periodic: [false, false],
                inside: &inside,
            };
            let r = place(n, nu, cfg.model.init, &region, &mut rng)?;
            let v = velocities::<2>(n, t_wall, false, &mut rng);
            let cells = grid(lo, len, [false, false], n, PI * (b * b - a * a));
            let radial = cfg
                .observe
                .radial_bins
                .map(|bins| RadialProbe::<2>::new(n, r_in, r_out, bins, 1, 0.0, nb));
            driver.run(
                Sim::new(r, v, cells, Free, walls, rule, rng),
                Both(Both(radial, intervals), WallExchangeProbe::new(nb)),
            )
        }
        SceneConfig::Cylinder3d {
            n,
            r_in,
            r_out,
            length,
            omega_in,
            t_wall,
            ends,
            quadrant,
            omega_out,
            inner,
            outer,
        } => {
            let reflecting = ends == Ends::Reflecting;
            let ends_planes = reflecting.then_some((0.5, length - 0.5));
            let walls = radial_walls(
                (r_in, r_out),
                (omega_in, omega_out),
                t_wall,
                (inner, outer),
                ends_planes,
            );
            let (b, a) = (walls.b, walls.a);
            let (z0, lz) = if reflecting {
                (0.5, length - 1.0)
            } else {
                (0.0, length)
            };
            // The quadrant's centres start half a diameter from both seams, so no particle
            // overlaps another's rotated image.
            let (xy0, side, sector, margin) = if quadrant {
                (0.0, b, 0.25, 0.5)
            } else {
                (-b, 2.0 * b, 1.0, f64::NEG_INFINITY)
            };
            let lo = SVector::<f64, 3>::new(xy0, xy0, z0);
            let len = SVector::<f64, 3>::new(side, side, lz);
            let periodic = [false, false, !reflecting];
            let inside = move |p: &Vect<3>| {
                p[0] >= margin
                    && p[1] >= margin
                    && (a * a..=b * b).contains(&(p[0] * p[0] + p[1] * p[1]))
            };
            let region = Region {
                lo,
                len,
                periodic,
                inside: &inside,
            };
            let r = place(n, nu, cfg.model.init, &region, &mut rng)?;
            let v = velocities::<3>(n, t_wall, false, &mut rng);
            let mut cells = grid(lo, len, periodic, n, sector * PI * (b * b - a * a) * lz);
            if quadrant {
                cells = cells.into_quadrant();
            }
            let radial = cfg.observe.radial_bins.map(|bins| {
                RadialProbe::<3>::new(
                    n,
                    r_in,
                    r_out,
                    bins,
                    cfg.observe.axial_bins.unwrap_or(1),
                    length,
                    nb,
                )
                .with_sector(sector)
            });
            driver.run(
                Sim::new(r, v, cells, Free, walls, rule, rng),
                Both(Both(radial, intervals), WallExchangeProbe::new(nb)),
            )
        }
        SceneConfig::Placed2d {
            side,
            ref r,
            ref v,
            t_end,
            checks,
        } => placed::run(side, r, v, t_end, checks, rule, rng),
    }
}

/// A channel scene's geometry, drive and walls.
struct Channel {
    n: usize,
    width: f64,
    length: f64,
    g: f64,
    walls: ChannelWalls,
}

/// The channel scene (2.1)-(2.6): flat walls at y = +-(W - 1)/2 with the roughness rule
/// beta_w, periodic along the flow, under gravity g along x (or none).
fn run_channel(
    driver: &Driver<'_>,
    channel: Channel,
    rule: PairRule,
    mut rng: EngineRng,
    intervals: Option<IntervalProbe>,
) -> Result<RunResult, SimError> {
    let cfg = driver.cfg;
    let Channel {
        n,
        width,
        length,
        g,
        walls,
    } = channel;
    let yc = walls.y_contact;
    let lo = SVector::<f64, 2>::new(0.0, -yc);
    let len = SVector::<f64, 2>::new(length, 2.0 * yc);
    let region = Region {
        lo,
        len,
        periodic: [true, false],
        inside: &|_| true,
    };
    let r = place(n, cfg.scene.nu_av(), cfg.model.init, &region, &mut rng)?;
    // Start at the flow's temperature scale g W (2.12)-(2.14), near the steady state, rather
    // than at an arbitrary unit temperature far below it.
    let v = velocities::<2>(n, (g * width).max(1.0), false, &mut rng);
    let cells = grid(lo, len, [true, false], n, length * width);
    let probe = Both(
        ChannelProbe::new(
            n,
            cfg.observe.channel_bins,
            cfg.observe.spectrum,
            width,
            length,
            cfg.length.batches,
        ),
        intervals,
    );
    if g > 0.0 {
        driver.run(
            Sim::new(r, v, cells, Gravity { g }, walls, rule, rng),
            probe,
        )
    } else {
        driver.run(Sim::new(r, v, cells, Free, walls, rule, rng), probe)
    }
}

/// The annulus's or cylinder's radial walls: radii (R_i, R_o), angular speeds (inner, outer),
/// wall temperature, the kinds of (inner, outer) wall, and the contact planes of reflecting
/// ends.
fn radial_walls(
    (r_in, r_out): (f64, f64),
    (omega_in, omega_out): (f64, f64),
    t_wall: f64,
    (inner, outer): (WallKind, WallKind),
    ends: Option<(f64, f64)>,
) -> RadialWalls {
    let rule = |kind| match kind {
        WallKind::Thermal => WallRule::Thermal,
        WallKind::Specular => WallRule::Specular,
        WallKind::Rough(beta_w) => WallRule::Rough { beta_w },
    };
    RadialWalls {
        r_in,
        r_out,
        a: r_in + 0.5,
        b: r_out - 0.5,
        omega_in,
        omega_out,
        t_wall,
        inner: rule(inner),
        outer: rule(outer),
        ends,
    }
}

/// A cell grid over the centres' region sized for [`cell_occupancy`] particles per cell,
/// `volume` being the region the particles actually fill.
fn grid<const D: usize>(
    lo: Vect<D>,
    len: Vect<D>,
    periodic: [bool; D],
    n: usize,
    volume: f64,
) -> CellGrid<D> {
    let density = n as f64 / volume;
    let nu = density * if D == 2 { PI / 4.0 } else { PI / 6.0 };
    let target = (cell_occupancy(nu) / density).powf(1.0 / D as f64);
    CellGrid::new(lo, len, periodic, target, 1.0, n)
}

/// Packing fraction from which 3D boxes predict through neighbour lists instead of cells,
/// and the lists' shell width, both measured in `grainflow bench` and `grainflow sim box`
/// (N = 5e4-1.08e5, lattice start): at nu = 0.35 lists run 0.78x the cells' rate, at 0.42
/// 1.08x, at 0.49 1.25-1.33x; shells of 0.1-1.0 gave 1.8e5-3.6e5 collisions/s at nu = 0.49,
/// best at 0.6. In 2D the lists lost at every shell tried (0.1-1.0, nu = 0.4).
///
/// Re-measured at 6.5e5 collisions/s (2026-12-14). In the benchmark's 10 collisions per
/// particle after an FCC start, wider shells ran faster: 6.9e5 at 0.947. Past 0.98 the rate
/// fell to 4.5e5, because the lists then reach the lattice's third shell at 1.988 and their
/// mean length jumps from 18 to 42. Over a run 8 times longer, the lattice melts. The lists at
/// 0.947 then grow to 22 entries, and that shell runs at 5.4e5 against 6.4e5 at 0.6. The wider
/// shell's gain belongs to the unmelted lattice, so 0.6 stays. Next to it, with the cells
/// at their narrowest, 0.55 ran 6.4e5 and 0.65 6.4e5 against 6.7e5 at 0.6 (same code, two
/// runs each). Part of that is the lattice too: the FCC lattice at nu = 0.49 has its second
/// neighbour shell at 1.623, just beyond a reach of 1.6, so the unmelted lists hold the 12
/// nearest neighbours and little else, while 0.65 takes in 6 more.
const LIST_MIN_NU: f64 = 0.4;
const LIST_SHELL: f64 = 0.6;

/// The periodic validation box: side from the packing fraction, zero total momentum; dense
/// 3D boxes predict through neighbour lists. The `box` scene, and the criterion bench.
pub fn periodic_box<const D: usize>(
    n: usize,
    nu: f64,
    init: Init,
    rule: PairRule,
    rng: &mut EngineRng,
) -> Result<Sim<D, Free, NoWalls>, SimError> {
    let v1 = if D == 2 { PI / 4.0 } else { PI / 6.0 };
    let side = (n as f64 * v1 / nu).powf(1.0 / D as f64);
    if side < 5.0 {
        return Err(SimError::invalid(
            "n",
            n,
            "enough particles for a box side of 5 diameters or more (five cells per period)",
        ));
    }
    let lo = Vect::<D>::zeros();
    let len = Vect::<D>::repeat(side);
    let periodic = [true; D];
    let region = Region {
        lo,
        len,
        periodic,
        inside: &|_| true,
    };
    let r = place(n, nu, init, &region, rng)?;
    let v = velocities::<D>(n, 1.0, true, rng);
    let cells = grid(lo, len, periodic, n, side.powi(D as i32));
    let sim = Sim::new(r, v, cells, Free, NoWalls, rule, rng.clone());
    Ok(if D == 3 && nu >= LIST_MIN_NU {
        sim.with_neighbour_lists(LIST_SHELL)
    } else {
        sim
    })
}
