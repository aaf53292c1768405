//! Stage `fig2_19`: spatial structure at e_n = 0.9 and 0.2 in the `fig2_17` channel
//! (W/d = 400, L/d = 294.5, N = 1500, beta_w = 0) from the power spectrum (2.27)-(2.28) of
//! the coarse-grained density, averaged over the sampling snapshots (thesis Fig. 2.19,
//! sec. 2.5.5).
//!
//! The engine stores no particle snapshots, so the thesis's snapshot panels (a, b) are
//! replaced by the density profile nu(y) and by cuts of the spectrum along k_y (k_x = 0) and
//! along k_x (k_y = 0, 1); panels (c, d) are the spectra as heatmaps of log10 P over the
//! non-negative quadrant, as in the thesis.
//!
//! Errors: the engine accumulates the spectrum over the whole window, not per batch. A
//! Gaussian-fluctuating Fourier mode has |X|^2 exponentially distributed (relative standard
//! deviation 1) per independent sample; counting one independent sample per batch (snapshots
//! within a batch taken as fully correlated, the conservative end), the standard error of
//! each averaged P(k) is P(k)/sqrt(batches). Modes with a steady mean part (the (0, k_y)
//! plug modes) fluctuate less, so this overstates their errors.

use anyhow::{bail, Context, Result};
use serde::Serialize;

use super::channel::{self, profile_series, Ch2, ChannelStats};
use super::fig2_17::Own;
use super::sweep::relative;
use super::{Chapter2, K_SIGMA};
use crate::analysis::temperature::rnd;
use crate::observe::spectrum::ranked_peaks;
use crate::pipeline::Run;
use crate::plot::{Figure, Heatmap, Panel, Series, Style};
use crate::scenes::RunConfig;
use crate::thesis::{ClaimSpec, Estimate, Outcome, Part, StageOutput, Verdict};

/// Modes (k_x, k_y) per axis shown in the cuts and heatmaps (0..=PLOT_K).
const PLOT_K: usize = 8;
/// Strongest modes reported per run.
const PEAKS: usize = 8;
/// (1, 0) and (1, 1) count as sub-dominant peaks when among this many strongest modes.
const SUB_DOMINANT_RANK: usize = 5;

/// The `fig2_19` stage.
pub struct Fig2_19;

/// Snapshot-averaged spectrum of one run with the batch-count error model.
struct Spectrum {
    nx: usize,
    ny: usize,
    mean: Vec<f64>,
    rel_err: f64,
}

impl Spectrum {
    fn of(run: &Run) -> Result<Self> {
        let s = run
            .result
            .spectrum
            .as_ref()
            .context("run has no density spectrum (observe.spectrum unset)")?;
        if s.snapshots == 0 {
            bail!("density spectrum has no snapshots");
        }
        let mean = s.power.iter().map(|p| p / s.snapshots as f64).collect();
        Ok(Spectrum {
            nx: s.nx,
            ny: s.ny,
            mean,
            rel_err: 1.0 / (run.config.length.batches as f64).sqrt(),
        })
    }

    fn at(&self, kx: usize, ky: usize) -> Estimate {
        let p = self.mean[kx * self.ny + ky];
        Estimate::new(p, p * self.rel_err)
    }

    fn peaks(&self) -> Vec<(usize, usize, f64)> {
        ranked_peaks(&self.mean, self.nx, self.ny, usize::MAX)
    }

    fn rank(&self, mode: (usize, usize)) -> usize {
        self.peaks()
            .iter()
            .position(|&(kx, ky, _)| (kx, ky) == mode)
            .map_or(usize::MAX, |i| i + 1)
    }

    /// The strongest mode not in `skip`.
    fn best_except(&self, skip: &[(usize, usize)]) -> Option<(usize, usize, Estimate)> {
        self.peaks()
            .into_iter()
            .find(|&(kx, ky, _)| !skip.contains(&(kx, ky)))
            .map(|(kx, ky, _)| (kx, ky, self.at(kx, ky)))
    }
}

#[derive(Serialize)]
struct Peak {
    k: (usize, usize),
    p: Estimate,
}

#[derive(Serialize)]
struct RunMetrics {
    e_n: f64,
    peaks: Vec<Peak>,
}

#[derive(Serialize)]
struct Metrics {
    runs: Vec<RunMetrics>,
}

fn fmt_peaks(sp: &Spectrum, count: usize) -> String {
    sp.peaks()
        .iter()
        .take(count)
        .map(|&(kx, ky, _)| format!("({kx},{ky}) {}", sp.at(kx, ky)))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Chapter2 for Fig2_19 {
    type Own = Own;
    const ID: &'static str = "fig2_19";
    const TITLE: &'static str = "Density power spectra at e_n = 0.9 and 0.2: plug versus slug/clump (W/d = 400, nu_av = 0.01)";
    const CLAIMS: &'static [ClaimSpec] = &[ClaimSpec {
        id: "C2.19",
        statement: "e_n = 0.9 dominant peak (k_x, k_y) = (0, 1) (plug); e_n = 0.2 adds (0, 2) and sub-dominant (1, 0), (1, 1) (slug/clump)",
    }];

    fn runs(&self, p: &Ch2<Own>) -> Result<Vec<RunConfig>> {
        Ok(p.own.runs(p.common()))
    }

    fn analyse(&self, p: &Ch2<Own>, runs: &[&Run]) -> Result<StageOutput> {
        let e_n = &p.own.sweep.e_n;
        let find = |target: f64| -> Result<(Spectrum, ChannelStats)> {
            let i = e_n
                .iter()
                .position(|&e| (e - target).abs() < 1e-12)
                .with_context(|| format!("fig2_19 needs e_n = {target} in its sweep"))?;
            Ok((Spectrum::of(runs[i])?, channel::analyse(runs[i])?))
        };
        let (plug, plug_stats) = find(0.9)?;
        let (slug, slug_stats) = find(0.2)?;

        // (1) e_n = 0.9: (0, 1) strongest, beyond the runner-up.
        let part_plug = match plug.best_except(&[(0, 1)]) {
            Some((_, _, second)) => plug.at(0, 1).minus(second).sign_part(true, K_SIGMA),
            None => Part::new(Outcome::Inconclusive),
        };
        // (2) e_n = 0.2: (0, 1) and (0, 2) the two strongest, the weaker beyond the third.
        let weaker = if slug.at(0, 1).value < slug.at(0, 2).value {
            slug.at(0, 1)
        } else {
            slug.at(0, 2)
        };
        let part_lateral = match slug.best_except(&[(0, 1), (0, 2)]) {
            Some((_, _, third)) => weaker.minus(third).sign_part(true, K_SIGMA),
            None => Part::new(Outcome::Inconclusive),
        };
        // (3) e_n = 0.2: (1, 0) and (1, 1) among the strongest few and grown from e_n = 0.9.
        let fifth = slug
            .peaks()
            .get(SUB_DOMINANT_RANK - 1)
            .map(|&(kx, ky, _)| slug.at(kx, ky));
        let mut parts_axial = Vec::new();
        for mode in [(1, 0), (1, 1)] {
            let grown = slug.at(mode.0, mode.1).minus(plug.at(mode.0, mode.1));
            parts_axial.push(grown.sign_part(true, K_SIGMA));
            parts_axial.push(if slug.rank(mode) <= SUB_DOMINANT_RANK {
                Part::new(Outcome::Reproduced)
            } else {
                match fifth {
                    Some(f) => slug.at(mode.0, mode.1).minus(f).sign_part(true, K_SIGMA),
                    None => Part::new(Outcome::Inconclusive),
                }
            });
        }
        let part_axial = Part::all_of(parts_axial);
        let (o_plug, o_lateral, o_axial) =
            (part_plug.outcome, part_lateral.outcome, part_axial.outcome);
        let outcome = Part::all_of([part_plug, part_lateral, part_axial]);
        let head = slug.at(1, 0).ratio(plug.at(1, 0));

        let metrics = Metrics {
            runs: [(0.9, &plug), (0.2, &slug)]
                .iter()
                .map(|(e, sp)| RunMetrics {
                    e_n: *e,
                    peaks: sp
                        .peaks()
                        .iter()
                        .take(PEAKS)
                        .map(|&(kx, ky, _)| Peak {
                            k: (kx, ky),
                            p: rnd(sp.at(kx, ky)),
                        })
                        .collect(),
                })
                .collect(),
        };

        let nu_scaled = |s: &ChannelStats| relative(&s.profiles.nu, s.nu_av);
        let pa = Panel::new(
            "(a) density profiles (replace snapshots)",
            "y / W",
            "nu(y) / nu_av",
        )
        .with(profile_series(
            "e_n = 0.9",
            &plug_stats.profiles.y,
            &nu_scaled(&plug_stats),
        ))
        .with(profile_series(
            "e_n = 0.2",
            &slug_stats.profiles.y,
            &nu_scaled(&slug_stats),
        ));
        let cut = |sp: &Spectrum, f: &dyn Fn(usize) -> (usize, usize)| {
            (1..=PLOT_K.min(sp.nx / 2).min(sp.ny / 2))
                .map(|k| {
                    let (kx, ky) = f(k);
                    let e = sp.at(kx, ky);
                    (k as f64, e.value, Some(e.stderr))
                })
                .collect::<Vec<_>>()
        };
        let pb = Panel::new("(b) lateral modes P(0, k_y)", "k_y", "P")
            .log_y()
            .with(Series::new(
                "e_n = 0.9",
                Style::LinePoints,
                cut(&plug, &|k| (0, k)),
            ))
            .with(Series::new(
                "e_n = 0.2",
                Style::LinePoints,
                cut(&slug, &|k| (0, k)),
            ));
        let pc = Panel::new("(c) axial modes P(k_x, 0), P(k_x, 1)", "k_x", "P")
            .log_y()
            .with(Series::new(
                "e_n = 0.9, k_y = 0",
                Style::LinePoints,
                cut(&plug, &|k| (k, 0)),
            ))
            .with(Series::new(
                "e_n = 0.2, k_y = 0",
                Style::LinePoints,
                cut(&slug, &|k| (k, 0)),
            ))
            .with(Series::new(
                "e_n = 0.9, k_y = 1",
                Style::LinePoints,
                cut(&plug, &|k| (k, 1)),
            ))
            .with(Series::new(
                "e_n = 0.2, k_y = 1",
                Style::LinePoints,
                cut(&slug, &|k| (k, 1)),
            ));
        let heat = |title: &str, sp: &Spectrum| {
            let kmax = PLOT_K.min(sp.nx / 2).min(sp.ny / 2);
            let m = kmax + 1;
            let values = (0..m)
                .flat_map(|kx| (0..m).map(move |ky| (kx, ky)))
                .map(|(kx, ky)| {
                    if (kx, ky) == (0, 0) {
                        f64::NAN
                    } else {
                        sp.mean[kx * sp.ny + ky].max(1e-300).log10()
                    }
                })
                .collect();
            Panel::new(title, "k_x", "k_y").heatmap(Heatmap {
                label: "log10 P(k_x, k_y)".into(),
                x_range: (-0.5, kmax as f64 + 0.5),
                y_range: (-0.5, kmax as f64 + 0.5),
                nx: m,
                ny: m,
                values,
            })
        };
        let pd = heat("(d) spectrum, e_n = 0.9", &plug);
        let pe = heat("(e) spectrum, e_n = 0.2", &slug);
        let (nx, ny) = p.own.spectrum;
        Ok(StageOutput::new(&metrics)?
            .verdict(
                Verdict::of_part("C2.19", outcome, "P(1,0) at e_n = 0.2 over P(1,0) at e_n = 0.9", head)
                    .thesis("e_n = 0.9: dominant (0, 1); e_n = 0.2: dominant (0, 1) and (0, 2), sub-dominant (1, 0) and (1, 1)")
                    .criterion(format!(
                        "all of, each difference beyond {K_SIGMA} sigma: (1) e_n = 0.9: P(0,1) above every other mode [{o_plug}]; \
                         (2) e_n = 0.2: (0,1) and (0,2) the two strongest, the weaker above the third mode [{o_lateral}]; \
                         (3) e_n = 0.2: P(1,0) and P(1,1) each above their e_n = 0.9 values and among the {SUB_DOMINANT_RANK} strongest \
                         (if ranked lower, above the {SUB_DOMINANT_RANK}th mode) [{o_axial}]"
                    ))
                    .detail(format!(
                        "strongest modes e_n = 0.9: {}; e_n = 0.2: {}",
                        fmt_peaks(&plug, PEAKS),
                        fmt_peaks(&slug, PEAKS)
                    )),
            )
            .figure(Figure::new(vec![pa, pb, pc, pd, pe]))
            .assume(format!(
                "Spectrum on an {nx} x {ny} grid over L x W (the thesis does not give its mesh), mean density removed, averaged over \
                 all sampling snapshots; modes in the non-negative quadrant 0 <= k <= n/2 ((k_x, -k_y) not folded in). Error model: \
                 relative standard error 1/sqrt(batches) per mode (module documentation; conservative for modes with a steady part)."
            ))
            .assume(
                "Particle snapshots are not stored by the engine: panels (a) (density profile nu(y)/nu_av) and (b, c) (spectrum cuts) \
                 replace the thesis's snapshot pictures; (d, e) are the spectra as heatmaps.",
            )
            .assume(format!(
                "Runs: fig2_17's channel (L/d = {}, W/d = {}, N = {}) at e_n = {:?}, shared with fig2_17 and fig2_18.",
                p.own.sweep.length, p.own.sweep.width, p.own.sweep.n, e_n
            ))
            .assume(channel::steady_state_note(&[&plug_stats, &slug_stats])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_and_runner_up_come_from_the_quadrant_peaks() {
        // 4 x 4 grid: P(0,1) = 5, P(1,0) = 3, P(1,1) = 1, rest 0; 25 batches -> 20 % errors.
        let mut mean = vec![0.0; 16];
        mean[1] = 5.0;
        mean[4] = 3.0;
        mean[5] = 1.0;
        let sp = Spectrum {
            nx: 4,
            ny: 4,
            mean,
            rel_err: 0.2,
        };
        assert_eq!(sp.rank((0, 1)), 1);
        assert_eq!(sp.rank((1, 1)), 3);
        let (kx, ky, p) = sp.best_except(&[(0, 1)]).unwrap();
        assert_eq!((kx, ky), (1, 0));
        assert!((p.value - 3.0).abs() < 1e-12 && (p.stderr - 0.6).abs() < 1e-12);
        // 5 - 3 = 2 against sqrt(1^2 + 0.6^2) = 1.17: resolved at 1 sigma, not at 2.
        assert_eq!(
            sp.at(0, 1).minus(p).sign_test(true, K_SIGMA),
            Outcome::Inconclusive
        );
    }
}
