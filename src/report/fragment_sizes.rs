//! The tensile rod's fragment size over the rungs and seeds of its ladder, against Grady-Kipp.

use super::context::Ctx;
use super::run::Run;
use super::units::range;
use shatter_reports::{ChartSpec, Report, Series, SeriesStyle, fmt_sig, line_chart};
use shatter_validation::verification::rod_fragments;

/// The tensile rod's mean fragment length over seeds against the particle spacing, one
/// series per speed, as a multiple of the Grady-Kipp size, with the standard error of
/// each rung's mean and the acceptance band of tests/fragmentation.rs. Drawn when the
/// runs hold the rod at two spacings or two seeds at least (a ladder).
pub(super) fn fragment_size_section(page: &mut Report, ctx: &mut Ctx, runs: &[Run]) {
    // (v0, spacing) -> L/L_GK of each seed.
    let mut groups: Vec<((f64, f64), Vec<f64>)> = Vec::new();
    for r in runs {
        let Some(s) = r.summary.as_ref() else {
            continue;
        };
        // Runs of another kind have no rod fragments.
        let (Ok(f), Some(v0), Some(dx)) = (rod_fragments(&r.dir), s.loading_v0(), Some(s.spacing))
        else {
            continue;
        };
        let ratio = f.length_over_pieces / f.expected_size;
        match groups.iter_mut().find(|(k, _)| *k == (v0, dx)) {
            Some((_, v)) => v.push(ratio),
            None => groups.push(((v0, dx), vec![ratio])),
        }
    }
    if groups.iter().map(|(_, v)| v.len()).sum::<usize>() < 2 {
        return;
    }
    groups.sort_by(|a, b| a.0.0.total_cmp(&b.0.0).then(b.0.1.total_cmp(&a.0.1)));
    page.section("Fragment size against resolution");
    page.text(
        "The tensile rod: the rod's length over its number of fragments holding ≥ 1 % of the \
         mass, as a multiple of the Grady-Kipp size at the run's strain rate 2 v0/L \
         (docs/physics.md §4), averaged over the seeds of each rung with the standard error \
         of that mean (vertical bars). Dashed: the acceptance band 0.8-1.25 of \
         tests/fragmentation.rs.",
    );
    let mut rows = Vec::new();
    let mut speeds: Vec<f64> = groups.iter().map(|g| g.0.0).collect();
    speeds.dedup();
    let mut data: Vec<(String, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>)> = Vec::new();
    for v0 in &speeds {
        let (mut xs, mut ys, mut bx, mut by) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for ((v, dx), ratios) in groups.iter().filter(|g| g.0.0 == *v0) {
            let (mean, se) = crate::ladder::mean_and_standard_error(ratios);
            rows.push(vec![
                format!("{v}"),
                fmt_sig(1000.0 * dx, 3),
                ratios.len().to_string(),
                ratios
                    .iter()
                    .map(|r| fmt_sig(*r, 3))
                    .collect::<Vec<_>>()
                    .join(", "),
                format!("{} ± {}", fmt_sig(mean, 3), fmt_sig(se, 2)),
            ]);
            xs.push(1000.0 * dx);
            ys.push(mean);
            if se.is_finite() {
                bx.extend([1000.0 * dx, 1000.0 * dx, f64::NAN]);
                by.extend([mean - se, mean + se, f64::NAN]);
            }
        }
        data.push((format!("v0 = {v0} m/s"), xs, ys, bx, by));
    }
    page.table(
        "Rod fragment length over Grady-Kipp, per rung",
        &[
            "v0 (m/s)",
            "spacing (mm)",
            "seeds",
            "L/L_GK per seed",
            "mean ± standard error",
        ],
        &rows,
    );
    let all_x: Vec<f64> = groups.iter().map(|g| 1000.0 * g.0.1).collect();
    let (lo, hi) = range(&all_x);
    let band_x = vec![0.8 * lo, 1.25 * hi];
    let band_lo = vec![0.8, 0.8];
    let band_hi = vec![1.25, 1.25];
    let mut series = Vec::new();
    for (label, xs, ys, bx, by) in &data {
        series.push(Series::new(label.clone(), xs, ys, SeriesStyle::LineMarkers));
        series.push(Series::line("", bx, by));
    }
    series.push(Series::new(
        "band 0.8-1.25",
        &band_x,
        &band_lo,
        SeriesStyle::Dashed,
    ));
    series.push(Series::new("", &band_x, &band_hi, SeriesStyle::Dashed));
    let spec = ChartSpec::new(
        "tensile rod: fragment length over Grady-Kipp",
        "particle spacing Δx (mm)",
        "L / L_GK (mean over seeds)",
    )
    .size(1000, 620);
    ctx.figure(
        page,
        spec.size,
        "tensile_rod_fragment_size_against_resolution.png".into(),
        "Tensile rod: mean fragment length over the Grady-Kipp size against the particle \
         spacing, per speed, with the standard error of each rung's mean over its seeds."
            .into(),
        |p| line_chart(p, &spec, &series),
    );
}
