//! Collision times (sec. 3.4.1, Figs. 3.10-3.11, 4.29): the standard deviation sigma_tcol
//! (3.33) of the collision intervals recorded by the interval probe, and their distribution
//! P(t_col / sigma_tcol) normalised by its area, on the probe's log-spaced (variable-width)
//! bins as the thesis draws it.

use crate::observe::result::IntervalHistogram;

/// sigma_tcol (3.33): the root-mean-square deviation of the intervals from their mean (the
/// population form, N_col in the denominator), from the histogram's exact sums.
pub fn sigma_tcol(h: &IntervalHistogram) -> f64 {
    if h.n == 0 {
        return f64::NAN;
    }
    let n = h.n as f64;
    let mean = h.sum / n;
    (h.sum_sq / n - mean * mean).max(0.0).sqrt()
}

/// The distribution of t_col / sigma_tcol: (bin centre, probability density) of every
/// non-empty bin, the density normalised so that its integral over t_col / sigma_tcol is one
/// (each bin's count over the total and over its width in units of sigma_tcol).
pub fn normalised_distribution(h: &IntervalHistogram) -> Vec<(f64, f64)> {
    let sigma = sigma_tcol(h);
    let total: u64 = h.counts.iter().sum();
    if total == 0 || sigma.is_nan() || sigma <= 0.0 {
        return Vec::new();
    }
    let edge = |k: usize| 10f64.powf(h.log10_min + k as f64 / h.per_decade as f64) / sigma;
    h.counts
        .iter()
        .enumerate()
        .filter(|(_, &c)| c > 0)
        .map(|(k, &c)| {
            let (lo, hi) = (edge(k), edge(k + 1));
            ((lo * hi).sqrt(), c as f64 / total as f64 / (hi - lo))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hist(values: &[f64]) -> IntervalHistogram {
        let mut h = IntervalHistogram {
            log10_min: -16.0,
            per_decade: 10,
            counts: vec![0; 200],
            sum: 0.0,
            sum_sq: 0.0,
            n: 0,
            block: 1,
            block_min: Vec::new(),
            batches: Vec::new(),
        };
        for &v in values {
            let k = ((v.log10() + 16.0) * 10.0).floor() as usize;
            h.counts[k] += 1;
            h.sum += v;
            h.sum_sq += v * v;
            h.n += 1;
        }
        h
    }

    /// (3.33) with N_col in the denominator: intervals 1 and 3 deviate by 1 from their mean.
    #[test]
    fn sigma_is_the_population_deviation() {
        assert!((sigma_tcol(&hist(&[1.0, 3.0])) - 1.0).abs() < 1e-12);
        assert!(sigma_tcol(&hist(&[])).is_nan());
    }

    /// The density integrates to one over t / sigma, whatever the bins' widths.
    #[test]
    fn distribution_has_unit_area() {
        let values: Vec<f64> = (1..=1000).map(|k| 1e-3 * k as f64 * k as f64).collect();
        let h = hist(&values);
        let sigma = sigma_tcol(&h);
        let area: f64 = normalised_distribution(&h)
            .iter()
            .map(|&(x, p)| {
                // The bin around centre x is [x 10^-0.05, x 10^0.05] on the sigma-scaled axis.
                let f = 10f64.powf(0.05);
                p * (x * f - x / f)
            })
            .sum();
        assert!((area - 1.0).abs() < 1e-9, "{area}");
        assert!(sigma > 0.0);
    }
}
