//! What the pipeline asks of a stage: its identity, the runs it needs at a profile, and the
//! analysis of their results. The pipeline is generic over this trait; the stages themselves
//! (and their list) belong to its callers.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::{Profile, Run};
use crate::analysis::{ClaimSpec, Keyed, RunSet, Verdict};
use crate::plot::Figure;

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

    /// Record an assumption (empty text records nothing).
    pub fn assume(mut self, text: impl Into<String>) -> Self {
        let text = text.into();
        if !text.is_empty() {
            self.assumptions.push(text);
        }
        self
    }
}

/// Where a stage's standard errors come from, which says whether their fall with run time is
/// a test of stationarity (error against run time, [`super::prefix`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ErrorSource {
    /// Batch means of the runs' windows: a stationary series' errors fall as cost^-1/2.
    #[default]
    Batches,
    /// Independent seeds, or ratios of seed scatter to batch errors: the batch-means law
    /// does not apply, so their exponents stay out of the stationarity family.
    Seeds,
}

/// A stage as the pipeline sees it (object-safe).
pub trait AnyStage: Sync {
    /// Figure or table id, e.g. `fig2_07`.
    fn id(&self) -> &'static str;
    /// One-line title.
    fn title(&self) -> &'static str;
    /// Scene its runs use.
    fn scene(&self) -> Scene;
    /// Claims it judges, each exactly once.
    fn claims(&self) -> &'static [ClaimSpec];
    /// The stage's runs under a profile, each tagged by its key.
    fn runs_for(&self, profile: &Profile) -> Result<RunSet>;
    /// The stage's analysis under a profile, from its runs found by key.
    fn analyse_for(&self, profile: &Profile, runs: &Keyed<'_, Run>) -> Result<StageOutput>;
    /// The same analysis on runs cut to a prefix of their windows, for their errors alone
    /// (error against run time): without the judgements of the window's halves that the
    /// full analysis adds to its verdicts.
    fn analyse_prefix_for(&self, profile: &Profile, runs: &Keyed<'_, Run>) -> Result<StageOutput>;
    /// Where its deciding numbers' errors come from.
    fn errors_from(&self) -> ErrorSource;
}
