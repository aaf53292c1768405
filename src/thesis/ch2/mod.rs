//! The chapter-2 stages (`tab2_1`, `fig2_04` .. `fig2_20`, granular Poiseuille flow in the
//! `channel2d` scene) and the skeleton they share: the [`Channel`] trait, which gives a
//! [`Stage`] whose parameters are the stage's own profile block plus the profile's
//! `shared.channel` block ([`Ch2`]) and whose analysis sees each run's [`ChRun`]; the
//! significance threshold [`K_SIGMA`] of every chapter-2 verdict; and [`ENSweeps`], the own
//! block of the stages that run the Table 2.1 Kn sweep at one wall roughness for several e_n.

use anyhow::Result;
use serde::de::DeserializeOwned;
use serde::Deserialize;

use super::{ClaimSpec, Stage};
use crate::analysis::channel::ChannelStats;
use crate::analysis::{Curve, Key, Keyed, RunSet};
use crate::observe::stats::MeanErr;
use crate::pipeline::{AnyStage, Profile, Run, Scene, StageOutput};
use crate::scenes::RunConfig;
use channel::{Ch2, ChannelCommon};

pub mod channel;
mod runs;
mod sweep;

mod fig2_04;
mod fig2_05;
mod fig2_06;
mod fig2_07;
mod fig2_08;
mod fig2_09;
mod fig2_10;
mod fig2_11;
mod fig2_12;
mod fig2_13;
mod fig2_14;
mod fig2_15;
mod fig2_16;
mod fig2_17;
mod fig2_18;
mod fig2_19;
mod fig2_20;
mod tab2_1;

/// The chapter-2 stages, in report order.
pub static STAGES: &[&dyn AnyStage] = &[
    &tab2_1::Tab21,
    &fig2_04::Fig2_04,
    &fig2_05::Fig2_05,
    &fig2_06::Fig2_06,
    &fig2_07::Fig2_07,
    &fig2_08::Fig2_08,
    &fig2_09::Fig2_09,
    &fig2_10::Fig2_10,
    &fig2_11::Fig2_11,
    &fig2_12::Fig2_12,
    &fig2_13::Fig2_13,
    &fig2_14::Fig2_14,
    &fig2_15::Fig2_15,
    &fig2_16::Fig2_16,
    &fig2_17::Fig2_17,
    &fig2_18::Fig2_18,
    &fig2_19::Fig2_19,
    &fig2_20::Fig2_20,
];

/// Standard errors a difference, sign or interval must clear in every chapter-2 verdict.
pub const K_SIGMA: f64 = 2.0;

/// A chapter-2 stage's view of one finished run: the cached run (for its series) and its
/// channel statistics.
pub struct ChRun<'a> {
    /// The cached run.
    pub run: &'a Run,
    /// Its statistics.
    pub s: ChannelStats,
}

impl ChRun<'_> {
    /// The run's label when it missed the E(t) plateau (for [`crate::analysis::Test::gated`]
    /// of a part that uses this run alone), else nothing.
    pub fn unsteady(&self) -> Vec<String> {
        (!self.s.plateau_reached)
            .then(|| self.s.label())
            .into_iter()
            .collect()
    }
}

/// The curve of `f` against Kn over the runs matching `at` (one Kn sweep), on the thesis's
/// axis where Table 2.1 has a column for it ([`channel::kn_sweep_curve`]).
pub fn sweep_curve(
    r: &Keyed<'_, ChRun<'_>>,
    at: &Key,
    name: &str,
    f: fn(&ChannelStats) -> MeanErr,
) -> Curve {
    channel::kn_sweep_curve(name, r.select(at).iter().map(|(_, x)| &x.s), f)
}

/// A chapter-2 stage on the keyed layer: its identity, its own profile block, its runs by key
/// and its analysis of their channel statistics, found by key; the shared channel settings and
/// the per-run statistics are supplied by the blanket [`Stage`] impl.
pub trait Channel: Sync {
    /// The stage's own block in a profile file (`#[serde(deny_unknown_fields)]`).
    type Own: DeserializeOwned;
    /// Figure or table id.
    const ID: &'static str;
    /// One-line title.
    const TITLE: &'static str;
    /// Claims it judges.
    const CLAIMS: &'static [ClaimSpec];
    /// See [`Stage::runs`].
    fn runs(&self, c: &ChannelCommon, p: &Self::Own) -> Result<RunSet>;
    /// See [`Stage::analyse`].
    fn analyse(
        &self,
        c: &ChannelCommon,
        p: &Self::Own,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput>;
}

impl<T: Channel> Stage for T {
    type Params = Ch2<T::Own>;

    fn id(&self) -> &'static str {
        T::ID
    }
    fn title(&self) -> &'static str {
        T::TITLE
    }
    fn scene(&self) -> Scene {
        Scene::Channel2d
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        T::CLAIMS
    }
    fn with_shared(&self, p: Self::Params, profile: &Profile) -> Result<Self::Params> {
        p.load(profile)
    }
    fn runs(&self, p: &Self::Params) -> Result<RunSet> {
        Channel::runs(self, p.common(), &p.own)
    }
    fn analyse(&self, p: &Self::Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let derived = runs.derive(|_, run| {
            Ok(ChRun {
                run,
                s: channel::analyse(run)?,
            })
        })?;
        Channel::analyse(self, p.common(), &p.own, &derived.keyed())
    }
}

/// Own block of a stage that runs the Table 2.1 Kn sweep at one wall roughness for several
/// restitution coefficients (`fig2_08`, `fig2_12`, `fig2_15`, `fig2_16`; the thesis values are
/// in each stage's documentation).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ENSweeps {
    /// Wall roughness beta_w (2.6).
    pub beta_w: f64,
    /// Restitution coefficients, one Kn sweep each.
    pub e_n: Vec<f64>,
}

impl ENSweeps {
    /// One [`ChannelCommon::table_sweep`] per e_n, in order.
    pub fn runs(&self, c: &ChannelCommon) -> Result<Vec<RunConfig>> {
        c.table_sweeps(self.e_n.iter().map(|&e| (self.beta_w, e)))
    }
}
