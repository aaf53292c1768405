//! Profiles `ci`, `quick` and `paper` are data: RON files under `profiles/`, embedded in the
//! binary, one block per stage (stage id -> that stage's own parameter struct). Loading is
//! strict: unknown stage ids, missing blocks and unknown fields are errors naming them.
//!
//! An optional top-level `shared` map holds parameter blocks used by several stages (e.g. the
//! chapter-2 channel settings under `"channel"`), so that stages asking for the same run build
//! identical configurations; a stage reads one with [`Profile::shared`].
//!
//! File layout:
//!
//! ```ron
//! (
//!     description: "what this profile is for",
//!     shared: { "channel": (length: 100.0, /* ... */) }, // optional
//!     stages: {
//!         "box_eos": (disks: (n: 400, nu: [0.1, 0.2]), /* ... */),
//!     },
//! )
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::Result;
use serde::de::DeserializeOwned;
use serde::Deserialize;

use super::UserError;

/// The built-in profiles, cheapest first.
pub const BUILTIN: [(&str, &str); 3] = [
    ("ci", include_str!("../../profiles/ci.ron")),
    ("quick", include_str!("../../profiles/quick.ron")),
    ("paper", include_str!("../../profiles/paper.ron")),
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProfileFile {
    description: String,
    #[serde(default)]
    shared: BTreeMap<String, ron::Value>,
    #[serde(default)]
    keep_final_states: bool,
    stages: BTreeMap<String, ron::Value>,
}

/// A parsed profile: per-stage parameter blocks, deserialised on demand by each stage.
#[derive(Clone, Debug)]
pub struct Profile {
    /// `ci`, `quick`, `paper`, or the path of a user-supplied file.
    pub name: String,
    /// One line saying what the profile is for.
    pub description: String,
    /// Whether runs keep their final states beside their run files by default, so that
    /// `grainflow run --extend` continues them instead of recomputing them (ci and quick:
    /// yes; paper: only with `--keep-final-states`).
    pub keep_final_states: bool,
    shared: BTreeMap<String, ron::Value>,
    stages: BTreeMap<String, ron::Value>,
}

impl Profile {
    /// A built-in profile by name, or a RON file when `name` ends in `.ron`.
    pub fn resolve(name: &str) -> Result<Self> {
        if name.ends_with(".ron") {
            let text = std::fs::read_to_string(Path::new(name))
                .map_err(|e| UserError::new(format!("--profile {name}: cannot read ({e})")))?;
            return Self::parse(name, &text);
        }
        let (_, text) = BUILTIN.iter().find(|(n, _)| *n == name).ok_or_else(|| {
            UserError::new(format!(
                "--profile {name}: unknown profile; allowed: ci, quick, paper or a path ending in .ron"
            ))
        })?;
        Self::parse(name, text)
    }

    /// Parse profile text; `name` is used in messages.
    pub fn parse(name: &str, text: &str) -> Result<Self> {
        let file: ProfileFile =
            ron::from_str(text).map_err(|e| UserError::new(format!("profile {name}: {e}")))?;
        Ok(Profile {
            name: name.to_string(),
            description: file.description,
            keep_final_states: file.keep_final_states,
            shared: file.shared,
            stages: file.stages,
        })
    }

    /// Fail on blocks for stages that do not exist (a typo in a stage id).
    pub fn check_stage_ids<'a>(
        &self,
        known: impl IntoIterator<Item = &'a str> + Clone,
    ) -> Result<()> {
        for id in self.stages.keys() {
            if !known.clone().into_iter().any(|k| k == id) {
                let allowed: Vec<&str> = known.clone().into_iter().collect();
                return Err(UserError::new(format!(
                    "profile {}: unknown stage `{id}`; allowed: {}",
                    self.name,
                    allowed.join(", ")
                ))
                .into());
            }
        }
        Ok(())
    }

    /// The raw parameter block of one stage.
    pub fn block(&self, stage: &str) -> Result<&ron::Value> {
        self.stages.get(stage).ok_or_else(|| {
            UserError::new(format!(
                "profile {}: no block for stage `{stage}`",
                self.name
            ))
            .into()
        })
    }

    /// A stage's block deserialised into its own parameter type (which should use
    /// `#[serde(deny_unknown_fields)]`).
    pub fn params<T: DeserializeOwned>(&self, stage: &str) -> Result<T> {
        self.block(stage)?
            .clone()
            .into_rust()
            .map_err(|e| UserError::new(format!("profile {}: {e}", self.name)).into())
    }

    /// A block of the top-level `shared` map deserialised into `T` (which should use
    /// `#[serde(deny_unknown_fields)]`); a missing key is an error naming it.
    pub fn shared<T: DeserializeOwned>(&self, key: &str) -> Result<T> {
        let block = self.shared.get(key).ok_or_else(|| {
            UserError::new(format!("profile {}: no `shared` block `{key}`", self.name))
        })?;
        block.clone().into_rust().map_err(|e| {
            UserError::new(format!("profile {} shared `{key}`: {e}", self.name)).into()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Block {
        length: f64,
    }

    #[test]
    fn shared_blocks_are_optional_strict_and_named_in_errors() {
        let p = Profile::parse("x", "(description: \"\", stages: {})").unwrap();
        let err = p.shared::<Block>("channel").unwrap_err().to_string();
        assert!(err.contains("`channel`"), "{err}");

        let text = "(description: \"\", shared: {\"channel\": (length: 50.0)}, stages: {})";
        let p = Profile::parse("x", text).unwrap();
        assert_eq!(
            p.shared::<Block>("channel").unwrap(),
            Block { length: 50.0 }
        );

        let text =
            "(description: \"\", shared: {\"channel\": (length: 50.0, typo: 1)}, stages: {})";
        let err = Profile::parse("x", text)
            .unwrap()
            .shared::<Block>("channel")
            .unwrap_err()
            .to_string();
        assert!(err.contains("typo"), "{err}");
    }
}
