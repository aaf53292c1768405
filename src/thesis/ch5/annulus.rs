//! The quadrant with 90-degree rotating seams against the full annulus on one case: the
//! project's checks Q1 (elastic, `fig5_07`, at paper) and Q2 (inelastic, `fig5_26`, the
//! assumption every inelastic stage makes at quick). Both ask the same three things of the
//! two runs, with tolerances fixed here before either was run.

use super::{radial_series, vortex_panel, Case, K_SIGMA};
use crate::analysis::curve::matches;
use crate::analysis::cylinder::{Field, Quantity};
use crate::analysis::exact::same_count;
use crate::analysis::{Claim, ClaimSpec, Estimate, Needs};
use crate::plot::Panel;

/// Relative agreement asked of the full annulus's vortex strength with the quadrant's: it is
/// read off one profile, so a quarter is the scale of a real difference.
pub const ANNULUS_TOLERANCE: f64 = 0.25;

/// Relative agreement asked of the mean temperature: it sums over every particle, so 5 %
/// (the drift a steady E(t) may show over its window) is the scale of a real difference.
pub const TEMPERATURE_TOLERANCE: f64 = 0.05;

/// The check's criteria, for the stage's Assumptions.
pub fn criteria() -> String {
    format!(
        "the same vortex count (each bounded exactly), the vortex strength (revised 2026-12-23 after review, rule 6: the debiased leading-mode amplitude of V_r(z), in place of Delta V_r) within {ANNULUS_TOLERANCE} and the mean temperature within {TEMPERATURE_TOLERANCE} (relative, beyond {K_SIGMA} sigma)"
    )
}

/// Mean temperature over every bin of a field.
fn mean_temperature(f: &Field) -> Estimate {
    f.band(Quantity::T, 0.0, 1.0)
}

/// `a / b - 1` with first-order errors.
fn relative_change(a: Estimate, b: Estimate) -> Estimate {
    let r = a.ratio(b);
    Estimate::new(r.value - 1.0, r.stderr)
}

/// The claim `spec` judged on one case run on the quadrant and on the full annulus, the
/// panels that show both, and a sentence of what the full annulus changes.
pub fn agreement(
    spec: &'static ClaimSpec,
    quadrant: &Case<'_>,
    full: &Case<'_>,
) -> (Claim, Vec<Panel>, String) {
    let ends = quadrant.spec.ends;
    let vq = quadrant.field.vortices(ends, K_SIGMA);
    let vf = full.field.vortices(ends, K_SIGMA);
    let dq = quadrant.field.strength(ends, None).amplitude;
    let df = full.field.strength(ends, None).amplitude;
    let (oq, of) = (
        quadrant.field.axial_contrast(Quantity::Vr).delta,
        full.field.axial_contrast(Quantity::Vr).delta,
    );
    let (tq, tf) = (
        mean_temperature(&quadrant.field),
        mean_temperature(&full.field),
    );
    let mut unsteady = quadrant.unsteady();
    unsteady.extend(full.unsteady());

    let count = same_count(
        "The vortex counts of the quadrant and the full annulus agree, each bounded exactly (see C5.4 for how vortices are counted).",
        format!("annulus count (quadrant {})", vq.range()),
        vf.bounds(),
        vq.bounds(),
    )
    .needs(Needs::Other("longer runs: a count not bounded exactly".into()))
    .gated(&unsteady);
    let strength = matches(
        "vortex strength (annulus) / vortex strength (quadrant) - 1 (rule 6's debiased leading-mode amplitude of V_r(z))",
        relative_change(df, dq),
        0.0,
        ANNULUS_TOLERANCE,
        K_SIGMA,
    )
    .gated(&unsteady);
    let temperature = matches(
        "mean T (annulus) / mean T (quadrant) - 1",
        relative_change(tf, tq),
        0.0,
        TEMPERATURE_TOLERANCE,
        K_SIGMA,
    )
    .gated(&unsteady);
    let claim = Claim::new(spec)
        .part("same vortex count", count)
        .part("same vortex strength", strength)
        .part("same mean temperature", temperature);

    let label = quadrant.spec.label();
    let panels = vec![
        vortex_panel(
            &format!("quadrant, {label}: {} vortices", vq.range()),
            &quadrant.field,
        ),
        vortex_panel(
            &format!("full annulus, {label}: {} vortices", vf.range()),
            &full.field,
        ),
        Panel::new(
            format!("T(r), quadrant and full annulus, {label}"),
            "(r - R_i)/d_w",
            Quantity::T.label(),
        )
        .with(radial_series("quadrant", &quadrant.field, Quantity::T))
        .with(radial_series("full annulus", &full.field, Quantity::T)),
    ];
    let changes = format!(
        "What the full annulus changes at {label}, omega_i = {}: vortex count {} (quadrant {}), vortex strength {df} (quadrant {dq}), Delta V_r {of} (quadrant {oq}), mean T {tf} (quadrant {tq}).",
        quadrant.spec.omega,
        vf.range(),
        vq.range(),
    );
    (claim, panels, changes)
}
