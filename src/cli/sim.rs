//! `grainflow sim <scene>`: one simulation from command-line options, one JSON object out.

use crate::analysis::torque::{angular_residual, energy_residual, torques, Torques};
use crate::analysis::Estimate;
use crate::pipeline::UserError;
use crate::scenes::{
    self, CollisionModel, Ends, Init, ObserveConfig, RunConfig, RunLength, SceneConfig, WallKind,
};
use anyhow::Result;
use clap::{Args, ValueEnum};
use serde_json::json;
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum SceneKind {
    /// Periodic square or cube (validation; --dim 2|3).
    Box,
    /// Chapter 2: gravity-driven channel with walls at y = +-W/2.
    Channel2d,
    /// Chapters 3-4: 2D annulus between two cylinders (inner thermal and turning by default).
    Annulus2d,
    /// Chapters 3, 5: 3D coaxial cylinders.
    Cylinder3d,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum InitKind {
    Random,
    Lattice,
}

/// What a cylinder's wall does to the particles it meets.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum WallKindArg {
    /// Thermal at --t-wall (3.7)-(3.10), moving with the cylinder.
    Thermal,
    /// Elastic specular reflection.
    Specular,
    /// Rule (2.6) in the wall's frame with tangential restitution --beta-w.
    Rough,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum EndsKind {
    Periodic,
    Reflecting,
}

/// Run one simulation and print its counters and summary as one JSON object.
#[derive(Args, Debug, Clone)]
pub struct SimArgs {
    /// The scene to simulate.
    #[arg(value_enum)]
    pub scene: SceneKind,
    /// Number of particles (or give --nu and let the geometry fix N).
    #[arg(long)]
    pub n: Option<usize>,
    /// Mean packing fraction (box: used with --n; other scenes: sets N from the geometry).
    #[arg(long)]
    pub nu: Option<f64>,
    /// Normal restitution coefficient e_n in (0, 1], rule (2.1).
    #[arg(long = "e-n", default_value_t = 1.0)]
    pub e_n: f64,
    /// Run length in pair collisions per particle; the second half is the averaging window.
    #[arg(long = "collisions-per-particle", default_value_t = 100.0)]
    pub cpp: f64,
    /// Seed of the run's ChaCha8 stream (placement, velocities, thermal walls).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// TC-rule time t_c (Luding & McNamara 1998); 0 turns the rule off.
    #[arg(long, default_value_t = 1e-9)]
    pub tc: f64,
    /// The thesis's overlap tolerance dr_tol of (3.32); off by default (robust contact).
    #[arg(long = "dr-tol")]
    pub dr_tol: Option<f64>,
    /// Initial positions: random insertion, or a lattice melted by the dynamics.
    #[arg(long, value_enum, default_value_t = InitKind::Random)]
    pub init: InitKind,
    /// Include the E(t), T(t) series in the output.
    #[arg(long)]
    pub series: bool,
    /// Print JSON (the only output format; accepted for scripts that pass it).
    #[arg(long)]
    pub json: bool,
    /// box: dimension, 2 or 3.
    #[arg(long, default_value_t = 2)]
    pub dim: usize,
    /// channel2d: width W/d.
    #[arg(long, default_value_t = 62.83)]
    pub width: f64,
    /// channel2d: periodic length L/d (default 500); cylinder3d: axial length (default 100).
    #[arg(long)]
    pub length: Option<f64>,
    /// Wall roughness beta_w in [-1, 1], rule (2.6): the channel's walls, and in annulus2d /
    /// cylinder3d every wall given as `rough` (--inner, --outer), applied in the wall's frame.
    #[arg(long = "beta-w", default_value_t = -0.95, allow_negative_numbers = true)]
    pub beta_w: f64,
    /// channel2d: wall-normal restitution e_w, rule (2.6).
    #[arg(long = "e-w", default_value_t = 1.0)]
    pub e_w: f64,
    /// channel2d: gravity along +x.
    #[arg(long, default_value_t = 1.0)]
    pub g: f64,
    /// annulus2d / cylinder3d: inner radius R_i.
    #[arg(long = "r-in", default_value_t = 25.0)]
    pub r_in: f64,
    /// annulus2d / cylinder3d: outer radius R_o.
    #[arg(long = "r-out", default_value_t = 100.0)]
    pub r_out: f64,
    /// annulus2d / cylinder3d: inner-cylinder angular velocity omega_i (counter-clockwise
    /// positive; the wall moves at omega_i R_i).
    #[arg(
        long = "omega-in",
        default_value_t = 0.1,
        allow_negative_numbers = true
    )]
    pub omega_in: f64,
    /// Thermal-wall temperature T_w.
    #[arg(long = "t-wall", default_value_t = 1.0)]
    pub t_wall: f64,
    /// annulus2d / cylinder3d: outer-cylinder angular velocity omega_o (counter-clockwise
    /// positive; the wall moves at omega_o R_o).
    #[arg(
        long = "omega-out",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub omega_out: f64,
    /// annulus2d / cylinder3d: inner wall rule.
    #[arg(long, value_enum, default_value_t = WallKindArg::Thermal)]
    pub inner: WallKindArg,
    /// annulus2d / cylinder3d: outer wall rule (`--omega-in 0 --outer specular` is Minguito &
    /// Meerson).
    #[arg(long, value_enum, default_value_t = WallKindArg::Thermal)]
    pub outer: WallKindArg,
    /// cylinder3d: axial ends.
    #[arg(long, value_enum, default_value_t = EndsKind::Periodic)]
    pub ends: EndsKind,
    /// cylinder3d: simulate one quarter of the annulus (x, y >= 0) with 90-degree rotating
    /// periodic seams; --n counts the quarter's particles, --nu is unchanged.
    #[arg(long)]
    pub quadrant: bool,
}

/// A bad option: reported on one line, exit code 2.
macro_rules! bad {
    ($($arg:tt)*) => {
        return Err(UserError::new(format!($($arg)*)).into())
    };
}

fn count(n: Option<usize>, nu: Option<f64>, per_unit_nu: f64, scene: &str) -> Result<usize> {
    match (n, nu) {
        (Some(n), _) => Ok(n),
        (None, Some(nu)) if nu > 0.0 && nu.is_finite() => Ok((nu * per_unit_nu).round() as usize),
        (None, Some(nu)) => bad!("invalid --nu {nu}: allowed (0, 0.85)"),
        (None, None) => bad!("missing --n or --nu: {scene} needs one of them"),
    }
}

impl SimArgs {
    /// The radii of annulus2d and cylinder3d, checked before N is derived from the area
    /// between them (a gap of one diameter or less would leave no room and be reported as
    /// N = 0).
    fn check_radii(&self) -> Result<()> {
        if !(self.r_in > 0.0 && self.r_in.is_finite()) {
            bad!("invalid --r-in {}: allowed > 0", self.r_in);
        }
        if !(self.r_out > self.r_in + 1.0 && self.r_out.is_finite()) {
            bad!(
                "invalid --r-out {}: must exceed --r-in by more than one diameter (> {})",
                self.r_out,
                self.r_in + 1.0
            );
        }
        Ok(())
    }

    /// A radial wall of the kind asked for, rough ones with --beta-w.
    fn wall(&self, kind: WallKindArg) -> WallKind {
        match kind {
            WallKindArg::Thermal => WallKind::Thermal,
            WallKindArg::Specular => WallKind::Specular,
            WallKindArg::Rough => WallKind::Rough(self.beta_w),
        }
    }

    /// The run configuration these options describe.
    pub fn config(&self) -> Result<RunConfig> {
        if self.quadrant && !matches!(self.scene, SceneKind::Cylinder3d) {
            bad!("invalid --quadrant: only cylinder3d has the quadrant domain");
        }
        if !(self.cpp > 0.0 && self.cpp.is_finite()) {
            bad!(
                "invalid --collisions-per-particle {}: allowed > 0",
                self.cpp
            );
        }
        let scene = match self.scene {
            SceneKind::Box => SceneConfig::Box {
                dim: self.dim,
                n: self.n.unwrap_or(1000),
                nu: self.nu.unwrap_or(0.1),
            },
            SceneKind::Channel2d => {
                let length = self.length.unwrap_or(500.0);
                let n = count(self.n, self.nu, 4.0 * length * self.width / PI, "channel2d")?;
                SceneConfig::Channel2d {
                    n,
                    width: self.width,
                    length,
                    beta_w: self.beta_w,
                    e_w: self.e_w,
                    g: self.g,
                }
            }
            SceneKind::Annulus2d => {
                self.check_radii()?;
                let area = self.r_out * self.r_out - self.r_in * self.r_in;
                let n = count(self.n, self.nu, 4.0 * area, "annulus2d")?;
                SceneConfig::Annulus2d {
                    n,
                    r_in: self.r_in,
                    r_out: self.r_out,
                    omega_in: self.omega_in,
                    t_wall: self.t_wall,
                    outer: self.wall(self.outer),
                    omega_out: self.omega_out,
                    inner: self.wall(self.inner),
                }
            }
            SceneKind::Cylinder3d => {
                self.check_radii()?;
                let length = self.length.unwrap_or(100.0);
                let sector = if self.quadrant { 0.25 } else { 1.0 };
                let volume = sector * (self.r_out * self.r_out - self.r_in * self.r_in) * length;
                let n = count(self.n, self.nu, 6.0 * volume, "cylinder3d")?;
                let ends = match self.ends {
                    EndsKind::Periodic => Ends::Periodic,
                    EndsKind::Reflecting => Ends::Reflecting,
                };
                SceneConfig::Cylinder3d {
                    n,
                    r_in: self.r_in,
                    r_out: self.r_out,
                    length,
                    omega_in: self.omega_in,
                    t_wall: self.t_wall,
                    ends,
                    quadrant: self.quadrant,
                    omega_out: self.omega_out,
                    inner: self.wall(self.inner),
                    outer: self.wall(self.outer),
                }
            }
        };
        let init = match self.init {
            InitKind::Random => Init::Random,
            InitKind::Lattice => Init::Lattice,
        };
        let half = 0.5 * self.cpp;
        Ok(RunConfig {
            scene,
            model: CollisionModel {
                e_n: self.e_n,
                tc: self.tc,
                dr_tol: self.dr_tol,
                init,
            },
            length: RunLength {
                transient_cpp: half,
                detect_plateau: false,
                max_transient_cpp: half,
                sample_cpp: half,
                snapshot_every_cpp: (half / 20.0).max(1e-3),
                batches: 10,
            },
            observe: ObserveConfig {
                series: true,
                ..Default::default()
            },
            replica: 0,
        })
    }
}

/// Run the simulation and print one JSON object (the contract of issue 2).
pub fn main(args: SimArgs) -> Result<()> {
    let cfg = args.config()?;
    let result = scenes::run(&cfg, args.seed, &|_| {})?;
    let c = &result.counters;
    let mut out = json!({
        "scene": format!("{:?}", args.scene).to_lowercase(),
        "n": c.n,
        "nu_av": cfg.scene.nu_av(),
        "collisions": c.collisions,
        "events": c.events,
        "wall_collisions": c.wall_collisions,
        "cell_crossings": c.cell_crossings,
        "list_rebuilds": c.list_rebuilds,
        "cpu_seconds": c.cpu_seconds,
        "collisions_per_second": c.collisions_per_second,
        "sim_time": c.sim_time,
        "temperature": result.temperature,
        "temperature_final": result.temperature_final,
        "pressure_z": result.pressure_z.as_ref().map(|p| p.mean),
        "pressure_z_stderr": result.pressure_z.as_ref().map(|p| p.stderr),
        "overlaps": c.overlaps,
        "energy_drift": result.energy_drift,
        "min_collision_interval": c.min_collision_interval,
        "tc_activations": c.tc_activations,
    });
    if let Some(x) = &result.wall_exchange {
        let t = torques(x);
        let pick = |f: fn(&Torques) -> Estimate| t.as_ref().map(f);
        out["torque_inner"] = json!(pick(|t| t.inner).map(|e| e.value));
        out["torque_inner_stderr"] = json!(pick(|t| t.inner).map(|e| e.stderr));
        out["torque_outer"] = json!(pick(|t| t.outer).map(|e| e.value));
        out["torque_outer_stderr"] = json!(pick(|t| t.outer).map(|e| e.stderr));
        out["energy_books_residual"] = json!(energy_residual(&x.window));
        out["angular_books_residual"] = json!(angular_residual(&x.window));
    }
    if args.series {
        if let Some(s) = &result.series {
            out["series"] = json!({ "t": s.t, "temperature": s.temperature, "energy": s.energy });
        }
    }
    println!("{out}");
    Ok(())
}
