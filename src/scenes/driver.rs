//! The run driver, in phases: warm-up, a transient with optional E(t) plateau detection
//! ([`plateau`]), a sampling window of equally spaced snapshots split into batches, and the
//! final state, where the result is assembled. At each snapshot every particle is brought to
//! the same time and the clock is rebased.
//!
//! With [`Checkpoints`], the driver saves the engine, the probe and its own state at
//! snapshots where the engine has just re-sorted its particles (every 4 collisions per
//! particle, see [`Sim::resorted_now`]), once `every_cpp` collisions per particle have
//! passed since the previous checkpoint, and a run that finds a checkpoint continues from
//! the newest readable one. Checkpoints change nothing in the trajectory: a run resumed from
//! any of them ends with the same result, bit for bit, as one never interrupted.

use std::ops::ControlFlow;

use serde::{Deserialize, Serialize};

use super::checkpoint::{self, Checkpoints};
use super::final_state::{self, Continuation};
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
    CentreOfMass, CollapseRecord, Counters, Frames, PlateauBy, PlateauCheck, RunResult, Series,
    Transient,
};
use crate::observe::stats::blocked_trend;
use crate::observe::{energy_per_particle, temperature};

/// Fewest blocks the plateau test fits its line to: 6 degrees of freedom for the slope's
/// error, whose own relative error is then 1/sqrt(2 x 6) = 29 % (the block length is set by the
/// correlation time first; only a last half shorter than 8 of those blocks gets shorter ones).
const PLATEAU_MIN_BLOCKS: usize = 8;

/// Half-width of the equivalence margin, relative to E: a trend whose 2-sigma interval lies
/// inside +-1 % of E passes even when resolved (issue 29; the 1 % of the earlier test).
const PLATEAU_MARGIN: f64 = 0.01;

/// The E(t) plateau test on the last half of the transient's energy series (2.15): the linear
/// trend across the whole half, with a standard error from block means of a length set by E's
/// measured statistical inefficiency ([`blocked_trend`]: Sokal's windowed integrated
/// autocorrelation time, blocks of two inefficiencies). A plateau by trend when the change
/// across the half is within 3 standard errors of zero; by margin when it is not, but its
/// 2-sigma interval lies within +-[`PLATEAU_MARGIN`] of E (at large N the errors resolve any
/// slow relaxation). `None` for a series of fewer than 16 snapshots (no test).
fn plateau(energy: &[f64]) -> Option<PlateauCheck> {
    let m = energy.len();
    if m < 16 {
        return None;
    }
    let half = &energy[m / 2..];
    let t = blocked_trend(half, PLATEAU_MIN_BLOCKS)?;
    let by = if t.change.abs() <= 3.0 * t.stderr {
        PlateauBy::Trend
    } else if t.change.abs() + 2.0 * t.stderr <= PLATEAU_MARGIN * t.mean.abs() {
        PlateauBy::Margin
    } else {
        PlateauBy::NotReached
    };
    Some(PlateauCheck {
        by,
        change: t.change,
        stderr: t.stderr,
        mean: t.mean,
        snapshots: half.len(),
        block: t.block,
        blocks: t.blocks,
    })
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
/// in a sampling window before its snapshot `next`, or at the end of a window, re-sorted.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Phase {
    Transient { target: f64 },
    Sampling { next: usize },
    WindowDone,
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
    /// Sampling window now sampled (0: the run's own; k: its k-th continuation), with its
    /// start time and pair-collision count.
    #[serde(default)]
    window: usize,
    #[serde(default)]
    t_window0: f64,
    #[serde(default)]
    c_window0: u64,
    /// Engine heap bytes and energy per particle at the latest window's end, before its
    /// re-sort (which reorders the particles, and so the energy's sum).
    #[serde(default)]
    engine_bytes: u64,
    #[serde(default)]
    e_end: f64,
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
    pub continuation: Continuation<'a>,
}

impl Driver<'_> {
    /// Restore `saved` into `sim` if it was taken from this run; its state and probe are
    /// returned.
    fn restore<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        sim: &mut Sim<D, S, W>,
        saved: Saved<EngineState<D>, P, RunState<D>>,
    ) -> anyhow::Result<(RunState<D>, P)> {
        if saved.seed != self.seed || saved.dim != D || saved.n != sim.n() {
            anyhow::bail!(
                "taken from another run (seed {}, {}D, N = {})",
                saved.seed,
                saved.dim,
                saved.n
            );
        }
        sim.restore(saved.engine, saved.driver.cell_target)
            .map_err(|why| anyhow::anyhow!("{why}"))?;
        Ok((saved.driver, saved.probe))
    }

    /// The newest readable checkpoint that fits `sim`, restored into it; the state and probe
    /// it holds are returned. Unreadable or unfitting ones are reported and skipped.
    fn resume<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        sim: &mut Sim<D, S, W>,
    ) -> Option<(RunState<D>, P)> {
        let ck = self.checkpoints.as_ref()?;
        for (_, path) in ck.existing() {
            let restored = checkpoint::read::<Saved<EngineState<D>, P, RunState<D>>>(&path)
                .and_then(|saved| self.restore(sim, saved))
                .map_err(|e| e.context(path.display().to_string()));
            match restored {
                Ok(found) => return Some(found),
                Err(e) => eprintln!("warning: skipping checkpoint: {e:#}"),
            }
        }
        None
    }

    /// The final state the continuation starts from, restored into `sim`: it must be of this
    /// run, at the end of a window, after no more windows than this run samples.
    fn start_from_final<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        sim: &mut Sim<D, S, W>,
        path: &std::path::Path,
    ) -> Result<(RunState<D>, P), SimError> {
        let windows = 1 + self.continuation.extensions;
        final_state::read::<Saved<EngineState<D>, P, RunState<D>>>(path)
            .and_then(|saved| {
                let done = saved.driver.window + 1;
                if saved.driver.phase != Phase::WindowDone || done > windows {
                    anyhow::bail!(
                        "it holds {done} sampling windows, not a window's end at or before {windows}"
                    );
                }
                self.restore(sim, saved)
            })
            .map_err(|e| SimError::FinalState {
                path: path.display().to_string(),
                why: format!("{e:#}"),
            })
    }

    /// Keep the final state (the run ended a window and re-sorted) where the continuation
    /// says, timings and checkpoint counts zeroed so the file is the same however the run
    /// was computed. A final
    /// state that cannot be written is reported and the run goes on.
    fn keep_final<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        sim: &Sim<D, S, W>,
        probe: &P,
        st: &RunState<D>,
    ) {
        let Some(path) = self.continuation.keep else {
            return;
        };
        if st.phase != Phase::WindowDone {
            return;
        }
        let mut driver = st.clone();
        driver.cpu_loop = 0.0;
        driver.cpu_before = 0.0;
        driver.checkpoints = 0;
        driver.next_checkpoint = 0;
        let saved = Saved {
            seed: self.seed,
            dim: D,
            n: sim.n(),
            engine: sim.save(),
            probe,
            driver,
        };
        if let Err(e) = final_state::write(path, &saved) {
            eprintln!("warning: no final state kept: {e:#}");
        }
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

    /// Run the phases in turn, warm-up, transient, sampling window and final state, from the
    /// start or from the newest checkpoint.
    pub fn run<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        mut sim: Sim<D, S, W>,
        probe: P,
    ) -> Result<RunResult, SimError> {
        let start = thread_cpu_seconds();
        let n = sim.n();
        let resumed = match (self.resume::<D, S, W, P>(&mut sim), self.continuation.start) {
            (None, Some(path)) => {
                let (mut st, probe) = self.start_from_final::<D, S, W, P>(&mut sim, path)?;
                if let Some(ck) = &self.checkpoints {
                    st.next_checkpoint =
                        sim.counters.collisions + (ck.every_cpp * n as f64).ceil().max(1.0) as u64;
                }
                Some((st, probe))
            }
            (found, _) => found,
        };
        let is_resumed = resumed.is_some();
        let e0 = sim.energy_per_particle();
        let (mut st, probe) = resumed.unwrap_or_else(|| (self.fresh_state(&sim, e0), probe));
        if let (Some(ck), false) = (&self.checkpoints, is_resumed) {
            st.next_checkpoint = (ck.every_cpp * n as f64).ceil() as u64;
        }
        let mut live = Live {
            sim,
            probe,
            st,
            buf: Buffers {
                r: Vec::with_capacity(n),
                v: Vec::with_capacity(n),
            },
            start,
        };
        let collapsed = match self.phases(&mut live, is_resumed)? {
            Flow::Break(record) => Some(record),
            Flow::Continue(()) => None,
        };
        Ok(self.final_state(live, collapsed))
    }

    /// The state of a run that starts from its initial configuration.
    fn fresh_state<const D: usize, S: Streaming<D>, W: Walls<D>>(
        &self,
        sim: &Sim<D, S, W>,
        e0: f64,
    ) -> RunState<D> {
        RunState {
            phase: Phase::Transient {
                target: self.cfg.length.transient_cpp,
            },
            e0,
            dt_snap: 0.0,
            series: Series::default(),
            overlaps: 0,
            outside: 0,
            overlapped: vec![false; sim.n()],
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
                plateau: None,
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
            window: 0,
            t_window0: sim.time(),
            c_window0: 0,
            engine_bytes: 0,
            e_end: 0.0,
        }
    }

    /// Warm-up (skipped on resume), transient and sampling window, each phase where the
    /// state (or a checkpoint) left off; a collapse ends the run at once.
    fn phases<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: &mut Live<D, S, W, P>,
        is_resumed: bool,
    ) -> Result<Flow, SimError> {
        if !is_resumed {
            if let Flow::Break(record) = self.warm_up(live)? {
                return Ok(Flow::Break(record));
            }
        }
        if let Phase::Transient { target } = live.st.phase {
            if let Flow::Break(record) = self.transient(live, target)? {
                return Ok(Flow::Break(record));
            }
            self.open_window(live);
        }
        self.window(live)
    }

    /// A detected collapse: the record that ends a run there to record one, else the error
    /// that fails the run.
    fn collapse<const D: usize, S: Streaming<D>, W: Walls<D>>(
        &self,
        sim: &Sim<D, S, W>,
    ) -> Result<Flow, SimError> {
        let record = CollapseRecord {
            time: sim.time(),
            collisions: sim.counters.collisions,
            why: format!(
                "{} collisions at intervals below 1e-12 (minimum {:.3e}); enable the TC-rule (--tc)",
                sim.counters.tiny_intervals, sim.counters.min_interval
            ),
        };
        if self.cfg.observe.collapse {
            Ok(Flow::Break(record))
        } else {
            Err(SimError::Collapse {
                time: record.time,
                collisions: record.collisions,
                why: record.why,
            })
        }
    }

    /// The completed fraction of the planned collisions, to `progress`.
    fn report_progress<const D: usize, S: Streaming<D>, W: Walls<D>>(&self, sim: &Sim<D, S, W>) {
        let len = &self.cfg.length;
        let windows = 1 + self.continuation.extensions;
        let total_cpp = len.transient_cpp + windows as f64 * len.sample_cpp;
        (self.progress)((cpp(sim) / total_cpp).min(0.999));
    }

    /// Warm-up: 0.2 collisions per particle to measure the collision rate, which sets the
    /// snapshot spacing, and cells shaped to the motion.
    fn warm_up<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: &mut Live<D, S, W, P>,
    ) -> Result<Flow, SimError> {
        let Live { sim, probe, st, .. } = live;
        let n = sim.n();
        probe.set_batch(None);
        let warm = (0.2 * n as f64).ceil().max(1.0) as u64;
        let t_warm_start = sim.time();
        let stop = sim.run_until(f64::INFINITY, warm, probe);
        if stop == Stop::Collapse {
            return self.collapse(sim);
        }
        if stop == Stop::Idle || sim.counters.collisions == 0 {
            return Err(SimError::invalid(
                "n",
                n,
                "a system whose particles collide (this one never does)",
            ));
        }
        // Cells shaped to the motion: crossings along axis a cost <|v_a|>/w_a, so widths
        // follow <|v_a|> at fixed volume (the streaming channel gets long, thin cells).
        let t_now = sim.time();
        sim.sync(t_now);
        if let Some(target) = reshape_cells(sim, n) {
            st.cell_target = Some(target);
        }
        st.dt_snap = self.cfg.length.snapshot_every_cpp * n as f64
            / rate(sim.counters.collisions, sim.time() - t_warm_start);
        Ok(Flow::Continue(()))
    }

    /// The transient: snapshots about `snapshot_every_cpp` apart up to `target` collisions per
    /// particle; with plateau detection, extended by a quarter at a time (up to
    /// `max_transient_cpp`) until E(t) passes [`plateau`]. Records the transient's end.
    fn transient<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: &mut Live<D, S, W, P>,
        mut target: f64,
    ) -> Result<Flow, SimError> {
        let len = &self.cfg.length;
        live.probe.set_batch(None);
        let mut reached = !len.detect_plateau;
        let mut check = None;
        loop {
            while cpp(&live.sim) < target {
                if let Flow::Break(record) = self.transient_step(live, target)? {
                    return Ok(Flow::Break(record));
                }
            }
            if !len.detect_plateau {
                break;
            }
            check = plateau(&live.st.series.energy);
            if check.is_some_and(|c| c.by != PlateauBy::NotReached) {
                reached = true;
                break;
            }
            if target >= len.max_transient_cpp {
                break;
            }
            target = (target * 1.25).max(target + 1.0).min(len.max_transient_cpp);
        }
        live.st.transient = Transient {
            cpp: cpp(&live.sim),
            time: live.sim.time(),
            plateau_reached: reached,
            plateau: check,
        };
        Ok(Flow::Continue(()))
    }

    /// One transient snapshot, the cells re-shaped if the motion asks for it, the spacing
    /// following the collision rate, and a checkpoint where one is due.
    fn transient_step<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: &mut Live<D, S, W, P>,
        target: f64,
    ) -> Result<Flow, SimError> {
        let n = live.sim.n();
        let Live {
            sim,
            probe,
            st,
            buf,
            start,
        } = live;
        let c_before = sim.counters.collisions;
        let t_next = sim.time() + st.dt_snap;
        if sim.run_until(t_next, u64::MAX, probe) == Stop::Collapse {
            return self.collapse(sim);
        }
        st.snapshot(sim, probe, buf, t_next, false);
        let regridded = reshape_cells(sim, n);
        if regridded.is_some() {
            st.cell_target = regridded;
        }
        // Follow the collision rate while the system heats or cools, so transient snapshots
        // stay about `snapshot_every_cpp` apart (by at most a factor 4 per step); the sampling
        // window uses one fixed spacing.
        let dc = sim.counters.collisions - c_before;
        if dc > 0 {
            let wanted = self.cfg.length.snapshot_every_cpp * n as f64 / rate(dc, st.dt_snap);
            st.dt_snap = wanted.clamp(0.25 * st.dt_snap, 4.0 * st.dt_snap);
        }
        self.report_progress(sim);
        if regridded.is_none() {
            st.phase = Phase::Transient { target };
            self.checkpoint(sim, probe, st, *start)?;
        }
        Ok(Flow::Continue(()))
    }

    /// Open the sampling window: the snapshot spacing re-measured over the last quarter of the
    /// transient series (if any), and the window's snapshot count, start and energy.
    fn open_window<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: &mut Live<D, S, W, P>,
    ) {
        let len = &self.cfg.length;
        let Live { sim, st, .. } = live;
        let nf = sim.n() as f64;
        let series = &st.series;
        if series.t.len() >= 4 {
            let last = series.t.len() - 1;
            let k = series.t.len() * 3 / 4;
            let dc = (series.cpp[last] - series.cpp[k]) * nf;
            let dt = series.t[last] - series.t[k];
            if dc > 0.0 {
                st.dt_snap = len.snapshot_every_cpp * nf / rate(dc as u64, dt);
            }
        }
        // Equally spaced snapshots, split evenly into batches.
        st.snapshots = (len.sample_cpp / len.snapshot_every_cpp)
            .round()
            .max(len.batches as f64) as usize;
        st.t_sample0 = sim.time();
        st.c_sample0 = sim.counters.collisions;
        st.e_sample0 = sim.energy_per_particle();
        st.t_window0 = st.t_sample0;
        st.c_window0 = st.c_sample0;
        st.phase = Phase::Sampling { next: 0 };
    }

    /// The sampling windows, the run's own and then its continuations: equally spaced
    /// snapshots in batches, from the snapshot the state (or a checkpoint, or a final state)
    /// left off at, each window ended by a re-sort. A collision rate that outgrows a window
    /// ([`WINDOW_OVERRUN`]) ends it early and marks the run unsteady.
    fn window<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: &mut Live<D, S, W, P>,
    ) -> Result<Flow, SimError> {
        let windows = 1 + self.continuation.extensions;
        loop {
            let Live { sim, probe, st, .. } = &mut *live;
            let first = match st.phase {
                Phase::Sampling { next } => next,
                Phase::Transient { .. } => 0,
                Phase::WindowDone if st.window + 1 < windows => {
                    st.window += 1;
                    probe.add_batches(self.cfg.length.batches);
                    st.t_window0 = sim.time();
                    st.c_window0 = sim.counters.collisions;
                    0
                }
                Phase::WindowDone => return Ok(Flow::Continue(())),
            };
            if let Flow::Break(record) = self.one_window(live, first)? {
                return Ok(Flow::Break(record));
            }
        }
    }

    /// One window's snapshots from `first` on, then its end: the engine's bytes and energy
    /// read, a re-sort (so a final state can be kept here and a continuation re-sorts where
    /// this run does), and a checkpoint where one is due.
    fn one_window<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: &mut Live<D, S, W, P>,
        first: usize,
    ) -> Result<Flow, SimError> {
        let len = &self.cfg.length;
        let Live {
            sim,
            probe,
            st,
            buf,
            start,
        } = live;
        let snapshots = st.snapshots;
        // Frame j is the last snapshot of the j-th of K equal parts of the window.
        let frame_at = |k: usize| {
            self.cfg
                .observe
                .frames
                .is_some_and(|kf| (k + 1) * kf / snapshots > k * kf / snapshots)
        };
        let overrun = WINDOW_OVERRUN * len.sample_cpp * sim.n() as f64;
        let b0 = st.window * len.batches;
        for k in first..snapshots {
            // Batches follow the snapshot count, or the collision count where that runs ahead
            // (a growing rate), by at most one batch per snapshot so none is empty.
            let made = (sim.counters.collisions - st.c_window0) as f64;
            let by_collisions = (made / overrun * len.batches as f64) as usize;
            let batch = (k * len.batches / snapshots).max(by_collisions);
            let batch = if k == 0 {
                0
            } else {
                batch.min(st.batch - b0 + 1)
            };
            if batch >= len.batches {
                st.transient.plateau_reached = false;
                break;
            }
            st.batch = b0 + batch;
            probe.set_batch(Some(st.batch));
            let t_next = st.t_window0 + (k + 1) as f64 * st.dt_snap;
            let t0 = thread_cpu_seconds();
            let stop = sim.run_until(t_next, u64::MAX, probe);
            st.cpu_loop += thread_cpu_seconds() - t0;
            if stop == Stop::Collapse {
                return self.collapse(sim);
            }
            st.snapshot(sim, probe, buf, t_next, frame_at(k));
            st.t_sum += *st.series.temperature.last().unwrap_or(&0.0);
            st.sampled += 1;
            self.report_progress(sim);
            st.phase = Phase::Sampling { next: k + 1 };
            self.checkpoint(sim, probe, st, *start)?;
        }
        st.engine_bytes = sim.heap_bytes() as u64;
        st.e_end = sim.energy_per_particle();
        sim.resort_now();
        st.phase = Phase::WindowDone;
        self.checkpoint(sim, probe, st, *start)?;
        Ok(Flow::Continue(()))
    }

    /// The final state: the run's counters and summaries, and the probe's sums moved into the
    /// result. The end of the run, where the system stands at the end of its window (or of
    /// its collapse).
    fn final_state<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        live: Live<D, S, W, P>,
        collapsed: Option<CollapseRecord>,
    ) -> RunResult {
        let Live {
            sim,
            probe,
            st,
            start,
            ..
        } = live;
        self.keep_final(&sim, &probe, &st);
        let counters = counters(&sim, &st, start);
        let RunState {
            e0,
            series,
            frames,
            centre_of_mass,
            transient,
            t_sample0,
            e_sample0,
            t_sum,
            sampled,
            phase,
            e_end,
            ..
        } = st;
        let sample_time = sim.time() - t_sample0;
        // At a window's end the energy was read before the re-sort, which reorders its sum.
        let e_end = if phase == Phase::WindowDone {
            e_end
        } else {
            sim.energy_per_particle()
        };
        let last_t = *series.temperature.last().unwrap_or(&0.0);
        let mut result = RunResult {
            counters,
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
        result
    }
}

/// How a phase ended: `Continue` to the next, or `Break` with the collapse that ended the run.
type Flow = ControlFlow<CollapseRecord>;

/// A run in progress: the engine, the probe, the driver's state, the snapshot buffers and the
/// CPU clock at the start of this session.
struct Live<const D: usize, S: Streaming<D>, W: Walls<D>, P> {
    sim: Sim<D, S, W>,
    probe: P,
    st: RunState<D>,
    buf: Buffers<D>,
    start: f64,
}

/// Collisions per particle so far.
fn cpp<const D: usize, S: Streaming<D>, W: Walls<D>>(sim: &Sim<D, S, W>) -> f64 {
    sim.counters.collisions as f64 / sim.n() as f64
}

/// Collision rate of `dc` collisions in `dt`, kept positive.
fn rate(dc: u64, dt: f64) -> f64 {
    (dc as f64 / dt.max(1e-300)).max(1e-300)
}

/// The run's counters at its end; `start` is this session's CPU clock at its start.
fn counters<const D: usize, S: Streaming<D>, W: Walls<D>>(
    sim: &Sim<D, S, W>,
    st: &RunState<D>,
    start: f64,
) -> Counters {
    let c = &sim.counters;
    Counters {
        n: sim.n(),
        collisions: c.collisions,
        wall_collisions: c.wall_collisions,
        cell_crossings: c.cell_crossings,
        list_rebuilds: c.list_rebuilds,
        events: c.events,
        tc_activations: c.tc_activations,
        overlaps: st.overlaps,
        overlapped_particles: st.overlapped.iter().filter(|&&o| o).count() as u64,
        outside_walls: st.outside,
        min_collision_interval: if c.min_interval.is_finite() {
            c.min_interval
        } else {
            0.0
        },
        sim_time: sim.time(),
        cpu_seconds: st.cpu_before + thread_cpu_seconds() - start,
        collisions_per_second: if st.sampled > 0 {
            (c.collisions - st.c_sample0) as f64 / st.cpu_loop.max(1e-9)
        } else {
            0.0
        },
        engine_bytes: if st.phase == Phase::WindowDone {
            st.engine_bytes
        } else {
            sim.heap_bytes() as u64
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::stats::synthetic::ar1;

    /// E(t) of `m` snapshots: `e` plus AR(1) noise of standard deviation `sigma` (phi = 0.8,
    /// a statistical inefficiency of 9 snapshots, E's 10-30 collisions per particle at 5 per
    /// snapshot), plus a line whose change across the last half is `drift`.
    fn energy(seed: u64, m: usize, e: f64, sigma: f64, drift: f64) -> Vec<f64> {
        let slope = drift / (m - m / 2 - 1) as f64;
        ar1(seed, m, 0.8)
            .iter()
            .enumerate()
            .map(|(i, x)| e + sigma * x + slope * i as f64)
            .collect()
    }

    /// How often each outcome came up over `seeds` series from `make`.
    fn outcomes(seeds: u64, make: impl Fn(u64) -> Vec<f64>) -> [usize; 3] {
        let mut count = [0; 3];
        for seed in 0..seeds {
            let by = plateau(&make(seed)).expect("long enough").by;
            count[by as usize] += 1;
        }
        count
    }

    #[test]
    fn stationary_ar1_passes_by_its_trend() {
        // A steady E: 400 snapshots, noise 2 % of E (so the margin cannot rescue a false
        // alarm: the trend's error is ~ sqrt(12 g / 200) 2 % = 1.5 % of E). The test at 3 se
        // with ~10 blocks (t_9: 1.5 % two-sided) and block means correlated by <= 0.16
        // (errors low by <= 17 %, t_9 beyond 2.6: 3 %) should reject a few per cent; allow 8 %
        // of 400 seeds (binomial sd 0.9 % at 3 %), which the earlier quarter test's 4 assumed
        // blocks would not meet.
        let [trend, margin, not] = outcomes(400, |s| energy(s, 400, 1.0, 0.02, 0.0));
        assert!(
            not <= 32,
            "trend {trend}, margin {margin}, not reached {not}"
        );
        assert!(
            trend >= 368,
            "trend {trend}, margin {margin}, not reached {not}"
        );
    }

    #[test]
    fn slow_drift_of_a_few_se_is_caught() {
        // The same noise with a drift of 0.075 E across the last half, 5 of the trend's
        // standard errors (~0.015): a t_9 statistic centred at 5 exceeds 3 with probability
        // ~ 0.9; require 80 % of 400 seeds caught. The earlier test compared the two quarters'
        // means within max(3 se, 1 %) and missed most of them.
        let [trend, margin, not] = outcomes(400, |s| energy(s, 400, 1.0, 0.02, 0.075));
        assert!(
            not >= 320,
            "trend {trend}, margin {margin}, not reached {not}"
        );
    }

    #[test]
    fn large_system_drift_within_the_margin_passes_by_margin_only() {
        // Large N: noise 0.05 % of E, so the trend's error is ~ 0.04 % and a 0.3 % drift is
        // ~ 8 se, while change + 2 se ~ 0.38 % lies inside the 1 % margin: every one of 200
        // seeds passes, and by the margin only in all but a few (the error is itself
        // estimated from ~10 block means, so a seed with a long correlated stretch can
        // inflate it; 1 of 200 passed by its trend). Allow 5 of 200.
        let [trend, margin, not] = outcomes(200, |s| energy(s, 400, 1.0, 5e-4, 0.003));
        assert_eq!(not, 0, "trend {trend}, margin {margin}");
        assert!(margin >= 195, "trend {trend}, margin {margin}");
        let check = plateau(&energy(1, 400, 1.0, 5e-4, 0.003)).unwrap();
        let transient = Transient {
            cpp: 0.0,
            time: 0.0,
            plateau_reached: true,
            plateau: Some(check),
        };
        assert!(transient.by_margin_only());
    }

    #[test]
    fn short_series_get_no_test() {
        // Fewer than 16 snapshots: no plateau test, so the transient goes on.
        assert!(plateau(&[1.0; 15]).is_none());
        assert_eq!(plateau(&[1.0; 16]).unwrap().by, PlateauBy::Trend);
    }
}
