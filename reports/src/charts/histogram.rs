//! Histogram bars with the expected count per bin.

use std::path::Path;

use plotters::prelude::*;

use super::*;
use crate::ReportError;
use crate::style::{Axis, build_chart, densify, finish_chart, palette};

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
