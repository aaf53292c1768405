//! Stage `fig2_18`: normalised excess temperature Delta T/Fr_0^2 (2.26) against e_n with the
//! Tij & Santos (2004) prediction, and the centreline Knudsen number Kn_0 = lambda_0/W against
//! e_n, for nu_av = 0.01 (W/d = 400) and nu_av = 0.005 (W/d = 400 and 800), beta_w = 0 (thesis
//! Fig. 2.18, sec. 2.5.4). Fr_0 = Kn_0/(2 T_0) (2.25); the theory conversion is `fig2_17`'s
//! [`theory_ratio`] (a labelled reconstruction).

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use super::channel::{
    curve_series, extremum, fmt_curve, location_claim, Ch2, ChannelStats, Pt, Turn,
};
use super::fig2_17::{sweep_runs, sweep_shapes, theory_assumption, theory_ratio, Sweep};
use super::{Chapter2, K_SIGMA};
use crate::analysis::temperature::{rnd, shape_assumption};
use crate::pipeline::Run;
use crate::plot::{Figure, Panel, Series};
use crate::scenes::RunConfig;
use crate::theory::tij_santos;
use crate::thesis::{round_sig, ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// Relative band about the theory within which a point "agrees": covers the uncertainty of
/// the lambda_0 definition (flight length versus Tij & Santos's v_0/nu_0).
const THEORY_BAND: f64 = 0.3;
/// Kn_0 near e_n = 1 "~ 0.05": within +-0.025.
const KN0_ELASTIC: (f64, f64) = (0.05, 0.025);
/// The Kn_0 maximum "near e_n = 0.7": within this factor in e_n.
const KN0_MAX_FACTOR: f64 = 1.3;

/// The `fig2_18` stage.
pub struct Fig2_18;

/// Own profile block of `fig2_18`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Own {
    /// Wall roughness (the thesis: 0).
    pub beta_w: f64,
    /// Data sets; the first is the thesis's squares (nu_av = 0.01, W/d = 400; `fig2_17`'s).
    pub sets: Vec<Sweep>,
    /// Density-spectrum grid, as `fig2_17` (so the first set's runs are shared).
    pub spectrum: (usize, usize),
}

#[derive(Serialize)]
struct PointMetrics {
    e_n: f64,
    kn0: Estimate,
    fr0: Estimate,
    ratio: Estimate,
    theory: f64,
}

#[derive(Serialize)]
struct SetMetrics {
    width: f64,
    nu_av: f64,
    points: Vec<PointMetrics>,
}

#[derive(Serialize)]
struct Metrics {
    sets: Vec<SetMetrics>,
}

fn nu_av(sw: &Sweep) -> f64 {
    std::f64::consts::PI * sw.n as f64 / (4.0 * sw.length * sw.width)
}

impl Chapter2 for Fig2_18 {
    type Own = Own;
    const ID: &'static str = "fig2_18";
    const TITLE: &'static str =
        "Delta T/Fr_0^2 against e_n with Tij & Santos (2004); centreline Kn_0 against e_n";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.18",
        statement: "simulation disagrees with theory; Kn_0 ~ 0.05 near e_n = 1, max ~ 0.12 near e_n = 0.7, then falls",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        Ok(p.own
            .sets
            .iter()
            .flat_map(|sw| sweep_runs(p.common(), sw, p.own.beta_w, p.own.spectrum))
            .collect())
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        if p.own.sets.is_empty() {
            bail!("fig2_18 needs at least one data set");
        }
        let mut rest = runs;
        let mut sets = Vec::new();
        for sw in &p.own.sets {
            if rest.len() < sw.e_n.len() {
                bail!("fewer runs than the data sets list");
            }
            let (mine, tail) = rest.split_at(sw.e_n.len());
            rest = tail;
            sets.push((sw, sweep_shapes(sw, mine)?));
        }
        let mut metrics = Metrics { sets: Vec::new() };
        let mut pa = Panel::new(
            "(a) normalised excess temperature (2.26)",
            "e_n",
            "Delta T / Fr_0^2",
        );
        let mut pb = Panel::new(
            "(b) centreline Knudsen number",
            "e_n",
            "Kn_0 = lambda_0 / W",
        );
        let mut pc = Panel::new("(c) centreline Froude number (2.25)", "e_n", "Fr_0");
        let mut curves = Vec::new();
        for (sw, rows) in &sets {
            let label = format!("nu_av = {:.3}, W/d = {}", nu_av(sw), sw.width);
            let ratio: Vec<Pt> = rows
                .iter()
                .map(|(e, _, sh)| Pt::new(*e, sh.delta_t.ratio(sh.fr0).ratio(sh.fr0)))
                .collect();
            let kn0: Vec<Pt> = rows.iter().map(|(e, _, sh)| Pt::new(*e, sh.kn0)).collect();
            let fr0: Vec<Pt> = rows.iter().map(|(e, _, sh)| Pt::new(*e, sh.fr0)).collect();
            pa = pa.with(curve_series(&label, &ratio));
            pb = pb.with(curve_series(&label, &kn0));
            pc = pc.with(curve_series(&label, &fr0));
            metrics.sets.push(SetMetrics {
                width: sw.width,
                nu_av: round_sig(nu_av(sw), 3),
                points: rows
                    .iter()
                    .zip(&ratio)
                    .map(|((e, _, sh), r)| PointMetrics {
                        e_n: *e,
                        kn0: rnd(sh.kn0),
                        fr0: rnd(sh.fr0),
                        ratio: rnd(r.y),
                        theory: round_sig(theory_ratio(*e), 3),
                    })
                    .collect(),
            });
            curves.push((ratio, kn0));
        }
        let grid: Vec<f64> = (1..=100).map(|i| i as f64 / 100.0).collect();
        pa = pa
            .with(Series::line(
                "Tij & Santos reconstruction, d = 2, our lambda_0",
                grid.iter().map(|&e| (e, theory_ratio(e))),
            ))
            .with(Series::line(
                "same, their lambda_0 = v_0/nu_0",
                grid.iter()
                    .map(|&e| (e, tij_santos::excess_temperature_over_fr0_sq(e, 2))),
            ))
            .with(Series::line(
                "same, d = 3 (spheres), their lambda_0",
                grid.iter()
                    .map(|&e| (e, tij_santos::excess_temperature_over_fr0_sq(e, 3))),
            ));

        // (a) disagreement with theory on the first (thesis squares) set.
        let (ratio, kn0) = &curves[0];
        let levels: Vec<Outcome> = ratio
            .iter()
            .map(|pt| {
                let th = theory_ratio(pt.x);
                pt.y.match_test(th, THEORY_BAND * th, K_SIGMA)
            })
            .collect();
        let outside = levels
            .iter()
            .filter(|o| **o == Outcome::NotReproduced)
            .count();
        let inside = levels.iter().filter(|o| **o == Outcome::Reproduced).count();
        let half = levels.len() / 2 + 1;
        let part_a = if outside >= half {
            Outcome::Reproduced
        } else if inside >= half {
            Outcome::NotReproduced
        } else {
            Outcome::Inconclusive
        };
        // (b) Kn_0 ~ 0.05 at the most elastic e_n.
        let top = kn0
            .iter()
            .max_by(|a, b| a.x.total_cmp(&b.x))
            .copied()
            .map(|pt| pt.y)
            .unwrap_or(Estimate::new(f64::NAN, f64::NAN));
        let part_b = top.match_part(KN0_ELASTIC.0, KN0_ELASTIC.1, K_SIGMA);
        // (c) interior maximum of Kn_0(e_n) near e_n = 0.7.
        let peak = extremum(kn0, Turn::Max, K_SIGMA);
        let part_c = location_claim(peak, 0.7, KN0_MAX_FACTOR);
        let o_b = part_b.outcome;
        let outcome = Part::all_of([Part::new(part_a), part_b, Part::new(part_c)]);
        let head = peak.map_or(Estimate::new(f64::NAN, f64::NAN), |e| e.y);

        let stats: Vec<&ChannelStats> = sets
            .iter()
            .flat_map(|(_, r)| r.iter().map(|x| &x.1))
            .collect();
        Ok(StageOutput::new(&metrics)?
            .verdict(
                Verdict::of_part("C2.18", outcome, "Kn_0 at its interior maximum (nu_av = 0.01 set)", head)
                    .thesis("simulation disagrees with Tij & Santos; Kn_0 -> 0.05 as e_n -> 1, maximum ~ 0.12 at e_n = 0.7, then falls")
                    .criterion(format!(
                        "all of, on the first data set: (a) a majority of e_n points resolved outside +-{THEORY_BAND} x theory \
                         (reconstruction, d = 2, our lambda_0) with their {K_SIGMA}-sigma intervals; a majority resolved inside refutes \
                         [{part_a}: {outside} outside, {inside} inside of {}]; (b) Kn_0 at the largest e_n within {} +- {} with its \
                         {K_SIGMA}-sigma interval [{o_b}]; (c) an interior maximum of Kn_0(e_n) resolved beyond {K_SIGMA} sigma on both \
                         sides, at e_n within a factor {KN0_MAX_FACTOR} of 0.7 [{part_c}]",
                        levels.len(),
                        KN0_ELASTIC.0,
                        KN0_ELASTIC.1
                    ))
                    .detail(format!(
                        "Delta T/Fr_0^2: {}; Kn_0: {}; maximum at e_n = {}",
                        fmt_curve(ratio),
                        fmt_curve(kn0),
                        peak.map_or("unresolved".into(), |e| format!("{}", e.x))
                    )),
            )
            .figure(Figure::new(vec![pa, pb, pc]))
            .assume(shape_assumption())
            .assume(theory_assumption())
            .assume(format!(
                "Data sets (L/d, W/d, N, e_n): {}. The thesis gives L/d only for the first; the others use the same L/d. Delta T/Fr_0^2 \
                 errors propagate Delta T and Fr_0 as independent.",
                p.own
                    .sets
                    .iter()
                    .map(|s| format!("({}, {}, {}, {:?})", s.length, s.width, s.n, s.e_n))
                    .collect::<Vec<_>>()
                    .join("; ")
            ))
            .assume(super::channel::steady_state_note(&stats)))
    }
}
