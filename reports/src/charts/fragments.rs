//! The cumulative fragment-mass distribution, log-log.

use std::path::Path;

use plotters::prelude::*;

use super::*;
use crate::ReportError;
use crate::style::{Axis, INK, build_chart, densify, finish_chart, palette};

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
