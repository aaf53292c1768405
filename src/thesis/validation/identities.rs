//! Stage `identities` (not in the thesis): the exact books of energy and angular momentum
//! that every annulus and cylinder keeps, as engine checks, and the torque balance they imply
//! in a steady annulus (issue 29, the rough and rotating walls of the thesis's next step,
//! section 6.3).
//!
//! * Energy: E(end) - E(start) = (energy the walls give) - sum over pair collisions of
//!   (1 - e^2)(m/4) g_n^2, e the restitution applied (1 where the TC-rule acted).
//! * Angular momentum: L_z(end) - L_z(start) = inner + outer wall's angular impulse
//!   m (r_centre x Delta v)_z. Smooth pairs, reflecting ends and the quadrant's 90-degree
//!   seams conserve L_z; the centre, not the contact point, is what counts, particles having
//!   no spin.
//!
//! Both hold to round-off in every run, so each is judged against 1e-9 of the sum of the
//! magnitudes of the changes counted. The torque balance is their time average: a steady
//! annulus's L_z is bounded, so the torques on its two cylinders cancel at every e_n.

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::analysis::curve::matches;
use crate::analysis::torque::{angular_residual, energy_residual, torques};
use crate::analysis::{fmt_sig, key, Claim, ClaimSpec, Estimate, Key, Keyed, Row, RunSet};
use crate::pipeline::{Run, Scene, StageOutput};
use crate::plot::{Figure, Panel, Series};
use crate::scenes::{
    CollisionModel, Ends, Init, ObserveConfig, RunConfig, RunLength, SceneConfig, WallKind,
};
use crate::thesis::Stage;

/// Relative residual allowed in the books: each collision's round-off is ~1e-16 of the energy
/// or angular momentum it moves, so even 1e8 collisions of unbiased round-off stay far below.
const BOOKS_LIMIT: f64 = 1e-9;
/// Relative band of the torque balance: |tau_in + tau_out| <= 5 % of |tau_in| with its
/// 2-sigma interval (a criterion set 2026-12-23 for this new engine check, not a thesis
/// number: the chapter tables quote torques to two or three figures).
const BALANCE_BAND: f64 = 0.05;
const K_SIGMA: f64 = 2.0;

/// The `identities` stage.
pub struct Identities;

/// Profile block of `identities`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Annulus radii (R_i, R_o) of the book runs.
    pub annulus: (f64, f64),
    /// Cylinder radii (R_i, R_o) and length of the book runs.
    pub cylinder: (f64, f64, f64),
    /// Mean packing fraction of every run.
    pub nu_av: f64,
    /// Length of the book runs, collisions per particle (no transient).
    pub books_cpp: f64,
    /// Annulus radii (R_i, R_o) of the torque runs (inner thermal wall turning, outer at rest).
    pub torque_annulus: (f64, f64),
    /// Restitution coefficients of the torque runs.
    pub torque_e_n: Vec<f64>,
    /// Transient and sampling window of the torque runs, collisions per particle.
    pub torque_cpp: (f64, f64),
    /// Batches of the torque runs.
    pub batches: usize,
}

static CLAIMS: [ClaimSpec; 3] = [
    ClaimSpec {
        id: "I1",
        statement: "energy books: E(end) - E(start) = wall exchanges - pair dissipation (1 - e^2)(m/4) g_n^2, within 1e-9 of the energy moved, in every annulus and cylinder (rough, specular, thermal, rotating walls; periodic, reflecting, quadrant)",
    },
    ClaimSpec {
        id: "I2",
        statement: "angular-momentum books: L_z(end) - L_z(start) = inner + outer wall angular impulse, within 1e-9 of the angular momentum moved, in the same runs",
    },
    ClaimSpec {
        id: "I3",
        statement: "steady annulus: the time-averaged torques on the two cylinders are equal and opposite, at e_n = 1 and inelastic",
    },
];

/// A book run: its name, scene kind, walls and model.
struct Book {
    name: &'static str,
    cylinder: Option<(Ends, bool)>,
    inner: WallKind,
    outer: WallKind,
    omega: (f64, f64),
    e_n: f64,
}

/// Every wall kind on either cylinder, both cylinders turning, in every domain.
fn books() -> Vec<Book> {
    let book = |name, cylinder, inner, outer, omega, e_n| Book {
        name,
        cylinder,
        inner,
        outer,
        omega,
        e_n,
    };
    use WallKind::{Rough, Specular, Thermal};
    vec![
        book(
            "annulus, thermal inner, rough outer turning",
            None,
            Thermal,
            Rough(0.5),
            (0.1, -0.05),
            0.8,
        ),
        book(
            "annulus, rough inner, specular outer",
            None,
            Rough(0.9),
            Specular,
            (0.2, 0.0),
            0.9,
        ),
        book(
            "annulus, elastic, rough both turning",
            None,
            Rough(1.0),
            Rough(-0.3),
            (0.1, 0.05),
            1.0,
        ),
        book(
            "cylinder periodic, thermal inner, rough outer turning",
            Some((Ends::Periodic, false)),
            Thermal,
            Rough(0.3),
            (0.1, 0.05),
            0.9,
        ),
        book(
            "cylinder reflecting, rough inner, thermal outer turning",
            Some((Ends::Reflecting, false)),
            Rough(0.7),
            Thermal,
            (0.1, -0.05),
            0.8,
        ),
        book(
            "quadrant, rough inner, thermal outer, both turning",
            Some((Ends::Periodic, true)),
            Rough(0.5),
            Thermal,
            (0.1, 0.05),
            0.9,
        ),
        book(
            "quadrant reflecting, elastic, rough both turning",
            Some((Ends::Reflecting, true)),
            Rough(1.0),
            Rough(-0.5),
            (0.1, -0.1),
            1.0,
        ),
    ]
}

fn model(e_n: f64) -> CollisionModel {
    CollisionModel {
        e_n,
        tc: 1e-9,
        dr_tol: None,
        init: Init::Random,
    }
}

fn annulus_n(nu_av: f64, (r_in, r_out): (f64, f64)) -> usize {
    (nu_av * 4.0 * (r_out * r_out - r_in * r_in)).round() as usize
}

impl Params {
    fn book(&self, b: &Book) -> RunConfig {
        let scene = match b.cylinder {
            None => SceneConfig::Annulus2d {
                n: annulus_n(self.nu_av, self.annulus),
                r_in: self.annulus.0,
                r_out: self.annulus.1,
                omega_in: b.omega.0,
                t_wall: 1.0,
                outer: b.outer,
                omega_out: b.omega.1,
                inner: b.inner,
            },
            Some((ends, quadrant)) => {
                let (r_in, r_out, length) = self.cylinder;
                let sector = if quadrant { 0.25 } else { 1.0 };
                let n = self.nu_av * 6.0 * sector * (r_out * r_out - r_in * r_in) * length;
                SceneConfig::Cylinder3d {
                    n: n.round() as usize,
                    r_in,
                    r_out,
                    length,
                    omega_in: b.omega.0,
                    t_wall: 1.0,
                    ends,
                    quadrant,
                    omega_out: b.omega.1,
                    inner: b.inner,
                    outer: b.outer,
                }
            }
        };
        RunConfig {
            scene,
            model: model(b.e_n),
            length: RunLength {
                transient_cpp: 0.0,
                detect_plateau: false,
                max_transient_cpp: 0.0,
                sample_cpp: self.books_cpp,
                snapshot_every_cpp: self.books_cpp / 20.0,
                batches: 4,
            },
            observe: ObserveConfig::default(),
            replica: 0,
        }
    }

    fn torque(&self, e_n: f64) -> RunConfig {
        let (transient, sample) = self.torque_cpp;
        RunConfig {
            scene: SceneConfig::Annulus2d {
                n: annulus_n(self.nu_av, self.torque_annulus),
                r_in: self.torque_annulus.0,
                r_out: self.torque_annulus.1,
                omega_in: 0.1,
                t_wall: 1.0,
                outer: WallKind::Thermal,
                omega_out: 0.0,
                inner: WallKind::Thermal,
            },
            model: model(e_n),
            length: RunLength {
                transient_cpp: transient,
                detect_plateau: false,
                max_transient_cpp: transient,
                sample_cpp: sample,
                snapshot_every_cpp: sample / (4 * self.batches) as f64,
                batches: self.batches,
            },
            observe: ObserveConfig::default(),
            replica: 0,
        }
    }
}

fn book_key(name: &str) -> Key {
    key!(book = name)
}

fn torque_key(e_n: f64) -> Key {
    key!(torque = e_n)
}

/// One book run's residuals, in the metrics.
#[derive(Serialize)]
struct Books {
    run: &'static str,
    energy_residual: f64,
    angular_residual: f64,
    energy_moved: f64,
    angular_moved: f64,
}

/// One torque run's torques, in the metrics.
#[derive(Serialize)]
struct Balance {
    e_n: f64,
    inner: Estimate,
    outer: Estimate,
    sum: Estimate,
}

impl Stage for Identities {
    type Params = Params;

    fn id(&self) -> &'static str {
        "identities"
    }

    fn title(&self) -> &'static str {
        "Energy and angular-momentum books of the walls, and the torque balance (engine validation)"
    }

    fn scene(&self) -> Scene {
        Scene::Annulus2d
    }

    fn claims(&self) -> &'static [ClaimSpec] {
        &CLAIMS
    }

    fn runs(&self, p: &Params) -> Result<RunSet> {
        let mut set = RunSet::new();
        for b in books() {
            set.push(book_key(b.name), p.book(&b));
        }
        for &e_n in &p.torque_e_n {
            set.push(torque_key(e_n), p.torque(e_n));
        }
        Ok(set)
    }

    fn analyse(&self, p: &Params, runs: &Keyed<'_, Run>) -> Result<StageOutput> {
        let mut rows = Vec::new();
        for b in books() {
            let run = runs.one(&book_key(b.name))?;
            let x = run
                .result
                .wall_exchange
                .as_ref()
                .with_context(|| format!("book run `{}` has no wall exchange", b.name))?;
            rows.push(Books {
                run: b.name,
                energy_residual: energy_residual(&x.window),
                angular_residual: angular_residual(&x.window),
                energy_moved: x.window.energy_scale,
                angular_moved: x.window.angular_scale,
            });
        }
        let books_claim = |spec: &'static ClaimSpec, what: &str, pick: fn(&Books) -> (f64, f64)| {
            Claim::new(spec)
                .each(rows.iter(), |r| {
                    let (residual, moved) = pick(r);
                    let mut test = matches(
                        what,
                        Estimate::new(residual, 0.0),
                        0.0,
                        BOOKS_LIMIT,
                        K_SIGMA,
                    );
                    test.rows = vec![Row {
                        at: r.run.to_string(),
                        value: Estimate::new(residual, 0.0),
                        thesis: Some(format!("exact (moved {})", fmt_sig(moved, 3))),
                        outcome: test.outcome,
                    }];
                    (format!("books close: {}", r.run), test)
                })
                .verdict()
        };
        let mut out_verdicts = vec![
            books_claim(&CLAIMS[0], "energy residual / energy moved", |r| {
                (r.energy_residual, r.energy_moved)
            }),
            books_claim(&CLAIMS[1], "L_z residual / L_z moved", |r| {
                (r.angular_residual, r.angular_moved)
            }),
        ];
        let mut balances = Vec::new();
        for &e_n in &p.torque_e_n {
            let run = runs.one(&torque_key(e_n))?;
            let t = run
                .result
                .wall_exchange
                .as_ref()
                .and_then(torques)
                .with_context(|| format!("torque run at e_n = {e_n} has no torques"))?;
            balances.push(Balance {
                e_n,
                inner: t.inner,
                outer: t.outer,
                sum: t.sum,
            });
        }
        out_verdicts.push(
            Claim::new(&CLAIMS[2])
                .each(balances.iter(), |b| {
                    let rel = b.sum.scale(1.0 / b.inner.value.abs());
                    let mut test = matches(
                        "(tau_in + tau_out) / |tau_in|",
                        rel,
                        0.0,
                        BALANCE_BAND,
                        K_SIGMA,
                    );
                    test.rows = vec![Row {
                        at: format!("e_n = {}", b.e_n),
                        value: rel,
                        thesis: Some(format!(
                            "tau_in {} +- {}, tau_out {} +- {}",
                            fmt_sig(b.inner.value, 3),
                            fmt_sig(b.inner.stderr, 2),
                            fmt_sig(b.outer.value, 3),
                            fmt_sig(b.outer.stderr, 2)
                        )),
                        outcome: test.outcome,
                    }];
                    (format!("torques cancel at e_n = {}", b.e_n), test)
                })
                .verdict(),
        );
        let figure = Figure::new(vec![Panel::new(
            "torques on the cylinders of a steady annulus",
            "e_n",
            "torque about the axis",
        )
        .with(Series::points(
            "inner cylinder (± s.e.)",
            balances
                .iter()
                .map(|b| (b.e_n, b.inner.value, Some(b.inner.stderr))),
        ))
        .with(Series::points(
            "minus outer cylinder (± s.e.)",
            balances
                .iter()
                .map(|b| (b.e_n, -b.outer.value, Some(b.outer.stderr))),
        ))]);
        let mut out = StageOutput::new(&serde_json::json!({"books": rows, "torques": balances}))?;
        for v in out_verdicts {
            out = out.verdict(v);
        }
        Ok(out
            .figure(figure)
            .assume("The books run from the first sampling snapshot to the last; the energy moved is the sum of |Delta E| of each wall collision, each pair's dissipation and m|Delta v|^2/2 of both particles of each pair, the L_z moved the sum of |Delta L_z| of every wall collision and of both particles of every pair (the scales of their round-off).")
            .assume("Rough walls follow rule (2.6) (thesis line 366, e_w = 1 as line 368) in the wall's frame: the velocity relative to the wall has its normal component reversed and its tangential ones (azimuthal, axial) multiplied by -beta_w; the wall's surface moves at omega R, R its physical radius.")
            .assume(format!("A torque is minus the angular impulse its wall gives the particles per unit time, averaged over {} batches; the balance band of {} % is set for this check, not taken from the thesis.", p.batches, BALANCE_BAND * 100.0)))
    }
}
