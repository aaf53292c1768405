//! The centre-of-mass series of chapter 4, (4.3)-(4.4): r_cm = sqrt(x_cm^2 + y_cm^2) and
//! theta_cm = atan2(y_cm, x_cm) from the recorded (x_cm, y_cm), and the comparison of the
//! series' two halves that decides whether r_cm drifts or fluctuates about a mean.

use super::relaxation::{window_mean, BLOCKS};
use super::Estimate;
use crate::observe::result::CentreOfMass;

/// (t, r_cm, theta_cm) at every point of the series (4.4).
pub fn polar(cm: &CentreOfMass) -> Vec<(f64, f64, f64)> {
    cm.t.iter()
        .zip(cm.x.iter().zip(&cm.y))
        .map(|(&t, (&x, &y))| (t, x.hypot(y), y.atan2(x)))
        .collect()
}

/// Mean r_cm over the second half minus over the first half of the points with t >= `from`
/// (errors of the halves' block means, combined as independent); `None` with fewer than
/// 4 [`BLOCKS`] points.
pub fn halves_drift(p: &[(f64, f64, f64)], from: f64) -> Option<Estimate> {
    let r: Vec<f64> = p.iter().filter(|q| q.0 >= from).map(|q| q.1).collect();
    if r.len() < 4 * BLOCKS {
        return None;
    }
    let h = r.len() / 2;
    Some(window_mean(&r[h..]).minus(window_mean(&r[..h])))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A centre of mass moving outward at unit speed drifts by half the span between the
    /// halves' means; one fixed at a point does not drift at all (exact, no noise).
    #[test]
    fn halves_drift_measures_a_steady_outward_motion() {
        let t: Vec<f64> = (0..100).map(|k| k as f64).collect();
        let moving: Vec<(f64, f64, f64)> = t.iter().map(|&t| (t, t, 0.0)).collect();
        let d = halves_drift(&moving, 0.0).unwrap();
        assert!((d.value - 50.0).abs() < 1e-9);
        let still: Vec<(f64, f64, f64)> = t.iter().map(|&t| (t, 3.0, 0.0)).collect();
        assert_eq!(halves_drift(&still, 0.0).unwrap().value, 0.0);
        assert!(halves_drift(&still, 90.0).is_none());
    }

    /// (4.4): the point (0, 2) lies at r = 2, theta = pi/2.
    #[test]
    fn polar_components_follow_4_4() {
        let cm = CentreOfMass {
            t: vec![1.0],
            cpp: vec![0.0],
            x: vec![0.0],
            y: vec![2.0],
        };
        let p = polar(&cm);
        assert!((p[0].1 - 2.0).abs() < 1e-12);
        assert!((p[0].2 - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }
}
