//! The chapter-3 stages. On the `annulus2d` scene: the validation against Minguito & Meerson
//! (2007) (`fig3_06`, `fig3_08`, `fig3_09`) and the numerics of sec. 3.4.1, collision times
//! and overlaps (`fig3_10`, `fig3_11`, `tab3_1`, `fig3_12`); both cylinders are at rest, the
//! inner wall is thermal at T_w and the outer wall elastic (specular). On the `cylinder3d`
//! scene: the 3D validation against Hirshfeld & Rapaport (1998), sec. 3.5 (`fig3_13`,
//! `fig3_14`), on the chapter-5 skeleton ([`super::ch5`]).
//!
//! The skeleton they share: the [`Annulus`] trait, whose stages are wrapped in [`Ch3`] to
//! become a [`Stage`] with parameters = the stage's own profile block plus the profile's
//! `shared.mm` block ([`runs::MmCommon`]); the significance threshold [`K_SIGMA`]; and the
//! thresholds that decide the three states of claims C3.2 and C3.3 ([`states`]), fixed here
//! before any run was looked at.

use anyhow::Result;
use serde::de::DeserializeOwned;

use super::{ClaimSpec, Stage};
use crate::analysis::{Keyed, RunSet};
use crate::pipeline::{AnyStage, Profile, Run, Scene, StageOutput};
use runs::{Mm, MmCommon};

pub mod runs;
pub mod states;

mod fig3_06;
mod fig3_08;
mod fig3_09;
mod fig3_10;
mod fig3_11;
mod fig3_12;
mod fig3_13;
mod fig3_14;
mod tab3_1;

/// The chapter-3 stages, in report order.
pub static STAGES: &[&dyn AnyStage] = &[
    &Ch3(fig3_06::Fig3_06),
    &Ch3(fig3_08::Fig3_08),
    &Ch3(fig3_09::Fig3_09),
    &Ch3(fig3_10::Fig3_10),
    &Ch3(fig3_11::Fig3_11),
    &Ch3(tab3_1::Tab3_1),
    &Ch3(fig3_12::Fig3_12),
    &fig3_13::Fig3_13,
    &fig3_14::Fig3_14,
];

/// Standard errors a difference, sign or interval must clear in every chapter-3 verdict.
pub const K_SIGMA: f64 = 2.0;

/// A chapter-3 annulus stage: its identity, its own profile block, its runs by key and its
/// analysis, given the shared Minguito & Meerson settings.
pub trait Annulus: Sync {
    /// The stage's own block in a profile file (`#[serde(deny_unknown_fields)]`).
    type Own: DeserializeOwned;
    /// Figure or table id.
    const ID: &'static str;
    /// One-line title.
    const TITLE: &'static str;
    /// Claims it judges (none for a stage that only shows a figure whose claim another stage
    /// owns).
    const CLAIMS: &'static [ClaimSpec];
    /// See [`Stage::runs`].
    fn runs(&self, c: &MmCommon, p: &Self::Own) -> Result<RunSet>;
    /// See [`Stage::analyse`].
    fn analyse(&self, c: &MmCommon, p: &Self::Own, r: &Keyed<'_, Run>) -> Result<StageOutput>;
}

/// An [`Annulus`] stage as a [`Stage`].
pub struct Ch3<T>(pub T);

impl<T: Annulus> Stage for Ch3<T> {
    type Params = Mm<T::Own>;

    fn id(&self) -> &'static str {
        T::ID
    }
    fn title(&self) -> &'static str {
        T::TITLE
    }
    fn scene(&self) -> Scene {
        Scene::Annulus2d
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        T::CLAIMS
    }
    fn with_shared(&self, p: Self::Params, profile: &Profile) -> Result<Self::Params> {
        p.load(profile)
    }
    fn runs(&self, p: &Self::Params) -> Result<RunSet> {
        self.0.runs(p.common(), &p.own)
    }
    fn analyse(&self, p: &Self::Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        self.0.analyse(p.common(), &p.own, runs)
    }
}
