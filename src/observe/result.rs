//! What one run returns: counters, scalar summaries and the raw accumulated sums of the
//! requested observables, kept per batch so every derived quantity gets a batch-means error.
//! Stages derive profiles from these sums; re-plotting never re-simulates.

use serde::{Deserialize, Serialize};

/// Bump when the meaning or layout of a result changes incompatibly, or the engine changes the
/// physics of a run (the driver, placement, initial state); part of every run's cache key and
/// of its seed. A new optional observable is not such a change: its field carries
/// `#[serde(default)]`, so results keep their format, and runs their seeds.
pub const RESULT_FORMAT_VERSION: u32 = 4;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    pub counters: Counters,
    pub transient: Transient,
    /// Granular temperature T = `<|c - <c>|^2> / D` averaged over the sampling window.
    pub temperature: f64,
    pub temperature_final: f64,
    /// Relative energy drift |E_end - E_0|/E_0 for elastic closed systems, else `None`.
    pub energy_drift: Option<f64>,
    /// Box only: compressibility factor P/(n T) from the collisional virial (sampling window).
    pub pressure_z: Option<PressureZ>,
    pub series: Option<Series>,
    pub channel: Option<ChannelSums>,
    pub spectrum: Option<SpectrumSums>,
    pub radial: Option<RadialSums>,
    pub intervals: Option<IntervalHistogram>,
    /// The collapse that ended the run, for runs that record it
    /// ([`crate::scenes::ObserveConfig::collapse`]); such a run's other fields describe the
    /// system up to that moment.
    #[serde(default)]
    pub collapse: Option<CollapseRecord>,
    /// The checks of a hand-placed run ([`crate::scenes::SceneConfig::Placed2d`]).
    #[serde(default)]
    pub placed: Option<PlacedChecks>,
    /// Particle positions at a few sampling snapshots (`observe.frames`).
    #[serde(default)]
    pub frames: Option<Frames>,
    /// Centre of mass (4.3) at every snapshot, transient included (`observe.centre_of_mass`).
    #[serde(default)]
    pub centre_of_mass: Option<CentreOfMass>,
    /// Annulus and cylinder runs: the energy and angular impulse each radial wall gives the
    /// particles, and the pair dissipation ([`WallExchange`]); always recorded there.
    #[serde(default)]
    pub wall_exchange: Option<WallExchange>,
}

/// What the radial walls give the particles (wall 0 the inner cylinder, 1 the outer) and
/// the pair collisions dissipate, per batch and over the sampling window. Unit masses.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WallExchange {
    /// Time between two sampling snapshots: a batch lasts `snapshots` of them.
    pub snapshot_time: f64,
    pub batches: Vec<ExchangeBatch>,
    /// From the first sampling snapshot to the last.
    pub window: Balance,
}

/// One batch's exchanges.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExchangeBatch {
    /// Sampling snapshots in the batch (its length in `snapshot_time`).
    pub snapshots: u64,
    /// Kinetic energy given to the particles by (inner, outer) wall.
    pub energy: [f64; 2],
    /// Angular impulse m (r_centre x Delta v)_z given to the particles by (inner, outer) wall:
    /// minus the angular impulse on that cylinder.
    pub angular: [f64; 2],
    /// Wall collisions at (inner, outer) wall.
    pub hits: [u64; 2],
    /// Kinetic energy lost in pair collisions, sum of (1 - e^2)(m/4) g_n^2.
    pub dissipation: f64,
}

/// The energy and angular-momentum books between two snapshots: the states at both ends and
/// what the walls and pairs moved in between.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Balance {
    /// Total kinetic energy at (start, end).
    pub energy: [f64; 2],
    /// Total L_z about the axis at (start, end).
    pub angular: [f64; 2],
    /// Energy given by (inner, outer) wall.
    pub wall_energy: [f64; 2],
    /// Angular impulse given by (inner, outer) wall.
    pub wall_angular: [f64; 2],
    /// Pair dissipation.
    pub dissipation: f64,
    /// Sum of the magnitudes of every energy change counted: |Delta E| of each wall
    /// collision, each pair's dissipation, and m|Delta v|^2/2 of each particle of a pair
    /// (the energy a pair collision moves, the scale of its round-off).
    pub energy_scale: f64,
    /// Sum of |Delta L_z| of every wall collision and of both particles of every pair.
    pub angular_scale: f64,
}

/// The centre of mass (4.3) of all particles (equal masses) at every snapshot time.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CentreOfMass {
    /// Time of each point.
    pub t: Vec<f64>,
    /// Collisions per particle at each point.
    pub cpp: Vec<f64>,
    /// x_cm (4.3), in d.
    pub x: Vec<f64>,
    /// y_cm (4.3), in d.
    pub y: Vec<f64>,
}

/// An inelastic collapse the engine detected: collisions at intervals below 1e-12 piling up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CollapseRecord {
    pub time: f64,
    pub collisions: u64,
    pub why: String,
}

/// What a hand-placed run measured at its synchronised checks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlacedChecks {
    /// Smallest centre distance (minimum image) of any pair at any check, in d.
    pub closest_approach: f64,
    /// Velocities at `t_end`.
    pub v_final: Vec<[f64; 2]>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Counters {
    pub n: usize,
    /// Pair collisions.
    pub collisions: u64,
    pub wall_collisions: u64,
    pub cell_crossings: u64,
    /// Neighbour-list rebuilds (dense 3D boxes, which have no cell crossings).
    pub list_rebuilds: u64,
    /// All processed events (pair, wall, cell crossings, stale events re-predicted, samples).
    pub events: u64,
    pub tc_activations: u64,
    /// Pairs found overlapping (r < d (1 - 1e-9)) at sampled times.
    pub overlaps: u64,
    /// Particle centres found beyond a wall's contact surface (by more than 1e-9 d) at
    /// sampled times: particles a wall let through.
    #[serde(default)]
    pub outside_walls: u64,
    /// Distinct particles found in an overlapping pair at any sampled time (Table 3.1's N_o).
    #[serde(default)]
    pub overlapped_particles: u64,
    /// Smallest time between two successive collisions of one particle.
    pub min_collision_interval: f64,
    pub sim_time: f64,
    pub cpu_seconds: f64,
    pub collisions_per_second: f64,
    /// Heap bytes the engine held at the end of the run (particles, events, cells, tree);
    /// deterministic, unlike the process's resident set.
    pub engine_bytes: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transient {
    /// Collisions per particle discarded before sampling.
    pub cpp: f64,
    pub time: f64,
    /// Whether the run was steady: the E(t) plateau test passed (always true when detection is
    /// off), and the sampling window was not cut short by a collision rate that grew beyond
    /// the driver's `WINDOW_OVERRUN`.
    pub plateau_reached: bool,
    /// The last E(t) plateau test of the transient, `None` when detection is off (and in
    /// results from before the test was recorded).
    #[serde(default)]
    pub plateau: Option<PlateauCheck>,
}

/// How the E(t) plateau test of the transient's last half came out (the driver's `plateau`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlateauBy {
    /// The linear trend across the last half is within 3 standard errors of zero.
    Trend,
    /// The trend is resolved, but its 2-sigma interval lies within +-1 % of E (the
    /// equivalence margin): a slow relaxation a large system's small errors resolve.
    Margin,
    /// Neither: the transient ended at its longest without a plateau.
    NotReached,
}

/// The E(t) plateau test of the transient's last half: its verdict, and the trend it judged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlateauCheck {
    pub by: PlateauBy,
    /// Change of E per particle across the last half (the fitted line's), and its standard
    /// error from block means.
    pub change: f64,
    pub stderr: f64,
    /// Mean E per particle over the last half.
    pub mean: f64,
    /// Snapshots in the last half, snapshots per block, and blocks.
    pub snapshots: usize,
    pub block: usize,
    pub blocks: usize,
}

impl Transient {
    /// Whether the transient passed its plateau test only by the equivalence margin.
    pub fn by_margin_only(&self) -> bool {
        self.plateau.is_some_and(|p| p.by == PlateauBy::Margin)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PressureZ {
    pub mean: f64,
    /// Batch-means standard error.
    pub stderr: f64,
    pub batches: Vec<f64>,
}

/// Time series at equally spaced snapshot times.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub t: Vec<f64>,
    /// Collisions per particle at each time.
    pub cpp: Vec<f64>,
    /// Kinetic energy per particle, (2.15).
    pub energy: Vec<f64>,
    pub temperature: Vec<f64>,
}

/// Channel bin sums, one `ChannelBatch` per batch, bins of equal width across y in [-W/2, W/2].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelSums {
    pub bins: usize,
    pub width: f64,
    pub length: f64,
    pub batches: Vec<ChannelBatch>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ChannelBatch {
    pub snapshots: u64,
    /// Per bin: number of particle samples, sums of c_x, c_y, c_x^2, c_y^2, c_x c_y.
    pub count: Vec<f64>,
    pub cx: Vec<f64>,
    pub cy: Vec<f64>,
    pub cxx: Vec<f64>,
    pub cyy: Vec<f64>,
    pub cxy: Vec<f64>,
    /// Per bin where a free flight ends (at a pair collision): number of flights, summed
    /// flight length |r_end - r_start| and summed flight time.
    pub flights: Vec<f64>,
    pub flight_len: Vec<f64>,
    pub flight_time: Vec<f64>,
    /// Sampled wall-bin pair-collision count, for diagnostics.
    pub wall_hits: u64,
}

/// Coarse-grained density power spectrum (2.27)-(2.28), averaged over snapshots.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpectrumSums {
    pub nx: usize,
    pub ny: usize,
    pub snapshots: u64,
    /// Row-major `[kx][ky]` sum over snapshots of |rho_k|^2 (mean density removed).
    pub power: Vec<f64>,
    /// The same sums per batch of the sampling window, so that halves of the window can be
    /// compared (empty in results from before batching).
    #[serde(default)]
    pub batches: Vec<SpectrumBatch>,
}

/// One batch's share of a [`SpectrumSums`]: its snapshots and summed power, same layout.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SpectrumBatch {
    pub snapshots: u64,
    pub power: Vec<f64>,
}

impl SpectrumSums {
    /// Mean power per snapshot (layout of `power`) over the batches in `range`; `None` when
    /// they hold no snapshot (or the result has no batches).
    pub fn mean_over(&self, range: std::ops::Range<usize>) -> Option<Vec<f64>> {
        let batches = self.batches.get(range)?;
        let snapshots: u64 = batches.iter().map(|b| b.snapshots).sum();
        (snapshots > 0).then(|| {
            (0..self.power.len())
                .map(|i| batches.iter().map(|b| b.power[i]).sum::<f64>() / snapshots as f64)
                .collect()
        })
    }
}

/// Radial (and optionally axial) bin sums for annulus and cylinder scenes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RadialSums {
    pub r_in: f64,
    pub r_out: f64,
    pub bins: usize,
    /// 1 for 2D and for radial-only 3D profiles.
    pub axial_bins: usize,
    pub length: f64,
    /// Fraction of the full annulus simulated: 1, or 0.25 for the quadrant domain. A bin's
    /// volume is `sector` times its full-annulus volume.
    pub sector: f64,
    pub batches: Vec<RadialBatch>,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RadialBatch {
    pub snapshots: u64,
    /// Per (r, z) bin, row-major `[r][z]`: count, sums of V_r, V_theta, V_z and their squares.
    pub count: Vec<f64>,
    pub vr: Vec<f64>,
    pub vt: Vec<f64>,
    pub vz: Vec<f64>,
    pub vrr: Vec<f64>,
    pub vtt: Vec<f64>,
    pub vzz: Vec<f64>,
    pub flights: Vec<f64>,
    pub flight_len: Vec<f64>,
}

/// Log-spaced histogram of intervals between a particle's successive collisions.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IntervalHistogram {
    /// Bin edges are 10^(log10_min + k * per_decade^-1).
    pub log10_min: f64,
    pub per_decade: usize,
    pub counts: Vec<u64>,
    pub sum: f64,
    pub sum_sq: f64,
    pub n: u64,
    /// Collisions per block of the interval series: N, one collision per particle.
    #[serde(default)]
    pub block: u64,
    /// The shortest interval of each block of `block` consecutive pair collisions of the
    /// sampling window, in order (the collision-time series of Fig. 3.10, decimated).
    #[serde(default)]
    pub block_min: Vec<f64>,
    /// The histogram per batch of the sampling window, so that halves of the window can be
    /// compared (empty in results from before batching).
    #[serde(default)]
    pub batches: Vec<IntervalBatch>,
}

/// One batch's share of an [`IntervalHistogram`]: counts on the same bins, and the sums.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct IntervalBatch {
    pub counts: Vec<u64>,
    pub sum: f64,
    pub sum_sq: f64,
    pub n: u64,
}

impl IntervalHistogram {
    /// The counts summed over the batches in `range` (bins of `counts`); `None` past the
    /// batches the result holds.
    pub fn counts_over(&self, range: std::ops::Range<usize>) -> Option<Vec<u64>> {
        let batches = self.batches.get(range)?;
        Some(
            (0..self.counts.len())
                .map(|i| batches.iter().map(|b| b.counts[i]).sum())
                .collect(),
        )
    }
}

/// Particle positions at K equally spaced sampling snapshots: frame k is the last snapshot of
/// the k-th of K equal parts of the sampling window. Coordinates are stored as f32 (a
/// precision of 1e-5 d at the radii of the thesis's annuli, enough to draw the particles and
/// to find their contacts within a contact distance of 1.1 d).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frames {
    /// Coordinates per particle (2 or 3).
    pub dim: usize,
    /// Time of each frame.
    pub t: Vec<f64>,
    /// Collisions per particle at each frame.
    pub cpp: Vec<f64>,
    /// Per frame, every particle's coordinates in order, `[x0, y0, x1, y1, ...]`.
    pub positions: Vec<Vec<f32>>,
}

impl Frames {
    /// The (x, y) centres of frame `k`.
    pub fn xy(&self, k: usize) -> Vec<(f64, f64)> {
        self.positions[k]
            .chunks_exact(self.dim)
            .map(|c| (c[0] as f64, c[1] as f64))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectrum_mean_over_batches_weights_by_snapshots() {
        // Batch 0: 1 snapshot of power 2; batch 1: 3 snapshots summing to 12. Over both the
        // mean per snapshot is 14 / 4 = 3.5; over the second alone 4; past the batches, none.
        let sums = SpectrumSums {
            nx: 1,
            ny: 1,
            snapshots: 4,
            power: vec![14.0],
            batches: vec![
                SpectrumBatch {
                    snapshots: 1,
                    power: vec![2.0],
                },
                SpectrumBatch {
                    snapshots: 3,
                    power: vec![12.0],
                },
            ],
        };
        assert_eq!(sums.mean_over(0..2), Some(vec![3.5]));
        assert_eq!(sums.mean_over(1..2), Some(vec![4.0]));
        assert_eq!(sums.mean_over(1..3), None);
        assert_eq!(sums.mean_over(1..1), None);
    }
}
