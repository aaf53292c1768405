//! Single-particle boundaries. A boundary answers two questions, as in DynamO: when does this
//! particle hit me (`predict`, asking the streaming for the geometry of motion), and what
//! happens when it does (`collide`). Particle centres are confined, so every wall sits half a
//! diameter inside the physical surface.

use super::random::{gauss, rayleigh, EngineRng};
use super::roots::{enter_circle_time, exit_circle_time};
use super::streaming::Streaming;
use super::Vect;

/// No wall in the way.
pub const NO_WALL: (f64, u8) = (f64::INFINITY, u8::MAX);

pub trait Walls<const D: usize>: Send {
    /// Earliest wall contact after now: (time from now, wall id), or [`NO_WALL`].
    fn predict<S: Streaming<D>>(&self, stream: &S, r: &Vect<D>, v: &Vect<D>) -> (f64, u8);
    /// Apply the wall rule of `wall` to a particle at contact.
    fn collide(&mut self, wall: u8, r: &mut Vect<D>, v: &mut Vect<D>, rng: &mut EngineRng);
    /// Whether a centre at `r` lies beyond a contact surface by more than [`OUTSIDE_SLACK`]:
    /// a particle the walls let through (checked at snapshots, never in the event loop).
    fn outside(&self, _r: &Vect<D>) -> bool {
        false
    }
}

/// Distance beyond a contact surface, in d, before a centre counts as outside the walls:
/// far above the round-off of a contact position, far below any real escape.
pub const OUTSIDE_SLACK: f64 = 1e-9;

/// Fully periodic systems.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoWalls;

impl<const D: usize> Walls<D> for NoWalls {
    #[inline(always)]
    fn predict<S: Streaming<D>>(&self, _: &S, _: &Vect<D>, _: &Vect<D>) -> (f64, u8) {
        NO_WALL
    }

    fn collide(&mut self, _: u8, _: &mut Vect<D>, _: &mut Vect<D>, _: &mut EngineRng) {}
}

/// The channel's flat walls at y = +-W/2 with rule (2.6): c_x' = -beta_w c_x,
/// c_y' = -e_w c_y. Wall 0 is the lower wall, 1 the upper.
#[derive(Clone, Copy, Debug)]
pub struct ChannelWalls {
    /// Centre coordinate at contact, W/2 - d/2.
    pub y_contact: f64,
    pub beta_w: f64,
    pub e_w: f64,
}

impl Walls<2> for ChannelWalls {
    #[inline(always)]
    fn predict<S: Streaming<2>>(&self, stream: &S, r: &Vect<2>, v: &Vect<2>) -> (f64, u8) {
        if v[1] == 0.0 {
            return NO_WALL;
        }
        let (t, up) = stream.slab_exit(1, r[1], v[1], -self.y_contact, self.y_contact);
        (t, up as u8)
    }

    #[inline(always)]
    fn outside(&self, r: &Vect<2>) -> bool {
        r[1].abs() > self.y_contact + OUTSIDE_SLACK
    }

    fn collide(&mut self, wall: u8, r: &mut Vect<2>, v: &mut Vect<2>, _: &mut EngineRng) {
        r[1] = if wall == 1 {
            self.y_contact
        } else {
            -self.y_contact
        };
        v[0] *= -self.beta_w;
        v[1] = if wall == 1 {
            -self.e_w * v[1].abs()
        } else {
            self.e_w * v[1].abs()
        };
    }
}

/// What a radial wall (either cylinder) does to a particle that meets it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WallRule {
    /// Thermal re-emission (3.7)-(3.10) at the wall temperature, moving with the cylinder.
    Thermal,
    /// Elastic specular reflection (Minguito & Meerson 2007 variant): the cylinder's
    /// rotation does not enter.
    Specular,
    /// Rule (2.6) (thesis line 366, e_w = 1 as line 368 sets it) in the wall's frame: the
    /// normal component of the velocity relative to the wall is reversed, and every tangential
    /// one (azimuthal, and axial in 3D) multiplied by -`beta_w`.
    Rough { beta_w: f64 },
}

/// Coaxial circular walls about the z axis (2D annulus, or the radial walls of the 3D
/// cylinder), with optional reflecting axial ends for D = 3 (3.16)-(3.18).
/// Wall 0 is the inner cylinder, 1 the outer, 2 and 3 the lower and upper ends.
/// Each cylinder follows its own [`WallRule`] and turns counter-clockwise at its own angular
/// speed, its surface moving at `omega_in R_i` or `omega_out R_o` (the physical radii).
#[derive(Clone, Copy, Debug)]
pub struct RadialWalls {
    pub r_in: f64,
    pub r_out: f64,
    /// Contact radii of particle centres: R_i + d/2 and R_o - d/2.
    pub a: f64,
    pub b: f64,
    pub omega_in: f64,
    pub omega_out: f64,
    pub t_wall: f64,
    pub inner: WallRule,
    pub outer: WallRule,
    /// Contact planes z = d/2 and z = L - d/2 of reflecting ends, or `None` when periodic.
    pub ends: Option<(f64, f64)>,
}

impl RadialWalls {
    /// Thermal re-emission (3.9)-(3.10): normal speed from (3.7) along `inward` (a unit
    /// vector in the xy plane), tangential and axial Gaussian at T_w, plus the wall speed
    /// along `inward` rotated by +90 degrees.
    fn thermal<const D: usize>(
        &self,
        inward: Vect<D>,
        wall_speed: f64,
        v: &mut Vect<D>,
        rng: &mut EngineRng,
    ) {
        let sd = self.t_wall.sqrt();
        let vn = rayleigh(rng, self.t_wall);
        let vt = sd * gauss(rng) + wall_speed;
        // Tangent: inward rotated by +90 degrees about z is the counter-clockwise direction
        // for the inner wall (inward = +r_hat), so a positive omega turns counter-clockwise.
        let (tx, ty) = (-inward[1], inward[0]);
        v[0] = vn * inward[0] + vt * tx;
        v[1] = vn * inward[1] + vt * ty;
        if D == 3 {
            v[2] = sd * gauss(rng);
        }
    }

    /// Specular reflection off the wall with unit normal `inward` (towards the particles),
    /// applied only to a particle moving out through it.
    fn specular<const D: usize>(inward: Vect<D>, v: &mut Vect<D>) {
        let vn = v[0] * inward[0] + v[1] * inward[1];
        if vn < 0.0 {
            v[0] -= 2.0 * vn * inward[0];
            v[1] -= 2.0 * vn * inward[1];
        }
    }

    /// Rule (2.6) in the frame of a wall whose surface moves at `wall_speed` along `inward`
    /// rotated by +90 degrees: relative tangential components times -`beta_w` (the axial one
    /// too, the wall having no axial motion), the relative normal component reversed with
    /// e_w = 1 and sent towards the particles (as the channel walls do).
    fn rough<const D: usize>(inward: Vect<D>, wall_speed: f64, beta_w: f64, v: &mut Vect<D>) {
        let (tx, ty) = (-inward[1], inward[0]);
        let vn = (v[0] * inward[0] + v[1] * inward[1]).abs();
        let vt = wall_speed - beta_w * (v[0] * tx + v[1] * ty - wall_speed);
        v[0] = vn * inward[0] + vt * tx;
        v[1] = vn * inward[1] + vt * ty;
        if D == 3 {
            v[2] *= -beta_w;
        }
    }
}

impl<const D: usize> Walls<D> for RadialWalls {
    #[inline(always)]
    fn predict<S: Streaming<D>>(&self, stream: &S, r: &Vect<D>, v: &Vect<D>) -> (f64, u8) {
        let (px, py, vx, vy) = (r[0], r[1], v[0], v[1]);
        let p2 = px * px + py * py;
        let a = vx * vx + vy * vy;
        let bb = px * vx + py * vy;
        let mut best = NO_WALL;
        if let Some(t) = enter_circle_time(bb, a, p2 - self.a * self.a) {
            best = (t, 0);
        }
        let t_out = exit_circle_time(bb, a, p2 - self.b * self.b);
        if t_out < best.0 {
            best = (t_out, 1);
        }
        if D == 3 {
            if let Some((lo, hi)) = self.ends {
                if v[2] != 0.0 {
                    let (t, up) = stream.slab_exit(2, r[2], v[2], lo, hi);
                    if t < best.0 {
                        best = (t, 2 + up as u8);
                    }
                }
            }
        }
        best
    }

    fn outside(&self, r: &Vect<D>) -> bool {
        let rho = r[0].hypot(r[1]);
        let radial = rho < self.a - OUTSIDE_SLACK || rho > self.b + OUTSIDE_SLACK;
        let axial = D == 3
            && self
                .ends
                .is_some_and(|(lo, hi)| r[2] < lo - OUTSIDE_SLACK || r[2] > hi + OUTSIDE_SLACK);
        radial || axial
    }

    fn collide(&mut self, wall: u8, r: &mut Vect<D>, v: &mut Vect<D>, rng: &mut EngineRng) {
        match wall {
            0 | 1 => {
                let rho = (r[0] * r[0] + r[1] * r[1]).sqrt();
                let target = if wall == 0 { self.a } else { self.b };
                let (ux, uy) = (r[0] / rho, r[1] / rho);
                r[0] = ux * target;
                r[1] = uy * target;
                let mut inward = Vect::<D>::zeros();
                let sign = if wall == 0 { 1.0 } else { -1.0 };
                inward[0] = sign * ux;
                inward[1] = sign * uy;
                // The surface speed along inward rotated by +90 degrees: counter-clockwise
                // at the inner wall, clockwise at the outer one.
                let (rule, wall_speed) = if wall == 0 {
                    (self.inner, self.omega_in * self.r_in)
                } else {
                    (self.outer, -(self.omega_out * self.r_out))
                };
                match rule {
                    WallRule::Thermal => self.thermal(inward, wall_speed, v, rng),
                    WallRule::Specular => Self::specular(inward, v),
                    WallRule::Rough { beta_w } => Self::rough(inward, wall_speed, beta_w, v),
                }
            }
            _ => {
                if let Some((lo, hi)) = self.ends {
                    if wall == 3 {
                        r[2] = hi;
                        v[2] = -v[2].abs();
                    } else {
                        r[2] = lo;
                        v[2] = v[2].abs();
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::random::rng_from_seed;
    use nalgebra::vector;

    fn walls(inner: WallRule, outer: WallRule, omega: (f64, f64)) -> RadialWalls {
        RadialWalls {
            r_in: 10.0,
            r_out: 20.0,
            a: 10.5,
            b: 19.5,
            omega_in: omega.0,
            omega_out: omega.1,
            t_wall: 1.0,
            inner,
            outer,
            ends: None,
        }
    }

    /// Rule (2.6) in the wall's frame at the inner wall, contact at (a, 0, z) where the
    /// surface moves at omega R_i along +y: with beta_w = 1 the velocity relative to the
    /// wall is reversed in every component (bounce-back); with beta_w = -1 only the normal
    /// one (specular, the same as the specular rule whatever the wall speed); beta_w = 0.5
    /// halves and reverses the tangential relative components. Exact arithmetic on these
    /// values, so equality is exact.
    #[test]
    fn rough_rule_acts_in_the_wall_frame() {
        let mut rng = rng_from_seed(1);
        let speed = 0.5 * 10.0;
        for (beta_w, expect) in [
            (1.0, vector![1.0, 2.0 * speed - 3.0, -2.0]),
            (-1.0, vector![1.0, 3.0, 2.0]),
            (0.5, vector![1.0, speed - 0.5 * (3.0 - speed), -1.0]),
        ] {
            let mut w = walls(WallRule::Rough { beta_w }, WallRule::Thermal, (0.5, 0.0));
            let mut r = vector![10.5, 0.0, 4.0];
            let mut v = vector![-1.0, 3.0, 2.0];
            Walls::<3>::collide(&mut w, 0, &mut r, &mut v, &mut rng);
            assert_eq!(v, expect, "beta_w = {beta_w}");
        }
        let mut spec = walls(WallRule::Specular, WallRule::Thermal, (0.5, 0.0));
        let (mut r, mut v) = (vector![10.5, 0.0, 4.0], vector![-1.0, 3.0, 2.0]);
        Walls::<3>::collide(&mut spec, 0, &mut r, &mut v, &mut rng);
        assert_eq!(v, vector![1.0, 3.0, 2.0]);
    }

    /// The outer wall turning counter-clockwise at omega_out: at contact (0, b) its surface
    /// moves along -x at u = omega_out R_o. A perfectly rough wall (beta_w = 1) sends a
    /// particle without tangential motion back with tangential velocity -2u (its velocity
    /// relative to the wall reversed); a particle moving with the wall keeps its tangential
    /// velocity, its normal one reversed.
    #[test]
    fn rough_outer_wall_turns_counter_clockwise() {
        let mut rng = rng_from_seed(2);
        let mut w = walls(
            WallRule::Thermal,
            WallRule::Rough { beta_w: 1.0 },
            (0.0, 0.25),
        );
        let u = 0.25 * 20.0;
        let mut r = vector![0.0, 19.5];
        let mut v = vector![0.0, 1.0];
        Walls::<2>::collide(&mut w, 1, &mut r, &mut v, &mut rng);
        assert_eq!(v, vector![-2.0 * u, -1.0]);
        let mut v = vector![-u, 1.0];
        Walls::<2>::collide(&mut w, 1, &mut r, &mut v, &mut rng);
        assert_eq!(v, vector![-u, -1.0]);
    }

    /// A thermal outer wall turning at omega_out re-emits with mean tangential velocity
    /// omega_out R_o counter-clockwise: the mean over 20000 emissions at (b, 0) of v_y is
    /// omega_out R_o within 5 standard errors of the unit-variance Gaussian part.
    #[test]
    fn thermal_outer_wall_carries_its_speed() {
        let mut rng = rng_from_seed(3);
        let mut w = walls(WallRule::Thermal, WallRule::Thermal, (0.0, 0.1));
        let n = 20000;
        let mut sum = 0.0;
        for _ in 0..n {
            let (mut r, mut v) = (vector![19.5, 0.0], vector![1.0, 0.0]);
            Walls::<2>::collide(&mut w, 1, &mut r, &mut v, &mut rng);
            assert!(v[0] < 0.0);
            sum += v[1];
        }
        let mean = sum / n as f64;
        assert!((mean - 2.0).abs() < 5.0 / (n as f64).sqrt(), "mean {mean}");
    }
}
