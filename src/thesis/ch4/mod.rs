//! The chapter-4 stages: 2D granular Taylor-Couette flow on the `annulus2d` scene, R_o = 100,
//! the inner wall rotating at omega_i, the outer at rest, both thermal at T_w, over the grid of
//! Tables 4.1-4.3 (nu_av in {0.05, 0.1, 0.4}, d_w in {75, 10}, e_n in {0.6, 0.99, 1},
//! omega_i in {0.05, 0.1, 0.5, 1}).
//!
//! Most figures are one kind of picture for another density, so the stages are a few generic
//! kinds, each instance a [`Couette`] with its own id: the Knudsen tables ([`tables`]), E(t)
//! ([`energy`]), the radial profiles (3.19)-(3.22), (4.1)-(4.2) ([`profiles`]), the particle
//! snapshots and cluster measures ([`snapshots`]), the centre-of-mass series (4.3)-(4.4)
//! ([`centre_of_mass`]) and the collision times and overlaps of sec. 4.2 ([`overlaps`]). Each
//! claim has one owning instance. Every run comes from [`runs::TcCommon`], so the stages share
//! them.

use anyhow::Result;

use super::{ClaimSpec, Stage};
use crate::analysis::radial::RadialStats;
use crate::analysis::{Curve, CurvePt, Estimate, Keyed, RunSet};
use crate::observe::stats::MeanErr;
use crate::pipeline::{AnyStage, Profile, Run, Scene, StageOutput};
use runs::{Tc, TcCommon};

pub mod clusters;
pub mod runs;

mod centre_of_mass;
mod energy;
mod overlaps;
mod profiles;
mod shape;
mod snapshots;
mod tables;
mod wall_temperature;

/// The chapter-4 stages, in report order.
pub static STAGES: &[&dyn AnyStage] = &[
    &Ch4(tables::TAB4_1),
    &Ch4(tables::TAB4_2),
    &Ch4(tables::TAB4_3),
    &Ch4(energy::Fig4_01),
    &Ch4(profiles::FIG4_02),
    &Ch4(snapshots::FIG4_03),
    &Ch4(snapshots::FIG4_04),
    &Ch4(snapshots::FIG4_05),
    &Ch4(profiles::FIG4_06),
    &Ch4(profiles::FIG4_07),
    &Ch4(profiles::FIG4_08),
    &Ch4(profiles::FIG4_09),
    &Ch4(snapshots::FIG4_10),
    &Ch4(snapshots::FIG4_11),
    &Ch4(profiles::FIG4_12),
    &Ch4(profiles::FIG4_13),
    &Ch4(profiles::FIG4_14),
    &Ch4(profiles::FIG4_15),
    &Ch4(profiles::FIG4_16),
    &Ch4(centre_of_mass::FIG4_17),
    &Ch4(snapshots::FIG4_18),
    &Ch4(centre_of_mass::FIG4_19),
    &Ch4(snapshots::FIG4_20),
    &Ch4(centre_of_mass::FIG4_21),
    &Ch4(snapshots::FIG4_22),
    &Ch4(centre_of_mass::FIG4_23),
    &Ch4(snapshots::FIG4_24),
    &Ch4(profiles::FIG4_25),
    &Ch4(profiles::FIG4_26),
    &Ch4(profiles::FIG4_27),
    &Ch4(profiles::FIG4_28),
    &Ch4(overlaps::FIG4_29),
    &Ch4(overlaps::FIG4_30),
];

/// Standard errors a difference, sign or interval must clear in every chapter-4 verdict.
pub const K_SIGMA: f64 = 2.0;

/// A chapter-4 stage's identity. Several figures of one kind share a set of claims; the one
/// that owns them judges them, the others only draw.
#[derive(Clone, Copy, Debug)]
pub struct Ident {
    /// Figure or table id.
    pub id: &'static str,
    /// One-line title.
    pub title: &'static str,
    /// Whether this stage judges its kind's claims.
    pub owns: bool,
}

/// A chapter-4 stage: its identity, its runs by key and its analysis, given the shared
/// settings. Every chapter-4 stage's own profile block is `()`.
pub trait Couette: Sync {
    /// The claims of this kind of stage.
    const CLAIMS: &'static [ClaimSpec];
    /// Id, title and whether it owns [`Couette::CLAIMS`].
    fn ident(&self) -> &Ident;
    /// Claims it judges (none for a stage that only shows a figure).
    fn claims(&self) -> &'static [ClaimSpec] {
        if self.ident().owns {
            Self::CLAIMS
        } else {
            &[]
        }
    }
    /// See [`Stage::runs`].
    fn runs(&self, c: &TcCommon) -> Result<RunSet>;
    /// See [`Stage::analyse`].
    fn analyse(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput>;
}

/// A [`Couette`] stage as a [`Stage`].
pub struct Ch4<T>(pub T);

impl<T: Couette> Stage for Ch4<T> {
    type Params = Tc<()>;

    fn id(&self) -> &'static str {
        self.0.ident().id
    }
    fn title(&self) -> &'static str {
        self.0.ident().title
    }
    fn scene(&self) -> Scene {
        Scene::Annulus2d
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        self.0.claims()
    }
    fn with_shared(&self, p: Self::Params, profile: &Profile) -> Result<Self::Params> {
        p.load(profile)
    }
    fn runs(&self, p: &Self::Params) -> Result<RunSet> {
        self.0.runs(p.common())
    }
    fn analyse(&self, p: &Self::Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        self.0.analyse(p.common(), runs)
    }
}

/// The thesis's radial axis r~ = (r - R_i)/d_w of each bin centre.
pub fn r_tilde(s: &RadialStats) -> Vec<f64> {
    let off = s.r_in / s.scales.length;
    s.profiles.r.iter().map(|r| r - off).collect()
}

/// A profile as a curve against r~ (finite bins only; every point carries the run's
/// steadiness).
pub fn curve(s: &RadialStats, name: &str, values: &[MeanErr]) -> Curve {
    let mut c = Curve::new(name, "r~ = (r - R_i)/d_w");
    for (x, v) in r_tilde(s).into_iter().zip(values) {
        if v.mean.is_finite() && v.stderr.is_finite() {
            c.push(CurvePt {
                x,
                ours: None,
                y: Estimate::from(*v),
                unsteady: (!s.plateau_reached).then(|| s.label()),
                at: format!("r~ = {x:.3}"),
            });
        }
    }
    c
}

/// The bin whose centre lies nearest the fraction `f` of the gap, as an estimate.
pub fn at_fraction(values: &[MeanErr], f: f64) -> Estimate {
    let n = values.len();
    let i = ((f * n as f64).floor() as usize).min(n.saturating_sub(1));
    Estimate::from(values[i])
}
