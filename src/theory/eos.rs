//! Equations of state and contact values of the pair correlation for hard disks and spheres,
//! as functions of the packing (area or volume) fraction nu. Used to check the engine's
//! collisional virial in the periodic box and for Enskog corrections (see `enskog`).
//!
//! The virial route ties the two: Z = P/(n T) = 1 + 2^(D-1) nu g(sigma) in D dimensions
//! (Z = 1 + 2 nu g for disks, 1 + 4 nu g for spheres); both pairs below satisfy it exactly
//! (for Henderson: Z - 1 = (2 nu - 7 nu^2/8)/(1 - nu)^2 = 2 nu g), which the tests check.

/// Henderson (1975) compressibility factor of hard disks, Z = (1 + nu^2/8)/(1 - nu)^2
/// (D. Henderson, Mol. Phys. 30, 971 (1975), eq. (5); nu the area fraction).
pub fn henderson_z(nu: f64) -> f64 {
    (1.0 + nu * nu / 8.0) / (1.0 - nu).powi(2)
}

/// Henderson's contact value of the hard-disk pair correlation, g(sigma) = (1 - 7 nu/16)/(1 - nu)^2
/// (the form used throughout granular kinetic theory of disks, e.g. Jenkins & Richman,
/// Phys. Fluids 28, 3485 (1985)); it is the one consistent with `henderson_z` through the
/// virial relation Z = 1 + 2 nu g. Expanding, Z = 1 + 2 nu + (25/8) nu^2 + ..., against the
/// exact disk virial coefficients 2 and 4 (4/3 - sqrt(3)/pi) = 3.128.
pub fn henderson_g(nu: f64) -> f64 {
    (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2)
}

/// Carnahan-Starling compressibility factor of hard spheres, Z = (1 + nu + nu^2 - nu^3)/(1 - nu)^3
/// (N. F. Carnahan & K. E. Starling, J. Chem. Phys. 51, 635 (1969), eq. (10); nu the volume
/// fraction).
pub fn carnahan_starling_z(nu: f64) -> f64 {
    (1.0 + nu + nu * nu - nu.powi(3)) / (1.0 - nu).powi(3)
}

/// Carnahan-Starling contact value of the hard-sphere pair correlation,
/// g(sigma) = (1 - nu/2)/(1 - nu)^3, which satisfies Z = 1 + 4 nu g exactly.
pub fn carnahan_starling_g(nu: f64) -> f64 {
    (1.0 - nu / 2.0) / (1.0 - nu).powi(3)
}

/// Kolafa-Labik-Malijevsky compressibility factor of hard spheres,
/// Z = (1 + nu + nu^2 - (2/3)(nu^3 + nu^4))/(1 - nu)^3 (J. Kolafa, S. Labik & A. Malijevsky,
/// Phys. Chem. Chem. Phys. 6, 2335 (2004)), fitted to high-precision molecular dynamics of the
/// fluid; Carnahan-Starling falls below it by 0.26 % at nu = 0.3.
pub fn kolafa_z(nu: f64) -> f64 {
    (1.0 + nu + nu * nu - 2.0 / 3.0 * (nu.powi(3) + nu.powi(4))) / (1.0 - nu).powi(3)
}

/// Reduced virial coefficients b_k = B_k / B_2^(k-1), k = 3..10, of hard disks (N. Clisby &
/// B. M. McCoy, J. Stat. Phys. 122, 15 (2006)); B_2 n = 2 nu.
const DISK_REDUCED_VIRIALS: [f64; 8] = [
    0.782_004_4,
    0.532_231_3,
    0.333_556_0,
    0.198_842_5,
    0.114_867_3,
    0.064_993_0,
    0.036_219_3,
    0.019_953_7,
];

/// Hard-disk compressibility factor from the virial series through B_10 and its remainder:
/// (value, remainder). The remainder sums the terms beyond B_10 with the coefficients of
/// Z = 1 + sum c_k nu^(k-1) continued linearly from c_9 and c_10 (they grow by about one per
/// order); it is the part of the value that rests on an extrapolation (0.07 % of Z at
/// nu = 0.4).
pub fn disk_virial_z(nu: f64) -> (f64, f64) {
    let mut z = 1.0 + 2.0 * nu;
    let mut c = [0.0; 8];
    for (k, b) in DISK_REDUCED_VIRIALS.iter().enumerate() {
        c[k] = b * 2f64.powi(k as i32 + 2);
        z += c[k] * nu.powi(k as i32 + 2);
    }
    let (last, slope) = (c[7], c[7] - c[6]);
    let remainder: f64 = (1..200)
        .map(|m| (last + slope * m as f64) * nu.powi(9 + m))
        .sum();
    (z + remainder, remainder)
}

/// Contact value g(sigma) for D = 2 (Henderson) or D = 3 (Carnahan-Starling).
pub fn contact_g(nu: f64, dim: usize) -> f64 {
    match dim {
        2 => henderson_g(nu),
        3 => carnahan_starling_g(nu),
        _ => panic!("contact_g: dimension {dim} is not 2 or 3"),
    }
}

/// Compressibility factor Z = P/(n T) for D = 2 (Henderson) or D = 3 (Carnahan-Starling).
pub fn compressibility(nu: f64, dim: usize) -> f64 {
    match dim {
        2 => henderson_z(nu),
        3 => carnahan_starling_z(nu),
        _ => panic!("compressibility: dimension {dim} is not 2 or 3"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ideal_gas_limit() {
        // nu -> 0: Z -> 1 and g -> 1 (no excluded area/volume, no correlations).
        for dim in [2, 3] {
            assert_eq!(compressibility(0.0, dim), 1.0);
            assert_eq!(contact_g(0.0, dim), 1.0);
        }
    }

    #[test]
    fn carnahan_starling_satisfies_the_virial_relation_exactly() {
        // Z = 1 + 4 nu g(sigma) for spheres: an algebraic identity of the CS pair, checked
        // to round-off across the fluid range.
        for i in 0..50 {
            let nu = 0.01 * i as f64;
            let lhs = carnahan_starling_z(nu);
            let rhs = 1.0 + 4.0 * nu * carnahan_starling_g(nu);
            assert!((lhs - rhs).abs() < 1e-12 * lhs, "nu = {nu}");
        }
    }

    #[test]
    fn henderson_pair_satisfies_the_virial_relation_exactly() {
        // Z = 1 + 2 nu g(sigma) for disks: (1 + nu^2/8) - (1 - nu)^2 = 2 nu (1 - 7 nu/16).
        for i in 0..50 {
            let nu = 0.015 * i as f64;
            let lhs = henderson_z(nu);
            let rhs = 1.0 + 2.0 * nu * henderson_g(nu);
            assert!((lhs - rhs).abs() < 1e-12 * lhs, "nu = {nu}");
        }
    }

    #[test]
    fn third_virial_coefficients_are_close_to_exact() {
        // The reduced third virial coefficients (nu^2 term of Z) are 25/8 for Henderson against
        // the exact 4 (4/3 - sqrt(3)/pi) = 3.1280 for disks, and 10 for Carnahan-Starling
        // against the exact 10 for spheres. Second difference with h = 1e-3 has O(h^2)
        // truncation error ~1e-5 (times the O(10) fourth coefficient), so 1e-3 tolerance.
        let h = 1e-3;
        let c2 = |z: fn(f64) -> f64| (z(h) - 2.0 * z(0.0) + z(-h)) / (2.0 * h * h);
        assert!((c2(henderson_z) - 25.0 / 8.0).abs() < 1e-3);
        let exact_disk = 4.0 * (4.0 / 3.0 - 3f64.sqrt() / std::f64::consts::PI);
        assert!((c2(henderson_z) - exact_disk).abs() < 5e-3);
        assert!((c2(carnahan_starling_z) - 10.0).abs() < 1e-3);
    }

    #[test]
    fn second_virial_coefficients() {
        // dZ/dnu at 0 is the reduced second virial coefficient: 2 for disks, 4 for spheres
        // (B2 = pi sigma^2/2 and 2 pi sigma^3/3 per particle). Central difference, h = 1e-6.
        let h = 1e-6;
        let b2_disk = (henderson_z(h) - henderson_z(-h)) / (2.0 * h);
        let b2_sphere = (carnahan_starling_z(h) - carnahan_starling_z(-h)) / (2.0 * h);
        assert!((b2_disk - 2.0).abs() < 1e-6);
        assert!((b2_sphere - 4.0).abs() < 1e-6);
    }

    #[test]
    fn accurate_references_agree_with_the_series_they_extend() {
        // Kolafa's equation has Carnahan-Starling's second and third sphere virial
        // coefficients (Z - 1 = 4 nu + 10 nu^2 + ..., both exact) and departs from it at order
        // nu^3 (18.33 against 18, the exact 18.36), by (nu^3/3)/(1 - nu)^3: 3e-4 relative at
        // nu = 0.1, and 0.26 % at nu = 0.3 (the gap V2 measures). The disk
        // series starts 1 + 2 nu + 3.128 nu^2 + 4.258 nu^3 (Clisby-McCoy), within 0.5 % of
        // Henderson up to nu = 0.3 and 0.2 % below it at nu = 0.4.
        assert!((kolafa_z(0.1) / carnahan_starling_z(0.1) - 1.0).abs() < 1e-3);
        let cs_gap = kolafa_z(0.3) / carnahan_starling_z(0.3) - 1.0;
        assert!((cs_gap - 0.0026).abs() < 2e-4, "{cs_gap}");
        let (z, rest) = disk_virial_z(1e-3);
        assert!((z - (1.0 + 2e-3 + 3.128e-6)).abs() < 1e-8 && rest < 1e-25);
        for nu in [0.1, 0.2, 0.3] {
            assert!((disk_virial_z(nu).0 / henderson_z(nu) - 1.0).abs() < 5e-3);
        }
        let (z4, rest4) = disk_virial_z(0.4);
        assert!(z4 < henderson_z(0.4) && rest4 / z4 < 1e-3, "{z4} {rest4}");
    }
}
