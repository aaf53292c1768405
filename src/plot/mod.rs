//! Declarative figures. A stage builds a [`Figure`] of [`Panel`]s holding [`Series`] (and
//! optionally a [`Heatmap`]); this module renders it to SVG and PNG with plotters and the
//! bundled DejaVu Sans font, so output is byte-identical run to run and needs no system fonts.
//!
//! ```
//! use grainflow::plot::{Figure, Panel, Series};
//! let fig = Figure::new(vec![Panel::new("(a) disks", "nu", "Z")
//!     .with(Series::points("simulation", [(0.1, 1.2, Some(0.01)), (0.2, 1.5, Some(0.02))]))
//!     .with(Series::line("Henderson", [(0.1, 1.23), (0.2, 1.57)]))]);
//! let svg = grainflow::plot::render_svg(&fig).unwrap();
//! assert!(svg.starts_with("<svg"));
//! ```

use std::ops::Range;
use std::path::Path;
use std::sync::Once;

use anyhow::{anyhow, Result};
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::fsutil::temp_sibling;

pub mod curves;

/// Pixel size of one panel.
pub const PANEL_SIZE: (u32, u32) = (560, 420);

const FONT: &str = "sans-serif";

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Style {
    /// Connected line, no markers.
    Line,
    /// Markers only.
    Points,
    /// Markers joined by a line.
    LinePoints,
}

/// One data point; `yerr` is a symmetric one-sigma error bar.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// Standard error of `y`, drawn as an error bar.
    pub yerr: Option<f64>,
}

/// A labelled set of points; colours are assigned by position in the panel.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// The data.
    pub points: Vec<Point>,
    /// Line, markers or both.
    pub style: Style,
}

impl Series {
    /// A series of `(x, y, yerr)` points with the given style.
    pub fn new(
        label: impl Into<String>,
        style: Style,
        points: impl IntoIterator<Item = (f64, f64, Option<f64>)>,
    ) -> Self {
        Series {
            label: label.into(),
            points: points
                .into_iter()
                .map(|(x, y, yerr)| Point { x, y, yerr })
                .collect(),
            style,
        }
    }

    /// A line through `(x, y)` points, e.g. a theory curve.
    pub fn line(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::new(
            label,
            Style::Line,
            points.into_iter().map(|(x, y)| (x, y, None)),
        )
    }

    /// Markers with optional error bars, e.g. measurements.
    pub fn points(
        label: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64, Option<f64>)>,
    ) -> Self {
        Self::new(label, Style::Points, points)
    }
}

/// A 2D grid of values drawn as coloured cells over `x_range` x `y_range`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Heatmap {
    /// Colour-bar label, with units.
    pub label: String,
    /// Extent of the grid along x (cell edges).
    pub x_range: (f64, f64),
    /// Extent along y.
    pub y_range: (f64, f64),
    /// Cells along x.
    pub nx: usize,
    /// Cells along y.
    pub ny: usize,
    /// Row-major `[ix][iy]`, `nx * ny` values; NaN cells are left blank.
    pub values: Vec<f64>,
}

/// One plot: axes, labels, series and an optional heatmap underneath them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Caption, e.g. "(a) hard disks".
    pub title: String,
    /// x-axis label with units.
    pub x_label: String,
    /// y-axis label with units.
    pub y_label: String,
    /// Logarithmic x axis (non-positive values are skipped).
    pub log_x: bool,
    /// Logarithmic y axis (non-positive values are skipped).
    pub log_y: bool,
    /// The curves.
    pub series: Vec<Series>,
    /// A colour map drawn before the series.
    pub heatmap: Option<Heatmap>,
}

impl Panel {
    /// An empty panel with linear axes.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series: Vec::new(),
            heatmap: None,
        }
    }

    /// Use a logarithmic x axis.
    pub fn log_x(mut self) -> Self {
        self.log_x = true;
        self
    }

    /// Use a logarithmic y axis.
    pub fn log_y(mut self) -> Self {
        self.log_y = true;
        self
    }

    /// Add a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Set the heatmap.
    pub fn heatmap(mut self, heatmap: Heatmap) -> Self {
        self.heatmap = Some(heatmap);
        self
    }
}

/// A figure: panels laid out row by row, `columns` per row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// The panels, (a), (b), ...
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
}

impl Figure {
    /// Panels side by side, at most three per row.
    pub fn new(panels: Vec<Panel>) -> Self {
        let columns = panels.len().clamp(1, 3);
        Figure { panels, columns }
    }

    /// Pixel size of the whole figure.
    pub fn size(&self) -> (u32, u32) {
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        (PANEL_SIZE.0 * cols as u32, PANEL_SIZE.1 * rows as u32)
    }
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/DejaVuSans.ttf");
        if plotters::style::register_font(FONT, FontStyle::Normal, bytes).is_err() {
            eprintln!("warning: the bundled font assets/DejaVuSans.ttf is invalid");
        }
    });
}

/// Render to an SVG document.
pub fn render_svg(fig: &Figure) -> Result<String> {
    register_font();
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, fig.size()).into_drawing_area();
        draw_figure(&root, fig)?;
        root.present().map_err(|e| anyhow!("rendering SVG: {e}"))?;
    }
    Ok(out)
}

/// Render to a PNG file, atomically (temporary file in the same folder, then rename).
pub fn write_png(fig: &Figure, path: &Path) -> Result<()> {
    register_font();
    let tmp = temp_sibling(path);
    let result = (|| -> Result<()> {
        {
            let root = BitMapBackend::new(&tmp, fig.size()).into_drawing_area();
            draw_figure(&root, fig)?;
            root.present().map_err(|e| anyhow!("rendering PNG: {e}"))?;
        }
        std::fs::rename(&tmp, path)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| e.context(format!("writing {}", path.display())))
}

fn draw_figure<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<()> {
    root.fill(&WHITE).map_err(|e| anyhow!("plotting: {e}"))?;
    let cols = fig.columns.max(1);
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        draw_panel(area, panel).map_err(|e| e.context(format!("panel `{}`", panel.title)))?;
    }
    Ok(())
}

/// Data bounds of a panel along one axis, padded; log axes use only positive values.
fn bounds(values: impl Iterator<Item = f64>, log: bool) -> Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { 0.1..10.0 } else { 0.0..1.0 };
    }
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = ((b - a) * 0.05).max(0.05);
        10f64.powf(a - pad)..10f64.powf(b + pad)
    } else {
        let pad = if hi > lo {
            (hi - lo) * 0.05
        } else {
            lo.abs().max(1.0) * 0.05
        };
        lo - pad..hi + pad
    }
}

fn panel_ranges(panel: &Panel) -> (Range<f64>, Range<f64>) {
    let pts = || panel.series.iter().flat_map(|s| s.points.iter());
    let hx = panel
        .heatmap
        .iter()
        .flat_map(|h| [h.x_range.0, h.x_range.1]);
    let hy = panel
        .heatmap
        .iter()
        .flat_map(|h| [h.y_range.0, h.y_range.1]);
    let x = bounds(pts().map(|p| p.x).chain(hx), panel.log_x);
    let ys = pts().flat_map(|p| {
        let e = p.yerr.unwrap_or(0.0);
        [p.y - e, p.y, p.y + e]
    });
    let y = bounds(ys.chain(hy), panel.log_y);
    (x, y)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<()> {
    let (x, y) = panel_ranges(panel);
    let (plot_area, bar_area) = if panel.heatmap.is_some() {
        let (w, _) = area.dim_in_pixel();
        let (a, b) = area.split_horizontally(w.saturating_sub(110));
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    match (panel.log_x, panel.log_y) {
        (false, false) => draw_xy(&plot_area, panel, x, y)?,
        (true, false) => draw_xy(&plot_area, panel, x.log_scale(), y)?,
        (false, true) => draw_xy(&plot_area, panel, x, y.log_scale())?,
        (true, true) => draw_xy(&plot_area, panel, x.log_scale(), y.log_scale())?,
    }
    if let (Some(bar), Some(h)) = (bar_area, &panel.heatmap) {
        draw_colour_bar(&bar, h)?;
    }
    Ok(())
}

/// Fixed palette (colour-blind friendly, Okabe-Ito order).
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Viridis-like colour map on [0, 1].
fn colour_map(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn value_range(h: &Heatmap) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in h.values.iter().filter(|v| v.is_finite()) {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

fn draw_xy<DB, X, Y>(area: &DrawingArea<DB, Shift>, panel: &Panel, x: X, y: Y) -> Result<()>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting: {e}");
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, 20))
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_labels(if panel.log_x { 6 } else { 10 })
        .y_labels(if panel.log_y { 6 } else { 10 })
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| err(&e))?;
    let ok_x = |v: f64| v.is_finite() && (!panel.log_x || v > 0.0);
    let ok_y = |v: f64| v.is_finite() && (!panel.log_y || v > 0.0);

    if let Some(h) = &panel.heatmap {
        let (lo, hi) = value_range(h);
        let dx = (h.x_range.1 - h.x_range.0) / h.nx.max(1) as f64;
        let dy = (h.y_range.1 - h.y_range.0) / h.ny.max(1) as f64;
        let cells = (0..h.nx).flat_map(|ix| (0..h.ny).map(move |iy| (ix, iy)));
        let rects = cells.filter_map(|(ix, iy)| {
            let v = *h.values.get(ix * h.ny + iy)?;
            let (x0, y0) = (h.x_range.0 + ix as f64 * dx, h.y_range.0 + iy as f64 * dy);
            (v.is_finite() && ok_x(x0) && ok_y(y0)).then(|| {
                let c = colour_map((v - lo) / (hi - lo));
                Rectangle::new([(x0, y0), (x0 + dx, y0 + dy)], c.filled())
            })
        });
        chart.draw_series(rects).map_err(|e| err(&e))?;
    }

    let mut legend = false;
    for (i, s) in panel.series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let pts: Vec<&Point> = s.points.iter().filter(|p| ok_x(p.x) && ok_y(p.y)).collect();
        let line = matches!(s.style, Style::Line | Style::LinePoints);
        let marks = matches!(s.style, Style::Points | Style::LinePoints);
        if line {
            let path = LineSeries::new(pts.iter().map(|p| (p.x, p.y)), colour.stroke_width(2));
            let anno = chart.draw_series(path).map_err(|e| err(&e))?;
            if !s.label.is_empty() {
                legend = true;
                anno.label(&s.label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            }
        }
        if marks {
            let bars: Vec<(f64, f64, f64)> = pts
                .iter()
                .filter_map(|p| {
                    let e = p.yerr.filter(|e| e.is_finite() && *e > 0.0)?;
                    let lo = if panel.log_y && p.y - e <= 0.0 {
                        p.y * 1e-3
                    } else {
                        p.y - e
                    };
                    Some((p.x, lo, p.y + e))
                })
                .collect();
            let style = colour.stroke_width(1);
            let stems = bars
                .iter()
                .map(|&(x, lo, hi)| PathElement::new(vec![(x, lo), (x, hi)], style));
            chart.draw_series(stems).map_err(|e| err(&e))?;
            let caps = bars.iter().flat_map(|&(x, lo, hi)| {
                [lo, hi].map(|y| {
                    EmptyElement::at((x, y)) + PathElement::new(vec![(-4, 0), (4, 0)], style)
                })
            });
            chart.draw_series(caps).map_err(|e| err(&e))?;
            let dots = pts
                .iter()
                .map(|p| Circle::new((p.x, p.y), 4, colour.filled()));
            let anno = chart.draw_series(dots).map_err(|e| err(&e))?;
            if !s.label.is_empty() && !line {
                legend = true;
                anno.label(&s.label)
                    .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
            }
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .label_font((FONT, 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

fn draw_colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, h: &Heatmap) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting colour bar: {e}");
    let (lo, hi) = value_range(h);
    let mut chart = ChartBuilder::on(area)
        .margin_top(44)
        .margin_bottom(60)
        .margin_left(4)
        .margin_right(12)
        .set_label_area_size(LabelAreaPosition::Right, 72)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_desc(&h.label)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(|e| err(&e))?;
    let steps = 64;
    let strips = (0..steps).map(|i| {
        let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
        let c = colour_map((a + b) / 2.0);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            c.filled(),
        )
    });
    chart.draw_series(strips).map_err(|e| err(&e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Figure {
        let a = Panel::new("(a) lin", "x", "y")
            .with(Series::points(
                "data",
                [(1.0, 2.0, Some(0.1)), (2.0, 3.0, None)],
            ))
            .with(Series::line("fit", [(1.0, 2.1), (2.0, 2.9)]));
        let b = Panel::new("(b) log", "Kn", "Q")
            .log_x()
            .log_y()
            .with(Series::new(
                "sweep",
                Style::LinePoints,
                [(0.01, 1.0, Some(2.0)), (1.0, 10.0, None)],
            ));
        let c = Panel::new("(c) map", "x", "y").heatmap(Heatmap {
            label: "nu".into(),
            x_range: (0.0, 1.0),
            y_range: (0.0, 2.0),
            nx: 2,
            ny: 3,
            values: vec![0.0, 1.0, 2.0, 3.0, f64::NAN, 5.0],
        });
        Figure::new(vec![a, b, c])
    }

    #[test]
    fn svg_is_deterministic_and_has_text() {
        let fig = sample();
        let one = render_svg(&fig).unwrap();
        assert_eq!(one, render_svg(&fig).unwrap());
        assert!(one.contains("(b) log") && one.contains("sweep"));
    }

    #[test]
    fn png_is_deterministic() {
        let dir = std::env::temp_dir().join(format!("grainflow-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let (p1, p2) = (dir.join("a.png"), dir.join("b.png"));
        write_png(&sample(), &p1).unwrap();
        write_png(&sample(), &p2).unwrap();
        let (a, b) = (std::fs::read(&p1).unwrap(), std::fs::read(&p2).unwrap());
        assert!(a.starts_with(b"\x89PNG") && a == b);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
