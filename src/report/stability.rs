//! One row per run of what the stability monitor saw.

use super::run::Run;
use shatter_reports::{Report, fmt_sig};
use shatter_validation::record::history;

/// One row per run: how the stability monitor saw it.
pub(super) fn stability_table(page: &mut Report, runs: &[Run]) {
    let rows: Vec<Vec<String>> = runs
        .iter()
        .filter_map(|r| {
            let s = r.summary.as_ref()?;
            let m = &s.monitor;
            let spacing = s.spacing;
            let min_pair =
                shatter_validation::read_time_series_csv(r.dir.join(history::HISTORY_FILE))
                    .ok()
                    .and_then(|h| {
                        h.column(history::MIN_PAIR_DISTANCE)
                            .map(|c| c.iter().cloned().fold(f64::INFINITY, f64::min))
                    })
                    .unwrap_or(f64::NAN);
            let warnings = m.warnings.len();
            Some(vec![
                r.label.clone(),
                m.outcome.clone(),
                fmt_sig(m.min_dt_over_initial, 3),
                fmt_sig(m.max_energy_error, 3),
                fmt_sig(min_pair / spacing, 3),
                warnings.to_string(),
            ])
        })
        .collect();
    if rows.is_empty() {
        return;
    }
    page.section("Stability");
    page.text(
        "The stability monitor of every run: its outcome, the smallest time step the physics \
         asked for over the first one, the largest |E(t) − E(0) − W| over the energy scale in \
         the history, and the smallest pair distance over the initial spacing (below 0.5 flags \
         tensile clumping).",
    );
    page.table(
        "Stability of each run",
        &[
            "run",
            "outcome",
            "min dt / dt₀",
            "max |energy error|",
            "min pair distance / Δx",
            "warnings",
        ],
        &rows,
    );
}
