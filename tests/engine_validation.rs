//! Engine validation against exact conservation laws and known equilibrium and cooling
//! results (issue 2). Each test names its reference and why its tolerance is what it is.

use grainflow::engine::cells::CellGrid;
use grainflow::engine::pair::PairRule;
use grainflow::engine::random::{gauss, rng_from_seed};
use grainflow::engine::streaming::{Free, Gravity};
use grainflow::engine::walls::{ChannelWalls, NoWalls};
use grainflow::engine::{Observer, Sim, Vect};
use grainflow::observe::stats::ks_normal;
use grainflow::scenes::placement::{place, velocities, Region};
use grainflow::scenes::{
    run, CollisionModel, Init, ObserveConfig, OuterWall, RunConfig, RunLength, SceneConfig,
    SimError, WallKind,
};
use grainflow::theory::{enskog, eos};
use std::f64::consts::PI;

fn periodic_box<const D: usize>(n: usize, nu: f64, seed: u64, e_n: f64) -> Sim<D, Free, NoWalls> {
    periodic_box_from::<D>(n, nu, seed, e_n, Init::Random)
}

fn periodic_box_from<const D: usize>(
    n: usize,
    nu: f64,
    seed: u64,
    e_n: f64,
    init: Init,
) -> Sim<D, Free, NoWalls> {
    let v1 = if D == 2 { PI / 4.0 } else { PI / 6.0 };
    let side = (n as f64 * v1 / nu).powf(1.0 / D as f64);
    let lo = Vect::<D>::zeros();
    let len = Vect::<D>::repeat(side);
    let mut rng = rng_from_seed(seed);
    let region = Region {
        lo,
        len,
        periodic: [true; D],
        inside: &|_| true,
    };
    let r = place(n, nu, init, &region, &mut rng).expect("placement");
    let v = velocities::<D>(n, 1.0, true, &mut rng);
    let cells = CellGrid::new(lo, len, [true; D], 1.2, 1.0, n);
    Sim::new(
        r,
        v,
        cells,
        Free,
        NoWalls,
        PairRule {
            e_n,
            tc: 0.0,
            dr_tol: None,
        },
        rng,
    )
}

fn length(transient: f64, sample: f64, every: f64) -> RunLength {
    RunLength {
        transient_cpp: transient,
        detect_plateau: false,
        max_transient_cpp: transient,
        sample_cpp: sample,
        snapshot_every_cpp: every,
        batches: 10,
    }
}

fn elastic(init: Init) -> CollisionModel {
    CollisionModel {
        e_n: 1.0,
        tc: 0.0,
        dr_tol: None,
        init,
    }
}

/// Energy and momentum of an elastic periodic system are exact invariants; only round-off
/// changes them. Over 1e6 collisions a relative energy drift of 1e-10 would mean a
/// systematic error (each collision conserves energy to ~1e-16); momentum started at zero
/// stays at the round-off level of the summed velocities. No pair may ever overlap.
fn conservation<const D: usize>(nu: f64) {
    let n = 2000;
    let mut sim = periodic_box::<D>(n, nu, 11, 1.0);
    let drift = energy_drift_without_overlaps(&mut sim, 0.0, 5.0);
    assert!(
        drift < 1e-10,
        "relative energy drift {drift:e} over {} collisions",
        sim.counters.collisions
    );
    let p = sim.momentum().norm() / (n as f64).sqrt();
    assert!(p < 1e-10, "momentum per sqrt(N) {p:e}");
}

/// Run an elastic box from time `t` to 1e6 collisions, checking for overlapping pairs every
/// `dt`, and return the relative energy drift.
fn energy_drift_without_overlaps<const D: usize>(
    sim: &mut Sim<D, Free, NoWalls>,
    mut t: f64,
    dt: f64,
) -> f64 {
    let e0 = sim.energy_per_particle();
    while sim.counters.collisions < 1_000_000 {
        t += dt;
        sim.run_until(t, u64::MAX, &mut ());
        sim.sync(t);
        assert_eq!(sim.count_overlaps(), 0, "overlap at t = {t}");
    }
    ((sim.energy_per_particle() - e0) / e0).abs()
}

#[test]
fn elastic_disks_conserve_energy_and_momentum() {
    conservation::<2>(0.3);
}

#[test]
fn elastic_spheres_conserve_energy_and_momentum() {
    conservation::<3>(0.2);
}

/// Neighbour lists (dense boxes) must find every collision the cell lists find. Over 2
/// collisions per particle of a melting FCC box at nu = 0.45 the two modes process the same
/// collisions, differing only in round-off (the periodic shift of a position happens at a
/// cell crossing in one and at a list rebuild in the other), so the collision counts agree
/// exactly and positions to 1e-9 (round-off grows by orders of magnitude per collision
/// per particle in a dense gas, from 1e-15). Over 1e6 collisions the list mode conserves
/// energy to 1e-10 and never overlaps, as the cell mode does.
#[test]
fn neighbour_lists_find_the_collisions_cells_find() {
    let (n, nu) = (2048, 0.45);
    let cells = periodic_box_from::<3>(n, nu, 5, 1.0, Init::Lattice);
    let lists = periodic_box_from::<3>(n, nu, 5, 1.0, Init::Lattice).with_neighbour_lists(0.6);
    assert!(lists.uses_lists() && !cells.uses_lists());
    let mut runs = [cells, lists];
    let t = 0.5;
    let mut state = Vec::new();
    for sim in &mut runs {
        sim.run_until(t, u64::MAX, &mut ());
        sim.sync(t);
        let (mut r, mut v) = (Vec::new(), Vec::new());
        sim.state_into(&mut r, &mut v);
        state.push(r);
    }
    let [cells, mut lists] = runs;
    assert!(
        cells.counters.collisions > 2 * n as u64,
        "{} {}",
        cells.counters.collisions,
        lists.counters.collisions
    );
    assert_eq!(cells.counters.collisions, lists.counters.collisions);
    assert!(lists.counters.list_rebuilds > 0 && lists.counters.cell_crossings == 0);
    for (a, b) in state[0].iter().zip(&state[1]) {
        let d = cells.cells.min_image(a - b).norm();
        assert!(d < 1e-9, "positions differ by {d:e}");
    }
    let drift = energy_drift_without_overlaps(&mut lists, t, 0.5);
    assert!(drift < 1e-10, "relative energy drift {drift:e}");
}

/// The collisional-virial compressibility factor against Henderson (1975) for disks and
/// Carnahan-Starling for spheres. Allowed deviation: 3 batch-means standard errors plus
/// 0.5 %, the accuracy of these closed forms against exact simulation data in this range.
#[test]
fn equation_of_state_matches_henderson_and_carnahan_starling() {
    let cases = [(2, 0.1), (2, 0.25), (2, 0.4), (3, 0.1), (3, 0.2), (3, 0.3)];
    for (dim, nu) in cases {
        let init = if nu >= 0.35 {
            Init::Lattice
        } else {
            Init::Random
        };
        let cfg = RunConfig {
            scene: SceneConfig::Box { dim, n: 1000, nu },
            model: elastic(init),
            length: length(50.0, 400.0, 10.0),
            observe: ObserveConfig::default(),
            replica: 0,
        };
        let r = run(&cfg, 3, &|_| {}).expect("run");
        let z = r.pressure_z.expect("box reports Z");
        let z_ref = eos::compressibility(nu, dim);
        let allowed = 3.0 * z.stderr + 0.005 * z_ref;
        assert!(
            (z.mean - z_ref).abs() < allowed,
            "D = {dim}, nu = {nu}: Z = {} +- {} vs {z_ref}",
            z.mean,
            z.stderr
        );
        assert_eq!(r.counters.overlaps, 0);
    }
}

/// Start every disk at the same speed in a random direction: collisions must relax the
/// velocity components to a Gaussian at the conserved temperature. Kolmogorov-Smirnov on
/// 4000 v_x values after 30 collisions per particle; p > 1e-3 rejects a wrong shape (a flat
/// speed shell gives p ~ 0) while a correct Gaussian fails it once in a thousand seeds.
#[test]
fn velocities_relax_to_maxwellian() {
    let n = 4000;
    let mut sim = periodic_box::<2>(n, 0.2, 5, 1.0);
    let mut rng = rng_from_seed(99);
    for p in sim.p.iter_mut() {
        let a = 2.0 * PI * (0.5 + 0.5 * gauss(&mut rng).tanh());
        p.v = Vect::<2>::new(a.cos(), a.sin()) * 2f64.sqrt();
    }
    let mut sim = {
        let mut r = Vec::new();
        let mut v = Vec::new();
        sim.state_into(&mut r, &mut v);
        let mean = v.iter().fold(Vect::<2>::zeros(), |s, x| s + x) / n as f64;
        v.iter_mut().for_each(|x| *x -= mean);
        let cells = CellGrid::new(sim.cells.lo, sim.cells.len, [true, true], 1.2, 1.0, n);
        Sim::new(r, v, cells, Free, NoWalls, sim.rule, rng)
    };
    let t_temp = sim.p.iter().map(|p| p.v.norm_squared()).sum::<f64>() / (2.0 * n as f64);
    sim.run_until(f64::INFINITY, 30 * n as u64, &mut ());
    let t = sim.time();
    sim.sync(t);
    let vx: Vec<f64> = sim.p.iter().map(|p| p.v[0]).collect();
    let ks = ks_normal(&vx, 0.0, t_temp.sqrt()).expect("ks");
    assert!(
        ks.p_value > 1e-3,
        "KS p = {} (D = {})",
        ks.p_value,
        ks.statistic
    );
}

/// Collision frequency per particle, 2C/(N t), against the Enskog value
/// omega_E = 2 n g(sigma) sqrt(pi T) with Henderson's g: Enskog's theory is accurate to about
/// 2 % for disks at nu = 0.2 (velocity correlations are weak there).
#[test]
fn collision_frequency_matches_enskog() {
    let nu = 0.2;
    let cfg = RunConfig {
        scene: SceneConfig::Box {
            dim: 2,
            n: 2000,
            nu,
        },
        model: elastic(Init::Random),
        length: length(20.0, 200.0, 10.0),
        observe: ObserveConfig {
            series: true,
            ..Default::default()
        },
        replica: 0,
    };
    let r = run(&cfg, 8, &|_| {}).expect("run");
    let s = r.series.expect("series");
    let n = r.counters.n as f64;
    let k0 = s.t.len() / 2;
    let k1 = s.t.len() - 1;
    let omega = 2.0 * (s.cpp[k1] - s.cpp[k0]) / (s.t[k1] - s.t[k0]);
    let density = enskog::number_density(nu, 2);
    let omega_e = enskog::collision_frequency(density, r.temperature, 2, eos::contact_g(nu, 2));
    assert!(
        ((omega - omega_e) / omega_e).abs() < 0.02,
        "omega = {omega}, Enskog {omega_e} (n = {n})"
    );
}

/// Homogeneous cooling at e_n = 0.9: T(t) = T0/(1 + zeta0 t/2)^2 with the Enskog cooling
/// rate and the van Noije-Ernst a2 correction, while the gas is still homogeneous (T/T0 > 0.2
/// in a dilute box). 4 % covers the finite-size and velocity-correlation corrections of the
/// Enskog rate at nu = 0.1 in that window.
#[test]
fn homogeneous_cooling_follows_haff() {
    for dim in [2, 3] {
        let nu = 0.1;
        let cfg = RunConfig {
            scene: SceneConfig::Box { dim, n: 4000, nu },
            model: CollisionModel {
                e_n: 0.9,
                tc: 1e-9,
                dr_tol: None,
                init: Init::Random,
            },
            length: length(0.0, 30.0, 0.5),
            observe: ObserveConfig {
                series: true,
                ..Default::default()
            },
            replica: 0,
        };
        let r = run(&cfg, 21, &|_| {}).expect("run");
        let s = r.series.expect("series");
        let density = enskog::number_density(nu, dim);
        let zeta0 = enskog::cooling_rate(0.9, density, 1.0, dim, eos::contact_g(nu, dim));
        let mut checked = 0;
        for (t, temp) in s.t.iter().zip(&s.temperature) {
            if *temp < 0.2 {
                break;
            }
            let haff = enskog::haff_temperature(*t, 1.0, zeta0);
            assert!(
                ((temp - haff) / haff).abs() < 0.04,
                "D = {dim}: T({t}) = {temp}, Haff {haff}"
            );
            checked += 1;
        }
        assert!(checked > 10, "too few points before T/T0 = 0.2");
    }
}

/// Elastic gas between two thermal walls at rest at T_w must reach T_w: flux-weighted
/// (Rayleigh) normal speeds (3.7) give exactly that, a Gaussian normal component would give
/// a lower temperature. 2 % is several standard errors of the sampled temperature here.
#[test]
fn thermal_walls_relax_gas_to_wall_temperature() {
    let cfg = RunConfig {
        scene: SceneConfig::Annulus2d {
            n: 600,
            r_in: 10.0,
            r_out: 30.0,
            omega_in: 0.0,
            t_wall: 2.0,
            outer: OuterWall::Thermal,
            omega_out: 0.0,
            inner: WallKind::Thermal,
        },
        model: elastic(Init::Random),
        length: length(100.0, 400.0, 2.0),
        observe: ObserveConfig::default(),
        replica: 0,
    };
    let r = run(&cfg, 4, &|_| {}).expect("run");
    assert!(
        (r.temperature / 2.0 - 1.0).abs() < 0.02,
        "T = {} for T_w = 2",
        r.temperature
    );
}

/// The same configuration and seed give the same result, bit for bit.
#[test]
fn runs_are_deterministic() {
    let cfg = RunConfig {
        scene: SceneConfig::Channel2d {
            n: 200,
            width: 40.0,
            length: 50.0,
            beta_w: -0.5,
            e_w: 1.0,
            g: 1.0,
        },
        model: CollisionModel {
            e_n: 0.9,
            tc: 1e-9,
            dr_tol: None,
            init: Init::Random,
        },
        length: length(20.0, 40.0, 2.0),
        observe: ObserveConfig {
            series: true,
            channel_bins: Some(10),
            ..Default::default()
        },
        replica: 0,
    };
    let mut a = run(&cfg, 7, &|_| {}).expect("run");
    let mut b = run(&cfg, 7, &|_| {}).expect("run");
    a.counters.cpu_seconds = 0.0;
    b.counters.cpu_seconds = 0.0;
    a.counters.collisions_per_second = 0.0;
    b.counters.collisions_per_second = 0.0;
    assert_eq!(a, b);
}

/// Without the TC-rule a strongly inelastic dense gas collapses (collision intervals go to
/// zero); the engine must stop with a diagnosis, not hang. With t_c = 1e-9 it completes.
#[test]
fn inelastic_collapse_is_detected_and_tc_rule_prevents_it() {
    let mut cfg = RunConfig {
        scene: SceneConfig::Box {
            dim: 2,
            n: 1000,
            nu: 0.4,
        },
        model: CollisionModel {
            e_n: 0.1,
            tc: 0.0,
            dr_tol: None,
            init: Init::Lattice,
        },
        length: length(0.0, 200.0, 5.0),
        observe: ObserveConfig::default(),
        replica: 0,
    };
    match run(&cfg, 2, &|_| {}) {
        Err(SimError::Collapse { .. }) => {}
        other => panic!("expected collapse, got {other:?}"),
    }
    cfg.model.tc = 1e-9;
    let r = run(&cfg, 2, &|_| {}).expect("TC-rule run completes");
    assert!(r.counters.tc_activations > 0);
    assert_eq!(r.counters.overlaps, 0);
}

/// Records the time of every pair collision.
struct PairTimes(Vec<f64>);

impl<const D: usize> Observer<D> for PairTimes {
    fn pair(
        &mut self,
        t: f64,
        _: usize,
        _: usize,
        _: &Vect<D>,
        _: &Vect<D>,
        _: &Vect<D>,
        _: f64,
        _: f64,
    ) {
        self.0.push(t);
    }
}

/// Two disks that collide head-on in a periodic box of side 10 exchange velocities, part,
/// and meet again through the periodic image after closing the remaining 8 diameters at
/// relative speed 2: second contact at t = 0.5 + 4 = 4.5 exactly (to round-off). A last-partner
/// shortcut that skipped pairs which collided last with each other missed the second contact,
/// and with three cells per period so did the minimum-image prediction.
#[test]
fn a_parted_pair_meets_again_through_the_periodic_image() {
    let len = Vect::<2>::repeat(10.0);
    let cells = CellGrid::new(Vect::<2>::zeros(), len, [true; 2], 1.0, 1.0, 2);
    let r = vec![Vect::<2>::new(4.0, 5.0), Vect::<2>::new(6.0, 5.0)];
    let v = vec![Vect::<2>::new(1.0, 0.0), Vect::<2>::new(-1.0, 0.0)];
    let rule = PairRule {
        e_n: 1.0,
        tc: 0.0,
        dr_tol: None,
    };
    let mut sim = Sim::new(r, v, cells, Free, NoWalls, rule, rng_from_seed(0));
    let mut times = PairTimes(Vec::new());
    sim.run_until(5.0, u64::MAX, &mut times);
    assert_eq!(times.0.len(), 2, "collision times {:?}", times.0);
    assert!((times.0[0] - 0.5).abs() < 1e-14 && (times.0[1] - 4.5).abs() < 1e-13);
}

/// A dilute periodic channel (W = 100, L = 50, N = 64, nu_av ~ 0.01) under gravity, elastic
/// and at e_n = 0.2 without the TC-rule: the mean free path exceeds the period, so parted
/// pairs often meet again through the image. Checked after every collision, no pair may ever
/// be closer than d (1 - 1e-9): before the fix every one of 20 seeds showed a missed
/// collision within 150 collisions.
#[test]
fn dilute_periodic_channel_never_overlaps() {
    let (width, length, n) = (100.0, 50.0, 64);
    let yc = 0.5 * width - 0.5;
    let lo = Vect::<2>::new(0.0, -yc);
    let len = Vect::<2>::new(length, 2.0 * yc);
    for (seed, e_n) in [(0, 1.0), (1, 1.0), (2, 0.2), (3, 0.2)] {
        let mut rng = rng_from_seed(seed);
        let region = Region {
            lo,
            len,
            periodic: [true, false],
            inside: &|_| true,
        };
        let r = place(n, 0.01, Init::Random, &region, &mut rng).expect("placement");
        let v = velocities::<2>(n, width, false, &mut rng);
        let walls = ChannelWalls {
            y_contact: yc,
            beta_w: 0.0,
            e_w: 1.0,
        };
        let cells = CellGrid::new(lo, len, [true, false], 13.0, 1.0, n);
        let rule = PairRule {
            e_n,
            tc: 0.0,
            dr_tol: None,
        };
        let mut sim = Sim::new(r, v, cells, Gravity { g: 1.0 }, walls, rule, rng);
        for k in 1..=1500 {
            sim.run_until(f64::INFINITY, k, &mut ());
            let t = sim.time();
            sim.sync(t);
            assert_eq!(
                sim.count_overlaps(),
                0,
                "seed {seed} e_n {e_n} after {k} collisions"
            );
        }
    }
}

/// A free quadrant grid (x, y >= 0, side 20, periodic z of 10) with no walls, for seam tests.
fn quadrant_sim(r: Vec<Vect<3>>, v: Vec<Vect<3>>) -> Sim<3, Free, NoWalls> {
    let len = Vect::<3>::new(20.0, 20.0, 10.0);
    let n = r.len();
    let cells =
        CellGrid::new(Vect::<3>::zeros(), len, [false, false, true], 2.0, 1.0, n).into_quadrant();
    let rule = PairRule {
        e_n: 1.0,
        tc: 0.0,
        dr_tol: None,
    };
    Sim::new(r, v, cells, Free, NoWalls, rule, rng_from_seed(0))
}

fn close(a: Vect<3>, b: Vect<3>) -> bool {
    (a - b).norm() < 1e-12
}

/// Quadrant seams (Hirshfeld & Rapaport 1998): a particle leaving through x = 0 at height y
/// re-enters through y = 0 at x = y, turned by -90 degrees (position and velocity
/// components interchanged, signs adjusted); exact to round-off.
#[test]
fn quadrant_seam_turns_a_leaving_particle() {
    let mut sim = quadrant_sim(
        vec![Vect::<3>::new(0.6, 10.0, 5.0)],
        vec![Vect::<3>::new(-1.0, 0.0, 0.0)],
    );
    sim.run_until(1.0, u64::MAX, &mut ());
    sim.sync(1.0);
    let (mut r, mut v) = (Vec::new(), Vec::new());
    sim.state_into(&mut r, &mut v);
    assert!(
        close(r[0], Vect::<3>::new(10.0, 0.4, 5.0)),
        "r = {:?}",
        r[0]
    );
    assert!(close(v[0], Vect::<3>::new(0.0, 1.0, 0.0)), "v = {:?}", v[0]);
}

/// Two particles approaching the two seams meet through the rotated image: A at x = 1
/// moving to -x sees B's +90-degree image at x = -1 moving to +x, contact at t = 0.5, a
/// head-on elastic exchange; afterwards both move back into the quadrant.
#[test]
fn quadrant_pairs_collide_through_the_seam() {
    let mut sim = quadrant_sim(
        vec![
            Vect::<3>::new(1.0, 10.0, 5.0),
            Vect::<3>::new(10.0, 1.0, 5.0),
        ],
        vec![
            Vect::<3>::new(-1.0, 0.0, 0.0),
            Vect::<3>::new(0.0, -1.0, 0.0),
        ],
    );
    let mut times = PairTimes(Vec::new());
    sim.run_until(1.0, u64::MAX, &mut times);
    assert_eq!(times.0.len(), 1);
    assert!((times.0[0] - 0.5).abs() < 1e-14);
    sim.sync(1.0);
    let (mut r, mut v) = (Vec::new(), Vec::new());
    sim.state_into(&mut r, &mut v);
    assert!(
        close(r[0], Vect::<3>::new(1.0, 10.0, 5.0)) && close(v[0], Vect::<3>::new(1.0, 0.0, 0.0))
    );
    assert!(
        close(r[1], Vect::<3>::new(10.0, 1.0, 5.0)) && close(v[1], Vect::<3>::new(0.0, 1.0, 0.0))
    );
}

/// Per radial bin over all batches: number density relative to the mean, and mean V_theta.
fn radial_profile(r: &grainflow::observe::result::RunResult) -> (Vec<f64>, Vec<f64>) {
    let s = r.radial.as_ref().expect("radial sums");
    let bins = s.bins;
    let mut count = vec![0.0; bins];
    let mut vt = vec![0.0; bins];
    for b in &s.batches {
        for k in 0..bins {
            count[k] += b.count[k];
            vt[k] += b.vt[k];
        }
    }
    let dr = (s.r_out - s.r_in) / bins as f64;
    let area: Vec<f64> = (0..bins)
        .map(|k| {
            let (a, b) = (s.r_in + k as f64 * dr, s.r_in + (k + 1) as f64 * dr);
            s.sector * PI * (b * b - a * a)
        })
        .collect();
    let total: f64 = count.iter().sum::<f64>() / area.iter().sum::<f64>();
    let density = (0..bins).map(|k| count[k] / area[k] / total).collect();
    let mean_vt = (0..bins).map(|k| vt[k] / count[k]).collect();
    (density, mean_vt)
}

/// The quadrant is valid for azimuthally homogeneous flow (thesis section 3.5): an elastic
/// gas sheared by the rotating inner cylinder must show the same radial density and
/// azimuthal-velocity profiles in a quadrant of N/4 particles as in the full annulus.
/// Tolerances: 0.02 in relative density and 0.08 in V_theta (wall speed omega R_i = 5), about
/// 3 standard deviations of the difference as measured over seeds 11-13 (seed spread 0.004
/// and 0.02 per run); a missing seam or a wrong rotation changes the profiles by far more
/// (particles pile up at the seams, or the azimuthal flow is reversed on re-entry).
#[test]
fn quadrant_reproduces_the_full_annulus() {
    let scene = |n, quadrant| SceneConfig::Cylinder3d {
        n,
        r_in: 10.0,
        r_out: 20.0,
        length: 10.0,
        omega_in: 0.5,
        t_wall: 1.0,
        ends: grainflow::scenes::Ends::Periodic,
        quadrant,
        omega_out: 0.0,
        inner: WallKind::Thermal,
        outer: WallKind::Thermal,
    };
    let observe = ObserveConfig {
        radial_bins: Some(5),
        ..ObserveConfig::default()
    };
    let full_n = 3600;
    let mut profiles = Vec::new();
    for (n, quadrant) in [(full_n, false), (full_n / 4, true)] {
        let cfg = RunConfig {
            scene: scene(n, quadrant),
            model: elastic(Init::Random),
            length: length(100.0, 400.0, 1.0),
            observe: observe.clone(),
            replica: 0,
        };
        let r = run(&cfg, 11, &|_| {}).expect("run");
        assert_eq!(r.counters.overlaps, 0);
        profiles.push(radial_profile(&r));
    }
    let ((d_full, v_full), (d_q, v_q)) = (&profiles[0], &profiles[1]);
    for k in 0..d_full.len() {
        assert!(
            (d_full[k] - d_q[k]).abs() < 0.02,
            "density bin {k}: {d_full:?} vs {d_q:?}"
        );
        assert!(
            (v_full[k] - v_q[k]).abs() < 0.08,
            "V_theta bin {k}: {v_full:?} vs {v_q:?}"
        );
    }
}

/// The centre-of-mass observable (4.3): recorded at every snapshot only when asked for, and
/// left out of the configuration's text otherwise (so the runs that do not ask keep their
/// hash and seed). At each frame time it is the mean of that frame's positions: the frames
/// store f32 coordinates, so the two agree to f32 rounding of |r| <= R_o = 12 (1e-4 d), not
/// to round-off.
#[test]
fn centre_of_mass_is_the_mean_position_and_costs_nothing_when_off() {
    let mut cfg = RunConfig {
        scene: SceneConfig::Annulus2d {
            n: 60,
            r_in: 4.0,
            r_out: 12.0,
            omega_in: 0.5,
            t_wall: 1.0,
            outer: OuterWall::Thermal,
            omega_out: 0.0,
            inner: WallKind::Thermal,
        },
        model: CollisionModel {
            e_n: 0.9,
            tc: 1e-9,
            dr_tol: None,
            init: Init::Random,
        },
        length: length(10.0, 20.0, 1.0),
        observe: ObserveConfig {
            frames: Some(4),
            ..Default::default()
        },
        replica: 0,
    };
    let off = ron::to_string(&cfg).unwrap();
    assert!(!off.contains("centre_of_mass"), "{off}");
    assert!(run(&cfg, 7, &|_| ()).unwrap().centre_of_mass.is_none());
    cfg.observe.centre_of_mass = true;
    let r = run(&cfg, 7, &|_| ()).unwrap();
    let cm = r.centre_of_mass.expect("asked for the centre of mass");
    let frames = r.frames.expect("asked for frames");
    // 20 sampling snapshots (20 collisions per particle, one apart) and at least one in the
    // transient.
    assert!(
        cm.t.len() > 20,
        "a point per snapshot, transient included: {}",
        cm.t.len()
    );
    for (k, &t) in frames.t.iter().enumerate() {
        let i =
            cm.t.iter()
                .position(|&s| s == t)
                .expect("frame time among the snapshots");
        let xy = frames.xy(k);
        let x = xy.iter().map(|p| p.0).sum::<f64>() / xy.len() as f64;
        let y = xy.iter().map(|p| p.1).sum::<f64>() / xy.len() as f64;
        assert!((cm.x[i] - x).abs() < 1e-4 && (cm.y[i] - y).abs() < 1e-4);
    }
}
