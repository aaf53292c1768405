//! The verdict file `verdicts/<profile>.ron`, written beside REPORT.md: every claim's verdict
//! and deciding number with its standard error, and the commit it was computed at, so that
//! `grainflow diff` can compare verdicts between commits. Its bytes depend only on the
//! verdicts, the profile, the seed and the source state (no timings), and it has its own
//! record types: a change to the stages' `Verdict` changes only [`ClaimRecord::from_verdict`].

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use super::StageResult;
use crate::analysis::{Outcome, Verdict};
use crate::fsutil::write_atomic;
use crate::pipeline::SourceState;

/// A claim's (or a claim part's) verdict as recorded, including "not judged" for the claims
/// of a stage that failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Judgement {
    /// Supported beyond its error bars.
    Reproduced,
    /// Contradicted beyond its error bars.
    NotReproduced,
    /// Error bars too wide to tell.
    Inconclusive,
    /// The stage failed, so the claim was not judged.
    NotJudged,
}

impl From<Outcome> for Judgement {
    fn from(o: Outcome) -> Self {
        match o {
            Outcome::Reproduced => Judgement::Reproduced,
            Outcome::NotReproduced => Judgement::NotReproduced,
            Outcome::Inconclusive => Judgement::Inconclusive,
        }
    }
}

impl std::fmt::Display for Judgement {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Judgement::Reproduced => "reproduced",
            Judgement::NotReproduced => "not reproduced",
            Judgement::Inconclusive => "inconclusive",
            Judgement::NotJudged => "not judged",
        })
    }
}

/// One part of a claim, where the stage reports parts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartRecord {
    /// What the part tests.
    pub part: String,
    /// Its verdict.
    pub verdict: Judgement,
    /// Its deciding number, where it has one.
    pub value: Option<f64>,
    /// That number's standard error.
    pub stderr: Option<f64>,
}

/// One claim's verdict and deciding number.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClaimRecord {
    /// Stage id, e.g. `fig2_07`.
    pub stage: String,
    /// Claim id, e.g. `C2.5`.
    pub claim: String,
    /// The verdict.
    pub verdict: Judgement,
    /// What the deciding number is (empty when not judged).
    pub quantity: String,
    /// The deciding number (NaN when not judged).
    pub value: f64,
    /// Its standard error.
    pub stderr: f64,
    /// The claim's parts (empty where the stage reports none).
    pub parts: Vec<PartRecord>,
}

impl ClaimRecord {
    /// The record of a judged claim of stage `stage`.
    pub fn from_verdict(stage: &str, v: &Verdict) -> Self {
        ClaimRecord {
            stage: stage.to_string(),
            claim: v.claim.clone(),
            verdict: v.verdict.into(),
            quantity: v.quantity.clone(),
            value: v.measured,
            stderr: v.error,
            parts: v
                .parts
                .iter()
                .map(|p| PartRecord {
                    part: p.name.clone(),
                    verdict: p.test.outcome.into(),
                    value: p.test.value.map(|e| e.value),
                    stderr: p.test.value.map(|e| e.stderr),
                })
                .collect(),
        }
    }

    /// The record of claim `claim` of a stage that failed.
    pub fn not_judged(stage: &str, claim: &str) -> Self {
        ClaimRecord {
            stage: stage.to_string(),
            claim: claim.to_string(),
            verdict: Judgement::NotJudged,
            quantity: String::new(),
            value: f64::NAN,
            stderr: f64::NAN,
            parts: Vec::new(),
        }
    }
}

/// The whole file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerdictFile {
    /// Profile name.
    pub profile: String,
    /// Master seed.
    pub master_seed: u64,
    /// `git rev-parse HEAD` when the verdicts were computed.
    pub commit: String,
    /// Tracked files differed from that commit.
    pub dirty: bool,
    /// Crate and result-format version.
    pub engine_version: String,
    /// Every claim, in report order.
    pub claims: Vec<ClaimRecord>,
}

impl VerdictFile {
    /// The verdicts of a report's stages.
    pub fn new(
        profile: &str,
        master_seed: u64,
        source: &SourceState,
        stages: &[StageResult<'_>],
    ) -> Self {
        let mut claims = Vec::new();
        for (stage, result) in stages {
            match result {
                Ok(r) => claims.extend(
                    r.verdicts
                        .iter()
                        .map(|v| ClaimRecord::from_verdict(r.id, v)),
                ),
                Err(_) => claims.extend(
                    stage
                        .claims()
                        .iter()
                        .map(|c| ClaimRecord::not_judged(stage.id(), c.id)),
                ),
            }
        }
        VerdictFile {
            profile: profile.to_string(),
            master_seed,
            commit: source.git_commit.clone(),
            dirty: source.git_dirty,
            engine_version: source.engine_version.clone(),
            claims,
        }
    }

    /// The file's text (pretty RON, one field a line, fixed order).
    pub fn to_ron(&self) -> Result<String> {
        let config = ron::ser::PrettyConfig::new().indentor("  ".to_string());
        let mut text = ron::ser::to_string_pretty(self, config).context("serialising verdicts")?;
        text.push('\n');
        Ok(text)
    }

    /// Parse a verdict file's text.
    pub fn parse(text: &str) -> Result<Self> {
        Ok(ron::from_str(text)?)
    }

    /// The commit, shortened, with ` (dirty)` when the tree differed from it.
    pub fn describe_commit(&self) -> String {
        let short: String = self.commit.chars().take(12).collect();
        if self.dirty {
            format!("{short} (dirty)")
        } else {
            short
        }
    }
}

/// `verdicts/<profile>.ron` relative to an output folder. A profile given as a file
/// (`my/fast.ron`) is named by its file stem (`fast`); characters other than letters, digits,
/// `-` and `_` become `_`.
pub fn relative_path(profile: &str) -> PathBuf {
    let stem = match profile.strip_suffix(".ron") {
        Some(p) => Path::new(p)
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default(),
        None => profile.to_string(),
    };
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    Path::new("verdicts").join(format!("{name}.ron"))
}

/// Write `file` to `<out>/verdicts/<profile>.ron` atomically; returns the path.
pub fn write(file: &VerdictFile, out: &Path) -> Result<PathBuf> {
    let path = out.join(relative_path(&file.profile));
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    write_atomic(&path, file.to_ron()?.as_bytes())?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::Estimate;

    fn sample() -> VerdictFile {
        let v = Verdict::new(
            "C2.5",
            Outcome::NotReproduced,
            "parts reproduced",
            Estimate::new(9.0, 0.0),
        );
        VerdictFile {
            profile: "ci".into(),
            master_seed: 1,
            commit: "0123456789abcdef0123456789abcdef01234567".into(),
            dirty: false,
            engine_version: "grainflow 0.1.0 (result format 4)".into(),
            claims: vec![
                ClaimRecord::from_verdict("fig2_07", &v),
                ClaimRecord {
                    stderr: f64::INFINITY,
                    ..ClaimRecord::from_verdict(
                        "fig2_07",
                        &Verdict::new("C2.6", Outcome::Inconclusive, "Kn", Estimate::new(0.4, 0.1)),
                    )
                },
                ClaimRecord::not_judged("fig2_08", "C2.7"),
            ],
        }
    }

    /// The file must read back as written, NaN and infinite errors included (a failed stage,
    /// a single batch), or `diff` would compare something other than what was recorded.
    #[test]
    fn round_trips_with_non_finite_numbers() {
        let file = sample();
        let text = file.to_ron().unwrap();
        let back = VerdictFile::parse(&text).unwrap();
        assert_eq!(back.claims[0], file.claims[0]);
        assert_eq!(back.claims[1].stderr, f64::INFINITY);
        assert!(back.claims[2].value.is_nan() && back.claims[2].verdict == Judgement::NotJudged);
        assert_eq!(back.to_ron().unwrap(), text, "deterministic bytes");
        assert!(
            text.contains("verdict: not_reproduced") && text.contains("parts: []"),
            "{text}"
        );
    }

    /// Built-in profiles keep their name; a profile file is named by its stem.
    #[test]
    fn file_names() {
        assert_eq!(relative_path("ci"), Path::new("verdicts/ci.ron"));
        assert_eq!(relative_path("my/fast.ron"), Path::new("verdicts/fast.ron"));
        assert_eq!(relative_path("a b"), Path::new("verdicts/a_b.ron"));
    }
}
