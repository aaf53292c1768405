//! Numerically stable roots of the quadratics that give event times.

/// Time until two spheres at relative position `r` (|r| = separation), relative velocity `v`,
/// first touch at distance `sigma`, from (2.4)-(2.5) written in the cancellation-free form
/// t = c / (-b + sqrt(b^2 - a c)) with a = v.v, b = r.v, c = r.r - sigma^2.
/// Returns `(meets, t)`: receding pairs (b >= 0) and misses do not meet; approaching pairs
/// that round-off left touching or overlapping (c <= 0) meet at once (t = 0).
///
/// Branch-free: the root is computed whether or not the pair meets and selected by `meets`.
/// The signs of b and of the discriminant are close to random from one candidate to the
/// next, so the branches mispredicted; this form measured 4-9 % more collisions/s in 3D and
/// in the channel, and gives the same bits as the branching form (see the tests). Where the
/// caller folds `meets` into one more condition, LLVM may still branch around the root (it
/// does in the list-mode candidate loop, rustc 1.95); forcing the select there with an
/// integer mask measured no faster at nu = 0.49, so the loop waits on its loads, not on
/// that branch.
#[inline(always)]
pub fn pair_contact_time(b: f64, a: f64, c: f64) -> (bool, f64) {
    let disc = b * b - a * c;
    // For c <= 0 (and b < 0) the quotient is <= 0, and the clamp makes it 0.
    let t = (c / (-b + disc.max(0.0).sqrt())).max(0.0);
    ((b < 0.0) & (disc > 0.0), t)
}

/// Time until a point at squared cylindrical radius `p2 = |p|^2` moving with `b = p.v`,
/// `a = |v|^2` (all in the plane normal to the axis) reaches radius `R` from inside
/// (`c = p2 - R^2 <= 0` normally): the larger root of a t^2 + 2 b t + c = 0.
/// A point round-off left outside (c > 0) and moving outward hits at once.
#[inline(always)]
pub fn exit_circle_time(b: f64, a: f64, c: f64) -> f64 {
    if a <= 0.0 {
        return f64::INFINITY;
    }
    if c >= 0.0 && b >= 0.0 {
        return 0.0;
    }
    let disc = (b * b - a * c).max(0.0);
    let s = disc.sqrt();
    // (-b + s) / a for b <= 0; for b > 0, -b - s < 0 and c < 0: the positive root without
    // cancellation, c / (-b - s). Selected, then divided once: the sign of b is close to
    // random (a particle's heading relative to its list centre), so a branch on it
    // mispredicted.
    let outward = b > 0.0;
    let num = if outward { c } else { -b + s };
    let den = if outward { -b - s } else { a };
    num / den
}

/// Time until a point outside the circle of radius `R` (c = p2 - R^2 >= 0) moving inward
/// (b < 0) reaches it: the smaller root. `None` when it misses or moves outward.
#[inline(always)]
pub fn enter_circle_time(b: f64, a: f64, c: f64) -> Option<f64> {
    if b >= 0.0 {
        return None;
    }
    if c <= 0.0 {
        return Some(0.0);
    }
    let disc = b * b - a * c;
    if disc <= 0.0 {
        return None;
    }
    Some(c / (-b + disc.sqrt()))
}

/// Time for x(t) = x0 + u t + h t^2 / 2 (h >= 0) to rise by `up > 0` (reach x0 + up) or to fall
/// by `down > 0` (reach x0 - down), whichever happens first; returns (time, reached_upper).
/// Cancellation-free forms of the quadratic roots.
#[inline(always)]
pub fn parabolic_exit(u: f64, h: f64, up: f64, down: f64) -> (f64, bool) {
    let up = up.max(0.0);
    let down = down.max(0.0);
    if h == 0.0 {
        return if u > 0.0 {
            (up / u, true)
        } else if u < 0.0 {
            (down / -u, false)
        } else {
            (f64::INFINITY, true)
        };
    }
    if u < 0.0 {
        let disc = u * u - 2.0 * h * down;
        if disc >= 0.0 {
            return (2.0 * down / (-u + disc.sqrt()), false);
        }
        // Turns around before the lower face: rises to the upper one.
        return ((-u + (u * u + 2.0 * h * up).sqrt()) / h, true);
    }
    (2.0 * up / (u + (u * u + 2.0 * h * up).sqrt()), true)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Head-on approach from distance 3 at relative speed 1: contact after 2 time units.
    #[test]
    fn head_on_contact() {
        let (meets, t) = pair_contact_time(-3.0, 1.0, 9.0 - 1.0);
        assert!(meets && (t - 2.0).abs() < 1e-15);
    }

    /// A pair that round-off left overlapping by 1e-12 while approaching collides at once;
    /// the same pair receding never collides.
    #[test]
    fn touching_pairs() {
        assert_eq!(pair_contact_time(-1e-3, 1.0, -1e-12), (true, 0.0));
        assert!(!pair_contact_time(1e-3, 1.0, -1e-12).0);
    }

    /// Nearly grazing approach: the stable form keeps full relative precision where the
    /// textbook form (-b - sqrt(disc))/a loses all digits.
    #[test]
    fn grazing_precision() {
        let (b, a, c) = (-1.0, 1.0, 1e-10);
        let (_, t) = pair_contact_time(b, a, c);
        let exact = 5.000000000125e-11;
        assert!(((t - exact) / exact).abs() < 1e-12);
    }

    /// The branch-free form selects exactly what the branching one computes (the same root
    /// as [`enter_circle_time`], written with branches): the same
    /// verdict and the same bits of the time, over random pairs near and far, approaching
    /// and receding, touching and overlapping, and the edge cases b = 0, c = 0, a = 0.
    #[test]
    fn branch_free_contact_matches_branching_form() {
        let mut next = crate::engine::test_lcg(7);
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let mut cases = vec![
            (0.0, 1.0, 1.0),
            (-1.0, 1.0, 0.0),
            (-1.0, 0.0, 1.0),
            (-0.0, 1.0, -1.0),
        ];
        for _ in 0..100_000 {
            let scale = 10f64.powf(-12.0 * unit());
            let (b, a, c) = (
                2.0 * unit() - 1.0,
                2.0 * unit(),
                (2.0 * unit() - 0.2) * scale,
            );
            cases.push((b, a, c));
        }
        for (b, a, c) in cases {
            let (meets, t) = pair_contact_time(b, a, c);
            match enter_circle_time(b, a, c) {
                Some(expected) => assert!(meets && t == expected, "{b} {a} {c}"),
                None => assert!(!meets, "{b} {a} {c}"),
            }
        }
    }

    /// From rest under an acceleration h = 1 the point rises by 0.5 at t = 1.
    #[test]
    fn parabolic_rise_from_rest() {
        let (t, up) = parabolic_exit(0.0, 1.0, 0.5, 0.5);
        assert!(up && (t - 1.0).abs() < 1e-15);
    }

    /// Thrown backwards with u = -1 against h = 1 it turns before a face 1 below (needs 0.5),
    /// and reaches the face 0.5 above at t = 1 + sqrt(2).
    #[test]
    fn parabolic_turnaround() {
        let (t, up) = parabolic_exit(-1.0, 1.0, 0.5, 1.0);
        assert!(up && (t - (1.0 + 2f64.sqrt())).abs() < 1e-14);
        let (t2, up2) = parabolic_exit(-1.0, 1.0, 0.5, 0.25);
        assert!(!up2 && (t2 - (1.0 - 0.5f64.sqrt())).abs() < 1e-14);
    }

    /// Chord through a unit circle from the centre along x: exit at t = 1.
    #[test]
    fn circle_exit_from_centre() {
        assert!((exit_circle_time(0.0, 1.0, -1.0) - 1.0).abs() < 1e-15);
        assert!((exit_circle_time(0.5, 1.0, -0.75) - 0.5).abs() < 1e-15);
    }

    /// The selected-then-divided exit root gives the same bits as the branching form it
    /// replaced, over random points inside the circle (c < 0) moving in and out, close to
    /// the edge and far from it, and at b = 0 and b = -0.
    #[test]
    fn branch_free_exit_matches_branching_form() {
        let branching = |b: f64, a: f64, c: f64| {
            let s = (b * b - a * c).max(0.0).sqrt();
            if b <= 0.0 {
                (-b + s) / a
            } else {
                c / (-b - s)
            }
        };
        let mut next = crate::engine::test_lcg(11);
        let mut unit = move || (next() >> 11) as f64 / (1u64 << 53) as f64;
        let mut cases = vec![(0.0, 1.0, -1.0), (-0.0, 2.0, -0.5), (1e-300, 1.0, -1e-300)];
        for _ in 0..100_000 {
            let scale = 10f64.powf(-12.0 * unit());
            cases.push((2.0 * unit() - 1.0, 0.01 + 2.0 * unit(), -unit() * scale));
        }
        for (b, a, c) in cases {
            let t = exit_circle_time(b, a, c);
            assert_eq!(t.to_bits(), branching(b, a, c).to_bits(), "{b} {a} {c}");
        }
    }
}
