//! The energy and angular-momentum books of the radial walls, driven directly on the engine:
//! they close to round-off with the real walls (rough, thermal, both cylinders turning), and
//! they catch a wall rule that misplaces the particle it re-emits.

use grainflow::analysis::torque::{angular_residual, energy_residual};
use grainflow::engine::cells::CellGrid;
use grainflow::engine::pair::PairRule;
use grainflow::engine::random::{rng_from_seed, EngineRng};
use grainflow::engine::streaming::{Free, Streaming};
use grainflow::engine::walls::{RadialWalls, WallRule, Walls};
use grainflow::engine::{Sim, Vect};
use grainflow::observe::probe::Probe;
use grainflow::observe::wall_exchange::WallExchangeProbe;
use grainflow::scenes::placement::{place, velocities, Region};
use grainflow::scenes::Init;

/// Inner rough and turning, outer thermal and turning the other way, at the annulus radii
/// 5 and 12.
fn real_walls() -> RadialWalls {
    RadialWalls {
        r_in: 5.0,
        r_out: 12.0,
        a: 5.5,
        b: 11.5,
        omega_in: 0.2,
        omega_out: -0.05,
        t_wall: 1.0,
        inner: WallRule::Rough { beta_w: 0.6 },
        outer: WallRule::Thermal,
        ends: None,
    }
}

/// The real walls, except that every particle leaves the inner wall a milliradian further
/// round the cylinder than it arrived: a misplaced re-emission, which changes L_z without an
/// angular impulse the probe could see, and no energy at all.
struct Misplaced(RadialWalls);

impl Walls<2> for Misplaced {
    fn predict<S: Streaming<2>>(&self, s: &S, r: &Vect<2>, v: &Vect<2>) -> (f64, u8) {
        Walls::<2>::predict(&self.0, s, r, v)
    }

    fn collide(&mut self, wall: u8, r: &mut Vect<2>, v: &mut Vect<2>, rng: &mut EngineRng) {
        Walls::<2>::collide(&mut self.0, wall, r, v, rng);
        if wall == 0 {
            let (s, c) = 1e-3f64.sin_cos();
            *r = Vect::<2>::new(c * r[0] - s * r[1], s * r[0] + c * r[1]);
        }
    }
}

/// Run 60 disks (nu_av = 0.1, e_n = 0.8) for 40 collisions per particle between two sampling
/// snapshots and return the (energy, L_z) residuals of the probe's books.
fn residuals<W: Walls<2>>(walls: W) -> (f64, f64) {
    let mut rng = rng_from_seed(7);
    let b = 11.5;
    let (lo, len) = (Vect::<2>::new(-b, -b), Vect::<2>::new(2.0 * b, 2.0 * b));
    let inside = |p: &Vect<2>| (5.5 * 5.5..=b * b).contains(&p.norm_squared());
    let region = Region {
        lo,
        len,
        periodic: [false, false],
        inside: &inside,
    };
    let r = place(60, 0.1, Init::Random, &region, &mut rng).expect("60 disks fit");
    let v = velocities::<2>(60, 1.0, false, &mut rng);
    let cells = CellGrid::new(lo, len, [false, false], 2.0, 1.0, 60);
    let rule = PairRule {
        e_n: 0.8,
        tc: 1e-9,
        dr_tol: None,
    };
    let mut sim = Sim::new(r, v, cells, Free, walls, rule, rng);
    let mut probe = WallExchangeProbe::new(1);
    let (mut rs, mut vs) = (Vec::new(), Vec::new());
    Probe::<2>::set_batch(&mut probe, Some(0));
    sim.state_into(&mut rs, &mut vs);
    probe.snapshot(&rs, &vs);
    sim.run_until(f64::INFINITY, 40 * 60, &mut probe);
    let t = sim.time();
    sim.sync(t);
    sim.state_into(&mut rs, &mut vs);
    probe.snapshot(&rs, &vs);
    assert!(sim.counters.wall_collisions > 100, "walls were hit");
    let w = probe.window().expect("two snapshots");
    (energy_residual(w), angular_residual(w))
}

/// With the real walls both books close within 1e-9 of what moved (round-off is ~1e-16 per
/// collision). With the misplaced re-emission the energy books still close (no velocity
/// changed unseen), while the L_z books miss each re-emission's r x v shift, about 1e-3 of
/// the particle's L_z, far above 1e-9: the identity sees where a particle leaves, as it must
/// when the centre, not the contact point, carries the angular momentum.
#[test]
fn books_close_and_catch_a_misplaced_particle() {
    let (de, dl) = residuals(real_walls());
    assert!(
        de.abs() < 1e-9 && dl.abs() < 1e-9,
        "real walls: {de:e}, {dl:e}"
    );
    let (de, dl) = residuals(Misplaced(real_walls()));
    assert!(de.abs() < 1e-9, "misplaced walls, energy: {de:e}");
    assert!(dl.abs() > 1e-6, "misplaced walls, L_z: {dl:e}");
}
