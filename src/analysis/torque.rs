//! Torques on the two cylinders of an annulus or a Taylor-Couette cell, and the exact books of
//! energy and angular momentum the walls and pairs keep
//! ([`crate::observe::result::WallExchange`]). The torque is the measure experiments take (the
//! thesis cites it on Kuhlthau's dry-air experiments, line 930).

use crate::analysis::{fmt_sig, Estimate};
use crate::observe::result::{Balance, WallExchange};

/// Time-averaged torques about the axis on the simulated system's (inner, outer) cylinder,
/// and their sum, each with its batch-means error. A cylinder's torque is minus the angular
/// impulse its wall gives the particles per unit time; in a steady state the two cancel
/// (smooth pairs, reflecting ends and the quadrant's seams conserve L_z).
#[derive(Clone, Copy, Debug)]
pub struct Torques {
    pub inner: Estimate,
    pub outer: Estimate,
    pub sum: Estimate,
}

/// The torques of a run's batches (those holding at least one snapshot); `None` with fewer
/// than two such batches.
pub fn torques(x: &WallExchange) -> Option<Torques> {
    let per_batch: Vec<[f64; 2]> = x
        .batches
        .iter()
        .filter(|b| b.snapshots > 0)
        .map(|b| {
            let time = b.snapshots as f64 * x.snapshot_time;
            [-b.angular[0] / time, -b.angular[1] / time]
        })
        .collect();
    if per_batch.len() < 2 {
        return None;
    }
    let of = |f: &dyn Fn(&[f64; 2]) -> f64| {
        Estimate::from_samples(&per_batch.iter().map(f).collect::<Vec<_>>())
    };
    Some(Torques {
        inner: of(&|t| t[0]),
        outer: of(&|t| t[1]),
        sum: of(&|t| t[0] + t[1]),
    })
}

/// How many runs a stage's torque note lists by name (all are in its metrics).
const NOTE_RUNS: usize = 4;

/// The torques of a stage's runs (labelled), for its metrics and its one-line note: the
/// measured torques every chapter 3-5 stage shows beside its claims. Runs without a wall
/// exchange (results from before it was recorded) are left out; `None` when none has one.
pub fn stage_torques(
    runs: impl IntoIterator<Item = (String, Option<WallExchange>)>,
) -> Option<(serde_json::Value, String)> {
    let measured: Vec<(String, Torques)> = runs
        .into_iter()
        .filter_map(|(run, x)| Some((run, torques(&x?)?)))
        .collect();
    if measured.is_empty() {
        return None;
    }
    let metrics = measured
        .iter()
        .map(|(run, t)| serde_json::json!({"run": run, "inner": t.inner, "outer": t.outer}))
        .collect();
    let shown: Vec<String> = measured
        .iter()
        .take(NOTE_RUNS)
        .map(|(run, t)| {
            format!(
                "{run}: {} +- {}, {} +- {}",
                fmt_sig(t.inner.value, 3),
                fmt_sig(t.inner.stderr, 2),
                fmt_sig(t.outer.value, 3),
                fmt_sig(t.outer.stderr, 2)
            )
        })
        .collect();
    let more = measured.len().saturating_sub(NOTE_RUNS);
    let tail = if more > 0 {
        format!("; {more} more runs in the metrics")
    } else {
        String::new()
    };
    let note = format!(
        "Measured torques about the axis on the simulated (inner, outer) cylinder, minus the angular impulse each wall gives the particles per unit time (+- batch s.e.): {}{tail}.",
        shown.join("; ")
    );
    Some((serde_json::Value::Array(metrics), note))
}

/// The energy books over a window, relative to the energy moved: (E(end) - E(start) -
/// (wall exchanges - pair dissipation)) / (sum of |Delta E|). Zero up to round-off.
pub fn energy_residual(b: &Balance) -> f64 {
    let change = b.energy[1] - b.energy[0];
    let books = b.wall_energy[0] + b.wall_energy[1] - b.dissipation;
    (change - books) / b.energy_scale
}

/// The angular-momentum books over a window, relative to the angular momentum moved:
/// (L_z(end) - L_z(start) - (inner + outer angular impulse)) / (sum of |Delta L_z|).
pub fn angular_residual(b: &Balance) -> f64 {
    let change = b.angular[1] - b.angular[0];
    let books = b.wall_angular[0] + b.wall_angular[1];
    (change - books) / b.angular_scale
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observe::result::ExchangeBatch;

    fn batch(angular: [f64; 2], snapshots: u64) -> ExchangeBatch {
        ExchangeBatch {
            snapshots,
            angular,
            ..ExchangeBatch::default()
        }
    }

    /// The torque is minus the angular impulse given per unit time, batch by batch: a wall
    /// giving +2 per batch of 2 snapshots of 0.5 time units is pushed back at -2.
    #[test]
    fn torque_is_minus_impulse_per_time() {
        let x = WallExchange {
            snapshot_time: 0.5,
            batches: vec![batch([2.0, -1.0], 2), batch([2.0, -3.0], 2)],
            window: Balance::default(),
        };
        let t = torques(&x).expect("two batches");
        assert_eq!(t.inner.value, -2.0);
        assert_eq!(t.inner.stderr, 0.0);
        assert_eq!(t.outer.value, 2.0);
        assert_eq!(t.sum.value, 0.0);
    }

    /// Books that balance give zero residuals; an angular impulse mis-recorded by one part in
    /// a million of the scale shows as exactly that residual, far above the 1e-9 bound.
    #[test]
    fn residuals_see_a_wrong_entry() {
        let mut b = Balance {
            energy: [10.0, 12.0],
            angular: [1.0, 0.5],
            wall_energy: [3.0, -0.5],
            wall_angular: [2.0, -2.5],
            dissipation: 0.5,
            energy_scale: 100.0,
            angular_scale: 100.0,
        };
        assert_eq!(energy_residual(&b), 0.0);
        assert_eq!(angular_residual(&b), 0.0);
        b.wall_angular[1] += 1e-4;
        assert!((angular_residual(&b) + 1e-6).abs() < 1e-12);
    }
}
