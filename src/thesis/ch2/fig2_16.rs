//! Fig. 2.16 (sec. 2.5.2): phase diagram of the temperature shape in the (Kn, 1 - e_n) plane at
//! beta_w = 0: unimodal, dissipation-driven and rarefaction-driven bimodal regions, from the
//! Kn sweeps of `fig2_15` (plus more e_n). The unimodal/bimodal boundary Kn_c is where T''(0)
//! (2.22) changes sign along Kn; the dissipation/rarefaction boundary Kn_s is where T''(0)
//! saturates (the thesis: where d T''(0)/dKn of a polynomial fit is within 5 % of zero; here the
//! discrete plateau test [`crate::analysis::Curve::saturates`]).

use anyhow::Result;

use super::channel::{kn_sweep_curve, steady_state_note, ChannelCommon, Dir};
use super::{ChRun, Channel, ENSweeps, K_SIGMA};
use crate::analysis::temperature::{shape_assumption, Shaped, K_SIGMA as SHAPE_K};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, Outcome, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::{Figure, Panel, Series};

/// The thesis's Kn_c ~ 0.007 at e_n = 0.9997, located within this factor; twice it bounds
/// "the unimodal region is small" (bimodal at every Kn beyond).
const KN_C_FACTOR: f64 = 2.0;
/// 1 - e_n at which e_n = 1 is drawn on the logarithmic axis.
const ELASTIC_PLOT_GAP: f64 = 1e-5;

/// The `fig2_16` stage.
pub struct Fig2_16;

static CLAIMS: [ClaimSpec; 2] = [
    ClaimSpec {
        id: "C2.16",
        statement: "the unimodal region is small (boundary Kn_c ~ 0.007 at e_n = 0.9997); a second boundary where d T''(0)/dKn saturates",
    },
    ClaimSpec {
        id: "D2.16",
        statement: "diagnostic, not counted: where T''(0) saturates along Kn at each e_n < 1 (the thesis's second boundary Kn_s, for which it gives no location, so no outcome can refute it)",
    },
];

impl Channel for Fig2_16 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_16";
    const TITLE: &'static str = "Phase diagram (Kn, 1 - e_n): unimodal, dissipation- and rarefaction-driven bimodal temperature";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &ENSweeps) -> Result<RunSet> {
        Ok(c.kn_sweeps(p.e_n.iter().map(|&e| (p.beta_w, e)))?
            .require(key!(e_n = 0.9997)))
    }

    fn analyse(
        &self,
        c: &ChannelCommon,
        p: &ENSweeps,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let shaped = r.derive(|_, x| Shaped::of(&x.s))?;
        let sh = shaped.keyed();
        let t2 = |e: f64| kn_sweep_curve("T''(0)", sh.select(&key!(e_n = e)).all(), |x| x.sh.t2);
        let mut beyond = t2(0.9997);
        beyond.pts.retain(|q| q.x > 0.007 * KN_C_FACTOR);
        let mut saturation = Claim::new(&CLAIMS[1]);
        let claim = Claim::new(&CLAIMS[0])
            .part(
                "Kn_c ~ 0.007 at e_n = 0.9997",
                t2(0.9997).directed_sign_change_near(Dir::Increasing, 0.007, KN_C_FACTOR, K_SIGMA),
            )
            .part(
                "unimodal region small: bimodal at every Kn > 0.014 at e_n = 0.9997",
                beyond.of_sign(true, K_SIGMA),
            );
        let names = [
            "unimodal (T''(0) < 0)",
            "bimodal, dissipation-driven (Kn < Kn_s)",
            "bimodal, rarefaction-driven",
            "unresolved",
        ];
        let mut regions: Vec<Vec<(f64, f64, Option<f64>)>> = vec![Vec::new(); 4];
        let mut kn_s_line = Vec::new();
        for &e in &p.e_n {
            let curve = t2(e);
            let gap = if e < 1.0 { 1.0 - e } else { ELASTIC_PLOT_GAP };
            let mut kn_s = None;
            if e < 1.0 {
                let test = curve.saturates(K_SIGMA);
                kn_s = test
                    .value
                    .filter(|_| test.outcome == Outcome::Reproduced)
                    .map(|v| v.value);
                kn_s.inspect(|&x| kn_s_line.push((x, gap)));
                saturation = saturation.part(format!("T''(0) saturates at e_n = {e}"), test);
            }
            for q in curve.sorted() {
                let region = match q.y.sign_test(true, SHAPE_K) {
                    Outcome::NotReproduced => 0,
                    Outcome::Inconclusive => 3,
                    _ if e < 1.0 && kn_s.is_none_or(|s| q.x < s) => 1,
                    _ => 2,
                };
                regions[region].push((q.x, gap, None));
            }
        }
        let mut panel = Panel::new(
            "phase diagram, beta_w = 0",
            "Kn (Table 2.1 where listed, else ours)",
            "1 - e_n",
        )
        .log_x()
        .log_y()
        .with(Series::line("Kn_s (T''(0) saturates)", kn_s_line));
        for (name, pts) in names.iter().zip(regions) {
            panel = panel.with(Series::points(*name, pts));
        }
        let stats: Vec<_> = r.all().into_iter().map(|x| &x.s).collect();
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .verdict(saturation.verdict())
            .figure(Figure::new(vec![panel]))
            .assume(shape_assumption())
            .assume(format!(
                "Grid: e_n = {:?} on the Table 2.1 widths {} (L/d = {}). Table 2.1's smallest beta_w = 0 Kn is 0.0085, above \
                 the thesis's Kn_c ~ 0.007 at e_n = 0.9997, so no profile samples both sides of it. Kn_s never refutes: the thesis \
                 gives no location for it, and a saturation beyond the sweep cannot be seen; so its parts are the diagnostic \
                 D2.16, reported and not counted (revised 2026-12-23 after review; from thesis line 584, rule 11). e_n = 1 is drawn at 1 - e_n = \
                 {ELASTIC_PLOT_GAP}; its bimodal points count as rarefaction-driven (no dissipation); bimodal points of a curve \
                 without a resolved Kn_s count as dissipation-driven.",
                p.e_n, c.widths_note(), c.length
            ))
            .assume(steady_state_note(&stats)))
    }
}
