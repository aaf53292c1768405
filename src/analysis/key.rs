//! Runs tagged by named keys. A stage plans its runs as a [`RunSet`] of (key, configuration)
//! pairs, e.g. `key!(beta_w = -0.95, e_n = 0.9999, W = 62.83)`, and its analysis finds their
//! results by key in [`Keyed`], never by run order. A stage also states which keys its
//! analysis cannot do without ([`RunSet::require`]); the pipeline checks them at plan time, so a
//! profile that drops a thesis value is an error before anything runs, not a silently missing
//! verdict part.

use std::fmt;

use anyhow::{bail, Result};
use serde::Serialize;

use crate::scenes::RunConfig;

/// Two key values are the same parameter value when they agree to this relative precision
/// (profile values are typed by hand: 0.9999, 1413.71).
const SAME: f64 = 1e-9;

/// One named value of a key: a number (beta_w, e_n, W/d) or a case name.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum KeyValue {
    /// A parameter value.
    Num(f64),
    /// A case name (e.g. the stiff case `S5`).
    Name(String),
}

impl KeyValue {
    fn same(&self, other: &KeyValue) -> bool {
        match (self, other) {
            (KeyValue::Num(a), KeyValue::Num(b)) => (a - b).abs() <= SAME * a.abs().max(1.0),
            (KeyValue::Name(a), KeyValue::Name(b)) => a == b,
            _ => false,
        }
    }

    /// The number, if this is one.
    pub fn num(&self) -> Option<f64> {
        match self {
            KeyValue::Num(x) => Some(*x),
            KeyValue::Name(_) => None,
        }
    }
}

impl From<f64> for KeyValue {
    fn from(x: f64) -> Self {
        KeyValue::Num(x)
    }
}

impl From<usize> for KeyValue {
    fn from(x: usize) -> Self {
        KeyValue::Num(x as f64)
    }
}

impl From<&str> for KeyValue {
    fn from(s: &str) -> Self {
        KeyValue::Name(s.to_string())
    }
}

impl From<String> for KeyValue {
    fn from(s: String) -> Self {
        KeyValue::Name(s)
    }
}

impl fmt::Display for KeyValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KeyValue::Num(x) => write!(f, "{x}"),
            KeyValue::Name(s) => f.write_str(s),
        }
    }
}

/// A run's tag: named values in the order given. A key with fewer names selects every run
/// whose key agrees on those names ([`Key::matches`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Key(Vec<(&'static str, KeyValue)>);

/// `key!(beta_w = -0.95, e_n = 0.9999)`: a [`Key`] from `name = value` pairs.
#[macro_export]
macro_rules! key {
    ($($name:ident = $value:expr),* $(,)?) => {
        $crate::analysis::key::Key::new(vec![
            $((stringify!($name), $crate::analysis::key::KeyValue::from($value))),*
        ])
    };
}

impl Key {
    /// A key from (name, value) pairs.
    pub fn new(pairs: Vec<(&'static str, KeyValue)>) -> Key {
        Key(pairs)
    }

    /// This key with one more (name, value) pair.
    pub fn with(mut self, name: &'static str, value: impl Into<KeyValue>) -> Key {
        self.0.push((name, value.into()));
        self
    }

    /// The value of `name`, if the key has it.
    pub fn get(&self, name: &str) -> Option<&KeyValue> {
        self.0.iter().find(|(n, _)| *n == name).map(|(_, v)| v)
    }

    /// The numeric value of `name`; an error naming the key when it has none.
    pub fn num(&self, name: &str) -> Result<f64> {
        match self.get(name).and_then(KeyValue::num) {
            Some(x) => Ok(x),
            None => bail!("run key {self} has no number `{name}`"),
        }
    }

    /// Whether every (name, value) of `partial` is in this key.
    pub fn matches(&self, partial: &Key) -> bool {
        partial
            .0
            .iter()
            .all(|(n, v)| self.get(n).is_some_and(|mine| mine.same(v)))
    }

    /// The pairs, in order.
    pub fn pairs(&self) -> &[(&'static str, KeyValue)] {
        &self.0
    }
}

impl fmt::Display for Key {
    /// `beta_w = -0.95, e_n = 0.9999`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|(n, v)| format!("{n} = {v}")).collect();
        f.write_str(&parts.join(", "))
    }
}

/// The runs a stage needs, each tagged by its key, and the keys its analysis requires.
#[derive(Clone, Debug, Default)]
pub struct RunSet {
    /// (key, configuration) in request order.
    pub runs: Vec<(Key, RunConfig)>,
    /// Partial keys each of which must select at least one run (checked at plan time).
    pub required: Vec<Key>,
}

impl RunSet {
    /// No runs.
    pub fn new() -> RunSet {
        RunSet::default()
    }

    /// Add a run.
    pub fn push(&mut self, key: Key, cfg: RunConfig) {
        self.runs.push((key, cfg));
    }

    /// Add a run (builder form).
    pub fn with(mut self, key: Key, cfg: RunConfig) -> RunSet {
        self.push(key, cfg);
        self
    }

    /// Add every run of `other`, and its requirements.
    pub fn extend(&mut self, other: RunSet) {
        self.runs.extend(other.runs);
        self.required.extend(other.required);
    }

    /// The same runs with `name = value` added to every key, e.g. the figure panel they serve
    /// when a stage uses one run in two roles (a Kn sweep and a profile set may share a run);
    /// requirements unchanged.
    pub fn tagged(mut self, name: &'static str, value: impl Into<KeyValue>) -> RunSet {
        let value = value.into();
        for (k, _) in &mut self.runs {
            k.0.push((name, value.clone()));
        }
        self
    }

    /// Declare that the analysis needs at least one run matching `partial`.
    pub fn require(mut self, partial: Key) -> RunSet {
        self.required.push(partial);
        self
    }

    /// Check the set: no two runs share a key, and every required key selects a run. The
    /// error names the key and lists the keys planned.
    pub fn check(&self) -> Result<()> {
        for (i, (a, _)) in self.runs.iter().enumerate() {
            if self.runs[..i]
                .iter()
                .any(|(b, _)| b.matches(a) && a.matches(b))
            {
                bail!("two runs are tagged with the same key {a}");
            }
        }
        for r in &self.required {
            if !self.runs.iter().any(|(k, _)| k.matches(r)) {
                let planned: Vec<String> = self.runs.iter().map(|(k, _)| k.to_string()).collect();
                bail!(
                    "the analysis needs a run with {r}, which this profile does not plan (planned: {})",
                    if planned.is_empty() { "none".to_string() } else { planned.join("; ") }
                );
            }
        }
        Ok(())
    }
}

/// Per-run values of type `T` (for example a channel run's statistics), found by key.
pub struct Keyed<'a, T> {
    items: Vec<(&'a Key, &'a T)>,
}

impl<'a, T> Clone for Keyed<'a, T> {
    fn clone(&self) -> Self {
        Keyed {
            items: self.items.clone(),
        }
    }
}

impl<'a, T> Keyed<'a, T> {
    /// Pair keys with values (same order).
    pub fn new(keys: &'a [Key], values: &'a [T]) -> Self {
        Keyed {
            items: keys.iter().zip(values).collect(),
        }
    }

    /// From (key, value) pairs.
    pub fn from_pairs(items: Vec<(&'a Key, &'a T)>) -> Self {
        Keyed { items }
    }

    /// Derive a value per run (e.g. channel statistics from each run), keeping the keys.
    pub fn derive<U>(&self, f: impl Fn(&'a Key, &'a T) -> Result<U>) -> Result<Derived<'a, U>> {
        let mut keys = Vec::with_capacity(self.items.len());
        let mut values = Vec::with_capacity(self.items.len());
        for (k, v) in &self.items {
            values.push(f(k, v)?);
            keys.push(*k);
        }
        Ok(Derived { keys, values })
    }

    /// The runs matching `partial`, in request order.
    pub fn select(&self, partial: &Key) -> Keyed<'a, T> {
        Keyed {
            items: self
                .items
                .iter()
                .copied()
                .filter(|(k, _)| k.matches(partial))
                .collect(),
        }
    }

    /// The one run matching `partial`; an error when none or several match.
    pub fn one(&self, partial: &Key) -> Result<&'a T> {
        let found = self.select(partial);
        match found.items.as_slice() {
            [(_, v)] => Ok(v),
            [] => bail!("no run with {partial} among this stage's runs"),
            many => bail!(
                "{} runs match {partial}; add a key to tell them apart",
                many.len()
            ),
        }
    }

    /// The distinct values of the numeric key `name`, in first-seen order.
    pub fn values(&self, name: &str) -> Vec<f64> {
        let mut out: Vec<f64> = Vec::new();
        for (k, _) in &self.items {
            if let Some(x) = k.get(name).and_then(KeyValue::num) {
                if !out
                    .iter()
                    .any(|y| KeyValue::Num(*y).same(&KeyValue::Num(x)))
                {
                    out.push(x);
                }
            }
        }
        out
    }

    /// One group per distinct value of `name`, in first-seen order.
    pub fn group_by(&self, name: &'static str) -> Vec<(f64, Keyed<'a, T>)> {
        self.values(name)
            .into_iter()
            .map(|v| (v, self.select(&Key::default().with(name, v))))
            .collect()
    }

    /// (key, value) pairs in request order.
    pub fn iter(&self) -> impl Iterator<Item = (&'a Key, &'a T)> + '_ {
        self.items.iter().copied()
    }

    /// The values in request order.
    pub fn all(&self) -> Vec<&'a T> {
        self.items.iter().map(|(_, v)| *v).collect()
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// Whether there are no runs.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }
}

/// Values derived from each run of a [`Keyed`] set, owned, with the runs' keys; view them by
/// key with [`Derived::keyed`].
pub struct Derived<'a, U> {
    keys: Vec<&'a Key>,
    values: Vec<U>,
}

impl<'a, U> Derived<'a, U> {
    /// The derived values, found by key.
    pub fn keyed(&self) -> Keyed<'_, U> {
        Keyed {
            items: self.keys.iter().copied().zip(&self.values).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenes::{CollisionModel, Init, ObserveConfig, RunConfig, RunLength, SceneConfig};

    fn cfg() -> RunConfig {
        RunConfig {
            scene: SceneConfig::Box {
                dim: 2,
                n: 100,
                nu: 0.1,
            },
            model: CollisionModel {
                e_n: 1.0,
                tc: 0.0,
                dr_tol: None,
                init: Init::Random,
            },
            length: RunLength {
                transient_cpp: 1.0,
                detect_plateau: false,
                max_transient_cpp: 1.0,
                sample_cpp: 1.0,
                snapshot_every_cpp: 1.0,
                batches: 2,
            },
            observe: ObserveConfig::default(),
            replica: 0,
        }
    }

    #[test]
    fn keys_match_on_the_names_they_share_to_typing_precision() {
        let k = key!(beta_w = -0.95, e_n = 0.9999, W = 62.83);
        assert!(k.matches(&key!(beta_w = -0.95)));
        assert!(k.matches(&key!(e_n = 0.9999 + 1e-13)));
        assert!(!k.matches(&key!(beta_w = -0.9)));
        assert!(
            !k.matches(&key!(L = 500.0)),
            "a name the key lacks never matches"
        );
        assert_eq!(k.to_string(), "beta_w = -0.95, e_n = 0.9999, W = 62.83");
    }

    #[test]
    fn a_required_key_missing_from_the_plan_is_an_error_naming_it() {
        let set = RunSet::new()
            .with(key!(beta_w = -0.9), cfg())
            .require(key!(beta_w = -0.95));
        let e = set.check().unwrap_err().to_string();
        assert!(
            e.contains("beta_w = -0.95") && e.contains("beta_w = -0.9"),
            "{e}"
        );
        let twice = RunSet::new()
            .with(key!(beta_w = -0.9), cfg())
            .with(key!(beta_w = -0.9), cfg());
        assert!(twice.check().is_err(), "duplicate keys are ambiguous");
        let ok = RunSet::new()
            .with(key!(beta_w = -0.95, W = 1.0), cfg())
            .require(key!(beta_w = -0.95));
        ok.check().unwrap();
    }

    /// One run in two roles: tagged, the two keys differ and each role selects only its own.
    #[test]
    fn tagged_runs_are_told_apart_by_their_tag() {
        let role = |tag: &str| {
            RunSet::new()
                .with(key!(b = 1.0, w = 10.0), cfg())
                .tagged("panel", tag)
        };
        let mut set = role("a");
        set.extend(role("b"));
        set.check().unwrap();
        let (keys, vals): (Vec<Key>, Vec<usize>) = set
            .runs
            .iter()
            .enumerate()
            .map(|(i, (k, _))| (k.clone(), i))
            .unzip();
        let r = Keyed::new(&keys, &vals);
        assert_eq!(*r.one(&key!(panel = "b", b = 1.0)).unwrap(), 1);
        assert_eq!(r.select(&key!(b = 1.0)).len(), 2);
    }

    #[test]
    fn results_are_found_by_key_not_order() {
        let keys = vec![
            key!(b = 1.0, w = 10.0),
            key!(b = 2.0, w = 10.0),
            key!(b = 1.0, w = 20.0),
        ];
        let vals = vec!["a", "b", "c"];
        let r = Keyed::new(&keys, &vals);
        assert_eq!(*r.one(&key!(b = 1.0, w = 20.0)).unwrap(), "c");
        assert!(r.one(&key!(b = 1.0)).is_err(), "two runs match");
        assert!(r.one(&key!(b = 3.0)).is_err());
        assert_eq!(r.values("b"), vec![1.0, 2.0]);
        let groups = r.group_by("b");
        assert_eq!(groups[0].1.all(), vec![&"a", &"c"]);
    }
}
