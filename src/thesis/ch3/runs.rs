//! The settings every chapter-3 annulus run shares ([`MmCommon`], read from the profile's
//! `shared: { "mm": (...) }` block) and [`MmCommon::run`], the one constructor of those runs:
//! every stage asking for the same (N, Omega, dr_tol, T_w) builds an identical [`RunConfig`],
//! so the pipeline computes it once (the three states of Fig. 3.8 serve fig3_08 to fig3_12).

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use crate::analysis::{key, Key, RunSet};
use crate::pipeline::Profile;
use crate::scenes::{
    CollisionModel, Init, ObserveConfig, OuterWall, RunConfig, RunLength, SceneConfig, WallKind,
};

/// One annulus of the Minguito & Meerson set-up: N disks, radius ratio Omega = R_o / R_i.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MmCase {
    /// Particles.
    pub n: usize,
    /// Omega = R_o / R_i.
    pub omega: f64,
}

/// Settings shared by every chapter-3 annulus run at a profile: the profile's `shared` block
/// `"mm"`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MmCommon {
    /// Inner radius R_i (the thesis: 22).
    pub r_in: f64,
    /// Restitution coefficient (the thesis: 0.92).
    pub e_n: f64,
    /// Temperature T_w of the thermal inner wall (the thesis's T_0; not given: our choice).
    pub t_wall: f64,
    /// TC-rule time t_c (as chapter 2: 1e-9).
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
    /// Radial bin width in d (bins = gap / width, rounded).
    pub bin_width: f64,
    /// Particle snapshots kept per run (one per batch when equal to `batches`).
    pub frames: usize,
    /// The three states of Figs. 3.8 and 3.9, in the thesis's order (a), (b), (c).
    pub states: Vec<MmCase>,
}

/// The three panels of Fig. 3.8.
pub const STATE_NAMES: [&str; 3] = ["a", "b", "c"];

/// A chapter-3 stage's parameters: its own profile block `own` plus the profile's shared
/// [`MmCommon`], filled in by [`Mm::load`].
#[derive(Clone, Debug, Deserialize)]
#[serde(transparent)]
pub struct Mm<P> {
    /// The stage's own block.
    pub own: P,
    #[serde(skip)]
    common: Option<MmCommon>,
}

impl<P> Mm<P> {
    /// Attach the profile's `shared.mm` block.
    pub fn load(self, profile: &Profile) -> Result<Self> {
        Ok(Mm {
            own: self.own,
            common: Some(profile.shared("mm")?),
        })
    }

    /// The shared settings (filled in by [`Mm::load`]).
    pub fn common(&self) -> &MmCommon {
        self.common
            .as_ref()
            .expect("Mm::common before Mm::load: the stage's with_shared must call load")
    }
}

/// The name of an overlap tolerance in run keys and labels: `engine default` (no tolerance:
/// every approaching pair in contact collides), or dr_tol of (3.32).
pub fn tol_name(dr_tol: Option<f64>) -> String {
    match dr_tol {
        None => "engine default".to_string(),
        Some(0.0) => "0".to_string(),
        Some(x) => format!("{x:e}"),
    }
}

/// What a run records.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Records {
    /// Radial bins, collision intervals and particle frames (the figures' runs).
    Profiles,
    /// Collision intervals only (the overlap counts of Table 3.1).
    Counts,
}

impl MmCommon {
    /// Radius ratio Omega = R_o / R_i to the outer radius.
    pub fn r_out(&self, case: &MmCase) -> f64 {
        self.r_in * case.omega
    }

    /// The shared run length.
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

    /// The run of `case` with overlap tolerance `dr_tol` at wall temperature `t_wall`, its
    /// length `length`, recording `records`; its key names N, Omega, T_w and dr_tol.
    pub fn run(
        &self,
        case: &MmCase,
        dr_tol: Option<f64>,
        t_wall: f64,
        length: RunLength,
        records: Records,
    ) -> (Key, RunConfig) {
        let r_out = self.r_out(case);
        let bins = ((r_out - self.r_in) / self.bin_width).round().max(1.0) as usize;
        let observe = match records {
            Records::Profiles => ObserveConfig {
                radial_bins: Some(bins),
                collision_intervals: true,
                frames: Some(self.frames),
                ..Default::default()
            },
            Records::Counts => ObserveConfig {
                collision_intervals: true,
                ..Default::default()
            },
        };
        let cfg = RunConfig {
            scene: SceneConfig::Annulus2d {
                n: case.n,
                r_in: self.r_in,
                r_out,
                omega_in: 0.0,
                t_wall,
                outer: OuterWall::Specular,
                omega_out: 0.0,
                inner: WallKind::Thermal,
            },
            model: CollisionModel {
                e_n: self.e_n,
                tc: self.tc,
                dr_tol,
                init: Init::Random,
            },
            length,
            observe,
            replica: 0,
        };
        let k = key!(
            n = case.n,
            omega = case.omega,
            t_wall = t_wall,
            dr_tol = tol_name(dr_tol)
        );
        (k, cfg)
    }

    /// The figures' run of `case` at the shared length and wall temperature.
    pub fn profile_run(&self, case: &MmCase, dr_tol: Option<f64>) -> (Key, RunConfig) {
        self.run(case, dr_tol, self.t_wall, self.length(), Records::Profiles)
    }

    /// The three states of Fig. 3.8 at `dr_tol`, keyed `state = a, b, c` as well; an error
    /// unless the profile lists exactly three.
    pub fn state_runs(&self, dr_tol: Option<f64>) -> Result<RunSet> {
        if self.states.len() != 3 {
            bail!(
                "shared.mm lists {} states; Fig. 3.8 has three, (a), (b), (c)",
                self.states.len()
            );
        }
        let mut set = RunSet::new();
        for (name, case) in STATE_NAMES.iter().zip(&self.states) {
            let (k, cfg) = self.profile_run(case, dr_tol);
            set.push(k.with("state", *name), cfg);
        }
        for name in STATE_NAMES {
            set = set.require(key!(state = name));
        }
        Ok(set)
    }

    /// The case of state `name` (`a`, `b` or `c`).
    pub fn state(&self, name: &str) -> Result<&MmCase> {
        STATE_NAMES
            .iter()
            .position(|s| *s == name)
            .and_then(|i| self.states.get(i))
            .ok_or_else(|| anyhow::anyhow!("no state `{name}` in shared.mm"))
    }

    /// `N = 6320, Omega = 6 (nu_av = 0.093)`.
    pub fn label(&self, case: &MmCase) -> String {
        let r_out = self.r_out(case);
        let nu = case.n as f64 / (4.0 * (r_out * r_out - self.r_in * self.r_in));
        format!("N = {}, Omega = {} (nu_av = {nu:.3})", case.n, case.omega)
    }
}
