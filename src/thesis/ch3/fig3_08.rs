//! Fig. 3.8: snapshots of the three states of the Minguito & Meerson annulus, e_n = 0.92,
//! R_i = 22: (a) N = 1250, Omega = 6; (b) N = 5267, Omega = 3; (c) N = 6320, Omega = 6. The
//! particles are drawn as discs at their positions in the last frame of each run; the states
//! the thesis names are decided by the cluster measures of every frame ([`super::states`]).

use std::f64::consts::PI;

use anyhow::Result;
use serde::Serialize;

use super::runs::{MmCommon, STATE_NAMES};
use super::states::{
    against, frame_measures, unsteady, ANGULAR_UNIFORM, OUTER_HALF, RING_EXTENT, SHARE_ANNULUS,
    SHARE_SMALL,
};
use super::{Annulus, K_SIGMA};
use crate::analysis::clusters::{over_frames, ClusterMeasures, CONTACT, MIN_CLUSTER};
use crate::analysis::readings::judged_under;
use crate::analysis::{key, Claim, ClaimSpec, Estimate, Keyed, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::curves::annulus_snapshot;
use crate::plot::{Figure, Panel, Series, Style};
use crate::scenes::SceneConfig;

/// Fig. 3.7's caption (thesis line 856) labels two panels "(c)": "(c) N = 6320 and Omega = 6,
/// (c) broken-symmetry state". Reading A follows the text's order (lines 858-860:
/// homogeneous, clusters near the outer wall (b), then an annular state (c)), so the N = 6320
/// run is the dense annular state and the second "(c)" names another panel ...
pub const READING_TEXT: &str = "A (text, lines 858-860: N = 6320 is the dense annular state)";
/// ... reading B takes the caption's second "(c)" as describing the N = 6320 panel: a
/// broken-symmetry state (azimuthal symmetry broken, clusters at the outer wall).
pub const READING_CAPTION: &str = "B (caption, line 856: N = 6320 is the broken-symmetry state)";

/// The `fig3_08` stage.
pub struct Fig3_08;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C3.2",
    statement: "homogeneous; clusters near the outer wall; dense annular state",
}];

/// One state's cluster measures, each a mean over the run's frames with its standard error.
#[derive(Clone, Debug, Serialize)]
struct StateMeasures {
    state: &'static str,
    n: usize,
    frames: usize,
    largest_share: Estimate,
    angular_variance: Estimate,
    angular_extent_over_2pi: Estimate,
    mean_radius: Estimate,
    radial_extent: Estimate,
    clusters: Estimate,
}

fn summarise(state: &'static str, n: usize, m: &[ClusterMeasures]) -> StateMeasures {
    StateMeasures {
        state,
        n,
        frames: m.len(),
        largest_share: over_frames(m, |x| x.largest_share),
        angular_variance: over_frames(m, |x| x.angular_variance),
        angular_extent_over_2pi: over_frames(m, |x| x.angular_extent / (2.0 * PI)),
        mean_radius: over_frames(m, |x| x.mean_radius),
        radial_extent: over_frames(m, |x| x.radial_extent),
        clusters: over_frames(m, |x| x.clusters as f64),
    }
}

/// The last frame of `run` as discs inside its walls.
fn last_snapshot(title: String, run: &Run) -> Result<Panel> {
    let SceneConfig::Annulus2d { r_in, r_out, .. } = run.config.scene else {
        anyhow::bail!("not an annulus2d run");
    };
    let frames = run
        .result
        .frames
        .as_ref()
        .ok_or_else(|| anyhow::anyhow!("annulus run has no particle frames"))?;
    let last = frames.positions.len().saturating_sub(1);
    Ok(annulus_snapshot(title, frames, last, r_in, r_out))
}

impl Annulus for Fig3_08 {
    type Own = ();
    const ID: &'static str = "fig3_08";
    const TITLE: &'static str =
        "Fig. 3.8: snapshots of the three Minguito & Meerson states (e_n = 0.92, R_i = 22)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &MmCommon, _: &()) -> Result<RunSet> {
        c.state_runs(None)
    }

    fn analyse(&self, c: &MmCommon, _: &(), r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut claim = Claim::new(&CLAIMS[0]);
        let mut summaries = Vec::new();
        let mut panels = Vec::new();
        let mut share_panel = Panel::new(
            "(d) largest cluster over time",
            "collisions per particle",
            "largest cluster / N",
        );
        let mut variance_panel = Panel::new(
            "(e) angular density variance over time",
            "collisions per particle",
            "angular variance (Poisson part removed)",
        );
        for name in STATE_NAMES {
            let case = c.state(name)?;
            let run = r.one(&key!(state = name))?;
            let label = c.label(case);
            let gate = unsteady(run, &label);
            let m = frame_measures(run)?;
            let s = summarise(name, case.n, &m);
            let cpp = &run
                .result
                .frames
                .as_ref()
                .map(|f| f.cpp.clone())
                .unwrap_or_default();
            share_panel = share_panel.with(Series::new(
                format!("({name}) {label}"),
                Style::LinePoints,
                cpp.iter().zip(&m).map(|(&t, x)| (t, x.largest_share, None)),
            ));
            variance_panel = variance_panel.with(Series::new(
                format!("({name}) {label}"),
                Style::LinePoints,
                cpp.iter()
                    .zip(&m)
                    .map(|(&t, x)| (t, x.angular_variance, None)),
            ));
            let t = |what: &str, e: Estimate, thr: f64, above: bool| {
                against(what, e, thr, above, K_SIGMA, &gate)
            };
            let var = "angular density variance";
            let share = "largest cluster's share of N";
            let radius = "largest cluster's mean radius (fraction of the gap)";
            claim = match name {
                "a" => claim
                    .part(
                        format!("(a) {label}: azimuthally uniform"),
                        t(var, s.angular_variance, ANGULAR_UNIFORM, false),
                    )
                    .part(
                        format!("(a) {label}: no large cluster"),
                        t(share, s.largest_share, SHARE_SMALL, false),
                    ),
                "b" => claim
                    .part(
                        format!("(b) {label}: azimuthal symmetry broken"),
                        t(var, s.angular_variance, ANGULAR_UNIFORM, true),
                    )
                    .part(
                        format!("(b) {label}: largest cluster near the outer wall"),
                        t(radius, s.mean_radius, OUTER_HALF, true),
                    ),
                _ => {
                    let every = |what: &str, parts: Vec<(&str, Test)>| {
                        Test::every(
                            format!("every part of {what} holds"),
                            parts
                                .into_iter()
                                .map(|(n, t)| (n.to_string(), None, t))
                                .collect(),
                        )
                    };
                    let annular = every(
                        "the dense annular state",
                        vec![
                            (
                                "most disks in one cluster",
                                t(share, s.largest_share, SHARE_ANNULUS, true),
                            ),
                            (
                                "the cluster closes around the annulus",
                                t(
                                    "largest cluster's angular extent / 2 pi",
                                    s.angular_extent_over_2pi,
                                    RING_EXTENT,
                                    true,
                                ),
                            ),
                            (
                                "at the outer wall",
                                t(radius, s.mean_radius, OUTER_HALF, true),
                            ),
                            (
                                "azimuthally uniform",
                                t(var, s.angular_variance, ANGULAR_UNIFORM, false),
                            ),
                        ],
                    );
                    let broken = every(
                        "the broken-symmetry state",
                        vec![
                            (
                                "azimuthal symmetry broken",
                                t(var, s.angular_variance, ANGULAR_UNIFORM, true),
                            ),
                            (
                                "largest cluster near the outer wall",
                                t(radius, s.mean_radius, OUTER_HALF, true),
                            ),
                        ],
                    );
                    claim.part(
                        format!("(c) {label}: the state of Fig. 3.7(c)"),
                        judged_under(vec![
                            (READING_TEXT.to_string(), annular),
                            (READING_CAPTION.to_string(), broken),
                        ]),
                    )
                }
            };
            panels.push(last_snapshot(
                format!("({name}) N = {}, Omega = {}", case.n, case.omega),
                run,
            )?);
            summaries.push(s);
        }
        panels.push(share_panel);
        panels.push(variance_panel);
        Ok(StageOutput::new(&summaries)?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume(format!(
                "The states are decided by numbers fixed before any run was looked at (src/thesis/ch3/states.rs): clusters are disks joined by centres closer than {CONTACT} d; the angular density variance is taken on a coarse polar grid of 4 rings by 16 sectors, Poisson part removed, averaged over rings by their share of N; (a) homogeneous: variance below {ANGULAR_UNIFORM}, largest cluster below {SHARE_SMALL} of N; (b) clusters near the outer wall: variance above {ANGULAR_UNIFORM}, the largest cluster's mean radius in the outer half of the gap; (c) under reading A (text order, lines 858-860) the dense annulus: largest cluster above {SHARE_ANNULUS} of N, spanning more than {RING_EXTENT} of 2 pi, in the outer half, variance below {ANGULAR_UNIFORM}; under reading B (Fig. 3.7's caption, line 856, whose second '(c)' reads 'broken-symmetry state') a broken-symmetry state: variance above {ANGULAR_UNIFORM}, the largest cluster in the outer half; where the readings disagree the part is inconclusive: thesis ambiguous (rule 12; revised 2026-12-23 after review; from thesis lines 856-860). Clusters of fewer than {MIN_CLUSTER} disks are not counted in the cluster count."
            ))
            .assume(format!(
                "Each measure is the mean over the run's {} frames (one at the end of each equal part of the sampling window) with the standard error of that mean; T_w = {}, t_c = {:e}, engine default collisions (no overlap tolerance).",
                c.frames, c.t_wall, c.tc
            )))
    }
}
