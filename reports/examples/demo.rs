//! Renders one example of every plot and an HTML report from synthetic data.
//!
//! `cargo run -p shatter-reports --example demo -- /tmp/reports-demo`

use std::f64::consts::PI;
use std::path::PathBuf;

use shatter_reports::*;

/// Small deterministic generator (no dependency): uniform in (0, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
}

fn main() -> Result<(), ReportError> {
    let dir = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or("/tmp/reports-demo".into()),
    );
    let mut rng = Lcg(7);

    // Plate 100 mm x 50 mm, 1 mm spacing, 10 mm hole in the middle.
    let dx = 1.0e-3;
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    for i in 0..100 {
        for j in 0..50 {
            let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            if (x - 0.05).hypot(y - 0.025) > 0.01 {
                xs.push(x);
                ys.push(y);
            }
        }
    }
    let damage: Vec<f64> = xs
        .iter()
        .zip(&ys)
        .map(|(&x, &y)| {
            let (rx, ry) = (x - 0.05, y - 0.025);
            let th = ry.atan2(rx);
            let r = rx.hypot(ry);
            let crack = (0..5)
                .map(|k| {
                    let a = 0.3 + k as f64 * 2.0 * PI / 5.0;
                    let d = r * ((th - a).sin()).abs();
                    if (th - a).cos() > 0.0 {
                        (-(d / 1.2e-3).powi(2)).exp()
                    } else {
                        0.0
                    }
                })
                .fold(0.0, f64::max);
            (crack * (-(r - 0.01) / 0.03).exp()).min(1.0)
        })
        .collect();
    let vx: Vec<f64> = xs
        .iter()
        .zip(&ys)
        .map(|(&x, &y)| 35.0 * ((x - 0.05) / 0.05) * (1.0 + 0.3 * (y * 200.0).sin()))
        .collect();
    let pressure: Vec<f64> = xs
        .iter()
        .zip(&ys)
        .map(|(&x, &y)| 2.0e9 * (-((x - 0.02).powi(2) + (y - 0.025).powi(2)) / 4e-4).exp())
        .collect();

    let mut spec = FieldMap::new("Damage at t = 40 µs", "damage D (–)");
    spec.length_unit = LengthUnit::Millimetre;
    spec.colormap = Colormap::Damage;
    spec.range = Some((0.0, 1.0));
    render_field_map(dir.join("damage.png"), &spec, &xs, &ys, &damage, None)?;
    let damaged: Vec<bool> = damage.iter().map(|d| *d > 0.5).collect();
    spec.title = "Damaged particles (D > 0.5) at t = 40 µs".into();
    render_field_map(
        dir.join("damage_only.png"),
        &spec,
        &xs,
        &ys,
        &damage,
        Some(&damaged),
    )?;

    let mut spec = FieldMap::new("Velocity at t = 40 µs", "vₓ (m/s)");
    spec.length_unit = LengthUnit::Millimetre;
    spec.colormap = Colormap::Diverging;
    render_field_map(dir.join("velocity.png"), &spec, &xs, &ys, &vx, None)?;

    let mut spec = FieldMap::new("Pressure at t = 10 µs", "pressure p (Pa)");
    spec.length_unit = LengthUnit::Centimetre;
    render_field_map(dir.join("pressure.png"), &spec, &xs, &ys, &pressure, None)?;

    // Line chart: a velocity history at three resolutions plus the exact one.
    let t: Vec<f64> = (0..=200).map(|i| i as f64 * 0.25).collect();
    let exact: Vec<f64> = t
        .iter()
        .map(|t| 100.0 * (1.0 - (-t / 8.0).exp()) * (t / 6.0).cos())
        .collect();
    let runs: Vec<(String, Vec<f64>, Vec<f64>)> = [4.0, 2.0, 1.0]
        .iter()
        .map(|h| {
            let ts: Vec<f64> = t.iter().step_by(4).copied().collect();
            let v = ts
                .iter()
                .map(|t| 100.0 * (1.0 - (-t / (8.0 + h)).exp()) * (t / (6.0 + 0.1 * h)).cos())
                .collect();
            (format!("Δx = {h} mm"), ts, v)
        })
        .collect();
    let mut series = vec![Series::new("analytic", &t, &exact, SeriesStyle::Dashed)];
    for (i, (l, ts, v)) in runs.iter().enumerate() {
        let style = if i == 2 {
            SeriesStyle::LineMarkers
        } else {
            SeriesStyle::Line
        };
        series.push(Series::new(l.clone(), ts, v, style));
    }
    line_chart(
        dir.join("line.png"),
        &ChartSpec::new("Free-surface velocity", "time t (µs)", "velocity v (m/s)"),
        &series,
    )?;

    // Fragment masses: exponential (Mott / Grady–Kipp) with mean 2 g.
    let mean = 2.0e-3;
    let curves: Vec<(String, Vec<f64>)> =
        [(60, "Δx = 2 mm"), (240, "Δx = 1 mm"), (900, "Δx = 0.5 mm")]
            .iter()
            .map(|&(n, l)| {
                let m = (0..n)
                    .map(|_| -mean * (1.2 - 0.2 * n as f64 / 900.0) * rng.next().ln())
                    .collect();
                (l.to_string(), m)
            })
            .collect();
    loglog_cumulative_mass(
        dir.join("cumulative_mass.png"),
        &ChartSpec::new(
            "Cumulative fragment-mass distribution",
            "fragment mass m (kg)",
            "number of fragments N(≥ m)",
        ),
        &curves,
        Some((mean, "Grady–Kipp expected mass (2 g)")),
    )?;

    let edges: Vec<f64> = (0..=15).map(|i| i as f64 * 0.8e-3).collect();
    let fine = &curves[2].1;
    let counts: Vec<f64> = edges
        .windows(2)
        .map(|w| fine.iter().filter(|m| **m >= w[0] && **m < w[1]).count() as f64)
        .collect();
    let expected: Vec<f64> = edges
        .windows(2)
        .map(|w| fine.len() as f64 * ((-w[0] / mean).exp() - (-w[1] / mean).exp()))
        .collect();
    histogram_with_expectation(
        dir.join("histogram.png"),
        &ChartSpec::new(
            "Fragment masses, Δx = 0.5 mm",
            "fragment mass m (kg)",
            "number of fragments",
        ),
        &edges,
        &counts,
        &expected,
    )?;

    let hs = [4.0, 2.0, 1.0, 0.5, 0.25];
    let errs: Vec<f64> = hs
        .iter()
        .map(|h: &f64| 3.0e-3 * h.powf(1.93) * (1.0 + 0.1 * (h * 7.0).sin()))
        .collect();
    convergence_plot(
        dir.join("convergence.png"),
        &ChartSpec::new(
            "Elastic wave: L2 error of velocity",
            "particle spacing Δx (mm)",
            "L2 velocity error (m/s)",
        ),
        &hs,
        &errs,
        Some(1.93),
    )?;

    let wp: Vec<(String, f64, f64)> = hs
        .iter()
        .zip(&errs)
        .map(|(h, e)| (format!("Δx = {h} mm"), 2.0 * (4.0 / h).powi(3), *e))
        .chain([(
            "Δx = 0.5 mm, CFL 0.1".to_string(),
            2.0 * 512.0 * 3.0,
            errs[3] * 0.8,
        )])
        .collect();
    work_precision(
        dir.join("work_precision.png"),
        &ChartSpec::new(
            "Work–precision, elastic wave",
            "wall-clock time (s)",
            "L2 velocity error (m/s)",
        ),
        &wp,
    )?;

    let mut report = Report::new("shatter V&V report — demo");
    report
        .provenance("commit", "0123abcd (demo)")
        .provenance("command", "shatter validate --all")
        .section("Fracture of a plate with a hole")
        .text("Synthetic data: <not> a simulation. Damage & velocity maps at t = 40 µs.")
        .image("Damage at t = 40 µs.", "damage.png")
        .image("Only damaged particles.", "damage_only.png")
        .image("Velocity component vₓ.", "velocity.png")
        .image("Pressure.", "pressure.png")
        .section("Fragments")
        .image(
            "Cumulative fragment-mass distribution.",
            "cumulative_mass.png",
        )
        .image("Histogram of fragment masses.", "histogram.png")
        .section("Convergence")
        .image("Convergence.", "convergence.png")
        .image("Work–precision.", "work_precision.png")
        .image("Velocity history.", "line.png")
        .check_table(
            "Checks",
            &[
                CheckRow {
                    case: "elastic_wave".into(),
                    name: "observed order".into(),
                    kind: "gate".into(),
                    value: 1.93,
                    reference: 2.0,
                    tolerance: 0.2,
                    passed: true,
                    note: String::new(),
                    reason: String::new(),
                },
                CheckRow {
                    case: "plate".into(),
                    name: "mean fragment mass (kg)".into(),
                    kind: "gate".into(),
                    value: 2.13e-3,
                    reference: 2.0e-3,
                    tolerance: 0.05,
                    passed: false,
                    note: String::new(),
                    reason: String::new(),
                },
            ],
        )
        .table(
            "Runs",
            &["Δx (mm)", "error (m/s)"],
            &hs.iter()
                .zip(&errs)
                .map(|(h, e)| vec![fmt_sig(*h, 4), fmt_sig(*e, 4)])
                .collect::<Vec<_>>(),
        );
    report.write(dir.join("index.html"))?;
    println!("wrote {}", dir.display());
    Ok(())
}
