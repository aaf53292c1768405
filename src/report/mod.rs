//! Output of `grainflow report`: figures (`figures/<stage>.svg` and `.png`), `REPORT.md` and
//! the verdict file `verdicts/<profile>.ron`, all written atomically and byte-identical for
//! identical inputs (the cost tables of `cost` include measured CPU seconds, which vary
//! between machines; the verdict file has no timings).

pub mod captions;
pub mod diff;
pub mod reach;
pub mod verdicts;

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use crate::analysis::{fmt_sig, Estimate, Needs, Outcome, Verdict};
use crate::fsutil::write_atomic;
use crate::pipeline::AnyStage;
use crate::pipeline::{SourceState, StageReport};

mod cost;
mod error_cost;

pub use error_cost::write_figures as write_error_cost_figures;

/// Render a stage's figure to `<out>/figures/<id>.svg` and `.png`; returns whether there was
/// a figure.
pub fn write_figures(report: &StageReport, out: &Path) -> Result<bool> {
    let Some(fig) = &report.figure else {
        return Ok(false);
    };
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir)?;
    let svg = crate::plot::render_svg(fig)?;
    write_atomic(&dir.join(format!("{}.svg", report.id)), svg.as_bytes())?;
    crate::plot::write_png(fig, &dir.join(format!("{}.png", report.id)))?;
    Ok(true)
}

/// A stage's outcome for the report: analysed, or failed with a message.
pub type StageResult<'a> = (&'static dyn AnyStage, &'a Result<StageReport>);

/// 0 for thesis claims (C...), 2 for diagnostics (D...: checks that cannot fail, reported and
/// not counted, rule 11), 1 for the project's own checks (validation V, stiff S, convergence
/// K, quick Q).
fn is_check(claim: &str) -> usize {
    if claim.starts_with('C') {
        0
    } else if claim.starts_with('D') {
        2
    } else {
        1
    }
}

/// Escape text for a Markdown table cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// Longest line of REPORT.md: a table row cannot wrap, so long claim statements are clipped
/// in tables (each stage section gives the whole statement) and long details become list items.
const LINE_LIMIT: usize = 400;
/// Longest claim statement in a table cell.
const STATEMENT_CELL: usize = 110;
/// Longest headline in a stage's claim table (the claim's parts below give it whole).
const HEADLINE_CELL: usize = 200;

/// `text` cut at a word boundary to at most `max` characters, with an ellipsis when cut.
fn clip(text: &str, max: usize) -> String {
    if text.chars().count() <= max {
        return text.to_string();
    }
    let cut: String = text.chars().take(max).collect();
    let at = cut.rfind(' ').unwrap_or(cut.len());
    format!("{}...", cut[..at].trim_end_matches([',', ';', ' ']))
}

/// The headline: the deciding number beside the threshold it was compared with (rule 9);
/// without a number, why it has none.
fn measured(v: &Verdict) -> String {
    let e = Estimate::new(v.measured, v.error);
    let mut s = format!("{}: {e}", v.quantity);
    if let Some(t) = &v.threshold {
        s += &format!(" (holds if {t})");
    }
    if !v.measured.is_finite() {
        s += &match &v.needs {
            Some(Needs::Other(what)) => format!(" ({what})"),
            _ if v.parts.is_empty() => " (the check gives no single number)".to_string(),
            _ => " (the deciding part's test gives no single number: see its rows)".to_string(),
        };
    }
    s
}

/// The verdict with its lean for an inconclusive one (rule 7), e.g. `inconclusive, leans
/// reproduced`.
fn verdict_cell(v: &Verdict) -> String {
    match (&v.lean, v.verdict) {
        (Some(l), Outcome::Inconclusive) => {
            format!("{}, {}", v.verdict, l.split(':').next().unwrap_or(l))
        }
        _ => v.verdict.to_string(),
    }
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
    markdown_with(profile, master_seed, source, stages, None, None)
}

/// The whole `REPORT.md`, with a "Changes" section before the summary when `changes` is
/// given (`grainflow report --against <ref>`), and its reachability section from `specs`
/// (with paper's grid, [`reach::paper_grid`]) where given, else from the stages' own specs.
pub fn markdown_with(
    profile: &str,
    master_seed: u64,
    source: &SourceState,
    stages: &[StageResult<'_>],
    changes: Option<&diff::Comparison>,
    specs: Option<&reach::SpecFile>,
) -> String {
    // Thesis claims (C...) are listed and counted apart from the project's own checks (V, S,
    // K): rule 8.
    let mut counts = [[0usize; 4]; 3];
    let mut rows = [String::new(), String::new(), String::new()];
    for (stage, result) in stages {
        match result {
            Ok(r) => {
                for (c, v) in r.claims.iter().zip(&r.verdicts) {
                    let which = is_check(&v.claim);
                    counts[which][v.verdict as usize] += 1;
                    let row = |headline: &str, statement: &str| {
                        format!(
                            "| {} | {} | {} | {} | {} | [{}](#{}) |",
                            v.claim,
                            r.id,
                            verdict_cell(v),
                            cell(headline),
                            part_count(v),
                            cell(statement),
                            anchor(r.id)
                        )
                    };
                    // The headline keeps room for a 30-character statement (the stage's
                    // section gives both whole); the statement gets what is left.
                    let spare = LINE_LIMIT.saturating_sub(row("", &" ".repeat(30)).chars().count());
                    let headline = clip(&measured(v), spare.saturating_sub(10));
                    let room = LINE_LIMIT.saturating_sub(row(&headline, "").chars().count() + 3);
                    let clipped = clip(c.statement, STATEMENT_CELL.min(room.max(30)));
                    let _ = writeln!(rows[which], "{}", row(&headline, &clipped));
                }
            }
            Err(e) => {
                for c in stage.claims() {
                    let which = is_check(c.id);
                    counts[which][3] += 1;
                    let _ = writeln!(
                        rows[which],
                        "| {} | {} | not judged | stage failed: {} | | [{}](#{}) |",
                        c.id,
                        stage.id(),
                        cell(&format!("{e:#}")),
                        cell(&clip(c.statement, STATEMENT_CELL)),
                        anchor(stage.id())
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
         {}, commit {}, sources `{}`.\n",
        source.engine_version,
        source.describe(),
        source.short_source_hash()
    );
    if let Some(c) = changes {
        md.push_str(&c.markdown());
        let _ = writeln!(md, "## Summary\n");
    }
    let titles = [
        "Thesis claims",
        "Engine checks",
        "Diagnostics (cannot fail: not counted)",
    ];
    for ((which, c), rows) in titles.iter().zip(&counts).zip(&rows) {
        if *which == titles[2] && rows.is_empty() {
            continue;
        }
        let _ = write!(
            md,
            "{which}: **{} reproduced, {} not reproduced, {} inconclusive**",
            c[Outcome::Reproduced as usize],
            c[Outcome::NotReproduced as usize],
            c[Outcome::Inconclusive as usize]
        );
        if c[3] > 0 {
            let _ = write!(md, ", **{} not judged (stage failed)**", c[3]);
        }
        let _ = writeln!(md, " of {}.\n", c.iter().sum::<usize>());
        if !rows.is_empty() {
            let _ = writeln!(
                md,
                "| claim | stage | verdict | deciding number ± s.e. (threshold) | parts reproduced | claim (link to its section) |"
            );
            let _ = writeln!(md, "|---|---|---|---|---|---|");
            md.push_str(rows);
            let _ = writeln!(md);
        }
    }
    let flags = error_cost::Stationarity::of(stages);
    cost::pipeline_section(&mut md, profile, stages, &flags);
    error_cost::pipeline_section(&mut md, stages, &flags);
    match specs {
        Some(file) => reach::section(&mut md, file),
        None => reach::section(&mut md, &reach::SpecFile::new(profile, source, stages)),
    }

    for (stage, result) in stages {
        let _ = writeln!(
            md,
            "\n<a id=\"{}\"></a>\n\n## {}: {}\n",
            anchor(stage.id()),
            stage.id(),
            stage.title()
        );
        match result {
            Ok(r) => stage_section(&mut md, r, &flags),
            Err(e) => {
                let _ = writeln!(md, "Stage failed: `{}`", cell(&format!("{e:#}")));
            }
        }
    }
    wrap_prose(&md)
}

/// The explicit anchor of a stage's section (an `<a id>` before its heading, so links work
/// alike on every Markdown host, whatever it makes of headings).
fn anchor(id: &str) -> String {
    format!("stage-{id}")
}

/// "k of n" parts reproduced, or nothing for a verdict decided without parts.
fn part_count(v: &Verdict) -> String {
    if v.parts.is_empty() {
        return String::new();
    }
    let passed = v
        .parts
        .iter()
        .filter(|p| p.test.outcome == Outcome::Reproduced)
        .count();
    format!("{passed} of {}", v.parts.len())
}

/// Longest line of prose (paragraphs and list items) in REPORT.md; tables, headings, images
/// and anchors are left as they are.
const PROSE_WIDTH: usize = 100;

/// Wrap every prose line longer than [`PROSE_WIDTH`] at word boundaries, list items with a
/// hanging indent so that Markdown reads the continuation as part of the item.
fn wrap_prose(md: &str) -> String {
    let mut out = String::with_capacity(md.len() + md.len() / 50);
    for line in md.lines() {
        let body = line.trim_start();
        let lead = line.len() - body.len();
        let verbatim = body.starts_with('|')
            || body.starts_with('#')
            || body.starts_with("![")
            || body.starts_with('<')
            || body.starts_with("```");
        if verbatim || line.chars().count() <= PROSE_WIDTH {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        let hang = if body.starts_with("- ") || body.starts_with("* ") {
            2
        } else {
            0
        };
        let first = " ".repeat(lead);
        let rest = " ".repeat(lead + hang);
        let wrapped = captions::wrap(body, PROSE_WIDTH.saturating_sub(lead + hang).max(40));
        for (i, l) in wrapped.iter().enumerate() {
            out.push_str(if i == 0 { &first } else { &rest });
            out.push_str(l);
            out.push('\n');
        }
    }
    out
}

fn stage_section(md: &mut String, r: &StageReport, flags: &error_cost::Stationarity) {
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
        let thesis = if v.thesis.is_empty() || v.thesis == c.statement {
            c.statement.to_string()
        } else {
            format!("{} ({})", c.statement, v.thesis)
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            c.id,
            cell(&clip(&thesis, STATEMENT_CELL)),
            cell(&clip(&measured(v), HEADLINE_CELL)),
            verdict_cell(v)
        );
    }
    let _ = writeln!(md);
    let unparted: Vec<&Verdict> = r
        .verdicts
        .iter()
        .filter(|v| v.parts.is_empty() && !(v.criterion.is_empty() && v.detail.is_empty()))
        .collect();
    detail_table(md, &unparted);
    for v in r.verdicts.iter().filter(|v| !v.parts.is_empty()) {
        parts_section(md, v, &r.error_cost);
    }
    cost::stage_section(md, r, flags);
    error_cost::stage_section(md, r, flags);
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
        "**Provenance**: report at commit {}; sources `{}`; runs computed at {}; profile `{}`; master seed {}; {}.",
        p.source.describe(),
        p.source.short_source_hash(),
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
    let _ = writeln!(md, "Run keys: {}.", hashes.join(" "));
}

/// The verdicts decided without parts (the engine checks): one table row each, with criterion
/// and measured details, or a list item below the table where the row would be longer than
/// [`LINE_LIMIT`].
fn detail_table(md: &mut String, verdicts: &[&Verdict]) {
    let row = |v: &Verdict| {
        format!(
            "| {} | {} | {} | {} |",
            v.claim,
            cell(&v.criterion),
            cell(&v.detail),
            v.verdict
        )
    };
    let (rows, long): (Vec<&Verdict>, Vec<&Verdict>) = verdicts
        .iter()
        .copied()
        .partition(|v| row(v).chars().count() <= LINE_LIMIT);
    if !rows.is_empty() {
        let _ = writeln!(
            md,
            "| claim | criterion | measured | verdict |\n|---|---|---|---|"
        );
        for v in rows {
            let _ = writeln!(md, "{}", row(v));
        }
        let _ = writeln!(md);
    }
    for v in &long {
        let _ = writeln!(
            md,
            "- {} ({}): criterion: {}. measured: {}.",
            v.claim, v.verdict, v.criterion, v.detail
        );
    }
    if !long.is_empty() {
        let _ = writeln!(md);
    }
}

/// A verdict's parts: for each, its outcome and criterion as one sentence, then one table row
/// per point, step or pair it tested.
fn parts_section(md: &mut String, v: &Verdict, ec: &crate::pipeline::prefix::ErrorCost) {
    let passed = v
        .parts
        .iter()
        .filter(|p| p.test.outcome == Outcome::Reproduced)
        .count();
    let lean = match &v.lean {
        Some(l) if v.verdict == Outcome::Inconclusive => format!(" It {l}."),
        _ => String::new(),
    };
    let _ = writeln!(
        md,
        "**{}: {}** ({passed} of {} parts reproduced).{lean} The claim: {}\n",
        v.claim,
        v.verdict,
        v.parts.len(),
        v.thesis
    );
    for (i, p) in v.parts.iter().enumerate() {
        let t = &p.test;
        let index = v.parts[..i].iter().filter(|q| q.name == p.name).count();
        let number = match (t.value, &t.threshold) {
            (Some(e), Some(th)) if e.value.is_finite() => {
                format!(" {}: {e} (holds if {th}).", t.quantity)
            }
            (Some(e), None) if e.value.is_finite() => format!(" {}: {e}.", t.quantity),
            _ => String::new(),
        };
        let lean = t.lean_text().map_or(String::new(), |l| format!(" It {l}."));
        let cost = error_cost::part_text(ec, &v.claim, &p.name, index);
        let number = match number.strip_suffix('.') {
            Some(n) if !cost.is_empty() => format!("{n}{cost}."),
            _ => number,
        };
        let _ = writeln!(
            md,
            "- *{}*: **{}**.{number} {}{lean}",
            p.name, t.outcome, t.criterion
        );
        if !t.rows.is_empty() {
            let _ = writeln!(md, "\n  | at | ours ± s.e. | thesis | outcome |");
            let _ = writeln!(md, "  |---|---|---|---|");
            for row in &t.rows {
                let _ = writeln!(
                    md,
                    "  | {} | {} | {} | {} |",
                    cell(&row.at),
                    row.value,
                    row.thesis.as_deref().map_or("".to_string(), cell),
                    row.outcome
                );
            }
            let _ = writeln!(md);
        }
    }
    let _ = writeln!(md);
}
