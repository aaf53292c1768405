//! Temperature bimodality in gravity-driven Poiseuille flow of a heated granular gas:
//! the O(g^2) kinetic-model result of Tij & Santos (2004), J. Stat. Phys. 117, 901-928
//! (arXiv cond-mat/0405198), compared with simulation in thesis sec. 2.5.3-2.5.4,
//! Figs. 2.17(c) and 2.18(a), eqs. (2.21), (2.25), (2.26).
//!
//! **Status: reconstruction.** The paper's full text was not available to us (only its
//! abstract). The coefficients below come from a reconstruction of its model, checked here as
//! follows (see the tests):
//!
//! * Model. Steady BGK-type kinetic equation for inelastic hard spheres (Brey, Dufty & Santos,
//!   J. Stat. Phys. 97, 281 (1999)): collision operator -beta nu (f - f_l) + (zeta/2)
//!   d/dv . ((v - u) f) with nu = p/eta_0 (eta_0 the elastic Navier-Stokes viscosity),
//!   beta = (1 + e)/2, local cooling rate zeta = zeta* nu, zeta* = (d + 2)(1 - e^2)/(4d); a
//!   white-noise thermostat -(xi^2/2) d^2 f/dv^2 whose strength balances the cooling locally,
//!   xi^2 = zeta T; gravity g along x, walls normal to y. gamma = zeta*/beta
//!   = (d + 2)(1 - e)/(2d). In these variables the O(g^2) normal solution reads
//!
//!   T(y)/T_0 = 1 + A_2 (g y/T_0)^2 - A_4 (g y/T_0)^2 (beta nu_0 y)^2/T_0        (m = 1)
//!
//!   with [`a2`] and [`a4`] below (d = 2 and 3).
//! * Verified independently, by solving this model's O(g^2) normal solution with computer
//!   algebra (`tij_santos_derivation.py` next to this file: Hermite-polynomial form of the
//!   kinetic equation, iteration, self-consistency of n, u, T), with exact rational agreement:
//!   the elastic BGK values A_2 = 19/25, A_4 = 1/30 for d = 3 (Tij & Santos, J. Stat. Phys. 76,
//!   1399 (1994); their pressure coefficient 6/5 also comes out) and A_2 = 5/4, A_4 = 1/24 for
//!   d = 2; and for d = 3 at e = 1/2 (A_2 = 7531/10725, A_4 beta^2 = 221/5120) and e = 1/5
//!   (A_2 = 362/525, A_4 beta^2 = 1/25) and for d = 2 at e = 1/2 (A_2 = 127/112,
//!   A_4 beta^2 = 63/1024), the values of the formulas below. A_4(gamma) is also the Navier-Stokes term: with stress and heat flux
//!   relaxing at beta nu (1 + gamma) and beta nu (1 + 3 gamma/2), eta = p/(beta nu (1 + gamma))
//!   and kappa = ((d + 2)/2) p/(beta nu (1 + 3 gamma/2)), and the NS energy balance
//!   kappa T'' = -eta (u')^2, eta u' = -rho g y, integrates to
//!   A_4 = (1 + gamma)(2 + 3 gamma)/(12 (d + 2)), i.e. /60 for d = 3 and /48 for d = 2.
//! * Not verified: that this is exactly Tij & Santos's model. In particular the heating is
//!   assumed to balance the cooling locally (xi^2 = zeta T at every y); with a spatially
//!   uniform noise strength the O(g^2) energy balance acquires a source term proportional to
//!   the density and temperature deviations and the computer-algebra solve finds no
//!   polynomial profile (up to degree 6 in y) at all. Also unverified: their definition of lambda_0 (see below).
//!
//! Thesis normalisation. (2.25) defines Fr_0 = g lambda_0/v_0^2 = Kn_0/(2 T_0), i.e.
//! v_0^2 = 2 T_0/m (T in units of g W, lengths in W), and (2.26) states
//! Delta T/Fr_0^2 = A_2'^2/(4 A_4') for a profile written as
//! T/T_0 = 1 + A_2' Fr_0^2 (y/lambda_0)^2 - A_4' Fr_0^2 (y/lambda_0)^4. With Tij & Santos's
//! mean free path lambda_0 = v_0/nu_0 (our reading: nu_0 = p_0/eta_0, not beta nu_0):
//! g y/T_0 = 2 Fr_0 (y/lambda_0) and (beta nu_0 y)^2/T_0 = 2 beta^2 (y/lambda_0)^2, so
//! A_2' = 4 A_2 and A_4' = 8 beta^2 A_4, and
//!
//!   Delta T/Fr_0^2 = A_2^2/(2 beta^2 A_4)          ([`excess_temperature_over_fr0_sq`]),
//!
//! four times A_2'^2/(4 A_4') would be wrong by the factor the v_0^2 = 2 T_0 convention
//! carries. At e = 1, d = 3 this is 8.664; it falls to a minimum 5.667 at e = 0.413 and rises
//! below, as the thesis reports for Tij & Santos (minimum near e ~ 0.4-0.5, sec. 2.5.3). In
//! the reconstruction's own variables (Froude number built on beta nu_0 and sqrt(T_0)) the
//! ratio [`normalised_excess_temperature`] = A_2^2/(4 A_4) is instead monotonic in e, so the
//! thesis's curve identifies the nu_0-based normalisation above. The simulation's lambda_0
//! (measured, hard-disk) is not Tij & Santos's v_0 eta_0/p_0: for dilute hard disks the latter
//! is 2/sqrt(pi) = 1.128 times the Maxwell mean free path ([`bgk_lambda_over_maxwell`]), a
//! factor 1.27 in Delta T/Fr_0^2; a stage must state which lambda_0 it uses.

/// beta = (1 + e)/2, the BGK relaxation-rate factor of the Brey-Dufty-Santos model.
pub fn beta(e: f64) -> f64 {
    (1.0 + e) / 2.0
}

/// Reduced cooling rate zeta* = zeta/nu = (d + 2)(1 - e^2)/(4 d) in units of nu = p/eta_0
/// (Gaussian approximation; equals (1 - e^2) omega_E/d of `enskog::cooling_rate` at
/// a_2 = 0 divided by p/eta_0 for the dilute hard-sphere viscosity).
pub fn zeta_star(e: f64, d: usize) -> f64 {
    let d = d as f64;
    (d + 2.0) * (1.0 - e * e) / (4.0 * d)
}

/// gamma = zeta*/beta = (d + 2)(1 - e)/(2 d).
pub fn gamma(e: f64, d: usize) -> f64 {
    zeta_star(e, d) / beta(e)
}

/// Coefficient A_2 of the quadratic (non-Navier-Stokes) term of T(y)/T_0 in the
/// reconstruction's variables (module documentation): d = 3:
/// (98 gamma^2 + 119 gamma + 38)/(25 (2 gamma + 1)(3 gamma + 2)); d = 2:
/// (25 gamma^2 + 31 gamma + 10)/(4 (2 gamma + 1)(3 gamma + 2)). Checked against the model's
/// O(g^2) solution at e = 1 and 1/2 (d = 2, 3) and e = 1/5 (d = 3) (module documentation).
pub fn a2(e: f64, d: usize) -> f64 {
    let g = gamma(e, d);
    let denom = (2.0 * g + 1.0) * (3.0 * g + 2.0);
    match d {
        3 => (98.0 * g * g + 119.0 * g + 38.0) / (25.0 * denom),
        2 => (25.0 * g * g + 31.0 * g + 10.0) / (4.0 * denom),
        _ => panic!("tij_santos::a2: dimension {d} is not 2 or 3"),
    }
}

/// Coefficient A_4 of the quartic (Navier-Stokes) term of T(y)/T_0 in the reconstruction's
/// variables: (1 + gamma)(2 + 3 gamma)/(12 (d + 2)), i.e. /60 for d = 3 and /48 for d = 2
/// (derived in the module documentation from the model's NS transport coefficients).
pub fn a4(e: f64, d: usize) -> f64 {
    assert!(
        d == 2 || d == 3,
        "tij_santos::a4: dimension {d} is not 2 or 3"
    );
    let g = gamma(e, d);
    (1.0 + g) * (2.0 + 3.0 * g) / (12.0 * (d as f64 + 2.0))
}

/// A_2^2/(4 A_4): Delta T (2.21) divided by the square of the Froude number built on the
/// reconstruction's scales, G = g/(beta nu_0 sqrt(T_0/m)). Not the thesis's normalisation
/// (that is [`excess_temperature_over_fr0_sq`]); monotonic in e.
pub fn normalised_excess_temperature(e: f64, d: usize) -> f64 {
    a2(e, d).powi(2) / (4.0 * a4(e, d))
}

/// The thesis's normalised excess temperature (2.26), Delta T/Fr_0^2 with Fr_0 of (2.25) and
/// lambda_0 = sqrt(2 T_0/m)/nu_0: A_2^2/(2 beta^2 A_4) (module documentation for the
/// conversion). 8.664 at e = 1 for d = 3 (18.75 for d = 2), minimum near e = 0.41 (d = 3).
pub fn excess_temperature_over_fr0_sq(e: f64, d: usize) -> f64 {
    a2(e, d).powi(2) / (2.0 * beta(e).powi(2) * a4(e, d))
}

/// Position of the temperature maxima in units of lambda_0 = sqrt(2 T_0/m)/nu_0:
/// T/T_0 = 1 + a Y^2 - b Y^4 with a = 4 A_2 Fr_0^2, b = 8 beta^2 A_4 Fr_0^2 peaks at
/// Y_max^2 = a/(2 b), so Y_max = sqrt(A_2/A_4)/(2 beta), independent of Fr_0 at this order
/// (2.39 mean free paths at e = 1, d = 3).
pub fn y_max_over_lambda0(e: f64, d: usize) -> f64 {
    (a2(e, d) / a4(e, d)).sqrt() / (2.0 * beta(e))
}

/// T(y)/T_0 = 1 + 4 A_2 Fr_0^2 Y^2 - 8 beta^2 A_4 Fr_0^2 Y^4 at Y = y/lambda_0 (thesis
/// normalisation, lambda_0 = sqrt(2 T_0/m)/nu_0), valid for Fr_0 << 1 and Y = O(1).
pub fn temperature_profile(e: f64, d: usize, fr0: f64, y_over_lambda0: f64) -> f64 {
    let y2 = y_over_lambda0 * y_over_lambda0;
    let f2 = fr0 * fr0;
    1.0 + 4.0 * a2(e, d) * f2 * y2 - 8.0 * beta(e).powi(2) * a4(e, d) * f2 * y2 * y2
}

/// Ratio of Tij & Santos's mean free path v_0/nu_0 = sqrt(2 T/m) eta_0/p to the dilute
/// Maxwell mean free path (`enskog::mean_free_path` at g = 1), using the first-Sonine
/// Boltzmann viscosities eta_0 = (1/(2 sigma)) sqrt(m T/pi) (disks; Gass, J. Chem. Phys. 54,
/// 1898 (1971)) and (5/(16 sigma^2)) sqrt(m T/pi) (spheres; Chapman & Cowling): 2/sqrt(pi)
/// for d = 2, 5 sqrt(pi)/8 for d = 3.
pub fn bgk_lambda_over_maxwell(d: usize) -> f64 {
    let sqrt_pi = std::f64::consts::PI.sqrt();
    match d {
        2 => 2.0 / sqrt_pi,
        3 => 5.0 * sqrt_pi / 8.0,
        _ => panic!("bgk_lambda_over_maxwell: dimension {d} is not 2 or 3"),
    }
}

/// Delta T/Fr_0^2 with Fr_0 built on the measured (Maxwell-like) mean free path instead of
/// v_0/nu_0, as simulations measure it: [`excess_temperature_over_fr0_sq`] times
/// (lambda_TS/lambda_Maxwell)^2 ([`bgk_lambda_over_maxwell`]; 4/pi for disks).
pub fn ratio_on_maxwell_lambda(e: f64, d: usize) -> f64 {
    excess_temperature_over_fr0_sq(e, d) * bgk_lambda_over_maxwell(d).powi(2)
}

/// The e in (0, 1] (on a 1e-3 grid) where [`excess_temperature_over_fr0_sq`] is smallest.
pub fn minimum_e(d: usize) -> f64 {
    let f = |e: f64| excess_temperature_over_fr0_sq(e, d);
    (1..=1000)
        .map(|i| i as f64 / 1000.0)
        .min_by(|a, b| f(*a).total_cmp(&f(*b)))
        .unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_the_maxwell_mean_free_path_the_ratio_is_four_over_pi_larger_for_disks() {
        // d = 2, e = 1: A_2 = 5/4, A_4 = 1/24, beta = 1 -> A_2^2/(2 A_4) = 18.75 on
        // lambda_TS = v_0/nu_0; on the Maxwell mean free path (lambda_TS/lambda_M = 2/sqrt(pi))
        // Fr_0 is smaller by that factor, so Delta T/Fr_0^2 is larger by 4/pi.
        let expect = 18.75 * 4.0 / std::f64::consts::PI;
        assert!((ratio_on_maxwell_lambda(1.0, 2) - expect).abs() < 1e-12);
        // The reconstruction falls as e_n decreases from 1 (the trend the thesis contradicts).
        assert!(ratio_on_maxwell_lambda(0.9, 2) < ratio_on_maxwell_lambda(1.0, 2));
        let e_min = minimum_e(3);
        assert!((0.4..0.42).contains(&e_min), "d = 3 minimum at {e_min}");
    }
    use crate::theory::enskog;

    #[test]
    fn elastic_limit_is_the_bgk_result() {
        // e = 1: gamma = 0, beta = 1, and the coefficients must be the elastic BGK values
        // A_2 = 19/25, A_4 = 1/30 (d = 3; Tij & Santos 1994) and 5/4, 1/24 (d = 2; our
        // moment-hierarchy solution). Exact rationals, so round-off tolerance.
        assert_eq!(gamma(1.0, 3), 0.0);
        assert!((a2(1.0, 3) - 19.0 / 25.0).abs() < 1e-15);
        assert!((a4(1.0, 3) - 1.0 / 30.0).abs() < 1e-15);
        assert!((a2(1.0, 2) - 5.0 / 4.0).abs() < 1e-15);
        assert!((a4(1.0, 2) - 1.0 / 24.0).abs() < 1e-15);
        // In the thesis normalisation the elastic profile is
        // 1 + (76/25) Fr^2 Y^2 - (4/15) Fr^2 Y^4 (d = 3), Delta T/Fr^2 = (76/25)^2/(16/15).
        let fr = 0.01;
        let y: f64 = 1.7;
        let expect = 1.0 + 76.0 / 25.0 * fr * fr * y * y - 4.0 / 15.0 * fr * fr * y.powi(4);
        assert!((temperature_profile(1.0, 3, fr, y) - expect).abs() < 1e-15);
        let ratio = (76.0f64 / 25.0).powi(2) / (16.0 / 15.0);
        assert!((excess_temperature_over_fr0_sq(1.0, 3) - ratio).abs() < 1e-12);
    }

    #[test]
    fn inelastic_values_match_the_computer_algebra_solution() {
        // tij_santos_derivation.py solves the model's O(g^2) normal solution exactly; at
        // e = 1/2 it gives t2 = 7531/10725, -t4 = 221/5120 and at e = 1/5 t2 = 362/525,
        // -t4 = 1/25 (d = 3); for d = 2 at e = 1/2, t2 = 127/112, -t4 = 63/1024. The closed
        // forms must reproduce these rationals to round-off.
        assert!((a2(0.5, 3) - 7531.0 / 10725.0).abs() < 1e-14);
        assert!((a4(0.5, 3) * beta(0.5).powi(2) - 221.0 / 5120.0).abs() < 1e-15);
        assert!((a2(0.2, 3) - 362.0 / 525.0).abs() < 1e-14);
        assert!((a4(0.2, 3) * beta(0.2).powi(2) - 1.0 / 25.0).abs() < 1e-15);
        assert!((a2(0.5, 2) - 127.0 / 112.0).abs() < 1e-14);
        assert!((a4(0.5, 2) * beta(0.5).powi(2) - 63.0 / 1024.0).abs() < 1e-15);
    }

    #[test]
    fn quartic_term_is_the_navier_stokes_one() {
        // A_4 = 1/(eta kappa) scaled: with eta = p/(beta nu (1 + gamma)) and
        // kappa = ((d + 2)/2) p/(beta nu (1 + 3 gamma/2)), kappa T'' = -(rho g y)^2/eta gives
        // (p = n = 1, m = 1) T/T_0 = 1 - (g y/T_0)^2 (beta nu y)^2/T_0 x
        // 2 (1 + gamma)(1 + 3 gamma/2)/(12 (d + 2)), the y^4/12 from integrating y^2 twice.
        for d in [2, 3] {
            for e in [1.0, 0.9, 0.5, 0.1] {
                let g = gamma(e, d);
                let ns = 2.0 * (1.0 + g) * (1.0 + 1.5 * g) / (12.0 * (d as f64 + 2.0));
                assert!((a4(e, d) - ns).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn thesis_normalised_excess_temperature_has_its_minimum_near_e_0_4() {
        // Thesis sec. 2.5.3: Tij & Santos's Delta T falls as e decreases from 1 until
        // e ~ 0.4-0.5, then rises. Scan e on a 1e-3 grid for the minimum of
        // A_2^2/(2 beta^2 A_4) (d = 3, their hard spheres): 0.413, inside [0.35, 0.5].
        let (e_min, _) = (1..1000)
            .map(|i| i as f64 / 1000.0)
            .map(|e| (e, excess_temperature_over_fr0_sq(e, 3)))
            .fold((f64::NAN, f64::INFINITY), |best, cur| {
                if cur.1 < best.1 {
                    cur
                } else {
                    best
                }
            });
        assert!((0.35..=0.5).contains(&e_min), "minimum at e = {e_min}");
        assert!(excess_temperature_over_fr0_sq(0.9, 3) < excess_temperature_over_fr0_sq(1.0, 3));
        assert!(excess_temperature_over_fr0_sq(0.1, 3) > excess_temperature_over_fr0_sq(0.4, 3));
    }

    #[test]
    fn reconstruction_normalisation_is_monotonic_instead() {
        // A_2^2/(4 A_4) (Froude number built on beta nu_0) decreases all the way to e -> 0,
        // which is why the thesis's non-monotonic curve points to the nu_0-based one.
        let values: Vec<f64> = (1..=100)
            .map(|i| normalised_excess_temperature(i as f64 / 100.0, 3))
            .collect();
        assert!(values.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn coefficients_stay_positive_and_bimodal() {
        // For every e in (0, 1] and d = 2, 3 both terms are positive (a local minimum at the
        // centre flanked by maxima) and the maxima sit a few mean free paths out.
        for d in [2, 3] {
            for i in 1..=100 {
                let e = i as f64 / 100.0;
                assert!(a2(e, d) > 0.0 && a4(e, d) > 0.0);
                assert!(normalised_excess_temperature(e, d) > 0.0);
                let y = y_max_over_lambda0(e, d);
                assert!((1.0..5.0).contains(&y), "e = {e}, d = {d}: y_max = {y}");
            }
        }
    }

    #[test]
    fn maximum_location_and_height_follow_from_the_profile() {
        // Delta T (2.21) and y_max from the closed forms must agree with the profile itself:
        // dT/dY = 0 at y_max and T(y_max)/T_0 - 1 = Fr_0^2 x excess_temperature_over_fr0_sq.
        let (e, d, fr) = (0.7, 3, 0.02);
        let y = y_max_over_lambda0(e, d);
        let h = 1e-4;
        let slope = (temperature_profile(e, d, fr, y + h) - temperature_profile(e, d, fr, y - h))
            / (2.0 * h);
        assert!(slope.abs() < 1e-10);
        let dt = temperature_profile(e, d, fr, y) - 1.0;
        assert!((dt / (fr * fr) - excess_temperature_over_fr0_sq(e, d)).abs() < 1e-9);
    }

    #[test]
    fn bgk_mean_free_path_ratio() {
        // v_0 eta_0/p over the Maxwell mean free path, recomputed from the viscosities at
        // n = 1, T = 1: 2D eta_0 = 1/(2 sqrt(pi)), 3D eta_0 = 5/(16 sqrt(pi)).
        let pi = std::f64::consts::PI;
        let lam2 = 2f64.sqrt() * (1.0 / (2.0 * pi.sqrt()));
        let lam3 = 2f64.sqrt() * (5.0 / (16.0 * pi.sqrt()));
        assert!(
            (lam2 / enskog::mean_free_path(1.0, 2, 1.0) - bgk_lambda_over_maxwell(2)).abs() < 1e-14
        );
        assert!(
            (lam3 / enskog::mean_free_path(1.0, 3, 1.0) - bgk_lambda_over_maxwell(3)).abs() < 1e-14
        );
    }

    #[test]
    fn zeta_star_is_the_hard_sphere_cooling_rate_over_p_over_eta() {
        // zeta* = zeta/(p/eta_0): with zeta = (1 - e^2) omega/3 (Gaussian), omega = 4 n sqrt(pi T)
        // and p/eta_0 = n T 16 sqrt(pi)/(5 sqrt(T)), zeta* = 5 (1 - e^2)/12 in 3D; in 2D,
        // omega = 2 n sqrt(pi T), p/eta_0 = 2 sqrt(pi) n sqrt(T), zeta* = (1 - e^2)/2.
        let e = 0.6;
        let (n, t) = (1.0, 1.0);
        let z3 =
            enskog::cooling_rate(e, n, t, 3, 1.0) / (1.0 + 3.0 * enskog::sonine_a2(e, 3) / 16.0);
        let z2 =
            enskog::cooling_rate(e, n, t, 2, 1.0) / (1.0 + 3.0 * enskog::sonine_a2(e, 2) / 16.0);
        let pi = std::f64::consts::PI;
        assert!((z3 / (16.0 * pi.sqrt() / 5.0) - zeta_star(e, 3)).abs() < 1e-14);
        assert!((z2 / (2.0 * pi.sqrt()) - zeta_star(e, 2)).abs() < 1e-14);
    }
}
