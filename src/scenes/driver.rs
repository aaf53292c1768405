//! The run driver: warm-up, a transient with optional E(t) plateau detection, then a sampling
//! window of equally spaced snapshots split into batches. At each snapshot every particle is
//! brought to the same time and the clock is rebased.

use super::{RunConfig, SimError};
use crate::engine::cells::CellGrid;
use crate::engine::clock::thread_cpu_seconds;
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
/// more than 30 %); the system must be synchronised. The new grid is built only then.
fn reshape_cells<const D: usize, S: Streaming<D>, W: Walls<D>>(sim: &mut Sim<D, S, W>, n: usize) {
    let target = shaped_widths(&sim.cells, sim.mean_abs_velocity());
    let widths = sim.cells.reshaped_widths(target);
    let off = (0..D).any(|a| {
        let ratio = widths[a] / sim.cells.width[a];
        !(1.0 / 1.3..=1.3).contains(&ratio)
    });
    if off {
        let grid = sim.cells.reshaped(target, n);
        sim.regrid(grid);
    }
}

pub(super) struct Driver<'a> {
    pub cfg: &'a RunConfig,
    pub progress: &'a (dyn Fn(f64) + Sync),
    /// Whether energy is conserved (elastic, closed), for the drift check.
    pub conservative: bool,
}

impl Driver<'_> {
    pub fn run<const D: usize, S: Streaming<D>, W: Walls<D>, P: Probe<D>>(
        &self,
        mut sim: Sim<D, S, W>,
        mut probe: P,
    ) -> Result<RunResult, SimError> {
        let start = thread_cpu_seconds();
        let n = sim.n();
        let nf = n as f64;
        let len = &self.cfg.length;
        let total_cpp = len.transient_cpp + len.sample_cpp;
        let e0 = sim.energy_per_particle();
        let (mut r_buf, mut v_buf) = (Vec::with_capacity(n), Vec::with_capacity(n));
        let mut series = Series::default();
        let (mut overlaps, mut outside) = (0u64, 0u64);
        let mut overlapped = vec![false; n];
        let mut frames = self.cfg.observe.frames.map(|_| Frames {
            dim: D,
            t: Vec::new(),
            cpp: Vec::new(),
            positions: Vec::new(),
        });
        let mut cm = self.cfg.observe.centre_of_mass.then(CentreOfMass::default);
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
        let mut collapsed = None;
        let mut transient = Transient {
            cpp: 0.0,
            time: sim.time(),
            plateau_reached: false,
        };
        let (mut t_sample0, mut c_sample0, mut e_sample0) = (sim.time(), 0, e0);
        let (mut t_sum, mut cpu_loop, mut sampled) = (0.0, 0.0, 0usize);

        'run: {
            // Warm-up: measure the collision rate to set the snapshot spacing.
            probe.set_batch(None);
            let warm = (0.2 * nf).ceil().max(1.0) as u64;
            let t_warm_start = sim.time();
            let mut stop = sim.run_until(f64::INFINITY, warm, &mut probe);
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
            // Cells shaped to the motion: crossings along axis a cost <|v_a|>/w_a, so widths
            // follow <|v_a|> at fixed volume (the streaming channel gets long, thin cells).
            let t_now = sim.time();
            sim.sync(t_now);
            reshape_cells(&mut sim, n);
            let rate = |dc: u64, dt: f64| (dc as f64 / dt.max(1e-300)).max(1e-300);
            let mut dt_snap = len.snapshot_every_cpp * nf
                / rate(sim.counters.collisions, sim.time() - t_warm_start);

            let mut snapshot = |sim: &mut Sim<D, S, W>,
                                probe: &mut P,
                                t: f64,
                                series: &mut Series,
                                frame: bool| {
                sim.sync(t);
                overlaps += sim.mark_overlaps(Some(&mut overlapped));
                sim.state_into(&mut r_buf, &mut v_buf);
                outside += r_buf.iter().filter(|p| sim.walls.outside(p)).count() as u64;
                probe.snapshot(&r_buf, &v_buf);
                if let (true, Some(f)) = (frame, frames.as_mut()) {
                    f.t.push(sim.time());
                    f.cpp.push(sim.counters.collisions as f64 / nf);
                    f.positions.push(
                        r_buf
                            .iter()
                            .flat_map(|p| p.iter().map(|&x| x as f32))
                            .collect(),
                    );
                }
                if let Some(c) = cm.as_mut() {
                    c.t.push(sim.time());
                    c.cpp.push(sim.counters.collisions as f64 / nf);
                    c.x.push(r_buf.iter().map(|p| p[0]).sum::<f64>() / nf);
                    c.y.push(r_buf.iter().map(|p| p[1]).sum::<f64>() / nf);
                }
                series.t.push(sim.time());
                series.cpp.push(sim.counters.collisions as f64 / nf);
                series.energy.push(energy_per_particle(&v_buf));
                series.temperature.push(temperature(&v_buf));
            };

            // Transient.
            let mut target = len.transient_cpp;
            let mut plateau_reached = !len.detect_plateau;
            loop {
                while cpp(&sim) < target {
                    let c_before = sim.counters.collisions;
                    let t_next = sim.time() + dt_snap;
                    stop = sim.run_until(t_next, u64::MAX, &mut probe);
                    if stop == Stop::Collapse {
                        collapsed = Some(collapse(&sim)?);
                        break 'run;
                    }
                    snapshot(&mut sim, &mut probe, t_next, &mut series, false);
                    reshape_cells(&mut sim, n);
                    // Follow the collision rate while the system heats or cools, so transient
                    // snapshots stay about `snapshot_every_cpp` apart (by at most a factor 4
                    // per step); the sampling window below uses one fixed spacing.
                    let dc = sim.counters.collisions - c_before;
                    if dc > 0 {
                        let wanted = len.snapshot_every_cpp * nf / rate(dc, dt_snap);
                        dt_snap = wanted.clamp(0.25 * dt_snap, 4.0 * dt_snap);
                    }
                    (self.progress)((cpp(&sim) / total_cpp).min(0.999));
                }
                if !len.detect_plateau {
                    break;
                }
                if plateau(&series.energy) {
                    plateau_reached = true;
                    break;
                }
                if target >= len.max_transient_cpp {
                    break;
                }
                target = (target * 1.25).max(target + 1.0).min(len.max_transient_cpp);
            }
            transient = Transient {
                cpp: cpp(&sim),
                time: sim.time(),
                plateau_reached,
            };

            // Re-measure the rate over the last quarter of the transient series, if any.
            if series.t.len() >= 4 {
                let k = series.t.len() * 3 / 4;
                let dc = (series.cpp[series.t.len() - 1] - series.cpp[k]) * nf;
                let dt = series.t[series.t.len() - 1] - series.t[k];
                if dc > 0.0 {
                    dt_snap = len.snapshot_every_cpp * nf / rate(dc as u64, dt);
                }
            }

            // Sampling window: equally spaced snapshots, split evenly into batches.
            let snapshots = (len.sample_cpp / len.snapshot_every_cpp)
                .round()
                .max(len.batches as f64) as usize;
            t_sample0 = sim.time();
            c_sample0 = sim.counters.collisions;
            e_sample0 = sim.energy_per_particle();
            // Frame j is the last snapshot of the j-th of K equal parts of the window.
            let frame_at = |k: usize| {
                self.cfg
                    .observe
                    .frames
                    .is_some_and(|kf| (k + 1) * kf / snapshots > k * kf / snapshots)
            };
            for k in 0..snapshots {
                probe.set_batch(Some(k * len.batches / snapshots));
                let t_next = t_sample0 + (k + 1) as f64 * dt_snap;
                let t0 = thread_cpu_seconds();
                stop = sim.run_until(t_next, u64::MAX, &mut probe);
                cpu_loop += thread_cpu_seconds() - t0;
                if stop == Stop::Collapse {
                    collapsed = Some(collapse(&sim)?);
                    break 'run;
                }
                snapshot(&mut sim, &mut probe, t_next, &mut series, frame_at(k));
                t_sum += *series.temperature.last().unwrap_or(&0.0);
                sampled += 1;
                (self.progress)((cpp(&sim) / total_cpp).min(0.999));
            }
        }
        let sample_time = sim.time() - t_sample0;
        let e_end = sim.energy_per_particle();
        let c = &sim.counters;
        let cpu = thread_cpu_seconds() - start;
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
            centre_of_mass: cm,
        };
        probe.finish(&mut result, sample_time);
        (self.progress)(1.0);
        Ok(result)
    }
}
