//! The thesis stages: one per simulated figure or table of the thesis (plus validation
//! stages), one folder per chapter, each with its own list of stages ([`validation::STAGES`],
//! [`ch2::STAGES`], [`ch3::STAGES`], [`ch4::STAGES`], [`ch5::STAGES`]). A stage is a pure function of run results: it declares
//! the runs it needs from its profile parameters, and turns their results into metrics, claim
//! verdicts and a figure. Re-plotting never re-simulates. No stage imports another stage: what
//! two stages share lives in [`crate::analysis`].

pub mod ch2;
pub mod ch3;
pub mod ch4;
pub mod ch5;
pub mod validation;

use anyhow::Result;
use serde::de::DeserializeOwned;

use crate::analysis::blocking::{self, BatchBlocking};
use crate::analysis::steadiness::margin_only;
use crate::analysis::{drift, torque, Keyed, RunSet};
pub use crate::analysis::{fmt_sig, round_sig, ClaimSpec, Estimate, Needs, Outcome, Part, Verdict};
use crate::pipeline::prefix;
use crate::pipeline::{AnyStage, ErrorSource, Profile, Run};
pub use crate::pipeline::{Scene, StageOutput};

/// A stage, written against its own typed parameters: runs planned by key, results found
/// by key.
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
    fn with_shared(&self, params: Self::Params, _profile: &Profile) -> Result<Self::Params> {
        Ok(params)
    }
    /// The runs it needs, each tagged by its key, and the keys its analysis requires.
    fn runs(&self, params: &Self::Params) -> Result<RunSet>;
    /// Metrics, verdicts and figure from the finished runs, found by key.
    fn analyse(&self, params: &Self::Params, runs: &Keyed<'_, Run>) -> Result<StageOutput>;
    /// Where its deciding numbers' errors come from: batch means unless the stage says
    /// otherwise.
    fn errors_from(&self) -> ErrorSource {
        ErrorSource::Batches
    }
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
    fn runs_for(&self, profile: &Profile) -> Result<RunSet> {
        let params = profile.params::<S::Params>(Stage::id(self))?;
        self.runs(&self.with_shared(params, profile)?)
    }
    fn errors_from(&self) -> ErrorSource {
        Stage::errors_from(self)
    }
    fn analyse_for(&self, profile: &Profile, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        analysed(self, profile, runs, true)
    }
    fn analyse_prefix_for(&self, profile: &Profile, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        analysed(self, profile, runs, false)
    }
}

/// A stage's output from its runs: its own analysis, rule 3b's drift gate from its window's
/// halves where `halves`, and the notes every stage carries (torques, margin passes,
/// blocking).
fn analysed<S: Stage>(
    stage: &S,
    profile: &Profile,
    runs: &Keyed<'_, Run>,
    halves: bool,
) -> Result<StageOutput> {
    let params = stage.with_shared(profile.params::<S::Params>(Stage::id(stage))?, profile)?;
    let mut out = stage.analyse(&params, runs)?;
    if halves {
        if let (Some(first), Some(second)) = (
            half(stage, &params, runs, (0.0, 0.5)),
            half(stage, &params, runs, (0.5, 1.0)),
        ) {
            out.verdicts = drift::with_drift(out.verdicts, &first, &second, Stage::claims(stage));
        }
    }
    Ok(with_blocking(
        with_margin_passes(with_torques(Stage::id(stage), out, runs), runs),
        runs,
    ))
}

/// The stage's verdicts on the part `from..to` of every run's sampling window (rule 3b's
/// halves, [`crate::pipeline::prefix::window`]); None where its runs hold no batches or
/// its analysis fails there.
fn half<S: Stage>(
    stage: &S,
    params: &S::Params,
    runs: &Keyed<'_, Run>,
    (from, to): (f64, f64),
) -> Option<Vec<crate::analysis::Verdict>> {
    if runs.iter().all(|(_, r)| prefix::batches(&r.result) < 2) {
        return None;
    }
    let (keys, cut): (Vec<&crate::analysis::Key>, Vec<Run>) = runs
        .iter()
        .map(|(k, r)| (k, prefix::window(r, from, to)))
        .unzip();
    let keyed = Keyed::from_pairs(keys.into_iter().zip(cut.iter()).collect());
    stage.analyse(params, &keyed).ok().map(|o| o.verdicts)
}

/// A chapter 3-5 stage's output with the measured torques on its cylinders: a `torques`
/// metric (beside the stage's own, which move under `metrics` when they are not an object)
/// and one note listing them.
fn with_torques(id: &str, mut out: StageOutput, runs: &Keyed<'_, Run>) -> StageOutput {
    let chapter = ["fig3", "tab3", "fig4", "tab4", "fig5", "tab5"]
        .iter()
        .any(|c| id.starts_with(c));
    if !chapter {
        return out;
    }
    let labelled = runs
        .iter()
        .map(|(key, run)| (key.to_string(), run.result.wall_exchange.clone()));
    let Some((torques, note)) = torque::stage_torques(labelled) else {
        return out;
    };
    out.metrics = match out.metrics {
        serde_json::Value::Object(mut m) => {
            m.insert("torques".into(), torques);
            serde_json::Value::Object(m)
        }
        other => serde_json::json!({"metrics": other, "torques": torques}),
    };
    out.assume(note)
}

/// A stage's output with the runs whose transient passed the E(t) plateau test only by its
/// equivalence margin (a resolved trend in E within +-1 %, issue 29): a `margin_only` metric
/// and one note naming them, so a reader sees which verdicts rest on a slowly relaxing run.
fn with_margin_passes(mut out: StageOutput, runs: &Keyed<'_, Run>) -> StageOutput {
    let passes = margin_only(runs.iter().map(|(key, run)| (key, &run.result.transient)));
    if passes.is_empty() {
        return out;
    }
    let lines: Vec<String> = passes.iter().map(|p| p.describe()).collect();
    let listed = serde_json::to_value(&passes).unwrap_or(serde_json::Value::Null);
    out.metrics = match out.metrics {
        serde_json::Value::Object(mut m) => {
            m.insert("margin_only".into(), listed);
            serde_json::Value::Object(m)
        }
        other => serde_json::json!({"metrics": other, "margin_only": listed}),
    };
    out.assume(format!(
        "Runs steady only by the plateau test's margin (E's trend across the transient's last half resolved, but within +-1 % of E at 2 sigma): {}.",
        lines.join("; ")
    ))
}

/// A stage's output with rule 6's blocking check of its runs' batches (channel, annulus and
/// box runs; chapter 5's cylinder analysis notes its own): how many runs raise their standard
/// error when batches are merged in pairs or fours, and by how much. Each run's batch-means
/// errors carry its factor ([`crate::analysis::blocking`]).
fn with_blocking(out: StageOutput, runs: &Keyed<'_, Run>) -> StageOutput {
    let mut checked: Vec<(String, BatchBlocking)> = Vec::new();
    for (key, run) in runs.iter() {
        let r = &run.result;
        let b = if let Some(c) = r.channel.as_ref() {
            blocking::of_channel(&c.batches)
        } else if let (Some(s), false) = (r.radial.as_ref(), run.config.scene.dim() == 3) {
            blocking::of_radial(&s.batches)
        } else if let Some(z) = r.pressure_z.as_ref() {
            blocking::of_values(&z.batches)
        } else {
            continue;
        };
        if !checked.iter().any(|(k, _)| *k == key.to_string()) {
            checked.push((key.to_string(), b));
        }
    }
    if checked.is_empty() {
        return out;
    }
    let raised: Vec<&(String, BatchBlocking)> =
        checked.iter().filter(|(_, b)| b.scale() > 1.0).collect();
    let largest = raised
        .iter()
        .max_by(|a, b| a.1.scale().total_cmp(&b.1.scale()));
    let text = match largest {
        None => format!(
            "Blocking check of the batch means (rule 6) over the stage's {} runs with batches: merging batches in pairs or fours raises no run's standard error, so the errors are those of the batches.",
            checked.len()
        ),
        Some((key, b)) => format!(
            "Blocking check of the batch means (rule 6) over the stage's {} runs with batches: merging batches raises the standard error in {} of them, and those runs' errors carry the factor; the largest is {}: {}.",
            checked.len(),
            raised.len(),
            key,
            b.describe()
        ),
    };
    out.assume(text)
}
