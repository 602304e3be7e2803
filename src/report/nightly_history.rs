//! The nightly history: every metric of every run over the nights.

use super::context::Ctx;
use super::run::sanitize;
use shatter_reports::{ChartSpec, Report, Series, SeriesStyle, line_chart};
use std::path::Path;

/// Every metric of the nightly history over the nights, one line per run. The table
/// is `history.parquet` beside `path` when it reads, else `history.csv`.
pub(super) fn history_section(page: &mut Report, ctx: &mut Ctx, path: &Path) {
    let Some((source, history)) = crate::nightly::read_history(path) else {
        return;
    };
    let rows: Vec<(f64, String, String, f64)> = history
        .into_iter()
        .filter_map(|r| {
            Some((
                crate::provenance::days_since_epoch(&r.night)?,
                r.run,
                r.metric,
                r.value,
            ))
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    let first = rows.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    page.section("History over nights");
    page.text(format!(
        "Each metric of every nightly run against the night (days since the first), one line \
         per run; read from {}.",
        source.file_name().unwrap_or_default().to_string_lossy()
    ));
    let mut metrics: Vec<String> = rows.iter().map(|r| r.2.clone()).collect();
    metrics.sort();
    metrics.dedup();
    for metric in metrics {
        let mut runs: Vec<String> = rows
            .iter()
            .filter(|r| r.2 == metric)
            .map(|r| r.1.clone())
            .collect();
        runs.sort();
        runs.dedup();
        let data: Vec<(String, Vec<f64>, Vec<f64>)> = runs
            .iter()
            .map(|run| {
                let pts: Vec<&(f64, String, String, f64)> = rows
                    .iter()
                    .filter(|r| &r.1 == run && r.2 == metric)
                    .collect();
                (
                    run.clone(),
                    pts.iter().map(|r| r.0 - first).collect(),
                    pts.iter().map(|r| r.3).collect(),
                )
            })
            .collect();
        let series: Vec<Series> = data
            .iter()
            .map(|(run, xs, ys)| Series::new(run.clone(), xs, ys, SeriesStyle::LineMarkers))
            .collect();
        let spec = ChartSpec::new(
            metric.clone(),
            "night (days since the first)",
            metric.clone(),
        );
        let file = format!("history_{}.png", sanitize(&metric));
        ctx.figure(
            page,
            shatter_reports::DEFAULT_SIZE,
            file,
            format!("{metric} over the nights"),
            |p| line_chart(p, &spec, &series),
        );
    }
}
