//! Where a panel's legend goes: the first corner of the plot area whose legend box covers no
//! data, else outside the plot area, below it. Coverage is counted in data coordinates
//! (as fractions of the axes, log-aware): every marker and line vertex, every disc centre,
//! points every half percent of the axes along each drawn line, error bar and arrow, and a
//! grid over every coloured cell of a heatmap or vector field.

use std::ops::Range;

use super::{Panel, Style};

/// A corner of the plot area.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    /// Top left.
    UpperLeft,
    /// Top right.
    UpperRight,
    /// Bottom left.
    LowerLeft,
    /// Bottom right.
    LowerRight,
}

/// Corners in the order they are tried.
pub const CORNERS: [Corner; 4] = [
    Corner::UpperLeft,
    Corner::UpperRight,
    Corner::LowerLeft,
    Corner::LowerRight,
];

/// Where the legend is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    /// Inside the plot area, in this corner, covering no data.
    Inside(Corner),
    /// Below the plot area (every corner would cover data).
    Outside,
}

/// Position along an axis as a fraction of its range (0 at the start), log-aware.
fn fraction(v: f64, range: &Range<f64>, log: bool) -> f64 {
    if log {
        (v.ln() - range.start.ln()) / (range.end.ln() - range.start.ln())
    } else {
        (v - range.start) / (range.end - range.start)
    }
}

/// Points every half percent of the axes strictly between `a` and `b`.
fn sample(a: (f64, f64), b: (f64, f64), out: &mut Vec<(f64, f64)>) {
    let steps = ((b.0 - a.0).hypot(b.1 - a.1) / 0.005).ceil().min(1e4) as usize;
    for i in 1..steps {
        let t = i as f64 / steps as f64;
        out.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
    }
}

/// The points the legend must not cover, as axis fractions `(x, y)` with y = 1 at the top.
pub fn data_fractions(panel: &Panel, x: &Range<f64>, y: &Range<f64>) -> Vec<(f64, f64)> {
    let ok = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
    let at = |px: f64, py: f64| -> Option<(f64, f64)> {
        (ok(px, panel.log_x) && ok(py, panel.log_y))
            .then(|| (fraction(px, x, panel.log_x), fraction(py, y, panel.log_y)))
    };
    let mut out = Vec::new();
    for s in &panel.series {
        let marks = matches!(s.style, Style::Points | Style::LinePoints);
        let line = matches!(s.style, Style::Line | Style::LinePoints);
        let path: Vec<(f64, f64)> = s.points.iter().filter_map(|p| at(p.x, p.y)).collect();
        out.extend(&path);
        if line {
            for w in path.windows(2) {
                sample(w[0], w[1], &mut out);
            }
        }
        if marks {
            for p in &s.points {
                let Some(e) = p.yerr.filter(|e| e.is_finite() && *e > 0.0) else {
                    continue;
                };
                // As drawn: on a log axis a bar reaching zero stops at y / 1000.
                let lo = if panel.log_y && p.y - e <= 0.0 {
                    p.y * 1e-3
                } else {
                    p.y - e
                };
                if let (Some(a), Some(b)) = (at(p.x, lo), at(p.x, p.y + e)) {
                    out.extend([a, b]);
                    sample(a, b, &mut out);
                }
            }
        }
    }
    for d in &panel.discs {
        out.extend(d.centres.iter().filter_map(|&(cx, cy)| at(cx, cy)));
    }
    if let Some(h) = &panel.heatmap {
        let (dx, dy) = (
            (h.x_range.1 - h.x_range.0) / h.nx.max(1) as f64,
            (h.y_range.1 - h.y_range.0) / h.ny.max(1) as f64,
        );
        for ix in 0..h.nx {
            for iy in 0..h.ny {
                if h.values.get(ix * h.ny + iy).is_some_and(|v| v.is_finite()) {
                    let (x0, y0) = (h.x_range.0 + ix as f64 * dx, h.y_range.0 + iy as f64 * dy);
                    cell(at(x0, y0), at(x0 + dx, y0 + dy), &mut out);
                }
            }
        }
    }
    for a in &panel.arrows {
        for (cx, cy, _) in a.cells() {
            cell(at(cx.start, cy.start), at(cx.end, cy.end), &mut out);
        }
        for (tail, head) in a.segments() {
            if let (Some(t), Some(h)) = (at(tail.0, tail.1), at(head.0, head.1)) {
                out.extend([t, h]);
                sample(t, h, &mut out);
            }
        }
    }
    out
}

/// Points covering a coloured cell between two opposite corners (axis fractions): its corners,
/// centre and a grid every 5 % of the axes, so no legend box fits inside a cell unseen.
fn cell(a: Option<(f64, f64)>, b: Option<(f64, f64)>, out: &mut Vec<(f64, f64)>) {
    let (Some(a), Some(b)) = (a, b) else { return };
    let steps = |d: f64| ((d.abs() / 0.05).ceil() as usize).clamp(1, 200);
    let (nx, ny) = (steps(b.0 - a.0), steps(b.1 - a.1));
    for i in 0..=nx {
        for j in 0..=ny {
            let (s, t) = (i as f64 / nx as f64, j as f64 / ny as f64);
            out.push((a.0 + s * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
        }
    }
}

/// The legend box in a corner, as axis fractions `(x0, x1, y0, y1)`; `size` and `inset` are
/// fractions of the plot area's width and height.
fn corner_box(corner: Corner, size: (f64, f64), inset: (f64, f64)) -> (f64, f64, f64, f64) {
    let (x0, x1) = match corner {
        Corner::UpperLeft | Corner::LowerLeft => (inset.0, inset.0 + size.0),
        Corner::UpperRight | Corner::LowerRight => (1.0 - inset.0 - size.0, 1.0 - inset.0),
    };
    let (y0, y1) = match corner {
        Corner::LowerLeft | Corner::LowerRight => (inset.1, inset.1 + size.1),
        Corner::UpperLeft | Corner::UpperRight => (1.0 - inset.1 - size.1, 1.0 - inset.1),
    };
    (x0, x1, y0, y1)
}

/// Data points inside the legend box at `corner`.
pub fn covered(
    points: &[(f64, f64)],
    corner: Corner,
    size: (f64, f64),
    inset: (f64, f64),
) -> usize {
    let (x0, x1, y0, y1) = corner_box(corner, size, inset);
    points
        .iter()
        .filter(|(x, y)| (x0..=x1).contains(x) && (y0..=y1).contains(y))
        .count()
}

/// The first corner (in [`CORNERS`] order) whose box covers no data point, else outside.
pub fn place(points: &[(f64, f64)], size: (f64, f64), inset: (f64, f64)) -> Placement {
    if size.0 + 2.0 * inset.0 > 1.0 || size.1 + 2.0 * inset.1 > 1.0 {
        return Placement::Outside;
    }
    CORNERS
        .into_iter()
        .find(|&c| covered(points, c, size, inset) == 0)
        .map_or(Placement::Outside, Placement::Inside)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::Series;

    const SIZE: (f64, f64) = (0.3, 0.25);
    const INSET: (f64, f64) = (0.02, 0.02);

    /// A falling curve (top left to bottom right, as Q(Kn) at rough walls): the legend must
    /// leave the default upper-left corner, which the curve starts in, for the upper right.
    #[test]
    fn legend_avoids_the_corner_with_data() {
        let panel = Panel::new("", "x", "y").with(Series::line(
            "falling",
            (0..=10).map(|i| (i as f64, 10.0 - i as f64)),
        ));
        let (x, y) = (0.0..10.0, 0.0..10.0);
        let pts = data_fractions(&panel, &x, &y);
        assert!(covered(&pts, Corner::UpperLeft, SIZE, INSET) > 0);
        assert_eq!(
            place(&pts, SIZE, INSET),
            Placement::Inside(Corner::UpperRight)
        );
    }

    /// A line whose vertices lie outside a corner box but whose segment crosses it still
    /// counts as covering it (the line is sampled between vertices).
    #[test]
    fn segments_between_vertices_count() {
        let panel =
            Panel::new("", "x", "y").with(Series::line("two points", [(0.0, 9.0), (10.0, 9.0)]));
        let pts = data_fractions(&panel, &(0.0..10.0), &(0.0..10.0));
        assert_eq!(
            place(&pts, SIZE, INSET),
            Placement::Inside(Corner::LowerLeft)
        );
    }

    /// Error bars and log axes: a point at the bottom right whose error bar reaches up the
    /// right edge covers both right corners; data in all four corners sends the legend
    /// outside.
    #[test]
    fn error_bars_log_axes_and_outside() {
        let panel = Panel::new("", "x", "y")
            .log_y()
            .with(Series::points("bar", [(9.5, 2.0, Some(1.0e3))]))
            .with(Series::points("corner", [(0.5, 1e3, None)]));
        let pts = data_fractions(&panel, &(0.0..10.0), &(1.0..1e4));
        assert_eq!(
            place(&pts, SIZE, INSET),
            Placement::Inside(Corner::LowerLeft)
        );
        let full = panel.with(Series::points("last", [(0.5, 1.5, None)]));
        let pts = data_fractions(&full, &(0.0..10.0), &(1.0..1e4));
        assert_eq!(place(&pts, SIZE, INSET), Placement::Outside);
        assert_eq!(
            place(&[], (0.99, 0.2), INSET),
            Placement::Outside,
            "too wide to fit"
        );
    }
}
