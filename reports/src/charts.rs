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
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use crate::format::fmt_sig;
use crate::style::{
    Axis, Chart, DrawResult, INK, LEGEND_PX, build_chart, densify, finish_chart, legend_box_px,
    legend_corner, palette, prepare_output, text_style,
};
use crate::{DEFAULT_SIZE, ReportError};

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

/// Cumulative fragment-mass distribution: number of fragments with mass ≥ m
/// against m, log-log, one step curve per entry of `curves` (label, fragment
/// masses; typically one per resolution). The legend entry gets the fragment
/// count appended, e.g. `"Δx = 0.5 mm (N = 412)"`.
///
/// `expected_marker = Some((m, label))` adds a dashed vertical line at mass
/// `m` (e.g. the Grady–Kipp expected fragment mass). Both axes are log
/// whatever `spec` says; non-positive masses are skipped. Use `y_label` such
/// as `"number of fragments N(≥ m)"` and an `x_label` with the mass unit.
pub fn loglog_cumulative_mass<S, M>(
    path: impl AsRef<Path>,
    spec: &ChartSpec,
    curves: &[(S, M)],
    expected_marker: Option<(f64, &str)>,
) -> Result<(), ReportError>
where
    S: AsRef<str>,
    M: AsRef<[f64]>,
{
    let path = path.as_ref();
    let sorted: Vec<Vec<f64>> = curves
        .iter()
        .map(|(_, m)| {
            let mut v: Vec<f64> = m
                .as_ref()
                .iter()
                .copied()
                .filter(|m| m.is_finite() && *m > 0.0)
                .collect();
            v.sort_by(|a, b| b.total_cmp(a));
            v
        })
        .collect();
    let n_max = sorted.iter().map(Vec::len).max().unwrap_or(0);
    if n_max == 0 {
        return Err(ReportError::empty(
            path,
            "no positive fragment mass in any curve",
        ));
    }
    if let Some((m, _)) = expected_marker
        && !(m.is_finite() && m > 0.0)
    {
        return Err(ReportError::invalid(
            path,
            format!("expected fragment mass {m} must be finite and positive"),
        ));
    }
    let x = Axis::fit(
        path,
        "mass",
        true,
        sorted
            .iter()
            .flatten()
            .copied()
            .chain(expected_marker.map(|(m, _)| m)),
        spec.x_range,
        0.05,
        false,
    )?;
    let y = Axis::fit(
        path,
        "count",
        true,
        [1.0, n_max as f64],
        spec.y_range,
        0.05,
        false,
    )?;
    let steps: Vec<Vec<(f64, f64)>> = sorted
        .iter()
        .map(|v| {
            let mut pts = Vec::with_capacity(2 * v.len() + 2);
            // N(≥ m) is 0 above the heaviest fragment (the axis floor on a log axis)
            // and the total count below the lightest, so even one fragment draws.
            if let Some(&first) = v.first() {
                pts.push((first.log10(), y.lo));
            }
            for (k, &m) in v.iter().enumerate() {
                let lm = m.log10();
                if k > 0 {
                    pts.push((lm, (k as f64).log10()));
                }
                pts.push((lm, ((k + 1) as f64).log10()));
            }
            if !v.is_empty() {
                pts.push((x.lo, (v.len() as f64).log10()));
            }
            pts
        })
        .collect();
    let mut occupied = Vec::new();
    for s in &steps {
        densify(s, &mut occupied);
    }
    let curve_labels: Vec<String> = curves
        .iter()
        .zip(&sorted)
        .filter(|(_, v)| !v.is_empty())
        .map(|((l, _), v)| format!("{} (N = {})", l.as_ref(), v.len()))
        .collect();
    let labels: Vec<&str> = expected_marker
        .iter()
        .map(|(_, l)| *l)
        .chain(curve_labels.iter().map(String::as_str))
        .collect();
    let mut y = y;
    let legend = place_legend(spec, &occupied, &x, &mut y, &labels);
    render(path, spec.size, |root| {
        let mut chart = build_chart(root, &spec.title, &x, &y, &spec.x_label, &spec.y_label)?;
        if let Some((m, label)) = expected_marker {
            let lm = m.log10();
            let style = INK.stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new(
                    [(lm, y.lo), (lm, y.hi)],
                    12,
                    7,
                    style,
                ))?
                .label(label)
                .legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (12, 0)], style)
                        + PathElement::new(vec![(20, 0), (32, 0)], style)
                        + PathElement::new(vec![(40, 0), (44, 0)], style)
                });
        }
        for (i, ((label, _), pts)) in curves.iter().zip(&steps).enumerate() {
            if pts.is_empty() {
                continue;
            }
            let label = format!("{} (N = {})", label.as_ref(), sorted[i].len());
            draw_curve(
                &mut chart,
                std::slice::from_ref(pts),
                i,
                palette(i),
                SeriesStyle::Line,
                &label,
            )?;
        }
        finish_chart(&mut chart, &x, &y, legend)
    })
}

/// Histogram bars (`bin_edges.len() == counts.len() + 1`, edges increasing)
/// with the expected count per bin drawn as red markers joined by a line
/// (`expected` has one value per bin, or is empty for none). Legend entries
/// are "observed" and "expected". Counts may be normalised (any non-negative
/// value). Log scales are honoured: on a log x axis the bin centre is the
/// geometric mean of its edges; on a log y axis bars start at the bottom of the
/// axis and empty bins are not drawn.
pub fn histogram_with_expectation(
    path: impl AsRef<Path>,
    spec: &ChartSpec,
    bin_edges: &[f64],
    counts: &[f64],
    expected: &[f64],
) -> Result<(), ReportError> {
    let path = path.as_ref();
    if counts.is_empty() {
        return Err(ReportError::empty(path, "no histogram bins"));
    }
    if bin_edges.len() != counts.len() + 1 {
        return Err(ReportError::invalid(
            path,
            format!(
                "{} bin edges for {} counts (need counts + 1)",
                bin_edges.len(),
                counts.len()
            ),
        ));
    }
    if !expected.is_empty() && expected.len() != counts.len() {
        return Err(ReportError::invalid(
            path,
            format!(
                "{} expected values for {} bins",
                expected.len(),
                counts.len()
            ),
        ));
    }
    let (lx, ly) = (is_log(spec.x_scale), is_log(spec.y_scale));
    let edges_ok = bin_edges.iter().all(|e| e.is_finite() && (!lx || *e > 0.0))
        && bin_edges.windows(2).all(|w| w[0] < w[1]);
    if !edges_ok {
        return Err(ReportError::invalid(
            path,
            "bin edges must be finite, strictly increasing (and positive on a log axis)",
        ));
    }
    let x = Axis::fit(
        path,
        "bin edge",
        lx,
        bin_edges.iter().copied(),
        spec.x_range,
        0.02,
        false,
    )?;
    let y = Axis::fit(
        path,
        "count",
        ly,
        counts.iter().chain(expected).copied(),
        spec.y_range,
        0.08,
        true,
    )?;
    let base = if ly {
        y.lo
    } else {
        y.plot(0.0).unwrap_or(y.lo).max(y.lo)
    };
    let bars: Vec<[(f64, f64); 2]> = counts
        .iter()
        .enumerate()
        .filter_map(|(i, &c)| {
            let top = y.plot(c)?;
            Some([
                (x.plot(bin_edges[i])?, base),
                (x.plot(bin_edges[i + 1])?, top),
            ])
        })
        .collect();
    let centre = |i: usize| {
        let (a, b) = (x.plot(bin_edges[i])?, x.plot(bin_edges[i + 1])?);
        Some(0.5 * (a + b))
    };
    let exp_pts: Vec<f64> = (0..expected.len())
        .map(|i| centre(i).unwrap_or(f64::NAN))
        .collect();
    let exp_x: Vec<f64> = exp_pts.iter().map(|p| x.data(*p)).collect();
    let exp_runs = runs(&x, &y, &exp_x, expected);
    let mut occupied = Vec::new();
    for b in &bars {
        let (x0, x1, top) = (b[0].0, b[1].0, b[1].1);
        for k in 0..=8 {
            let px = x0 + (x1 - x0) * k as f64 / 8.0;
            let mut h = base;
            while h <= top {
                occupied.push((px, h));
                h += (y.hi - y.lo) / 40.0;
            }
        }
    }
    for r in &exp_runs {
        densify(r, &mut occupied);
    }
    let labels: &[&str] = if exp_runs.is_empty() {
        &["observed"]
    } else {
        &["observed", "expected"]
    };
    let mut y = y;
    let legend = place_legend(spec, &occupied, &x, &mut y, labels);
    let fill = palette(0).mix(0.45).filled();
    let edge = palette(0).stroke_width(1);
    render(path, spec.size, |root| {
        let mut chart = build_chart(root, &spec.title, &x, &y, &spec.x_label, &spec.y_label)?;
        chart
            .draw_series(bars.iter().map(|b| Rectangle::new(*b, fill)))?
            .label("observed")
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Rectangle::new([(4, -9), (40, 9)], fill)
                    + Rectangle::new([(4, -9), (40, 9)], edge)
            });
        chart.draw_series(bars.iter().map(|b| Rectangle::new(*b, edge)))?;
        if !exp_runs.is_empty() {
            draw_curve(
                &mut chart,
                &exp_runs,
                0,
                palette(3),
                SeriesStyle::LineMarkers,
                "expected",
            )?;
        }
        finish_chart(&mut chart, &x, &y, legend)
    })
}

/// Convergence plot: error against resolution `hs` on log-log axes (forced),
/// as markers labelled "computed error". With `fitted_order = Some(p)` a
/// power law `C·hᵖ` is drawn across the data, labelled
/// "observed order p = …"; `p` comes from the caller, only the prefactor `C`
/// is fitted here (least squares in log space at fixed slope) so the line
/// passes through the points.
pub fn convergence_plot(
    path: impl AsRef<Path>,
    spec: &ChartSpec,
    hs: &[f64],
    errors: &[f64],
    fitted_order: Option<f64>,
) -> Result<(), ReportError> {
    let path = path.as_ref();
    if hs.len() != errors.len() {
        return Err(ReportError::invalid(
            path,
            format!("{} resolutions but {} errors", hs.len(), errors.len()),
        ));
    }
    let pts: Vec<(f64, f64)> = hs
        .iter()
        .zip(errors)
        .filter(|(h, e)| h.is_finite() && e.is_finite() && **h > 0.0 && **e > 0.0)
        .map(|(h, e)| (h.log10(), e.log10()))
        .collect();
    if pts.is_empty() {
        return Err(ReportError::empty(path, "no positive (h, error) pair"));
    }
    if let Some(p) = fitted_order
        && !p.is_finite()
    {
        return Err(ReportError::invalid(
            path,
            format!("fitted order {p} is not finite"),
        ));
    }
    let fit_line = fitted_order.map(|p| {
        let log_c = pts.iter().map(|(lh, le)| le - p * lh).sum::<f64>() / pts.len() as f64;
        let (h0, h1) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (lh, _)| {
                (a.min(*lh), b.max(*lh))
            });
        let (h0, h1) = if h1 - h0 < 1e-9 {
            (h0 - 0.3, h1 + 0.3)
        } else {
            (h0, h1)
        };
        (p, vec![(h0, log_c + p * h0), (h1, log_c + p * h1)])
    });
    let mut x = Axis::fit(
        path,
        "h",
        true,
        pts.iter().map(|(lh, _)| 10f64.powf(*lh)),
        spec.x_range,
        0.08,
        false,
    )?;
    // Label the resolutions themselves when they are few and well apart.
    let mut lhs: Vec<f64> = pts.iter().map(|(lh, _)| *lh).collect();
    lhs.sort_by(f64::total_cmp);
    lhs.dedup();
    let apart = lhs.windows(2).all(|w| w[1] - w[0] > 0.07 * (x.hi - x.lo));
    if spec.x_range.is_none() && (2..=8).contains(&lhs.len()) && apart {
        x.set_major_at(&lhs.iter().map(|l| 10f64.powf(*l)).collect::<Vec<_>>());
    }
    let line_y = fit_line
        .iter()
        .flat_map(|(_, l)| l.iter().map(|(_, le)| 10f64.powf(*le)));
    let y = Axis::fit(
        path,
        "error",
        true,
        pts.iter().map(|(_, le)| 10f64.powf(*le)).chain(line_y),
        spec.y_range,
        0.08,
        false,
    )?;
    let mut occupied = Vec::new();
    densify(&pts, &mut occupied);
    if let Some((_, l)) = &fit_line {
        densify(l, &mut occupied);
    }
    let fit_label = fit_line
        .as_ref()
        .map(|(p, _)| format!("observed order p = {}", fmt_sig(*p, 3)));
    let labels: Vec<&str> = fit_label
        .iter()
        .map(String::as_str)
        .chain(["computed error"])
        .collect();
    let mut y = y;
    let legend = place_legend(spec, &occupied, &x, &mut y, &labels);
    render(path, spec.size, |root| {
        let mut chart = build_chart(root, &spec.title, &x, &y, &spec.x_label, &spec.y_label)?;
        if let (Some((_, line)), Some(label)) = (&fit_line, &fit_label) {
            draw_curve(
                &mut chart,
                std::slice::from_ref(line),
                3,
                palette(3),
                SeriesStyle::Line,
                label,
            )?;
        }
        draw_curve(
            &mut chart,
            std::slice::from_ref(&pts),
            0,
            palette(0),
            SeriesStyle::Markers,
            "computed error",
        )?;
        finish_chart(&mut chart, &x, &y, legend)
    })
}

/// Work-precision diagram: error against wall-clock time, log-log (forced),
/// one labelled marker per `(label, wall_seconds, error)`. Labels sit beside
/// their marker, on the side with room; there is no legend.
pub fn work_precision<S: AsRef<str>>(
    path: impl AsRef<Path>,
    spec: &ChartSpec,
    points: &[(S, f64, f64)],
) -> Result<(), ReportError> {
    let path = path.as_ref();
    let pts: Vec<(&str, f64, f64)> = points
        .iter()
        .filter(|(_, t, e)| t.is_finite() && e.is_finite() && *t > 0.0 && *e > 0.0)
        .map(|(l, t, e)| (l.as_ref(), t.log10(), e.log10()))
        .collect();
    if pts.is_empty() {
        return Err(ReportError::empty(
            path,
            "no positive (wall time, error) point",
        ));
    }
    let x = Axis::fit(
        path,
        "wall time",
        true,
        pts.iter().map(|p| 10f64.powf(p.1)),
        spec.x_range,
        0.12,
        false,
    )?;
    let y = Axis::fit(
        path,
        "error",
        true,
        pts.iter().map(|p| 10f64.powf(p.2)),
        spec.y_range,
        0.12,
        false,
    )?;
    render(path, spec.size, |root| {
        let mut chart = build_chart(root, &spec.title, &x, &y, &spec.x_label, &spec.y_label)?;
        let color = palette(0);
        chart.draw_series(
            pts.iter()
                .map(|&(_, lt, le)| Circle::new((lt, le), 6, color.filled())),
        )?;
        // Greedy label placement: the first candidate position that stays in
        // the plot and clears the markers and the labels placed so far.
        let font = text_style(LEGEND_PX);
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        let centres: Vec<(i32, i32)> = pts
            .iter()
            .map(|&(_, lt, le)| chart.backend_coord(&(lt, le)))
            .collect();
        let mut boxes: Vec<[i32; 4]> = centres
            .iter()
            .map(|&(cx, cy)| [cx - 7, cy - 7, cx + 7, cy + 7])
            .collect();
        let overlap = |a: &[i32; 4], b: &[i32; 4]| {
            let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0);
            let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0);
            i64::from(w) * i64::from(h)
        };
        for (&(label, _, _), &(cx, cy)) in pts.iter().zip(&centres) {
            let (w, h) = root.estimate_text_size(label, &font)?;
            let (w, h) = (w as i32, h as i32);
            let candidates = [
                (cx + 10, cy - 8 - h),
                (cx + 10, cy + 8),
                (cx - 10 - w, cy - 8 - h),
                (cx - 10 - w, cy + 8),
                (cx + 12, cy - h / 2),
                (cx - 12 - w, cy - h / 2),
                (cx - w / 2, cy - 12 - h),
                (cx - w / 2, cy + 12),
            ];
            let cost = |&(bx, by): &(i32, i32)| {
                let b = [bx - 2, by - 2, bx + w + 2, by + h + 2];
                let outside = i64::from(
                    (xr.start - b[0]).max(0)
                        + (b[2] - xr.end).max(0)
                        + (yr.start - b[1]).max(0)
                        + (b[3] - yr.end).max(0),
                ) * 1000;
                outside + boxes.iter().map(|o| overlap(&b, o)).sum::<i64>()
            };
            let best = candidates
                .iter()
                .enumerate()
                .min_by_key(|(i, c)| (cost(c), *i))
                .map(|(_, c)| *c)
                .expect("candidates are not empty");
            boxes.push([best.0 - 2, best.1 - 2, best.0 + w + 2, best.1 + h + 2]);
            root.draw(&Text::new(
                label.to_string(),
                best,
                font.pos(Pos::new(HPos::Left, VPos::Top)),
            ))?;
        }
        finish_chart(&mut chart, &x, &y, None)
    })
}
