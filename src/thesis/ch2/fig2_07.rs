//! Fig. 2.7: (a) mass-flow rate Q (2.16) against Kn (2.7) for several wall roughnesses at
//! e_n = 0.9999, with e_n = 1 at beta_w = -0.9 at two channel lengths; (b) U_slip (2.18) and
//! the centreline velocity U_0 against Kn at beta_w = -0.95.

use anyhow::Result;
use serde::{Deserialize, Serialize};

use super::channel::{self, Ch2, ChannelStats, Dir, Pt, Turn};
use super::sweep::{falls_as_key_rises, fmt_parts, gate_parts, kn_values, refs, Keyed};
use super::{Chapter2, K_SIGMA};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel};
use crate::scenes::RunConfig;
use crate::thesis::{fmt_sig, ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// An extremum is "near" the thesis's Kn within this factor (the Kn grid is ~3x per step).
const NEAR: f64 = 3.0;
/// Relative agreement of Q at two channel lengths for "shape independent of L".
const L_TOLERANCE: f64 = 0.1;

/// The `fig2_07` stage.
pub struct Fig2_07;

/// Own block of `fig2_07`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughnesses of panel (a).
    pub beta_w: Vec<f64>,
    /// Their restitution coefficient (0.9999).
    pub e_n: f64,
    /// Roughness of the elastic (e_n = 1) curves.
    pub elastic_beta_w: f64,
    /// Channel lengths of the elastic curves (the thesis: 500 and 1000).
    pub elastic_lengths: Vec<f64>,
}

#[derive(Serialize)]
struct Curve {
    beta_w: f64,
    e_n: f64,
    length: f64,
    kn: Vec<f64>,
    q: Vec<f64>,
}

#[derive(Serialize)]
struct Metrics {
    curves: Vec<Curve>,
    verdicts: Vec<(String, Outcome)>,
}

/// Whether two curves sampled at the same runs change in the same direction wherever both
/// changes are resolved: reproduced when at least one step is resolved in both and all such
/// steps agree, not reproduced when one disagrees, otherwise inconclusive.
fn steps_agree(a: &[Pt], b: &[Pt], k: f64) -> Outcome {
    let mut parts = Vec::new();
    for i in 1..a.len().min(b.len()) {
        let da = a[i].y.minus(a[i - 1].y);
        let db = b[i].y.minus(b[i - 1].y);
        let (sa, sb) = (da.sign_test(true, k), db.sign_test(true, k));
        if sa != Outcome::Inconclusive && sb != Outcome::Inconclusive {
            parts.push(if sa == sb {
                Outcome::Reproduced
            } else {
                Outcome::NotReproduced
            });
        }
    }
    Outcome::all_of(parts)
}

impl Chapter2 for Fig2_07 {
    type Own = Own;
    const ID: &'static str = "fig2_07";
    const TITLE: &'static str =
        "Fig. 2.7: Knudsen paradox, Q(Kn) for several beta_w; U_slip and U_0 at beta_w = -0.95";
    const CLAIMS: &'static [ClaimSpec] = &[
        ClaimSpec {
            id: "C2.5",
            statement: "Q(Kn) non-monotonic for beta_w = -0.95, -0.9, -0.8 (min near Kn ~ 0.01, max near Kn ~ 2.5 for -0.95), monotonic for beta_w > -0.6; Q falls as beta_w rises at fixed Kn; shape independent of L",
        },
        ClaimSpec {
            id: "C2.6",
            statement: "U_slip peaks near Kn ~ 2 for beta_w = -0.95; U_0 follows Q",
        },
    ];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        let c = p.common();
        let mut runs = c.table_sweeps(p.own.beta_w.iter().map(|&b| (b, p.own.e_n)))?;
        for &l in &p.own.elastic_lengths {
            for (w, n) in c.table_pairs()? {
                runs.push(channel::channel_run_scaled(
                    c,
                    l,
                    w,
                    n,
                    p.own.elastic_beta_w,
                    1.0,
                ));
            }
        }
        Ok(runs)
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let c = p.common();
        let stats = channel::stats_of(runs)?;
        let m = c.table_widths.len();
        let groups: Vec<&[ChannelStats]> = stats.chunks(m).collect();
        let n_beta = p.own.beta_w.len();
        let q = |g: &[ChannelStats]| channel::kn_curve(g, |s| s.q);
        let sweeps = Keyed::new(&p.own.beta_w, &stats, m);
        let by_beta = |b: f64| sweeps.get(b);

        let mut parts: Vec<(String, Outcome)> = Vec::new();
        let mut details = Vec::new();
        for &b in &p.own.beta_w {
            let g = by_beta(b).unwrap_or_default();
            let o = if b < -0.6 {
                channel::non_monotonic(&q(g), K_SIGMA)
            } else if b > -0.6 {
                channel::monotonic(&q(g), Dir::Decreasing, K_SIGMA)
            } else {
                continue;
            };
            parts.push((
                format!(
                    "beta_w {b}: {}",
                    if b < -0.6 {
                        "non-monotonic"
                    } else {
                        "monotonic"
                    }
                ),
                o,
            ));
            details.push(format!(
                "Q(Kn) at beta_w {b}: {}",
                channel::fmt_curve(&q(g))
            ));
        }
        let smooth = by_beta(-0.95).map(q);
        let min_part = parts.len();
        if let Some(sm) = &smooth {
            let min = channel::extremum(sm, Turn::Min, K_SIGMA);
            let max = channel::extremum(sm, Turn::Max, K_SIGMA);
            parts.push((
                "Q min near Kn 0.01".into(),
                channel::location_claim(min, 0.01, NEAR),
            ));
            parts.push((
                "Q max near Kn 2.5".into(),
                channel::location_claim(max, 2.5, NEAR),
            ));
            details.push(format!("beta_w -0.95 min {min:?}, max {max:?}"));
        }
        // Q falls as beta_w rises at fixed Kn: consecutive roughnesses, interpolated in log Kn.
        let falls = falls_as_key_rises(&sweeps, q, "Q", "beta", &mut details);
        parts.push(("Q falls as beta_w rises".into(), falls));
        // Shape independent of L: Q at the same (W/d, nu_av) for each pair of lengths.
        let elastic = &groups[n_beta..];
        let mut l_parts = Vec::new();
        for pair in elastic.windows(2) {
            for (a, b) in pair[0].iter().zip(pair[1]) {
                let d = Estimate::from(a.q).minus(b.q.into());
                l_parts.push(d.match_test(0.0, L_TOLERANCE * a.q.mean.abs(), K_SIGMA));
                details.push(format!(
                    "W {}: Q(L {}) - Q(L {}) = {d}",
                    a.width, a.length, b.length
                ));
            }
        }
        parts.push(("Q independent of L".into(), Outcome::all_of(l_parts)));
        let all = refs(&stats);
        // The minimum near Kn ~ 0.01 needs sampled Kn below it (wider channels), not more
        // samples, when the sweep starts above 0.01.
        let smallest_kn = smooth
            .as_ref()
            .and_then(|c| c.iter().map(|p| p.x).reduce(f64::min))
            .filter(|&k| k >= 0.01);
        let c25_parts = parts.iter().enumerate().map(|(i, (_, o))| match smallest_kn {
            Some(k) if i == min_part => Part::not_error_limited(
                *o,
                format!(
                    "wider channels (Kn below 0.01 at beta_w = -0.95; the smallest run here has Kn = {})",
                    fmt_sig(k, 3)
                ),
            ),
            _ => Part::new(*o),
        });
        let c25 = channel::steady_gate_part(Part::all_of(c25_parts), &all);

        // C2.6.
        let mut parts6 = Vec::new();
        let mut headline = Estimate::new(f64::NAN, f64::NAN);
        if let Some(g) = by_beta(-0.95) {
            let us = channel::kn_curve(g, |s| s.u_slip);
            let u0 = channel::kn_curve(g, |s| s.u0);
            let max = channel::extremum(&us, Turn::Max, K_SIGMA);
            if let Some(e) = max {
                headline = Estimate::new(e.x, 0.0);
            }
            parts6.push((
                "U_slip max near Kn 2".to_string(),
                channel::location_claim(max, 2.0, NEAR),
            ));
            parts6.push((
                "U_0 follows Q".to_string(),
                steps_agree(&q(g), &u0, K_SIGMA),
            ));
            details.push(format!(
                "U_slip(Kn): {}; U_0(Kn): {}",
                channel::fmt_curve(&us),
                channel::fmt_curve(&u0)
            ));
        }
        let c26 = gate_parts(&parts6, &refs(by_beta(-0.95).unwrap_or_default()));

        let mut panel_a = Panel::new("(a) Q vs Kn", "Kn", "Q").log_x();
        let mut curves = Vec::new();
        let labels = p
            .own
            .beta_w
            .iter()
            .map(|b| format!("beta_w = {b}, e_n = {}", p.own.e_n))
            .chain(
                p.own
                    .elastic_lengths
                    .iter()
                    .map(|l| format!("beta_w = {}, e_n = 1, L/d = {l}", p.own.elastic_beta_w)),
            );
        for (g, label) in groups.iter().zip(labels) {
            panel_a = panel_a.with(channel::curve_series(label, &q(g)));
            curves.push(Curve {
                beta_w: g[0].beta_w,
                e_n: g[0].e_n,
                length: g[0].length,
                kn: kn_values(g),
                q: g.iter()
                    .map(|s| crate::analysis::round_sig(s.q.mean, 2))
                    .collect(),
            });
        }
        let mut panel_b =
            Panel::new("(b) beta_w = -0.95: U_slip and U_0", "Kn", "U / sqrt(gW)").log_x();
        if let Some(g) = by_beta(-0.95) {
            panel_b = panel_b
                .with(channel::curve_series(
                    "U_slip",
                    &channel::kn_curve(g, |s| s.u_slip),
                ))
                .with(channel::curve_series(
                    "U_0 (inset in the thesis)",
                    &channel::kn_curve(g, |s| s.u0),
                ));
        }
        let mut verdicts = parts.clone();
        verdicts.extend(parts6.clone());
        Ok(StageOutput::new(&Metrics { curves, verdicts })?
            .verdict(
                Verdict::of_part("C2.5", c25, "parts reproduced (of all parts)", Estimate::new(
                    parts.iter().filter(|p| p.1 == Outcome::Reproduced).count() as f64,
                    0.0,
                ))
                .thesis("non-monotonic Q for beta_w <= -0.8 (min ~0.01, max ~2.5 at -0.95); monotonic for beta_w > -0.6; Q decreasing in beta_w; no L dependence")
                .criterion(format!(
                    "all runs at the E(t) plateau (else inconclusive: runs too short) and all parts, differences beyond {K_SIGMA} sigma: non-monotonic = a resolved interior extremum (not reproduced only if every step is resolved in one direction); monotonic = no resolved reversal and a resolved net fall; extremum within a factor {NEAR} of the thesis's Kn; L independence = |Q(L1) - Q(L2)| within {}% of Q with its interval. {}",
                    L_TOLERANCE * 100.0,
                    fmt_parts(&parts)
                ))
                .detail(details.join("; ")),
            )
            .verdict(
                Verdict::of_part("C2.6", c26, "Kn of the resolved U_slip maximum (beta_w = -0.95)", headline)
                    .thesis("U_slip maximum at Kn ~ 2; U_0 non-monotonic like Q")
                    .criterion(format!(
                        "runs at the E(t) plateau (else inconclusive); U_slip interior maximum resolved beyond {K_SIGMA} sigma within a factor {NEAR} of Kn = 2; U_0 and Q change in the same direction at every step where both changes are resolved. {}",
                        fmt_parts(&parts6)
                    )),
            )
            .figure(Figure::new(vec![panel_a, panel_b]))
            .assume(format!(
                "Kn on the {:?} definition (see tab2_1). Widths {:?} at L/d = {} (N scaled from Table 2.1); the thesis's L/d = 500 and 1000 elastic check is run at L/d = {:?}. At quick the widest channels (Kn < 0.01 at beta_w = -0.95) are dropped, so the Knudsen minimum near Kn ~ 0.01 cannot be resolved there.",
                channel::KN_AXIS, c.table_widths, c.length, p.own.elastic_lengths
            ))
            .assume("beta_w = -0.6 is the thesis's boundary and is plotted but not judged.")
            .assume(channel::steady_state_note(&all)))
    }
}
