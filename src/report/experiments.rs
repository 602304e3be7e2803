//! Runs against experiments: the flyer plate's and the expanding tube's VISAR traces, the Taylor rod's outline against Johnson & Cook.

use super::context::Ctx;
use super::run::Run;
use super::units::scaled;
use crate::snapshot::read_recorded;
use shatter_reports::{ChartSpec, Report, Series, SeriesStyle, fmt_sig, line_chart};
use shatter_validation::RunSummary;
use shatter_validation::record::snapshot as column;
use shatter_validation::verification::tube_analysis_with;

/// A flyer plate's free-surface trace over the idealised two-wave trace, with the VISAR
/// trace metric in the caption.
/// The expanding tube's probes against the experiment's traces, the simulated times
/// moved by each probe's best shift (the experiments' time origin is arbitrary).
pub(super) fn tube_visar_overlay(page: &mut Report, ctx: &mut Ctx, run: &Run) {
    let Ok(t) = tube_analysis_with(&run.dir, &read_recorded) else {
        return;
    };
    let mut owned: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    let mut notes = Vec::new();
    for p in &t.probes {
        let Ok((st, sv)) = shatter_validation::read_visar(&run.dir, &p.name) else {
            continue;
        };
        let (st, sv) = (&st[..], &sv[..]);
        let Ok(reference) = shatter_validation::reference::read_visar_trace(&p.reference) else {
            continue;
        };
        let shift = p.comparison.map_or(0.0, |c| c.shift);
        owned.push((
            format!(
                "{} simulated (shift {} µs)",
                p.name,
                fmt_sig(shift * 1e6, 3)
            ),
            st.iter().map(|t| (t + shift) * 1e6).collect(),
            sv.to_vec(),
        ));
        owned.push((
            format!("{} experiment", p.name),
            reference.iter().map(|r| r.0 * 1e6).collect(),
            reference.iter().map(|r| r.1).collect(),
        ));
        notes.push(match p.comparison {
            Some(c) => format!(
                "{}: peak {} against {} m/s, RMS {} m/s, arrival {} µs",
                p.name,
                fmt_sig(p.peak, 3),
                fmt_sig(p.reference_peak, 3),
                fmt_sig(c.rms_difference, 3),
                fmt_sig(c.arrival_difference * 1e6, 2)
            ),
            None => format!("{}: no overlap with the experiment", p.name),
        });
    }
    if owned.is_empty() {
        return;
    }
    let series: Vec<Series> = owned
        .iter()
        .map(|(label, x, y)| Series::line(label.clone(), x, y))
        .collect();
    let spec = ChartSpec::new(
        format!("{}: VISAR probes against Vogler et al. (2003)", run.label),
        "time (µs, experiment's origin)",
        "radial velocity of the outer surface (m/s)",
    )
    .size(1000, 620);
    ctx.figure(
        page,
        spec.size,
        format!("{}_visar_experiment.png", run.label),
        format!(
            "{}: probes A, B, C (25, 20, 15 mm from the anvil) against the experimental traces, \
             each simulated trace moved by its best shift. {}.",
            run.label,
            notes.join("; ")
        ),
        |p| line_chart(p, &spec, &series),
    );
}

/// The (r, z) Taylor rod's final outline against Johnson & Cook's recovered rod at the
/// same speed: the largest radius of the nodes in each one-spacing band of height
/// above the wall (plus half a spacing, the nodes' distance inside the surface), the
/// initial rod dashed, and the measured final length and impact-face radius as
/// markers (validation's `taylor_result` gives the run's own two numbers).
pub(super) fn taylor_outline(page: &mut Report, ctx: &mut Ctx, run: &Run, s: &RunSummary) {
    let Ok(t) = shatter_validation::verification::taylor_result(&run.dir) else {
        return;
    };
    let (Some(last), Some(spacing), Some(wall)) = (
        s.snapshots.last(),
        Some(s.spacing),
        s.validation_number("wall"),
    ) else {
        return;
    };
    let Ok(snap) = read_recorded(&run.dir, last) else {
        return;
    };
    let (Some(r), Some(z)) = (snap.column(column::X), snap.column(column::Y)) else {
        return;
    };
    let bands = ((t.final_length / spacing).ceil() as usize).max(1);
    let mut outer = vec![f64::NAN; bands];
    for (&r, &z) in r.iter().zip(z) {
        let k = (((z - wall) / spacing).floor().max(0.0) as usize).min(bands - 1);
        if outer[k].is_nan() || r > outer[k] {
            outer[k] = r;
        }
    }
    let (mut radius, mut height) = (Vec::new(), Vec::new());
    for (k, &r) in outer.iter().enumerate().filter(|(_, r)| r.is_finite()) {
        radius.push((r + 0.5 * spacing) * 1e3);
        height.push((k as f64 + 0.5) * spacing * 1e3);
    }
    let r0 = 0.5 * shatter_validation::taylor::ROD_DIAMETER * 1e3;
    let l0 = shatter_validation::taylor::ROD_LENGTH * 1e3;
    let initial = ([r0, r0], [0.0, l0]);
    let mut series = vec![
        Series::line(
            format!("run, {} m/s", fmt_sig(t.impact_speed, 3)),
            &radius,
            &height,
        ),
        Series::new("initial rod", &initial.0, &initial.1, SeriesStyle::Dashed),
    ];
    let measured = t.shot.as_ref().map(|shot| {
        (
            [0.5 * shot.final_face_diameter * 1e3, 0.0],
            [0.0, shot.final_length * 1e3],
        )
    });
    if let Some((mr, mz)) = &measured {
        series.push(Series::markers(
            "Johnson & Cook (1983): face radius, final length",
            mr,
            mz,
        ));
    }
    let spec = ChartSpec::new(
        format!("{}: final outline against Johnson & Cook", run.label),
        "radius r (mm)",
        "height above the wall z (mm)",
    )
    .size(800, 900);
    let against = match &t.shot {
        Some(shot) => format!(
            " Johnson & Cook's rod at this speed: length {} mm, face diameter {} mm; the \
             run's {} mm ({:+.1} %) and {} mm ({:+.1} %).",
            fmt_sig(shot.final_length * 1e3, 4),
            fmt_sig(shot.final_face_diameter * 1e3, 4),
            fmt_sig(t.final_length * 1e3, 4),
            100.0 * (t.final_length / shot.final_length - 1.0),
            fmt_sig(t.final_face_diameter * 1e3, 4),
            100.0 * (t.final_face_diameter / shot.final_face_diameter - 1.0),
        ),
        None => " No Johnson & Cook rod at this speed.".to_string(),
    };
    ctx.figure(
        page,
        spec.size,
        format!("{}_outline_against_johnson_cook.png", run.label),
        format!(
            "{}: the rod's outline at the end (the largest radius in each band of one \
             spacing above the wall, plus half a spacing), the initial rod dashed.{against}",
            run.label
        ),
        |p| line_chart(p, &spec, &series),
    );
}

pub(super) fn visar_overlay(page: &mut Report, ctx: &mut Ctx, run: &Run, tu: (&str, f64)) {
    let (Ok(f), Ok((t, v))) = (
        shatter_validation::verification::flyer_plate_analysis(&run.dir),
        shatter_validation::verification::flyer_plate_trace(&run.dir),
    ) else {
        return;
    };
    let (rt, rv) = f.idealised_trace(&t);
    let Some(c) = f.compare_with_idealised(&t, &v) else {
        ctx.note_skip(
            page,
            format!("{}: VISAR trace does not overlap its reference", run.label),
        );
        return;
    };
    let (ts, rts) = (scaled(&t, tu.1), scaled(&rt, tu.1));
    let series = vec![
        Series::line("simulated free surface".to_string(), &ts, &v),
        Series::line("idealised: 0, 2 u_HEL, plateau".to_string(), &rts, &rv),
    ];
    let spec = ChartSpec::new(
        format!("{}: VISAR trace and two-wave idealisation", run.label),
        format!("time ({})", tu.0),
        "free-surface velocity (m/s)",
    )
    .size(1000, 560);
    ctx.figure(
        page,
        spec.size,
        format!("{}_visar_overlay.png", run.label),
        format!(
            "{}: the free-surface (VISAR) velocity and the idealised elastic-plastic trace up \
             to the flyer's release \
             (precursor 2 u_HEL = {} m/s from d/c_l = {} {u}, plateau {} m/s from d/U_s = {} \
             {u}). Trace metric: best shift {} {u}, RMS difference {} m/s, peak difference {} \
             m/s, arrival difference {} {u} (the smeared fronts dominate the RMS).",
            run.label,
            fmt_sig(f.precursor_reference, 3),
            fmt_sig(f.arrival_reference * tu.1, 3),
            fmt_sig(f.plateau_reference, 3),
            fmt_sig(f.plastic_arrival * tu.1, 3),
            fmt_sig(c.shift * tu.1, 2),
            fmt_sig(c.rms_difference, 3),
            fmt_sig(c.peak_difference, 3),
            fmt_sig(c.arrival_difference * tu.1, 2),
            u = tu.0
        ),
        |p| line_chart(p, &spec, &series),
    );
}
