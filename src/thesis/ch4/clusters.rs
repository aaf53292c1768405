//! The numbers that decide claim C4.4 ("e_n = 0.6 forms a cluster that compresses, breaks and
//! stretches; e_n = 0.99 and 1 stay homogeneous"), fixed from the thesis's words before any run
//! was looked at, on the frame measures of [`crate::analysis::clusters`]:
//!
//! * "forms a cluster": the largest cluster holds more than [`CLUSTERED_SHARE`] of N on average
//!   over the frames;
//! * "compresses and stretches": the largest cluster's angular extent changes over time, its
//!   coefficient of variation over the frames above [`STRETCH_CV`];
//! * "breaks": the largest cluster's share of N changes over time, its coefficient of
//!   variation over the frames above [`BREAK_CV`] (a cluster that splits loses part of its
//!   disks to a second one or to the gas);
//! * "homogeneous": the angular density variance below [`UNIFORM`] and the largest cluster
//!   below [`SMALL_SHARE`] of N.
//!
//! A state that is not steady has no meaningful frame-to-frame standard error, so the
//! dissipative runs' values are means over independent seeds with the standard error of that
//! mean; the homogeneous runs' values are means over frames with the standard error of that
//! mean.

use anyhow::{bail, Context, Result};

use crate::analysis::clusters::{self, ClusterMeasures};
use crate::pipeline::Run;
use crate::scenes::SceneConfig;

/// Largest cluster's share of N above which the state has formed a cluster.
pub const CLUSTERED_SHARE: f64 = 0.2;
/// Coefficient of variation over time of the largest cluster's angular extent above which it
/// compresses and stretches.
pub const STRETCH_CV: f64 = 0.2;
/// Coefficient of variation over time of the largest cluster's share above which it breaks.
pub const BREAK_CV: f64 = 0.1;
/// Angular density variance (Poisson part removed) below which a state is homogeneous (as
/// chapter 3's azimuthally uniform state).
pub const UNIFORM: f64 = 0.05;
/// Largest cluster's share of N below which there is no large cluster.
pub const SMALL_SHARE: f64 = 0.1;

/// The cluster measures of every frame of an annulus run.
pub fn frame_measures(run: &Run) -> Result<Vec<ClusterMeasures>> {
    let SceneConfig::Annulus2d { r_in, r_out, .. } = run.config.scene else {
        bail!("not an annulus2d run: {:?}", run.config.scene);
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

/// Coefficient of variation (standard deviation over mean) of `f` over the frames.
pub fn cv(m: &[ClusterMeasures], f: impl Fn(&ClusterMeasures) -> f64) -> f64 {
    let n = m.len() as f64;
    let mean = m.iter().map(&f).sum::<f64>() / n;
    let var = m.iter().map(|x| (f(x) - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    var.sqrt() / mean
}
