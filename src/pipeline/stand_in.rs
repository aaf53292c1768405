//! Stand-in runs for another plan's grid (rule 11's reachability on paper's own grid): each
//! run a stage plans at another profile is stood in for by the computed run of the same stage
//! whose key lies nearest, with the other plan's configuration, so that the stage's criteria
//! can be analysed, and their specs replayed, on that plan's abscissae without running it.
//! What a stage reads from a run's configuration (the swept parameters behind the thesis's
//! axes) is the other plan's; what it measures from the result (ordinates, errors, our own
//! axes) is the stand-in's, which the replay replaces with constructed ordinates anyway. A
//! measurement the stand-in's result cannot give at the other configuration (a bin beyond its
//! profile) comes out undefined, and that point drops out of its curve.

use std::sync::Arc;

use super::{Executed, Plan, Run};
use crate::analysis::key::{Key, KeyValue};

/// How far apart two keys lie: over the names they share, |ln(a / b)| for positive numbers
/// of the same sign, |a - b| for others, and 1e6 for names that differ in value; names only
/// one key has add nothing. Keys of one stage share their names, so this orders a stage's
/// runs by likeness.
fn distance(a: &Key, b: &Key) -> f64 {
    a.pairs()
        .iter()
        .filter_map(|(name, va)| {
            let vb = b.get(name)?;
            Some(match (va, vb) {
                (KeyValue::Num(x), KeyValue::Num(y)) if x * y > 0.0 => (x / y).ln().abs(),
                (KeyValue::Num(x), KeyValue::Num(y)) => (x - y).abs(),
                (KeyValue::Name(x), KeyValue::Name(y)) if x == y => 0.0,
                _ => 1e6,
            })
        })
        .sum()
}

/// The runs of `there` stood in for by the nearest runs of `here` already in `done` (same
/// stage, nearest key, ties to the first): each carries `there`'s hash and configuration and
/// the stand-in's result. Runs of a stage `here` does not plan, or has none computed of, are
/// left out (analysing that stage then fails as "not computed").
pub fn standing_in(here: &Plan, done: &Executed, there: &Plan) -> Executed {
    let mut out = Executed::default();
    for stage in &there.stages {
        let Some(own) = here
            .stages
            .iter()
            .find(|s| s.stage.id() == stage.stage.id())
        else {
            continue;
        };
        let computed: Vec<(&Key, &Arc<Run>)> = own
            .keys
            .iter()
            .zip(&own.hashes)
            .filter_map(|(k, h)| Some((k, done.runs.get(h)?)))
            .collect();
        for (key, hash) in stage.keys.iter().zip(&stage.hashes) {
            let (Some(planned), Some((_, run))) = (
                there.runs.get(hash),
                computed
                    .iter()
                    .min_by(|a, b| distance(key, a.0).total_cmp(&distance(key, b.0))),
            ) else {
                continue;
            };
            let mut stand_in = Run::clone(run);
            stand_in.hash = hash.clone();
            stand_in.config = planned.config.clone();
            out.runs.insert(hash.clone(), Arc::new(stand_in));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::key;

    /// The nearest key on a log scale: W/d = 1413 is nearer 942 than 5497; a differing name
    /// outweighs any number.
    #[test]
    fn keys_are_near_on_a_log_scale_and_names_must_match() {
        let a = key!(w = 1413.0, wall = "rough");
        let near = key!(w = 942.0, wall = "rough");
        let far = key!(w = 5497.0, wall = "rough");
        let other = key!(w = 1413.0, wall = "smooth");
        assert!(distance(&a, &near) < distance(&a, &far));
        assert!(distance(&a, &other) > distance(&a, &far));
        assert_eq!(distance(&a, &a), 0.0);
    }
}
