//! The run driver: warm-up, a transient with optional E(t) plateau detection, then a sampling
//! window of equally spaced snapshots split into batches. At each snapshot every particle is
//! brought to the same time and the clock is rebased.
//!
//! With [`Checkpoints`], the driver saves the engine, the probe and its own state at
//! snapshots where the engine has just re-sorted its particles (every 4 collisions per
//! particle, see [`Sim::resorted_now`]), once `every_cpp` collisions per particle have
//! passed since the previous checkpoint, and a run that finds a checkpoint continues from
//! the newest readable one. Checkpoints change nothing in the trajectory: a run resumed from
//! any of them ends with the same result, bit for bit, as one never interrupted.

use serde::{Deserialize, Serialize};

use super::checkpoint::{self, Checkpoints};
use super::{RunConfig, SimError};
use crate::engine::cells::CellGrid;
use crate::engine::clock::thread_cpu_seconds;
use crate::engine::sim::EngineState;
use crate::engine::sim::Stop;
use crate::engine::streaming::Streaming;
use crate::engine::walls::Walls;
use crate::engine::{Sim, Vect};
use crate::observe::probe::Probe;
use crate::observe::result::{
    CentreOfMass, CollapseRecord, Counters, Frames, RunResult, Series, Transient,
};
use crate::observe::{energy_per_particle, temperature};

/// Whether the E(t) series has reached a plateau: the means of the two halves of its last
/// half agree within 3 standard errors or 1 %.
fn plateau(energy: &[f64]) -> bool {
    let m = energy.len();
    if m < 16 {
        return false;
    }
    let tail = &energy[m / 2..];
    let (a, b) = tail.split_at(tail.len() / 2);
    let stats = |x: &[f64]| {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (x.len() - 1).max(1) as f64;
        (mean, var)
    };
    let ((ma, va), (mb, vb)) = (stats(a), stats(b));
    // Snapshots are correlated; treat each half as ~4 independent blocks.
    let se = ((va + vb) / 4.0).sqrt();
    (ma - mb).abs() <= (3.0 * se).max(0.01 * 0.5 * (ma + mb).abs())
}

/// Target cell widths over the same region as `old` with cells of the same volume, in
/// proportion to the mean speeds `speed` along each axis.
fn shaped_widths<const D: usize>(old: &CellGrid<D>, speed: Vect<D>) -> Vect<D> {
    let cell_volume: f64 = old.width.iter().product();
    let mean = speed.iter().map(|s| s.max(1e-12).ln()).sum::<f64>() / D as f64;
    let scale = (cell_volume.ln() / D as f64 - mean).exp();
    speed.map(|s| s.max(1e-12) * scale)
}

/// Re-shape the cells when the motion has changed enough for it to matter (any width off by
/// more than 30 %); the system must be synchronised. The new grid is built only then, and
/// the target widths it was built for are returned (a checkpoint rebuilds the grid from them).
fn reshape_cells<const D: usize, S: Streaming<D>, W: Walls<D>>(
    sim: &mut Sim<D, S, W>,
    n: usize,
) -> Option<Vect<D>> {
    if sim.uses_lists() {
        return None;
    }
    let target = shaped_widths(&sim.cells, sim.mean_abs_velocity());
    let widths = sim.cells.reshaped_widths(target);
    let off = (0..D).any(|a| {
        let ratio = widths[a] / sim.cells.width[a];
        !(1.0 / 1.3..=1.3).contains(&ratio)
    });
    off.then(|| {
        let grid = sim.cells.reshaped(target, n);
        sim.regrid(grid);
        target
    })
}

/// The sampling window ends early once it has made this many times its planned collisions
/// (sample_cpp x N). Its length in time is set from the collision rate at the end of the
/// transient; a rate that then grows several-fold (dissipative clustering: up to 150-fold in
/// chapter 4's e_n = 0.6 annuli) would multiply the run's cost, and marks a state that is not
/// steady, so such a run is cut short and recorded as unsteady. A steady run ends by time, as
/// planned, long before this.
pub const WINDOW_OVERRUN: f64 = 2.0;

/// Where a run stands: in the transient, running towards `target` collisions per particle,
/// or in the sampling window before snapshot `next`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
enum Phase {
    Transient { target: f64 },
    Sampling { next: usize },
}

/// Everything the driver carries from one snapshot to the next (after the warm-up), so that a
/// checkpoint holds it whole.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound = "")]
struct RunState<const D: usize> {
    phase: Phase,
    /// Energy per particle at the start, for the drift check.
    e0: f64,
    /// Time between snapshots.
    dt_snap: f64,
    series: Series,
    overlaps: u64,
    outside: u64,
    overlapped: Vec<bool>,
    frames: Option<Frames>,
    /// The centre-of-mass series (4.3)-(4.4), when the run asks for it.
    #[serde(default)]
    centre_of_mass: Option<CentreOfMass>,
    transient: Transient,
    /// Snapshots in the sampling window (0 until it starts).
    snapshots: usize,
    /// Batch of the latest sampling snapshot.
    #[serde(default)]
    batch: usize,
    t_sample0: f64,
    c_sample0: u64,
    e_sample0: f64,
    t_sum: f64,
    sampled: usize,
    /// CPU seconds of the sampling loop and of the whole run in earlier sessions (timing only).
    cpu_loop: f64,
    cpu_before: f64,
    /// Target widths of the latest cell re-shape, `None` before the first.
    cell_target: Option<Vect<D>>,
    /// Checkpoints written so far, and the pair-collision count the next waits for.
    checkpoints: u64,
    next_checkpoint: u64,
}

/// What a checkpoint file holds.
#[derive(Serialize, Deserialize)]
struct Saved<E, P, R> {
    seed: u64,
    dim: usize,
    n: usize,
    engine: E,
    probe: P,
    driver: R,
}

/// Snapshot buffers, reused.
struct Buffers<const D: usize> {
    r: Vec<Vect<D>>,
    v: Vec<Vect<D>>,
}

impl<const D: usize> RunState<D> {
    /// Bring every particle to time `t`, check overlaps and walls, and record the snapshot
    /// in the probe, the series and (when `frame`) the frames.
    fn snapshot<S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &mut self,
        sim: &mut Sim<D, S, W>,
        probe: &mut P,
        buf: &mut Buffers<D>,
        t: f64,
        frame: bool,
    ) {
        let nf = sim.n() as f64;
        sim.sync(t);
        self.overlaps += sim.mark_overlaps(Some(&mut self.overlapped));
        sim.state_into(&mut buf.r, &mut buf.v);
        self.outside += buf.r.iter().filter(|p| sim.walls.outside(p)).count() as u64;
        probe.snapshot(&buf.r, &buf.v);
        if let (true, Some(f)) = (frame, self.frames.as_mut()) {
            f.t.push(sim.time());
            f.cpp.push(sim.counters.collisions as f64 / nf);
            f.positions.push(
                buf.r
                    .iter()
                    .flat_map(|p| p.iter().map(|&x| x as f32))
                    .collect(),
            );
        }
        if let Some(c) = self.centre_of_mass.as_mut() {
            c.t.push(sim.time());
            c.cpp.push(sim.counters.collisions as f64 / nf);
            c.x.push(buf.r.iter().map(|p| p[0]).sum::<f64>() / nf);
            c.y.push(buf.r.iter().map(|p| p[1]).sum::<f64>() / nf);
        }
        let series = &mut self.series;
        series.t.push(sim.time());
        series.cpp.push(sim.counters.collisions as f64 / nf);
        series.energy.push(energy_per_particle(&buf.v));
        series.temperature.push(temperature(&buf.v));
    }
}

pub(super) struct Driver<'a> {
    pub cfg: &'a RunConfig,
    pub seed: u64,
    pub progress: &'a (dyn Fn(f64) + Sync),
    /// Whether energy is conserved (elastic, closed), for the drift check.
    pub conservative: bool,
    pub checkpoints: Option<Checkpoints<'a>>,
}

impl Driver<'_> {
    /// The newest readable checkpoint that fits `sim`, restored into it; the state and probe
    /// it holds are returned. Unreadable or unfitting ones are reported and skipped.
    fn resume<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        sim: &mut Sim<D, S, W>,
    ) -> Option<(RunState<D>, P)> {
        let ck = self.checkpoints.as_ref()?;
        for (_, path) in ck.existing() {
            let restored = checkpoint::read::<Saved<EngineState<D>, P, RunState<D>>>(&path)
                .and_then(|saved| {
                    let fits = saved.seed == self.seed && saved.dim == D && saved.n == sim.n();
                    if !fits {
                        anyhow::bail!(
                            "{}: taken from another run (seed {}, {}D, N = {})",
                            path.display(),
                            saved.seed,
                            saved.dim,
                            saved.n
                        );
                    }
                    sim.restore(saved.engine, saved.driver.cell_target)
                        .map_err(|why| anyhow::anyhow!("{}: {why}", path.display()))?;
                    Ok((saved.driver, saved.probe))
                });
            match restored {
                Ok(found) => return Some(found),
                Err(e) => eprintln!("warning: skipping checkpoint: {e:#}"),
            }
        }
        None
    }

    /// Write a checkpoint if one is due here: the engine has just re-sorted (so a restore
    /// rebuilds its cells and event tree exactly as they are now) and enough collisions have
    /// passed. A checkpoint that cannot be written is reported and the run goes on.
    fn checkpoint<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        sim: &Sim<D, S, W>,
        probe: &P,
        st: &mut RunState<D>,
        session_start: f64,
    ) -> Result<(), SimError> {
        let Some(ck) = self.checkpoints.as_ref() else {
            return Ok(());
        };
        if !sim.resorted_now() || sim.counters.collisions < st.next_checkpoint {
            return Ok(());
        }
        st.checkpoints += 1;
        st.next_checkpoint =
            sim.counters.collisions + (ck.every_cpp * sim.n() as f64).ceil().max(1.0) as u64;
        let mut driver = st.clone();
        driver.cpu_before += thread_cpu_seconds() - session_start;
        let saved = Saved {
            seed: self.seed,
            dim: D,
            n: sim.n(),
            engine: sim.save(),
            probe,
            driver,
        };
        if let Err(e) = ck.write(st.checkpoints, &saved) {
            eprintln!("warning: no checkpoint written: {e:#}");
        }
        match ck.after {
            Some(after) if !after(st.checkpoints) => Err(SimError::Interrupted {
                checkpoint: st.checkpoints,
            }),
            _ => Ok(()),
        }
    }

    pub fn run<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        mut sim: Sim<D, S, W>,
        probe: P,
    ) -> Result<RunResult, SimError> {
        let start = thread_cpu_seconds();
        let n = sim.n();
        let nf = n as f64;
        let len = &self.cfg.length;
        let total_cpp = len.transient_cpp + len.sample_cpp;
        let mut buf = Buffers {
            r: Vec::with_capacity(n),
            v: Vec::with_capacity(n),
        };
        let cpp = |sim: &Sim<D, S, W>| sim.counters.collisions as f64 / nf;
        // A detected collapse fails the run, or ends it when the run is there to record one.
        let collapse = |sim: &Sim<D, S, W>| {
            let record = CollapseRecord {
                time: sim.time(),
                collisions: sim.counters.collisions,
                why: format!(
                    "{} collisions at intervals below 1e-12 (minimum {:.3e}); enable the TC-rule (--tc)",
                    sim.counters.tiny_intervals, sim.counters.min_interval
                ),
            };
            if self.cfg.observe.collapse {
                Ok(record)
            } else {
                Err(SimError::Collapse {
                    time: record.time,
                    collisions: record.collisions,
                    why: record.why,
                })
            }
        };
        let rate = |dc: u64, dt: f64| (dc as f64 / dt.max(1e-300)).max(1e-300);
        let resumed = self.resume::<D, S, W, P>(&mut sim);
        let is_resumed = resumed.is_some();
        let e0 = sim.energy_per_particle();
        let (mut st, mut probe) = resumed.unwrap_or_else(|| {
            let st = RunState {
                phase: Phase::Transient {
                    target: len.transient_cpp,
                },
                e0,
                dt_snap: 0.0,
                series: Series::default(),
                overlaps: 0,
                outside: 0,
                overlapped: vec![false; n],
                frames: self.cfg.observe.frames.map(|_| Frames {
                    dim: D,
                    t: Vec::new(),
                    cpp: Vec::new(),
                    positions: Vec::new(),
                }),
                centre_of_mass: self.cfg.observe.centre_of_mass.then(CentreOfMass::default),
                transient: Transient {
                    cpp: 0.0,
                    time: sim.time(),
                    plateau_reached: false,
                },
                snapshots: 0,
                batch: 0,
                t_sample0: sim.time(),
                c_sample0: 0,
                e_sample0: e0,
                t_sum: 0.0,
                sampled: 0,
                cpu_loop: 0.0,
                cpu_before: 0.0,
                cell_target: None,
                checkpoints: 0,
                next_checkpoint: 0,
            };
            (st, probe)
        });
        if let Some(ck) = &self.checkpoints {
            if !is_resumed {
                st.next_checkpoint = (ck.every_cpp * nf).ceil() as u64;
            }
        }
        let mut collapsed = None;
        let mut stop;

        'run: {
            if !is_resumed {
                // Warm-up: measure the collision rate to set the snapshot spacing.
                probe.set_batch(None);
                let warm = (0.2 * nf).ceil().max(1.0) as u64;
                let t_warm_start = sim.time();
                stop = sim.run_until(f64::INFINITY, warm, &mut probe);
                if stop == Stop::Collapse {
                    collapsed = Some(collapse(&sim)?);
                    break 'run;
                }
                if stop == Stop::Idle || sim.counters.collisions == 0 {
                    return Err(SimError::invalid(
                        "n",
                        n,
                        "a system whose particles collide (this one never does)",
                    ));
                }
                // Cells shaped to the motion: crossings along axis a cost <|v_a|>/w_a, so
                // widths follow <|v_a|> at fixed volume (the streaming channel gets long, thin
                // cells).
                let t_now = sim.time();
                sim.sync(t_now);
                if let Some(target) = reshape_cells(&mut sim, n) {
                    st.cell_target = Some(target);
                }
                st.dt_snap = len.snapshot_every_cpp * nf
                    / rate(sim.counters.collisions, sim.time() - t_warm_start);
            }

            if let Phase::Transient { mut target } = st.phase {
                probe.set_batch(None);
                let mut plateau_reached = !len.detect_plateau;
                loop {
                    while cpp(&sim) < target {
                        let c_before = sim.counters.collisions;
                        let t_next = sim.time() + st.dt_snap;
                        stop = sim.run_until(t_next, u64::MAX, &mut probe);
                        if stop == Stop::Collapse {
                            collapsed = Some(collapse(&sim)?);
                            break 'run;
                        }
                        st.snapshot(&mut sim, &mut probe, &mut buf, t_next, false);
                        let regridded = reshape_cells(&mut sim, n);
                        if regridded.is_some() {
                            st.cell_target = regridded;
                        }
                        // Follow the collision rate while the system heats or cools, so
                        // transient snapshots stay about `snapshot_every_cpp` apart (by at
                        // most a factor 4 per step); the sampling window below uses one fixed
                        // spacing.
                        let dc = sim.counters.collisions - c_before;
                        if dc > 0 {
                            let wanted = len.snapshot_every_cpp * nf / rate(dc, st.dt_snap);
                            st.dt_snap = wanted.clamp(0.25 * st.dt_snap, 4.0 * st.dt_snap);
                        }
                        (self.progress)((cpp(&sim) / total_cpp).min(0.999));
                        if regridded.is_none() {
                            st.phase = Phase::Transient { target };
                            self.checkpoint(&sim, &probe, &mut st, start)?;
                        }
                    }
                    if !len.detect_plateau {
                        break;
                    }
                    if plateau(&st.series.energy) {
                        plateau_reached = true;
                        break;
                    }
                    if target >= len.max_transient_cpp {
                        break;
                    }
                    target = (target * 1.25).max(target + 1.0).min(len.max_transient_cpp);
                }
                st.transient = Transient {
                    cpp: cpp(&sim),
                    time: sim.time(),
                    plateau_reached,
                };

                // Re-measure the rate over the last quarter of the transient series, if any.
                let series = &st.series;
                if series.t.len() >= 4 {
                    let k = series.t.len() * 3 / 4;
                    let dc = (series.cpp[series.t.len() - 1] - series.cpp[k]) * nf;
                    let dt = series.t[series.t.len() - 1] - series.t[k];
                    if dc > 0.0 {
                        st.dt_snap = len.snapshot_every_cpp * nf / rate(dc as u64, dt);
                    }
                }

                // Sampling window: equally spaced snapshots, split evenly into batches.
                st.snapshots = (len.sample_cpp / len.snapshot_every_cpp)
                    .round()
                    .max(len.batches as f64) as usize;
                st.t_sample0 = sim.time();
                st.c_sample0 = sim.counters.collisions;
                st.e_sample0 = sim.energy_per_particle();
                st.phase = Phase::Sampling { next: 0 };
            }
            let first = match st.phase {
                Phase::Sampling { next } => next,
                Phase::Transient { .. } => 0,
            };
            let snapshots = st.snapshots;
            // Frame j is the last snapshot of the j-th of K equal parts of the window.
            let frame_at = |k: usize| {
                self.cfg
                    .observe
                    .frames
                    .is_some_and(|kf| (k + 1) * kf / snapshots > k * kf / snapshots)
            };
            let overrun = WINDOW_OVERRUN * len.sample_cpp * nf;
            for k in first..snapshots {
                // Batches follow the snapshot count, or the collision count where that runs
                // ahead (a growing rate), by at most one batch per snapshot so none is empty.
                let made = (sim.counters.collisions - st.c_sample0) as f64;
                let by_collisions = (made / overrun * len.batches as f64) as usize;
                let batch = (k * len.batches / snapshots).max(by_collisions);
                let batch = if k == 0 { 0 } else { batch.min(st.batch + 1) };
                if batch >= len.batches {
                    st.transient.plateau_reached = false;
                    break;
                }
                st.batch = batch;
                probe.set_batch(Some(batch));
                let t_next = st.t_sample0 + (k + 1) as f64 * st.dt_snap;
                let t0 = thread_cpu_seconds();
                stop = sim.run_until(t_next, u64::MAX, &mut probe);
                st.cpu_loop += thread_cpu_seconds() - t0;
                if stop == Stop::Collapse {
                    collapsed = Some(collapse(&sim)?);
                    break 'run;
                }
                st.snapshot(&mut sim, &mut probe, &mut buf, t_next, frame_at(k));
                st.t_sum += *st.series.temperature.last().unwrap_or(&0.0);
                st.sampled += 1;
                (self.progress)((cpp(&sim) / total_cpp).min(0.999));
                st.phase = Phase::Sampling { next: k + 1 };
                self.checkpoint(&sim, &probe, &mut st, start)?;
            }
        }
        let RunState {
            e0,
            series,
            overlaps,
            outside,
            overlapped,
            frames,
            centre_of_mass,
            transient,
            t_sample0,
            c_sample0,
            e_sample0,
            t_sum,
            sampled,
            cpu_loop,
            cpu_before,
            ..
        } = st;
        let sample_time = sim.time() - t_sample0;
        let e_end = sim.energy_per_particle();
        let c = &sim.counters;
        let cpu = cpu_before + thread_cpu_seconds() - start;
        let last_t = *series.temperature.last().unwrap_or(&0.0);
        let mut result = RunResult {
            counters: Counters {
                n,
                collisions: c.collisions,
                wall_collisions: c.wall_collisions,
                cell_crossings: c.cell_crossings,
                list_rebuilds: c.list_rebuilds,
                events: c.events,
                tc_activations: c.tc_activations,
                overlaps,
                overlapped_particles: overlapped.iter().filter(|&&o| o).count() as u64,
                outside_walls: outside,
                min_collision_interval: if c.min_interval.is_finite() {
                    c.min_interval
                } else {
                    0.0
                },
                sim_time: sim.time(),
                cpu_seconds: cpu,
                collisions_per_second: if sampled > 0 {
                    (c.collisions - c_sample0) as f64 / cpu_loop.max(1e-9)
                } else {
                    0.0
                },
                engine_bytes: sim.heap_bytes() as u64,
            },
            transient,
            temperature: if sampled > 0 {
                t_sum / sampled as f64
            } else {
                last_t
            },
            temperature_final: last_t,
            energy_drift: self.conservative.then(|| {
                ((e_end - e0) / e0)
                    .abs()
                    .max(((e_end - e_sample0) / e_sample0).abs())
            }),
            pressure_z: None,
            series: self.cfg.observe.series.then_some(series),
            channel: None,
            spectrum: None,
            radial: None,
            intervals: None,
            collapse: collapsed,
            placed: None,
            frames,
            centre_of_mass,
            wall_exchange: None,
        };
        probe.finish(&mut result, sample_time);
        (self.progress)(1.0);
        Ok(result)
    }
}
