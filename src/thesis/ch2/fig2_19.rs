//! Fig. 2.19 (sec. 2.5.5): spatial structure at e_n = 0.9 and 0.2 in the `fig2_17` channel
//! (W/d = 400, L/d = 294.5, N = 1500, beta_w = 0) from the power spectrum (2.27)-(2.28) of
//! the coarse-grained density, averaged over the sampling snapshots, with the error model of
//! [`crate::analysis::spectrum`].
//!
//! Panels (a, b) are the thesis's snapshots: the particles at the end of the sampling window,
//! drawn as discs at their positions. Beside them, the density profile nu(y), cuts of the
//! spectrum along k_y (k_x = 0) and along k_x (k_y = 0, 1), and the spectra as heatmaps of
//! log10 P, as in the thesis.

use anyhow::{Context, Result};

use super::channel::{
    needs_seeds, profile_series, steady_state_note, unsteady, ChannelCommon, SweepBlock,
};
use super::sweep::relative;
use super::{ChRun, Channel, K_SIGMA};
use crate::analysis::curve::{among_top, sign};
use crate::analysis::spectrum::Spectrum;
use crate::analysis::{fmt_sig, key, Claim, ClaimSpec, Keyed, RunSet};
use crate::pipeline::StageOutput;
use crate::plot::curves::{spectrum_cut, spectrum_heatmap};
use crate::plot::{Figure, Panel};

/// Modes (k_x, k_y) per axis shown in the cuts and heatmaps (0..=PLOT_K).
const PLOT_K: usize = 8;
/// (1, 0) and (1, 1) count as sub-dominant peaks when among this many strongest modes.
const SUB_DOMINANT_RANK: usize = 5;

/// The `fig2_19` stage.
pub struct Fig2_19;

static CLAIMS: [ClaimSpec; 1] = [ClaimSpec {
    id: "C2.19",
    statement: "e_n = 0.9 dominant peak (k_x, k_y) = (0, 1) (plug); e_n = 0.2 adds (0, 2) and sub-dominant (1, 0), (1, 1) (slug/clump)",
}];

impl Channel for Fig2_19 {
    type Own = SweepBlock;
    const ID: &'static str = "fig2_19";
    const TITLE: &'static str = "Density power spectra at e_n = 0.9 and 0.2: plug versus slug/clump (W/d = 400, nu_av = 0.01)";
    const CLAIMS: &'static [ClaimSpec] = &CLAIMS;

    fn runs(&self, c: &ChannelCommon, p: &SweepBlock) -> Result<RunSet> {
        Ok(c.en_sweep(&p.sweep, p.beta_w, p.spectrum)
            .require(key!(e_n = 0.9))
            .require(key!(e_n = 0.2)))
    }

    fn analyse(
        &self,
        _: &ChannelCommon,
        p: &SweepBlock,
        r: &Keyed<'_, ChRun<'_>>,
    ) -> Result<StageOutput> {
        let (plug, slug) = (r.one(&key!(e_n = 0.9))?, r.one(&key!(e_n = 0.2))?);
        let sp = |x: &ChRun| Spectrum::of(&x.run.config, &x.run.result);
        let (p9, p2) = (sp(plug)?, sp(slug)?);
        let top = |s: &Spectrum, e: f64, m: (usize, usize), rank: usize, x: &ChRun| {
            let what = format!("P{m:?} at e_n = {e}");
            let t = among_top(&what, s.at(m.0, m.1), &s.others(m), rank, K_SIGMA);
            if std::ptr::eq(x, slug) {
                needs_seeds(t, None, &x.s)
            } else {
                t.gated(&unsteady([&x.s]))
            }
        };
        let mut claim = Claim::new(&CLAIMS[0])
            .part(
                "(0, 1) dominant at e_n = 0.9",
                top(&p9, 0.9, (0, 1), 1, plug),
            )
            .part(
                "(0, 1) among the two strongest at e_n = 0.2",
                top(&p2, 0.2, (0, 1), 2, slug),
            )
            .part(
                "(0, 2) among the two strongest at e_n = 0.2",
                top(&p2, 0.2, (0, 2), 2, slug),
            );
        for m in [(1, 0), (1, 1)] {
            let grown = p2.at(m.0, m.1).minus(p9.at(m.0, m.1));
            let what = format!("P{m:?} at e_n = 0.2 minus at e_n = 0.9");
            claim = claim
                .part(
                    format!("{m:?} sub-dominant at e_n = 0.2"),
                    top(&p2, 0.2, m, SUB_DOMINANT_RANK, slug),
                )
                .part(
                    format!("{m:?} grows from e_n = 0.9 to 0.2"),
                    needs_seeds(
                        sign(&what, grown, true, K_SIGMA).gated(&unsteady([&plug.s])),
                        None,
                        &slug.s,
                    ),
                );
        }

        let mut snaps = Vec::new();
        for (x, tag) in [(plug, 'a'), (slug, 'b')] {
            let frames = x
                .run
                .result
                .frames
                .as_ref()
                .context("fig2_19 run without frames")?;
            // The frame is the window's last snapshot; a window cut short by a growing
            // collision rate (the run is then unsteady) never reaches it.
            let Some(last) = frames.positions.len().checked_sub(1) else {
                snaps.push(Panel::new(
                    format!(
                        "({tag}) e_n = {}: no snapshot (sampling window cut short)",
                        x.s.e_n
                    ),
                    "x / d (flow, gravity along +x)",
                    "y / d",
                ));
                continue;
            };
            let title = format!(
                "({tag}) particles at t = {}, e_n = {}",
                fmt_sig(frames.t[last], 3),
                x.s.e_n
            );
            snaps.push(
                Panel::new(title, "x / d (flow, gravity along +x)", "y / d").discs(
                    "",
                    frames.xy(last),
                    0.5,
                ),
            );
        }
        let mut pa = Panel::new("(c) density profiles", "y / W", "nu(y) / nu_av");
        let mut pb = Panel::new("(d) lateral modes P(0, k_y)", "k_y", "P / P_ideal").log_y();
        let mut pc =
            Panel::new("(e) axial modes P(k_x, 0), P(k_x, 1)", "k_x", "P / P_ideal").log_y();
        let mut maps = Vec::new();
        for (x, s, tag) in [(plug, &p9, 'f'), (slug, &p2, 'g')] {
            let e = x.s.e_n;
            let nu = relative(&x.s.profiles.nu, x.s.nu_av);
            pa = pa.with(profile_series(format!("e_n = {e}"), &x.s.profiles.y, &nu));
            pb = pb.with(spectrum_cut(format!("e_n = {e}"), s, PLOT_K, |k| (0, k)));
            for ky in [0, 1] {
                pc = pc.with(spectrum_cut(
                    format!("e_n = {e}, k_y = {ky}"),
                    s,
                    PLOT_K,
                    |k| (k, ky),
                ));
            }
            maps.push(spectrum_heatmap(
                &format!("({tag}) spectrum, e_n = {e}"),
                s,
                PLOT_K,
            ));
        }
        let mut panels = snaps;
        panels.extend([pa, pb, pc]);
        panels.extend(maps);
        let (nx, ny) = p.spectrum;
        let sw = &p.sweep;
        Ok(StageOutput::new(&())?
            .verdict(claim.verdict())
            .figure(Figure::new(panels))
            .assume(format!(
                "Spectrum on an {nx} x {ny} grid over L x W (the thesis does not give its mesh), mean density removed, averaged over \
                 all sampling snapshots, in units of the ideal-gas level P_ideal = 2 N (pi/4)^2/(L W)^2 (independent \
                 positions); modes in the non-negative quadrant 0 <= k <= n/2 ((k_x, -k_y) not folded in), each compared \
                 with every other mode of the quadrant. Error model: relative standard error 1/sqrt(batches) per mode (conservative \
                 for modes with a steady part)."
            ))
            .assume(
                "Snapshots (a, b): the particles at the last sampling snapshot, one frame per run (positions stored as f32); \
                 the spectra are averaged over all sampling snapshots.",
            )
            .assume(format!(
                "Runs: fig2_17's channel (L/d = {}, W/d = {}, N = {}) at e_n = 0.9 and 0.2, shared with fig2_17 and fig2_18.",
                sw.length, sw.width, sw.n
            ))
            .assume(steady_state_note(&[&plug.s, &slug.s])))
    }
}
