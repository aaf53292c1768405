//! The numbers that decide the three states of Figs. 3.7-3.9 (claims C3.2 from the snapshots,
//! C3.3 from the radial density), fixed from the thesis's words before any run was looked at:
//!
//! * (a) "homogeneous": azimuthally uniform (angular density variance below
//!   [`ANGULAR_UNIFORM`]) with no large cluster (the largest below [`SHARE_SMALL`] of N); its
//!   radial profile nowhere dense (the outer tenth of the gap below [`NU_DENSE`]).
//! * (b) "clusters near the outer wall": the azimuthal symmetry broken (angular variance above
//!   [`ANGULAR_UNIFORM`]), the largest cluster in the outer half of the gap; its azimuthally
//!   averaged profile denser in the outer fifth of the gap than in the inner fifth.
//! * (c) "dense annular state": most disks in one cluster (above [`SHARE_ANNULUS`]) that
//!   closes around the annulus (angular extent above [`RING_EXTENT`] of 2 pi) in the outer half
//!   of the gap, azimuthally uniform; its profile dense at the outer wall (outer tenth above
//!   [`NU_DENSE`]).
//!
//! Each number is tested against its threshold at [`super::K_SIGMA`] standard errors: a frame
//! measure by the standard error of its mean over the run's frames, a profile band by batch
//! means.

use anyhow::{Context, Result};

use crate::analysis::clusters::{self, ClusterMeasures};
use crate::analysis::curve::sign;
use crate::analysis::{fmt_sig, Estimate, Test};
use crate::pipeline::Run;
use crate::scenes::SceneConfig;

/// Angular density variance (Poisson part removed) below which a state is azimuthally uniform:
/// an rms sector-to-sector contrast of 22 %, about a tenth of what a cluster holding most of a
/// ring in a third of its sectors gives.
pub const ANGULAR_UNIFORM: f64 = 0.05;
/// Largest cluster's share of N below which there is no large cluster.
pub const SHARE_SMALL: f64 = 0.1;
/// Largest cluster's share of N above which most disks form one dense structure.
pub const SHARE_ANNULUS: f64 = 0.5;
/// Fraction of 2 pi the largest cluster must span to close around the annulus.
pub const RING_EXTENT: f64 = 0.9;
/// The largest cluster's mean radius, as a fraction of the gap from the inner wall, above
/// which it sits at the outer wall's side.
pub const OUTER_HALF: f64 = 0.5;
/// Area fraction of a dense state: a dense liquid (hard disks freeze at 0.70-0.72).
pub const NU_DENSE: f64 = 0.5;
/// Area fraction of a ring holding all N disks at the outer wall, which sets the width of the
/// outer ring C3.3's dense annulus is tested on ([`ring_width`]; fixed 2026-12-23 before the
/// run was looked at, after review found the outer tenth's threshold could not be met).
pub const NU_RING: f64 = 0.7;

/// Width of the outer ring that would hold all `n` disks (d = 1) at area fraction [`NU_RING`]
/// against the outer wall of radius `r_out`: w = N (pi/4) / (nu_ring 2 pi R_o), thin-ring
/// approximation (8.6 d for N = 6320, R_o = 132). A dense annulus has nu over this ring above
/// nu_ring / 2.
pub fn ring_width(n: usize, r_out: f64) -> f64 {
    n as f64 * (std::f64::consts::PI / 4.0) / (NU_RING * 2.0 * std::f64::consts::PI * r_out)
}

/// The cluster measures of every frame of an annulus run.
pub fn frame_measures(run: &Run) -> Result<Vec<ClusterMeasures>> {
    let SceneConfig::Annulus2d { r_in, r_out, .. } = run.config.scene else {
        anyhow::bail!("not an annulus2d run: {:?}", run.config.scene);
    };
    let frames = run
        .result
        .frames
        .as_ref()
        .context("annulus run has no particle frames (observe.frames unset)")?;
    Ok((0..frames.positions.len())
        .map(|k| clusters::measure(&frames.xy(k), r_in, r_out))
        .collect())
}

/// "`what` is above `threshold`" (or below), at k standard errors, gated on `unsteady`.
pub fn against(
    what: &str,
    e: Estimate,
    threshold: f64,
    above: bool,
    k: f64,
    unsteady: &[String],
) -> Test {
    let name = format!("{what} - {}", fmt_sig(threshold, 3));
    let mut t = sign(&name, e.minus(Estimate::new(threshold, 0.0)), above, k).gated(unsteady);
    t.quantity = what.to_string();
    t.value = Some(e);
    // Rule 9 (revised 2026-12-23 after review): the headline is the compared quantity beside
    // its real threshold, not beside the "above zero" of the difference it tests.
    t.threshold = Some(format!(
        "{} {} beyond {} sigma",
        if above { "above" } else { "below" },
        fmt_sig(threshold, 3),
        fmt_sig(k, 3)
    ));
    t
}

/// The run's label when it missed its E(t) plateau, for [`Test::gated`].
pub fn unsteady(run: &Run, label: &str) -> Vec<String> {
    (!run.result.transient.plateau_reached)
        .then(|| label.to_string())
        .into_iter()
        .collect()
}

/// The inner fifth of the gap (fractions of the gap from the inner wall).
pub const INNER_FIFTH: (f64, f64) = (0.0, 0.2);
/// The outer fifth of the gap.
pub const OUTER_FIFTH: (f64, f64) = (0.8, 1.0);
/// The outer tenth of the gap, where a dense annulus sits.
pub const OUTER_TENTH: (f64, f64) = (0.9, 1.0);

#[cfg(test)]
mod tests {
    use super::*;

    /// The ring of C3.3: N (pi/4) / (0.7 2 pi R_o) is 8.55 d for the thesis's N = 6320 at
    /// R_o = 6 x 22, and grows as N / R_o.
    #[test]
    fn ring_width_holds_all_disks_at_nu_ring() {
        let w = ring_width(6320, 132.0);
        assert!((w - 8.55).abs() < 0.01, "{w}");
        let area = 2.0 * std::f64::consts::PI * 132.0 * w;
        assert!((6320.0 * std::f64::consts::PI / 4.0 / area - NU_RING).abs() < 1e-12);
    }

    /// The headline threshold is the one the quantity is compared with, and the test can go
    /// either way.
    #[test]
    fn against_states_the_compared_threshold() {
        let t = against("nu", Estimate::new(0.6, 0.01), 0.35, true, 2.0, &[]);
        assert_eq!(
            t.threshold.as_deref(),
            Some("above 0.350 beyond 2.00 sigma")
        );
        assert_eq!(t.outcome, crate::analysis::Outcome::Reproduced);
        let t = against("nu", Estimate::new(0.29, 0.01), 0.35, true, 2.0, &[]);
        assert_eq!(t.outcome, crate::analysis::Outcome::NotReproduced);
    }
}
