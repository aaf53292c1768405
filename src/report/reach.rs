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
use crate::pipeline::{self, AnyStage, Executed, Plan, Profile, SourceState, StageReport};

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
    /// The specs the stages record on paper's own grid ([`PaperGrid::parts`]; empty at paper
    /// itself and in files written before it was recorded), one part a line.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub paper_grid: Vec<PartSpecs>,
    /// Stages that could not be analysed on paper's grid ([`PaperGrid::failed`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub paper_grid_failed: Vec<(String, String)>,
}

/// The specs every stage records when analysed at paper's plan on stand-in runs
/// ([`pipeline::stand_in::standing_in`]: each paper run stood in for by this profile's nearest
/// run of the stage, with paper's configuration). The abscissae the stages read from a run's
/// configuration (the thesis's axes) are paper's; ordinates, errors and our own measured axes
/// are the stand-ins', and the errors are scaled by the stage's paper error factor when
/// replayed. A point whose stand-in gives no finite value at paper's system drops out.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PaperGrid {
    /// Every part with at least one spec, in report order.
    pub parts: Vec<PartSpecs>,
    /// Stages that could not be analysed on stand-in runs, with why.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub failed: Vec<(String, String)>,
}

/// A part's name without a trailing parenthesis that names the profile's own system (e.g.
/// `(thesis; here W/d = 157.08)`): the same part on every profile.
pub fn same_part(name: &str) -> String {
    match name.rfind(" (") {
        Some(i) if name.ends_with(')') && !name[i + 2..].contains('(') => name[..i].to_string(),
        _ => name.to_string(),
    }
}

/// The parts of one analysed stage, with specs and without.
fn parts_of(r: &StageReport) -> (Vec<PartSpecs>, Vec<Unspecified>) {
    let (mut parts, mut unspecified) = (Vec::new(), Vec::new());
    for v in &r.verdicts {
        for p in &v.parts {
            if p.test.specs.is_empty() {
                unspecified.push(Unspecified {
                    stage: r.id.to_string(),
                    claim: v.claim.clone(),
                    part: p.name.clone(),
                    not_judged: p.test.not_judged,
                });
            } else {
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
    (parts, unspecified)
}

/// Every stage of `here` analysed at paper's plan on runs of `done` standing in for paper's
/// ([`PaperGrid`]); None when `here` is paper itself or paper's profile cannot be read. A
/// stage whose analysis fails on the stand-ins is listed with why, not fatal: the stand-ins'
/// results need not fit paper's systems.
pub fn paper_grid(here: &Plan, done: &Executed, source: &SourceState) -> Option<PaperGrid> {
    let paper = Profile::resolve("paper").ok()?;
    if here.profile.name == paper.name {
        return None;
    }
    let mut grid = PaperGrid::default();
    for planned in &here.stages {
        let stage = planned.stage;
        let analysed = pipeline::plan(&[stage], &crate::registry::ids(), &paper, here.master_seed)
            .and_then(|plan| {
                let stand_in = pipeline::stand_in::standing_in(here, done, &plan);
                pipeline::analyse(&plan, &stand_in, &plan.stages[0], source)
            });
        match analysed {
            Ok(r) => grid.parts.extend(parts_of(&r).0),
            Err(e) => grid.failed.push((stage.id().to_string(), format!("{e:#}"))),
        }
    }
    Some(grid)
}

impl SpecFile {
    /// The specs of a report's analysed stages.
    pub fn new(profile: &str, source: &SourceState, stages: &[StageResult<'_>]) -> SpecFile {
        let (mut parts, mut unspecified) = (Vec::new(), Vec::new());
        for (_, result) in stages {
            let Ok(r) = result else { continue };
            let (p, u) = parts_of(r);
            parts.extend(p);
            unspecified.extend(u);
        }
        SpecFile {
            profile: profile.to_string(),
            commit: source.git_commit.clone(),
            dirty: source.git_dirty,
            paper_error_factor: paper_error_factors(stages, profile),
            parts,
            unspecified,
            paper_grid: Vec::new(),
            paper_grid_failed: Vec::new(),
        }
    }

    /// The same file with the specs recorded on paper's own grid.
    pub fn with_paper_grid(mut self, grid: Option<PaperGrid>) -> SpecFile {
        if let Some(g) = grid {
            self.paper_grid = g.parts;
            self.paper_grid_failed = g.failed;
        }
        self
    }

    /// What each part reaches on paper's own grid, with paper's errors, by (stage, claim,
    /// [`same_part`] name); empty without a paper grid.
    pub fn paper_grid_reach(&self) -> BTreeMap<(String, String, String), PartReach> {
        self.paper_grid
            .iter()
            .map(|p| {
                (
                    (p.stage.clone(), p.claim.clone(), same_part(&p.part)),
                    PartReach::of(&p.specs, p.join, self.factor(&p.stage)),
                )
            })
            .collect()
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
        "Every trend test records a replayable spec (its kind, parameters, abscissae, errors and degrees of freedom; `verdicts/{}.specs.ron`). Each is replayed on constructed ordinates, far inside what it asks, far outside it and on its threshold, with this profile's errors and with paper's (scaled by sqrt(cost ratio) per stage). {} parts hold {specs} specs: {here} can reach both verdicts here, {paper} here or at paper's errors. Replays on the recorded numbers that differ from the recorded outcome: {mismatched}.\n",
        file.profile,
        judged.len()
    );
    let grid = file.paper_grid_reach();
    if !file.paper_grid.is_empty() {
        let specs: usize = file.paper_grid.iter().map(|p| p.specs.len()).sum();
        let deciding = grid.values().filter(|r| r.decides()).count();
        let failed = if file.paper_grid_failed.is_empty() {
            String::new()
        } else {
            format!(
                " Stages that could not be analysed on the stand-ins: {}.",
                file.paper_grid_failed
                    .iter()
                    .map(|(id, why)| format!("{id} ({})", cell(why.lines().next().unwrap_or(""))))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        };
        let _ = writeln!(
            md,
            "On paper's own grid: every stage analysed at paper's plan, each paper run stood in for by this profile's nearest run of the stage with paper's configuration (the thesis's axes are paper's; our own measured axes are the stand-ins', and a point the stand-in cannot measure at paper's system drops out; ordinates are constructed in the replay, errors scaled as above), {} parts hold {specs} specs and {deciding} can reach both verdicts.{failed}\n",
            file.paper_grid.len()
        );
    }
    let diagnostics = judged.iter().filter(|j| j.0.claim.starts_with('D')).count();
    if diagnostics > 0 {
        let _ = writeln!(
            md,
            "{diagnostics} of these parts belong to diagnostics (D...), which cannot fail by design and are not counted.\n"
        );
    }
    unspecified(md, &file.unspecified);
    let on_grid = |p: &PartSpecs| grid.get(&(p.stage.clone(), p.claim.clone(), same_part(&p.part)));
    let stuck: Vec<_> = judged
        .iter()
        .filter(|j| {
            !j.0.claim.starts_with('D')
                && !j.1.decides()
                && !j.2.decides()
                && !on_grid(j.0).is_some_and(PartReach::decides)
        })
        .collect();
    if stuck.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "Parts that cannot reach both verdicts at any (out of range: the grid misses the feature's location, rule 2; otherwise a criterion to revise or a diagnostic):\n"
    );
    let _ = writeln!(
        md,
        "| claim | part | tests | here | at paper's errors | on paper's grid |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for (p, h, q) in stuck {
        let mut kinds: Vec<&str> = p.specs.iter().map(|s| s.kind.name()).collect();
        kinds.dedup();
        let g = match on_grid(p) {
            _ if file.paper_grid.is_empty() => "not replayed".to_string(),
            Some(r) => r.describe(),
            None => "no such part".to_string(),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {g} |",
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
