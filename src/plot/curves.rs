//! Curves and profiles with error bars as plot series.

use super::{Series, Style};
use crate::analysis::trend::{sorted, Pt};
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
