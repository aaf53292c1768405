//! Stage `fig2_16`: phase diagram of the temperature shape in the (Kn, 1 - e_n) plane at
//! beta_w = 0 (thesis Fig. 2.16, sec. 2.5.2): unimodal, dissipation-driven bimodal and
//! rarefaction-driven bimodal regions, from the `fig2_15` Kn sweep (plus more e_n).
//!
//! Boundaries, as computed here:
//!
//! * unimodal/bimodal, Kn_c(e_n): where T''(0) (2.22) changes sign along Kn (the shared
//!   `channel::sign_change`, log-interpolated between the last resolved negative and first
//!   resolved positive point); when every point of a curve is resolved bimodal, Kn_c lies below
//!   the sweep and the smallest Kn is an upper bound.
//! * dissipation/rarefaction, Kn_s(e_n): the thesis takes the Kn where dT''(0)/dKn of a
//!   polynomial fit "saturates to zero (within 5 %)". With a handful of points and error bars
//!   we use the discrete equivalent: Kn_s is the smallest sweep Kn from which every larger-Kn
//!   point agrees with it within [`K_SIGMA`](super::chapter2::K_SIGMA) combined errors (a plateau of at least two
//!   points), provided some smaller-Kn point differs from it beyond [`K_SIGMA`](super::chapter2::K_SIGMA) (so the
//!   curve does vary before it saturates). Bimodal points at Kn < Kn_s are dissipation-driven,
//!   at Kn >= Kn_s rarefaction-driven.

use anyhow::Result;
use serde::Serialize;

use super::channel::{sign_change, Ch2, ChannelStats, Pt};
use super::sweep::sweep_shapes;
use super::{Chapter2, ENSweeps, K_SIGMA};
use crate::analysis::temperature::{rnd, shape_assumption, Modality, Shape};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel, Series};
use crate::scenes::RunConfig;
use crate::thesis::{round_sig, ClaimSpec, Estimate, Outcome, StageOutput, Verdict};

/// 1 - e_n at which e_n = 1 is drawn on the logarithmic axis.
const ELASTIC_PLOT_GAP: f64 = 1e-5;
/// Kn_c = 0.007 at e_n = 0.9997 (thesis): a resolved unimodal point there beyond this Kn
/// contradicts "the unimodal region is small" (twice the thesis's boundary).
const KN_C_0_9997_LIMIT: f64 = 0.014;

/// A plotted point (Kn, 1 - e_n, no error bar).
type Marker = (f64, f64, Option<f64>);

/// The `fig2_16` stage.
pub struct Fig2_16;

/// Region of a grid point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
enum Region {
    Unimodal,
    DissipationBimodal,
    RarefactionBimodal,
    Unresolved,
}

#[derive(Serialize)]
struct PointMetrics {
    e_n: f64,
    kn: Estimate,
    t2: Estimate,
    region: Region,
}

#[derive(Serialize)]
struct CurveMetrics {
    e_n: f64,
    /// T''(0) sign change along Kn, if resolved.
    kn_c: Option<f64>,
    /// Every point resolved bimodal: Kn_c is below the smallest Kn.
    bimodal_throughout: bool,
    /// Saturation Kn of T''(0), if found.
    kn_s: Option<f64>,
}

#[derive(Serialize)]
struct Metrics {
    points: Vec<PointMetrics>,
    curves: Vec<CurveMetrics>,
}

/// Saturation Kn of a curve (module documentation), with the curve sorted by Kn.
fn saturation(pts: &[Pt]) -> Option<f64> {
    let agree = |a: Estimate, b: Estimate| {
        let d = a.minus(b);
        d.value.abs() <= K_SIGMA * d.stderr
    };
    (0..pts.len().saturating_sub(1)).find_map(|i| {
        let plateau = pts[i + 1..].iter().all(|q| agree(q.y, pts[i].y));
        let varies = pts[..i].iter().any(|q| !agree(q.y, pts[i].y));
        (plateau && varies).then_some(pts[i].x)
    })
}

impl Chapter2 for Fig2_16 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_16";
    const TITLE: &'static str = "Phase diagram (Kn, 1 - e_n): unimodal, dissipation- and rarefaction-driven bimodal temperature";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.16",
        statement: "the unimodal region is small (boundary Kn_c ~ 0.007 at e_n = 0.9997); a second boundary where d T''(0)/dKn saturates",
    }];

    fn runs(&self, p: &Ch2<ENSweeps>) -> Result<Vec<RunConfig>> {
        p.own.runs(p.common())
    }

    fn analyse(&self, p: &Ch2<ENSweeps>, runs: &[&Run]) -> Result<StageOutput> {
        let widths = p.common().table_widths.len();
        let sweep = sweep_shapes(&p.own.e_n, widths, runs)?;
        let mut points = Vec::new();
        let mut curves = Vec::new();
        let mut by_region: Vec<(Region, Vec<Marker>)> = [
            Region::Unimodal,
            Region::DissipationBimodal,
            Region::RarefactionBimodal,
            Region::Unresolved,
        ]
        .into_iter()
        .map(|r| (r, Vec::new()))
        .collect();
        let (mut kn_c_line, mut kn_s_line) = (Vec::new(), Vec::new());
        let mut parts_small = Vec::new();
        let mut parts_sat = Vec::new();
        let mut details = Vec::new();
        for (e, rows) in &sweep {
            let mut sorted: Vec<&(ChannelStats, Shape)> = rows.iter().collect();
            sorted.sort_by(|a, b| a.1.kn.value.total_cmp(&b.1.kn.value));
            let pts: Vec<Pt> = sorted
                .iter()
                .map(|(_, s)| Pt::new(s.kn.value, s.t2))
                .collect();
            let (_, kn_c) = sign_change(&pts, K_SIGMA);
            let bimodal_throughout = sorted
                .iter()
                .all(|(_, s)| s.modality() == Modality::Bimodal);
            let kn_s = if *e < 1.0 { saturation(&pts) } else { None };
            let gap = if *e < 1.0 { 1.0 - e } else { ELASTIC_PLOT_GAP };
            for (_, s) in &sorted {
                let region = match s.modality() {
                    Modality::Unimodal => Region::Unimodal,
                    Modality::Unresolved => Region::Unresolved,
                    Modality::Bimodal if kn_s.is_some_and(|ks| s.kn.value >= ks) || *e == 1.0 => {
                        Region::RarefactionBimodal
                    }
                    Modality::Bimodal => Region::DissipationBimodal,
                };
                if let Some((_, v)) = by_region.iter_mut().find(|(r, _)| *r == region) {
                    v.push((s.kn.value, gap, None));
                }
                points.push(PointMetrics {
                    e_n: *e,
                    kn: rnd(s.kn),
                    t2: rnd(s.t2),
                    region,
                });
            }
            if let Some(x) = kn_c {
                kn_c_line.push((x, gap));
            } else if bimodal_throughout {
                kn_c_line.push((pts[0].x, gap));
            }
            if let Some(x) = kn_s {
                kn_s_line.push((x, gap));
            }
            if (*e - 0.9997).abs() < 1e-12 {
                // "Unimodal region small": bimodal down to Kn ~ 0.007; a resolved unimodal
                // point beyond twice that contradicts it.
                let contradicted = sorted.iter().any(|(_, s)| {
                    s.modality() == Modality::Unimodal && s.kn.value > KN_C_0_9997_LIMIT
                });
                parts_small.push(if contradicted {
                    Outcome::NotReproduced
                } else if bimodal_throughout || kn_c.is_some_and(|x| x <= KN_C_0_9997_LIMIT) {
                    Outcome::Reproduced
                } else {
                    Outcome::Inconclusive
                });
            }
            if *e < 1.0 {
                parts_sat.push(if kn_s.is_some() {
                    Outcome::Reproduced
                } else {
                    Outcome::Inconclusive
                });
            }
            details.push(format!(
                "e_n = {e}: Kn_c = {}, Kn_s = {}",
                kn_c.map_or(
                    if bimodal_throughout {
                        format!("< {}", round_sig(pts[0].x, 3))
                    } else {
                        "unresolved".into()
                    },
                    |x| format!("{}", round_sig(x, 3))
                ),
                kn_s.map_or("none".into(), |x| format!("{}", round_sig(x, 3)))
            ));
            curves.push(CurveMetrics {
                e_n: *e,
                kn_c: kn_c.map(|x| round_sig(x, 2)),
                bimodal_throughout,
                kn_s: kn_s.map(|x| round_sig(x, 2)),
            });
        }
        let part_small = Outcome::all_of(parts_small);
        let part_sat = Outcome::all_of(parts_sat);
        let outcome = Outcome::all_of([part_small, part_sat]);
        let kn_c_9997 = sweep
            .iter()
            .zip(&curves)
            .find(|((e, _), _)| (*e - 0.9997).abs() < 1e-12)
            .and_then(|(_, c)| c.kn_c)
            .unwrap_or(f64::NAN);

        let mut panel = Panel::new("phase diagram, beta_w = 0", "Kn", "1 - e_n")
            .log_x()
            .log_y();
        for (region, pts) in by_region {
            let name = match region {
                Region::Unimodal => "unimodal (T''(0) < 0)",
                Region::DissipationBimodal => "bimodal, dissipation-driven (Kn < Kn_s)",
                Region::RarefactionBimodal => "bimodal, rarefaction-driven",
                Region::Unresolved => "unresolved",
            };
            panel = panel.with(Series::points(name, pts));
        }
        panel = panel
            .with(Series::line(
                "Kn_c (sign change of T''(0); bound if bimodal throughout)",
                kn_c_line,
            ))
            .with(Series::line("Kn_s (T''(0) saturates)", kn_s_line));
        let stats: Vec<&ChannelStats> = sweep
            .iter()
            .flat_map(|(_, r)| r.iter().map(|x| &x.0))
            .collect();
        Ok(StageOutput::new(&Metrics { points, curves })?
            .verdict(
                Verdict::new("C2.16", outcome, "Kn_c at e_n = 0.9997", Estimate::new(kn_c_9997, f64::NAN))
                    .thesis("unimodal region small, Kn_c ~ 0.007 at e_n = 0.9997; a second boundary where dT''(0)/dKn saturates")
                    .criterion(format!(
                        "all of: (a) at e_n = 0.9997 no point with Kn > {KN_C_0_9997_LIMIT} resolved unimodal, and every point bimodal \
                         (Kn_c below the sweep) or Kn_c <= {KN_C_0_9997_LIMIT} [{part_small}]; (b) for every e_n < 1 a saturation Kn_s \
                         exists in the sweep (module rule, {K_SIGMA} sigma) [{part_sat}]"
                    ))
                    .detail(details.join("; ")),
            )
            .figure(Figure::new(vec![panel]))
            .assume(shape_assumption())
            .assume(
                "Kn_s rule: the smallest sweep Kn from which all larger-Kn T''(0) agree with it within 2 combined sigma (>= 2 points), \
                 with some smaller-Kn point differing beyond 2 sigma; the thesis instead fits T''(0)(Kn) with a polynomial and takes \
                 where its slope is within 5 % of zero. With no saturation found the claim part is inconclusive (saturation may lie \
                 beyond the sweep), never refuted.",
            )
            .assume(format!(
                "e_n = 1 is drawn at 1 - e_n = {ELASTIC_PLOT_GAP}; its bimodal points count as rarefaction-driven (no dissipation). \
                 Grid: e_n = {:?} on the Table 2.1 widths of the shared channel block.",
                p.own.e_n
            ))
            .assume(super::channel::steady_state_note(&stats)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(v: &[(f64, f64, f64)]) -> Vec<Pt> {
        v.iter()
            .map(|&(x, y, e)| Pt::new(x, Estimate::new(y, e)))
            .collect()
    }

    #[test]
    fn saturation_is_the_start_of_a_resolved_plateau() {
        // T''(0) falls from 10 to a plateau at 2 (errors 0.5): the plateau starts at Kn = 0.1.
        let c = curve(&[
            (0.01, 10.0, 0.5),
            (0.1, 2.2, 0.5),
            (1.0, 2.0, 0.5),
            (2.0, 1.9, 0.5),
        ]);
        assert_eq!(saturation(&c), Some(0.1));
        // A curve that never varies beyond its errors has no dissipation-driven part.
        let flat = curve(&[(0.01, 2.0, 0.5), (0.1, 2.2, 0.5), (1.0, 1.9, 0.5)]);
        assert_eq!(saturation(&flat), None);
        // Still changing at the last step: only the last point could start a plateau, which
        // needs two points, so none is found.
        let steep = curve(&[(0.01, 10.0, 0.1), (0.1, 5.0, 0.1), (1.0, 1.0, 0.1)]);
        assert_eq!(saturation(&steep), None);
    }
}
