//! Declarative run configuration: what one simulation is. A `RunConfig` is serialised to
//! canonical RON and hashed to identify the run in the cache, so every field that changes the
//! physics or the observables lives here, and nothing else does.

use serde::{Deserialize, Serialize};

/// One simulation: a scene, the collision model, run length and the observables to collect.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    pub scene: SceneConfig,
    pub model: CollisionModel,
    pub length: RunLength,
    pub observe: ObserveConfig,
    /// Replica index: an independent seed of the same system. A run's seed derives from the
    /// canonical text of its configuration ([`crate::pipeline::key`]), so replica r > 0 has
    /// its own seed and nothing else differs; replica 0 is left out of the text, so every
    /// configuration without replicas keeps its text, its hash and its seed.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub replica: usize,
}

/// Whether a replica index is the default 0 (left out of the configuration's text).
fn is_zero(r: &usize) -> bool {
    *r == 0
}

/// The geometry and driving of the system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum SceneConfig {
    /// Periodic square (D = 2) or cube (D = 3) at packing fraction `nu`; validation scene.
    Box { dim: usize, n: usize, nu: f64 },
    /// Chapter 2: channel of width `width` (walls at y = +-W/2), periodic length `length`,
    /// gravity `g` along +x, wall rule (2.6) with `beta_w`, `e_w`.
    Channel2d {
        n: usize,
        width: f64,
        length: f64,
        beta_w: f64,
        e_w: f64,
        g: f64,
    },
    /// Chapters 3-4: annulus R_i < r < R_o, the inner cylinder turning at `omega_in` and the
    /// outer at `omega_out` (counter-clockwise positive), each wall thermal at `t_wall`,
    /// specular or rough ([`WallKind`]). The chapters' annuli have a thermal inner wall and
    /// an outer one at rest; the fields that say otherwise are left out of the configuration's
    /// text when at those values, so existing runs keep their hash and seed.
    Annulus2d {
        n: usize,
        r_in: f64,
        r_out: f64,
        omega_in: f64,
        t_wall: f64,
        outer: OuterWall,
        #[serde(default, skip_serializing_if = "is_at_rest")]
        omega_out: f64,
        #[serde(default, skip_serializing_if = "WallKind::is_thermal")]
        inner: WallKind,
    },
    /// Chapters 3, 5: coaxial cylinders of length `length`, thermal radial walls, the inner
    /// turning at `omega_in`; with `quadrant`, one quarter of the annulus (x, y >= 0) with
    /// 90-degree rotating periodic seams (Hirshfeld & Rapaport 1998), `n` counting the
    /// quarter's particles. The outer cylinder may turn at `omega_out` and either wall be
    /// specular or rough ([`WallKind`]); those fields are left out of the configuration's
    /// text at their defaults (outer at rest, both thermal), so existing runs keep their seed.
    Cylinder3d {
        n: usize,
        r_in: f64,
        r_out: f64,
        length: f64,
        omega_in: f64,
        t_wall: f64,
        ends: Ends,
        #[serde(default)]
        quadrant: bool,
        #[serde(default, skip_serializing_if = "is_at_rest")]
        omega_out: f64,
        #[serde(default, skip_serializing_if = "WallKind::is_thermal")]
        inner: WallKind,
        #[serde(default, skip_serializing_if = "WallKind::is_thermal")]
        outer: WallKind,
    },
    /// Hand-placed disks in a periodic square of side `side`, positions `r` and velocities
    /// `v` given, followed to time `t_end` with `checks` synchronised checks of the closest
    /// pair distance: the engine's round-off cases (grazing and touching pairs). The run ends
    /// at `t_end`, so its [`RunLength`] must be [`RunLength::NONE`].
    Placed2d {
        side: f64,
        r: Vec<[f64; 2]>,
        v: Vec<[f64; 2]>,
        t_end: f64,
        checks: usize,
    },
}

/// What a cylinder of an annulus or a Taylor-Couette cell does to the particles it meets.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum WallKind {
    /// Thermal at `t_wall` (3.7)-(3.10), moving with the cylinder.
    #[default]
    Thermal,
    /// Elastic specular reflection.
    Specular,
    /// Rule (2.6) (thesis line 366, e_w = 1) in the wall's frame with tangential restitution
    /// beta_w in [-1, 1]: -1 is specular, 1 reverses the velocity relative to the wall.
    Rough(f64),
}

impl WallKind {
    fn is_thermal(&self) -> bool {
        *self == WallKind::Thermal
    }

    /// Reject a rough wall's beta_w outside [-1, 1], naming the wall's field.
    fn validate(self, field: &'static str) -> Result<(), SimError> {
        match self {
            WallKind::Rough(beta_w) => check(
                (-1.0..=1.0).contains(&beta_w),
                field,
                beta_w,
                "Rough(beta_w) with beta_w in [-1, 1]",
            ),
            WallKind::Thermal | WallKind::Specular => Ok(()),
        }
    }
}

/// The outer wall's kind: the name the annulus's `outer` field has always had.
pub type OuterWall = WallKind;

/// Whether a cylinder's angular speed is the default 0, at rest (left out of the text).
fn is_at_rest(x: &f64) -> bool {
    *x == 0.0
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Ends {
    Periodic,
    Reflecting,
}

/// Pair rule (2.1) with constant `e_n` and the TC-rule time `tc` (0 = off); optional thesis
/// overlap tolerance (3.32).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionModel {
    pub e_n: f64,
    pub tc: f64,
    pub dr_tol: Option<f64>,
    pub init: Init,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Init {
    Random,
    Lattice,
}

/// How long to run. Collisions are pair collisions; wall collisions are counted separately.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunLength {
    /// Transient discarded before sampling, in collisions per particle. With `detect_plateau`
    /// this is the minimum; the transient is extended (up to `max_transient_cpp`) until E(t)
    /// has reached a plateau.
    pub transient_cpp: f64,
    pub detect_plateau: bool,
    pub max_transient_cpp: f64,
    /// Sampling window after the transient, in collisions per particle.
    pub sample_cpp: f64,
    /// Snapshot spacing in collisions per particle (converted once to a fixed time step).
    pub snapshot_every_cpp: f64,
    /// Number of batches for batch-means error estimates.
    pub batches: usize,
}

impl RunLength {
    /// No transient and no sampling window: the length of a run that ends at its own time
    /// (a [`SceneConfig::Placed2d`] run).
    pub const NONE: RunLength = RunLength {
        transient_cpp: 0.0,
        detect_plateau: false,
        max_transient_cpp: 0.0,
        sample_cpp: 0.0,
        snapshot_every_cpp: 0.0,
        batches: 0,
    };
}

/// Observables to collect; a stage asks only for what it reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ObserveConfig {
    /// E(t) and T(t) time series, one point per snapshot (transient included).
    pub series: bool,
    /// Channel: `bins` slabs across the width (2.9)-(2.11), pressure tensor, mean free path.
    pub channel_bins: Option<usize>,
    /// Channel: coarse-grained density power spectrum (2.27)-(2.28) on an nx x ny grid.
    pub spectrum: Option<(usize, usize)>,
    /// Annulus / cylinder: radial bins (3.19)-(3.22).
    pub radial_bins: Option<usize>,
    /// Cylinder: axial bins for (r, z) fields.
    pub axial_bins: Option<usize>,
    /// Record every pair-collision interval (time since the particle's previous collision)
    /// into a log-spaced histogram.
    pub collision_intervals: bool,
    /// Record a detected inelastic collapse as the run's outcome
    /// ([`crate::observe::result::RunResult::collapse`]), ending the run there, instead of
    /// failing the run: for runs whose purpose is to show the collapse (the `stiff` stage's
    /// runs without the TC-rule). Not serialised when off, so other runs keep their hash.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub collapse: bool,
    /// Record the particle positions at this many equally spaced sampling snapshots
    /// ([`crate::observe::result::Frames`]). Left out of the configuration's text when unset,
    /// so the runs that do not ask for it keep their hash and seed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frames: Option<usize>,
    /// Record the centre of mass (4.3) at every snapshot, transient included
    /// ([`crate::observe::result::CentreOfMass`]). Not serialised when off, so other runs keep
    /// their hash and seed.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub centre_of_mass: bool,
}

use super::SimError;

/// Most disks a placed2d scene takes (its checks compare every pair).
const PLACED_MAX: usize = 64;

fn check(ok: bool, field: &'static str, value: f64, allowed: &'static str) -> Result<(), SimError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SimError::invalid(field, value, allowed))
    }
}

impl RunConfig {
    /// Reject out-of-range fields with the field name and the allowed range.
    pub fn validate(&self) -> Result<(), SimError> {
        self.scene.validate()?;
        let m = &self.model;
        check(m.e_n > 0.0 && m.e_n <= 1.0, "e_n", m.e_n, "(0, 1]")?;
        check(m.tc >= 0.0, "tc", m.tc, ">= 0")?;
        if let Some(tol) = m.dr_tol {
            check((0.0..0.1).contains(&tol), "dr_tol", tol, "[0, 0.1)")?;
        }
        let l = &self.length;
        if let SceneConfig::Placed2d { .. } = self.scene {
            let bare = *l == RunLength::NONE && self.observe == ObserveConfig::default();
            return if bare {
                Ok(())
            } else {
                Err(SimError::invalid(
                    "length",
                    format!("{l:?}, {:?}", self.observe),
                    "RunLength::NONE and no observables for a placed2d scene (it runs to t_end and records its own checks)",
                ))
            };
        }
        check(
            l.transient_cpp >= 0.0,
            "transient_cpp",
            l.transient_cpp,
            ">= 0",
        )?;
        check(
            l.max_transient_cpp >= l.transient_cpp,
            "max_transient_cpp",
            l.max_transient_cpp,
            ">= transient_cpp",
        )?;
        check(l.sample_cpp > 0.0, "sample_cpp", l.sample_cpp, "> 0")?;
        check(
            l.snapshot_every_cpp > 0.0 && l.snapshot_every_cpp <= l.sample_cpp,
            "snapshot_every_cpp",
            l.snapshot_every_cpp,
            "(0, sample_cpp]",
        )?;
        check(
            (2..=1000).contains(&l.batches),
            "batches",
            l.batches as f64,
            "2 to 1000",
        )?;
        let o = &self.observe;
        if let Some(b) = o.channel_bins {
            check(
                b >= 1 && matches!(self.scene, SceneConfig::Channel2d { .. }),
                "channel_bins",
                b as f64,
                ">= 1, channel2d only",
            )?;
        }
        if let Some((nx, ny)) = o.spectrum {
            check(
                nx >= 1 && ny >= 1 && matches!(self.scene, SceneConfig::Channel2d { .. }),
                "spectrum",
                (nx * ny) as f64,
                "nx, ny >= 1, channel2d only",
            )?;
        }
        if let Some(b) = o.radial_bins {
            check(
                b >= 1
                    && matches!(
                        self.scene,
                        SceneConfig::Annulus2d { .. } | SceneConfig::Cylinder3d { .. }
                    ),
                "radial_bins",
                b as f64,
                ">= 1, annulus2d or cylinder3d only",
            )?;
        }
        if let Some(k) = o.frames {
            check(
                (1..=1000).contains(&k)
                    && (k as f64)
                        <= (l.sample_cpp / l.snapshot_every_cpp)
                            .round()
                            .max(l.batches as f64),
                "frames",
                k as f64,
                "1 to 1000, at most the number of sampling snapshots",
            )?;
        }
        if let Some(b) = o.axial_bins {
            check(
                b >= 1
                    && o.radial_bins.is_some()
                    && matches!(self.scene, SceneConfig::Cylinder3d { .. }),
                "axial_bins",
                b as f64,
                ">= 1, cylinder3d with radial_bins",
            )?;
        }
        Ok(())
    }
}

impl SceneConfig {
    pub fn n(&self) -> usize {
        match *self {
            SceneConfig::Box { n, .. }
            | SceneConfig::Channel2d { n, .. }
            | SceneConfig::Annulus2d { n, .. }
            | SceneConfig::Cylinder3d { n, .. } => n,
            SceneConfig::Placed2d { ref r, .. } => r.len(),
        }
    }

    pub fn dim(&self) -> usize {
        match *self {
            SceneConfig::Box { dim, .. } => dim,
            SceneConfig::Channel2d { .. }
            | SceneConfig::Annulus2d { .. }
            | SceneConfig::Placed2d { .. } => 2,
            SceneConfig::Cylinder3d { .. } => 3,
        }
    }

    /// Mean packing fraction: (2.8) channel, (3.3) annulus, (3.2) cylinder.
    pub fn nu_av(&self) -> f64 {
        use std::f64::consts::PI;
        match *self {
            SceneConfig::Box { nu, .. } => nu,
            SceneConfig::Channel2d {
                n, width, length, ..
            } => PI * n as f64 / (4.0 * length * width),
            SceneConfig::Annulus2d { n, r_in, r_out, .. } => {
                n as f64 / (4.0 * (r_out * r_out - r_in * r_in))
            }
            SceneConfig::Cylinder3d {
                n,
                r_in,
                r_out,
                length,
                quadrant,
                ..
            } => {
                let sector = if quadrant { 0.25 } else { 1.0 };
                n as f64 / (6.0 * sector * (r_out * r_out - r_in * r_in) * length)
            }
            SceneConfig::Placed2d { side, ref r, .. } => PI * r.len() as f64 / (4.0 * side * side),
        }
    }

    /// Geometry first, then N: a geometry that leaves no room is reported by its own field
    /// rather than as the N = 0 a caller derived from it.
    fn validate(&self) -> Result<(), SimError> {
        match *self {
            SceneConfig::Box { dim, nu, .. } => {
                check(dim == 2 || dim == 3, "dim", dim as f64, "2 or 3")?;
                check(nu > 0.0 && nu < 0.9, "nu", nu, "(0, 0.9)")?;
            }
            SceneConfig::Channel2d {
                width,
                length,
                beta_w,
                e_w,
                g,
                ..
            } => {
                check(width > 1.0, "width", width, "> 1 (one diameter)")?;
                check(
                    length >= 5.0,
                    "length",
                    length,
                    ">= 5 (a periodic axis needs five cells of one diameter)",
                )?;
                check((-1.0..=1.0).contains(&beta_w), "beta_w", beta_w, "[-1, 1]")?;
                check(e_w > 0.0 && e_w <= 1.0, "e_w", e_w, "(0, 1]")?;
                check(g >= 0.0, "g", g, ">= 0")?;
            }
            SceneConfig::Annulus2d {
                r_in,
                r_out,
                omega_in,
                t_wall,
                outer,
                omega_out,
                inner,
                ..
            } => {
                check(r_in > 0.0, "r_in", r_in, "> 0")?;
                check(r_out > r_in + 1.0, "r_out", r_out, "> r_in + 1")?;
                check(omega_in.abs() < 1e6, "omega_in", omega_in, "finite")?;
                check(omega_out.abs() < 1e6, "omega_out", omega_out, "finite")?;
                check(t_wall > 0.0, "t_wall", t_wall, "> 0")?;
                inner.validate("inner")?;
                outer.validate("outer")?;
            }
            SceneConfig::Cylinder3d {
                r_in,
                r_out,
                length,
                omega_in,
                t_wall,
                ends,
                omega_out,
                inner,
                outer,
                ..
            } => {
                check(r_in > 0.0, "r_in", r_in, "> 0")?;
                check(r_out > r_in + 1.0, "r_out", r_out, "> r_in + 1")?;
                let min = if ends == Ends::Periodic { 5.0 } else { 2.0 };
                check(length >= min, "length", length, ">= 5 with periodic ends (five cells of one diameter), >= 2 with reflecting ends")?;
                check(omega_in.abs() < 1e6, "omega_in", omega_in, "finite")?;
                check(omega_out.abs() < 1e6, "omega_out", omega_out, "finite")?;
                check(t_wall > 0.0, "t_wall", t_wall, "> 0")?;
                inner.validate("inner")?;
                outer.validate("outer")?;
            }
            SceneConfig::Placed2d {
                side,
                ref r,
                ref v,
                t_end,
                checks,
            } => {
                check(
                    side >= 5.0,
                    "side",
                    side,
                    ">= 5 (five cells of one diameter)",
                )?;
                check(
                    (1..=PLACED_MAX).contains(&r.len()),
                    "r",
                    r.len() as f64,
                    "1 to 64 positions (the checks compare every pair)",
                )?;
                check(
                    v.len() == r.len(),
                    "v",
                    v.len() as f64,
                    "one velocity per position",
                )?;
                let inside = r.iter().flatten().all(|x| (0.0..side).contains(x));
                check(inside, "r", side, "every coordinate in [0, side)")?;
                let finite = v.iter().flatten().all(|x| x.is_finite());
                check(finite, "v", v.len() as f64, "finite components")?;
                check(t_end > 0.0, "t_end", t_end, "> 0")?;
                check(
                    (1..=100_000).contains(&checks),
                    "checks",
                    checks as f64,
                    "1 to 1e5",
                )?;
            }
        }
        let n = self.n();
        check((1..=50_000_000).contains(&n), "n", n as f64, "1 to 5e7")?;
        let nu = self.nu_av();
        let limit = if self.dim() == 2 { 0.85 } else { 0.6 };
        check(
            nu > 0.0 && nu < limit,
            "nu_av",
            nu,
            "below 0.85 (2D) or 0.6 (3D)",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::key::{canonical_ron, ConfigHash};

    /// A box configuration as earlier versions wrote it, before the replica index existed.
    const OLD_TEXT: &str = "(scene:Box(dim:2,n:400,nu:0.3),model:(e_n:1.0,tc:0.0,dr_tol:None,init:Random),length:(transient_cpp:50.0,detect_plateau:false,max_transient_cpp:50.0,sample_cpp:1000.0,snapshot_every_cpp:10.0,batches:10),observe:(series:true,channel_bins:None,spectrum:None,radial_bins:None,axial_bins:None,collision_intervals:false))";

    /// Replica 0 is the configuration as it was: an existing text parses as replica 0 and
    /// serialises back to the same bytes, so its hash and seed are unchanged; replicas 1..5
    /// change the text, and the six seeds are distinct.
    #[test]
    fn replica_zero_keeps_the_text_and_other_replicas_get_their_own_seeds() {
        let cfg: RunConfig = ron::from_str(OLD_TEXT).unwrap();
        assert_eq!(cfg.replica, 0);
        assert_eq!(canonical_ron(&cfg).unwrap(), OLD_TEXT);
        let mut seeds = Vec::new();
        for r in 0..6 {
            let c = RunConfig {
                replica: r,
                ..cfg.clone()
            };
            let text = canonical_ron(&c).unwrap();
            assert_eq!(text.contains("replica"), r > 0, "{text}");
            seeds.push(ConfigHash::of(&c).unwrap().seed(0));
        }
        let mut unique = seeds.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), 6, "seeds {seeds:?}");
    }

    fn with_scene(scene: SceneConfig) -> RunConfig {
        RunConfig {
            scene,
            model: CollisionModel {
                e_n: 0.9,
                tc: 1e-9,
                dr_tol: None,
                init: Init::Random,
            },
            length: RunLength {
                transient_cpp: 10.0,
                detect_plateau: false,
                max_transient_cpp: 10.0,
                sample_cpp: 20.0,
                snapshot_every_cpp: 1.0,
                batches: 4,
            },
            observe: ObserveConfig::default(),
            replica: 0,
        }
    }

    fn annulus(omega_out: f64, inner: WallKind, outer: WallKind) -> SceneConfig {
        SceneConfig::Annulus2d {
            n: 100,
            r_in: 10.0,
            r_out: 20.0,
            omega_in: 0.1,
            t_wall: 1.0,
            outer,
            omega_out,
            inner,
        }
    }

    fn cylinder(omega_out: f64, inner: WallKind, outer: WallKind) -> SceneConfig {
        SceneConfig::Cylinder3d {
            n: 100,
            r_in: 10.0,
            r_out: 20.0,
            length: 10.0,
            omega_in: 0.1,
            t_wall: 1.0,
            ends: Ends::Periodic,
            quadrant: true,
            omega_out,
            inner,
            outer,
        }
    }

    /// An annulus and a cylinder with a thermal inner wall and an outer one at rest serialise
    /// to the text they had before the wall kinds and omega_out existed (the text written
    /// out here), so every existing run keeps its key and seed; a rough rotating one writes
    /// the new fields and reads back the same.
    #[test]
    fn existing_configs_keep_their_text() -> Result<(), ron::Error> {
        let text = |s| ron::ser::to_string(&with_scene(s));
        let tail = "model:(e_n:0.9,tc:0.000000001,dr_tol:None,init:Random),length:(transient_cpp:10.0,detect_plateau:false,max_transient_cpp:10.0,sample_cpp:20.0,snapshot_every_cpp:1.0,batches:4),observe:(series:false,channel_bins:None,spectrum:None,radial_bins:None,axial_bins:None,collision_intervals:false))";
        assert_eq!(
            text(annulus(0.0, WallKind::Thermal, WallKind::Thermal))?,
            format!("(scene:Annulus2d(n:100,r_in:10.0,r_out:20.0,omega_in:0.1,t_wall:1.0,outer:Thermal),{tail}")
        );
        assert_eq!(
            text(cylinder(0.0, WallKind::Thermal, WallKind::Thermal))?,
            format!("(scene:Cylinder3d(n:100,r_in:10.0,r_out:20.0,length:10.0,omega_in:0.1,t_wall:1.0,ends:Periodic,quadrant:true),{tail}")
        );
        for scene in [
            annulus(-0.05, WallKind::Rough(0.5), WallKind::Specular),
            cylinder(0.2, WallKind::Specular, WallKind::Rough(-0.25)),
        ] {
            let written = text(scene.clone())?;
            assert!(written.contains("omega_out:") && written.contains("Rough("));
            let back: RunConfig = ron::from_str(&written).map_err(|e| e.code)?;
            assert_eq!(back.scene, scene);
        }
        Ok(())
    }

    /// A rough wall's beta_w outside [-1, 1] is refused with the wall's field named; the ends
    /// of the range are accepted.
    #[test]
    fn rough_beta_w_is_checked() {
        for (scene, field) in [
            (
                annulus(0.0, WallKind::Rough(1.5), WallKind::Thermal),
                "inner",
            ),
            (
                cylinder(0.0, WallKind::Thermal, WallKind::Rough(-1.01)),
                "outer",
            ),
        ] {
            let err = with_scene(scene)
                .validate()
                .expect_err("beta_w out of range");
            let text = err.to_string();
            assert!(text.contains(field) && text.contains("[-1, 1]"), "{text}");
        }
        for beta_w in [-1.0, 1.0] {
            let cfg = with_scene(cylinder(
                0.3,
                WallKind::Rough(beta_w),
                WallKind::Rough(beta_w),
            ));
            assert!(cfg.validate().is_ok());
        }
    }
}
