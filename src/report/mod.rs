//! Output of `grainflow report`: figures (`figures/<stage>.svg` and `.png`), `REPORT.md` and
//! the verdict file `verdicts/<profile>.ron`, all written atomically and byte-identical for
//! identical inputs (the cost tables of `cost` include measured CPU seconds, which vary
//! between machines; the verdict file has no timings).

pub mod captions;
pub mod diff;
pub mod plot;
pub mod verdicts;

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use crate::pipeline::fsutil::write_atomic;
use crate::pipeline::{SourceState, StageReport};
use crate::stages::{fmt_sig, AnyStage, Estimate, Outcome};

mod cost;

/// Render a stage's figure to `<out>/figures/<id>.svg` and `.png`; returns whether there was
/// a figure.
pub fn write_figures(report: &StageReport, out: &Path) -> Result<bool> {
    let Some(fig) = &report.figure else {
        return Ok(false);
    };
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir)?;
    let svg = plot::render_svg(fig)?;
    write_atomic(&dir.join(format!("{}.svg", report.id)), svg.as_bytes())?;
    plot::write_png(fig, &dir.join(format!("{}.png", report.id)))?;
    Ok(true)
}

/// A stage's outcome for the report: analysed, or failed with a message.
pub type StageResult<'a> = (&'static dyn AnyStage, &'a Result<StageReport>);

/// Escape text for a Markdown table cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

fn measured(v: &crate::stages::Verdict) -> String {
    let e = Estimate::new(v.measured, v.error);
    format!("{}: {e}", v.quantity)
}

/// Longest line of a caption paragraph in REPORT.md.
const CAPTION_WIDTH: usize = 100;

/// The whole `REPORT.md`.
pub fn markdown(
    profile: &str,
    master_seed: u64,
    source: &SourceState,
    stages: &[StageResult<'_>],
) -> String {
    markdown_with(profile, master_seed, source, stages, None)
}

/// The whole `REPORT.md`, with a "Changes" section before the summary when `changes` is
/// given (`grainflow report --against <ref>`).
pub fn markdown_with(
    profile: &str,
    master_seed: u64,
    source: &SourceState,
    stages: &[StageResult<'_>],
    changes: Option<&diff::Comparison>,
) -> String {
    let mut counts = [0usize; 4];
    let mut rows = String::new();
    for (stage, result) in stages {
        match result {
            Ok(r) => {
                for v in &r.verdicts {
                    counts[v.verdict as usize] += 1;
                    let _ = writeln!(
                        rows,
                        "| {} | {} | {} | {} | {} |",
                        v.claim,
                        r.id,
                        v.verdict,
                        cell(&measured(v)),
                        cell(&v.thesis)
                    );
                }
            }
            Err(e) => {
                for c in stage.claims() {
                    counts[3] += 1;
                    let _ = writeln!(
                        rows,
                        "| {} | {} | not judged | stage failed: {} | |",
                        c.id,
                        stage.id(),
                        cell(&format!("{e:#}"))
                    );
                }
            }
        }
    }

    let mut md = String::new();
    let _ = writeln!(md, "# grainflow report\n");
    let _ = writeln!(
        md,
        "Replication of A. Mahajan (2016), claim by claim. Profile `{profile}`, master seed {master_seed}, \
         {}, commit {}.\n",
        source.engine_version,
        source.describe()
    );
    if let Some(c) = changes {
        md.push_str(&c.markdown());
        let _ = writeln!(md, "## Summary\n");
    }
    let _ = write!(
        md,
        "**{} reproduced, {} not reproduced, {} inconclusive**",
        counts[Outcome::Reproduced as usize],
        counts[Outcome::NotReproduced as usize],
        counts[Outcome::Inconclusive as usize]
    );
    if counts[3] > 0 {
        let _ = write!(md, ", **{} not judged (stage failed)**", counts[3]);
    }
    let _ = writeln!(md, " of {} claims.\n", counts.iter().sum::<usize>());
    let _ = writeln!(md, "| claim | stage | verdict | measured | thesis |");
    let _ = writeln!(md, "|---|---|---|---|---|");
    md.push_str(&rows);
    cost::pipeline_section(&mut md, profile, stages);

    for (stage, result) in stages {
        let _ = writeln!(md, "\n## {}: {}\n", stage.id(), stage.title());
        match result {
            Ok(r) => stage_section(&mut md, r),
            Err(e) => {
                let _ = writeln!(md, "Stage failed: `{}`", cell(&format!("{e:#}")));
            }
        }
    }
    md
}

fn stage_section(md: &mut String, r: &StageReport) {
    let _ = writeln!(md, "Scene `{}`.\n", r.scene);
    if r.figure.is_some() {
        let _ = writeln!(md, "![{id}](figures/{id}.svg)\n", id = r.id);
    }
    if let Some(c) = captions::caption(r.id) {
        let text = format!("*Thesis {}:* {}", c.source, c.text);
        for line in captions::wrap(&text, CAPTION_WIDTH) {
            let _ = writeln!(md, "{line}");
        }
        let _ = writeln!(md);
    }
    if r.figure.is_some() {
        let _ = writeln!(md, "[PNG](figures/{}.png)\n", r.id);
    }
    let _ = writeln!(md, "| claim | thesis | measured ± s.e. | verdict |");
    let _ = writeln!(md, "|---|---|---|---|");
    for (c, v) in r.claims.iter().zip(&r.verdicts) {
        let thesis = if v.thesis.is_empty() {
            c.statement.to_string()
        } else {
            format!("{} ({})", c.statement, v.thesis)
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            c.id,
            cell(&thesis),
            cell(&measured(v)),
            v.verdict
        );
    }
    let _ = writeln!(md);
    for v in &r.verdicts {
        let parts: Vec<String> = [("criterion", &v.criterion), ("measured", &v.detail)]
            .iter()
            .filter(|(_, t)| !t.is_empty())
            .map(|(k, t)| format!("{k}: {t}"))
            .collect();
        if !parts.is_empty() {
            let _ = writeln!(md, "- {}: {}.", v.claim, parts.join(". "));
        }
    }
    cost::stage_section(md, r);
    if !r.assumptions.is_empty() {
        let _ = writeln!(md, "\n**Assumptions** (where the thesis is silent)\n");
        for a in &r.assumptions {
            let _ = writeln!(md, "- {a}");
        }
    }
    let c = &r.cost;
    let _ = writeln!(
        md,
        "\n**Cost**: {} runs, {} collisions, {} CPU s, profile `{}`.\n",
        c.runs,
        fmt_sig(c.collisions as f64, 3),
        fmt_sig(c.cpu_seconds, 3),
        c.profile
    );
    let p = &r.provenance;
    let mut computed: Vec<&str> = p.runs.iter().map(|x| x.computed_at.as_str()).collect();
    computed.sort_unstable();
    computed.dedup();
    let _ = writeln!(
        md,
        "**Provenance**: report at commit {}; runs computed at {}; profile `{}`; master seed {}; {}.",
        p.source.describe(),
        computed.join(", "),
        p.profile,
        p.master_seed,
        p.source.engine_version
    );
    let hashes: Vec<String> = p
        .runs
        .iter()
        .map(|x| format!("`{}`", x.hash.short()))
        .collect();
    let _ = writeln!(md, "Config hashes: {}.", hashes.join(" "));
}
