//! Where everything of a figure goes, in pixels: each panel's cell in the figure, and in each
//! panel the plot area, the colour bar and a box for every piece of text (title lines, tick
//! labels, axis labels, the legend). The renderer measures every text with the bundled font
//! before placing it and records the boxes it drew ([`PanelLayout`]); [`defects`] checks them:
//! no two text boxes overlap, and the plot area keeps at least half its panel.

use std::ops::Range;

use super::{Panel, PANEL_SIZE};

/// A pixel rectangle `[x0, x1) x [y0, y1)`, y downwards, in figure coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// Left.
    pub x0: i32,
    /// Top.
    pub y0: i32,
    /// Right (exclusive).
    pub x1: i32,
    /// Bottom (exclusive).
    pub y1: i32,
}

impl Rect {
    /// The rectangle of size `(w, h)` with its top-left corner at `(x, y)`.
    pub fn at((x, y): (i32, i32), (w, h): (i32, i32)) -> Self {
        Rect {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + h,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> i32 {
        self.x1 - self.x0
    }

    /// Height in pixels.
    pub fn height(&self) -> i32 {
        self.y1 - self.y0
    }

    /// Whether the two rectangles share any pixel.
    pub fn overlaps(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }
}

/// One drawn text (or text-holding box: the legend, the colour bar's labels).
#[derive(Clone, Debug, PartialEq)]
pub struct TextBox {
    /// What it is: `title`, `x tick`, `y tick`, `x label`, `y label`, `legend`, `colour bar`.
    pub role: &'static str,
    /// The text drawn (empty for the legend and colour bar boxes).
    pub text: String,
    /// Where.
    pub rect: Rect,
}

/// The boxes of one rendered panel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PanelLayout {
    /// Panel title.
    pub title: String,
    /// The panel's cell in the figure.
    pub panel: Option<Rect>,
    /// The plot area (inside the axes).
    pub plot: Option<Rect>,
    /// The colour bar strip right of the plot, if any.
    pub colour_bar: Option<Rect>,
    /// Every text box drawn.
    pub texts: Vec<TextBox>,
}

/// Everything wrong with a rendered figure's layout, one line each: two text boxes that
/// overlap (within a panel or across panels), a text box outside the figure, and a plot area
/// narrower or lower than half its panel (the colour bar strip, which shows the data's
/// colour scale, is not counted as panel room a legend or label took).
pub fn defects(panels: &[PanelLayout], size: (u32, u32)) -> Vec<String> {
    let mut out = Vec::new();
    let figure = Rect::at((0, 0), (size.0 as i32, size.1 as i32));
    let all: Vec<(&PanelLayout, &TextBox)> = panels
        .iter()
        .flat_map(|p| p.texts.iter().map(move |t| (p, t)))
        .collect();
    for (i, (p, a)) in all.iter().enumerate() {
        let inside = a.rect.x0 >= figure.x0
            && a.rect.y0 >= figure.y0
            && a.rect.x1 <= figure.x1
            && a.rect.y1 <= figure.y1;
        if !inside {
            out.push(format!(
                "`{}`: {} `{}` at {:?} leaves the figure",
                p.title, a.role, a.text, a.rect
            ));
        }
        for (q, b) in &all[i + 1..] {
            if a.rect.overlaps(&b.rect) {
                out.push(format!(
                    "`{}` {} `{}` at {:?} overlaps `{}` {} `{}` at {:?}",
                    p.title, a.role, a.text, a.rect, q.title, b.role, b.text, b.rect
                ));
            }
        }
    }
    for p in panels {
        let (Some(panel), Some(plot)) = (p.panel, p.plot) else {
            out.push(format!("`{}`: no plot area recorded", p.title));
            continue;
        };
        let bar = p.colour_bar.map_or(0, |b| b.width());
        if 2 * plot.width() < panel.width() - bar || 2 * plot.height() < panel.height() {
            out.push(format!(
                "`{}`: plot area {}x{} px is less than half its {}x{} px panel{}",
                p.title,
                plot.width(),
                plot.height(),
                panel.width() - bar,
                panel.height(),
                if bar > 0 { " (colour bar apart)" } else { "" }
            ));
        }
    }
    out
}

/// Break `text` into lines no wider than `width` pixels by `measure`, at spaces; a word wider
/// than `width` gets a line of its own.
pub fn wrap(text: &str, width: u32, measure: &dyn Fn(&str) -> u32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if line.is_empty() || measure(&candidate) <= width {
            line = candidate;
        } else {
            lines.push(std::mem::replace(&mut line, word.to_string()));
        }
    }
    if !line.is_empty() || lines.is_empty() {
        lines.push(line);
    }
    lines
}

/// Ticks on a linear axis over `r`: the first of the steps 1, 2, 5 x 10^k (from about a
/// twentieth of the range up) whose labels fit (`fits`, given the tick values), with minor
/// ticks between. At least the step that leaves a single tick.
pub fn linear_ticks(r: &Range<f64>, fits: &dyn Fn(&[f64]) -> bool) -> (Vec<f64>, Vec<f64>) {
    let span = r.end - r.start;
    if !(span.is_finite() && span > 0.0) {
        return (vec![r.start], Vec::new());
    }
    let mut k = (span / 20.0).log10().floor() as i32;
    loop {
        for m in [1.0, 2.0, 5.0] {
            let step = m * 10f64.powi(k);
            if step < span / 20.0 * (1.0 - 1e-9) {
                continue;
            }
            let bold = multiples(r, step);
            if fits(&bold) || bold.len() <= 1 {
                let minor = step / if m == 2.0 { 4.0 } else { 5.0 };
                let light = multiples(r, minor)
                    .into_iter()
                    .filter(|v| !bold.iter().any(|b| (b - v).abs() < minor * 1e-6))
                    .collect();
                return (bold, light);
            }
        }
        k += 1;
    }
}

/// Multiples of `step` inside `r` (zero exactly zero).
fn multiples(r: &Range<f64>, step: f64) -> Vec<f64> {
    let first = (r.start / step).ceil() as i64;
    let last = (r.end / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// Keep every k-th of `ticks` (the smallest k from 1 whose kept ticks `fits`); the others are
/// returned second, to be drawn as minor ticks.
pub fn thin(ticks: &[f64], fits: &dyn Fn(&[f64]) -> bool) -> (Vec<f64>, Vec<f64>) {
    for k in 1..=ticks.len().max(1) {
        let kept: Vec<f64> = ticks.iter().copied().step_by(k).collect();
        if fits(&kept) || kept.len() <= 1 {
            let dropped = ticks
                .iter()
                .enumerate()
                .filter(|(i, _)| i % k != 0)
                .map(|(_, v)| *v)
                .collect();
            return (kept, dropped);
        }
    }
    (ticks.to_vec(), Vec::new())
}

/// Whether boxes of `sizes` (along the axis, pixels) centred at `centres` leave `gap` pixels
/// between neighbours and stay inside `[lo, hi]`.
pub fn spaced(centres: &[f64], sizes: &[f64], gap: f64, (lo, hi): (f64, f64)) -> bool {
    let mut order: Vec<usize> = (0..centres.len()).collect();
    order.sort_by(|&a, &b| centres[a].total_cmp(&centres[b]));
    let inside = order
        .iter()
        .all(|&i| centres[i] - sizes[i] / 2.0 >= lo && centres[i] + sizes[i] / 2.0 <= hi);
    inside
        && order.windows(2).all(|w| {
            let (a, b) = (w[0], w[1]);
            centres[b] - centres[a] >= (sizes[a] + sizes[b]) / 2.0 + gap
        })
}

/// Height of the plot area a vector-field panel asks for, pixels: tall enough that a field
/// taller than wide (`aspect` = height / width in data units) still gets a plot about 200 px
/// wide, between the standard panel's and twice it.
pub fn field_plot_height(aspect: f64) -> u32 {
    (200.0 * aspect).clamp(300.0, 760.0).round() as u32
}

/// Data aspect (height / width) of a panel drawn on equal axes, if it is a vector field
/// taller than wide: such a panel is laid out at its region's shape instead of the standard
/// panel's.
pub fn tall_field(panel: &Panel, x: &Range<f64>, y: &Range<f64>) -> Option<f64> {
    let aspect = (y.end - y.start) / (x.end - x.start);
    (panel.equal_aspect
        && !panel.arrows.is_empty()
        && !panel.log_x
        && !panel.log_y
        && aspect.is_finite()
        && aspect > f64::from(PANEL_SIZE.1) / f64::from(PANEL_SIZE.0))
    .then_some(aspect)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Overlapping boxes and a plot area below half its panel are reported; touching boxes
    /// (sharing an edge, no pixel) are not.
    #[test]
    fn defects_find_overlaps_and_squeezed_plots() {
        let text = |role, x| TextBox {
            role,
            text: String::new(),
            rect: Rect::at((x, 0), (10, 10)),
        };
        let mut p = PanelLayout {
            title: "a".into(),
            panel: Some(Rect::at((0, 0), (100, 100))),
            plot: Some(Rect::at((20, 20), (60, 60))),
            colour_bar: None,
            texts: vec![text("x tick", 0), text("x tick", 10)],
        };
        assert!(defects(std::slice::from_ref(&p), (100, 100)).is_empty());
        p.texts.push(text("x tick", 15));
        assert_eq!(defects(std::slice::from_ref(&p), (100, 100)).len(), 1);
        p.texts.pop();
        p.plot = Some(Rect::at((20, 20), (40, 60)));
        let d = defects(&[p], (100, 100));
        assert!(d.len() == 1 && d[0].contains("less than half"), "{d:?}");
    }

    /// Words go on as few lines as fit; a too-long word stands alone.
    #[test]
    fn wrapping_at_spaces() {
        let measure = |s: &str| 10 * s.chars().count() as u32;
        assert_eq!(wrap("ab cd ef", 50, &measure), vec!["ab cd", "ef"]);
        assert_eq!(wrap("abcdefgh ij", 50, &measure), vec!["abcdefgh", "ij"]);
        assert_eq!(wrap("", 50, &measure), vec![""]);
    }

    /// On 0..100 with room for at most 6 labels the ticks step by 20; with room for any
    /// number, by 5 (about twenty ticks); minor ticks fall between and never on a major one.
    #[test]
    fn linear_ticks_step_up_until_labels_fit() {
        let (bold, light) = linear_ticks(&(0.0..100.0), &|t: &[f64]| t.len() <= 6);
        assert_eq!(bold, vec![0.0, 20.0, 40.0, 60.0, 80.0, 100.0]);
        assert!(light.contains(&5.0) && !light.contains(&20.0));
        let (fine, _) = linear_ticks(&(0.0..100.0), &|_: &[f64]| true);
        assert_eq!(fine.len(), 21);
    }

    /// Thinning keeps the first tick and every k-th after it; spacing checks neighbours and
    /// the bounds.
    #[test]
    fn thinning_and_spacing() {
        let t = [1.0, 2.0, 3.0, 4.0, 5.0];
        let (kept, dropped) = thin(&t, &|k: &[f64]| k.len() <= 3);
        assert_eq!((kept, dropped), (vec![1.0, 3.0, 5.0], vec![2.0, 4.0]));
        assert!(spaced(&[10.0, 30.0], &[10.0, 10.0], 10.0, (0.0, 40.0)));
        assert!(!spaced(&[10.0, 25.0], &[10.0, 10.0], 10.0, (0.0, 40.0)));
        assert!(!spaced(&[10.0, 38.0], &[10.0, 10.0], 1.0, (0.0, 40.0)));
    }
}
