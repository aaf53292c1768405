//! The settings every chapter-2 run shares ([`ChannelCommon`], read from the profile's
//! `shared: { "channel": (...) }` block) and [`channel_run`], the one constructor of channel
//! runs: every stage asking for the same (W, N, beta_w, e_n, L) builds an identical
//! [`RunConfig`], so the pipeline computes it once.

use anyhow::{bail, Context, Result};

use super::ChRun;
use serde::{Deserialize, Serialize};

use crate::analysis::channel::{table_row, ChannelStats, TABLE_LENGTH};
use crate::analysis::curve::CurvePt;
use crate::analysis::{key, Curve, Estimate, Keyed, RunSet};
use crate::pipeline::Profile;
use crate::scenes::{CollisionModel, Init, ObserveConfig, RunConfig, RunLength, SceneConfig};
/// Settings shared by every chapter-2 run at a profile: the profile's `shared` block
/// `"channel"`. Stages add only their own sweep lists.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChannelCommon {
    /// Channel length L/d of the runs (the thesis: 500). Particle numbers given at L/d = 500
    /// are scaled by L/500 so that nu_av (2.8) is kept.
    pub length: f64,
    /// The Table 2.1 widths W/d run at this profile (the Kn sweeps).
    pub table_widths: Vec<f64>,
    /// Gravity along +x.
    pub g: f64,
    /// Wall normal restitution e_w of (2.6) (the thesis: 1).
    pub e_w: f64,
    /// TC-rule time t_c (the thesis: 1e-9).
    pub tc: f64,
    /// Minimum transient, collisions per particle.
    pub transient_cpp: f64,
    /// Extend the transient until E(t) has a plateau.
    pub detect_plateau: bool,
    /// Longest transient, collisions per particle.
    pub max_transient_cpp: f64,
    /// Sampling window, collisions per particle.
    pub sample_cpp: f64,
    /// Snapshot spacing, collisions per particle.
    pub snapshot_every_cpp: f64,
    /// Batches for batch-means errors.
    pub batches: usize,
    /// Bin width for W/d >= `narrow_below` (Table 2.1: 4d).
    pub bin_width_wide: f64,
    /// Bin width below (Table 2.1: 1.2d).
    pub bin_width_narrow: f64,
    /// Width below which the narrow bins are used (Table 2.1: between 23.56 and 62.83).
    pub narrow_below: f64,
    /// Widths with their own transient: wide channels relax over ~(W/lambda)^2 collisions per
    /// particle, so one transient for every width either wastes the narrow runs or leaves the
    /// wide ones unsteady. A width listed here may also join only some Kn sweeps.
    #[serde(default)]
    pub wide: Vec<WideWidth>,
}

/// One width with its own transient ([`ChannelCommon::wide`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WideWidth {
    /// Channel width W/d. Every run at this width gets the transient below, whichever stage
    /// asks for it (Kn sweeps and profile runs alike).
    pub width: f64,
    /// The (beta_w, e_n) Kn sweeps that add this width beside `table_widths` (it must then be
    /// a Table 2.1 width, run with its N); empty: only the transient is set.
    #[serde(default)]
    pub sweeps: Vec<(f64, f64)>,
    /// Minimum transient, collisions per particle.
    pub transient_cpp: f64,
    /// Longest transient, collisions per particle.
    pub max_transient_cpp: f64,
}

/// A chapter-2 stage's parameters: its own profile block `own` plus the profile's shared
/// [`ChannelCommon`], filled in by the stage's `with_shared` through [`Ch2::load`].
#[derive(Clone, Debug, Deserialize)]
#[serde(transparent)]
pub struct Ch2<P> {
    /// The stage's own block.
    pub own: P,
    #[serde(skip)]
    common: Option<ChannelCommon>,
}

impl<P> Ch2<P> {
    /// Attach the profile's `shared.channel` block.
    pub fn load(self, profile: &Profile) -> Result<Self> {
        let common: ChannelCommon = profile.shared("channel")?;
        common.validate()?;
        Ok(Ch2 {
            own: self.own,
            common: Some(common),
        })
    }

    /// The shared settings (filled in by [`Ch2::load`]).
    pub fn common(&self) -> &ChannelCommon {
        self.common
            .as_ref()
            .expect("Ch2::common before Ch2::load: the stage's with_shared must call load")
    }
}

impl ChannelCommon {
    /// The run length at width W/d: the shared one, with the transient of a
    /// [`ChannelCommon::wide`] entry for that width.
    pub fn run_length_at(&self, width: f64) -> RunLength {
        let base = self.run_length();
        match self.wide_entry(width) {
            Some(w) => RunLength {
                transient_cpp: w.transient_cpp,
                max_transient_cpp: w.max_transient_cpp,
                ..base
            },
            None => base,
        }
    }

    fn wide_entry(&self, width: f64) -> Option<&WideWidth> {
        self.wide
            .iter()
            .find(|w| (w.width - width).abs() <= 1e-9 * width.abs())
    }

    /// Check the `wide` entries: positive, ordered transients; sweep widths from Table 2.1 and
    /// not already in `table_widths` (the run would be planned twice); no width twice.
    pub fn validate(&self) -> Result<()> {
        for (i, w) in self.wide.iter().enumerate() {
            let at = format!("channel.wide[{i}] (width {})", w.width);
            if !(w.transient_cpp > 0.0 && w.max_transient_cpp >= w.transient_cpp) {
                bail!(
                    "{at}: needs 0 < transient_cpp <= max_transient_cpp, got {} and {}",
                    w.transient_cpp,
                    w.max_transient_cpp
                );
            }
            if self.wide[..i].iter().any(|o| o.width == w.width) {
                bail!("{at}: the width is listed twice");
            }
            if !w.sweeps.is_empty() {
                if table_row(w.width).is_none() {
                    bail!("{at}: a width joining Kn sweeps must be a width of Table 2.1");
                }
                if self.table_widths.contains(&w.width) {
                    bail!("{at}: already in table_widths, so every sweep runs it; leave its sweeps empty");
                }
            }
        }
        Ok(())
    }

    /// The shared chapter-2 run length (for every width without a [`ChannelCommon::wide`]
    /// entry).
    pub fn run_length(&self) -> RunLength {
        RunLength {
            transient_cpp: self.transient_cpp,
            detect_plateau: self.detect_plateau,
            max_transient_cpp: self.max_transient_cpp,
            sample_cpp: self.sample_cpp,
            snapshot_every_cpp: self.snapshot_every_cpp,
            batches: self.batches,
        }
    }

    /// Particles for a run of length `length` from a count given at L/d = 500:
    /// round(N_500 L / 500), so nu_av (2.8) is unchanged.
    pub fn scaled_n(&self, n_500: usize, length: f64) -> usize {
        ((n_500 as f64 * length / TABLE_LENGTH).round() as usize).max(1)
    }

    /// Bins across W: floor(W / w) with w = 4d for W/d >= `narrow_below`, 1.2d below. Floor,
    /// not round, reproduces 7 of the 8 bin counts of Table 2.1 (all but the misprinted 325).
    pub fn bins(&self, width: f64) -> usize {
        let w = if width >= self.narrow_below {
            self.bin_width_wide
        } else {
            self.bin_width_narrow
        };
        ((width / w).floor() as usize).max(1)
    }

    /// The Table 2.1 (W/d, N at L/d = 500) pairs run at this profile.
    pub fn table_pairs(&self) -> Result<Vec<(f64, usize)>> {
        self.table_widths
            .iter()
            .map(|&w| {
                table_row(w)
                    .map(|r| (r.width, r.n))
                    .with_context(|| format!("table_widths: {w} is not a width of Table 2.1"))
            })
            .collect()
    }

    /// The (W/d, N at L/d = 500) pairs of the Kn sweep at (beta_w, e_n): `table_widths`, then
    /// the [`ChannelCommon::wide`] widths that join this sweep.
    pub fn sweep_pairs(&self, beta_w: f64, e_n: f64) -> Result<Vec<(f64, usize)>> {
        self.validate()?;
        let mut pairs = self.table_pairs()?;
        for w in &self.wide {
            if w.sweeps.contains(&(beta_w, e_n)) {
                let r = table_row(w.width).with_context(|| {
                    format!("channel.wide: {} is not a width of Table 2.1", w.width)
                })?;
                pairs.push((r.width, r.n));
            }
        }
        Ok(pairs)
    }

    /// For Assumptions: the widths of the Kn sweeps, naming the sweeps that add a wide width
    /// and the transients of the wide widths.
    pub fn widths_note(&self) -> String {
        let mut s = format!("{:?}", self.table_widths);
        for w in &self.wide {
            if !w.sweeps.is_empty() {
                let cells: Vec<String> = w
                    .sweeps
                    .iter()
                    .map(|(b, e)| format!("({b}, {e})"))
                    .collect();
                s += &format!(", and {} for (beta_w, e_n) = {}", w.width, cells.join(", "));
            }
        }
        for w in &self.wide {
            s += &format!(
                "; W/d = {} has a transient of {} to {} collisions per particle",
                w.width, w.transient_cpp, w.max_transient_cpp
            );
        }
        s
    }

    /// The Kn sweep at (beta_w, e_n): one [`channel_run`] per width of
    /// [`ChannelCommon::sweep_pairs`].
    pub fn table_sweep(&self, beta_w: f64, e_n: f64) -> Result<Vec<RunConfig>> {
        Ok(self
            .sweep_pairs(beta_w, e_n)?
            .into_iter()
            .map(|(w, n)| channel_run(self, w, n, beta_w, e_n))
            .collect())
    }

    /// One [`ChannelCommon::table_sweep`] per (beta_w, e_n), concatenated in order.
    pub fn table_sweeps(
        &self,
        cells: impl IntoIterator<Item = (f64, f64)>,
    ) -> Result<Vec<RunConfig>> {
        let mut runs = Vec::new();
        for (beta_w, e_n) in cells {
            runs.extend(self.table_sweep(beta_w, e_n)?);
        }
        Ok(runs)
    }

    /// The Kn sweep at (beta_w, e_n) as keyed runs `beta_w, e_n, W` (one per width of
    /// [`ChannelCommon::sweep_pairs`]).
    pub fn kn_sweep(&self, beta_w: f64, e_n: f64) -> Result<RunSet> {
        let mut set = RunSet::new();
        for (w, n) in self.sweep_pairs(beta_w, e_n)? {
            set.push(
                key!(beta_w = beta_w, e_n = e_n, W = w),
                channel_run(self, w, n, beta_w, e_n),
            );
        }
        Ok(set)
    }

    /// One [`ChannelCommon::kn_sweep`] per (beta_w, e_n).
    pub fn kn_sweeps(&self, cells: impl IntoIterator<Item = (f64, f64)>) -> Result<RunSet> {
        let mut set = RunSet::new();
        for (b, e) in cells {
            set.extend(self.kn_sweep(b, e)?);
        }
        Ok(set)
    }

    /// Keyed runs `beta_w, e_n, W` at (beta_w, e_n), one [`channel_run`] per width of `widths`
    /// (Table 2.1 widths, with their N).
    pub fn width_sweep(&self, beta_w: f64, e_n: f64, widths: &[f64]) -> Result<RunSet> {
        let mut set = RunSet::new();
        for &w in widths {
            let r =
                table_row(w).with_context(|| format!("widths: {w} is not a width of Table 2.1"))?;
            set.push(
                key!(beta_w = beta_w, e_n = e_n, W = w),
                channel_run(self, w, r.n, beta_w, e_n),
            );
        }
        Ok(set)
    }

    /// For each beta_w in turn, one [`channel_run`] per width of `widths` (Table 2.1 widths,
    /// with their N), at `e_n`.
    pub fn width_runs(&self, beta_w: &[f64], widths: &[f64], e_n: f64) -> Result<Vec<RunConfig>> {
        let mut runs = Vec::new();
        for &b in beta_w {
            for &w in widths {
                let r = table_row(w)
                    .with_context(|| format!("widths: {w} is not a width of Table 2.1"))?;
                runs.push(channel_run(self, w, r.n, b, e_n));
            }
        }
        Ok(runs)
    }
}

/// Profile runs at one (W/d, N_500) for several e_n (the profile block of `fig2_10` panel (b),
/// `fig2_11` panel (a) and `fig2_13`, which share these runs).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Set {
    /// Channel width W/d.
    pub width: f64,
    /// Particle number at L/d = 500 (scaled to the profile's L).
    pub n: usize,
    /// Restitution coefficients.
    pub e_n: Vec<f64>,
}

impl Set {
    /// Runs of the set, one per e_n, in order.
    pub fn configs(&self, c: &ChannelCommon, beta_w: f64) -> Vec<RunConfig> {
        self.e_n
            .iter()
            .map(|&e| channel_run(c, self.width, self.n, beta_w, e))
            .collect()
    }

    /// The same runs keyed `beta_w, e_n, W`.
    pub fn runs(&self, c: &ChannelCommon, beta_w: f64) -> RunSet {
        let mut set = RunSet::new();
        for &e in &self.e_n {
            set.push(
                key!(beta_w = beta_w, e_n = e, W = self.width),
                channel_run(c, self.width, self.n, beta_w, e),
            );
        }
        set
    }
}

/// One panel of a [`Panels`] block: a restitution coefficient and its (W/d, N at L/d = 500)
/// runs.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelRuns {
    /// Normal restitution coefficient.
    pub e_n: f64,
    /// (W/d, N at L/d = 500) pairs; N is scaled to the profile's channel length.
    pub runs: Vec<(f64, usize)>,
}

/// One of the thesis's systems: (W/d, N at L/d = 500, the thesis's Kn).
pub type System = (f64, usize, f64);

/// Profile runs at one wall roughness, per e_n a few (W/d, N_500) systems (the profile block
/// of `fig2_14` and `fig2_20`, which share these runs).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Panels {
    /// Wall roughness (the thesis: 0).
    pub beta_w: f64,
    /// Panel (a) e_n = 1 and panel (b) e_n = 0.99, each with two widths.
    pub panels: Vec<PanelRuns>,
}

impl Panels {
    /// Every panel's runs keyed `beta_w, e_n, W`; the thesis's e_n are required.
    pub fn runs(&self, c: &ChannelCommon) -> RunSet {
        let mut set = RunSet::new();
        for pan in &self.panels {
            for &(w, n) in &pan.runs {
                let k = key!(beta_w = self.beta_w, e_n = pan.e_n, W = w);
                set.push(k, channel_run(c, w, n, self.beta_w, pan.e_n));
            }
        }
        Self::THESIS
            .iter()
            .fold(set, |s, (e, _)| s.require(key!(e_n = *e)))
    }

    /// The runs of the panel at `e_n`, lower Kn first (the wider channel: nu_av is common to
    /// a panel's runs); an error unless there are at least two.
    pub fn panel<'a, 'b>(r: &Keyed<'a, ChRun<'b>>, e_n: f64) -> Result<Vec<&'a ChRun<'b>>> {
        let mut runs = r.select(&key!(e_n = e_n)).all();
        runs.sort_by(|a, b| b.s.width.total_cmp(&a.s.width));
        if runs.len() < 2 {
            bail!("the panel at e_n = {e_n} needs at least two widths");
        }
        Ok(runs)
    }

    /// The thesis's systems of Figs. 2.14 and 2.20: per e_n, (W/d, N at L/d = 500, Kn).
    pub const THESIS: [(f64, [System; 2]); 2] = [
        (1.0, [(1178.09, 7500, 0.012), (235.61, 1500, 0.11)]),
        (0.99, [(1570.79, 10000, 0.011), (235.61, 1500, 0.12)]),
    ];

    /// For Assumptions: the runs at this profile against the thesis's systems, saying whether
    /// they are the thesis's.
    pub fn versus_thesis(&self, length: f64) -> String {
        let pan = |p: &PanelRuns| format!("e_n = {}: {:?}", p.e_n, p.runs);
        let ours = self.panels.iter().map(pan).collect::<Vec<_>>().join("; ");
        let same = self.panels.len() == 2
            && Self::THESIS.iter().zip(&self.panels).all(|((e, t), p)| {
                *e == p.e_n
                    && p.runs.len() == 2
                    && t.iter().zip(&p.runs).all(|(a, b)| (a.0, a.1) == *b)
            });
        let thesis = Self::THESIS
            .iter()
            .map(|(e, t)| {
                let sys = t.map(|(w, n, kn)| format!("({w}, {n}) at Kn = {kn}"));
                format!("e_n = {e}: {}", sys.join(", "))
            })
            .collect::<Vec<_>>()
            .join("; ");
        let verdict = if same {
            "the thesis's systems".to_string()
        } else {
            format!("NOT the thesis's systems ({thesis}): the lower- and higher-Kn runs here stand in for the thesis's, at other Kn")
        };
        format!("Runs (W/d, N_500), N scaled to L/d = {length}: {ours}; these are {verdict}. Within a panel the wider channel is the lower Kn (nu_av is common, so Kn ~ 1/W).")
    }
}

/// The curve `name` against e_n of (run, value) pairs (one run per e_n, e.g. a [`Set`]); a
/// point is steady when its run reached the E(t) plateau.
pub fn e_n_curve<'a>(
    name: &str,
    points: impl IntoIterator<Item = (&'a ChannelStats, Estimate)>,
) -> Curve {
    let mut c = Curve::new(name, "e_n");
    for (s, y) in points {
        c.push(CurvePt {
            x: s.e_n,
            ours: None,
            y,
            unsteady: (!s.plateau_reached).then(|| s.label()),
            at: format!("e_n = {}", s.e_n),
        });
    }
    c
}

/// One channel of an e_n sweep (sec. 2.5.3-2.5.5: Fig. 2.17's L/d = 294.5, W/d = 400,
/// N = 1500), a profile block shared by `fig2_17`, `fig2_18` and `fig2_19`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// Channel length L/d.
    pub length: f64,
    /// Channel width W/d.
    pub width: f64,
    /// Particles (exact, not scaled).
    pub n: usize,
    /// Restitution coefficients.
    pub e_n: Vec<f64>,
}

impl Sweep {
    /// Mean area fraction (2.8).
    pub fn nu_av(&self) -> f64 {
        std::f64::consts::PI * self.n as f64 / (4.0 * self.length * self.width)
    }

    /// Whether this is the channel the thesis runs for (L/d, W/d, N) = `thesis`.
    pub fn is(&self, thesis: (f64, f64, usize)) -> bool {
        (self.length - thesis.0).abs() < 1e-9
            && (self.width - thesis.1).abs() < 1e-9
            && self.n == thesis.2
    }
}

/// Own block of `fig2_17` and `fig2_19` (whose e_n are a subset of `fig2_17`'s, so their runs
/// are shared).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepBlock {
    /// Wall roughness (the thesis: 0).
    pub beta_w: f64,
    /// The channel and its e_n values.
    pub sweep: Sweep,
    /// Density-spectrum grid (n_x, n_y), the same in `fig2_17`, `fig2_18` and `fig2_19` so
    /// identical channels give one run.
    pub spectrum: (usize, usize),
}

impl ChannelCommon {
    /// The runs of an e_n sweep at beta_w, keyed `beta_w, L, W, N, e_n`, with the density
    /// spectrum on an n_x x n_y grid.
    pub fn en_sweep(&self, sw: &Sweep, beta_w: f64, spectrum: (usize, usize)) -> RunSet {
        let mut set = RunSet::new();
        for &e in &sw.e_n {
            let mut cfg = channel_run_exact(self, sw.length, sw.width, sw.n, beta_w, e);
            cfg.observe.spectrum = Some(spectrum);
            // The particles at the end of the sampling window: Fig. 2.19's snapshots.
            cfg.observe.frames = Some(1);
            let key = key!(
                beta_w = beta_w,
                L = sw.length,
                W = sw.width,
                N = sw.n,
                e_n = e
            );
            set.push(key, cfg);
        }
        set
    }
}

/// The chapter-2 run at (W/d, N_500, beta_w, e_n) with the profile's length: N = round(N_500
/// L / 500) particles ([`ChannelCommon::scaled_n`]). Use this (never a hand-built config) so
/// that stages sharing a run share its cache entry.
pub fn channel_run(
    common: &ChannelCommon,
    width: f64,
    n_500: usize,
    beta_w: f64,
    e_n: f64,
) -> RunConfig {
    channel_run_scaled(common, common.length, width, n_500, beta_w, e_n)
}

/// As [`channel_run`] at another channel length L (e.g. the L-independence check of
/// Fig. 2.7); N is still scaled from its L/d = 500 value.
pub fn channel_run_scaled(
    common: &ChannelCommon,
    length: f64,
    width: f64,
    n_500: usize,
    beta_w: f64,
    e_n: f64,
) -> RunConfig {
    let n = common.scaled_n(n_500, length);
    channel_run_exact(common, length, width, n, beta_w, e_n)
}

/// A channel run with exactly `n` particles in a channel of length `length` (for runs the
/// thesis specifies at their own L, e.g. Fig. 2.17's L/d = 294.5). The spectrum is off; a
/// stage needing it sets `observe.spectrum` on the result (a different run).
pub fn channel_run_exact(
    common: &ChannelCommon,
    length: f64,
    width: f64,
    n: usize,
    beta_w: f64,
    e_n: f64,
) -> RunConfig {
    RunConfig {
        scene: SceneConfig::Channel2d {
            n,
            width,
            length,
            beta_w,
            e_w: common.e_w,
            g: common.g,
        },
        model: CollisionModel {
            e_n,
            tc: common.tc,
            dr_tol: None,
            init: Init::Random,
        },
        length: common.run_length_at(width),
        observe: ObserveConfig {
            series: true,
            channel_bins: Some(common.bins(width)),
            ..Default::default()
        },
        replica: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::channel::TABLE2_1;

    fn common() -> ChannelCommon {
        ChannelCommon {
            length: 100.0,
            table_widths: vec![62.83, 15.71],
            g: 1.0,
            e_w: 1.0,
            tc: 1e-9,
            transient_cpp: 100.0,
            detect_plateau: true,
            max_transient_cpp: 200.0,
            sample_cpp: 100.0,
            snapshot_every_cpp: 5.0,
            batches: 10,
            bin_width_wide: 4.0,
            bin_width_narrow: 1.2,
            narrow_below: 60.0,
            wide: vec![],
        }
    }

    #[test]
    fn bin_rule_reproduces_table_2_1_except_the_misprint() {
        let c = common();
        for r in TABLE2_1 {
            if r.width == 942.48 {
                assert_eq!(c.bins(r.width), 235);
            } else {
                assert_eq!(c.bins(r.width), r.bins, "W/d = {}", r.width);
            }
        }
    }

    #[test]
    fn scaled_runs_keep_nu_av_and_identical_requests_give_identical_configs() {
        let c = common();
        let a = channel_run(&c, 62.83, 400, -0.95, 0.9999);
        let b = channel_run(&c, 62.83, 400, -0.95, 0.9999);
        assert_eq!(a, b);
        assert_eq!(a.scene.n(), 80);
        assert!((a.scene.nu_av() - 0.01).abs() < 1e-4);
        a.validate().unwrap();
        let sweep = c.table_sweep(0.0, 1.0).unwrap();
        assert_eq!(sweep.len(), 2);
        assert_eq!(sweep[1], channel_run(&c, 15.71, 100, 0.0, 1.0));
        let mut bad = c.clone();
        bad.table_widths = vec![100.0];
        assert!(bad.table_pairs().is_err());
    }

    #[test]
    fn a_wide_width_joins_only_its_sweeps_and_has_its_own_transient_everywhere() {
        let mut c = common();
        c.wide = vec![WideWidth {
            width: 1413.71,
            sweeps: vec![(-0.95, 0.9999)],
            transient_cpp: 3000.0,
            max_transient_cpp: 9000.0,
        }];
        let smooth = c.sweep_pairs(-0.95, 0.9999).unwrap();
        assert_eq!(smooth, vec![(62.83, 400), (15.71, 100), (1413.71, 9000)]);
        assert_eq!(c.sweep_pairs(0.0, 0.9999).unwrap().len(), 2);
        let wide = channel_run(&c, 1413.71, 9000, 0.0, 1.0);
        assert_eq!(wide.length.transient_cpp, 3000.0);
        assert_eq!(wide.length.max_transient_cpp, 9000.0);
        assert_eq!(channel_run(&c, 62.83, 400, 0.0, 1.0).length, c.run_length());

        let mut twice = c.clone();
        twice.table_widths.push(1413.71);
        let err = twice.sweep_pairs(-0.95, 0.9999).unwrap_err().to_string();
        assert!(
            err.contains("channel.wide[0]") && err.contains("table_widths"),
            "{err}"
        );
        let mut not_table = c.clone();
        not_table.wide[0].width = 1178.09;
        let err = not_table
            .sweep_pairs(-0.95, 0.9999)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("not a width of Table 2.1") || err.contains("must be a width"),
            "{err}"
        );
        let mut backwards = c;
        backwards.wide[0].max_transient_cpp = 100.0;
        assert!(backwards.validate().is_err());
    }
}
