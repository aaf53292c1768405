//! The systems and metrics of the seed replicas, shared by the `seeds` and `conv` stages
//! (issues 29 and 30): how a system's configuration is built (by the constructor its owning
//! stage uses, so replica 0 is that stage's own cache entry) and how each metric is estimated
//! (by the estimator that stage uses, with the error it carries).

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use super::boxes;
use crate::analysis::cylinder::field_of;
use crate::analysis::relaxation::{window_energy, window_mean, BLOCKS};
use crate::analysis::seed_ratio::ReplicaValue;
use crate::analysis::temperature::shape;
use crate::analysis::Estimate;
use crate::pipeline::{Profile, Run};
use crate::scenes::{Ends, RunConfig, SceneConfig};
use crate::thesis::ch2::channel::{channel_run, ChannelCommon, Sweep};
use crate::thesis::ch4::runs::{TcCommon, WIDE};
use crate::thesis::ch5::Common as CylinderCommon;

/// How one system's configuration is built: by the constructor its owning stage uses. Told
/// apart by their fields (profile values carry no enum names).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum System {
    /// The e_n-sweep channel of Figs. 2.17-2.19 ([`ChannelCommon::en_sweep`]) at one e_n.
    Sweep(SweepSystem),
    /// A chapter-2 channel of the Kn sweeps and profile runs ([`channel_run`]).
    Channel(ChannelSystem),
    /// A chapter-4 grid run ([`TcCommon::run`]).
    Annulus(AnnulusSystem),
    /// A `box_eos` run ([`boxes::Params::run`]).
    Box(BoxSystem),
    /// A chapter-5 case ([`CylinderCommon::config`]) on its own run length.
    Cylinder(CylinderSystem),
}

/// See [`System::Channel`]: W/d, N at L/d = 500, beta_w, e_n.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelSystem {
    pub width: f64,
    pub n: usize,
    pub beta_w: f64,
    pub e_n: f64,
}

/// See [`System::Sweep`]: the channel (L/d, W/d, N exact), beta_w, e_n, spectrum grid.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSystem {
    pub length: f64,
    pub width: f64,
    pub n: usize,
    pub beta_w: f64,
    pub e_n: f64,
    pub spectrum: (usize, usize),
}

/// See [`System::Annulus`]: density index into `shared.tc.densities`, the wide gap, e_n, the
/// snapshot omega_i.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnnulusSystem {
    pub density: usize,
    pub e_n: f64,
}

/// See [`System::Box`]: dimension and packing fraction (N from `box_eos`'s block).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSystem {
    pub dim: usize,
    pub nu: f64,
}

/// See [`System::Cylinder`]: L/d_w, periodic (else reflecting) ends, e_n, at the profile's
/// omega_i.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderSystem {
    pub aspect: f64,
    pub periodic: bool,
    pub e_n: f64,
}

/// A metric a stage decides on, with the estimator that stage uses; named in a profile by
/// its [`Metric::name`] (profile values carry no enum names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, Serialize)]
#[serde(try_from = "String")]
pub enum Metric {
    /// Flow rate Q (2.16), batch means.
    Q,
    /// Slip velocity U_slip (2.18), batch means.
    USlip,
    /// Excess temperature Delta T (2.21), jackknife over batches ([`shape`]).
    DeltaT,
    /// T''(0) (2.22), jackknife over batches.
    T2,
    /// Centreline temperature T_0, jackknife over batches.
    T0,
    /// Centreline Knudsen number Kn_0, jackknife over batches.
    Kn0,
    /// Delta T / Fr_0^2 (2.26), jackknife over batches.
    DeltaTFr0,
    /// Mean kinetic energy per particle over the sampling window, [`BLOCKS`] block means
    /// ([`window_mean`]).
    E,
    /// Mean radial position of the particles as a fraction of the gap, batch means.
    MeanRadius,
    /// Compressibility factor Z = P/(n T), batch means times the blocking factor.
    Z,
    /// Debiased leading-mode vortex strength of a chapter-5 run (rule 6), batch means times
    /// the blocking factor ([`crate::analysis::cylinder::Field::strength`]).
    VortexStrength,
}

const METRICS: [Metric; 11] = [
    Metric::Q,
    Metric::USlip,
    Metric::DeltaT,
    Metric::T2,
    Metric::T0,
    Metric::Kn0,
    Metric::DeltaTFr0,
    Metric::E,
    Metric::MeanRadius,
    Metric::Z,
    Metric::VortexStrength,
];

impl TryFrom<String> for Metric {
    type Error = String;

    fn try_from(name: String) -> Result<Metric, String> {
        METRICS
            .into_iter()
            .find(|m| m.name() == name)
            .ok_or_else(|| {
                let names: Vec<&str> = METRICS.iter().map(|m| m.name()).collect();
                format!("unknown metric {name:?}; allowed: {}", names.join(", "))
            })
    }
}

impl Metric {
    /// The name a profile gives it.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Q => "Q",
            Metric::USlip => "U_slip",
            Metric::DeltaT => "Delta T",
            Metric::T2 => "T''(0)",
            Metric::T0 => "T_0",
            Metric::Kn0 => "Kn_0",
            Metric::DeltaTFr0 => "Delta T/Fr_0^2",
            Metric::E => "E",
            Metric::MeanRadius => "mean radius",
            Metric::Z => "Z",
            Metric::VortexStrength => "vortex strength",
        }
    }

    /// The metric of one replica with the standard error and batch count its stage uses.
    pub fn of(self, run: &Run) -> Result<ReplicaValue> {
        let from = |e: Estimate, batches: usize| ReplicaValue {
            value: e.value,
            stderr: e.stderr,
            batches,
        };
        let mean_err = |m: crate::observe::stats::MeanErr| ReplicaValue {
            value: m.mean,
            stderr: m.stderr,
            batches: m.n,
        };
        Ok(match self {
            Metric::Q | Metric::USlip => {
                let s = crate::analysis::channel::analyse(&run.config, &run.result)?;
                mean_err(if self == Metric::Q { s.q } else { s.u_slip })
            }
            Metric::DeltaT | Metric::T2 | Metric::T0 | Metric::Kn0 | Metric::DeltaTFr0 => {
                let s = crate::analysis::channel::analyse(&run.config, &run.result)?;
                let sh = shape(&s)?;
                let e = match self {
                    Metric::DeltaT => sh.delta_t,
                    Metric::T2 => sh.t2,
                    Metric::T0 => sh.t0,
                    Metric::Kn0 => sh.kn0,
                    _ => sh.delta_t_fr0,
                };
                from(e, s.t_batches.len())
            }
            Metric::E => {
                let window = window_energy(&run.result, "run")?;
                from(window_mean(&window), BLOCKS)
            }
            Metric::MeanRadius => {
                mean_err(crate::analysis::radial::analyse(&run.config, &run.result)?.mean_radius())
            }
            Metric::VortexStrength => {
                let SceneConfig::Cylinder3d { omega_in, ends, .. } = run.config.scene else {
                    bail!("vortex strength of a run that is not cylinder3d");
                };
                let field = field_of(&run.result, omega_in, "replica")?.at_ends(ends);
                from(field.strength(ends, None).amplitude, field.batches())
            }
            Metric::Z => {
                let z = run
                    .result
                    .pressure_z
                    .as_ref()
                    .context("box run without Z")?;
                from(crate::analysis::blocking::z_estimate(z), z.batches.len())
            }
        })
    }
}

/// The shared blocks the systems are built from.
#[derive(Clone, Debug)]
pub struct Shared {
    channel: ChannelCommon,
    tc: TcCommon,
    boxes: boxes::Params,
    cylinder: CylinderCommon,
}

impl Shared {
    /// The blocks of `profile`.
    pub fn of(profile: &Profile) -> Result<Shared> {
        let channel: ChannelCommon = profile.shared("channel")?;
        channel.validate()?;
        Ok(Shared {
            channel,
            tc: profile.shared("tc")?,
            boxes: profile.params("box_eos")?,
            cylinder: profile.shared("cylinder")?,
        })
    }

    /// The configuration of replica 0 of `system`: the owning stage's own run, built by the
    /// constructor that stage uses.
    pub fn base(&self, system: &System) -> Result<RunConfig> {
        let s = self;
        Ok(match system {
            System::Channel(c) => channel_run(&s.channel, c.width, c.n, c.beta_w, c.e_n),
            System::Sweep(w) => {
                let sweep = Sweep {
                    length: w.length,
                    width: w.width,
                    n: w.n,
                    e_n: vec![w.e_n],
                };
                let set = s.channel.en_sweep(&sweep, w.beta_w, w.spectrum);
                set.runs
                    .into_iter()
                    .next()
                    .map(|(_, cfg)| cfg)
                    .context("an e_n sweep of one e_n has one run")?
            }
            System::Annulus(a) => {
                if a.density >= s.tc.densities.len() {
                    bail!(
                        "seeds: annulus density index {} beyond shared.tc.densities",
                        a.density
                    );
                }
                s.tc.run(&s.tc.case(a.density, WIDE, a.e_n, s.tc.snapshot_omega))
                    .1
            }
            System::Box(b) => {
                let n = if b.dim == 2 {
                    s.boxes.disks.n
                } else {
                    s.boxes.spheres.n
                };
                s.boxes.run(b.dim, n, b.nu)
            }
            System::Cylinder(c) => {
                let ends = if c.periodic {
                    Ends::Periodic
                } else {
                    Ends::Reflecting
                };
                let spec = s.cylinder.spec(c.aspect, ends, c.e_n);
                s.cylinder.config(&spec, s.cylinder.length_of(&spec))?
            }
        })
    }
}

/// The system a configuration runs, in words (at `ci` a stand-in for the claim's system).
pub fn describe(cfg: &RunConfig) -> String {
    let e_n = cfg.model.e_n;
    match cfg.scene {
        SceneConfig::Channel2d {
            n,
            width,
            length,
            beta_w,
            ..
        } => format!(
            "channel W/d = {width}, L/d = {length}, N = {n}, beta_w = {beta_w}, e_n = {e_n}"
        ),
        SceneConfig::Annulus2d {
            n,
            r_in,
            r_out,
            omega_in,
            ..
        } => format!(
            "annulus R_i = {r_in}, R_o = {r_out}, N = {n}, omega_i = {omega_in}, e_n = {e_n}"
        ),
        SceneConfig::Cylinder3d {
            n,
            r_in,
            r_out,
            length,
            quadrant,
            ..
        } => format!(
            "cylinder R_i = {r_in}, R_o = {r_out}, L = {length}, N = {n}{}, e_n = {e_n}",
            if quadrant { " (quadrant)" } else { "" }
        ),
        ref scene => format!(
            "{}D box, N = {}, nu = {}",
            scene.dim(),
            scene.n(),
            scene.nu_av()
        ),
    }
}
