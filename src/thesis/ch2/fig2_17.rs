//! Fig. 2.17 (sec. 2.5.3): temperature profiles for e_n from 1 down to 0.2 in a channel of
//! W/d = 400, L/d = 294.5, N = 1500 (nu_av = 0.01), beta_w = 0; the excess temperature
//! Delta T (2.21) and the centreline temperature T_0 against e_n; and the Tij & Santos (2004)
//! O(g^2) prediction at the measured Fr_0 (a labelled reconstruction,
//! [`crate::theory::tij_santos`]). The runs are shared with `fig2_18` and `fig2_19`.

use anyhow::Result;

use super::channel::{
    en_curve, needs_seeds, steady_state_note, without_seeded, ChannelCommon, Dir, SweepBlock,
    SEEDED_E_N,
};
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::temperature::{shape_assumption, tij_santos_assumption, Shaped};
use crate::analysis::{key, Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::curves::curve_series;
use crate::plot::{Figure, Panel, Series, Style};
use crate::theory::tij_santos::ratio_on_maxwell_lambda;

/// The `fig2_17` stage.
pub struct Fig2_17;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.17",
    statement: "Delta T rises monotonically as e_n falls (theory: falls until e_n ~ 0.4-0.5); T_0 falls ~ (1 - e_n^2)",
}];

impl Channel for Fig2_17 {
    type Own = SweepBlock;
    const ID: &'static str = "fig2_17";
    const TITLE: &'static str = "Temperature profiles, Delta T and T_0 against e_n (W/d = 400, nu_av = 0.01), with Tij & Santos (2004)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &SweepBlock) -> Result<RunSet> {
        Ok(c.en_sweep(&p.sweep, p.beta_w, p.spectrum))
    }

    fn analyse(
        &self,
        _: &ChannelCommon,
        p: &SweepBlock,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let shaped = r.derive(|_, x| Shaped::of(&x.s))?;
        let sh = shaped.keyed();
        let dt = en_curve("Delta T", sh.all(), |x| x.sh.delta_t);
        let t0 = en_curve("T_0", sh.all(), |x| x.sh.t0);
        let seeded = &r.one(&key!(e_n = SEEDED_E_N))?.s;
        let judged = |c: &crate::analysis::Curve, dir: Dir| {
            needs_seeds(
                c.monotonic(dir, K_SIGMA),
                Some(without_seeded(c).monotonic(dir, K_SIGMA)),
                seeded,
            )
        };
        let claim = Claim::new(&CLAIMS[0])
            .part("Delta T rises as e_n falls", judged(&dt, Dir::Decreasing))
            .part("T_0 falls as e_n falls", judged(&t0, Dir::Increasing));

        let mut pa = Panel::new("(a) temperature profiles", "y / W", "T(y) / T_0");
        for x in sh.all() {
            let pts =
                x.s.profiles
                    .y
                    .iter()
                    .zip(&x.s.profiles.t)
                    .filter(|(_, m)| m.mean.is_finite());
            let pts = pts.map(|(&y, m)| (y, m.mean / x.sh.t0.value, None));
            pa = pa.with(Series::new(format!("e_n = {}", x.s.e_n), Style::Line, pts));
        }
        let theory = sh.all().into_iter().map(|x| {
            (
                x.s.e_n,
                ratio_on_maxwell_lambda(x.s.e_n, 2) * x.sh.fr0.value.powi(2),
                None,
            )
        });
        let pb = Panel::new("(b) excess temperature (2.21)", "e_n", "Delta T")
            .with(curve_series("simulation", &dt.plain()))
            .with(Series::new(
                "Tij & Santos reconstruction (d = 2) at measured Fr_0",
                Style::LinePoints,
                theory,
            ));
        let pc = Panel::new("(c) centreline temperature", "e_n", "T_0 / (g W)")
            .log_y()
            .with(curve_series("simulation", &t0.plain()));
        let sw = &p.sweep;
        let stats: Vec<_> = r.all().into_iter().map(|x| &x.s).collect();
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![pa, pb, pc]))
            .assume(shape_assumption())
            .assume(tij_santos_assumption())
            .assume(format!(
                "Channel L/d = {}, W/d = {}, N = {} (nu_av = {:.4}), beta_w = {}; e_n = {:?}. The theory's trend (its minimum in \
                 e_n) is the theory's, not a simulation claim, and is not judged here. T_0 ~ (1 - e_n^2) is read as 'T_0 falls \
                 as dissipation grows' (a literal proportionality would vanish at e_n = 1).",
                sw.length, sw.width, sw.n, sw.nu_av(), p.beta_w, sw.e_n
            ))
            .assume(steady_state_note(&stats)))
    }
}
