//! Axis ticks that read as numbers a person would write: powers of ten as `10⁻⁴` on log axes
//! (placed at exact decimal values, not at accumulated products such as 9.999999999999999e-5),
//! and the shortest decimal that the axis's resolution supports on linear axes (`0.3`, not
//! `0.30000000000000004`; `1`, not `1.0`).

/// Most labelled decades on a log axis; wider ranges label every second (third, ...) decade.
const MAX_DECADES: usize = 6;

/// `10^k` as the double nearest to it (the decimal literal, not a product of tens).
fn pow10(k: i32) -> f64 {
    format!("1e{k}").parse().expect("a decimal literal parses")
}

/// `m * 10^k` as the double nearest to the decimal.
fn decimal(m: u32, k: i32) -> f64 {
    format!("{m}e{k}")
        .parse()
        .expect("a decimal literal parses")
}

/// Labelled and unlabelled (grid-only) tick positions of a log axis over `lo..hi` (both > 0).
/// With two or more decades in view: the decades (at most [`MAX_DECADES`] labelled), and 2..9
/// times each decade as grid lines. With fewer: 1, 2 and 5 times the powers of ten, or every
/// integer multiple when that gives fewer than three labels, or two-figure multiples on a
/// range narrower than that.
pub fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let first = lo.log10().floor() as i32;
    let last = hi.log10().ceil() as i32;
    let within = |v: &f64| (lo..=hi).contains(v);
    let decades: Vec<i32> = (first..=last).filter(|&k| within(&pow10(k))).collect();
    if labels_decades(lo, hi) {
        let step = decades.len().div_ceil(MAX_DECADES);
        let bold: Vec<f64> = decades.iter().step_by(step).map(|&k| pow10(k)).collect();
        let light: Vec<f64> = if step == 1 {
            (first..=last)
                .flat_map(|k| (2..=9).map(move |m| decimal(m, k)))
                .filter(within)
                .collect()
        } else {
            decades
                .iter()
                .map(|&k| pow10(k))
                .filter(|v| !bold.contains(v))
                .collect()
        };
        return (bold, light);
    }
    let multiples = |ms: &[u32]| -> Vec<f64> {
        (first..=last)
            .flat_map(|k| ms.iter().map(move |&m| decimal(m, k)))
            .filter(within)
            .collect()
    };
    let coarse = multiples(&[1, 2, 5]);
    if coarse.len() >= 3 {
        return (coarse, Vec::new());
    }
    let units = multiples(&[1, 2, 3, 4, 5, 6, 7, 8, 9]);
    if units.len() >= 2 {
        return (units, Vec::new());
    }
    // Narrower than one unit step (a single point's padded range): two significant figures.
    let fine: Vec<f64> = (first - 1..=last)
        .flat_map(|k| (10..=99).map(move |m| decimal(m, k - 1)))
        .filter(within)
        .collect();
    let step = fine.len().div_ceil(MAX_DECADES).max(1);
    (fine.into_iter().step_by(step).collect(), Vec::new())
}

/// Whether a log axis over `lo..hi` is labelled at decades only (two or more in view), as
/// [`log_ticks`] places them.
pub fn labels_decades(lo: f64, hi: f64) -> bool {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    let first = lo.log10().floor() as i32;
    let last = hi.log10().ceil() as i32;
    (first..=last)
        .filter(|&k| (lo..=hi).contains(&pow10(k)))
        .count()
        >= 2
}

/// Superscript form of an integer exponent (DejaVu Sans has these glyphs).
fn superscript(k: i32) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            '9' => '⁹',
            other => other,
        })
        .collect()
}

/// Label of a log-axis tick: a plain decimal between 0.001 and 10^5, otherwise `m×10ᵏ`; a
/// power of ten reads `10ᵏ` on an axis labelled at `decades` (so `10⁻¹ 10⁰ 10¹`, not `0.1 1
/// 10`) or outside that range (`10⁻⁶` among `2×10⁻⁶ 5×10⁻⁶`), and as a decimal among other
/// decimals (`0.2 0.5 1 2`).
pub fn log_label(v: f64, decades: bool) -> String {
    if !(v.is_finite() && v > 0.0) {
        return format!("{v}");
    }
    let k = v.log10().round() as i32;
    let readable = (1e-3..1e5).contains(&v);
    if (v / pow10(k) - 1.0).abs() < 1e-9 && (decades || !readable) {
        return format!("10{}", superscript(k));
    }
    if readable {
        return linear_label(v, v);
    }
    let k = v.log10().floor() as i32;
    let m = linear_label(v / pow10(k), 1.0);
    format!("{m}×10{}", superscript(k))
}

/// Label of a linear-axis tick on an axis spanning `span`: values within a billionth of the
/// span of zero read `0`; others are rounded to 12 significant figures and written in the
/// shortest decimal form, in `2.5e-4` form below 0.001 or from 10^5 up.
pub fn linear_label(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 || v.abs() < span.abs() * 1e-9 {
        return "0".to_string();
    }
    let rounded: f64 = format!("{v:.11e}")
        .parse()
        .expect("a formatted float parses");
    if rounded.abs() < 1e-3 || rounded.abs() >= 1e5 {
        format!("{rounded:e}")
    } else {
        format!("{rounded}")
    }
}

/// `v` to `digits` significant digits, in plain decimals between 1e-3 and 1e5 and in
/// scientific notation outside (`0.092`, `12`, `3.4e-5`).
pub fn significant(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let exponent = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&exponent) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - exponent).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fig2_19 bug: the product of tens 1e-5 * 10 is not the double nearest 1e-4, and was
    /// printed as such; a power of ten must read 10⁻⁴ whichever double it arrives as.
    #[test]
    fn powers_of_ten_read_as_such() {
        assert_eq!(log_label(9.999999999999999e-5, true), "10⁻⁴");
        assert_eq!(log_label(1e-4, true), "10⁻⁴");
        assert_eq!(log_label(1e-6, false), "10⁻⁶");
        assert_eq!(log_label(1.0, true), "10⁰");
        assert_eq!(log_label(100.0, true), "10²");
        assert_eq!(log_label(1e12, false), "10¹²");
    }

    /// Intermediate log ticks: plain decimals in the readable range (a power of ten among
    /// them too, so the fig2_07 Kn axis reads 0.2 0.5 1 2), m×10ᵏ outside it.
    #[test]
    fn log_multiples() {
        assert_eq!(log_label(0.2, false), "0.2");
        assert_eq!(log_label(1.0, false), "1");
        assert_eq!(log_label(5.0, false), "5");
        assert_eq!(log_label(2e-4, false), "2×10⁻⁴");
        assert_eq!(log_label(3e7, false), "3×10⁷");
        assert!(labels_decades(0.05, 20.0) && !labels_decades(0.15, 3.0));
    }

    /// Two significant digits read as a reader would round them.
    #[test]
    fn significant_digits() {
        assert_eq!(significant(0.0918834688513, 2), "0.092");
        assert_eq!(significant(0.107669, 2), "0.11");
        assert_eq!(significant(12.34, 2), "12");
        assert_eq!(significant(3.4e-5, 2), "3.4e-5");
    }

    /// Linear ticks: float noise removed, no trailing `.0`, zero as `0` (not `-0` or 1e-17).
    #[test]
    fn linear_labels_are_short_decimals() {
        assert_eq!(linear_label(0.30000000000000004, 1.0), "0.3");
        assert_eq!(linear_label(1.0, 10.0), "1");
        assert_eq!(linear_label(-0.4, 1.0), "-0.4");
        assert_eq!(linear_label(12.5, 100.0), "12.5");
        assert_eq!(linear_label(-5.551115123125783e-17, 1.0), "0");
        assert_eq!(linear_label(-0.0, 1.0), "0");
        assert_eq!(linear_label(2.5e-4, 1e-3), "2.5e-4");
        assert_eq!(linear_label(1e6, 1e7), "1e6");
    }

    /// Log ticks sit at exact decimals: decades when two or more are in view, else 1-2-5
    /// or integer multiples.
    #[test]
    fn log_tick_positions() {
        let (bold, light) = log_ticks(1.2e-7, 3e-5);
        assert_eq!(bold, vec![1e-6, 1e-5]);
        assert!(light.contains(&2e-7) && light.contains(&3e-5) && !light.contains(&1e-7));
        let (bold, _) = log_ticks(1e-12, 1e3);
        assert!(bold.len() <= MAX_DECADES && bold[0] == 1e-12, "{bold:?}");
        let (bold, light) = log_ticks(0.15, 3.0);
        assert_eq!(bold, vec![0.2, 0.5, 1.0, 2.0]);
        assert!(light.is_empty());
        let (bold, _) = log_ticks(0.3, 0.8);
        assert_eq!(bold, vec![0.3, 0.4, 0.5, 0.6, 0.7, 0.8]);
        // One point's padded range, 0.1 decades: still labelled.
        let (bold, _) = log_ticks(0.31, 0.39);
        assert!(bold.len() >= 2 && bold.contains(&0.31), "{bold:?}");
    }
}
