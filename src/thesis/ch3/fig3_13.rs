//! Fig. 3.13: the axial variation of the radial velocity V_r(z) in the Hirshfeld & Rapaport
//! (1998) geometry (R_i = 50, R_o = 75, L = 100, nu_av = 0.26, e_n = 1, quadrant, omega_i =
//! 0.1). C3.6: V_r(z) is periodic in z and the vortices come in an even number.

use anyhow::Result;

use crate::analysis::centres::periodic;
use crate::analysis::cylinder::Quantity;
use crate::analysis::exact::Bounded;
use crate::analysis::{Claim, ClaimSpec, Keyed, Needs, Outcome, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::{Figure, Panel};
use crate::thesis::ch5::{
    axial_series, case, cylinder_stage, ends_name, Common, NoOwn, HR_NOT_RUN, K_SIGMA,
};

/// The `fig3_13` stage.
pub struct Fig3_13;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C3.6",
    statement: "Hirshfeld & Rapaport geometry (L = 100, nu_av = 0.26, e_n = 1): V_r(z) is periodic in z, with an even number of toroidal vortices",
}];

cylinder_stage!(
    Fig3_13,
    "fig3_13",
    "Fig. 3.13: V_r(z), validation against Hirshfeld & Rapaport (1998)",
    &CLAIMS,
    NoOwn
);

impl Fig3_13 {
    fn plan(&self, c: &Common, _: &NoOwn) -> Result<RunSet> {
        if !c.run_hr {
            return Ok(RunSet::new());
        }
        Ok(RunSet::new().with(c.hr_spec().key(), c.hr_config()))
    }

    fn judge(&self, c: &Common, _: &NoOwn, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        if !c.run_hr {
            let not_run = || {
                Test::new(Outcome::Inconclusive, HR_NOT_RUN).needs(Needs::Other(
                    "the paper profile's Hirshfeld & Rapaport run".into(),
                ))
            };
            let claim = Claim::new(&CLAIMS[0])
                .part("V_r(z) periodic in z", not_run())
                .part("an even number of vortices", not_run());
            return Ok(StageOutput::new(&())?
                .verdict(claim.verdict())
                .assume(HR_NOT_RUN));
        }
        let s = c.hr_spec();
        let x = case(runs, &s)?;
        let v = x.field.vortices(s.ends, K_SIGMA);
        let dz = x.field.length / x.field.nz as f64;
        let amp = x.field.axial_contrast(Quantity::Vr).delta.scale(0.5);
        let claim = Claim::new(&CLAIMS[0])
            .part(
                "V_r(z) periodic in z",
                periodic(
                    Bounded {
                        count: v.count,
                        max: v.max_count,
                    },
                    &v.crossings,
                    dz,
                )
                .gated(&x.unsteady()),
            )
            .part(
                "an even number of vortices",
                v.even_test().gated(&x.unsteady()),
            );
        let panel = Panel::new(
            format!("(b) V_r(z): {} vortices, amplitude {}", v.range(), amp),
            "z",
            "V_r",
        )
        .with(axial_series(
            "present simulation (± s.e.)",
            &x.field,
            Quantity::Vr,
        ));
        let h = &c.hr;
        Ok(StageOutput::new(&(v.count, v.max_count, amp))?
            .verdict(claim.verdict())
            .figure(Figure::new(vec![panel]))
            .assume(format!(
                "R_i = {}, R_o = {}, L = {}, nu_av = {} by (3.2) ({} spheres in the quadrant), e_n = 1, omega_i = {}, thermal radial walls at T_w = {}, {} x {} (r, z) bins. The thesis gives both nu_av = 0.26 and N = 125000, which (3.2) makes nu_av = 0.267 on the quadrant: nu_av is kept and N follows from it. The thesis does not state the axial ends; {} ends are run (the slip ends of Hirshfeld & Rapaport, sec. 3.2).",
                h.r_in,
                h.r_out,
                h.length,
                h.nu_av,
                super::super::ch5::particles(h.r_in, h.r_out, h.length, h.nu_av, true),
                c.omega_in,
                c.t_wall,
                h.bins.0,
                h.bins.1,
                ends_name(s.ends)
            ))
            .assume(format!(
                "The amplitude of V_r(z) is half its Delta V_r: {amp}. The thesis's panel (a) (Hirshfeld & Rapaport's own curve) is not reproduced here; the thesis itself notes its magnitude differs (soft spheres, other walls)."
            ))
            .assume(format!(
                "Blocking check of the batch means (rule 6): {}.",
                x.field.blocking.describe()
            )))
    }
}
