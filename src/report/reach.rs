//! Reachability of every recorded trend test (rule 11): the spec file
//! `verdicts/<profile>.specs.ron` (every part's replayable specs, with the factor by which
//! paper's runs of the same systems shrink their errors) and REPORT.md's section on which
//! parts can reach both verdicts at this profile and at paper's errors.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::{cell, StageResult};
use crate::analysis::reach::PartReach;
use crate::analysis::spec::{Join, Spec};
use crate::fsutil::write_atomic;
use crate::pipeline::{self, AnyStage, Profile, SourceState};

/// One part's recorded specs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartSpecs {
    /// Stage id.
    pub stage: String,
    /// Claim id.
    pub claim: String,
    /// Part name.
    pub part: String,
    /// Its replayable specs.
    pub specs: Vec<Spec>,
    /// How they combine into its outcome.
    #[serde(default, skip_serializing_if = "Join::is_single")]
    pub join: Join,
}

/// A part with no spec: reported, not judged ([`crate::analysis::Test::not_judged`]), or
/// another test built without one (a part not run at this profile, or one no replayable test
/// decides yet).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unspecified {
    /// Stage id.
    pub stage: String,
    /// Claim id.
    pub claim: String,
    /// Part name.
    pub part: String,
    /// Reported, not judged: needs no spec.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub not_judged: bool,
}

/// The spec file of a report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpecFile {
    /// Profile the specs were recorded at.
    pub profile: String,
    /// Commit of the code that recorded them.
    pub commit: String,
    /// Tracked files differed from that commit.
    pub dirty: bool,
    /// Per stage, sqrt(estimated CPU cost at this profile / at paper): the factor by which
    /// paper's longer runs of the same systems shrink the errors (errors fall as
    /// cost^-1/2; 1 where the stage costs the same).
    pub paper_error_factor: BTreeMap<String, f64>,
    /// Every part with at least one spec, in report order.
    pub parts: Vec<PartSpecs>,
    /// Every part without one, in report order (absent from files written before it was
    /// recorded).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unspecified: Vec<Unspecified>,
}

impl SpecFile {
    /// The specs of a report's analysed stages.
    pub fn new(profile: &str, source: &SourceState, stages: &[StageResult<'_>]) -> SpecFile {
        let (mut parts, mut unspecified) = (Vec::new(), Vec::new());
        for (_, result) in stages {
            let Ok(r) = result else { continue };
            for v in &r.verdicts {
                for p in &v.parts {
                    if p.test.specs.is_empty() {
                        unspecified.push(Unspecified {
                            stage: r.id.to_string(),
                            claim: v.claim.clone(),
                            part: p.name.clone(),
                            not_judged: p.test.not_judged,
                        });
                        continue;
                    }
                    parts.push(PartSpecs {
                        stage: r.id.to_string(),
                        claim: v.claim.clone(),
                        part: p.name.clone(),
                        specs: p.test.specs.clone(),
                        join: p.test.join,
                    });
                }
            }
        }
        SpecFile {
            profile: profile.to_string(),
            commit: source.git_commit.clone(),
            dirty: source.git_dirty,
            paper_error_factor: paper_error_factors(stages, profile),
            parts,
            unspecified,
        }
    }

    /// Parse a spec file's text.
    pub fn parse(text: &str) -> Result<SpecFile> {
        Ok(ron::from_str(text)?)
    }

    /// The error factor of `stage` at paper (1 where unknown).
    pub fn factor(&self, stage: &str) -> f64 {
        self.paper_error_factor.get(stage).copied().unwrap_or(1.0)
    }

    /// Write it to `<out>/verdicts/<profile>.specs.ron` (atomically); returns the path.
    pub fn write(&self, out: &Path) -> Result<PathBuf> {
        let rel = super::verdicts::relative_path(&self.profile).with_extension("specs.ron");
        let path = out.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        // One part a line: diffs between reports show which parts' specs changed.
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(2)
            .indentor(String::new());
        let mut text = ron::ser::to_string_pretty(self, config).context("serialising specs")?;
        text.push('\n');
        write_atomic(&path, text.as_bytes())?;
        Ok(path)
    }
}

/// Estimated CPU seconds of one stage's runs at `profile`.
fn stage_cost(stage: &'static dyn AnyStage, profile: &Profile) -> Option<f64> {
    let plan = pipeline::plan(&[stage], &crate::registry::ids(), profile, 0).ok()?;
    Some(plan.estimated_cost().1).filter(|c| *c > 0.0)
}

/// sqrt(cost at `profile` / cost at paper) per stage, from the plans' estimated costs.
fn paper_error_factors(stages: &[StageResult<'_>], profile: &str) -> BTreeMap<String, f64> {
    let (Ok(here), Ok(paper)) = (Profile::resolve(profile), Profile::resolve("paper")) else {
        return BTreeMap::new();
    };
    stages
        .iter()
        .filter_map(|(s, _)| {
            let f = (stage_cost(*s, &here)? / stage_cost(*s, &paper)?).sqrt();
            Some((s.id().to_string(), f.min(1.0)))
        })
        .collect()
}

/// REPORT.md's reachability section: how many parts with recorded specs can reach both
/// verdicts at this profile and at paper's errors, and a row for each that cannot at either.
pub fn section(md: &mut String, file: &SpecFile) {
    let _ = writeln!(md, "\n## Reachability of the trend tests (rule 11)\n");
    let judged: Vec<(&PartSpecs, PartReach, PartReach)> = file
        .parts
        .iter()
        .map(|p| {
            (
                p,
                PartReach::of(&p.specs, p.join, 1.0),
                PartReach::of(&p.specs, p.join, file.factor(&p.stage)),
            )
        })
        .collect();
    let specs: usize = file.parts.iter().map(|p| p.specs.len()).sum();
    let here = judged.iter().filter(|j| j.1.decides()).count();
    let paper = judged
        .iter()
        .filter(|j| j.1.decides() || j.2.decides())
        .count();
    let mismatched: usize = judged.iter().map(|j| j.1.mismatched).sum();
    let _ = writeln!(
        md,
        "Every trend test records a replayable spec (its kind, parameters, abscissae, errors and degrees of freedom; `verdicts/{}.specs.ron`). Each is replayed on constructed ordinates, far inside what it asks, far outside it and on its threshold, with this profile's errors and with paper's (scaled by sqrt(cost ratio) per stage; paper's extra grid points are not replayed). {} parts hold {specs} specs: {here} can reach both verdicts here, {paper} here or at paper's errors. Replays on the recorded numbers that differ from the recorded outcome: {mismatched}.\n",
        file.profile,
        judged.len()
    );
    let diagnostics = judged.iter().filter(|j| j.0.claim.starts_with('D')).count();
    if diagnostics > 0 {
        let _ = writeln!(
            md,
            "{diagnostics} of these parts belong to diagnostics (D...), which cannot fail by design and are not counted.\n"
        );
    }
    unspecified(md, &file.unspecified);
    let stuck: Vec<_> = judged
        .iter()
        .filter(|j| !j.0.claim.starts_with('D') && !j.1.decides() && !j.2.decides())
        .collect();
    if stuck.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "Parts that cannot reach both verdicts at either (out of range: the grid misses the feature's location, rule 2; otherwise a criterion to revise or a diagnostic):\n"
    );
    let _ = writeln!(md, "| claim | part | tests | here | at paper's errors |");
    let _ = writeln!(md, "|---|---|---|---|---|");
    for (p, h, q) in stuck {
        let mut kinds: Vec<&str> = p.specs.iter().map(|s| s.kind.name()).collect();
        kinds.dedup();
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} |",
            p.claim,
            cell(&p.part),
            kinds.join(", "),
            h.describe(),
            q.describe()
        );
    }
}

/// The parts without a spec: those reported, not judged, by name ("reported, not judged: no
/// spec", inconclusive by design), then the count of the others (not run at this profile, or
/// no replayable test decides them yet), by name.
fn unspecified(md: &mut String, parts: &[Unspecified]) {
    if parts.is_empty() {
        return;
    }
    let (reported, other): (Vec<&Unspecified>, Vec<&Unspecified>) =
        parts.iter().partition(|p| p.not_judged);
    let list = |ps: &[&Unspecified]| {
        ps.iter()
            .map(|p| format!("{} / {}", p.claim, cell(&p.part)))
            .collect::<Vec<_>>()
            .join("; ")
    };
    if !reported.is_empty() {
        let _ = writeln!(
            md,
            "Reported, not judged: no spec ({} parts, inconclusive by design): {}.\n",
            reported.len(),
            list(&reported)
        );
    }
    if !other.is_empty() {
        let _ = writeln!(
            md,
            "Other parts without a spec ({}: not run at this profile, or decided by no replayable test yet): {}.\n",
            other.len(),
            list(&other)
        );
    }
}
