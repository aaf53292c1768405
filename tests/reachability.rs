//! Rule 11's reachability harness across profiles: every part whose trend tests recorded
//! replayable specs (`verdicts/ci.specs.ron` from `make bless-verdicts`, `verdicts/quick.specs.ron`
//! from the committed quick report) is replayed on constructed ordinates far inside what it
//! asks, far outside it and on its threshold, at each profile's errors and at paper's (the
//! quick errors scaled by sqrt(cost ratio) per stage), and on paper's own grid (the specs the
//! stages record at paper's plan on quick's runs standing in, `paper_grid` of the quick file).
//! A part that can reach both verdicts nowhere is a defect of its criterion, unless its grid
//! misses the feature's location at every profile replayed (rule 2) or it is a diagnostic
//! (D..., which cannot fail by design and is not counted).

use std::collections::BTreeMap;
use std::path::Path;

use grainflow::analysis::reach::PartReach;
use grainflow::report::reach::{same_part, SpecFile};

fn load(profile: &str) -> SpecFile {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("verdicts/{profile}.specs.ron"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (run `make bless-verdicts` or `make report`)",
            path.display()
        )
    });
    SpecFile::parse(&text).unwrap()
}

/// (stage, claim, part) -> what it reaches on each profile replayed.
type Reached = BTreeMap<(String, String, String), Vec<(String, PartReach)>>;

fn reached() -> Reached {
    let mut all: Reached = BTreeMap::new();
    for profile in ["ci", "quick"] {
        let file = load(profile);
        for p in &file.parts {
            let key = (p.stage.clone(), p.claim.clone(), same_part(&p.part));
            let entry = all.entry(key).or_default();
            entry.push((profile.to_string(), PartReach::of(&p.specs, p.join, 1.0)));
            if profile == "quick" {
                entry.push((
                    "paper's errors".to_string(),
                    PartReach::of(&p.specs, p.join, file.factor(&p.stage)),
                ));
            }
        }
        for (key, r) in file.paper_grid_reach() {
            all.entry(key)
                .or_default()
                .push(("paper's grid".to_string(), r));
        }
    }
    all
}

/// The committed specs replay, on their recorded numbers, to their recorded outcomes.
#[test]
fn committed_specs_replay_to_their_recorded_outcomes() {
    for profile in ["ci", "quick"] {
        let file = load(profile);
        assert!(
            file.parts.len() > 100,
            "{profile}: {} parts",
            file.parts.len()
        );
        for p in &file.parts {
            let r = PartReach::of(&p.specs, p.join, 1.0);
            assert_eq!(r.mismatched, 0, "{profile} {} / {}", p.claim, p.part);
        }
    }
}

/// No counted part of quick (and so of paper's systems) is unable to reach both verdicts on
/// every profile replayed, except where the grid misses the feature's location on all of them.
#[test]
fn every_counted_part_can_reach_both_verdicts_somewhere() {
    let mut defects = Vec::new();
    for ((stage, claim, part), seen) in reached() {
        if claim.starts_with('D') || seen.iter().any(|(_, r)| r.decides()) {
            continue;
        }
        if seen.iter().all(|(p, _)| p == "ci" || p == "paper's grid") {
            // A part of ci's own small stand-in systems (e.g. d_w = 15 for the thesis's 75),
            // with no counterpart at quick or paper: ci's errors are not the thesis's, so it
            // is reported, not judged.
            eprintln!(
                "ci only, not judged: {stage} {claim} / {part}: {}",
                seen[0].1.describe()
            );
            continue;
        }
        if seen.iter().all(|(_, r)| r.out_of_range > 0) {
            continue;
        }
        let how: Vec<String> = seen
            .iter()
            .map(|(p, r)| format!("{p}: {}", r.describe()))
            .collect();
        defects.push(format!("{stage} {claim} / {part}: {}", how.join("; ")));
    }
    assert!(
        defects.is_empty(),
        "parts that can reach both verdicts nowhere:\n{}",
        defects.join("\n")
    );
}

/// Parts without a spec are listed apart from those with one, each marked when it is
/// reported, not judged (inconclusive by design, needing no spec). Files written before the
/// list was recorded have none.
#[test]
fn parts_without_a_spec_are_told_apart() {
    for profile in ["ci", "quick"] {
        let file = load(profile);
        for u in &file.unspecified {
            assert!(
                !file
                    .parts
                    .iter()
                    .any(|p| p.stage == u.stage && p.claim == u.claim && p.part == u.part),
                "{profile} {} / {}: listed both with and without specs",
                u.claim,
                u.part
            );
        }
        let reported = file.unspecified.iter().filter(|u| u.not_judged).count();
        eprintln!(
            "{profile}: {} parts without a spec, {reported} of them reported, not judged",
            file.unspecified.len()
        );
    }
}
