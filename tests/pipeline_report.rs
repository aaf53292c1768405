//! REPORT.md layout from fake-runner results: summary rows, counts, per-stage sections, the
//! pipeline and per-claim cost tables, a failed stage reported as not judged, and the
//! "Changes" section of `report --against`.

mod common;

use grainflow::analysis::{fmt_sig, Needs, Outcome};
use grainflow::pipeline::{self, Options, Profile, SourceState};
use grainflow::registry as stages;
use grainflow::report::diff;
use grainflow::report::verdicts::{Judgement, VerdictFile};

use common::{fake_run, scratch};

#[test]
fn report_rows_counts_and_sections() {
    let stage = stages::find("box_eos").unwrap();
    let plan = pipeline::plan(
        &[stage],
        &stages::ids(),
        &Profile::resolve("ci").unwrap(),
        1,
    )
    .unwrap();
    let opts = Options {
        results_dir: scratch("report"),
        jobs: 1,
        progress: false,
        log_lines: false,
        checkpoint_every_cpp: None,
        keep_final_states: false,
    };
    let done = pipeline::execute(&plan, &fake_run, &opts).unwrap();
    let source = SourceState::current();
    let ok = pipeline::analyse(&plan, &done, &plan.stages[0], &source);
    let md = grainflow::report::markdown("ci", 1, &source, &[(stage, &ok)]);
    assert!(md.contains("| V1 | box_eos | reproduced |"), "{md}");
    assert!(md.contains("| V2 | box_eos | reproduced |"), "{md}");
    assert!(md.contains("Thesis claims: **0 reproduced, 0 not reproduced, 0 inconclusive** of 0."));
    assert!(md.contains("Engine checks: **2 reproduced, 0 not reproduced, 0 inconclusive** of 2."));
    // Provenance names the binary's commit and the source hash that keys its runs.
    let sources = format!("sources `{}`", &pipeline::SOURCE_HASH[..12]);
    let commit = format!("report at commit {};", source.describe());
    for part in [
        "![box_eos](figures/box_eos.svg)",
        "**Assumptions**",
        "**Cost**",
        "**Provenance**",
        "master seed 1",
        &sources,
        &commit,
    ] {
        assert!(md.contains(part), "{part} missing in {md}");
    }
    for run in plan.runs.keys() {
        assert!(
            md.contains(run.short()),
            "config hash {} listed",
            run.short()
        );
    }

    let failed: anyhow::Result<_> = Err(anyhow::anyhow!("boom"));
    let md = grainflow::report::markdown("ci", 1, &source, &[(stage, &failed)]);
    assert!(
        md.contains("| V1 | box_eos | not judged | stage failed: boom |"),
        "{md}"
    );
    assert!(md.contains("**2 not judged (stage failed)**"), "{md}");
}

#[test]
fn report_costs_the_pipeline_and_each_inconclusive_claim() {
    let stage = stages::find("box_eos").unwrap();
    let plan = pipeline::plan(
        &[stage],
        &stages::ids(),
        &Profile::resolve("ci").unwrap(),
        1,
    )
    .unwrap();
    let opts = Options {
        results_dir: scratch("report-cost"),
        jobs: 1,
        progress: false,
        log_lines: false,
        checkpoint_every_cpp: None,
        keep_final_states: false,
    };
    let done = pipeline::execute(&plan, &fake_run, &opts).unwrap();
    let source = SourceState::current();
    let mut r = pipeline::analyse(&plan, &done, &plan.stages[0], &source).unwrap();
    let md = grainflow::report::markdown("ci", 1, &source, &[(stage, &Ok(r.clone()))]);
    // Pipeline totals: measured at the report's profile, estimated at every built-in one.
    let measured = format!(
        "| `ci` (this report) | 7 | {} |",
        fmt_sig(r.cost.collisions as f64, 3)
    );
    assert!(md.contains("## Cost") && md.contains(&measured), "{md}");
    for p in ["ci", "quick", "paper"] {
        assert!(md.contains(&format!("| `{p}` | ")), "{p} estimate in {md}");
    }
    assert!(
        md.contains("to decide 0 error-limited inconclusive claims"),
        "{md}"
    );
    assert!(!md.contains("**To decide**"), "no inconclusive claim: {md}");

    // V1 error-limited (error 0.2, decided at 0.1: cost x 4), V2 not error-limited.
    r.verdicts[0].verdict = Outcome::Inconclusive;
    r.verdicts[0].needs = Some(Needs::Error {
        error: 0.2,
        decisive_error: 0.1,
    });
    r.verdicts[1].verdict = Outcome::Inconclusive;
    r.verdicts[1].needs = Some(Needs::Other("a wider density range".into()));
    let md = grainflow::report::markdown("ci", 1, &source, &[(stage, &Ok(r.clone()))]);
    let collisions = fmt_sig(r.cost.collisions as f64 * 4.0, 3);
    let cpu = fmt_sig(r.cost.cpu_seconds * 4.0, 3);
    assert!(md.contains("**To decide**"), "{md}");
    assert!(
        md.contains(&format!(
            "| V1 | 0.20 | 0.10 | 4.00 | {collisions} | {cpu} |"
        )),
        "{md}"
    );
    assert!(
        md.contains("| V2 | not error-limited: needs a wider density range |"),
        "{md}"
    );
    assert!(
        md.contains(&format!(
            "| `ci`, to decide 1 error-limited inconclusive claims |  | {collisions} | {cpu} |"
        )),
        "{md}"
    );
    // Prose is wrapped at 100 characters: read it with line breaks as spaces.
    let prose = md.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        prose.contains("1 are not error-limited, for 0 the deciding estimate is unknown, and 0 are error-limited with a number whose errors are flagged not stationary"),
        "{prose}"
    );
    // Without the conv stage, the cost^(-1/2) scaling behind these costs is untested.
    assert!(
        prose.contains("That scaling is not tested in this report"),
        "{prose}"
    );
}

/// `report --against <ref>`: the changes since the ref stand after the title and before the
/// summary, so a reviewer reads what moved first; a failed stage's claims are not judged.
#[test]
fn changes_section_precedes_the_summary() {
    let stage = stages::find("box_eos").unwrap();
    let plan = pipeline::plan(
        &[stage],
        &stages::ids(),
        &Profile::resolve("ci").unwrap(),
        1,
    )
    .unwrap();
    let opts = Options {
        results_dir: scratch("report-changes"),
        jobs: 1,
        progress: false,
        log_lines: false,
        checkpoint_every_cpp: None,
        keep_final_states: false,
    };
    let done = pipeline::execute(&plan, &fake_run, &opts).unwrap();
    let source = SourceState::current();
    let ok = pipeline::analyse(&plan, &done, &plan.stages[0], &source);
    let results = [(stage, &ok)];
    let now = VerdictFile::new("ci", 1, &source, &results);
    assert_eq!(now.claims.len(), 2);
    assert_eq!(now.claims[0].verdict, Judgement::Reproduced);
    let mut before = now.clone();
    before.claims[0].verdict = Judgement::NotReproduced;
    let changes = diff::compare(&before, &now, "HEAD~1", 3.0);
    let md = grainflow::report::markdown_with("ci", 1, &source, &results, Some(&changes), None);
    let at = |needle: &str| {
        md.find(needle)
            .unwrap_or_else(|| panic!("{needle} in {md}"))
    };
    assert!(at("# grainflow report") < at("## Changes against `HEAD~1`"));
    assert!(at("## Changes against `HEAD~1`") < at("## Summary"));
    assert!(at("## Summary") < at("**2 reproduced"));
    assert!(
        md.contains("| V1 | box_eos | verdict not reproduced → reproduced |"),
        "{md}"
    );

    let failed: anyhow::Result<_> = Err(anyhow::anyhow!("boom"));
    let file = VerdictFile::new("ci", 1, &source, &[(stage, &failed)]);
    assert!(file
        .claims
        .iter()
        .all(|c| c.verdict == Judgement::NotJudged));
}

/// Issue 30: the "errors not stationary" flag is a test of the batch-means law (errors fall
/// as cost^-1/2), so only numbers whose errors are batch means enter its Holm family. A number
/// whose exponent is +1.5 ± 0.1 departs from -1/2 by 20 standard errors and is flagged when it
/// is a batch-means number; the same number from a stage whose errors come from seeds
/// (variance ratios, for which no such law holds) is left out of the family and flags nothing.
#[test]
fn only_batch_means_numbers_can_be_flagged_not_stationary() {
    let stage = stages::find("box_eos").unwrap();
    let plan = pipeline::plan(
        &[stage],
        &stages::ids(),
        &Profile::resolve("ci").unwrap(),
        1,
    )
    .unwrap();
    let opts = Options {
        results_dir: scratch("report-stationarity"),
        jobs: 1,
        progress: false,
        log_lines: false,
        checkpoint_every_cpp: None,
        keep_final_states: false,
    };
    let done = pipeline::execute(&plan, &fake_run, &opts).unwrap();
    let source = SourceState::current();
    let mut r = pipeline::analyse(&plan, &done, &plan.stages[0], &source).unwrap();
    r.error_cost.numbers = vec![grainflow::pipeline::prefix::NumberAtCost {
        claim: "V1".into(),
        part: "the drifting number".into(),
        quantity: "Z".into(),
        value: 1.0,
        stderr: vec![Some(0.1), Some(0.3), Some(1.0)],
        exponent: Some(grainflow::analysis::Estimate::new(1.5, 0.1)),
        to_decide: Vec::new(),
    }];
    let prose = |md: String| md.split_whitespace().collect::<Vec<_>>().join(" ");
    let md = prose(grainflow::report::markdown(
        "ci",
        1,
        &source,
        &[(stage, &Ok(r.clone()))],
    ));
    assert!(
        md.contains("box_eos V1 (the drifting number): exponent 1.50 ± 0.10"),
        "{md}"
    );
    assert!(md.contains("over the 1 batch-means numbers"), "{md}");
    r.error_cost.source = grainflow::pipeline::ErrorSource::Seeds;
    let md = prose(grainflow::report::markdown(
        "ci",
        1,
        &source,
        &[(stage, &Ok(r))],
    ));
    assert!(!md.contains("Not stationary: - box_eos V1"), "{md}");
    assert!(!md.contains("(errors not stationary)"), "{md}");
}
