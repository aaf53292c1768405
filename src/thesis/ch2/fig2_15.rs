//! Fig. 2.15 (sec. 2.5.1): excess temperature Delta T (2.21) and centreline curvature T''(0)
//! (2.22) against Kn (2.7) at beta_w = 0 for e_n = 1, 0.9997, 0.9995, 0.99. The shape
//! estimator is [`crate::analysis::temperature`].

use anyhow::Result;

use super::channel::{explained, kn_sweep_curve, steady_state_note, ChannelCommon, Dir};
use super::{ChRun, Channel, ENSweeps, K_SIGMA};
use crate::analysis::temperature::{shape_assumption, Quantity, Shaped};
use crate::analysis::{key, Claim, ClaimSpec, Curve, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::curves::curve_series;
use crate::plot::{Figure, Panel};

/// Kn_c within this factor of the thesis's 0.01 counts as "~ 0.01" (the Table 2.1 Kn grid
/// steps by a factor 2-5).
const KN_C_FACTOR: f64 = 3.0;
/// "The curves meet": the e_n = 0.99 minus e_n = 1 difference at the largest Kn within this
/// fraction of the difference at the smallest Kn.
const MEET_FRACTION: f64 = 0.25;
/// "Kn ~ O(1)": the largest Kn sampled within this factor of 1.
const ORDER_ONE: f64 = 3.0;

/// The `fig2_15` stage.
pub struct Fig2_15;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.15",
    statement: "e_n = 1 turns bimodal at Kn_c ~ 0.01; e_n <= 0.9995 bimodal at every Kn; the curves meet at Kn ~ O(1)",
}];

impl Channel for Fig2_15 {
    type Own = ENSweeps;
    const ID: &'static str = "fig2_15";
    const TITLE: &'static str =
        "Excess temperature Delta T and T''(0) against Kn for four e_n (beta_w = 0)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &ENSweeps) -> Result<RunSet> {
        Ok(c.kn_sweeps(p.e_n.iter().map(|&e| (p.beta_w, e)))?
            .require(key!(e_n = 1.0))
            .require(key!(e_n = 0.99)))
    }

    fn analyse(
        &self,
        c: &ChannelCommon,
        p: &ENSweeps,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let shaped = r.derive(|_, x| Shaped::of(&x.s))?;
        let sh = shaped.keyed();
        let curve = |e: f64, name: &str, f: Quantity| {
            kn_sweep_curve(name, sh.select(&key!(e_n = e)).all(), |x| f(&x.sh))
        };
        let (dt, t2): (Quantity, Quantity) = (|s| s.delta_t, |s| s.t2);
        let mut dissipative = Curve::new("T''(0)", "Kn (Table 2.1)");
        for &e in p.e_n.iter().filter(|&&e| e <= 0.9995) {
            let c = curve(e, "T''(0)", t2).tagged(&format!("e_n = {e}"));
            dissipative.pts.extend(c.pts);
        }
        let meet = |name: &str, f| {
            curve(0.99, &format!("{name}(e_n = 0.99)"), f).meets(
                &curve(1.0, &format!("{name}(e_n = 1)"), f),
                1.0 / ORDER_ONE,
                MEET_FRACTION,
                K_SIGMA,
            )
        };
        let claim = Claim::new(&CLAIMS[0])
            .part(
                "e_n = 1 turns bimodal at Kn_c ~ 0.01",
                explained(
                    curve(1.0, "T''(0)", t2).directed_sign_change_near(
                        Dir::Increasing,
                        0.01,
                        KN_C_FACTOR,
                        K_SIGMA,
                    ),
                    K_SIGMA,
                ),
            )
            .part(
                "bimodal at every Kn for e_n <= 0.9995",
                explained(dissipative.of_sign(true, K_SIGMA), K_SIGMA),
            )
            .part(
                "Delta T of e_n = 0.99 and 1 meet at Kn ~ O(1)",
                explained(meet("Delta T", dt), K_SIGMA),
            )
            .part(
                "T''(0) of e_n = 0.99 and 1 meet at Kn ~ O(1)",
                explained(meet("T''(0)", t2), K_SIGMA),
            );

        let mut pa = Panel::new("(a) excess temperature (2.21)", "Kn (ours)", "Delta T").log_x();
        let mut pb = Panel::new(
            "(b) centreline curvature (2.22)",
            "Kn (ours)",
            "T''(0) [g/W]",
        )
        .log_x();
        for &e in &p.e_n {
            let ours = |f| curve(e, "", f).on_our_axis("Kn").plain();
            pa = pa.with(curve_series(format!("e_n = {e}"), &ours(dt)));
            pb = pb.with(curve_series(format!("e_n = {e}"), &ours(t2)));
        }
        let stats: Vec<_> = r.all().into_iter().map(|x| &x.s).collect();
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![pa, pb]))
            .assume(shape_assumption())
            .assume(format!(
                "Kn sweep: the Table 2.1 widths {} with N scaled to L/d = {} (nu_av = 0.01 kept), beta_w = {}; features \
                 are located on Table 2.1's Kn (rule 1; its e_n = 0.99 column for e_n = 0.99), the figure uses our Kn. \
                 The curves meet at the largest Kn sampled, which must lie within a factor {ORDER_ONE} of 1.",
                c.widths_note(), c.length, p.beta_w
            ))
            .assume(steady_state_note(&stats)))
    }
}
