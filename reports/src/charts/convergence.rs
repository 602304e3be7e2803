//! Convergence (error against resolution) and work-precision (error against wall time) plots.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::*;
use crate::ReportError;
use crate::format::fmt_sig;
use crate::style::{Axis, LEGEND_PX, build_chart, densify, finish_chart, palette, text_style};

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
