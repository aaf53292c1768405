//! Chapter-2 Kn sweeps grouped by a key (one sweep per e_n or per beta_w, [`Keyed`]) and the
//! small verdict, metric and figure helpers the chapter-2 stages share: the "curve falls as
//! the key rises" comparison ([`falls_as_key_rises`]), the steady-state gate over a claim's
//! parts ([`gate_parts`]), bulk means ([`bulk_mean`]), rescaled profiles ([`relative`]),
//! profile panels ([`with_profiles`]) and the one-line texts of verdict criteria and details.

use super::channel::{self, ChannelStats, Pt};
use super::K_SIGMA;
use crate::analysis::{round_sig, Estimate, Outcome, Part};
use crate::observe::stats::MeanErr;
use crate::plot::Panel;

/// Consecutive groups of runs, one group (a Kn sweep over the profile's widths) per key, in
/// the order the stage requested them.
pub struct Keyed<'a> {
    /// The key of each group (e.g. e_n or beta_w).
    pub keys: Vec<f64>,
    /// The runs of each group, in width order.
    pub groups: Vec<&'a [ChannelStats]>,
}

impl<'a> Keyed<'a> {
    /// Split `stats` into groups of `per_group` runs, one per key; runs after the last key's
    /// group are not part of it.
    pub fn new(keys: &[f64], stats: &'a [ChannelStats], per_group: usize) -> Self {
        Keyed {
            keys: keys.to_vec(),
            groups: stats.chunks(per_group.max(1)).take(keys.len()).collect(),
        }
    }

    /// The group of the first key equal to `key`.
    pub fn get(&self, key: f64) -> Option<&'a [ChannelStats]> {
        let i = self.keys.iter().position(|&k| k == key)?;
        self.groups.get(i).copied()
    }

    /// (key, group) pairs in request order.
    pub fn iter(&self) -> impl Iterator<Item = (f64, &'a [ChannelStats])> + '_ {
        self.keys.iter().copied().zip(self.groups.iter().copied())
    }

    /// (key, group) pairs sorted by key (stable).
    pub fn sorted(&self) -> Vec<(f64, &'a [ChannelStats])> {
        let mut v: Vec<_> = self.iter().collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        v
    }
}

/// Verdict on "the curve falls as the key rises": for each pair of consecutive keys, the
/// curve of the smaller key lies above that of the larger at every common Kn
/// ([`channel::above_at_same_x`], beyond [`K_SIGMA`]). Pairs are combined with
/// [`Outcome::all_of`], which stops at the first contradicted pair; each pair compared adds
/// the detail `"{what}({key} a) - {what}({key} b) at Kn: ..."`.
pub fn falls_as_key_rises(
    sweeps: &Keyed<'_>,
    curve: impl Fn(&[ChannelStats]) -> Vec<Pt>,
    what: &str,
    key: &str,
    details: &mut Vec<String>,
) -> Outcome {
    let sorted = sweeps.sorted();
    Outcome::all_of(sorted.windows(2).map(|w| {
        let (o, d) = channel::above_at_same_x(&curve(w[0].1), &curve(w[1].1), K_SIGMA);
        details.push(format!(
            "{what}({key} {}) - {what}({key} {}) at Kn: {}",
            w[0].0,
            w[1].0,
            fmt_diffs(&d)
        ));
        o
    }))
}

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

/// `Kn: difference, ...` of curve differences (Kn to three decimals), for details.
pub fn fmt_diffs(diffs: &[(f64, Estimate)]) -> String {
    diffs
        .iter()
        .map(|(x, e)| format!("{x:.3}: {e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Kn (2.7) of each run of a sweep to two significant figures, for snapshot metrics.
pub fn kn_values(sweep: &[ChannelStats]) -> Vec<f64> {
    sweep.iter().map(|s| round_sig(s.kn().value, 2)).collect()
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
