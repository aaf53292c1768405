//! Stages: one per simulated figure or table of the thesis (plus validation stages). A stage
//! is a pure function of run results: it declares the runs it needs from its profile
//! parameters, and turns their results into metrics, claim verdicts and a figure. Re-plotting
//! never re-simulates.
//!
//! To add a stage:
//! 1. write `src/stages/<id>.rs` with a unit struct implementing [`Stage`] (see `box_eos.rs`;
//!    a chapter-2 stage implements [`chapter2::Chapter2`], which supplies the shared channel
//!    settings):
//!    a `Params` struct with `#[serde(deny_unknown_fields)]`, `runs` building `RunConfig`s
//!    from it, `analyse` computing a metrics struct (values rounded with [`round_sig`] so the
//!    `ci` snapshot is qualitative), judging each claim with [`Estimate`] tests into
//!    [`Verdict`]s, and drawing a [`Figure`];
//! 2. add `mod <id>;` and `&<id>::Struct` to [`REGISTRY`] below;
//! 3. add a `"<id>": (...)` block to each of `profiles/{ci,quick,paper}.ron`;
//! 4. run `make bless` once and review `expected/<id>.snap`.

mod box_eos;
pub mod channel;
pub mod chapter2;
mod conv;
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
mod stiff;
mod sweep;
mod tab2_1;
pub mod verdict;

use anyhow::{Context, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::pipeline::{Profile, Run};
use crate::report::plot::Figure;
use crate::scenes::RunConfig;

pub use verdict::{fmt_sig, round_sig, Estimate, Needs, Outcome, Part, Verdict};

/// Every registered stage, in report order.
pub static REGISTRY: &[&dyn AnyStage] = &[
    &box_eos::BoxEos,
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
    &stiff::Stiff,
    &conv::Conv,
];

/// Look a stage up by id.
pub fn find(id: &str) -> Option<&'static dyn AnyStage> {
    REGISTRY.iter().copied().find(|s| s.id() == id)
}

/// A published claim (or a validation claim) judged by a stage.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ClaimSpec {
    /// Claim id, e.g. `C2.5` (`V1` for validation claims).
    pub id: &'static str,
    /// The claim as the thesis states it.
    pub statement: &'static str,
}

/// Which scene a stage's runs use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scene {
    /// Periodic box (validation).
    Box,
    /// Chapter 2 channel.
    Channel2d,
    /// Chapters 3-4 annulus.
    Annulus2d,
    /// Chapters 3, 5 coaxial cylinders.
    Cylinder3d,
}

impl std::fmt::Display for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Scene::Box => "box",
            Scene::Channel2d => "channel2d",
            Scene::Annulus2d => "annulus2d",
            Scene::Cylinder3d => "cylinder3d",
        })
    }
}

/// What a stage's analysis returns.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StageOutput {
    /// The stage's metrics struct, serialised; the `ci` snapshot records it.
    pub metrics: serde_json::Value,
    /// One verdict per claim of the stage.
    pub verdicts: Vec<Verdict>,
    /// The figure written to `figures/<id>.svg` and `.png`.
    pub figure: Option<Figure>,
    /// Choices made where the thesis is silent.
    pub assumptions: Vec<String>,
}

impl StageOutput {
    /// Start from a metrics struct.
    pub fn new(metrics: &impl Serialize) -> Result<Self> {
        Ok(StageOutput {
            metrics: serde_json::to_value(metrics).context("serialising stage metrics")?,
            verdicts: Vec::new(),
            figure: None,
            assumptions: Vec::new(),
        })
    }

    /// Add a verdict.
    pub fn verdict(mut self, v: Verdict) -> Self {
        self.verdicts.push(v);
        self
    }

    /// Set the figure.
    pub fn figure(mut self, fig: Figure) -> Self {
        self.figure = Some(fig);
        self
    }

    /// Record an assumption.
    pub fn assume(mut self, text: impl Into<String>) -> Self {
        self.assumptions.push(text.into());
        self
    }
}

/// A stage, written against its own typed parameters.
pub trait Stage: Sync {
    /// The stage's block in a profile file.
    type Params: DeserializeOwned;

    /// Figure or table id, e.g. `fig2_07`.
    fn id(&self) -> &'static str;
    /// One-line title.
    fn title(&self) -> &'static str;
    /// Scene its runs use.
    fn scene(&self) -> Scene;
    /// Claims it judges, each exactly once.
    fn claims(&self) -> &'static [ClaimSpec];
    /// Complete the parameters from parts of the profile outside the stage's own block (the
    /// `shared` map, see [`Profile::shared`]); the default keeps the block as it is.
    /// Chapter-2 stages take the common channel settings from here (see [`channel::Ch2`]).
    fn with_shared(&self, params: Self::Params, _profile: &Profile) -> Result<Self::Params> {
        Ok(params)
    }
    /// The runs it needs, in the order `analyse` receives them.
    fn runs(&self, params: &Self::Params) -> Result<Vec<RunConfig>>;
    /// Metrics, verdicts and figure from the finished runs (same order as `runs`).
    fn analyse(&self, params: &Self::Params, runs: &[&Run]) -> Result<StageOutput>;
}

/// Object-safe view of a [`Stage`] used by the pipeline; implemented for every `Stage`.
pub trait AnyStage: Sync {
    /// See [`Stage::id`].
    fn id(&self) -> &'static str;
    /// See [`Stage::title`].
    fn title(&self) -> &'static str;
    /// See [`Stage::scene`].
    fn scene(&self) -> Scene;
    /// See [`Stage::claims`].
    fn claims(&self) -> &'static [ClaimSpec];
    /// The stage's runs under a profile.
    fn runs_for(&self, profile: &Profile) -> Result<Vec<RunConfig>>;
    /// The stage's analysis under a profile.
    fn analyse_for(&self, profile: &Profile, runs: &[&Run]) -> Result<StageOutput>;
}

impl<S: Stage> AnyStage for S {
    fn id(&self) -> &'static str {
        Stage::id(self)
    }
    fn title(&self) -> &'static str {
        Stage::title(self)
    }
    fn scene(&self) -> Scene {
        Stage::scene(self)
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        Stage::claims(self)
    }
    fn runs_for(&self, profile: &Profile) -> Result<Vec<RunConfig>> {
        let params = profile.params::<S::Params>(Stage::id(self))?;
        self.runs(&self.with_shared(params, profile)?)
    }
    fn analyse_for(&self, profile: &Profile, runs: &[&Run]) -> Result<StageOutput> {
        let params = profile.params::<S::Params>(Stage::id(self))?;
        self.analyse(&self.with_shared(params, profile)?, runs)
    }
}
