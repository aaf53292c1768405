//! Shards: a plan's unique runs split into `n` parts of about equal estimated cost, so that
//! `n` processes (cluster array tasks, or machines sharing a cache folder) compute them side
//! by side. The split depends on the plan alone (longest estimated run first, each to the
//! shard with the least estimated work so far, ties by run hash and shard number), so every
//! process that plans the same stages at the same profile computes the same shards without
//! talking to the others.

use std::fmt;
use std::str::FromStr;

use super::{estimated_cpu_seconds, Plan, PlannedRun, UserError};

/// Shard `index` of `count` (1-based, as `--shard 3/8` and a cluster array task id).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1 to `count`.
    pub index: usize,
    /// Number of shards (>= 1).
    pub count: usize,
}

impl FromStr for Shard {
    type Err = UserError;

    fn from_str(s: &str) -> Result<Self, UserError> {
        let bad = || {
            UserError::new(format!(
                "invalid --shard `{s}`: allowed i/n with 1 <= i <= n, e.g. 3/8"
            ))
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The plan's runs in `count` shards of balanced estimated cost (module documentation);
/// shard `k` (1-based) is element `k - 1`. Shards may be empty when there are fewer runs.
pub fn partition(plan: &Plan, count: usize) -> Vec<Vec<&PlannedRun>> {
    let mut runs: Vec<&PlannedRun> = plan.runs.values().collect();
    runs.sort_by(|a, b| {
        estimated_cpu_seconds(&b.config)
            .total_cmp(&estimated_cpu_seconds(&a.config))
            .then_with(|| a.hash.cmp(&b.hash))
    });
    let count = count.max(1);
    let mut shards: Vec<Vec<&PlannedRun>> = vec![Vec::new(); count];
    let mut load = vec![0.0f64; count];
    for run in runs {
        let lightest = (0..count)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
            .unwrap_or(0);
        load[lightest] += estimated_cpu_seconds(&run.config);
        shards[lightest].push(run);
    }
    shards
}

impl Plan {
    /// The same plan restricted to the runs of `shard` (its stages keep their full run lists,
    /// so a shard is for computing, not for analysing).
    pub fn shard(&self, shard: Shard) -> Plan {
        let keep: Vec<_> = partition(self, shard.count)
            .swap_remove(shard.index - 1)
            .into_iter()
            .map(|r| r.hash.clone())
            .collect();
        let mut out = self.clone();
        out.runs.retain(|h, _| keep.contains(h));
        out
    }
}

/// Estimated CPU seconds of each shard and of its longest run.
pub fn shard_costs(shards: &[Vec<&PlannedRun>]) -> Vec<(f64, f64)> {
    shards
        .iter()
        .map(|s| {
            let costs = s.iter().map(|r| estimated_cpu_seconds(&r.config));
            costs.fold((0.0, 0.0), |(t, m), c| (t + c, f64::max(m, c)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `i/n` parses for 1 <= i <= n only; anything else is a user error naming the option.
    #[test]
    fn shard_syntax() {
        assert_eq!(
            "3/8".parse::<Shard>().unwrap(),
            Shard { index: 3, count: 8 }
        );
        for bad in ["0/4", "5/4", "1/0", "2", "a/b", "-1/3"] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.0.contains("--shard"), "{bad}: {e:?}");
        }
    }
}
