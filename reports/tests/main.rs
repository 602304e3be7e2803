//! Integration tests: every plot writes a PNG of the requested size that is not
//! blank, bad input is an error (never a panic), and the HTML report contains
//! what it was given, escaped.

use std::path::PathBuf;

use shatter_reports::*;

fn out(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("shatter-reports-tests");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

/// Decodes the PNG, checks its size and returns the fraction of pixels that
/// differ from the (white) background.
fn inked_fraction(path: &PathBuf, size: (u32, u32)) -> f64 {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    assert_eq!(img.dimensions(), size, "{}", path.display());
    let inked = img.pixels().filter(|p| p.0 != [255, 255, 255]).count();
    inked as f64 / f64::from(size.0 * size.1)
}

fn assert_drawn(path: &PathBuf, size: (u32, u32), min_fraction: f64) {
    let f = inked_fraction(path, size);
    assert!(
        f > min_fraction,
        "{}: only {f:.4} of the pixels are drawn",
        path.display()
    );
}

fn plate() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let (mut xs, mut ys, mut vs) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..60 {
        for j in 0..30 {
            xs.push(i as f64 * 1e-3);
            ys.push(j as f64 * 1e-3);
            vs.push((i as f64 - 30.0) * (j as f64) * 0.1);
        }
    }
    (xs, ys, vs)
}

#[test]
fn field_map_renders_all_colormaps_and_masks() {
    let (xs, ys, vs) = plate();
    for (i, cmap) in [Colormap::Viridis, Colormap::Diverging, Colormap::Damage]
        .into_iter()
        .enumerate()
    {
        let mut spec = FieldMap::new("field", "v (m/s)");
        spec.colormap = cmap;
        spec.length_unit = LengthUnit::Millimetre;
        spec.size = (900, 600);
        let p = out(&format!("field_{i}.png"));
        render_field_map(&p, &spec, &xs, &ys, &vs, None).unwrap();
        // The plate covers a good part of the figure.
        assert_drawn(&p, (900, 600), 0.15);
    }
    let mask: Vec<bool> = vs.iter().map(|v| *v > 50.0).collect();
    let mut spec = FieldMap::new("only v > 50", "v (m/s)");
    spec.equal_aspect = false;
    spec.range = Some((0.0, 100.0));
    let p = out("field_masked.png");
    render_field_map(&p, &spec, &xs, &ys, &vs, Some(&mask)).unwrap();
    assert_drawn(&p, DEFAULT_SIZE, 0.02);
}

#[test]
fn field_map_bad_input_is_an_error() {
    let spec = FieldMap::new("t", "c");
    let p = out("field_bad.png");
    let e = render_field_map(&p, &spec, &[], &[], &[], None).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    assert!(e.to_string().contains("field_bad.png"), "{e}");
    assert!(!p.exists());
    let e = render_field_map(&p, &spec, &[0.0, 1.0], &[0.0], &[1.0, 2.0], None).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    let e = render_field_map(
        &p,
        &spec,
        &[0.0, 1.0],
        &[0.0, 1.0],
        &[1.0, 2.0],
        Some(&[false, false]),
    )
    .unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = render_field_map(&p, &spec, &[0.0], &[0.0], &[f64::NAN], None).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = render_field_map(out("field.svg"), &spec, &[0.0], &[0.0], &[1.0], None).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    // Degenerate but valid inputs render.
    render_field_map(&p, &spec, &[0.0], &[0.0], &[1.0], None).unwrap();
    render_field_map(&p, &spec, &[0.0, 1e-3, 2e-3], &[0.0; 3], &[1.0; 3], None).unwrap();
    assert_drawn(&p, DEFAULT_SIZE, 0.001);
}

#[test]
fn line_chart_linear_and_log() {
    let xs: Vec<f64> = (1..=50).map(f64::from).collect();
    let ys: Vec<f64> = xs.iter().map(|x| x * x).collect();
    let zs: Vec<f64> = xs.iter().map(|x| 100.0 * x).collect();
    let series = [
        Series::line("x²", &xs, &ys),
        Series::markers("100 x", &xs, &zs),
        Series::new("dashed", &xs, &zs, SeriesStyle::Dashed),
        Series::new("", &xs, &ys, SeriesStyle::LineMarkers),
    ];
    let p = out("line_lin.png");
    line_chart(
        &p,
        &ChartSpec::new("t", "x (m)", "y (m)").size(800, 600),
        &series,
    )
    .unwrap();
    assert_drawn(&p, (800, 600), 0.02);
    let p = out("line_log.png");
    let spec = ChartSpec::new("t", "x (m)", "y (m)").scales(Scale::Log, Scale::Log);
    line_chart(&p, &spec, &series).unwrap();
    assert_drawn(&p, DEFAULT_SIZE, 0.02);
    // Non-positive and non-finite points are skipped on log axes.
    let bad = [0.0, -1.0, f64::NAN, 3.0, 4.0];
    line_chart(&p, &spec, &[Series::line("s", &bad, &bad)]).unwrap();
}

#[test]
fn line_chart_bad_input_is_an_error() {
    let p = out("line_bad.png");
    let spec = ChartSpec::new("t", "x", "y");
    assert!(matches!(
        line_chart(&p, &spec, &[]),
        Err(ReportError::EmptyData { .. })
    ));
    let e = line_chart(&p, &spec, &[Series::line("a", &[], &[])]).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = line_chart(&p, &spec, &[Series::line("a", &[1.0], &[1.0, 2.0])]).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    let log = spec.clone().scales(Scale::Log, Scale::Linear);
    let e = line_chart(&p, &log, &[Series::line("a", &[-1.0, 0.0], &[1.0, 2.0])]).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = line_chart(
        &p,
        &spec.clone().x_range(2.0, 1.0),
        &[Series::line("a", &[1.0], &[1.0])],
    )
    .unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    let e = line_chart(
        &p,
        &spec.clone().size(10, 10),
        &[Series::line("a", &[1.0], &[1.0])],
    )
    .unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    // A single point is fine.
    line_chart(&p, &spec, &[Series::markers("a", &[1.0], &[1.0])]).unwrap();
}

#[test]
fn cumulative_mass_plot() {
    let a: Vec<f64> = (1..=200).map(|i| 1e-3 * f64::from(i).powf(-1.5)).collect();
    let b: Vec<f64> = (1..=50).map(|i| 2e-3 * f64::from(i).powf(-1.2)).collect();
    let spec = ChartSpec::new("fragments", "mass m (kg)", "N(≥ m)");
    let p = out("cumulative.png");
    loglog_cumulative_mass(
        &p,
        &spec,
        &[("fine", a.clone()), ("coarse", b)],
        Some((1e-4, "Grady–Kipp")),
    )
    .unwrap();
    assert_drawn(&p, DEFAULT_SIZE, 0.01);
    // Borrowed slices work too; no marker.
    loglog_cumulative_mass(&p, &spec, &[("fine", &a[..])], None).unwrap();

    let empty: [(&str, &[f64]); 0] = [];
    let e = loglog_cumulative_mass(&p, &spec, &empty, None).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = loglog_cumulative_mass(&p, &spec, &[("zeros", vec![0.0, -1.0])], None).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = loglog_cumulative_mass(&p, &spec, &[("a", &a[..])], Some((-1.0, "bad"))).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
}

#[test]
fn histogram_plot() {
    let edges: Vec<f64> = (0..=10).map(f64::from).collect();
    let counts: Vec<f64> = (0..10).map(|i| f64::from(10 - i) * 3.0).collect();
    let expected: Vec<f64> = (0..10)
        .map(|i| 30.0 * (-f64::from(i) / 4.0).exp())
        .collect();
    let spec = ChartSpec::new("h", "mass (g)", "count").size(1200, 900);
    let p = out("histogram.png");
    histogram_with_expectation(&p, &spec, &edges, &counts, &expected).unwrap();
    assert_drawn(&p, (1200, 900), 0.05);
    let logspec = spec.clone().scales(Scale::Linear, Scale::Log);
    let mut with_zero = counts.clone();
    with_zero[3] = 0.0;
    histogram_with_expectation(&p, &logspec, &edges, &with_zero, &[]).unwrap();

    let e = histogram_with_expectation(&p, &spec, &[0.0], &[], &[]).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = histogram_with_expectation(&p, &spec, &edges, &counts[..5], &[]).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    let e = histogram_with_expectation(&p, &spec, &edges, &counts, &expected[..3]).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    let mut unsorted = edges.clone();
    unsorted.swap(2, 3);
    let e = histogram_with_expectation(&p, &spec, &unsorted, &counts, &[]).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
}

#[test]
fn convergence_and_work_precision() {
    let hs = [0.4, 0.2, 0.1, 0.05];
    let errs: Vec<f64> = hs.iter().map(|h: &f64| 2.0 * h.powi(2)).collect();
    let spec = ChartSpec::new("conv", "h (mm)", "error (m/s)");
    let p = out("convergence.png");
    convergence_plot(&p, &spec, &hs, &errs, Some(2.0)).unwrap();
    assert_drawn(&p, DEFAULT_SIZE, 0.01);
    convergence_plot(&p, &spec, &hs, &errs, None).unwrap();
    convergence_plot(&p, &spec, &[0.1], &[0.01], Some(1.0)).unwrap();
    let e = convergence_plot(&p, &spec, &[], &[], Some(2.0)).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = convergence_plot(&p, &spec, &hs, &errs[..2], None).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");
    let e = convergence_plot(&p, &spec, &hs, &errs, Some(f64::NAN)).unwrap_err();
    assert!(matches!(e, ReportError::InvalidInput { .. }), "{e}");

    let pts = [
        ("h = 0.4", 1.0, 0.3),
        ("h = 0.2", 8.0, 0.08),
        ("h = 0.1", 64.0, 0.02),
    ];
    let p = out("work_precision.png");
    work_precision(
        &p,
        &ChartSpec::new("wp", "wall time (s)", "error (m/s)").size(700, 500),
        &pts,
    )
    .unwrap();
    assert_drawn(&p, (700, 500), 0.01);
    let none: [(&str, f64, f64); 0] = [];
    let e = work_precision(&p, &spec, &none).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
    let e = work_precision(&p, &spec, &[("zero time", 0.0, 1.0)]).unwrap_err();
    assert!(matches!(e, ReportError::EmptyData { .. }), "{e}");
}

#[test]
fn rendering_is_deterministic() {
    let xs = [1.0, 2.0, 3.0];
    let spec = ChartSpec::new("d", "x (s)", "y (m)");
    let (a, b) = (out("det_a.png"), out("det_b.png"));
    line_chart(&a, &spec, &[Series::line("s", &xs, &xs)]).unwrap();
    line_chart(&b, &spec, &[Series::line("s", &xs, &xs)]).unwrap();
    assert_eq!(std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
}

fn rows() -> Vec<CheckRow> {
    vec![
        CheckRow {
            case: "elastic_wave".into(),
            name: "wave speed (m/s)".into(),
            kind: "gate".into(),
            value: 5123.456,
            reference: 5100.0,
            tolerance: 0.01,
            passed: true,
            note: String::new(),
            reason: "measured 0.4 % <at> 100 nodes".into(),
        },
        CheckRow {
            case: "taylor_bar".into(),
            name: "L/L0 <final>".into(),
            kind: "gate".into(),
            value: 0.0000123456,
            reference: 0.0,
            tolerance: 1e-6,
            passed: false,
            note: String::new(),
            reason: String::new(),
        },
    ]
}

#[test]
fn html_report_contains_everything_escaped() {
    let mut r = Report::new("V&V <report>");
    r.provenance("commit", "abc123")
        .provenance("command", "shatter validate --case \"a<b\"")
        .section("Waves")
        .text("First paragraph with <b>markup</b> & ampersand.\n\nSecond paragraph.")
        .image("Velocity map", "velocity.png")
        .image("Damage <only>", "damage only.png")
        .check_table("Checks", &rows())
        .section("Runs")
        .table(
            "Runs",
            &["h (mm)", "note"],
            &[vec!["0.5", "x<y"], vec!["0.25", "ok"]],
        );
    let html = r.to_html();
    for path in ["velocity.png", "damage only.png"] {
        assert!(html.contains(&format!("src=\"{path}\"")), "{path}");
    }
    for row in rows() {
        assert!(html.contains(&row.case), "{}", row.case);
    }
    assert!(html.contains("wave speed (m/s)"));
    assert!(html.contains("L/L0 &lt;final&gt;"));
    assert!(html.contains("5123"), "4 significant digits of 5123.456");
    assert!(html.contains("1.235e-5"));
    assert!(html.contains("1 of 2 passed, 1 FAILED"));
    assert!(html.contains("<td class=\"reason\">measured 0.4 % &lt;at&gt; 100 nodes</td>"));
    assert!(!html.contains("<at>"));
    assert!(html.contains("V&amp;V &lt;report&gt;"));
    assert!(html.contains("&lt;b&gt;markup&lt;/b&gt; &amp; ampersand"));
    assert!(html.contains("a&lt;b"));
    assert!(html.contains("x&lt;y"));
    assert!(!html.contains("<b>markup"));
    assert!(!html.contains("<final>"));
    assert!(!html.contains("<report>"));
    assert!(!html.contains("<only>"));
    // No external resources.
    assert!(!html.contains("http://") && !html.contains("https://"));

    let p = out("report/index.html");
    r.write(&p).unwrap();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), html);
}

#[test]
fn fmt_sig_public() {
    assert_eq!(fmt_sig(0.0, 4), "0");
    assert_eq!(fmt_sig(1234.5678, 4), "1235");
    assert_eq!(fmt_sig(1.0e-9, 4), "1e-9");
    assert_eq!(fmt_sig(-3.0e12, 4), "-3e12");
}

/// The page opens on the verdict by kind, then the pass count, then the first
/// section's check tables (before the provenance and the contents); a table with a
/// gate has a Reason column, where a gate without a reason reads "none recorded", and
/// a table of bounds and reports alone has none.
#[test]
fn first_screen_is_verdict_then_checks_with_reasons() {
    let mut bound = rows()[0].clone();
    bound.kind = "bound".into();
    bound.reason = String::new();
    bound.name = "energy error".into();
    let mut r = Report::new("t");
    r.provenance("commit", "abc123")
        .section("Checks")
        .check_table("Gates", &rows())
        .check_table("Bounds", &[bound])
        .section("Runs")
        .text("later");
    let html = r.to_html();
    let at = |needle: &str| {
        html.find(needle)
            .unwrap_or_else(|| panic!("page lacks {needle:?}"))
    };
    assert!(html.contains("1 gates passed (1 failed), 1 bounds held, 0 figures reported"));
    assert!(at("gates passed") < at("All checks of this report: 2 of 3 passed"));
    assert!(at("All checks of this report") < at("<h3>Gates</h3>"));
    assert!(at("<h3>Gates</h3>") < at("<h3>Bounds</h3>"));
    assert!(
        at("<h3>Bounds</h3>") < at("abc123"),
        "checks before the provenance"
    );
    assert!(at("<h3>Bounds</h3>") < at("<h3>Contents</h3>"));
    assert!(at("<h3>Contents</h3>") < at("<p>later</p>"));
    assert_eq!(
        html.matches("Reason for the tolerance").count(),
        1,
        "only the gates' table"
    );
    assert!(html.contains("<td class=\"reason\">none recorded</td>"));
    // Section numbers still follow the contents' links.
    assert!(
        html.contains("<h2 id=\"sec-1\">Checks</h2>")
            && html.contains("<h2 id=\"sec-2\">Runs</h2>")
    );
}
