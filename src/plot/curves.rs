//! Curves and profiles with error bars as plot series.

use super::{Heatmap, Panel, Series, Style};
use crate::analysis::spectrum::Spectrum;
use crate::analysis::trend::{sorted, Pt};
use crate::observe::result::Frames;
use crate::observe::stats::MeanErr;

/// A curve as markers joined by lines with error bars, for figures.
pub fn curve_series(label: impl Into<String>, pts: &[Pt]) -> Series {
    Series::new(
        label,
        Style::LinePoints,
        sorted(pts)
            .iter()
            .map(|p| (p.x, p.y.value, finite_err(p.y.stderr))),
    )
}

/// A profile (value per bin against y/W) as a line with error bars.
pub fn profile_series(label: impl Into<String>, y: &[f64], v: &[MeanErr]) -> Series {
    Series::new(
        label,
        Style::LinePoints,
        y.iter()
            .zip(v)
            .filter(|(_, m)| m.mean.is_finite())
            .map(|(&y, m)| (y, m.mean, finite_err(m.stderr))),
    )
}

fn finite_err(e: f64) -> Option<f64> {
    e.is_finite().then_some(e)
}

/// A cut through a density spectrum: P at the modes `mode(k)` for k = 1 ..= `kmax` (limited to
/// the quadrant), with error bars.
pub fn spectrum_cut(
    label: impl Into<String>,
    sp: &Spectrum,
    kmax: usize,
    mode: impl Fn(usize) -> (usize, usize),
) -> Series {
    let top = kmax.min(sp.nx / 2).min(sp.ny / 2);
    Series::new(
        label,
        Style::LinePoints,
        (1..=top).map(|k| {
            let (kx, ky) = mode(k);
            let e = sp.at(kx, ky);
            (k as f64, e.value, finite_err(e.stderr))
        }),
    )
}

/// A density spectrum as a heatmap of log10 P over 0 <= k_x, k_y <= `kmax` ((0, 0) blank).
pub fn spectrum_heatmap(title: &str, sp: &Spectrum, kmax: usize) -> Panel {
    let top = kmax.min(sp.nx / 2).min(sp.ny / 2);
    let m = top + 1;
    let values = (0..m)
        .flat_map(|kx| (0..m).map(move |ky| (kx, ky)))
        .map(|(kx, ky)| {
            if (kx, ky) == (0, 0) {
                f64::NAN
            } else {
                sp.at(kx, ky).value.max(1e-300).log10()
            }
        })
        .collect();
    Panel::new(title, "k_x", "k_y").heatmap(Heatmap {
        label: "log10 P(k_x, k_y) / P_ideal".into(),
        x_range: (-0.5, top as f64 + 0.5),
        y_range: (-0.5, top as f64 + 0.5),
        nx: m,
        ny: m,
        values,
    })
}

/// A circle of radius `r` about the origin as a line.
pub fn circle(label: impl Into<String>, r: f64) -> Series {
    Series::line(
        label,
        (0..=180).map(|k| {
            let a = 2.0 * std::f64::consts::PI * k as f64 / 180.0;
            (r * a.cos(), r * a.sin())
        }),
    )
}

/// Frame `k` of an annulus run as discs of diameter 1 inside its walls at `r_in` and
/// `r_out`, the title followed by the frame's collisions per particle.
pub fn annulus_snapshot(title: String, frames: &Frames, k: usize, r_in: f64, r_out: f64) -> Panel {
    let title = format!(
        "{title}, {:.0} coll./particle",
        frames.cpp.get(k).copied().unwrap_or(f64::NAN)
    );
    Panel::new(title, "x / d", "y / d")
        .discs("", frames.xy(k), 0.5)
        .with(circle("inner wall", r_in))
        .with(circle("outer wall", r_out))
}
