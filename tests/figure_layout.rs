//! Every figure's layout at the `ci` profile (the ci runs compute in seconds; the cache is the
//! one `tests/stage_snapshots.rs` fills): from the boxes the plot layer itself placed, no two
//! texts (title lines, tick labels, axis labels, legends, colour bars) overlap, none leaves the
//! figure, and every plot area keeps at least half its panel's width and height, so a legend
//! or a long label never squeezes the data.

use std::path::PathBuf;

use grainflow::pipeline::{self, Options, Profile, SourceState};
use grainflow::plot::layout::defects;
use grainflow::plot::render_svg_with_layout;
use grainflow::registry::{self, REGISTRY};

#[test]
fn no_figure_has_overlapping_text_or_a_squeezed_plot() {
    let profile = Profile::resolve("ci").unwrap();
    let plan = pipeline::plan(
        &REGISTRY,
        &registry::ids(),
        &profile,
        grainflow::cli::DEFAULT_SEED,
    )
    .unwrap();
    let opts = Options {
        results_dir: PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("stage-snapshots"),
        jobs: 2,
        progress: false,
        log_lines: false,
        checkpoint_every_cpp: None,
        keep_final_states: false,
    };
    let done = pipeline::execute(&plan, &grainflow::scenes::run, &opts).unwrap();
    let source = SourceState::current();
    let mut problems = Vec::new();
    let mut figures = 0;
    for planned in &plan.stages {
        let report = pipeline::analyse(&plan, &done, planned, &source).unwrap();
        let Some(fig) = &report.figure else { continue };
        figures += 1;
        let (_, boxes) = render_svg_with_layout(fig).unwrap();
        assert_eq!(boxes.len(), fig.panels.len(), "{}", report.id);
        assert!(
            boxes
                .iter()
                .all(|b| b.texts.iter().any(|t| t.role == "x tick")),
            "{}: a panel without x tick labels",
            report.id
        );
        for d in defects(&boxes, fig.size()) {
            problems.push(format!("{}: {d}", report.id));
        }
    }
    assert!(figures >= 80, "only {figures} figures");
    assert!(
        problems.is_empty(),
        "{} layout defects:\n{}",
        problems.len(),
        problems.join("\n")
    );
}
