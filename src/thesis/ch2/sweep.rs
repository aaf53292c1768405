//! Helpers of the chapter-2 stages still on the legacy ordered layer: the steady-state gate
//! over a claim's parts ([`gate_parts`]), bulk means ([`bulk_mean`]), rescaled profiles
//! ([`relative`]), profile panels ([`with_profiles`]), the one-line texts of verdict criteria,
//! and the temperature shapes of ordered sweeps ([`sweep_shapes`]). Each goes when its last
//! user moves onto the keyed layer.

use super::channel::{self, ChannelStats};
use crate::analysis::temperature::{shape, Shape};
use crate::analysis::{Estimate, Outcome, Part};
use crate::observe::stats::MeanErr;
use crate::pipeline::Run;
use crate::plot::Panel;
use anyhow::Result;

/// A claim judged from named parts: all parts must hold ([`Outcome::all_of`]), and every run
/// must have reached the E(t) plateau ([`channel::steady_gate_part`]). What would decide the
/// parts is not known here (see [`Part`]), only the plateau gate's need.
pub fn gate_parts(parts: &[(String, Outcome)], stats: &[&ChannelStats]) -> Part {
    let part = Part::new(Outcome::all_of(parts.iter().map(|p| p.1)));
    channel::steady_gate_part(part, stats)
}

/// References to every run's statistics, for [`channel::steady_gate`] and
/// [`channel::steady_state_note`].
pub fn refs(stats: &[ChannelStats]) -> Vec<&ChannelStats> {
    stats.iter().collect()
}

/// `name: verdict; ...` of a claim's parts, for criteria.
pub fn fmt_parts(parts: &[(String, Outcome)]) -> String {
    parts
        .iter()
        .map(|(n, o)| format!("{n}: {o}"))
        .collect::<Vec<_>>()
        .join("; ")
}

/// A profile divided by a constant (e.g. nu(y)/nu_av), errors alike.
pub fn relative(v: &[MeanErr], by: f64) -> Vec<MeanErr> {
    v.iter()
        .map(|m| MeanErr {
            mean: m.mean / by,
            stderr: m.stderr / by,
            n: m.n,
        })
        .collect()
}

/// Mean of a profile's bins with |y| <= `half` W (errors combined as independent).
pub fn bulk_mean(s: &ChannelStats, v: &[MeanErr], half: f64) -> Estimate {
    let sel: Vec<&MeanErr> = s
        .profiles
        .y
        .iter()
        .zip(v)
        .filter(|(y, m)| y.abs() <= half && m.mean.is_finite() && m.stderr.is_finite())
        .map(|(_, m)| m)
        .collect();
    let n = sel.len() as f64;
    Estimate::new(
        sel.iter().map(|m| m.mean).sum::<f64>() / n,
        sel.iter().map(|m| m.stderr * m.stderr).sum::<f64>().sqrt() / n,
    )
}

/// Panel letter `a`, `b`, ... of the `k`-th panel.
pub fn panel_tag(k: usize) -> char {
    (b'a' + k as u8) as char
}

/// `panel` with one profile line per run: `label(s)` against y/W of `field(s)`.
pub fn with_profiles<'a>(
    panel: Panel,
    stats: impl IntoIterator<Item = &'a ChannelStats>,
    label: impl Fn(&ChannelStats) -> String,
    field: impl Fn(&ChannelStats) -> &[MeanErr],
) -> Panel {
    stats.into_iter().fold(panel, |panel, s| {
        panel.with(channel::profile_series(label(s), &s.profiles.y, field(s)))
    })
}

/// One e_n curve of the sweep: e_n and the (statistics, shape) of each width, as run.
pub type Curve = (f64, Vec<(ChannelStats, Shape)>);

/// Shapes of the sweep grouped by e_n (in profile order), each in the run order of widths.
pub fn sweep_shapes(e_n: &[f64], widths: usize, runs: &[&Run]) -> Result<Vec<Curve>> {
    e_n.iter()
        .zip(runs.chunks(widths))
        .map(|(&e, chunk)| {
            let rows = chunk
                .iter()
                .map(|r| {
                    let s = channel::analyse(r)?;
                    let sh = shape(&s)?;
                    Ok((s, sh))
                })
                .collect::<Result<Vec<_>>>()?;
            Ok((e, rows))
        })
        .collect()
}
