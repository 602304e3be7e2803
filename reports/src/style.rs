//! Shared look and layout: fonts, palette, axes (their ticks in [`crate::ticks`]) and
//! the chart frame.

use std::ops::Range;
use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::ReportError;
use crate::format::{compact_label, tick_label};
use crate::ticks::{linear_ticks, log_ticks, plot_value, to_plot};

/// Font family registered with plotters (DejaVu Sans, embedded).
pub(crate) const FONT: &str = "sans-serif";
pub(crate) const TITLE_PX: u32 = 30;
pub(crate) const DESC_PX: u32 = 24;
pub(crate) const TICK_PX: u32 = 20;
pub(crate) const LEGEND_PX: u32 = 20;

pub(crate) const GRID_MAJOR: RGBColor = RGBColor(218, 218, 218);
pub(crate) const GRID_MINOR: RGBColor = RGBColor(240, 240, 240);
pub(crate) const INK: RGBColor = RGBColor(25, 25, 25);

/// A colour-blind-aware qualitative palette (matplotlib "tab10" order, the
/// low-contrast olive replaced by black).
pub(crate) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(0, 0, 0),
    RGBColor(23, 190, 207),
];

pub(crate) fn palette(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Registers the embedded DejaVu fonts with plotters, once per process.
pub(crate) fn ensure_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // A failure here would surface as a font error while drawing text,
        // which is reported as `ReportError::Drawing`; nothing to do here.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
        let _ = plotters::style::register_font(FONT, FontStyle::Italic, dejavu::sans::oblique());
        let _ = plotters::style::register_font(FONT, FontStyle::Oblique, dejavu::sans::oblique());
    });
}

/// Checks the output path and size, creates the parent folder and the fonts.
pub(crate) fn prepare_output(path: &Path, size: (u32, u32)) -> Result<(), ReportError> {
    let is_png = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(ReportError::invalid(path, "the file name must end in .png"));
    }
    let (w, h) = size;
    if !(300..=20_000).contains(&w) || !(200..=20_000).contains(&h) {
        return Err(ReportError::invalid(
            path,
            format!("figure size {w}x{h} px is outside 300..=20000 x 200..=20000"),
        ));
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| ReportError::io(parent, e))?;
    }
    ensure_fonts();
    Ok(())
}

pub(crate) fn text_style(px: u32) -> TextStyle<'static> {
    (FONT, px).into_font().color(&INK)
}

pub(crate) fn title_style() -> TextStyle<'static> {
    (FONT, TITLE_PX, FontStyle::Bold).into_font().color(&INK)
}

/// One axis of a chart: its range and ticks in *plot* coordinates, which are
/// the data values for a linear axis and their base-10 logarithm for a log
/// axis (plotters then always sees a linear `f64` axis).
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    pub log: bool,
    pub lo: f64,
    pub hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
    labels: Vec<(f64, String)>,
}

impl Axis {
    /// Fits an axis to `values` (data coordinates), or uses `user` as is.
    ///
    /// Non-finite values, and non-positive ones on a log axis, are ignored.
    /// `pad` is the fraction of the span added on each side; with
    /// `include_zero` (linear only) the range is extended to 0 and not padded
    /// beyond it.
    pub fn fit(
        path: &Path,
        name: &str,
        log: bool,
        values: impl IntoIterator<Item = f64>,
        user: Option<(f64, f64)>,
        pad: f64,
        include_zero: bool,
    ) -> Result<Axis, ReportError> {
        if let Some((a, b)) = user {
            let ok = a.is_finite() && b.is_finite() && a < b && (!log || a > 0.0);
            if !ok {
                return Err(ReportError::invalid(
                    path,
                    format!(
                        "{name} range ({a}, {b}) must be finite, increasing{}",
                        if log { " and positive (log axis)" } else { "" }
                    ),
                ));
            }
            return Ok(Axis::with_plot_range(log, to_plot(log, a), to_plot(log, b)));
        }
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            if let Some(p) = plot_value(log, v) {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        if lo > hi {
            return Err(ReportError::empty(
                path,
                format!(
                    "no finite{} {name} values",
                    if log { " positive" } else { "" }
                ),
            ));
        }
        let include_zero = include_zero && !log;
        if include_zero {
            lo = lo.min(0.0);
            hi = hi.max(0.0);
        }
        let span = hi - lo;
        if span <= 1e-12 * hi.abs().max(lo.abs()) || span == 0.0 {
            let half = if log {
                0.5
            } else if hi == 0.0 {
                1.0
            } else {
                0.1 * hi.abs()
            };
            if include_zero && lo == 0.0 {
                hi = lo + 2.0 * half;
            } else if include_zero && hi == 0.0 {
                lo = hi - 2.0 * half;
            } else {
                lo -= half;
                hi += half;
            }
        } else {
            let p = span * pad;
            if !(include_zero && lo == 0.0) {
                lo -= p;
            }
            if !(include_zero && hi == 0.0) {
                hi += p;
            }
        }
        Ok(Axis::with_plot_range(log, lo, hi))
    }

    /// An axis spanning `[lo, hi]` in plot coordinates.
    pub fn with_plot_range(log: bool, lo: f64, hi: f64) -> Axis {
        let (major, minor, labels) = if log {
            log_ticks(lo, hi)
        } else {
            linear_ticks(lo, hi, 6.0)
        };
        Axis {
            log,
            lo,
            hi,
            major,
            minor,
            labels,
        }
    }

    /// Plot coordinate of a data value, `None` if it cannot be shown.
    pub fn plot(&self, v: f64) -> Option<f64> {
        plot_value(self.log, v)
    }

    /// Data value of a plot coordinate.
    pub fn data(&self, p: f64) -> f64 {
        if self.log { 10f64.powf(p) } else { p }
    }

    /// Fraction (0 at `lo`, 1 at `hi`) of a plot coordinate.
    pub fn frac(&self, p: f64) -> f64 {
        (p - self.lo) / (self.hi - self.lo)
    }

    pub fn coord(&self) -> PlotRange {
        PlotRange {
            lo: self.lo,
            hi: self.hi,
            major: self.major.clone(),
            minor: self.minor.clone(),
        }
    }

    pub fn labels(&self) -> impl Iterator<Item = &str> {
        self.labels.iter().map(|(_, s)| s.as_str())
    }

    /// Tick label of the major tick at plot coordinate `p`.
    pub fn label(&self, p: f64) -> String {
        let tol = 1e-9 * (self.hi - self.lo).abs().max(1e-300);
        self.labels
            .iter()
            .find(|(v, _)| (v - p).abs() <= tol)
            .map(|(_, s)| s.clone())
            .unwrap_or_else(|| tick_label(self.data(p), 3))
    }

    /// Replaces the major ticks by the given data values (those inside the
    /// range), labelled with 3 significant digits.
    pub fn set_major_at(&mut self, values: &[f64]) {
        let mut major: Vec<f64> = values
            .iter()
            .filter_map(|v| self.plot(*v))
            .filter(|p| *p >= self.lo && *p <= self.hi)
            .collect();
        major.sort_by(f64::total_cmp);
        major.dedup();
        self.labels = major
            .iter()
            .map(|&p| (p, compact_label(self.data(p), 3)))
            .collect();
        let tol = 1e-9 * (self.hi - self.lo);
        self.minor
            .retain(|m| major.iter().all(|p| (p - m).abs() > tol));
        self.major = major;
    }

    /// Major ticks in plot coordinates.
    #[cfg(test)]
    pub fn major(&self) -> &[f64] {
        &self.major
    }
}

/// Width of the legend glyph column (line or marker) in pixels.
pub(crate) const LEGEND_GLYPH: u32 = 56;
pub(crate) const LEGEND_MARGIN: u32 = 14;

/// Size in pixels of the legend box for these labels.
pub(crate) fn legend_box_px(labels: &[&str]) -> (u32, u32) {
    ensure_fonts();
    let font = (FONT, LEGEND_PX).into_font();
    let w = labels
        .iter()
        .map(|l| {
            font.box_size(l)
                .map_or(12 * l.chars().count() as u32, |b| b.0)
        })
        .max()
        .unwrap_or(0);
    let line = (f64::from(LEGEND_PX) * 1.3).ceil() as u32;
    (
        w + LEGEND_GLYPH + 2 * LEGEND_MARGIN,
        line * labels.len() as u32 + 2 * LEGEND_MARGIN,
    )
}

/// The corner whose legend-sized box (fractions of the plot) covers the
/// fewest `occupied` points, and that number.
pub(crate) fn legend_corner(
    occupied: &[(f64, f64)],
    x: &Axis,
    y: &Axis,
    (w, h): (f64, f64),
) -> (SeriesLabelPosition, usize) {
    let (w, h) = (w + 0.02, h + 0.02);
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - w, 1.0),
            (1.0 - h, 1.0),
        ),
        (SeriesLabelPosition::UpperLeft, (0.0, w), (1.0 - h, 1.0)),
        (SeriesLabelPosition::LowerRight, (1.0 - w, 1.0), (0.0, h)),
        (SeriesLabelPosition::LowerLeft, (0.0, w), (0.0, h)),
    ];
    let mut best = (SeriesLabelPosition::UpperRight, usize::MAX);
    for (pos, (x0, x1), (y0, y1)) in corners {
        let count = occupied
            .iter()
            .filter(|(px, py)| {
                let (fx, fy) = (x.frac(*px), y.frac(*py));
                fx >= x0 && fx <= x1 && fy >= y0 && fy <= y1
            })
            .count();
        if count < best.1 {
            best = (pos, count);
        }
    }
    best
}

/// Samples a polyline (plot coordinates) densely, for the legend placement.
pub(crate) fn densify(points: &[(f64, f64)], out: &mut Vec<(f64, f64)>) {
    out.extend_from_slice(points);
    for w in points.windows(2) {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        for i in 1..20 {
            let t = i as f64 / 20.0;
            out.push((x0 + t * (x1 - x0), y0 + t * (y1 - y0)));
        }
    }
}

/// A linear `f64` plotters axis with our own major (labelled) and minor ticks.
#[derive(Debug, Clone)]
pub(crate) struct PlotRange {
    lo: f64,
    hi: f64,
    major: Vec<f64>,
    minor: Vec<f64>,
}

impl Ranged for PlotRange {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let frac = (v - self.lo) / (self.hi - self.lo);
        let len = f64::from(limit.1 - limit.0);
        if !frac.is_finite() {
            return if frac > 0.0 { limit.1 } else { limit.0 };
        }
        // Saturating cast keeps far-away points far away (clipped later).
        limit.0 + (len * frac + 1e-3).floor().clamp(-1e7, 1e7) as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.major.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

pub(crate) type Coord = Cartesian2d<PlotRange, PlotRange>;
pub(crate) type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Coord>;
pub(crate) type Root<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
pub(crate) type DrawResult<T> =
    Result<T, DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;

/// Pixel sizes of the areas around the plot, measured from the actual labels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub top: u32,
    pub right: u32,
    pub left: u32,
    pub bottom: u32,
    pub x_area: u32,
    pub y_area: u32,
}

impl Frame {
    pub fn measure(root: &Root<'_>, x: &Axis, y: &Axis, has_title: bool) -> DrawResult<Frame> {
        let tick = text_style(TICK_PX);
        let desc = text_style(DESC_PX);
        let mut max_w = 0;
        for l in y.labels() {
            max_w = max_w.max(root.estimate_text_size(l, &tick)?.0);
        }
        let last_x = x.labels().last().unwrap_or("");
        let last_w = root.estimate_text_size(last_x, &tick)?.0;
        let (_, desc_h) = root.estimate_text_size("Xg", &desc)?;
        let (_, tick_h) = root.estimate_text_size("0", &tick)?;
        Ok(Frame {
            top: if has_title { 12 } else { 20 },
            right: (last_w / 2 + 12).max(28),
            left: 12,
            bottom: 8,
            x_area: tick_h + 12 + 14 + desc_h + 10,
            y_area: max_w + 12 + 16 + desc_h + 6,
        })
    }
}

/// Builds the chart (title, mesh, axis labels) on `root`.
pub(crate) fn build_chart<'a, 'b: 'a>(
    root: &'a Root<'b>,
    title: &str,
    x: &'a Axis,
    y: &'a Axis,
    x_desc: &str,
    y_desc: &str,
) -> DrawResult<Chart<'a, 'b>> {
    let frame = Frame::measure(root, x, y, !title.is_empty())?;
    build_chart_in(root, title, x, y, x_desc, y_desc, frame, true)
}

/// [`build_chart`] with a given frame, and the grid optional.
#[allow(clippy::too_many_arguments)]
pub(crate) fn build_chart_in<'a, 'b: 'a>(
    root: &'a Root<'b>,
    title: &str,
    x: &'a Axis,
    y: &'a Axis,
    x_desc: &str,
    y_desc: &str,
    frame: Frame,
    grid: bool,
) -> DrawResult<Chart<'a, 'b>> {
    let mut builder = ChartBuilder::on(root);
    builder
        .margin_top(frame.top)
        .margin_right(frame.right)
        .margin_left(frame.left)
        .margin_bottom(frame.bottom)
        .x_label_area_size(frame.x_area)
        .y_label_area_size(frame.y_area);
    if !title.is_empty() {
        builder.caption(title, title_style());
    }
    let mut chart = builder.build_cartesian_2d(x.coord(), y.coord())?;
    let xf = |v: &f64| x.label(*v);
    let yf = |v: &f64| y.label(*v);
    let mut mesh = chart.configure_mesh();
    if !grid {
        mesh.disable_mesh();
    }
    mesh.x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(text_style(TICK_PX))
        .axis_desc_style(text_style(DESC_PX))
        .bold_line_style(GRID_MAJOR.stroke_width(1))
        .light_line_style(GRID_MINOR.stroke_width(1))
        .axis_style(INK.stroke_width(1))
        .set_all_tick_mark_size(6)
        .draw()?;
    Ok(chart)
}

/// Draws the box around the plot and the legend (if any entries and wanted).
pub(crate) fn finish_chart<'a, 'b: 'a>(
    chart: &mut Chart<'a, 'b>,
    x: &Axis,
    y: &Axis,
    legend: Option<SeriesLabelPosition>,
) -> DrawResult<()> {
    chart.draw_series(std::iter::once(Rectangle::new(
        [(x.lo, y.lo), (x.hi, y.hi)],
        INK.stroke_width(1),
    )))?;
    if let Some(pos) = legend {
        chart
            .configure_series_labels()
            .position(pos)
            .margin(LEGEND_MARGIN)
            .legend_area_size(LEGEND_GLYPH)
            .label_font(text_style(LEGEND_PX))
            .background_style(WHITE.mix(0.92))
            .border_style(RGBColor(150, 150, 150))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_ticks_are_nice() {
        let (major, _, labels) = linear_ticks(0.0, 1.0, 6.0);
        assert_eq!(major.len(), 6);
        assert_eq!(labels[1].1, "0.2");
        let (_, _, labels) = linear_ticks(-1.0e-4, 1.0e-4, 6.0);
        assert!(labels.iter().any(|(_, s)| s == "0.25×10⁻⁴"), "{labels:?}");
        assert!(labels.iter().any(|(_, s)| s == "0"), "{labels:?}");
    }

    #[test]
    fn log_ticks_decades_and_narrow() {
        let (major, minor, labels) = log_ticks(-3.2, 0.4);
        assert_eq!(major, vec![-3.0, -2.0, -1.0, 0.0]);
        assert_eq!(labels[0].1, "10⁻³");
        assert!(!minor.is_empty());
        let (major, _, _) = log_ticks(-30.0, 30.0);
        assert!(major.len() <= 9);
        let (major, _, labels) = log_ticks(0.1, 0.9);
        assert!(major.len() >= 2, "{labels:?}");
        let (major, _, labels) = log_ticks(0.30, 0.35);
        assert!(major.len() >= 2, "{labels:?}");
    }

    #[test]
    fn degenerate_range_is_widened() {
        let p = Path::new("x.png");
        let a = Axis::fit(p, "x", false, [2.0, 2.0], None, 0.05, false).unwrap();
        assert!(a.lo < 2.0 && a.hi > 2.0);
        let a = Axis::fit(p, "x", true, [-1.0, 0.0, 5.0], None, 0.05, false).unwrap();
        assert!(a.lo < 5f64.log10() && a.hi > 5f64.log10());
        assert!(Axis::fit(p, "x", true, [-1.0, 0.0], None, 0.05, false).is_err());
        assert!(Axis::fit(p, "x", false, [1.0], Some((2.0, 1.0)), 0.0, false).is_err());
        let a = Axis::fit(p, "x", false, [3.0, 5.0], None, 0.05, true).unwrap();
        assert_eq!(a.lo, 0.0);
        assert!(!a.major().is_empty());
    }
}
