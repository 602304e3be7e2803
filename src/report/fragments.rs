//! A damage run's fragments: the cumulative mass distribution against Grady-Kipp, damage maps and the disk's crack directions.

use super::context::Ctx;
use super::run::Run;
use super::units::{fmt_time, length_unit, mass_unit_of, range};
use crate::snapshot::read_recorded;
use shatter_reports::{
    ChartSpec, Colormap, FieldMap, Report, fmt_sig, loglog_cumulative_mass, render_field_map,
};
use shatter_validation::RunSummary;
use shatter_validation::record::snapshot as column;
use shatter_validation::record::{fragments, fragments_file};
use shatter_validation::verification::{disk_fragments_with, rod_fragments, tube_analysis_with};

pub(super) fn fragments(
    page: &mut Report,
    ctx: &mut Ctx,
    run: &Run,
    s: &RunSummary,
    tu: (&str, f64),
) {
    let mut curves: Vec<(String, Vec<f64>)> = Vec::new();
    for (i, snap) in s.snapshots.iter().enumerate() {
        let path = run.dir.join(fragments_file(i));
        if !path.exists() {
            continue;
        }
        match shatter_validation::read_time_series_csv(&path) {
            Ok(t) => {
                if let Some(m) = t.column(fragments::MASS) {
                    curves.push((fmt_time(snap.time, tu), m.to_vec()));
                }
            }
            Err(e) => ctx.note_skip(page, format!("{}: {e}", run.label)),
        }
    }
    if curves.is_empty() {
        return;
    }
    // The expanding tube's rings beside the recovered fragments of shot LLNL-2.
    if let Ok(t) = tube_analysis_with(&run.dir, &read_recorded) {
        if !t.reference_fragment_masses.is_empty() {
            curves.push((
                "LLNL-2 recovered (Vogler et al. 2003)".to_string(),
                t.reference_fragment_masses.clone(),
            ));
        }
    }
    let mu = mass_unit_of(s);
    // The Grady-Kipp size as a mass: the rod's mass per length times L_GK.
    let mut caption_extra = String::new();
    let marker = match rod_fragments(&run.dir) {
        Ok(f) => {
            let rod_length = s.validation_number("rod_length");
            let total_mass = s
                .snapshots
                .last()
                .and_then(|l| read_recorded(&run.dir, l).ok())
                .and_then(|snap| snap.column(column::MASS).map(|m| m.iter().sum::<f64>()));
            match (rod_length, total_mass) {
                (Some(l), Some(m)) if l > 0.0 => {
                    let mass = m * f.expected_size / l;
                    caption_extra = format!(
                        " Dashed: the Grady–Kipp fragment size L = {} mm, as the mass of that \
                         length of rod, {} {mu}; Grady–Kipp expects {} breaks, the run has {} \
                         (fragments ≥ 1 % of the rod's mass, mean length {} mm).",
                        fmt_sig(f.expected_size * 1e3, 3),
                        fmt_sig(mass, 3),
                        fmt_sig(f.expected_breaks, 3),
                        f.breaks,
                        fmt_sig(f.mean_length * 1e3, 3)
                    );
                    Some((
                        mass,
                        format!("Grady–Kipp size {} mm", fmt_sig(f.expected_size * 1e3, 3)),
                    ))
                }
                _ => None,
            }
        }
        Err(_) => match disk_fragments_with(&run.dir, &read_recorded) {
            // The disk's comparison is reported, not gated: ρ0 L² per unit depth for
            // the areal strain rate 2 v0/R of the uniform expansion.
            Ok(d) => {
                crack_direction_map(page, ctx, run, s, &d);
                caption_extra = format!(
                    " Dashed: the Grady–Kipp fragment mass ρ0 L² = {} kg/m (L = {} mm at \
                     the areal strain rate 2 v0/R = {}/s, {} fragments expected in the \
                     quadrant); the last snapshot has {} fragments ≥ 1 % of the quadrant's \
                     mass, mean {} kg/m ({}× Grady–Kipp).",
                    fmt_sig(d.expected_mass, 3),
                    fmt_sig(d.expected_size * 1e3, 3),
                    fmt_sig(d.strain_rate, 3),
                    fmt_sig(d.expected_count, 3),
                    d.large_fragments,
                    fmt_sig(d.mean_mass, 3),
                    fmt_sig(d.mean_mass / d.expected_mass, 2),
                );
                Some((
                    d.expected_mass,
                    format!(
                        "Grady–Kipp ρ0 L², L = {} mm",
                        fmt_sig(d.expected_size * 1e3, 3)
                    ),
                ))
            }
            Err(_) => None,
        },
    };
    // At least a decade either side of the data and the marker, so a run with few
    // fragments still shows its curve away from the frame.
    let (lo, hi) = curves
        .iter()
        .flat_map(|(_, m)| m.iter().copied())
        .chain(marker.as_ref().map(|(m, _)| *m))
        .filter(|m| *m > 0.0 && m.is_finite())
        .fold((f64::INFINITY, 0.0f64), |(a, b), m| (a.min(m), b.max(m)));
    let mut spec = ChartSpec::new(
        format!("{}: cumulative fragment-mass distribution", run.label),
        format!("fragment mass m ({mu})"),
        "number of fragments N(≥ m)",
    )
    .size(1000, 680);
    if hi > 0.0 {
        let decade_lo = 10f64.powf((lo / 3.0).log10().floor());
        let decade_hi = 10f64.powf((hi * 3.0).log10().ceil());
        spec = spec.x_range(decade_lo, decade_hi);
    }
    ctx.figure(
        page,
        spec.size,
        format!("{}_fragment_masses.png", run.label),
        format!(
            "{}: number of fragments of mass ≥ m (friends-of-friends over particles with \
             D < 0.5), one curve per snapshot.{caption_extra}",
            run.label
        ),
        |p| {
            loglog_cumulative_mass(
                p,
                &spec,
                &curves,
                marker.as_ref().map(|(m, l)| (*m, l.as_str())),
            )
        },
    );
}

/// The disk's failed nodes at their initial positions, coloured by the direction of
/// the crack through each (validation's `cracks::crack_directions`): radial, round
/// the centre, or without a direction. The figure behind `disk.radial_crack_fraction`.
pub(super) fn crack_direction_map(
    page: &mut Report,
    ctx: &mut Ctx,
    run: &Run,
    s: &RunSummary,
    d: &shatter_validation::verification::DiskFragments,
) {
    use shatter_validation::cracks::{CrackDirection, crack_directions};
    let (Some(first), Some(last)) = (s.snapshots.first(), s.snapshots.last()) else {
        return;
    };
    let (Ok(first), Ok(last)) = (
        read_recorded(&run.dir, first),
        read_recorded(&run.dir, last),
    ) else {
        return;
    };
    let (Some(x), Some(y), Some(ids), Some(last_ids), Some(damage), Some(spacing)) = (
        first.column(column::X),
        first.column(column::Y),
        first.column(column::ID),
        last.column(column::ID),
        last.column(column::DAMAGE),
        Some(s.spacing),
    ) else {
        return;
    };
    let failed = shatter_validation::cracks::failed_by_id(ids, last_ids, damage);
    if !failed.iter().any(|&f| f) {
        return;
    }
    let directions = crack_directions(
        x,
        y,
        &failed,
        (0.0, 0.0),
        shatter_validation::cracks::NEIGHBOURHOOD_SPACINGS * spacing,
    );
    let values: Vec<f64> = directions
        .iter()
        .map(|k| match k {
            CrackDirection::Radial => 1.0,
            CrackDirection::Hoop => 0.0,
            _ => 0.5,
        })
        .collect();
    let mut spec = FieldMap::new(
        format!("{}: direction of the crack at each failed node", run.label),
        "crack direction: 1 radial, 0 round the centre, ½ none",
    );
    spec.length_unit = length_unit(range(x).1 - range(x).0);
    spec.colormap = Colormap::Viridis;
    spec.range = Some((0.0, 1.0));
    spec.particle_spacing = Some(1.06 * spacing);
    ctx.figure(
        page,
        spec.size,
        format!("{}_crack_directions.png", run.label),
        format!(
            "{}: the nodes failed at the end, at their initial positions, coloured by the \
             direction of the line of failed nodes through each (the principal axis of the \
             failed neighbours within two spacings): yellow radial (within 45° of the radius), \
             purple round the centre, green without a direction. Of the {} nodes with a \
             direction, {} run radially ({} failed in all); ½ for random directions.",
            run.label,
            d.cracks.oriented,
            fmt_sig(d.cracks.radial_fraction, 3),
            d.cracks.failed
        ),
        |p| render_field_map(p, &spec, x, y, &values, Some(&failed)),
    );
}
