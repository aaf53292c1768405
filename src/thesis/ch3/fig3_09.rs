//! Fig. 3.9: the radial density of the three Minguito & Meerson states of Fig. 3.8 ((a)
//! nu_av = 0.018, (b) 0.34, (c) 0.094), judged against the states by the profile numbers of
//! [`super::states`]: the outer tenth's area fraction against [`NU_DENSE`], the outer fifth
//! against the inner fifth.

use anyhow::Result;

use super::runs::{MmCommon, STATE_NAMES};
use super::states::{against, unsteady, INNER_FIFTH, NU_DENSE, OUTER_FIFTH, OUTER_TENTH};
use super::{Annulus, K_SIGMA};
use crate::analysis::curve::sign;
use crate::analysis::radial;
use crate::analysis::{key, Claim, ClaimSpec, Estimate, Keyed, RunSet};
use crate::pipeline::{Run, StageOutput};
use crate::plot::curves::profile_series;
use crate::plot::{Figure, Panel, Series};

/// The `fig3_09` stage.
pub struct Fig3_09;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C3.3",
    statement: "radial density profiles consistent with the three states (homogeneous; clusters near the outer wall; dense annular state)",
}];

impl Annulus for Fig3_09 {
    type Own = ();
    const ID: &'static str = "fig3_09";
    const TITLE: &'static str = "Fig. 3.9: radial density of the three Minguito & Meerson states";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &MmCommon, _: &()) -> Result<RunSet> {
        c.state_runs(None)
    }

    fn analyse(&self, c: &MmCommon, _: &(), r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut panels = Vec::new();
        let mut metrics = Vec::new();
        for name in STATE_NAMES {
            let case = c.state(name)?;
            let run = r.one(&key!(state = name))?;
            let label = c.label(case);
            let gate = unsteady(run, &label);
            let s = radial::analyse(&run.config, &run.result)?;
            let tenth = Estimate::from(s.band_nu(OUTER_TENTH.0, OUTER_TENTH.1));
            let contrast = Estimate::from(s.band_contrast(OUTER_FIFTH, INNER_FIFTH));
            let outer = "nu in the outer tenth of the gap";
            let rise =
                || sign("nu(outer fifth) - nu(inner fifth)", contrast, true, K_SIGMA).gated(&gate);
            claim = match name {
                "a" => claim.part(
                    format!("(a) {label}: homogeneous, nowhere dense"),
                    against(outer, tenth, NU_DENSE, false, K_SIGMA, &gate),
                ),
                "b" => claim.part(
                    format!("(b) {label}: denser towards the outer wall"),
                    rise(),
                ),
                _ => claim
                    .part(
                        format!("(c) {label}: dense at the outer wall"),
                        against(outer, tenth, NU_DENSE, true, K_SIGMA, &gate),
                    )
                    .part(
                        format!("(c) {label}: denser towards the outer wall"),
                        rise(),
                    ),
            };
            let x0 = s.profiles.r.first().copied().unwrap_or(0.0);
            let x1 = s.profiles.r.last().copied().unwrap_or(1.0);
            panels.push(
                Panel::new(format!("({name}) {label}"), "r / d_w", "nu(r)")
                    .with(profile_series(
                        "simulation (± s.e.)",
                        &s.profiles.r,
                        &s.profiles.nu,
                    ))
                    .with(Series::line("nu_av", [(x0, s.nu_av), (x1, s.nu_av)])),
            );
            metrics.push(serde_json::json!({
                "state": name,
                "nu_av": s.nu_av,
                "outer_tenth": tenth,
                "outer_minus_inner_fifth": contrast,
                "nu_profile": s.profiles.nu,
            }));
        }
        Ok(StageOutput::new(&metrics)?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume(format!(
                "A profile is consistent with its state when: (a) homogeneous: the outer tenth of the gap below nu = {NU_DENSE} (nowhere dense); (b) clusters near the outer wall: the outer fifth denser than the inner fifth; (c) dense annulus: the outer tenth above nu = {NU_DENSE} and the outer fifth denser than the inner. Band averages and their differences are batch means of the per-batch band value (thresholds fixed in src/thesis/ch3/states.rs before any run). Same runs as fig3_08; radial bins {} d wide.",
                c.bin_width
            )))
    }
}
