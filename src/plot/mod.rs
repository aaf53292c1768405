//! Declarative figures. A stage builds a [`Figure`] of [`Panel`]s holding [`Series`] (and
//! optionally a [`Heatmap`] and particle [`Discs`]); this module renders it to SVG and PNG with
//! plotters and the bundled DejaVu Sans font, so output is byte-identical run to run and needs
//! no system fonts.
//!
//! What a reviewer can rely on: no two layers of a panel share a colour and marker (or dash)
//! ([`look`]); log-axis ticks sit at exact powers of ten and read `10⁻⁴`, linear ones read as
//! short decimals ([`ticks`]); a legend covers no data point, going below the plot area when
//! every corner is taken ([`legend`]); discs are drawn at their true radius on equal axes; a
//! vector field taller than wide gets a panel of its region's shape, its cells coloured by the
//! vectors' x component and a scale arrow ([`arrows`]). Every text is measured with the font
//! before it is placed: titles wrap, tick labels thin out until they keep apart, long axis
//! labels shrink, and the boxes drawn are returned by [`render_svg_with_layout`] so a test can
//! check that none overlap ([`layout`]).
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
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use crate::fsutil::temp_sibling;

pub mod arrows;
pub mod curves;

pub mod layout;
pub mod legend;
pub mod look;
pub mod ticks;

use arrows::Arrows;
use layout::{PanelLayout, Rect, TextBox};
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
        self.cells().0
    }

    /// The figure's size and each panel's cell `(x, y, width, height)`: rows of `columns`
    /// panels, each panel [`PANEL_SIZE`] except a vector field taller than wide, which takes
    /// its region's shape ([`layout::tall_field`]); a row is as tall as its tallest panel.
    pub fn cells(&self) -> ((u32, u32), Vec<Cell>) {
        let cols = self.columns.max(1);
        let mut cells = Vec::with_capacity(self.panels.len());
        let (mut width, mut top) = (0u32, 0u32);
        for row in self.panels.chunks(cols) {
            let sizes: Vec<(u32, u32)> = row.iter().map(preferred_size).collect();
            let height = sizes.iter().map(|s| s.1).max().unwrap_or(PANEL_SIZE.1);
            let mut left = 0u32;
            for (w, _) in sizes {
                cells.push((left as i32, top as i32, w, height));
                left += w;
            }
            width = width.max(left);
            top += height;
        }
        if cells.is_empty() {
            return (PANEL_SIZE, cells);
        }
        ((width.max(1), top.max(1)), cells)
    }
}

/// A panel's cell in a figure, in pixels: `(left, top, width, height)`.
pub type Cell = (i32, i32, u32, u32);

/// Pixels a vector-field panel adds to its plot's width: the y-axis labels, margins and
/// colour bar.
const FIELD_SIDE: u32 = 64 + 2 * MARGIN as u32 + BAR_WIDTH;
/// Pixels a vector-field panel adds to its plot's height: a two-line title, the x-axis labels,
/// the scale arrow below and margins.
const FIELD_TOP_BOTTOM: u32 = 56 + 52 + 36 + 2 * MARGIN as u32;

/// A panel's preferred pixel size (see [`Figure::cells`]).
fn preferred_size(panel: &Panel) -> (u32, u32) {
    let (x, y) = panel_ranges(panel);
    match layout::tall_field(panel, &x, &y) {
        None => PANEL_SIZE,
        Some(aspect) => {
            let ph = layout::field_plot_height(aspect);
            let pw = (f64::from(ph) / aspect).round() as u32;
            (pw + FIELD_SIDE, ph + FIELD_TOP_BOTTOM)
        }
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
    Ok(render_svg_with_layout(fig)?.0)
}

/// Render to an SVG document and return, beside it, the boxes the renderer placed: each
/// panel's cell, plot area, colour bar and every text ([`layout::PanelLayout`]).
pub fn render_svg_with_layout(fig: &Figure) -> Result<(String, Vec<PanelLayout>)> {
    register_font();
    let mut out = String::new();
    let boxes;
    {
        let root = SVGBackend::with_string(&mut out, fig.size()).into_drawing_area();
        boxes = draw_figure(&root, fig)?;
        root.present().map_err(|e| anyhow!("rendering SVG: {e}"))?;
    }
    Ok((out, boxes))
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

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
) -> Result<Vec<PanelLayout>> {
    root.fill(&WHITE).map_err(|e| anyhow!("plotting: {e}"))?;
    let (_, cells) = fig.cells();
    let mut boxes = Vec::with_capacity(fig.panels.len());
    for (panel, &(x, y, w, h)) in fig.panels.iter().zip(cells.iter()) {
        let area = root.clone().shrink((x, y), (w, h));
        let mut rec = PanelLayout::default();
        draw_panel(&area, panel, &mut rec)
            .map_err(|e| e.context(format!("panel `{}`", panel.title)))?;
        boxes.push(rec);
    }
    Ok(boxes)
}

/// Blank space around each panel, pixels.
const MARGIN: i32 = 12;
/// Width of the colour-bar strip of a panel with a heatmap or coloured arrows, pixels.
const BAR_WIDTH: u32 = 110;
/// Title text size, pixels, and the smallest it shrinks to for a word wider than the panel.
const TITLE_FONT: u32 = 20;
/// Tick label text size, pixels.
const TICK_FONT: u32 = 14;
/// Axis label text size, pixels, and the smallest it shrinks to when too long for its axis.
const DESC_FONT: u32 = 16;
const DESC_FONT_MIN: u32 = 11;
/// The colour bar's name: its font and its top inside the bar strip.
const BAR_LABEL_FONT: u32 = 14;
const BAR_LABEL_TOP: i32 = 12;
/// The strip's chart starts at least this far down, and at least this far below the name
/// (its top tick label reaches about 8 px above the chart).
const BAR_TOP: i32 = 44;
const BAR_TICK_ROOM: i32 = 14;
/// Grid line colours at minor and labelled ticks.
const LIGHT_GRID: RGBColor = RGBColor(235, 235, 235);
const BOLD_GRID: RGBColor = RGBColor(200, 200, 200);
/// Length of a tick mark outside the plot, pixels.
const TICK_MARK: i32 = 4;
/// Space between the axis and its tick labels, pixels.
const TICK_GAP: i32 = 6;
/// Space between neighbouring texts, pixels.
const TEXT_GAP: i32 = 6;
/// Smallest space between two tick labels along the axis, pixels.
const TICK_SPACING: f64 = 12.0;
/// Legend text size, pixels, and the smallest it shrinks to below a plot short of room.
const LEGEND_FONT: u32 = 14;
const LEGEND_FONT_MIN: u32 = 11;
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
    let mut ends: Vec<(f64, f64)> = panel
        .arrows
        .iter()
        .flat_map(|a| a.segments())
        .flat_map(|(t, h)| [t, h])
        .collect();
    for a in &panel.arrows {
        for (x, y, _) in a.cells() {
            ends.extend([(x.start, y.start), (x.end, y.end)]);
        }
    }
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

/// Widen the x or the y range about its centre so that one data unit spans the same number
/// of pixels along both axes of a `plot`-sized area.
fn equalise(x: Range<f64>, y: Range<f64>, plot: (i32, i32)) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(plot.0.max(1)), f64::from(plot.1.max(1)));
    let per_pixel = ((x.end - x.start) / w).max((y.end - y.start) / h);
    let widen = |r: Range<f64>, pixels: f64| {
        let (mid, half) = ((r.start + r.end) / 2.0, per_pixel * pixels / 2.0);
        mid - half..mid + half
    };
    (widen(x, w), widen(y, h))
}

/// One legend line: its text and how its sample is drawn.
struct Entry {
    label: String,
    look: Look,
    line: bool,
    marks: bool,
    /// A scale arrow of this many pixels instead of a line or marker.
    arrow: Option<i32>,
}

/// Legend entries of the labelled layers; layer `i` (series first, then discs) has look `i`.
fn entries(panel: &Panel) -> Vec<Entry> {
    let series = panel.series.iter().enumerate().map(|(i, s)| Entry {
        label: s.label.clone(),
        look: look::look(i),
        line: matches!(s.style, Style::Line | Style::LinePoints),
        marks: matches!(s.style, Style::Points | Style::LinePoints),
        arrow: None,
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
        arrow: None,
    });
    series
        .chain(discs)
        .filter(|e| !e.label.is_empty())
        .collect()
}

/// The scale arrows of a panel's vector fields: the longest arrow's length in pixels at
/// `pixels_per_unit` along x, labelled with the vector length it stands for.
fn scale_entries(panel: &Panel, pixels_per_unit: f64) -> Vec<Entry> {
    panel
        .arrows
        .iter()
        .filter(|a| a.max_norm() > 0.0)
        .map(|a| Entry {
            label: format!("= {}", ticks::significant(a.max_norm(), 2)),
            look: look::look(0),
            line: false,
            marks: false,
            arrow: Some((a.longest * pixels_per_unit).round().max(4.0) as i32),
        })
        .collect()
}

/// Width of an entry's sample, pixels.
fn glyph_width(e: &Entry) -> i32 {
    e.arrow.map_or(LEGEND_GLYPH, |a| a.max(LEGEND_GLYPH))
}

/// A legend laid out in `columns` columns (filled top to bottom, then left to right).
struct LegendBox {
    font: u32,
    size: (i32, i32),
    row: i32,
    column: i32,
    columns: usize,
}

/// The legend's box for `columns` columns, from each entry's measured text.
fn legend_box(entries: &[Entry], columns: usize, measure: &Measure<'_>) -> Result<LegendBox> {
    legend_box_at(entries, columns, LEGEND_FONT, measure)
}

/// As [`legend_box`], at text size `font`.
fn legend_box_at(
    entries: &[Entry],
    columns: usize,
    font: u32,
    measure: &Measure<'_>,
) -> Result<LegendBox> {
    let (mut text_w, mut text_h) = (0, 0);
    let mut glyph = LEGEND_GLYPH;
    for e in entries {
        let (w, h) = measure(&e.label, font)?;
        text_w = text_w.max(w);
        text_h = text_h.max(h);
        glyph = glyph.max(glyph_width(e));
    }
    let columns = columns.clamp(1, entries.len().max(1));
    let rows = entries.len().div_ceil(columns) as i32;
    let row = text_h + 4;
    let column = glyph + LEGEND_PAD + text_w + LEGEND_PAD;
    Ok(LegendBox {
        font,
        size: (
            LEGEND_PAD + column * columns as i32,
            2 * LEGEND_PAD + row * rows,
        ),
        row,
        column,
        columns,
    })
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

/// An arrow head at pixel `head` for a shaft along the pixel direction `(dx, dy)`.
fn arrow_head(head: (i32, i32), (dx, dy): (f64, f64)) -> Option<PathElement<(i32, i32)>> {
    let len = dx.hypot(dy);
    if len < 2.0 {
        return None;
    }
    let (ux, uy) = (dx / len, dy / len);
    let barb = (len * 0.35).min(6.0);
    let wing = |s: f64| {
        let x = -ux * barb + s * -uy * barb * 0.5;
        let y = -uy * barb + s * ux * barb * 0.5;
        (head.0 + x.round() as i32, head.1 + y.round() as i32)
    };
    Some(PathElement::new(
        vec![wing(1.0), head, wing(-1.0)],
        BLACK.stroke_width(1),
    ))
}

/// Draw the legend box with its top-left corner at `origin` of `area`.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    origin: (i32, i32),
    entries: &[Entry],
    lb: &LegendBox,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("drawing the legend: {e}");
    let (x0, y0) = origin;
    let (w, h) = lb.size;
    let frame = [(x0, y0), (x0 + w, y0 + h)];
    area.draw(&Rectangle::new(frame, WHITE.mix(0.85).filled()))
        .map_err(|e| err(&e))?;
    area.draw(&Rectangle::new(frame, BLACK.stroke_width(1)))
        .map_err(|e| err(&e))?;
    let font = (FONT, lb.font).into_font().color(&BLACK);
    let rows = entries.len().div_ceil(lb.columns);
    let glyph = entries
        .iter()
        .map(glyph_width)
        .max()
        .unwrap_or(LEGEND_GLYPH);
    for (i, e) in entries.iter().enumerate() {
        let (col, row) = ((i / rows) as i32, (i % rows) as i32);
        let cy = y0 + LEGEND_PAD + lb.row * row + lb.row / 2;
        let gx = x0 + LEGEND_PAD + lb.column * col;
        let colour = e.look.rgb();
        if e.line {
            let sample = vec![(gx, cy), (gx + glyph, cy)];
            area.draw(&path::<DB, _>(sample, e.look.dash, colour.stroke_width(2)))
                .map_err(|e| err(&e))?;
        }
        if e.marks {
            let at = (gx + glyph / 2, cy);
            area.draw(&marker::<DB, _>(e.look.marker, at, colour.filled()))
                .map_err(|e| err(&e))?;
        }
        if let Some(px) = e.arrow {
            let (tail, head) = ((gx + glyph - px, cy), (gx + glyph, cy));
            area.draw(&PathElement::new(vec![tail, head], BLACK.stroke_width(1)))
                .map_err(|e| err(&e))?;
            if let Some(h) = arrow_head(head, (f64::from(px), 0.0)) {
                area.draw(&h).map_err(|e| err(&e))?;
            }
        }
        let text = font.pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(&e.label, &text, (gx + glyph + LEGEND_PAD, cy))
            .map_err(|e| err(&e))?;
    }
    Ok(())
}

/// Top-left pixel of a `size` legend box in `corner` of a `plot`-sized area.
fn corner_origin(corner: Corner, (w, h): (i32, i32), plot: (i32, i32)) -> (i32, i32) {
    let (pw, ph) = plot;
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

/// Measures a text at a font size, in pixels.
type Measure<'a> = dyn Fn(&str, u32) -> Result<(i32, i32)> + 'a;

/// The colour scale of a panel: its heatmap's (viridis over the values' range), else its
/// first vector field's x component (a diverging map symmetric about zero: for a (r, z)
/// field, V_r, so in- and outflow read as blue and red).
struct ColourScale {
    label: String,
    lo: f64,
    hi: f64,
    map: fn(f64) -> RGBColor,
}

fn colour_scale(panel: &Panel) -> Option<ColourScale> {
    if let Some(h) = &panel.heatmap {
        let (lo, hi) = value_range(h);
        return Some(ColourScale {
            label: h.label.clone(),
            lo,
            hi,
            map: colour_map,
        });
    }
    let a = panel.arrows.iter().find(|a| !a.cells().is_empty())?;
    let top = a
        .cells()
        .iter()
        .map(|c| c.2.abs())
        .fold(0.0, f64::max)
        .max(1e-300);
    Some(ColourScale {
        label: a
            .colour_label
            .clone()
            .unwrap_or_else(|| format!("arrow component along {}", panel.x_label)),
        lo: -top,
        hi: top,
        map: diverging_map,
    })
}

/// The ticks of one axis and the pixel room their labels need.
struct AxisTicks {
    bold: Vec<f64>,
    light: Vec<f64>,
}

/// Ticks of one axis of `pixels` length whose labels (measured) keep [`TICK_SPACING`] apart
/// and stay inside `room` (pixels along the axis, from the axis start): linear axes step up
/// through 1, 2, 5 x 10^k, log and named axes keep every k-th tick.
fn axis_ticks(
    r: &Range<f64>,
    labels: TickLabels<'_>,
    pixels: f64,
    vertical: bool,
    room: (f64, f64),
    measure: &Measure<'_>,
) -> AxisTicks {
    let frac = |v: f64| {
        if labels.log {
            (v.ln() - r.start.ln()) / (r.end.ln() - r.start.ln())
        } else {
            (v - r.start) / (r.end - r.start)
        }
    };
    let fits = |ticks: &[f64]| {
        let centres: Vec<f64> = ticks.iter().map(|&v| frac(v) * pixels).collect();
        let sizes: Vec<f64> = ticks
            .iter()
            .map(|&v| {
                let (w, h) = measure(&labels.label(v), TICK_FONT).unwrap_or((0, 0));
                f64::from(if vertical { h } else { w })
            })
            .collect();
        layout::spaced(&centres, &sizes, TICK_SPACING, room)
    };
    let (bold, light) = if let Some(names) = labels.names {
        let at: Vec<f64> = names.iter().map(|n| n.0).collect();
        layout::thin(&at, &fits)
    } else if labels.log {
        let (bold, mut light) = ticks::log_ticks(r.start, r.end);
        let (kept, dropped) = layout::thin(&bold, &fits);
        light.extend(dropped);
        (kept, light)
    } else {
        layout::linear_ticks(r, &fits)
    };
    AxisTicks { bold, light }
}

/// Where a panel's axes go: ranges, ticks, label areas and the plot rectangle (area pixels).
struct Axes {
    x: Range<f64>,
    y: Range<f64>,
    x_ticks: AxisTicks,
    y_ticks: AxisTicks,
    x_area: i32,
    y_area: i32,
    plot: Rect,
}

/// Lay out the axes in `region` (area pixels): the y-axis label area is as wide as its widest
/// tick label plus the axis label, the x-axis one as tall as a tick label plus the axis label;
/// equal-aspect panels are equalised for the resulting plot size.
fn axes_in(panel: &Panel, region: Rect, measure: &Measure<'_>) -> Result<Axes> {
    let tick_h = measure("0.9", TICK_FONT)?.1;
    let desc_h = measure("Ag", DESC_FONT)?.1;
    let x_area = TICK_GAP + tick_h / 2 + tick_h + TEXT_GAP + desc_h;
    let named = panel.named_ticks.as_ref();
    let (x0, y0) = panel_ranges(panel);
    let mut y_area = 64;
    let mut last = None;
    for _ in 0..4 {
        let (pw, ph) = (region.width() - y_area, region.height() - x_area);
        let (x, y) = if panel.equal_aspect && !panel.log_x && !panel.log_y {
            equalise(x0.clone(), y0.clone(), (pw, ph))
        } else {
            (x0.clone(), y0.clone())
        };
        let y_labels = TickLabels::new(&y, panel.log_y, named.map(|n| &n.1[..]));
        let top_room = f64::from(region.y0.min(TEXT_GAP));
        let y_ticks = axis_ticks(
            &y,
            y_labels,
            f64::from(ph),
            true,
            (-f64::from(tick_h) / 2.0, f64::from(ph) + top_room),
            measure,
        );
        let mut widest = 0;
        for &v in &y_ticks.bold {
            widest = widest.max(measure(&y_labels.label(v), TICK_FONT)?.0);
        }
        let needed = TEXT_GAP / 2 + desc_h + TEXT_GAP + widest + TICK_GAP;
        let done = needed == y_area;
        last = Some((x, y, y_ticks, pw, ph));
        if done {
            break;
        }
        y_area = needed;
    }
    let (x, y, y_ticks, _, _) = last.ok_or_else(|| anyhow!("laying out the axes"))?;
    let (pw, ph) = (region.width() - y_area, region.height() - x_area);
    let x_labels = TickLabels::new(&x, panel.log_x, named.map(|n| &n.0[..]));
    let left_room = f64::from(y_area - desc_h - TEXT_GAP);
    let x_ticks = axis_ticks(
        &x,
        x_labels,
        f64::from(pw),
        false,
        (-left_room, f64::from(pw + MARGIN - 1)),
        measure,
    );
    Ok(Axes {
        x,
        y,
        x_ticks,
        y_ticks,
        x_area,
        y_area,
        plot: Rect::at((region.x0 + y_area, region.y0), (pw, ph)),
    })
}

/// Fit `text` into `width` pixels by shrinking its font from `size` down to `min`.
fn fitted(text: &str, width: i32, size: u32, min: u32, measure: &Measure<'_>) -> Result<u32> {
    let mut s = size;
    while s > min && measure(text, s)?.0 > width {
        s -= 1;
    }
    Ok(s)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    rec: &mut PanelLayout,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting: {e}");
    let base = area.get_base_pixel();
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    rec.title = panel.title.clone();
    rec.panel = Some(Rect::at(base, (w, h)));
    let measure = |text: &str, size: u32| -> Result<(i32, i32)> {
        let style: TextStyle = (FONT, size).into();
        let (tw, th) = area
            .estimate_text_size(text, &style)
            .map_err(|e| anyhow!("measuring text `{text}`: {e}"))?;
        Ok((tw as i32, th as i32))
    };
    let abs = |r: Rect| Rect {
        x0: r.x0 + base.0,
        y0: r.y0 + base.1,
        x1: r.x1 + base.0,
        y1: r.y1 + base.1,
    };
    let mut text_at = |role: &'static str, text: &str, size: u32, at: (i32, i32)| -> Result<()> {
        let (tw, th) = measure(text, size)?;
        let style = (FONT, size)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Top));
        area.draw_text(text, &style, at).map_err(|e| err(&e))?;
        rec.texts.push(TextBox {
            role,
            text: text.to_string(),
            rect: abs(Rect::at(at, (tw, th))),
        });
        Ok(())
    };

    let scale = colour_scale(panel);
    let bar = if scale.is_some() { BAR_WIDTH as i32 } else { 0 };
    let (left, right) = (MARGIN, w - bar - MARGIN);

    // Title, wrapped to the panel's width (a word wider than it shrinks the font).
    let width = right - left;
    let longest_word = panel.title.split_whitespace().max_by_key(|s| s.len());
    let title_font = fitted(longest_word.unwrap_or(""), width, TITLE_FONT, 12, &measure)?;
    let lines = layout::wrap(&panel.title, width.max(1) as u32, &|s| {
        measure(s, title_font).map_or(u32::MAX, |m| m.0 as u32)
    });
    let line_h = measure("Ag", title_font)?.1 + 2;
    let mut top = MARGIN;
    for line in lines.iter().filter(|l| !l.is_empty()) {
        let tw = measure(line, title_font)?.0;
        text_at(
            "title",
            line,
            title_font,
            (left + ((width - tw) / 2).max(0), top),
        )?;
        top += line_h;
    }
    let tick_h = measure("0.9", TICK_FONT)?.1;
    top += TEXT_GAP + tick_h / 2;
    let mut region = Rect {
        x0: left,
        y0: top,
        x1: right,
        y1: h - MARGIN,
    };

    // The legend goes inside the plot where a corner is free of data, else below the plot.
    let mut axes = axes_in(panel, region, &measure)?;
    let per_unit = |a: &Axes| f64::from(a.plot.width()) / (a.x.end - a.x.start);
    let mut legend: Vec<Entry> = entries(panel);
    legend.extend(scale_entries(panel, per_unit(&axes)));
    let mut placement = None;
    if !legend.is_empty() {
        let lb = legend_box(&legend, 1, &measure)?;
        let (pw, ph) = (f64::from(axes.plot.width()), f64::from(axes.plot.height()));
        let fraction = (f64::from(lb.size.0) / pw, f64::from(lb.size.1) / ph);
        let inset = (f64::from(LEGEND_INSET) / pw, f64::from(LEGEND_INSET) / ph);
        let points = legend::data_fractions(panel, &axes.x, &axes.y);
        placement = Some(match legend::place(&points, fraction, inset) {
            Placement::Inside(corner) => (Placement::Inside(corner), lb),
            Placement::Outside => {
                // The largest text (14 down to 11 px) that leaves the plot half the panel.
                let mut lb = legend_box(&legend, 1, &measure)?;
                for font in (LEGEND_FONT_MIN..=LEGEND_FONT).rev() {
                    let one = legend_box_at(&legend, 1, font, &measure)?;
                    let columns = ((region.width() - LEGEND_PAD) / one.column.max(1)).max(1);
                    lb = legend_box_at(&legend, columns as usize, font, &measure)?;
                    let plot_h = region.height() - lb.size.1 - TEXT_GAP - axes.x_area;
                    if 2 * plot_h >= h {
                        break;
                    }
                }
                region.y1 -= lb.size.1 + TEXT_GAP;
                axes = axes_in(panel, region, &measure)?;
                legend.retain(|e| e.arrow.is_none());
                legend.extend(scale_entries(panel, per_unit(&axes)));
                let lb = legend_box_at(&legend, lb.columns, lb.font, &measure)?;
                (Placement::Outside, lb)
            }
        });
    }

    // Axes, mesh and data.
    let chart_area = area.clone().shrink(
        (region.x0, region.y0),
        (region.width().max(1) as u32, region.height().max(1) as u32),
    );
    let (x, y) = (axes.x.clone(), axes.y.clone());
    let sizes = (axes.x_area as u32, axes.y_area as u32);
    let colours = scale.as_ref();
    let drawn = match (panel.log_x, panel.log_y) {
        (false, false) => draw_xy(&chart_area, panel, x, y, &axes, sizes, colours)?,
        (true, false) => draw_xy(&chart_area, panel, x.log_scale(), y, &axes, sizes, colours)?,
        (false, true) => draw_xy(&chart_area, panel, x, y.log_scale(), &axes, sizes, colours)?,
        (true, true) => draw_xy(
            &chart_area,
            panel,
            x.log_scale(),
            y.log_scale(),
            &axes,
            sizes,
            colours,
        )?,
    };
    let plot = Rect {
        x0: drawn.plot.0.start - base.0,
        y0: drawn.plot.1.start - base.1,
        x1: drawn.plot.0.end - base.0,
        y1: drawn.plot.1.end - base.1,
    };
    rec.plot = Some(abs(plot));

    // Tick labels and axis labels, measured and placed beside the plot.
    let named = panel.named_ticks.as_ref();
    let x_labels = TickLabels::new(&axes.x, panel.log_x, named.map(|n| &n.0[..]));
    let y_labels = TickLabels::new(&axes.y, panel.log_y, named.map(|n| &n.1[..]));
    let label_top = plot.y1 + TICK_GAP + tick_h / 2;
    for (&v, &px) in axes.x_ticks.bold.iter().zip(&drawn.x_ticks) {
        let text = x_labels.label(v);
        if text.is_empty() {
            continue;
        }
        let tw = measure(&text, TICK_FONT)?.0;
        text_at(
            "x tick",
            &text,
            TICK_FONT,
            (px - base.0 - tw / 2, label_top),
        )?;
    }
    for (&v, &py) in axes.y_ticks.bold.iter().zip(&drawn.y_ticks) {
        let text = y_labels.label(v);
        if text.is_empty() {
            continue;
        }
        let (tw, th) = measure(&text, TICK_FONT)?;
        let at = (plot.x0 - TICK_GAP - tw, py - base.1 - th / 2);
        text_at("y tick", &text, TICK_FONT, at)?;
    }
    if !panel.x_label.is_empty() {
        let size = fitted(
            &panel.x_label,
            region.width(),
            DESC_FONT,
            DESC_FONT_MIN,
            &measure,
        )?;
        let tw = measure(&panel.x_label, size)?.0;
        let cx = ((plot.x0 + plot.x1) / 2).clamp(region.x0 + tw / 2, region.x1 - tw / 2);
        let at = (cx - tw / 2, label_top + tick_h + TEXT_GAP);
        text_at("x label", &panel.x_label, size, at)?;
    }
    if !panel.y_label.is_empty() {
        let size = fitted(
            &panel.y_label,
            plot.height(),
            DESC_FONT,
            DESC_FONT_MIN,
            &measure,
        )?;
        let (tw, th) = measure(&panel.y_label, size)?;
        let centre = (region.x0 + TEXT_GAP / 2 + th / 2, (plot.y0 + plot.y1) / 2);
        let style = (FONT, size)
            .into_font()
            .color(&BLACK)
            .transform(FontTransform::Rotate270)
            .pos(Pos::new(HPos::Center, VPos::Center));
        area.draw_text(&panel.y_label, &style, centre)
            .map_err(|e| err(&e))?;
        rec.texts.push(TextBox {
            role: "y label",
            text: panel.y_label.clone(),
            rect: abs(Rect::at((centre.0 - th / 2, centre.1 - tw / 2), (th, tw))),
        });
    }

    // The legend.
    match placement {
        Some((Placement::Inside(corner), lb)) => {
            let plotting = area.clone().shrink(
                (plot.x0, plot.y0),
                (plot.width() as u32, plot.height() as u32),
            );
            let origin = corner_origin(corner, lb.size, (plot.width(), plot.height()));
            draw_legend(&plotting, origin, &legend, &lb)?;
            let at = (plot.x0 + origin.0, plot.y0 + origin.1);
            rec.texts.push(TextBox {
                role: "legend",
                text: String::new(),
                rect: abs(Rect::at(at, lb.size)),
            });
        }
        Some((Placement::Outside, lb)) => {
            let x0 = left + ((width - lb.size.0) / 2).max(0);
            let at = (x0, region.y1 + TEXT_GAP);
            draw_legend(area, at, &legend, &lb)?;
            rec.texts.push(TextBox {
                role: "legend",
                text: String::new(),
                rect: abs(Rect::at(at, lb.size)),
            });
        }
        None => {}
    }

    if let Some(s) = &scale {
        let strip = Rect::at((w - bar, 0), (bar, h));
        // The scale's name, upright above the strip in its top margin, wrapped to the strip's
        // width: drawn as the chart's rotated axis description it landed beside the next
        // panel's y label.
        let room = strip.width() - 2 * TEXT_GAP;
        let longest_word = s.label.split_whitespace().max_by_key(|w| w.len());
        let size = fitted(
            longest_word.unwrap_or(""),
            room,
            BAR_LABEL_FONT,
            DESC_FONT_MIN,
            &measure,
        )?;
        let lines = layout::wrap(&s.label, room.max(1) as u32, &|t| {
            measure(t, size).map_or(u32::MAX, |m| m.0 as u32)
        });
        let line_h = measure("Ag", size)?.1 + 2;
        let style = (FONT, size)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Top));
        let mut y = strip.y0 + BAR_LABEL_TOP;
        for line in &lines {
            let (tw, th) = measure(line, size)?;
            let at = (strip.x0 + TEXT_GAP, y);
            area.draw_text(line, &style, at).map_err(|e| err(&e))?;
            rec.texts.push(TextBox {
                role: "colour bar label",
                text: line.clone(),
                rect: abs(Rect::at(at, (tw, th))),
            });
            y += line_h;
        }
        let top = (y - strip.y0 + BAR_TICK_ROOM).max(BAR_TOP);
        let bar_area = area.clone().shrink(
            (strip.x0, strip.y0),
            (strip.width() as u32, strip.height() as u32),
        );
        draw_colour_bar(&bar_area, s, top as u32)?;
        let ticks = Rect::at(
            (strip.x0, y),
            (strip.width(), strip.height() - (y - strip.y0)),
        );
        rec.colour_bar = Some(abs(strip));
        rec.texts.push(TextBox {
            role: "colour bar",
            text: String::new(),
            rect: abs(ticks),
        });
    }
    Ok(())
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
    interpolate(&STOPS, t)
}

/// A diverging (cool-warm) colour map on [0, 1], light grey at 1/2.
fn diverging_map(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (59.0, 76.0, 192.0),
        (141.0, 176.0, 254.0),
        (236.0, 236.0, 236.0),
        (244.0, 154.0, 123.0),
        (180.0, 4.0, 38.0),
    ];
    interpolate(&STOPS, t)
}

fn interpolate(stops: &[(f64, f64, f64)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (stops.len() - 1) as f64;
    let i = (s.floor() as usize).min(stops.len() - 2);
    let f = s - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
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

/// What [`draw_xy`] drew: the plot area and the tick positions, in backend pixels.
struct Drawn {
    plot: (Range<i32>, Range<i32>),
    x_ticks: Vec<i32>,
    y_ticks: Vec<i32>,
}

/// Mesh (without labels: the caller measures and places them), heatmap, coloured arrow cells,
/// discs, arrows and series of one panel.
fn draw_xy<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x: X,
    y: Y,
    axes: &Axes,
    (x_area, y_area): (u32, u32),
    colours: Option<&ColourScale>,
) -> Result<Drawn>
where
    DB: DrawingBackend,
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting: {e}");
    let mut chart = ChartBuilder::on(area)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(x, y)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .x_labels(0)
        .y_labels(0)
        .x_label_formatter(&|_| String::new())
        .y_label_formatter(&|_| String::new())
        .draw()
        .map_err(|e| err(&e))?;
    let (xs, ys) = (&axes.x, &axes.y);
    let columns = |ticks: &[f64], colour: RGBColor| -> Vec<PathElement<(f64, f64)>> {
        ticks
            .iter()
            .map(|&v| PathElement::new(vec![(v, ys.start), (v, ys.end)], colour.stroke_width(1)))
            .collect()
    };
    let rows = |ticks: &[f64], colour: RGBColor| -> Vec<PathElement<(f64, f64)>> {
        ticks
            .iter()
            .map(|&v| PathElement::new(vec![(xs.start, v), (xs.end, v)], colour.stroke_width(1)))
            .collect()
    };
    let light_x = columns(&axes.x_ticks.light, LIGHT_GRID);
    let bold_x = columns(&axes.x_ticks.bold, BOLD_GRID);
    chart.draw_series(light_x).map_err(|e| err(&e))?;
    chart
        .draw_series(rows(&axes.y_ticks.light, LIGHT_GRID))
        .map_err(|e| err(&e))?;
    chart.draw_series(bold_x).map_err(|e| err(&e))?;
    chart
        .draw_series(rows(&axes.y_ticks.bold, BOLD_GRID))
        .map_err(|e| err(&e))?;
    let ok_x = |v: f64| v.is_finite() && (!panel.log_x || v > 0.0);
    let ok_y = |v: f64| v.is_finite() && (!panel.log_y || v > 0.0);

    if let (Some(h), Some(c)) = (&panel.heatmap, colours) {
        let dx = (h.x_range.1 - h.x_range.0) / h.nx.max(1) as f64;
        let dy = (h.y_range.1 - h.y_range.0) / h.ny.max(1) as f64;
        let cells = (0..h.nx).flat_map(|ix| (0..h.ny).map(move |iy| (ix, iy)));
        let rects = cells.filter_map(|(ix, iy)| {
            let v = *h.values.get(ix * h.ny + iy)?;
            let (x0, y0) = (h.x_range.0 + ix as f64 * dx, h.y_range.0 + iy as f64 * dy);
            (v.is_finite() && ok_x(x0) && ok_y(y0)).then(|| {
                let colour = (c.map)((v - c.lo) / (c.hi - c.lo));
                Rectangle::new([(x0, y0), (x0 + dx, y0 + dy)], colour.filled())
            })
        });
        chart.draw_series(rects).map_err(|e| err(&e))?;
    } else if let Some(c) = colours {
        for a in &panel.arrows {
            let rects = a.cells().into_iter().map(|(cx, cy, u)| {
                let colour = (c.map)((u - c.lo) / (c.hi - c.lo));
                Rectangle::new([(cx.start, cy.start), (cx.end, cy.end)], colour.filled())
            });
            chart.draw_series(rects).map_err(|e| err(&e))?;
        }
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
            let base = area.get_base_pixel();
            let along = (f64::from(h.0 - t.0), f64::from(h.1 - t.1));
            if let Some(tip) = arrow_head((h.0 - base.0, h.1 - base.1), along) {
                area.draw(&tip).map_err(|e| err(&e))?;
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
    let (x_ref, y_ref) = (axes.x.start, axes.y.start);
    let drawn = Drawn {
        plot: chart.plotting_area().get_pixel_range(),
        x_ticks: axes
            .x_ticks
            .bold
            .iter()
            .map(|&v| chart.backend_coord(&(v, y_ref)).0)
            .collect(),
        y_ticks: axes
            .y_ticks
            .bold
            .iter()
            .map(|&v| chart.backend_coord(&(x_ref, v)).1)
            .collect(),
    };
    let base = area.get_base_pixel();
    let (bottom, left) = (drawn.plot.1.end - base.1, drawn.plot.0.start - base.0);
    for &px in &drawn.x_ticks {
        let px = px - base.0;
        let mark = PathElement::new(vec![(px, bottom), (px, bottom + TICK_MARK)], BLACK);
        area.draw(&mark).map_err(|e| err(&e))?;
    }
    for &py in &drawn.y_ticks {
        let py = py - base.1;
        let mark = PathElement::new(vec![(left - TICK_MARK, py), (left, py)], BLACK);
        area.draw(&mark).map_err(|e| err(&e))?;
    }
    Ok(drawn)
}

/// The colour strip and its tick labels in `area`, `top` pixels below its top (the room the
/// scale's name takes).
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    c: &ColourScale,
    top: u32,
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting colour bar: {e}");
    let (lo, hi) = (c.lo, c.hi);
    let mut chart = ChartBuilder::on(area)
        .margin_top(top)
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
        .y_label_formatter(&fmt)
        .label_style((FONT, 12))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(|e| err(&e))?;
    let steps = 64;
    let strips = (0..steps).map(|i| {
        let (a, b) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
        let colour = (c.map)((a + b) / 2.0);
        Rectangle::new(
            [(0.0, lo + a * (hi - lo)), (1.0, lo + b * (hi - lo))],
            colour.filled(),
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

    /// The sample figure's boxes: no overlaps, plots at least half their panels, and the
    /// heatmap panel's legend-free layout has a colour bar beside the plot, its name drawn
    /// inside the bar's own strip (so it cannot reach the next panel's y label).
    #[test]
    fn sample_layout_is_clean() {
        let fig = sample();
        let (_, boxes) = render_svg_with_layout(&fig).unwrap();
        assert_eq!(boxes.len(), 3);
        let d = layout::defects(&boxes, fig.size());
        assert!(d.is_empty(), "{d:#?}");
        let bar = boxes[2].colour_bar.expect("heatmap panel has a colour bar");
        assert!(bar.x0 >= boxes[2].plot.unwrap().x1);
        let name = boxes[2]
            .texts
            .iter()
            .find(|t| t.role == "colour bar label")
            .expect("the colour bar's name is a recorded text");
        assert!(!name.text.is_empty());
        assert!(
            name.rect.x0 >= bar.x0
                && name.rect.x1 <= bar.x1
                && name.rect.y0 >= bar.y0
                && name.rect.y1 <= bar.y1,
            "name {:?} outside the strip {bar:?}",
            name.rect
        );
    }

    /// A legend on a heatmap (which fills the plot, so no corner is free) goes below the
    /// plot, not over the cells; the plot keeps more than half the panel's height.
    #[test]
    fn legend_over_a_heatmap_goes_below() {
        let panel = Panel::new("(a) grid", "omega_i", "e_n")
            .heatmap(Heatmap {
                label: "Delta V_r".into(),
                x_range: (0.0, 3.0),
                y_range: (0.0, 2.0),
                nx: 3,
                ny: 2,
                values: vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            })
            .with(Series::points("vortices present", [(0.5, 0.5, None)]))
            .with(Series::points("undecided", [(1.5, 1.5, None)]));
        let (_, boxes) = render_svg_with_layout(&Figure::new(vec![panel])).unwrap();
        let plot = boxes[0].plot.unwrap();
        let legend = boxes[0].texts.iter().find(|t| t.role == "legend").unwrap();
        assert!(legend.rect.y0 >= plot.y1, "{legend:?} over {plot:?}");
        assert!(2 * plot.height() >= boxes[0].panel.unwrap().height());
    }

    /// A 1 x 4 vector field is laid out at its shape: the panel is taller than wide, the plot
    /// area's aspect is the region's (equal axes, within 15 %), its cells are coloured (a
    /// colour bar) and a scale arrow stands in a legend (inside where the padding leaves room
    /// free of cells, else below).
    #[test]
    fn tall_vector_field_fills_its_panel() {
        let field = (0..5).flat_map(|i| {
            (0..20).map(move |j| {
                (
                    0.1 + 0.2 * i as f64,
                    0.1 + 0.2 * j as f64,
                    0.5 - 0.2 * i as f64,
                    0.1,
                )
            })
        });
        let panel = Panel::new("(a) e_n = 0.9: 2 vortices", "(r - R_i)/d_w", "z / d_w")
            .arrows(Arrows::new(field, 0.2))
            .equal_aspect();
        let fig = Figure::new(vec![panel]);
        let (w, h) = fig.size();
        assert!(h > w, "{w} x {h}");
        let (_, boxes) = render_svg_with_layout(&fig).unwrap();
        let b = &boxes[0];
        let plot = b.plot.unwrap();
        let aspect = f64::from(plot.height()) / f64::from(plot.width());
        assert!((aspect / 4.0 - 1.0).abs() < 0.15, "plot {plot:?}");
        assert!(b.colour_bar.is_some());
        assert!(b.texts.iter().any(|t| t.role == "legend"));
        let d = layout::defects(&boxes, fig.size());
        assert!(d.is_empty(), "{d:#?}");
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
