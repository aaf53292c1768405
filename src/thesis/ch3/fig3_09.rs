//! Fig. 3.9: the radial density of the three Minguito & Meerson states of Fig. 3.8 ((a)
//! nu_av = 0.018, (b) 0.34, (c) 0.094), judged against the states by the profile numbers of
//! [`super::states`]: the outer tenth's area fraction against [`NU_DENSE`], the outer fifth
//! against the inner fifth.

use anyhow::Result;

use super::runs::{MmCommon, STATE_NAMES};
use super::states::{
    against, ring_width, unsteady, INNER_FIFTH, NU_DENSE, NU_RING, OUTER_FIFTH, OUTER_TENTH,
};
use super::{Annulus, K_SIGMA};
use crate::analysis::curve::sign;
use crate::analysis::radial;
use crate::analysis::readings::judged_under;
use crate::analysis::{key, Claim, ClaimSpec, Estimate, Keyed, RunSet, Test};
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
                _ => {
                    let r_out = s.r_out;
                    let w = ring_width(case.n, r_out);
                    let ring = Estimate::from(s.band_nu(1.0 - w / (r_out - s.r_in), 1.0));
                    let dense = against(
                        &format!(
                            "nu over the outer ring of {} d (the wall bin kept)",
                            crate::analysis::fmt_sig(w, 3)
                        ),
                        ring,
                        NU_RING / 2.0,
                        true,
                        K_SIGMA,
                        &gate,
                    );
                    let annular = Test::every(
                        "every part of the dense annular state holds",
                        vec![
                            ("dense at the outer wall".to_string(), None, dense),
                            ("denser towards the outer wall".to_string(), None, rise()),
                        ],
                    );
                    claim.part(
                        format!("(c) {label}: the profile of Fig. 3.7(c)'s state"),
                        judged_under(vec![
                            (
                                "A (text, lines 858-860: N = 6320 is the dense annular state)".to_string(),
                                annular,
                            ),
                            (
                                "B (caption, line 856: N = 6320 is the broken-symmetry state, denser towards the outer wall)".to_string(),
                                rise(),
                            ),
                        ]),
                    )
                }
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
                "A profile is consistent with its state when: (a) homogeneous: the outer tenth of the gap below nu = {NU_DENSE} (nowhere dense); (b) clusters near the outer wall: the outer fifth denser than the inner fifth; (c) under reading A (text order, lines 858-860) the dense annulus: nu over the outer ring of width w = N (pi/4) / (nu_ring 2 pi R_o) (the ring that would hold all N disks at nu_ring = {NU_RING}, 8.6 d for N = 6320) above nu_ring / 2 = {}, the wall bin kept (a wall value), and the outer fifth denser than the inner; under reading B (Fig. 3.7's caption, line 856: the N = 6320 panel is a broken-symmetry state) the outer fifth denser than the inner only; inconclusive (thesis ambiguous) where they disagree (rule 12). Revised 2026-12-23 after review; from thesis lines 856-860: the outer tenth (11 d) against {NU_DENSE} could not be met by N = 6320 disks even all at the outer wall; ring and threshold fixed before the run was looked at. Band averages and their differences are batch means of the per-batch band value (thresholds fixed in src/thesis/ch3/states.rs before any run). Same runs as fig3_08; radial bins {} d wide.",
                NU_RING / 2.0,
                c.bin_width
            )))
    }
}
