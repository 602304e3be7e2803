//! A run's time histories: the energy budget and its error, the time step, the closest pair.

use super::context::Ctx;
use super::run::Run;
use super::units::{energy_unit, max_abs, scaled};
use shatter_reports::{
    ChartSpec, LegendPosition, Report, Scale, Series, SeriesStyle, fmt_sig, line_chart,
};
use shatter_validation::RunSummary;
use shatter_validation::record::history;
use shatter_validation::record::snapshot as column;

pub(super) fn histories(
    page: &mut Report,
    ctx: &mut Ctx,
    run: &Run,
    s: &RunSummary,
    tu: (&str, f64),
) {
    let file = s.history.as_str();
    let h = match shatter_validation::read_time_series_csv(run.dir.join(file)) {
        Ok(h) => h,
        Err(e) => {
            ctx.note_skip(page, format!("{}: no time history: {e}", run.label));
            return;
        }
    };
    let Some(time) = h.column(history::TIME) else {
        return;
    };
    let ts = scaled(time, tu.1);
    let x_label = format!("time t ({})", tu.0);
    let eu = energy_unit(s.dimension);
    let e0 = s.energy.initial_total;
    let cols = [
        history::KINETIC,
        history::INTERNAL,
        history::BOUNDARY_WORK,
        history::TOTAL,
    ];
    if cols.iter().all(|c| h.column(c).is_some()) {
        let kin = h.column(history::KINETIC).unwrap();
        let int = h.column(history::INTERNAL).unwrap();
        let work = h.column(history::BOUNDARY_WORK).unwrap();
        let tot = h.column(history::TOTAL).unwrap();
        let budget: Vec<f64> = work.iter().map(|w| e0 + w).collect();
        let mut series = vec![
            Series::line("kinetic", &ts, kin),
            Series::line("internal", &ts, int),
            Series::line("total E", &ts, tot),
        ];
        if max_abs(work) > 0.0 {
            series.push(Series::line("boundary work W", &ts, work));
            series.push(Series::new(
                "E(0) + W (budget)",
                &ts,
                &budget,
                SeriesStyle::Dashed,
            ));
        }
        let spec = ChartSpec::new(
            format!("{}: energy budget", run.label),
            x_label.clone(),
            format!("energy ({eu})"),
        )
        .size(1000, 620);
        ctx.figure(
            page,
            spec.size,
            format!("{}_energy.png", run.label),
            format!(
                "{}: kinetic, internal and total energy{} against time ({eu}; {}).",
                run.label,
                if max_abs(work) > 0.0 {
                    ", the work done by the held boundaries W and the budget E(0) + W"
                } else {
                    ""
                },
                match s.dimension {
                    1 => "per unit area",
                    2 => "per unit depth",
                    _ => "the whole body",
                }
            ),
            |p| line_chart(p, &spec, &series),
        );
    }
    if let Some(err) = h.column(history::ENERGY_ERROR) {
        let abs: Vec<f64> = err.iter().map(|e| e.abs()).collect();
        if abs.iter().all(|e| *e == 0.0) {
            page.text("The energy error is exactly 0 at every recorded time.");
        } else {
            let tol = s.validation_number("energy_tolerance");
            let tol_line: Vec<f64> = ts.iter().map(|_| tol.unwrap_or(f64::NAN)).collect();
            let mut series = vec![Series::line("|E(t) − E(0) − W(t)| / E_scale", &ts, &abs)];
            if tol.is_some() {
                series.push(Series::new(
                    "acceptance bound",
                    &ts,
                    &tol_line,
                    SeriesStyle::Dashed,
                ));
            }
            let spec = ChartSpec::new(
                format!("{}: energy conservation error", run.label),
                x_label.clone(),
                "relative energy error (–)",
            )
            .scales(Scale::Linear, Scale::Log)
            .size(1000, 560);
            ctx.figure(
                page,
                spec.size,
                format!("{}_energy_error.png", run.label),
                format!(
                    "{}: relative energy error |E(t) − E(0) − W(t)| / E_scale (log scale){}.",
                    run.label,
                    tol.map_or(String::new(), |t| format!(
                        "; dashed: the acceptance bound {}",
                        fmt_sig(t, 3)
                    ))
                ),
                |p| line_chart(p, &spec, &series),
            );
        }
    }
    if let Some(dt) = h.column(history::DT) {
        if dt.iter().any(|d| *d > 0.0) {
            let dts = scaled(dt, tu.1);
            let spec = ChartSpec::new(
                format!("{}: time step", run.label),
                x_label.clone(),
                format!("time step Δt ({})", tu.0),
            )
            .size(1000, 500)
            .legend(LegendPosition::Hidden);
            let series = [Series::line("Δt", &ts, &dts)];
            ctx.figure(
                page,
                spec.size,
                format!("{}_dt.png", run.label),
                format!(
                    "{}: the time step chosen by the CFL and force criteria.",
                    run.label
                ),
                |p| line_chart(p, &spec, &series),
            );
        }
    }
    let base_cols = history::HISTORY_COLUMNS;
    let probes: Vec<(String, &[f64])> = h
        .columns
        .iter()
        .filter(|c| !base_cols.contains(&c.as_str()))
        .filter_map(|c| {
            let (probe, comp) = c.rsplit_once('_')?;
            let sym = match comp {
                column::VX => "vₓ",
                column::VY => "vᵧ",
                column::VZ => "v_z",
                _ => return None,
            };
            Some((format!("{probe}: mean {sym}"), h.column(c)?))
        })
        .collect();
    if !probes.is_empty() {
        let series: Vec<Series> = probes
            .iter()
            .map(|(l, v)| Series::line(l.clone(), &ts, v))
            .collect();
        let spec = ChartSpec::new(
            format!("{}: probe velocities", run.label),
            x_label,
            "mass-weighted mean velocity (m/s)",
        )
        .size(1000, 560);
        ctx.figure(
            page,
            spec.size,
            format!("{}_probes.png", run.label),
            format!(
                "{}: mass-weighted mean velocity of the particles in each probe region.",
                run.label
            ),
            |p| line_chart(p, &spec, &series),
        );
    }
}
