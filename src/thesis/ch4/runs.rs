//! The settings every chapter-4 run shares ([`TcCommon`], read from the profile's
//! `shared: { "tc": (...) }` block) and the one constructor of those runs, [`TcCommon::run`]:
//! every stage asking for the same case builds an identical [`RunConfig`], so the pipeline
//! computes it once (the grid of Tables 4.1-4.3 serves the tables, the profile figures, the
//! snapshots and the overlap figures).
//!
//! The grid is nu_av x d_w x e_n x omega_i, R_o = 100, omega_o = 0, both walls thermal at T_w;
//! the centre-of-mass series (4.3)-(4.4) are separate, longer runs from the initial state.

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use crate::analysis::{key, Key, RunSet};
use crate::pipeline::{Profile, Run};
use crate::scenes::{
    CollisionModel, Init, ObserveConfig, OuterWall, RunConfig, RunLength, SceneConfig, WallKind,
};

/// One mean density of Tables 4.1-4.3 with the tables' N for the wide and the narrow gap.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Density {
    /// nu_av.
    pub nu_av: f64,
    /// N for each gap of [`TcCommon::gaps`] (the tables: 1888 / 396, 3788 / 780, 15072 / 3036).
    pub n: Vec<usize>,
}

/// The centre-of-mass runs of Figs. 4.17-4.24.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CmRuns {
    /// Start of the series, collisions per particle: recorded like the rest, but with the
    /// snapshot spacing following the collision rate (the system heats or cools from its
    /// initial state), so that the sampling window's fixed spacing is set from the rate
    /// reached by then rather than the initial one.
    pub transient_cpp: f64,
    /// The rest of the series, collisions per particle (the thesis, both parts together:
    /// 40000).
    pub sample_cpp: f64,
    /// Spacing of the series' points, collisions per particle.
    pub snapshot_every_cpp: f64,
    /// Snapshots drawn per run (the thesis: 4).
    pub frames: usize,
    /// Inner angular velocities run, lowest first (the thesis: 0.1 and 1), each at e_n = 0.6
    /// and 0.99.
    pub omega: Vec<f64>,
}

/// Settings shared by every chapter-4 run at a profile: the profile's `shared` block `"tc"`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TcCommon {
    /// Outer radius R_o (the thesis: 100).
    pub r_out: f64,
    /// Gap widths d_w = R_o - R_i: the wide gap first, then the narrow (the thesis: 75, 10).
    pub gaps: Vec<f64>,
    /// The mean densities, in the thesis's order (0.05, 0.1, 0.4).
    pub densities: Vec<Density>,
    /// Restitution coefficients: the dissipative, the mild and the elastic (0.6, 0.99, 1).
    pub e_n: Vec<f64>,
    /// Inner angular velocities, increasing (0.05, 0.1, 0.5, 1).
    pub omega: Vec<f64>,
    /// The omega_i of the snapshots and of the overlap runs (the thesis: 0.1).
    pub snapshot_omega: f64,
    /// Wall temperature T_w (not given by the thesis: our choice).
    pub t_wall: f64,
    /// A second wall temperature, run once to show what the choice changes.
    pub t_wall_check: f64,
    /// The T_w sweep at Fig. 4.24's point (nu_av = 0.4, d_w = 75, e_n = 0.99, omega_i = 1),
    /// highest first, [`TcCommon::t_wall`] included: the collision rate at each, against the
    /// thesis's bound ([`super::wall_temperature`]).
    pub t_wall_sweep: Vec<f64>,
    /// The T_w of the reruns that judge the T_w-dependent parts a second time: the largest
    /// swept T_w whose collision rate is within the thesis's bound, as measured at this profile
    /// (the stages recompute the selection and say so when it differs).
    pub t_wall_low: f64,
    /// TC-rule time t_c.
    pub tc: f64,
    /// Minimum transient, collisions per particle.
    pub transient_cpp: f64,
    /// Extend the transient until E(t) has a plateau.
    pub detect_plateau: bool,
    /// Longest transient, collisions per particle.
    pub max_transient_cpp: f64,
    /// Sampling window, collisions per particle.
    pub sample_cpp: f64,
    /// Snapshot spacing, collisions per particle.
    pub snapshot_every_cpp: f64,
    /// Batches for batch-means errors.
    pub batches: usize,
    /// Radial bins across each gap of [`TcCommon::gaps`] (the thesis, line 803: bins wider
    /// than a particle, so at most 9 across d_w = 10).
    pub bins: Vec<usize>,
    /// Particle frames kept per grid run (the cluster measures over time).
    pub frames: usize,
    /// Independent seeds of the clustering runs (C4.4).
    pub seeds: usize,
    /// The overlap tolerance of sec. 4.2 (the thesis: 1e-12).
    pub dr_tol: f64,
    /// The centre-of-mass runs.
    pub cm: CmRuns,
}

/// Index of the dissipative, mild and elastic restitution coefficient in [`TcCommon::e_n`].
pub const DISSIPATIVE: usize = 0;
/// See [`DISSIPATIVE`].
pub const MILD: usize = 1;
/// See [`DISSIPATIVE`].
pub const ELASTIC: usize = 2;
/// Index of the wide and the narrow gap in [`TcCommon::gaps`].
pub const WIDE: usize = 0;
/// See [`WIDE`].
pub const NARROW: usize = 1;

/// One run of the chapter: density and gap by index, e_n, omega_i and the rest by value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    /// Index into [`TcCommon::densities`].
    pub nu: usize,
    /// Index into [`TcCommon::gaps`].
    pub gap: usize,
    /// Restitution coefficient.
    pub e_n: f64,
    /// Inner angular velocity.
    pub omega: f64,
    /// Overlap tolerance (3.32); `None` for the engine's default.
    pub dr_tol: Option<f64>,
    /// Wall temperature.
    pub t_wall: f64,
    /// Independent seed: the run's replica index ([`RunConfig::replica`]; 0 for the shared
    /// runs).
    pub seed: usize,
}

/// The name of an overlap tolerance in keys and labels.
pub fn tol_name(dr_tol: Option<f64>) -> String {
    match dr_tol {
        None => "engine default".to_string(),
        Some(0.0) => "0".to_string(),
        Some(x) => format!("{x:e}"),
    }
}

/// A chapter-4 stage's parameters: its own profile block plus the shared [`TcCommon`].
#[derive(Clone, Debug, Deserialize)]
#[serde(transparent)]
pub struct Tc<P> {
    /// The stage's own block.
    pub own: P,
    #[serde(skip)]
    common: Option<TcCommon>,
}

impl<P> Tc<P> {
    /// Attach the profile's `shared.tc` block, checked.
    pub fn load(self, profile: &Profile) -> Result<Self> {
        let c: TcCommon = profile.shared("tc")?;
        c.check()?;
        Ok(Tc {
            own: self.own,
            common: Some(c),
        })
    }

    /// The shared settings (filled in by [`Tc::load`]).
    pub fn common(&self) -> &TcCommon {
        self.common
            .as_ref()
            .expect("Tc::common before Tc::load: the stage's with_shared must call load")
    }
}

impl TcCommon {
    fn check(&self) -> Result<()> {
        if self.gaps.len() != 2 || self.e_n.len() != 3 || self.densities.len() != 3 {
            bail!("shared.tc: two gaps (wide, narrow), three e_n (0.6, 0.99, 1) and three densities needed");
        }
        if self.densities.iter().any(|d| d.n.len() != 2) {
            bail!("shared.tc: each density lists N for both gaps");
        }
        if self.bins.len() != self.gaps.len() {
            bail!("shared.tc: one bin count per gap");
        }
        if let Some((g, b)) = self
            .gaps
            .iter()
            .zip(&self.bins)
            .find(|(&g, &b)| b == 0 || g / b as f64 <= 1.0)
        {
            bail!("shared.tc: {b} bins across d_w = {g} are not wider than a particle (the thesis, line 803: w_r > d_p)");
        }
        if !self.t_wall_sweep.contains(&self.t_wall)
            || !self.t_wall_sweep.contains(&self.t_wall_low)
        {
            bail!("shared.tc: t_wall_sweep must hold t_wall and t_wall_low");
        }
        if self.cm.omega.len() != 2 {
            bail!("shared.tc.cm: two omega_i (the thesis: 0.1 and 1)");
        }
        if self.omega.windows(2).any(|w| w[0] >= w[1]) || self.omega.is_empty() {
            bail!("shared.tc: omega must be non-empty and increasing");
        }
        Ok(())
    }

    /// The grid case at density `nu`, gap `gap`, e_n and omega_i, engine default, T_w.
    pub fn case(&self, nu: usize, gap: usize, e_n: f64, omega: f64) -> Case {
        Case {
            nu,
            gap,
            e_n,
            omega,
            dr_tol: None,
            t_wall: self.t_wall,
            seed: 0,
        }
    }

    /// `case` at wall temperature `t_wall`.
    pub fn at_t_wall(&self, case: &Case, t_wall: f64) -> Case {
        Case { t_wall, ..*case }
    }

    /// nu_av of density `nu`.
    pub fn nu_av(&self, nu: usize) -> f64 {
        self.densities[nu].nu_av
    }

    /// The grid runs' length.
    pub fn length(&self) -> RunLength {
        RunLength {
            transient_cpp: self.transient_cpp,
            detect_plateau: self.detect_plateau,
            max_transient_cpp: self.max_transient_cpp,
            sample_cpp: self.sample_cpp,
            snapshot_every_cpp: self.snapshot_every_cpp,
            batches: self.batches,
        }
    }

    fn scene(&self, case: &Case) -> SceneConfig {
        let d_w = self.gaps[case.gap];
        SceneConfig::Annulus2d {
            n: self.densities[case.nu].n[case.gap],
            r_in: self.r_out - d_w,
            r_out: self.r_out,
            omega_in: case.omega,
            t_wall: case.t_wall,
            outer: OuterWall::Thermal,
            omega_out: 0.0,
            inner: WallKind::Thermal,
        }
    }

    fn model(&self, case: &Case) -> CollisionModel {
        CollisionModel {
            e_n: case.e_n,
            tc: self.tc,
            dr_tol: case.dr_tol,
            init: Init::Random,
        }
    }

    fn key(&self, case: &Case, series: &str) -> Key {
        key!(
            series = series,
            nu_av = self.nu_av(case.nu),
            d_w = self.gaps[case.gap],
            e_n = case.e_n,
            omega_i = case.omega,
            t_wall = case.t_wall,
            dr_tol = tol_name(case.dr_tol),
            seed = case.seed
        )
    }

    /// A profile run: radial bins, E(t), collision intervals and particle frames.
    pub fn run(&self, case: &Case) -> (Key, RunConfig) {
        let cfg = RunConfig {
            scene: self.scene(case),
            model: self.model(case),
            length: self.length(),
            observe: ObserveConfig {
                series: true,
                radial_bins: Some(self.bins[case.gap]),
                collision_intervals: true,
                frames: Some(self.frames),
                ..Default::default()
            },
            replica: case.seed,
        };
        (self.key(case, "grid"), cfg)
    }

    /// A centre-of-mass run of Figs. 4.17-4.24: the series from the initial state.
    pub fn cm_run(&self, case: &Case) -> (Key, RunConfig) {
        let cfg = RunConfig {
            scene: self.scene(case),
            model: self.model(case),
            length: RunLength {
                transient_cpp: self.cm.transient_cpp,
                detect_plateau: false,
                max_transient_cpp: self.cm.transient_cpp,
                sample_cpp: self.cm.sample_cpp,
                snapshot_every_cpp: self.cm.snapshot_every_cpp,
                batches: self.batches,
            },
            observe: ObserveConfig {
                frames: Some(self.cm.frames),
                centre_of_mass: true,
                ..Default::default()
            },
            replica: case.seed,
        };
        (self.key(case, "cm"), cfg)
    }

    /// Every grid run at density `nu` (both gaps, every e_n and omega_i).
    pub fn grid(&self, nu: usize) -> RunSet {
        let mut set = RunSet::new();
        for gap in [WIDE, NARROW] {
            for &e in &self.e_n {
                for &w in &self.omega {
                    let (k, cfg) = self.run(&self.case(nu, gap, e, w));
                    set.push(k, cfg);
                }
            }
        }
        set
    }

    /// Look up the run of `case`.
    pub fn get<'a>(&self, r: &crate::analysis::Keyed<'a, Run>, case: &Case) -> Result<&'a Run> {
        r.one(&self.run(case).0)
    }

    /// `nu_av = 0.05, d_w = 75, e_n = 0.6, omega_i = 0.1`.
    pub fn label(&self, case: &Case) -> String {
        format!(
            "nu_av = {}, d_w = {}, e_n = {}, omega_i = {}",
            self.nu_av(case.nu),
            self.gaps[case.gap],
            case.e_n,
            case.omega
        )
    }
}

/// Add the runs of `other` whose keys `set` does not hold yet (the T_w sweep and the reruns
/// at t_wall_low share runs with the grid when a T_w coincides).
pub fn add_new(set: &mut RunSet, other: RunSet) {
    for (k, cfg) in other.runs {
        if !set.runs.iter().any(|(have, _)| *have == k) {
            set.push(k, cfg);
        }
    }
}

/// The run's label when it missed its E(t) plateau, for [`crate::analysis::Test::gated`].
pub fn unsteady(run: &Run, label: &str) -> Vec<String> {
    (!run.result.transient.plateau_reached)
        .then(|| label.to_string())
        .into_iter()
        .collect()
}
