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
