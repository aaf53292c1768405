//! The `placed2d` scene: a few hand-placed disks in a periodic square, followed to a given
//! time with synchronised checks of the closest pair distance. It runs the engine's
//! round-off cases (a grazing hit and miss at impact parameter 1 -+ 1e-12, a pair left
//! overlapping by round-off, a touching receding pair, Newton's cradle) as cached runs, so
//! the `stiff` stage judges them from results like any other case.

use super::SimError;
use crate::engine::cells::CellGrid;
use crate::engine::pair::PairRule;
use crate::engine::random::EngineRng;
use crate::engine::streaming::Free;
use crate::engine::walls::NoWalls;
use crate::engine::{Sim, Vect};
use crate::observe::result::{Counters, PlacedChecks, RunResult, Transient};
use crate::observe::temperature;

/// Cell width of the square: wider than d, and at least three cells across any side >= 5.
const CELL: f64 = 1.5;

/// Follow the placed disks to `t_end`, checking the smallest minimum-image pair distance at
/// `checks` equally spaced times.
pub(super) fn run(
    side: f64,
    r: &[[f64; 2]],
    v: &[[f64; 2]],
    t_end: f64,
    checks: usize,
    rule: PairRule,
    rng: EngineRng,
) -> Result<RunResult, SimError> {
    let n = r.len();
    let to_vect = |p: &[f64; 2]| Vect::<2>::new(p[0], p[1]);
    let cells = CellGrid::new(
        Vect::<2>::zeros(),
        Vect::<2>::repeat(side),
        [true; 2],
        CELL,
        1.0,
        n,
    );
    let mut sim = Sim::new(
        r.iter().map(to_vect).collect(),
        v.iter().map(to_vect).collect(),
        cells,
        Free,
        NoWalls,
        rule,
        rng,
    );
    let e0 = sim.energy_per_particle();
    let (mut rb, mut vb) = (Vec::new(), Vec::new());
    let mut closest = f64::INFINITY;
    let mut overlaps = 0;
    for k in 1..=checks {
        let t = t_end * k as f64 / checks as f64;
        sim.run_until(t, u64::MAX, &mut ());
        sim.sync(t);
        overlaps += sim.count_overlaps();
        sim.state_into(&mut rb, &mut vb);
        for i in 0..n {
            for j in i + 1..n {
                closest = closest.min(sim.cells.min_image(rb[j] - rb[i]).norm());
            }
        }
    }
    let c = &sim.counters;
    let t_final = temperature(&vb);
    Ok(RunResult {
        counters: Counters {
            n,
            collisions: c.collisions,
            events: c.events,
            cell_crossings: c.cell_crossings,
            tc_activations: c.tc_activations,
            overlaps,
            min_collision_interval: if c.min_interval.is_finite() {
                c.min_interval
            } else {
                0.0
            },
            sim_time: sim.time(),
            engine_bytes: sim.heap_bytes() as u64,
            ..Default::default()
        },
        transient: Transient {
            cpp: 0.0,
            time: 0.0,
            plateau_reached: true,
            plateau: None,
        },
        temperature: t_final,
        temperature_final: t_final,
        energy_drift: (e0 > 0.0).then(|| ((sim.energy_per_particle() - e0) / e0).abs()),
        pressure_z: None,
        series: None,
        channel: None,
        spectrum: None,
        radial: None,
        intervals: None,
        collapse: None,
        placed: Some(PlacedChecks {
            closest_approach: closest,
            v_final: vb.iter().map(|p| [p[0], p[1]]).collect(),
        }),
        frames: None,
        centre_of_mass: None,
        wall_exchange: None,
    })
}

#[cfg(test)]
mod tests {
    use crate::scenes::{
        run, CollisionModel, Init, ObserveConfig, RunConfig, RunLength, SceneConfig, SimError,
    };

    fn pair(length: RunLength, b: f64) -> RunConfig {
        RunConfig {
            scene: SceneConfig::Placed2d {
                side: 12.0,
                r: vec![[3.0, 6.0], [6.0, 6.0 + b]],
                v: vec![[1.0, 0.0], [-1.0, 0.0]],
                t_end: 3.0,
                checks: 50,
            },
            model: CollisionModel {
                e_n: 1.0,
                tc: 0.0,
                dr_tol: None,
                init: Init::Random,
            },
            length,
            observe: ObserveConfig::default(),
            replica: 0,
        }
    }

    /// Head-on elastic pair: one collision, momenta exchanged exactly (equal masses), and the
    /// centres never closer than d; the placed run ignores no part of its configuration, so a
    /// sampling window (which it could not honour) is rejected by name.
    #[test]
    fn head_on_pair_exchanges_velocities() {
        let r = run(&pair(RunLength::NONE, 0.0), 1, &|_| {}).unwrap();
        assert_eq!(r.counters.collisions, 1);
        let p = r.placed.unwrap();
        assert!(p.closest_approach >= 1.0 - 1e-12, "{}", p.closest_approach);
        assert_eq!(p.v_final, vec![[-1.0, 0.0], [1.0, 0.0]]);
        let mut windowed = RunLength::NONE;
        windowed.sample_cpp = 10.0;
        match run(&pair(windowed, 0.0), 1, &|_| {}) {
            Err(SimError::Invalid { field, .. }) => assert_eq!(field, "length"),
            other => panic!("expected a length error, got {other:?}"),
        }
    }
}
