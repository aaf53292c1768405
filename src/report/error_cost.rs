//! Error against run time in `REPORT.md` (issue 30): per stage, a table of every deciding
//! number's standard error at prefixes of its runs' sampling windows
//! ([`crate::pipeline::prefix`]) with the fitted exponent; per chapter, a figure of those
//! errors against cost on log axes beside the stationary -1/2 line; and, in the Cost section,
//! the pooled exponent per geometry and the numbers whose errors do not fall as cost^-1/2.
//!
//! A number's errors are "not stationary" when its exponent's departure from -1/2 survives
//! Holm's procedure at the 5 % level over every number of the report: one departure among
//! many is expected by chance. The projected cost to decide such a claim is then unknown.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use super::{cell, clip, StageResult};
use crate::analysis::multiplicity::{holm, p_of};
use crate::analysis::{fmt_sig, Estimate};
use crate::fsutil::write_atomic;
use crate::pipeline::prefix::{ErrorCost, NumberAtCost, WHOLE_CLAIM};
use crate::pipeline::{ErrorSource, StageReport};
use crate::plot::{Figure, Panel, Series, Style};

/// Family-wise level of the "errors not stationary" flag.
const ALPHA: f64 = 0.05;

/// Longest part name in a stage's error table.
const PART_CELL: usize = 70;

/// The numbers of a report whose errors are not stationary: (stage id, claim, part).
#[derive(Clone, Debug, Default)]
pub struct Stationarity {
    flagged: BTreeSet<(String, String, String)>,
    /// Numbers with a fitted exponent.
    tested: usize,
}

impl Stationarity {
    /// Holm over every batch-means number with an exponent in the analysed stages (numbers
    /// whose errors come from seeds are left out: the -1/2 law is that of batch means).
    pub fn of(stages: &[StageResult<'_>]) -> Stationarity {
        let mut all = Vec::new();
        for (_, r) in stages {
            let Ok(r) = r else { continue };
            if r.error_cost.source != ErrorSource::Batches {
                continue;
            }
            for n in &r.error_cost.numbers {
                if let Some(e) = n.exponent {
                    all.push((r.id, n, departure(e)));
                }
            }
        }
        let candidates: Vec<(usize, f64, f64)> = all
            .iter()
            .enumerate()
            .map(|(i, x)| (i, p_of(x.2.abs()), ALPHA))
            .collect();
        let flagged = holm(all.len(), &candidates)
            .into_iter()
            .map(|i| {
                let (id, n, _) = all[i];
                (id.to_string(), n.claim.clone(), n.part.clone())
            })
            .collect();
        Stationarity {
            flagged,
            tested: all.len(),
        }
    }

    /// Whether this number's errors are flagged.
    pub fn number(&self, stage: &str, n: &NumberAtCost) -> bool {
        self.flagged
            .contains(&(stage.to_string(), n.claim.clone(), n.part.clone()))
    }

    /// Whether any deciding number of a claim is flagged.
    pub fn claim(&self, stage: &str, claim: &str) -> bool {
        self.flagged
            .iter()
            .any(|(s, c, _)| s == stage && c == claim)
    }
}

/// `1.2 (0.8-3.4)`: the median and range of the positive values.
fn median_range(v: &[f64]) -> String {
    let mut x: Vec<f64> = v
        .iter()
        .copied()
        .filter(|x| x.is_finite() && *x > 0.0)
        .collect();
    if x.is_empty() {
        return "-".into();
    }
    x.sort_by(f64::total_cmp);
    format!(
        "{} ({}-{})",
        fmt_sig(x[x.len() / 2], 2),
        fmt_sig(x[0], 2),
        fmt_sig(x[x.len() - 1], 2)
    )
}

/// (exponent + 1/2) in its own standard errors.
fn departure(e: Estimate) -> f64 {
    (e.value + 0.5) / e.stderr
}

/// `0.11 at 1/4`-style fraction names.
fn fraction_name(f: f64) -> String {
    if f >= 1.0 {
        "all".into()
    } else {
        format!("1/{}", (1.0 / f).round())
    }
}

/// A part's error against cost in its own row: ` (s.e. 0.11 at 3.5e7 collisions, 94 CPU
/// s; 0.16 at 1/2, 0.23 at 1/4)`, or nothing without prefixes.
pub fn part_text(ec: &ErrorCost, claim: &str, part: &str, index: usize) -> String {
    let Some(n) = ec
        .numbers
        .iter()
        .filter(|n| n.claim == claim && n.part == part)
        .nth(index)
    else {
        return String::new();
    };
    let (Some(all), Some(Some(se))) = (ec.prefixes.last(), n.stderr.last()) else {
        return String::new();
    };
    if ec.prefixes.len() < 2 {
        return String::new();
    }
    let shorter: Vec<String> = ec
        .prefixes
        .iter()
        .zip(&n.stderr)
        .rev()
        .skip(1)
        .filter_map(|(p, s)| {
            s.map(|s| format!("{} at {}", fmt_sig(s, 2), fraction_name(p.fraction)))
        })
        .collect();
    format!(
        " (s.e. {} at {} collisions, {} CPU s; {})",
        fmt_sig(*se, 2),
        fmt_sig(all.collisions, 2),
        fmt_sig(all.cpu_seconds, 2),
        if shorter.is_empty() {
            "not judged on shorter windows".to_string()
        } else {
            shorter.join(", ")
        }
    )
}

/// Per stage: each deciding number's standard error at every prefix, with its exponent.
pub fn stage_section(md: &mut String, r: &StageReport, flags: &Stationarity) {
    let ec = &r.error_cost;
    if ec.numbers.is_empty() || ec.prefixes.len() < 2 {
        return;
    }
    let _ = writeln!(
        md,
        "\n**Error against run time** (each deciding number judged again on the first part of every run's sampling window; collisions N x cpp of the sampling windows, CPU s measured up to the prefix's end, transients included; exponent of s.e. against collisions, -0.5 when errors are stationary)\n"
    );
    let heads: Vec<String> = ec
        .prefixes
        .iter()
        .map(|p| {
            format!(
                "s.e. at {} ({} batches, {} coll., {} CPU s)",
                fraction_name(p.fraction),
                p.batches,
                fmt_sig(p.collisions, 2),
                fmt_sig(p.cpu_seconds, 2)
            )
        })
        .collect();
    let _ = writeln!(md, "| claim | part | {} | exponent |", heads.join(" | "));
    let _ = writeln!(md, "|---|---|{}---|", "---|".repeat(heads.len()));
    for n in &ec.numbers {
        let errors: Vec<String> = n
            .stderr
            .iter()
            .map(|s| s.map_or("-".to_string(), |s| fmt_sig(s, 2)))
            .collect();
        let exponent = match n.exponent {
            Some(e) if flags.number(r.id, n) => format!(
                "{} ± {} (errors not stationary)",
                fmt_sig(e.value, 2),
                fmt_sig(e.stderr, 1)
            ),
            Some(e) => format!("{} ± {}", fmt_sig(e.value, 2), fmt_sig(e.stderr, 1)),
            None => "-".into(),
        };
        let part = if n.part == WHOLE_CLAIM {
            n.quantity.clone()
        } else {
            n.part.clone()
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {exponent} |",
            n.claim,
            cell(&clip(&part, PART_CELL)),
            errors.join(" | ")
        );
    }
}

/// The chapter a stage belongs to: `ch2` for `fig2_07` or `tab2_1`, `checks` for the
/// project's own stages.
fn chapter(id: &str) -> String {
    let digits = id
        .strip_prefix("fig")
        .or_else(|| id.strip_prefix("tab"))
        .and_then(|rest| rest.split('_').next())
        .filter(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()));
    match digits {
        Some(d) => format!("ch{d}"),
        None => "checks".into(),
    }
}

/// One chapter's numbers as a figure: s.e. relative to the whole window's against the
/// fraction of the window, log axes, with the -1/2 line; flagged numbers in the legend.
fn chapter_figure(name: &str, stages: &[&StageReport], flags: &Stationarity) -> Option<Figure> {
    let mut panel = Panel::new(
        format!("{name}: every deciding number's standard error against cost"),
        "sampling collisions / those of the whole window",
        "s.e. / s.e. over the whole window",
    )
    .log_x()
    .log_y();
    let mut shortest: f64 = 1.0;
    let mut any = false;
    for r in stages {
        let fractions: Vec<f64> = r.error_cost.prefixes.iter().map(|p| p.fraction).collect();
        for n in &r.error_cost.numbers {
            let Some(Some(last)) = n.stderr.last().copied() else {
                continue;
            };
            let pts: Vec<(f64, f64, Option<f64>)> = fractions
                .iter()
                .zip(&n.stderr)
                .filter_map(|(&f, s)| s.map(|s| (f, s / last, None)))
                .collect();
            if pts.len() < 2 {
                continue;
            }
            shortest = pts.iter().map(|p| p.0).fold(shortest, f64::min);
            let label = if flags.number(r.id, n) {
                format!("{} {} (not stationary)", r.id, n.claim)
            } else {
                String::new()
            };
            panel = panel.with(Series::new(label, Style::LinePoints, pts));
            any = true;
        }
    }
    if !any {
        return None;
    }
    panel = panel.with(Series::line(
        "stationary: cost^-1/2",
        [(shortest, shortest.powf(-0.5)), (1.0, 1.0)],
    ));
    Some(Figure::new(vec![panel]))
}

/// The stages grouped by chapter, in report order.
fn by_chapter<'a>(stages: &'a [StageResult<'_>]) -> BTreeMap<String, Vec<&'a StageReport>> {
    let mut out: BTreeMap<String, Vec<&StageReport>> = BTreeMap::new();
    for (_, r) in stages {
        if let Ok(r) = r {
            out.entry(chapter(r.id)).or_default().push(r);
        }
    }
    out
}

/// Every part open over the whole window and error-limited: (stage, number).
fn open_numbers<'a>(stages: &'a [StageResult<'_>]) -> Vec<(&'a StageReport, &'a NumberAtCost)> {
    stages
        .iter()
        .filter_map(|(_, r)| r.as_ref().ok())
        .flat_map(|r| {
            r.error_cost
                .numbers
                .iter()
                .filter(|n| n.to_decide.last().copied().flatten().is_some())
                .map(move |n| (r, n))
        })
        .collect()
}

/// The reviewer's figure: for every open error-limited part, its error over the error that
/// would decide it against its stage's CPU seconds at each prefix; a part is decided where
/// its line falls to 1, and a line that does not fall is not decided by more of the same runs.
fn open_figure(stages: &[StageResult<'_>]) -> Option<Figure> {
    let open = open_numbers(stages);
    if open.is_empty() {
        return None;
    }
    let mut panel = Panel::new(
        "open parts: error / decisive error against run time (decided at 1)",
        "CPU seconds of the part's stage (transients included)",
        "standard error / standard error that decides",
    )
    .log_x()
    .log_y();
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for (r, n) in &open {
        let pts: Vec<(f64, f64, Option<f64>)> = r
            .error_cost
            .prefixes
            .iter()
            .zip(&n.to_decide)
            .filter_map(|(p, x)| x.map(|x| (p.cpu_seconds.max(1e-3), x, None)))
            .collect();
        for p in &pts {
            lo = lo.min(p.0);
            hi = hi.max(p.0);
        }
        panel = panel.with(Series::new(
            format!("{} {}", r.id, n.claim),
            Style::LinePoints,
            pts,
        ));
    }
    panel = panel.with(Series::line(
        "decided",
        [(lo, 1.0), (hi.max(lo * 2.0), 1.0)],
    ));
    Some(Figure::new(vec![panel]))
}

/// Write `figures/error_cost_<chapter>.svg` and `.png` for every chapter with numbers, and
/// `figures/error_cost_open.*` for the open parts; returns the names written.
pub fn write_figures(stages: &[StageResult<'_>], out: &Path) -> Result<Vec<String>> {
    let flags = Stationarity::of(stages);
    let dir = out.join("figures");
    let mut figures: Vec<(String, Figure)> = by_chapter(stages)
        .into_iter()
        .filter_map(|(name, reports)| chapter_figure(&name, &reports, &flags).map(|f| (name, f)))
        .collect();
    if let Some(f) = open_figure(stages) {
        figures.push(("open".into(), f));
    }
    let mut written = Vec::new();
    for (name, fig) in figures {
        std::fs::create_dir_all(&dir)?;
        let svg = crate::plot::render_svg(&fig)?;
        write_atomic(&dir.join(format!("error_cost_{name}.svg")), svg.as_bytes())?;
        crate::plot::write_png(&fig, &dir.join(format!("error_cost_{name}.png")))?;
        written.push(name);
    }
    Ok(written)
}

/// The open error-limited parts as a table: error / decisive error at each prefix, and the
/// CPU seconds that would decide each if its errors fall as cost^-1/2 (unknown where they
/// are flagged not stationary, or do not fall).
fn open_table(md: &mut String, stages: &[StageResult<'_>], flags: &Stationarity) {
    let open = open_numbers(stages);
    if open.is_empty() {
        return;
    }
    let _ = writeln!(
        md,
        "Open error-limited parts (error / the error that decides, at each prefix of the stage's windows; decided at 1): a little more run time decides a part whose ratio is near 1 and falling, none decides one whose ratio does not fall.\n"
    );
    let _ = writeln!(
        md,
        "| stage | claim | part | error / decisive (shortest prefix to all) | CPU s now | CPU s to decide at cost^-1/2 |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    for (r, n) in open {
        let ratios: Vec<String> = n
            .to_decide
            .iter()
            .map(|x| x.map_or("-".into(), |x| fmt_sig(x, 2)))
            .collect();
        let now = r
            .error_cost
            .prefixes
            .last()
            .map_or(f64::NAN, |p| p.cpu_seconds);
        let last = n.to_decide.last().copied().flatten().unwrap_or(f64::NAN);
        let falling = n.exponent.is_some_and(|e| e.value < 0.0);
        let decide = if flags.number(r.id, n) {
            "unknown: errors not stationary".to_string()
        } else if !falling {
            "unknown: error does not fall over the prefixes".to_string()
        } else {
            fmt_sig(now * last * last, 2)
        };
        let part = if n.part == WHOLE_CLAIM {
            &n.quantity
        } else {
            &n.part
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {decide} |",
            r.id,
            n.claim,
            cell(&clip(part, PART_CELL)),
            ratios.join(", "),
            fmt_sig(now, 2)
        );
    }
    let _ = writeln!(
        md,
        "\n![open parts against run time](figures/error_cost_open.svg)\n"
    );
}

/// The seeds stage's seed-to-batch variance ratios by the geometry of the stage each system
/// is shared with: (ratio, lower end of its interval) per metric.
fn seed_ratios(stages: &[StageResult<'_>]) -> BTreeMap<String, Vec<(f64, f64)>> {
    let scene_of: BTreeMap<&str, String> = stages
        .iter()
        .filter_map(|(_, r)| r.as_ref().ok())
        .map(|r| (r.id, r.scene.to_string()))
        .collect();
    let mut out: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    let Some(seeds) = stages
        .iter()
        .filter_map(|(_, r)| r.as_ref().ok())
        .find(|r| r.id == "seeds")
    else {
        return out;
    };
    let systems = seeds.metrics.as_array().cloned().unwrap_or_default();
    for s in &systems {
        let Some(scene) = s["shares"].as_str().and_then(|id| scene_of.get(id)) else {
            continue;
        };
        for m in s["metrics"].as_array().into_iter().flatten() {
            if let (Some(r), Some(lo)) = (m["ratio"].as_f64(), m["interval"][0].as_f64()) {
                out.entry(scene.clone()).or_default().push((r, lo));
            }
        }
    }
    out
}

/// Pooled exponent per geometry (inverse-variance mean of its numbers' exponents; the
/// numbers of one run are correlated, so its error is a lower bound) and the numbers flagged.
pub fn pipeline_section(md: &mut String, stages: &[StageResult<'_>], flags: &Stationarity) {
    let mut per: BTreeMap<String, (f64, f64, usize, usize)> = BTreeMap::new();
    let mut correlation: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for (_, r) in stages {
        let Ok(r) = r else { continue };
        correlation
            .entry(r.scene.to_string())
            .or_default()
            .extend(&r.correlation_cpp);
        if r.error_cost.source != ErrorSource::Batches {
            continue;
        }
        for n in &r.error_cost.numbers {
            let Some(e) = n.exponent else { continue };
            let w = 1.0 / (e.stderr * e.stderr);
            let g = per.entry(r.scene.to_string()).or_default();
            g.0 += w * e.value;
            g.1 += w;
            g.2 += 1;
            g.3 += usize::from(flags.number(r.id, n));
        }
    }
    let _ = writeln!(md, "\n### Error against run time\n");
    if per.is_empty() {
        let _ = writeln!(
            md,
            "No stage holds batches enough to judge prefixes of its windows at this profile."
        );
        return;
    }
    let _ = writeln!(
        md,
        "Every deciding number is judged again on the first half and quarter (and eighth, where that keeps at least 8 batches) of its runs' sampling windows; the stage sections give each number's errors, the figures plot them per chapter. Errors of a stationary series fall as cost^-1/2. A number's errors are flagged \"not stationary\" when its exponent's departure from -1/2 survives Holm's procedure at {} % over the {} batch-means numbers with an exponent (the seeds and conv stages' numbers, ratios of seed scatter to batch errors, are left out of the family and of the pooled exponents); the cost to decide a claim with a flagged number is unknown, not extrapolated.\n",
        ALPHA * 100.0,
        flags.tested
    );
    let _ = writeln!(
        md,
        "| geometry | numbers | pooled exponent (lower-bound error) | not stationary | E's correlation time, cpp (median, range over the runs' plateau checks) | seed-to-batch variance ratio (median, range over the seeds stage's metrics; resolved above 1) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let ratios = seed_ratios(stages);
    for (scene, (wv, w, n, f)) in &per {
        let tau = correlation
            .get(scene)
            .map_or("-".to_string(), |v| median_range(v));
        let seeds = ratios
            .get(scene)
            .map_or("no replicated system".to_string(), |v| {
                let above = v.iter().filter(|r| r.1 > 1.0).count();
                let values: Vec<f64> = v.iter().map(|r| r.0).collect();
                format!(
                    "{} over {}; {above} above 1",
                    median_range(&values),
                    v.len()
                )
            });
        let _ = writeln!(
            md,
            "| {scene} | {n} | {} | {f} | {tau} | {seeds} |",
            Estimate::new(wv / w, w.sqrt().recip())
        );
    }
    let _ = writeln!(
        md,
        "\nE's correlation time is that of E(t) across the last half of each run's transient (the plateau test's blocks are twice it); compare it with a run's batch length, its window over its batch count (a run shared by several stages counts once per stage here). The seeds stage gives each replicated system's seed-to-batch variance ratio."
    );
    let flagged: Vec<String> = stages
        .iter()
        .filter_map(|(_, r)| r.as_ref().ok())
        .flat_map(|r| {
            r.error_cost
                .numbers
                .iter()
                .filter(|n| flags.number(r.id, n))
                .map(move |n| {
                    format!(
                        "{} {} ({}): exponent {}",
                        r.id,
                        n.claim,
                        clip(&n.part, 60),
                        n.exponent.map_or("-".into(), |e| e.to_string())
                    )
                })
        })
        .collect();
    let _ = writeln!(md);
    if flagged.is_empty() {
        let _ = writeln!(md, "No number's errors are flagged not stationary.\n");
    } else {
        let _ = writeln!(md, "Not stationary:\n");
        for f in flagged {
            let _ = writeln!(md, "- {f}");
        }
        let _ = writeln!(md);
    }
    open_table(md, stages, flags);
    for (name, reports) in by_chapter(stages) {
        if chapter_figure(&name, &reports, flags).is_some() {
            let _ = writeln!(
                md,
                "![error against cost, {name}](figures/error_cost_{name}.svg)\n"
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stage ids map to their chapter; the project's own stages to `checks`.
    #[test]
    fn chapters_of_stage_ids() {
        assert_eq!(chapter("fig2_07"), "ch2");
        assert_eq!(chapter("tab4_3"), "ch4");
        assert_eq!(chapter("fig5_26"), "ch5");
        assert_eq!(chapter("box_eos"), "checks");
        assert_eq!(chapter("conv"), "checks");
    }

    /// An exponent of -0.5 departs by nothing; 0 ± 0.25 by two of its errors.
    #[test]
    fn departure_in_standard_errors() {
        assert_eq!(departure(Estimate::new(-0.5, 0.1)), 0.0);
        assert!((departure(Estimate::new(0.0, 0.25)) - 2.0).abs() < 1e-12);
    }
}
