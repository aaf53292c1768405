//! Power spectrum of the coarse-grained density field, thesis eqs. (2.27)-(2.28).
//!
//! The channel (length L along x, width W along y) is divided into n_x x n_y cells and the
//! area fraction is computed in each; the field is stored as an n_x x n_y matrix, row-major
//! with index `ix * ny + iy` (the layout of
//! [`SpectrumSums`](crate::observe::result::SpectrumSums)). Its discrete Fourier coefficients
//! X(k_x, k_y) = sum_{ix,iy} rho(ix,iy) exp[-i 2 pi (k_x ix/n_x + k_y iy/n_y)] are the
//! amplitudes of the modes exp[i 2 pi (k_x x/L + k_y y/W)] of (2.27) (un-normalised, as
//! Matlab's `fft2`), and (2.28) defines
//!
//!   P(k_x, k_y) = 2 X conj(X) / (n_x n_y)^2,
//!
//! normalised by the matrix size so that it does not depend on the mesh. We remove the mean
//! density before transforming, so P(0, 0) = 0. For a planted mode
//! rho = rho_bar + A cos(2 pi (k_x x/L + k_y y/W)), P = A^2/2 at (k_x, k_y) and at its mirror
//! (-k_x, -k_y) = (n_x - k_x, n_y - k_y).

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::sync::Arc;

/// Area of a disk of diameter d = 1, the thesis's unit of length.
const DISK_AREA: f64 = std::f64::consts::PI / 4.0;

/// Area fraction of unit-diameter disks per cell of an nx x ny grid over
/// [x0, x0 + lx) x [y0, y0 + ly], row-major `ix * ny + iy`. Each particle counts wholly in the
/// cell holding its centre (pi/4 per particle over the cell area lx ly/(nx ny)). x is taken
/// periodic (the channel's flow direction), so positions outside [x0, x0 + lx) are wrapped;
/// y is clamped into the grid so a centre exactly on a wall lands in the edge cell.
pub fn coarse_density(
    positions: impl Iterator<Item = (f64, f64)>,
    lx: f64,
    ly: f64,
    x0: f64,
    y0: f64,
    nx: usize,
    ny: usize,
) -> Vec<f64> {
    assert!(nx > 0 && ny > 0, "coarse_density: empty grid {nx} x {ny}");
    assert!(lx > 0.0 && ly > 0.0, "coarse_density: box {lx} x {ly}");
    let per_particle = DISK_AREA * (nx * ny) as f64 / (lx * ly);
    let mut grid = vec![0.0; nx * ny];
    for (x, y) in positions {
        let fx = (x - x0).rem_euclid(lx) / lx;
        let fy = (y - y0) / ly;
        let ix = ((fx * nx as f64) as usize).min(nx - 1);
        let iy = ((fy * ny as f64).max(0.0) as usize).min(ny - 1);
        grid[ix * ny + iy] += per_particle;
    }
    grid
}

/// Reusable FFT plans and buffers for repeated spectra of n_x x n_y grids, so the engine can
/// take a spectrum at every snapshot without re-planning or reallocating.
pub struct SpectrumPlanner {
    nx: usize,
    ny: usize,
    fft_x: Arc<dyn Fft<f64>>,
    fft_y: Arc<dyn Fft<f64>>,
    data: Vec<Complex<f64>>,
    column: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

/// A planner is saved (in checkpoints) as its grid size and planned afresh when read back:
/// its buffers are scratch, refilled by every spectrum.
impl serde::Serialize for SpectrumPlanner {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        (self.nx, self.ny).serialize(s)
    }
}

impl<'de> serde::Deserialize<'de> for SpectrumPlanner {
    fn deserialize<De: serde::Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        let (nx, ny) = <(usize, usize)>::deserialize(d)?;
        if nx == 0 || ny == 0 {
            return Err(serde::de::Error::custom(format!(
                "spectrum grid {nx} x {ny}: expected both sides at least 1"
            )));
        }
        Ok(SpectrumPlanner::new(nx, ny))
    }
}

impl SpectrumPlanner {
    pub fn new(nx: usize, ny: usize) -> Self {
        assert!(nx > 0 && ny > 0, "SpectrumPlanner: empty grid {nx} x {ny}");
        let mut planner = FftPlanner::new();
        let fft_x = planner.plan_fft_forward(nx);
        let fft_y = planner.plan_fft_forward(ny);
        let scratch_len = fft_x
            .get_inplace_scratch_len()
            .max(fft_y.get_inplace_scratch_len());
        SpectrumPlanner {
            nx,
            ny,
            fft_x,
            fft_y,
            data: vec![Complex::default(); nx * ny],
            column: vec![Complex::default(); nx],
            scratch: vec![Complex::default(); scratch_len],
        }
    }

    pub fn nx(&self) -> usize {
        self.nx
    }

    pub fn ny(&self) -> usize {
        self.ny
    }

    /// Writes P(k_x, k_y) of (2.28) for `grid` (row-major `ix * ny + iy`, mean removed) into
    /// `out` with the same layout: `out[kx * ny + ky]`, k in 0..n (index n - k is mode -k).
    pub fn power_into(&mut self, grid: &[f64], out: &mut [f64]) {
        let (nx, ny) = (self.nx, self.ny);
        assert_eq!(grid.len(), nx * ny, "power_into: grid is not {nx} x {ny}");
        assert_eq!(out.len(), nx * ny, "power_into: output is not {nx} x {ny}");
        let mean = grid.iter().sum::<f64>() / (nx * ny) as f64;
        for (d, &g) in self.data.iter_mut().zip(grid) {
            *d = Complex::new(g - mean, 0.0);
        }
        // Rows (fixed ix) are contiguous: transform along y in place.
        for row in self.data.chunks_exact_mut(ny) {
            self.fft_y.process_with_scratch(row, &mut self.scratch);
        }
        // Columns (fixed iy) are strided: gather, transform along x, scatter.
        for iy in 0..ny {
            for ix in 0..nx {
                self.column[ix] = self.data[ix * ny + iy];
            }
            self.fft_x
                .process_with_scratch(&mut self.column, &mut self.scratch);
            for ix in 0..nx {
                self.data[ix * ny + iy] = self.column[ix];
            }
        }
        let norm = 2.0 / ((nx * ny) as f64).powi(2);
        for (o, d) in out.iter_mut().zip(&self.data) {
            *o = norm * d.norm_sqr();
        }
    }

    /// Allocating form of [`SpectrumPlanner::power_into`].
    pub fn power(&mut self, grid: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.nx * self.ny];
        self.power_into(grid, &mut out);
        out
    }
}

/// One-shot P(k_x, k_y) of (2.28); prefer a [`SpectrumPlanner`] for repeated calls.
pub fn power_spectrum(grid: &[f64], nx: usize, ny: usize) -> Vec<f64> {
    SpectrumPlanner::new(nx, ny).power(grid)
}

/// The `count` strongest modes (k_x, k_y, P) with 0 <= k_x <= n_x/2 and 0 <= k_y <= n_y/2,
/// (0, 0) excluded, strongest first (ties broken by smaller k_x, then k_y). k_x counts
/// wavelengths along the channel length x, k_y across the width y, as in (2.27) and Fig. 2.19.
/// As in the thesis's quadrant plots, the mode (k_x, -k_y) is not folded onto (k_x, k_y):
/// a pattern tilted the other way shows up only at index n_y - k_y, outside this quadrant
/// (for a profile symmetric about the centreline the two carry equal power).
pub fn ranked_peaks(power: &[f64], nx: usize, ny: usize, count: usize) -> Vec<(usize, usize, f64)> {
    assert_eq!(
        power.len(),
        nx * ny,
        "ranked_peaks: power is not {nx} x {ny}"
    );
    let mut modes: Vec<(usize, usize, f64)> = (0..=nx / 2)
        .flat_map(|kx| (0..=ny / 2).map(move |ky| (kx, ky)))
        .filter(|&(kx, ky)| (kx, ky) != (0, 0))
        .map(|(kx, ky)| (kx, ky, power[kx * ny + ky]))
        .collect();
    modes.sort_by(|a, b| b.2.total_cmp(&a.2).then(a.0.cmp(&b.0)).then(a.1.cmp(&b.1)));
    modes.truncate(count);
    modes
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// rho(ix, iy) = 0.3 + sum of A cos(2 pi (kx x/L + ky y/W) + phase) at cell centres.
    fn planted(nx: usize, ny: usize, modes: &[(usize, usize, f64, f64)]) -> Vec<f64> {
        let mut g = vec![0.3; nx * ny];
        for ix in 0..nx {
            for iy in 0..ny {
                let (sx, sy) = ((ix as f64 + 0.5) / nx as f64, (iy as f64 + 0.5) / ny as f64);
                for &(kx, ky, a, phase) in modes {
                    g[ix * ny + iy] +=
                        a * (2.0 * PI * (kx as f64 * sx + ky as f64 * sy) + phase).cos();
                }
            }
        }
        g
    }

    #[test]
    fn planted_sinusoids_have_power_a_squared_over_two() {
        // (2.28) with X the un-normalised DFT: a cosine of amplitude A puts X = A nx ny / 2 at
        // +k and -k, so P = 2 (A/2)^2 = A^2/2, independent of the mesh and of the phase.
        // Exact up to FFT round-off (1e-12). The mean 0.3 is removed: P(0,0) = 0.
        let (nx, ny) = (32, 16);
        let g = planted(
            nx,
            ny,
            &[(0, 1, 0.1, 0.0), (1, 0, 0.05, 0.7), (3, 2, 0.02, -1.1)],
        );
        let p = power_spectrum(&g, nx, ny);
        let at = |kx: usize, ky: usize| p[kx * ny + ky];
        assert!((at(0, 1) - 0.1f64.powi(2) / 2.0).abs() < 1e-12);
        assert!((at(0, ny - 1) - 0.1f64.powi(2) / 2.0).abs() < 1e-12);
        assert!((at(1, 0) - 0.05f64.powi(2) / 2.0).abs() < 1e-12);
        assert!((at(3, 2) - 0.02f64.powi(2) / 2.0).abs() < 1e-12);
        assert!(at(0, 0).abs() < 1e-20);
        // Parseval: the total power equals the variance of the field, sum P = 2 <drho^2>,
        // i.e. 2 x sum of A^2/2 over the three planted cosines.
        let total: f64 = p.iter().sum();
        let var = [0.1f64, 0.05, 0.02]
            .iter()
            .map(|a| a * a / 2.0)
            .sum::<f64>();
        assert!((total - 2.0 * var).abs() < 1e-12);
        let peaks = ranked_peaks(&p, nx, ny, 3);
        assert_eq!((peaks[0].0, peaks[0].1), (0, 1));
        assert_eq!((peaks[1].0, peaks[1].1), (1, 0));
        assert_eq!((peaks[2].0, peaks[2].1), (3, 2));
    }

    #[test]
    fn planner_reuse_gives_identical_spectra() {
        // The same planner applied to two different grids in turn must not leak state.
        let (nx, ny) = (12, 10);
        let a = planted(nx, ny, &[(2, 3, 0.1, 0.2)]);
        let b = planted(nx, ny, &[(5, 1, 0.04, 0.0)]);
        let mut planner = SpectrumPlanner::new(nx, ny);
        let pa = planner.power(&a);
        let pb = planner.power(&b);
        assert_eq!(pa, power_spectrum(&a, nx, ny));
        assert_eq!(pb, power_spectrum(&b, nx, ny));
    }

    #[test]
    fn ranked_peaks_excludes_the_mean_and_negative_quadrant() {
        // A mode planted at (1, -1) (index ny - 1) lies outside the non-negative quadrant,
        // so the quadrant's strongest entries are round-off only.
        let (nx, ny) = (8, 8);
        let mut p = vec![0.0; nx * ny];
        p[0] = 9.0;
        p[ny + (ny - 1)] = 5.0;
        p[2 * ny + 1] = 1.0;
        let peaks = ranked_peaks(&p, nx, ny, 2);
        assert_eq!(peaks[0], (2, 1, 1.0));
        assert_eq!(peaks[1].2, 0.0);
        assert_eq!(
            ranked_peaks(&p, nx, ny, 100).len(),
            (nx / 2 + 1) * (ny / 2 + 1) - 1
        );
    }

    #[test]
    fn coarse_density_is_the_area_fraction() {
        // 4 disks (area pi/4 each) in a 10 x 4 box on a 5 x 2 grid: cells are 2 x 2, so one
        // disk in a cell is an area fraction pi/16. Positions outside x wrap periodically;
        // a centre on the top wall y = y0 + ly lands in the top cell.
        let pts = [(1.0, -1.0), (1.5, -1.5), (11.0, 1.0), (9.9, 2.0)];
        let g = coarse_density(pts.into_iter(), 10.0, 4.0, 0.0, -2.0, 5, 2);
        let unit = PI / 16.0;
        assert!((g[0] - 2.0 * unit).abs() < 1e-15);
        assert!((g[1] - unit).abs() < 1e-15);
        assert!((g[4 * 2 + 1] - unit).abs() < 1e-15);
        // The grid mean is the overall area fraction N (pi/4) / (L W).
        let mean = g.iter().sum::<f64>() / 10.0;
        assert!((mean - 4.0 * PI / 4.0 / 40.0).abs() < 1e-15);
    }
}
