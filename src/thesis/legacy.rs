//! Stages not yet on the keyed layer: runs in request order, results in the same order. Each is
//! listed as [`Legacy`]`(stage)`, whose runs are keyed by their position (`run = i`).

use anyhow::Result;
use serde::de::DeserializeOwned;

use crate::analysis::{key, ClaimSpec, Keyed, RunSet};
use crate::pipeline::{AnyStage, Profile, Run, Scene, StageOutput};
use crate::scenes::RunConfig;

/// A stage whose analysis receives its runs in the order it requested them.
pub trait Ordered: Sync {
    /// The stage's block in a profile file.
    type Params: DeserializeOwned;
    /// Figure or table id.
    fn id(&self) -> &'static str;
    /// One-line title.
    fn title(&self) -> &'static str;
    /// Scene its runs use.
    fn scene(&self) -> Scene;
    /// Claims it judges.
    fn claims(&self) -> &'static [ClaimSpec];
    /// See [`super::Stage::with_shared`].
    fn with_shared(&self, params: Self::Params, _profile: &Profile) -> Result<Self::Params> {
        Ok(params)
    }
    /// The runs it needs, in the order `analyse` receives them.
    fn runs(&self, params: &Self::Params) -> Result<Vec<RunConfig>>;
    /// Metrics, verdicts and figure from the finished runs (same order as `runs`).
    fn analyse(&self, params: &Self::Params, runs: &[&Run]) -> Result<StageOutput>;
}

/// An [`Ordered`] stage as the pipeline sees it.
pub struct Legacy<T>(pub T);

impl<T: Ordered> AnyStage for Legacy<T> {
    fn id(&self) -> &'static str {
        self.0.id()
    }
    fn title(&self) -> &'static str {
        self.0.title()
    }
    fn scene(&self) -> Scene {
        self.0.scene()
    }
    fn claims(&self) -> &'static [ClaimSpec] {
        self.0.claims()
    }
    fn runs_for(&self, profile: &Profile) -> Result<RunSet> {
        let params = profile.params::<T::Params>(self.0.id())?;
        let cfgs = self.0.runs(&self.0.with_shared(params, profile)?)?;
        let mut set = RunSet::new();
        for (i, cfg) in cfgs.into_iter().enumerate() {
            set.push(key!(run = i), cfg);
        }
        Ok(set)
    }
    fn analyse_for(&self, profile: &Profile, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let params = profile.params::<T::Params>(self.0.id())?;
        self.0
            .analyse(&self.0.with_shared(params, profile)?, &runs.all())
    }
}
