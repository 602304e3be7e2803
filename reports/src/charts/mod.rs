//! Line charts, cumulative fragment-mass curves, histograms, convergence and
//! work-precision plots.
//!
//! All functions take a [`ChartSpec`] (title, axis labels *with units*, scales,
//! optional ranges, figure size, legend placement), write one PNG and return
//! [`ReportError`] naming the file when they cannot. Points that cannot be
//! shown (non-finite, or non-positive on a log axis) are skipped; a call with
//! nothing left to draw is an [`ReportError::EmptyData`].

use std::path::Path;

use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use crate::style::{
    Axis, Chart, DrawResult, build_chart, densify, finish_chart, legend_box_px, legend_corner,
    palette, prepare_output,
};
use crate::{DEFAULT_SIZE, ReportError};

mod convergence;
mod fragments;
mod histogram;

pub use convergence::{convergence_plot, work_precision};
pub use fragments::loglog_cumulative_mass;
pub use histogram::histogram_with_expectation;

/// Axis scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Scale {
    /// Linear axis.
    #[default]
    Linear,
    /// Base-10 logarithmic axis; ticks at decades labelled `10ⁿ`.
    Log,
}

/// Where the legend box goes, inside the plot area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LegendPosition {
    /// The corner that covers the fewest data points.
    #[default]
    Auto,
    /// Top left corner.
    UpperLeft,
    /// Top right corner.
    UpperRight,
    /// Bottom left corner.
    LowerLeft,
    /// Bottom right corner.
    LowerRight,
    /// No legend.
    Hidden,
}

/// Title, axis labels, scales and size of a chart.
///
/// Axis labels should carry their units, e.g. `"time t (µs)"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChartSpec {
    /// Title drawn above the plot (empty: none).
    pub title: String,
    /// Horizontal axis label, with unit.
    pub x_label: String,
    /// Vertical axis label, with unit.
    pub y_label: String,
    /// Horizontal scale (some plots force log, see each function).
    pub x_scale: Scale,
    /// Vertical scale (some plots force log, see each function).
    pub y_scale: Scale,
    /// Fixed horizontal range in data units; `None`: fitted to the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range in data units; `None`: fitted to the data.
    pub y_range: Option<(f64, f64)>,
    /// Figure size in pixels (width, height); default 1000 × 800.
    pub size: (u32, u32),
    /// Legend placement.
    pub legend: LegendPosition,
}

impl ChartSpec {
    /// Linear axes, fitted ranges, 1000 × 800 px, automatic legend.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            size: DEFAULT_SIZE,
            legend: LegendPosition::Auto,
        }
    }

    /// Sets both scales.
    pub fn scales(mut self, x: Scale, y: Scale) -> Self {
        self.x_scale = x;
        self.y_scale = y;
        self
    }

    /// Sets the figure size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// Fixes the horizontal range (data units).
    pub fn x_range(mut self, lo: f64, hi: f64) -> Self {
        self.x_range = Some((lo, hi));
        self
    }

    /// Fixes the vertical range (data units).
    pub fn y_range(mut self, lo: f64, hi: f64) -> Self {
        self.y_range = Some((lo, hi));
        self
    }

    /// Sets the legend placement.
    pub fn legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }
}

/// How a [`Series`] is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum SeriesStyle {
    /// Solid line.
    #[default]
    Line,
    /// Dashed line (e.g. an analytic or reference solution).
    Dashed,
    /// Markers only.
    Markers,
    /// Solid line with markers.
    LineMarkers,
}

/// One curve of a [`line_chart`]. Colour and marker shape follow its index.
#[derive(Debug, Clone, PartialEq)]
pub struct Series<'a> {
    /// Legend entry (empty: no entry).
    pub label: String,
    /// Abscissae.
    pub xs: &'a [f64],
    /// Ordinates, same length as `xs`.
    pub ys: &'a [f64],
    /// Line, markers or both.
    pub style: SeriesStyle,
}

impl<'a> Series<'a> {
    /// A series with the given style.
    pub fn new(label: impl Into<String>, xs: &'a [f64], ys: &'a [f64], style: SeriesStyle) -> Self {
        Self {
            label: label.into(),
            xs,
            ys,
            style,
        }
    }

    /// A solid line.
    pub fn line(label: impl Into<String>, xs: &'a [f64], ys: &'a [f64]) -> Self {
        Self::new(label, xs, ys, SeriesStyle::Line)
    }

    /// Markers only.
    pub fn markers(label: impl Into<String>, xs: &'a [f64], ys: &'a [f64]) -> Self {
        Self::new(label, xs, ys, SeriesStyle::Markers)
    }
}

fn is_log(s: Scale) -> bool {
    s == Scale::Log
}

/// Draws markers made by `make` (an element centred on the given pixel
/// offset) at `pts`, with an optional legend entry (line of `len` px + marker).
fn draw_shape<'a, 'b: 'a, E, F>(
    chart: &mut Chart<'a, 'b>,
    pts: &[(f64, f64)],
    make: F,
    legend: Option<(&str, ShapeStyle, i32)>,
) -> DrawResult<()>
where
    F: Fn((i32, i32)) -> E + Copy + 'a,
    E: Drawable<BitMapBackend<'b>> + 'a,
    for<'x> &'x E: PointCollection<'x, (i32, i32)>,
{
    let anno = chart.draw_series(pts.iter().map(|&p| EmptyElement::at(p) + make((0, 0))))?;
    if let Some((label, line, len)) = legend {
        anno.label(label).legend(move |(x, y)| {
            // Spelled out: the `E` bounds above would otherwise capture the
            // trait selection for the path element.
            let path = PathElement::new(vec![(0, 0), (len, 0)], line);
            <EmptyElement<(i32, i32), BitMapBackend<'b>> as std::ops::Add<
                PathElement<(i32, i32)>,
            >>::add(EmptyElement::at((x, y)), path)
                + make((22, 0))
        });
    }
    Ok(())
}

/// Markers of shape `index % 4`: circle, square, triangle, diamond.
fn draw_markers<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    pts: &[(f64, f64)],
    index: usize,
    color: RGBColor,
    legend: Option<(&str, ShapeStyle, i32)>,
) -> DrawResult<()> {
    let style = color.filled();
    let s = 5;
    match index % 4 {
        0 => draw_shape(chart, pts, move |c| Circle::new(c, s, style), legend),
        1 => draw_shape(
            chart,
            pts,
            move |(x, y)| Rectangle::new([(x - s + 1, y - s + 1), (x + s - 1, y + s - 1)], style),
            legend,
        ),
        2 => draw_shape(
            chart,
            pts,
            move |c| TriangleMarker::new(c, s + 1, style),
            legend,
        ),
        _ => draw_shape(
            chart,
            pts,
            move |(x, y)| {
                Polygon::new(
                    vec![
                        (x, y - s - 1),
                        (x + s + 1, y),
                        (x, y + s + 1),
                        (x - s - 1, y),
                    ],
                    style,
                )
            },
            legend,
        ),
    }
}

/// Splits a curve into runs of drawable points (plot coordinates).
fn runs(x: &Axis, y: &Axis, xs: &[f64], ys: &[f64]) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for (&a, &b) in xs.iter().zip(ys) {
        match (x.plot(a), y.plot(b)) {
            (Some(p), Some(q)) => out.last_mut().expect("never empty").push((p, q)),
            _ => {
                if !out.last().expect("never empty").is_empty() {
                    out.push(Vec::new());
                }
            }
        }
    }
    out.retain(|r| !r.is_empty());
    out
}

/// Decides the legend corner. In `Auto` mode, when every corner would hide
/// data and the y range is not fixed, head-room is added on top of `y` so the
/// legend sits above the data.
fn place_legend(
    spec: &ChartSpec,
    occupied: &[(f64, f64)],
    x: &Axis,
    y: &mut Axis,
    labels: &[&str],
) -> Option<SeriesLabelPosition> {
    if labels.is_empty() {
        return None;
    }
    Some(match spec.legend {
        LegendPosition::Hidden => return None,
        LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
        LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
        LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
        LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
        LegendPosition::Auto => {
            let (bw, bh) = legend_box_px(labels);
            let pw = f64::from(spec.size.0.saturating_sub(150).max(100));
            let ph = f64::from(spec.size.1.saturating_sub(170).max(100));
            let frac = ((f64::from(bw) + 10.0) / pw, (f64::from(bh) + 10.0) / ph);
            let (pos, count) = legend_corner(occupied, x, y, frac);
            if count == 0 || spec.y_range.is_some() || frac.1 > 0.6 {
                pos
            } else {
                let span = (y.hi - y.lo) / (1.0 - frac.1 - 0.03);
                *y = Axis::with_plot_range(y.log, y.lo, y.lo + span);
                legend_corner(occupied, x, y, frac).0
            }
        }
    })
}

/// Opens the PNG, runs `draw` on the root area and writes the file.
fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&crate::style::Root<'_>) -> DrawResult<()>,
) -> Result<(), ReportError> {
    prepare_output(path, size)?;
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)
        .map_err(|e| ReportError::drawing(path, e))?;
    draw(&root).map_err(|e| ReportError::drawing(path, e))?;
    root.present().map_err(|e| ReportError::drawing(path, e))
}

/// Draws one curve (all its runs); the legend entry goes on the first run.
fn draw_curve<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    runs: &[Vec<(f64, f64)>],
    index: usize,
    color: RGBColor,
    style: SeriesStyle,
    label: &str,
) -> DrawResult<()> {
    let line = color.stroke_width(2);
    let with_line = style != SeriesStyle::Markers;
    let with_markers = matches!(style, SeriesStyle::Markers | SeriesStyle::LineMarkers);
    for (r, pts) in runs.iter().enumerate() {
        let mut legend_done = r > 0 || label.is_empty();
        if with_line {
            let anno = if style == SeriesStyle::Dashed {
                chart.draw_series(DashedLineSeries::new(pts.iter().copied(), 12, 7, line))?
            } else {
                chart.draw_series(LineSeries::new(pts.iter().copied(), line))?
            };
            if !legend_done && !with_markers {
                let dashed = style == SeriesStyle::Dashed;
                anno.label(label).legend(move |(x, y)| {
                    if dashed {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (12, 0)], line)
                            + PathElement::new(vec![(20, 0), (32, 0)], line)
                            + PathElement::new(vec![(40, 0), (44, 0)], line)
                    } else {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (44, 0)], line)
                            + PathElement::new(vec![(0, 0), (0, 0)], line)
                            + PathElement::new(vec![(0, 0), (0, 0)], line)
                    }
                });
                legend_done = true;
            }
        }
        if with_markers {
            let len = if with_line { 44 } else { 0 };
            let legend = (!legend_done).then_some((label, line, len));
            draw_markers(chart, pts, index, color, legend)?;
        }
    }
    Ok(())
}

/// Line chart of several series, linear or log axes per `spec`.
///
/// Each series needs `xs.len() == ys.len()`; series are coloured from a
/// colour-blind-aware palette in order, with marker shapes cycling through
/// circle, square, triangle, diamond. A non-finite point (or a non-positive
/// one on a log axis) breaks the line.
pub fn line_chart(
    path: impl AsRef<Path>,
    spec: &ChartSpec,
    series: &[Series<'_>],
) -> Result<(), ReportError> {
    let path = path.as_ref();
    if series.is_empty() {
        return Err(ReportError::empty(path, "no series"));
    }
    for s in series {
        if s.xs.len() != s.ys.len() {
            return Err(ReportError::invalid(
                path,
                format!(
                    "series {:?}: {} x values but {} y values",
                    s.label,
                    s.xs.len(),
                    s.ys.len()
                ),
            ));
        }
    }
    let (lx, ly) = (is_log(spec.x_scale), is_log(spec.y_scale));
    let valid =
        |a: f64, b: f64| a.is_finite() && b.is_finite() && (!lx || a > 0.0) && (!ly || b > 0.0);
    let pairs = || {
        series
            .iter()
            .flat_map(|s| s.xs.iter().zip(s.ys))
            .filter(|(a, b)| valid(**a, **b))
    };
    if pairs().next().is_none() {
        return Err(ReportError::empty(
            path,
            "no drawable (x, y) point in any series",
        ));
    }
    let any_markers = series
        .iter()
        .any(|s| s.style != SeriesStyle::Line && s.style != SeriesStyle::Dashed);
    let x = Axis::fit(
        path,
        "x",
        lx,
        pairs().map(|(a, _)| *a),
        spec.x_range,
        if any_markers { 0.04 } else { 0.0 },
        false,
    )?;
    let y = Axis::fit(
        path,
        "y",
        ly,
        pairs().map(|(_, b)| *b),
        spec.y_range,
        0.06,
        false,
    )?;
    let curves: Vec<_> = series.iter().map(|s| runs(&x, &y, s.xs, s.ys)).collect();
    let mut occupied = Vec::new();
    for r in curves.iter().flatten() {
        densify(r, &mut occupied);
    }
    let labels: Vec<&str> = series
        .iter()
        .map(|s| s.label.as_str())
        .filter(|l| !l.is_empty())
        .collect();
    let mut y = y;
    let legend = place_legend(spec, &occupied, &x, &mut y, &labels);
    render(path, spec.size, |root| {
        let mut chart = build_chart(root, &spec.title, &x, &y, &spec.x_label, &spec.y_label)?;
        for (i, (s, r)) in series.iter().zip(&curves).enumerate() {
            draw_curve(&mut chart, r, i, palette(i), s.style, &s.label)?;
        }
        finish_chart(&mut chart, &x, &y, legend)
    })
}
