//! The particle snapshots of chapter 4, drawn as discs at their positions: the cluster stages
//! at d_w = 75, omega_i = 0.1 (Figs. 4.3-4.5 at nu_av = 0.05, e_n = 0.6, 0.99, 1; Figs. 4.10,
//! 4.11 at nu_av = 0.1, e_n = 0.6, 1), from the grid runs' frames, each with its cluster
//! measures over time; and the nu_av = 0.4 snapshots beside the centre-of-mass series (Figs.
//! 4.18, 4.20, 4.22, 4.24), from those runs' frames.
//!
//! `fig4_03` owns claim C4.4, judged by the numbers of [`super::clusters`] on all five cluster
//! figures' runs, the dissipative ones over independent seeds.

use std::f64::consts::PI;

use anyhow::{Context, Result};

use super::clusters::{
    cv, frame_measures, BREAK_CV, CLUSTERED_SHARE, SMALL_SHARE, STRETCH_CV, UNIFORM,
};
use super::runs::{unsteady, Case, TcCommon, DISSIPATIVE, ELASTIC, MILD, WIDE};
use super::{Couette, Ident, K_SIGMA};
use crate::analysis::clusters::{over_frames, CONTACT, MIN_CLUSTER};
use crate::analysis::curve::beyond;
use crate::analysis::{fmt_sig, Claim, ClaimSpec, Estimate, Keyed, RunSet, Test};
use crate::pipeline::{Run, StageOutput};
use crate::plot::curves::annulus_snapshot;
use crate::plot::{Figure, Panel, Series, Style};
use crate::scenes::SceneConfig;

/// Where a figure's frames come from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// A grid run at density index `nu`, e_n index `e`, d_w = 75, the snapshot omega_i.
    Grid { nu: usize, e: usize },
    /// A centre-of-mass run at e_n index `e`, the lowest (`high = false`) or highest omega_i
    /// of the centre-of-mass runs.
    Cm { e: usize, high: bool },
}

/// One snapshot figure.
pub struct Snapshots {
    ident: Ident,
    source: Source,
}

const fn grid(id: &'static str, title: &'static str, nu: usize, e: usize, owns: bool) -> Snapshots {
    Snapshots {
        ident: Ident { id, title, owns },
        source: Source::Grid { nu, e },
    }
}

const fn cm(id: &'static str, title: &'static str, e: usize, high: bool) -> Snapshots {
    Snapshots {
        ident: Ident {
            id,
            title,
            owns: false,
        },
        source: Source::Cm { e, high },
    }
}

pub const FIG4_03: Snapshots = grid(
    "fig4_03",
    "Fig. 4.3: cluster stages, nu_av = 0.05, e_n = 0.6, d_w = 75, omega_i = 0.1",
    0,
    DISSIPATIVE,
    true,
);
pub const FIG4_04: Snapshots = grid(
    "fig4_04",
    "Fig. 4.4: snapshots, nu_av = 0.05, e_n = 0.99, d_w = 75, omega_i = 0.1",
    0,
    MILD,
    false,
);
pub const FIG4_05: Snapshots = grid(
    "fig4_05",
    "Fig. 4.5: snapshots, nu_av = 0.05, e_n = 1, d_w = 75, omega_i = 0.1",
    0,
    ELASTIC,
    false,
);
pub const FIG4_10: Snapshots = grid(
    "fig4_10",
    "Fig. 4.10: cluster stages, nu_av = 0.1, e_n = 0.6, d_w = 75, omega_i = 0.1",
    1,
    DISSIPATIVE,
    false,
);
pub const FIG4_11: Snapshots = grid(
    "fig4_11",
    "Fig. 4.11: snapshots, nu_av = 0.1, e_n = 1, d_w = 75, omega_i = 0.1",
    1,
    ELASTIC,
    false,
);
pub const FIG4_18: Snapshots = cm(
    "fig4_18",
    "Fig. 4.18: snapshots, nu_av = 0.4, e_n = 0.6, omega_i = 0.1 (gas + solid)",
    DISSIPATIVE,
    false,
);
pub const FIG4_20: Snapshots = cm(
    "fig4_20",
    "Fig. 4.20: snapshots, nu_av = 0.4, e_n = 0.6, omega_i = 1",
    DISSIPATIVE,
    true,
);
pub const FIG4_22: Snapshots = cm(
    "fig4_22",
    "Fig. 4.22: snapshots, nu_av = 0.4, e_n = 0.99, omega_i = 0.1",
    MILD,
    false,
);
pub const FIG4_24: Snapshots = cm(
    "fig4_24",
    "Fig. 4.24: snapshots, nu_av = 0.4, e_n = 0.99, omega_i = 1",
    MILD,
    true,
);

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C4.4",
    statement: "e_n = 0.6 forms a cluster that compresses, breaks and stretches; e_n = 0.99 and 1 stay homogeneous (d_w = 75, omega_i = 0.1, nu_av = 0.05 and 0.1)",
}];

/// At most this many frames drawn per figure (the thesis shows four).
const DRAWN: usize = 4;

impl Snapshots {
    fn case(&self, c: &TcCommon) -> (Case, bool) {
        match self.source {
            Source::Grid { nu, e } => (c.case(nu, WIDE, c.e_n[e], c.snapshot_omega), false),
            Source::Cm { e, high } => {
                let w = if high {
                    c.cm.omega[c.cm.omega.len() - 1]
                } else {
                    c.cm.omega[0]
                };
                (c.case(2, WIDE, c.e_n[e], w), true)
            }
        }
    }

    /// The cluster runs of C4.4: (case, dissipative) for each density, seeds of e_n = 0.6.
    fn cluster_cases(c: &TcCommon) -> Vec<(Case, bool)> {
        let mut out = Vec::new();
        for nu in [0, 1] {
            for seed in 0..c.seeds.max(1) {
                let mut k = c.case(nu, WIDE, c.e_n[DISSIPATIVE], c.snapshot_omega);
                k.seed = seed;
                out.push((k, true));
            }
            let calm: &[usize] = if nu == 0 {
                &[MILD, ELASTIC]
            } else {
                &[ELASTIC]
            };
            for &e in calm {
                out.push((c.case(nu, WIDE, c.e_n[e], c.snapshot_omega), false));
            }
        }
        out
    }

    fn claim(c: &TcCommon, r: &Keyed<'_, Run>) -> Result<Claim> {
        let mut claim = Claim::new(&CLAIMS[0]);
        for nu in [0, 1] {
            let (mut share, mut stretch, mut brk) = (vec![], vec![], vec![]);
            for (case, dissipative) in Self::cluster_cases(c) {
                if case.nu != nu {
                    continue;
                }
                let run = c.get(r, &case)?;
                let m = frame_measures(run)?;
                let label = c.label(&case);
                if dissipative {
                    share.push(m.iter().map(|x| x.largest_share).sum::<f64>() / m.len() as f64);
                    stretch.push(cv(&m, |x| x.angular_extent));
                    brk.push(cv(&m, |x| x.largest_share));
                    continue;
                }
                let gate = unsteady(run, &label);
                let var = over_frames(&m, |x| x.angular_variance);
                let big = over_frames(&m, |x| x.largest_share);
                claim = claim.part(
                    format!("{label}: homogeneous"),
                    Test::every(
                        format!("angular density variance below {UNIFORM} and largest cluster below {SMALL_SHARE} of N, means over frames, each beyond K sigma"),
                        vec![
                            ("angular variance".into(), None, below("angular density variance", var, UNIFORM).gated(&gate)),
                            ("largest cluster".into(), None, below("largest cluster / N", big, SMALL_SHARE).gated(&gate)),
                        ],
                    ),
                );
            }
            let label = c.label(&c.case(nu, WIDE, c.e_n[DISSIPATIVE], c.snapshot_omega));
            let seeds = |v: &[f64]| Estimate::from_samples(v);
            claim = claim
                .part(
                    format!("{label}: forms a cluster"),
                    above(
                        "largest cluster / N (mean over frames, over seeds)",
                        seeds(&share),
                        CLUSTERED_SHARE,
                    ),
                )
                .part(
                    format!("{label}: the cluster compresses and stretches"),
                    above(
                        "c.o.v. over time of the largest cluster's angular extent (over seeds)",
                        seeds(&stretch),
                        STRETCH_CV,
                    ),
                )
                .part(
                    format!("{label}: the cluster breaks"),
                    above(
                        "c.o.v. over time of the largest cluster's share of N (over seeds)",
                        seeds(&brk),
                        BREAK_CV,
                    ),
                );
        }
        Ok(claim)
    }
}

/// "`what` above `thr`", with the threshold in the headline (not only in the criterion).
fn above(what: &str, e: Estimate, thr: f64) -> Test {
    beyond(what, e, thr, true, K_SIGMA)
}

/// "`what` below `thr`", as [`above`].
fn below(what: &str, e: Estimate, thr: f64) -> Test {
    beyond(what, e, thr, false, K_SIGMA)
}

impl Couette for Snapshots {
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn ident(&self) -> &Ident {
        &self.ident
    }

    fn runs(&self, c: &TcCommon) -> Result<RunSet> {
        let mut set = RunSet::new();
        let (case, is_cm) = self.case(c);
        let (k, cfg) = if is_cm { c.cm_run(&case) } else { c.run(&case) };
        set.push(k, cfg);
        if self.ident.owns {
            for (case, _) in Self::cluster_cases(c) {
                if case != self.case(c).0 {
                    let (k, cfg) = c.run(&case);
                    set.push(k, cfg);
                }
            }
        }
        Ok(set)
    }

    fn analyse(&self, c: &TcCommon, r: &Keyed<'_, Run>) -> Result<StageOutput> {
        let (case, is_cm) = self.case(c);
        let key = if is_cm {
            c.cm_run(&case).0
        } else {
            c.run(&case).0
        };
        let run = r.one(&key)?;
        let SceneConfig::Annulus2d { r_in, r_out, .. } = run.config.scene else {
            anyhow::bail!("not an annulus2d run");
        };
        let frames = run
            .result
            .frames
            .as_ref()
            .context("run has no particle frames")?;
        let nf = frames.positions.len();
        let shown: Vec<usize> = (0..DRAWN.min(nf))
            .map(|j| (j + 1) * nf / DRAWN.min(nf) - 1)
            .collect();
        let letters = ["a", "b", "c", "d"];
        let mut panels: Vec<Panel> = shown
            .iter()
            .zip(letters)
            .map(|(&k, l)| {
                annulus_snapshot(
                    format!("({l}) t = {}", fmt_sig(frames.t[k], 4)),
                    frames,
                    k,
                    r_in,
                    r_out,
                )
            })
            .collect();
        let m = frame_measures(run)?;
        let line = |name: &str, f: &dyn Fn(usize) -> f64| {
            Series::new(
                name,
                Style::LinePoints,
                (0..m.len()).map(|k| (frames.cpp[k], f(k), None)),
            )
        };
        panels.push(
            Panel::new(
                "(e) cluster measures over time",
                "collisions per particle",
                "value",
            )
            .with(line("largest cluster / N", &|k| m[k].largest_share))
            .with(line("angular extent / 2 pi", &|k| {
                m[k].angular_extent / (2.0 * PI)
            }))
            .with(line("radial extent / d_w", &|k| {
                m[k].radial_extent / (r_out - r_in)
            }))
            .with(line("angular density variance", &|k| m[k].angular_variance))
            .with(line("clusters / 10", &|k| m[k].clusters as f64 / 10.0)),
        );
        let metrics = serde_json::json!({
            "case": c.label(&case),
            "frames": nf,
            "measures": m,
        });
        let mut out = StageOutput::new(&metrics)?.figure(Figure::new(panels)).assume(format!(
            "{}; particles drawn as discs at the frames' positions (frames at equal spacing in the {}; the thesis's snapshot times are not reproducible from its text, so the last frame of each quarter is drawn). Cluster measures fixed before the runs: clusters are disks with centres closer than {CONTACT} d, at least {MIN_CLUSTER} disks; angular variance on 4 rings x 16 sectors, Poisson part removed.",
            c.label(&case),
            if is_cm { "centre-of-mass run from the initial state" } else { "sampling window" }
        ));
        if self.ident.owns {
            out = out.verdict(Self::claim(c, r)?.verdict()).assume(format!(
                "C4.4's numbers (src/thesis/ch4/clusters.rs): forms a cluster = largest cluster above {CLUSTERED_SHARE} of N; compresses and stretches = coefficient of variation over the frames of its angular extent above {STRETCH_CV}; breaks = that of its share of N above {BREAK_CV}; homogeneous = angular variance below {UNIFORM} and largest cluster below {SMALL_SHARE} of N. The e_n = 0.6 values are means over {} independent seeds with the standard error of that mean (the state is not steady), the others means over {} frames.",
                c.seeds.max(1), c.frames
            ));
        }
        Ok(out)
    }
}
