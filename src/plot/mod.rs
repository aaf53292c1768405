//! Declarative figures. A stage builds a [`Figure`] of [`Panel`]s holding [`Series`] (and
//! optionally a [`Heatmap`] and particle [`Discs`]); this module renders it to SVG and PNG with
//! plotters and the bundled DejaVu Sans font, so output is byte-identical run to run and needs
//! no system fonts.
//!
//! What a reviewer can rely on: no two layers of a panel share a colour and marker (or dash)
//! ([`look`]); log-axis ticks sit at exact powers of ten and read `10⁻⁴`, linear ones read as
//! short decimals ([`ticks`]); a legend covers no data point, going outside the plot area when
//! every corner is taken ([`legend`]); discs are drawn at their true radius on equal axes.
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
use plotters::coord::combinators::WithKeyPoints;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use crate::fsutil::temp_sibling;

pub mod arrows;
pub mod curves;

pub mod legend;
pub mod look;
pub mod ticks;

use arrows::Arrows;
use legend::{Corner, Placement};
use look::{Dash, Look, Marker};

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

/// Particles drawn as discs of their true radius (in data units) at their centres, e.g. a
/// snapshot of particle positions. A panel holding discs draws equal axes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Discs {
    /// Legend text (empty: not in the legend).
    pub label: String,
    /// Centres `(x, y)` in data units.
    pub centres: Vec<(f64, f64)>,
    /// Radius in data units (d / 2 for particles of diameter d).
    pub radius: f64,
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
    /// Particle snapshots, drawn over the heatmap and under the series.
    #[serde(default)]
    pub discs: Vec<Discs>,
    /// One data unit spans as many pixels along y as along x (linear axes only).
    #[serde(default)]
    pub equal_aspect: bool,
    /// Vector fields drawn as arrows, over the heatmap and under the series.
    #[serde(default)]
    pub arrows: Vec<Arrows>,
    /// Named ticks `(x positions, y positions)`, each `(position, label)`, replacing the
    /// numeric ticks of both (linear) axes: e.g. the parameter values of a heatmap's columns and
    /// rows when the grid is drawn by index. Positions must be integers (cell centres at
    /// 0, 1, ...): the axis asks for one tick per name, which puts them on the integers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub named_ticks: Option<NamedTicks>,
}

/// Named ticks of a panel's x and y axes ([`Panel::named_ticks`]).
pub type NamedTicks = (Vec<(f64, String)>, Vec<(f64, String)>);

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
            discs: Vec::new(),
            equal_aspect: false,
            arrows: Vec::new(),
            named_ticks: None,
        }
    }

    /// Label both axes by name at the given positions instead of by number (linear axes).
    pub fn named_ticks(mut self, x: Vec<(f64, String)>, y: Vec<(f64, String)>) -> Self {
        self.named_ticks = Some((x, y));
        self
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

    /// Add particles of radius `radius` (data units) at `centres`, and make the axes equal so
    /// they are drawn round and to scale.
    pub fn discs(
        mut self,
        label: impl Into<String>,
        centres: impl IntoIterator<Item = (f64, f64)>,
        radius: f64,
    ) -> Self {
        self.discs.push(Discs {
            label: label.into(),
            centres: centres.into_iter().collect(),
            radius,
        });
        self.equal_aspect = true;
        self
    }

    /// Add a vector field drawn as arrows.
    pub fn arrows(mut self, arrows: Arrows) -> Self {
        self.arrows.push(arrows);
        self
    }

    /// Draw one data unit as long along y as along x.
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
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

/// Blank space around each panel, pixels.
const MARGIN: i32 = 12;
/// Height of the x-axis label area, pixels.
const X_LABEL_AREA: u32 = 48;
/// Width of the y-axis label area, pixels.
const Y_LABEL_AREA: u32 = 64;
/// Legend text size, pixels.
const LEGEND_FONT: u32 = 14;
/// Legend padding inside its box, pixels.
const LEGEND_PAD: i32 = 6;
/// Width of a legend entry's line or marker sample, pixels.
const LEGEND_GLYPH: i32 = 28;
/// Distance of the legend box from the plot area's edges, pixels.
const LEGEND_INSET: i32 = 6;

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
    let disc_extent = |along_x: bool| {
        panel.discs.iter().flat_map(move |d| {
            d.centres.iter().flat_map(move |&(cx, cy)| {
                let c = if along_x { cx } else { cy };
                [c - d.radius, c + d.radius]
            })
        })
    };
    let ends: Vec<(f64, f64)> = panel
        .arrows
        .iter()
        .flat_map(|a| a.segments())
        .flat_map(|(t, h)| [t, h])
        .collect();
    let x = bounds(
        pts()
            .map(|p| p.x)
            .chain(hx)
            .chain(disc_extent(true))
            .chain(ends.iter().map(|e| e.0)),
        panel.log_x,
    );
    let ys = pts().flat_map(|p| {
        let e = p.yerr.unwrap_or(0.0);
        [p.y - e, p.y, p.y + e]
    });
    let y = bounds(
        ys.chain(hy)
            .chain(disc_extent(false))
            .chain(ends.iter().map(|e| e.1)),
        panel.log_y,
    );
    (x, y)
}

/// Pixel size of the plot area inside a panel area (title already taken off).
fn plot_size((w, h): (u32, u32)) -> (u32, u32) {
    (
        w.saturating_sub(Y_LABEL_AREA).max(1),
        h.saturating_sub(X_LABEL_AREA).max(1),
    )
}

/// Widen the x or the y range about its centre so that one data unit spans the same number
/// of pixels along both axes of a `plot`-sized area.
fn equalise(x: Range<f64>, y: Range<f64>, plot: (u32, u32)) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(plot.0), f64::from(plot.1));
    let per_pixel = ((x.end - x.start) / w).max((y.end - y.start) / h);
    let widen = |r: Range<f64>, pixels: f64| {
        let (mid, half) = ((r.start + r.end) / 2.0, per_pixel * pixels / 2.0);
        mid - half..mid + half
    };
    (widen(x, w), widen(y, h))
}

/// The panel's ranges, equalised for a plot area inside `area` when the panel asks for it.
fn ranges_for(panel: &Panel, area: (u32, u32)) -> (Range<f64>, Range<f64>) {
    let (x, y) = panel_ranges(panel);
    if panel.equal_aspect && !panel.log_x && !panel.log_y {
        equalise(x, y, plot_size(area))
    } else {
        (x, y)
    }
}

/// One legend line: its text and how its sample is drawn.
struct Entry {
    label: String,
    look: Look,
    line: bool,
    marks: bool,
}

/// Legend entries of the labelled layers; layer `i` (series first, then discs) has look `i`.
fn entries(panel: &Panel) -> Vec<Entry> {
    let series = panel.series.iter().enumerate().map(|(i, s)| Entry {
        label: s.label.clone(),
        look: look::look(i),
        line: matches!(s.style, Style::Line | Style::LinePoints),
        marks: matches!(s.style, Style::Points | Style::LinePoints),
    });
    let n = panel.series.len();
    let discs = panel.discs.iter().enumerate().map(|(j, d)| Entry {
        label: d.label.clone(),
        look: Look {
            marker: Marker::Circle,
            ..look::look(n + j)
        },
        line: false,
        marks: true,
    });
    series
        .chain(discs)
        .filter(|e| !e.label.is_empty())
        .collect()
}

/// Pixel size of the legend box and the height of one row.
fn legend_size<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<((i32, i32), i32)> {
    let font: TextStyle = (FONT, LEGEND_FONT).into();
    let (mut text_w, mut text_h) = (0u32, 0u32);
    for e in entries {
        let (w, h) = area
            .estimate_text_size(&e.label, &font)
            .map_err(|e| anyhow!("measuring legend text: {e}"))?;
        text_w = text_w.max(w);
        text_h = text_h.max(h);
    }
    let row = text_h as i32 + 4;
    let w = 2 * LEGEND_PAD + LEGEND_GLYPH + LEGEND_PAD + text_w as i32;
    let h = 2 * LEGEND_PAD + row * entries.len() as i32;
    Ok(((w, h), row))
}

/// A marker of shape `m` centred on `at`, for any coordinate system.
fn marker<'a, DB: DrawingBackend + 'a, C: Clone + 'a>(
    m: Marker,
    at: C,
    style: ShapeStyle,
) -> DynElement<'a, DB, C> {
    let anchor = EmptyElement::at(at);
    match m {
        Marker::Circle => (anchor + Circle::new((0, 0), 4, style)).into_dyn(),
        Marker::Triangle => (anchor + TriangleMarker::new((0, 0), 5, style)).into_dyn(),
        Marker::Square => (anchor + Rectangle::new([(-4, -4), (4, 4)], style)).into_dyn(),
        Marker::Diamond => {
            (anchor + Polygon::new(vec![(0, -5), (5, 0), (0, 5), (-5, 0)], style)).into_dyn()
        }
    }
}

/// A line through `points` in the look's dash pattern.
fn path<'a, DB: DrawingBackend + 'a, C: Clone + 'a>(
    points: Vec<C>,
    dash: Dash,
    style: ShapeStyle,
) -> DynElement<'a, DB, C> {
    match dash.pattern() {
        None => PathElement::new(points, style).into_dyn(),
        Some((on, off)) => DashedPathElement::new(points, on, off, style).into_dyn(),
    }
}

/// Draw the legend box with its top-left corner at `origin` of `area`.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    origin: (i32, i32),
    entries: &[Entry],
    ((w, h), row): ((i32, i32), i32),
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("drawing the legend: {e}");
    let (x0, y0) = origin;
    let frame = [(x0, y0), (x0 + w, y0 + h)];
    area.draw(&Rectangle::new(frame, WHITE.mix(0.85).filled()))
        .map_err(|e| err(&e))?;
    area.draw(&Rectangle::new(frame, BLACK.stroke_width(1)))
        .map_err(|e| err(&e))?;
    let font = (FONT, LEGEND_FONT).into_font().color(&BLACK);
    for (i, e) in entries.iter().enumerate() {
        let cy = y0 + LEGEND_PAD + row * i as i32 + row / 2;
        let gx = x0 + LEGEND_PAD;
        let colour = e.look.rgb();
        if e.line {
            let sample = vec![(gx, cy), (gx + LEGEND_GLYPH, cy)];
            area.draw(&path::<DB, _>(sample, e.look.dash, colour.stroke_width(2)))
                .map_err(|e| err(&e))?;
        }
        if e.marks {
            let at = (gx + LEGEND_GLYPH / 2, cy);
            area.draw(&marker::<DB, _>(e.look.marker, at, colour.filled()))
                .map_err(|e| err(&e))?;
        }
        let text = font.pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(&e.label, &text, (gx + LEGEND_GLYPH + LEGEND_PAD, cy))
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

/// Top-left pixel of a `size` legend box in `corner` of a `plot`-sized area.
fn corner_origin(corner: Corner, (w, h): (i32, i32), plot: (u32, u32)) -> (i32, i32) {
    let (pw, ph) = (plot.0 as i32, plot.1 as i32);
    let x = match corner {
        Corner::UpperLeft | Corner::LowerLeft => LEGEND_INSET,
        Corner::UpperRight | Corner::LowerRight => pw - LEGEND_INSET - w,
    };
    let y = match corner {
        Corner::UpperLeft | Corner::UpperRight => LEGEND_INSET,
        Corner::LowerLeft | Corner::LowerRight => ph - LEGEND_INSET - h,
    };
    (x, y)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting: {e}");
    let (plot_area, bar_area) = if panel.heatmap.is_some() {
        let (w, _) = area.dim_in_pixel();
        let (a, b) = area.split_horizontally(w.saturating_sub(110));
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    let inner = plot_area
        .margin(MARGIN, MARGIN, MARGIN, MARGIN)
        .titled(&panel.title, (FONT, 20))
        .map_err(|e| err(&e))?;
    let entries = entries(panel);
    let legend = if entries.is_empty() {
        None
    } else {
        let size = legend_size(&inner, &entries)?;
        let (x, y) = ranges_for(panel, inner.dim_in_pixel());
        let (pw, ph) = plot_size(inner.dim_in_pixel());
        let (pw, ph) = (f64::from(pw), f64::from(ph));
        let fraction = (f64::from(size.0 .0) / pw, f64::from(size.0 .1) / ph);
        let inset = (f64::from(LEGEND_INSET) / pw, f64::from(LEGEND_INSET) / ph);
        let points = legend::data_fractions(panel, &x, &y);
        Some((size, legend::place(&points, fraction, inset)))
    };
    let (chart_area, strip) = match legend {
        Some((((w, _), _), Placement::Outside)) => {
            let (iw, _) = inner.dim_in_pixel();
            let keep = iw.saturating_sub((w + 2 * LEGEND_INSET) as u32);
            let (a, b) = inner.split_horizontally(keep);
            (a, Some(b))
        }
        _ => (inner, None),
    };
    let (x, y) = ranges_for(panel, chart_area.dim_in_pixel());
    let named = panel.named_ticks.as_ref();
    let labels = (
        TickLabels::new(&x, panel.log_x, named.map(|n| &n.0[..])),
        TickLabels::new(&y, panel.log_y, named.map(|n| &n.1[..])),
    );
    let plotting = match (panel.log_x, panel.log_y) {
        (false, false) => draw_xy(&chart_area, panel, x, y, labels)?,
        (true, false) => draw_xy(&chart_area, panel, log_axis(x), y, labels)?,
        (false, true) => draw_xy(&chart_area, panel, x, log_axis(y), labels)?,
        (true, true) => draw_xy(&chart_area, panel, log_axis(x), log_axis(y), labels)?,
    };
    match (legend, strip) {
        (Some((size, Placement::Inside(corner))), _) => {
            let origin = corner_origin(corner, size.0, plotting.dim_in_pixel());
            draw_legend(&plotting, origin, &entries, size)?;
        }
        (Some((size, Placement::Outside)), Some(strip)) => {
            draw_legend(&strip, (LEGEND_INSET, 0), &entries, size)?;
        }
        _ => {}
    }
    if let (Some(bar), Some(h)) = (bar_area, &panel.heatmap) {
        draw_colour_bar(&bar, h)?;
    }
    Ok(())
}

/// A log axis over `r` with ticks at exact powers of ten ([`ticks::log_ticks`]).
fn log_axis(r: Range<f64>) -> WithKeyPoints<LogCoord<f64>> {
    let (bold, light) = ticks::log_ticks(r.start, r.end);
    r.log_scale().with_key_points(bold).with_light_points(light)
}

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

/// How one axis labels its ticks: by name ([`Panel::named_ticks`]), [`ticks::log_label`] or
/// [`ticks::linear_label`].
#[derive(Clone, Copy)]
struct TickLabels<'a> {
    log: bool,
    span: f64,
    decades: bool,
    names: Option<&'a [(f64, String)]>,
}

impl<'a> TickLabels<'a> {
    fn new(r: &Range<f64>, log: bool, names: Option<&'a [(f64, String)]>) -> Self {
        TickLabels {
            log,
            span: r.end - r.start,
            decades: log && ticks::labels_decades(r.start, r.end),
            names: names.filter(|_| !log),
        }
    }

    /// Ticks to ask for: one per name, else about ten.
    fn count(self) -> usize {
        self.names.map_or(10, |n| n.len().max(2))
    }

    fn label(self, v: f64) -> String {
        if let Some(names) = self.names {
            let near = names
                .iter()
                .find(|(p, _)| (p - v).abs() <= 1e-9 * self.span.abs().max(1.0));
            return near.map_or_else(String::new, |(_, name)| name.clone());
        }
        if self.log {
            ticks::log_label(v, self.decades)
        } else {
            ticks::linear_label(v, self.span)
        }
    }
}

/// Axes, heatmap, discs and series of one panel; returns the plot area (pixel coordinates)
/// for the legend.
fn draw_xy<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x: X,
    y: Y,
    (x_labels, y_labels): (TickLabels<'_>, TickLabels<'_>),
) -> Result<DrawingArea<DB, Shift>>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting: {e}");
    let mut chart = ChartBuilder::on(area)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x, y)
        .map_err(|e| err(&e))?;
    let x_fmt = |v: &f64| x_labels.label(*v);
    let y_fmt = |v: &f64| y_labels.label(*v);
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_labels(x_labels.count())
        .y_labels(y_labels.count())
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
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

    let n = panel.series.len();
    for (j, d) in panel.discs.iter().enumerate() {
        let colour = look::look(n + j).rgb();
        let (px0, _) = chart.backend_coord(&(0.0, 0.0));
        let (px1, _) = chart.backend_coord(&(d.radius, 0.0));
        let r = ((px1 - px0).unsigned_abs()).max(1);
        let ok = |&&(cx, cy): &&(f64, f64)| ok_x(cx) && ok_y(cy);
        let discs = d
            .centres
            .iter()
            .filter(ok)
            .map(|&c| Circle::new(c, r, colour.mix(0.8).filled()));
        chart.draw_series(discs).map_err(|e| err(&e))?;
    }

    for a in &panel.arrows {
        let style = BLACK.stroke_width(1);
        for (tail, head) in a.segments() {
            if !(ok_x(tail.0) && ok_y(tail.1) && ok_x(head.0) && ok_y(head.1)) {
                continue;
            }
            let shaft = PathElement::new(vec![tail, head], style);
            chart.plotting_area().draw(&shaft).map_err(|e| err(&e))?;
            let (t, h) = (chart.backend_coord(&tail), chart.backend_coord(&head));
            let (dx, dy) = (f64::from(h.0 - t.0), f64::from(h.1 - t.1));
            let len = dx.hypot(dy);
            if len >= 2.0 {
                let (ux, uy) = (dx / len, dy / len);
                let barb = (len * 0.35).min(5.0);
                let wing = |s: f64| {
                    let x = -ux * barb + s * -uy * barb * 0.5;
                    let y = -uy * barb + s * ux * barb * 0.5;
                    (x.round() as i32, y.round() as i32)
                };
                let head_shape = EmptyElement::at(head)
                    + PathElement::new(vec![wing(1.0), (0, 0), wing(-1.0)], style);
                chart
                    .plotting_area()
                    .draw(&head_shape)
                    .map_err(|e| err(&e))?;
            }
        }
    }

    for (i, s) in panel.series.iter().enumerate() {
        let look = look::look(i);
        let colour = look.rgb();
        let pts: Vec<&Point> = s.points.iter().filter(|p| ok_x(p.x) && ok_y(p.y)).collect();
        if matches!(s.style, Style::Line | Style::LinePoints) {
            let line = pts.iter().map(|p| (p.x, p.y)).collect();
            let element = path::<DB, _>(line, look.dash, colour.stroke_width(2));
            chart.plotting_area().draw(&element).map_err(|e| err(&e))?;
        }
        if matches!(s.style, Style::Points | Style::LinePoints) {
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
            for p in &pts {
                let dot = marker::<DB, _>(look.marker, (p.x, p.y), colour.filled());
                chart.plotting_area().draw(&dot).map_err(|e| err(&e))?;
            }
        }
    }
    Ok(chart.plotting_area().strip_coord_spec())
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
    let fmt = |v: &f64| ticks::linear_label(*v, hi - lo);
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .disable_x_axis()
        .y_desc(&h.label)
        .y_label_formatter(&fmt)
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

    /// Value of attribute `name` in an SVG tag.
    fn attr(tag: &str, name: &str) -> f64 {
        let start = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        let len = tag[start..].find('"').unwrap();
        tag[start..start + len].parse().unwrap()
    }

    /// Discs are SVG circles scaled from data units on equal axes: one radius for one layer,
    /// twice the pixels for twice the radius, and the same pixels per unit along x and y.
    #[test]
    fn discs_render_as_circles_to_scale() {
        let panel = Panel::new("(a) snapshot", "x / d", "y / d")
            .discs("e_n = 0.9", [(1.0, 1.0), (9.0, 1.0), (1.0, 7.0)], 1.0)
            .discs("", [(6.0, 6.0)], 2.0);
        assert!(panel.equal_aspect, "discs make the axes equal");
        let svg = render_svg(&Figure::new(vec![panel])).unwrap();
        let circles: Vec<&str> = svg
            .split("<circle")
            .skip(1)
            .map(|t| &t[..t.find("/>").unwrap()])
            .collect();
        // Three small discs, one large, then the legend's marker for the labelled layer.
        assert_eq!(circles.len(), 5, "{svg}");
        let r: Vec<f64> = circles.iter().map(|c| attr(c, "r")).collect();
        assert!(r[0] > 10.0 && r[0] == r[1] && r[1] == r[2], "{r:?}");
        assert!((r[3] - 2.0 * r[0]).abs() <= 1.0, "{r:?}");
        let cx = |i: usize| attr(circles[i], "cx");
        let cy = |i: usize| attr(circles[i], "cy");
        let across = cx(1) - cx(0);
        let up = cy(0) - cy(2);
        assert!(
            (across / 8.0 - up / 6.0).abs() <= 1.0,
            "{across} px / 8, {up} px / 6"
        );
        assert!(
            (across / 8.0 - r[0]).abs() <= 1.0,
            "radius {} px, {across} px / 8",
            r[0]
        );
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
