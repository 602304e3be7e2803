//! Particle pseudocolour maps: each particle a filled square the size of the
//! particle spacing, coloured by a field value, with a labelled colour bar.

use std::collections::HashMap;
use std::path::Path;

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::style::{
    Axis, DESC_PX, DrawResult, Frame, INK, Root, TICK_PX, build_chart_in, finish_chart,
    prepare_output, text_style, title_style,
};
use crate::{DEFAULT_SIZE, ReportError};

/// Unit in which the axes are labelled; coordinates are always given in metres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LengthUnit {
    /// m (no scaling).
    #[default]
    Metre,
    /// cm (coordinates × 100).
    Centimetre,
    /// mm (coordinates × 1000).
    Millimetre,
}

impl LengthUnit {
    /// Factor from metres to this unit.
    pub fn per_metre(self) -> f64 {
        match self {
            Self::Metre => 1.0,
            Self::Centimetre => 100.0,
            Self::Millimetre => 1000.0,
        }
    }

    /// Unit symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Metre => "m",
            Self::Centimetre => "cm",
            Self::Millimetre => "mm",
        }
    }
}

/// Colour map of a [`FieldMap`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Colormap {
    /// Perceptually uniform, colour-blind safe (matplotlib's viridis), for
    /// non-negative fields (density, pressure magnitude, temperature…).
    #[default]
    Viridis,
    /// Blue–white–red (ColorBrewer RdBu, reversed) for signed fields such as a
    /// velocity component: blue negative, white zero, red positive. Without an
    /// explicit range the range is symmetric about zero.
    Diverging,
    /// Damage in [0, 1]: pale blue-grey for intact material through orange to
    /// dark red for fully failed material; lightness decreases monotonically
    /// so it survives greyscale printing. Damaged particles are drawn on top.
    Damage,
}

const VIRIDIS: [u32; 10] = [
    0x440154, 0x482878, 0x3E4A89, 0x31688E, 0x26828E, 0x1F9E89, 0x35B779, 0x6DCD59, 0xB4DE2C,
    0xFDE725,
];
const DIVERGING: [u32; 11] = [
    0x053061, 0x2166AC, 0x4393C3, 0x92C5DE, 0xD1E5F0, 0xF7F7F7, 0xFDDBC7, 0xF4A582, 0xD6604D,
    0xB2182B, 0x67001F,
];
const DAMAGE: [u32; 9] = [
    0xDCE3EC, 0xFDD49E, 0xFDBB84, 0xFC8D59, 0xEF6548, 0xD7301F, 0xB30000, 0x7F0000, 0x400000,
];

impl Colormap {
    /// Colour at `t` ∈ [0, 1] (clamped; NaN gives grey), as (r, g, b).
    pub fn rgb(self, t: f64) -> (u8, u8, u8) {
        if t.is_nan() {
            return (128, 128, 128);
        }
        let table: &[u32] = match self {
            Self::Viridis => &VIRIDIS,
            Self::Diverging => &DIVERGING,
            Self::Damage => &DAMAGE,
        };
        let s = t.clamp(0.0, 1.0) * (table.len() - 1) as f64;
        let i = (s.floor() as usize).min(table.len() - 2);
        let f = s - i as f64;
        let channel = |c: u32, shift: u32| ((c >> shift) & 0xFF) as f64;
        let mix = |shift| {
            let (a, b) = (channel(table[i], shift), channel(table[i + 1], shift));
            (a + f * (b - a)).round() as u8
        };
        (mix(16), mix(8), mix(0))
    }

    fn color(self, t: f64) -> RGBColor {
        let (r, g, b) = self.rgb(t);
        RGBColor(r, g, b)
    }
}

/// Description of a particle pseudocolour map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FieldMap {
    /// Title above the map (include the time, e.g. "damage at t = 20 µs").
    pub title: String,
    /// Horizontal axis name *without* unit; " (unit)" is appended.
    pub x_label: String,
    /// Vertical axis name *without* unit; " (unit)" is appended.
    pub y_label: String,
    /// Colour bar label, with the field's unit, e.g. "vₓ (m/s)".
    pub colorbar_label: String,
    /// Unit of the axes (coordinates are passed in metres).
    pub length_unit: LengthUnit,
    /// Colour range; `None`: data min/max of the drawn particles (symmetric
    /// about 0 for [`Colormap::Diverging`]). Values outside are clamped. Set
    /// `Some((0.0, 1.0))` for damage so maps of different times compare.
    pub range: Option<(f64, f64)>,
    /// Colour map.
    pub colormap: Colormap,
    /// One metre the same length on both axes (default true).
    pub equal_aspect: bool,
    /// Figure size in pixels (width, height); default 1000 × 800.
    pub size: (u32, u32),
    /// Particle spacing in metres, i.e. the side of each square; `None`:
    /// estimated as the median nearest-neighbour distance of all particles.
    pub particle_spacing: Option<f64>,
}

impl FieldMap {
    /// Viridis, axes "x"/"y" in metres, data range, equal aspect, 1000 × 800 px.
    pub fn new(title: impl Into<String>, colorbar_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: "x".into(),
            y_label: "y".into(),
            colorbar_label: colorbar_label.into(),
            length_unit: LengthUnit::Metre,
            range: None,
            colormap: Colormap::Viridis,
            equal_aspect: true,
            size: DEFAULT_SIZE,
            particle_spacing: None,
        }
    }
}

/// Median nearest-neighbour distance (sampled), or the bounding-box estimate
/// `sqrt(area / n)` when that fails.
fn estimate_spacing(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len();
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let (w, h) = (x1 - x0, y1 - y0);
    let fallback = if n < 2 {
        0.0
    } else if w * h > 0.0 {
        (w * h / n as f64).sqrt()
    } else {
        w.max(h) / (n - 1) as f64
    };
    if fallback <= 0.0 || !fallback.is_finite() {
        let scale = x0.abs().max(y0.abs());
        return if scale > 0.0 { 0.05 * scale } else { 1e-3 };
    }
    let cell = 2.0 * fallback;
    let key = |x: f64, y: f64| {
        (
            ((x - x0) / cell).floor() as i64,
            ((y - y0) / cell).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, &(x, y)) in pts.iter().enumerate() {
        grid.entry(key(x, y)).or_default().push(i);
    }
    let stride = (n / 4000).max(1);
    let mut nn: Vec<f64> = Vec::new();
    for i in (0..n).step_by(stride) {
        let (x, y) = pts[i];
        let (cx, cy) = key(x, y);
        let mut best = f64::INFINITY;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for &j in grid.get(&(cx + dx, cy + dy)).map_or(&[][..], |v| v) {
                    let d = (pts[j].0 - x).hypot(pts[j].1 - y);
                    if j != i && d > 0.0 && d < best {
                        best = d;
                    }
                }
            }
        }
        if best.is_finite() {
            nn.push(best);
        }
    }
    if nn.is_empty() {
        return fallback;
    }
    nn.sort_by(f64::total_cmp);
    nn[nn.len() / 2]
}

/// Renders particles at (`xs`, `ys`) (metres) coloured by `values` into a PNG.
///
/// `mask`, if given, selects the particles drawn (`true` = drawn), e.g. only
/// damaged ones; the axes and the square size are still computed from *all*
/// particles so masked and unmasked maps of one state line up. Particles with
/// a non-finite coordinate or value are not drawn. All slices must have the
/// same length.
pub fn render_field_map(
    path: impl AsRef<Path>,
    spec: &FieldMap,
    xs: &[f64],
    ys: &[f64],
    values: &[f64],
    mask: Option<&[bool]>,
) -> Result<(), ReportError> {
    let path = path.as_ref();
    let n = xs.len();
    if ys.len() != n || values.len() != n || mask.is_some_and(|m| m.len() != n) {
        return Err(ReportError::invalid(
            path,
            format!(
                "length mismatch: {} x, {} y, {} values{}",
                n,
                ys.len(),
                values.len(),
                mask.map_or(String::new(), |m| format!(", {} mask", m.len()))
            ),
        ));
    }
    if n == 0 {
        return Err(ReportError::empty(path, "no particles"));
    }
    let k = spec.length_unit.per_metre();
    let all: Vec<(f64, f64)> = xs
        .iter()
        .zip(ys)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (x * k, y * k))
        .collect();
    let mut drawn: Vec<(f64, f64, f64)> = (0..n)
        .filter(|&i| mask.is_none_or(|m| m[i]))
        .filter(|&i| xs[i].is_finite() && ys[i].is_finite() && values[i].is_finite())
        .map(|i| (xs[i] * k, ys[i] * k, values[i]))
        .collect();
    if drawn.is_empty() {
        return Err(ReportError::empty(
            path,
            "no particle with finite position and value is selected",
        ));
    }
    let spacing = match spec.particle_spacing {
        Some(s) if s.is_finite() && s > 0.0 => s * k,
        Some(s) => {
            return Err(ReportError::invalid(
                path,
                format!("particle spacing {s} must be positive"),
            ));
        }
        None => estimate_spacing(&all),
    };

    // Colour range.
    let (vmin, vmax) = match spec.range {
        Some((a, b)) if a.is_finite() && b.is_finite() && a < b => (a, b),
        Some((a, b)) => {
            return Err(ReportError::invalid(
                path,
                format!("colour range ({a}, {b}) must be finite and increasing"),
            ));
        }
        None => {
            let (lo, hi) = drawn
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p.2), b.max(p.2))
                });
            let (lo, hi) = if spec.colormap == Colormap::Diverging {
                let m = lo.abs().max(hi.abs());
                (-m, m)
            } else {
                (lo, hi)
            };
            if hi - lo > 1e-12 * hi.abs().max(lo.abs()) {
                (lo, hi)
            } else if hi == 0.0 {
                (-1.0, 1.0)
            } else {
                (lo - 0.05 * hi.abs(), hi + 0.05 * hi.abs())
            }
        }
    };
    if spec.colormap == Colormap::Damage {
        drawn.sort_by(|a, b| a.2.total_cmp(&b.2));
    }

    // Spatial extent, from all particles, to the particles' outer edges.
    let xs_all = all.iter().map(|p| p.0);
    let ys_all = all.iter().map(|p| p.1);
    let pad_range = |it: &mut dyn Iterator<Item = f64>| {
        let (a, b) = it.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        (a - 0.5 * spacing, b + 0.5 * spacing)
    };
    let (ax0, ax1) = pad_range(&mut xs_all.clone());
    let (ay0, ay1) = pad_range(&mut ys_all.clone());

    prepare_output(path, spec.size)?;
    let root = BitMapBackend::new(path, spec.size).into_drawing_area();
    let unit = spec.length_unit.symbol();
    let x_desc = format!("{} ({unit})", spec.x_label);
    let y_desc = format!("{} ({unit})", spec.y_label);
    let result = (|| -> DrawResult<()> {
        root.fill(&WHITE)?;
        let title_h = if spec.title.is_empty() {
            0
        } else {
            root.estimate_text_size(&spec.title, &title_style())?.1 + 24
        };
        let cbar = Axis::with_plot_range(false, vmin, vmax);
        let bar_w = colorbar_width(&root, &cbar)?;
        let (rw, rh) = root.dim_in_pixel();
        let x = Axis::with_plot_range(false, ax0, ax1);
        let y = Axis::with_plot_range(false, ay0, ay1);
        let mut frame = Frame::measure(&root, &x, &y, false)?;
        frame.top = frame.top.max(16);
        let (ex, ey) = if spec.equal_aspect {
            // Shrink the plot box (not the data range) to one scale on both
            // axes; the title, plot and colour bar stay together, centred.
            let pw = rw
                .saturating_sub(bar_w + frame.left + frame.right + frame.y_area)
                .max(10);
            let ph = rh
                .saturating_sub(title_h + frame.top + frame.bottom + frame.x_area)
                .max(10);
            let s = ((ax1 - ax0) / f64::from(pw)).max((ay1 - ay0) / f64::from(ph));
            let need_w = (((ax1 - ax0) / s).round() as u32).min(pw);
            let need_h = (((ay1 - ay0) / s).round() as u32).min(ph);
            (pw - need_w, ph - need_h)
        } else {
            (0, 0)
        };
        let group = root.margin(ey / 2, ey - ey / 2, ex / 2, ex - ex / 2);
        if title_h > 0 {
            let (gw, _) = group.dim_in_pixel();
            let style = title_style().pos(Pos::new(HPos::Center, VPos::Top));
            group.draw_text(&spec.title, &style, (gw as i32 / 2, 12))?;
        }
        let body = group.margin(title_h, 0, 0, 0);
        let (w, _) = body.dim_in_pixel();
        let (main, bar) = body.split_horizontally(w.saturating_sub(bar_w));
        let mut chart = build_chart_in(&main, "", &x, &y, &x_desc, &y_desc, frame, false)?;
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let px = ((x.hi - x.lo) / pw.max(1) as f64).max((y.hi - y.lo) / ph.max(1) as f64);
        let half = (0.5 * spacing).max(0.5 * px);
        let cmap = spec.colormap;
        chart.draw_series(drawn.iter().map(|&(px, py, v)| {
            let t = (v - vmin) / (vmax - vmin);
            Rectangle::new(
                [(px - half, py - half), (px + half, py + half)],
                cmap.color(t).filled(),
            )
        }))?;
        finish_chart(&mut chart, &x, &y, None)?;
        draw_colorbar(&bar, &cbar, cmap, &spec.colorbar_label, frame)
    })();
    result.map_err(|e| ReportError::drawing(path, e))?;
    root.present().map_err(|e| ReportError::drawing(path, e))
}

const BAR_LEFT: u32 = 22;
const BAR_STRIP: u32 = 32;

fn colorbar_width(area: &Root<'_>, axis: &Axis) -> DrawResult<u32> {
    let tick = text_style(TICK_PX);
    let mut max_w = 0;
    for l in axis.labels() {
        max_w = max_w.max(area.estimate_text_size(l, &tick)?.0);
    }
    let (_, desc_h) = area.estimate_text_size("Xg", &text_style(DESC_PX))?;
    Ok(BAR_LEFT + BAR_STRIP + label_area(max_w, desc_h) + 12)
}

fn label_area(max_tick_w: u32, desc_h: u32) -> u32 {
    max_tick_w + 12 + 18 + desc_h + 4
}

fn draw_colorbar(
    area: &Root<'_>,
    axis: &Axis,
    cmap: Colormap,
    label: &str,
    frame: Frame,
) -> DrawResult<()> {
    let tick = text_style(TICK_PX);
    let mut max_w = 0;
    for l in axis.labels() {
        max_w = max_w.max(area.estimate_text_size(l, &tick)?.0);
    }
    let (_, desc_h) = area.estimate_text_size("Xg", &text_style(DESC_PX))?;
    let mut chart = ChartBuilder::on(area)
        .margin_top(frame.top)
        .margin_bottom(frame.bottom + frame.x_area)
        .margin_left(BAR_LEFT)
        .margin_right(12)
        .right_y_label_area_size(label_area(max_w, desc_h))
        .build_cartesian_2d(0.0..1.0, axis.coord())?;
    let steps = 256;
    let (lo, hi) = (axis.lo, axis.hi);
    chart.draw_series((0..steps).map(|i| {
        let a = lo + (hi - lo) * i as f64 / steps as f64;
        let b = lo + (hi - lo) * (i + 1) as f64 / steps as f64;
        let t = (i as f64 + 0.5) / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], cmap.color(t).filled())
    }))?;
    let yf = |v: &f64| axis.label(*v);
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&yf)
        .label_style(tick)
        .axis_desc_style(text_style(DESC_PX))
        .axis_style(INK.stroke_width(1))
        .set_all_tick_mark_size(6)
        .draw()?;
    chart.draw_series(std::iter::once(Rectangle::new(
        [(0.0, lo), (1.0, hi)],
        INK.stroke_width(1),
    )))?;
    // The label reads bottom to top, at the right edge, centred on the bar.
    let (aw, ah) = area.dim_in_pixel();
    let top = frame.top as i32;
    let bottom = ah as i32 - (frame.bottom + frame.x_area) as i32;
    let style = text_style(DESC_PX)
        .transform(FontTransform::Rotate270)
        .pos(Pos::new(HPos::Center, VPos::Top));
    area.draw_text(
        label,
        &style,
        (aw as i32 - 10 - desc_h as i32, (top + bottom) / 2),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing_of_a_lattice() {
        let pts: Vec<(f64, f64)> = (0..40)
            .flat_map(|i| (0..20).map(move |j| (i as f64 * 0.5, j as f64 * 0.5)))
            .collect();
        assert!((estimate_spacing(&pts) - 0.5).abs() < 1e-12);
        // A disc: the bounding box would overestimate the spacing.
        let disc: Vec<_> = pts
            .iter()
            .copied()
            .filter(|(x, y)| (x - 10.0).hypot(y - 5.0) < 5.0)
            .collect();
        assert!((estimate_spacing(&disc) - 0.5).abs() < 1e-12);
        assert!(estimate_spacing(&[(1.0, 1.0)]) > 0.0);
        assert!(estimate_spacing(&[(0.0, 0.0), (0.0, 0.0)]) > 0.0);
    }

    #[test]
    fn colormap_ends() {
        assert_eq!(Colormap::Viridis.rgb(0.0), (0x44, 0x01, 0x54));
        assert_eq!(Colormap::Viridis.rgb(1.0), (0xFD, 0xE7, 0x25));
        assert_eq!(Colormap::Diverging.rgb(0.5), (0xF7, 0xF7, 0xF7));
        assert_eq!(Colormap::Damage.rgb(2.0), (0x40, 0, 0));
    }
}
