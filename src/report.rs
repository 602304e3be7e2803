//! `shatter report`: one self-contained HTML page of recorded runs.
//!
//! [`write_report`] reads each run directory (summary.json, snapshots, history.csv,
//! fragments and flaws files), draws the plots the record supports as PNGs beside
//! `index.html`, and writes the page: every check of every run with its value,
//! reference, tolerance and note; a table of cost and outcome per run; the plots;
//! and the provenance (commit, date, machine, threads, case files). Plots are chosen
//! from what the record holds, so a record without e.g. damage simply has no damage
//! maps. Nothing is recomputed from the solver: only the validation crate's
//! references, from the record, as the acceptance checks build them.

use crate::runner::git_commit;
use crate::snapshot::read_recorded;
use shatter_cases::spec::{GeometryName, SeedingName};
use shatter_reports::{
    ChartSpec, CheckRow, Colormap, FieldMap, LegendPosition, LengthUnit, Report, ReportError,
    Scale, Series, SeriesStyle, convergence_plot, fmt_sig, histogram_with_expectation, line_chart,
    loglog_cumulative_mass, render_field_map, work_precision,
};
use shatter_validation::Outcome;
use shatter_validation::verification::{
    analyse_with, disk_fragments_with, piston_reference, rod_fragments, sod_reference_profile,
    tube_analysis_with,
};
use shatter_validation::{Check, RunSummary, Snapshot, read_summary};
use std::path::{Path, PathBuf};

/// Why no page could be written (a plot that cannot be drawn only adds a note).
#[derive(Debug, thiserror::Error)]
pub enum ReportBuildError {
    #[error("no run directories given")]
    NoRuns,
    #[error(transparent)]
    Write(#[from] ReportError),
}

/// What [`write_report`] wrote.
#[derive(Debug, Clone)]
pub struct ReportOutcome {
    /// The page.
    pub index: PathBuf,
    /// Every PNG linked from the page, in page order.
    pub images: Vec<Figure>,
    /// Checks that passed, over all runs.
    pub passed: usize,
    /// Checks that failed, over all runs (an unreadable run counts as one failure).
    pub failed: usize,
    /// Plots that were not drawn, with the reason (also stated on the page).
    pub skipped: Vec<String>,
    /// Runs whose record is incomplete: a file missing, cut short or failing its
    /// manifest checksum, named (each also a failing `run.record_intact` bound).
    pub incomplete: Vec<String>,
}

/// One PNG of the page.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Path inside the output folder.
    pub path: PathBuf,
    /// Size it was drawn at (width, height) in pixels.
    pub size: (u32, u32),
}

/// One run as the report sees it.
struct Run {
    dir: PathBuf,
    label: String,
    summary: Option<RunSummary>,
    checks: Vec<Check>,
    error: Option<String>,
    /// The record's first file that does not match its manifest, and how.
    damaged: Option<String>,
}

/// The checks of a run: those its summary recorded or, for a record never checked,
/// the acceptance checks computed now (not written back).
fn load_run(dir: &Path) -> (Option<RunSummary>, Vec<Check>, Option<String>) {
    let summary = match read_summary(dir) {
        Ok(s) => s,
        Err(e) => return (None, Vec::new(), Some(e.to_string())),
    };
    if !summary.checks.is_empty() {
        let checks = summary.checks.clone();
        return (Some(summary), checks, None);
    }
    match analyse_with(dir, &read_recorded) {
        Ok(c) => (Some(summary), c, None),
        Err(e) => (Some(summary), Vec::new(), Some(e.to_string())),
    }
}

/// Writes `out/index.html` and its PNGs for the runs recorded in `run_dirs`.
pub fn write_report(run_dirs: &[PathBuf], out: &Path) -> Result<ReportOutcome, ReportBuildError> {
    write_report_with_history(run_dirs, out, None)
}

/// As [`write_report`], with a section plotting every metric of a nightly history
/// table (`history.csv` or `history.parquet`: night, commit, run, metric, value) over
/// the nights; the Parquet table beside `history` is read when it exists.
pub fn write_report_with_history(
    run_dirs: &[PathBuf],
    out: &Path,
    history: Option<&Path>,
) -> Result<ReportOutcome, ReportBuildError> {
    if run_dirs.is_empty() {
        return Err(ReportBuildError::NoRuns);
    }
    std::fs::create_dir_all(out).map_err(|e| ReportError::Io {
        path: out.to_path_buf(),
        source: e,
    })?;
    let mut runs: Vec<Run> = Vec::new();
    for dir in run_dirs {
        let (summary, checks, error) = load_run(dir);
        let damaged = summary
            .as_ref()
            .and_then(|s| shatter_validation::verify_record(dir, s).err())
            .map(|e| e.to_string());
        let base = summary.as_ref().map_or_else(
            || {
                dir.file_name()
                    .map_or("run".to_string(), |n| n.to_string_lossy().to_string())
            },
            |s| s.label(),
        );
        let base = sanitize(&base);
        let mut label = base.clone();
        let mut k = 2;
        while runs.iter().any(|r| r.label == label) {
            label = format!("{base}-{k}");
            k += 1;
        }
        runs.push(Run {
            dir: dir.clone(),
            label,
            summary,
            checks,
            error,
            damaged,
        });
    }

    let mut rows: Vec<CheckRow> = Vec::new();
    for r in &runs {
        if let Some(d) = &r.damaged {
            rows.push(CheckRow {
                case: r.label.clone(),
                name: "run.record_intact".into(),
                kind: "bound".into(),
                value: 0.0,
                reference: 1.0,
                tolerance: 0.0,
                passed: false,
                note: format!("the record is incomplete: {d}"),
                reason: String::new(),
            });
        }
        if let Some(e) = &r.error {
            rows.push(CheckRow {
                case: r.label.clone(),
                name: "run.record_checked".into(),
                kind: "bound".into(),
                value: f64::NAN,
                reference: 1.0,
                tolerance: 0.0,
                passed: false,
                note: e.clone(),
                reason: String::new(),
            });
        }
        for c in &r.checks {
            rows.push(CheckRow {
                case: r.label.clone(),
                name: c.name.clone(),
                kind: c.kind.label().into(),
                value: c.value,
                reference: c.reference,
                tolerance: c.tolerance,
                passed: c.passed,
                note: c.note.clone(),
                reason: c.reason.clone(),
            });
        }
    }
    let passed = rows.iter().filter(|r| r.passed).count();
    let failed = rows.len() - passed;

    let mut page = Report::new("shatter: verification and validation report");
    provenance(&mut page, &runs);

    page.section("Checks");
    page.text(
        "Every acceptance check of every run, computed from the run's record against the \
         reference named in its note, in three tables: gates compare with an analytic or \
         experimental reference and say why their tolerance is what it is (the case \
         file's [validation] table has the same reason beside the key); bounds are \
         stability, conservation and sanity limits; reports are figures shown without a \
         verdict. Conventions: a check with a non-zero tolerance passes when \
         |value − reference| is within it (relative to |reference| for positions, \
         periods and fragment lengths, absolute for counts; see each note); a check with \
         tolerance 0 has its limit in the reference column (≤ for errors, ≥ for p-values \
         and spacings). SI units unless the note says otherwise.",
    );
    for (title, kind) in [
        ("Gates", "gate"),
        ("Bounds", "bound"),
        ("Reports", "report"),
    ] {
        let of_kind: Vec<CheckRow> = rows.iter().filter(|r| r.kind == kind).cloned().collect();
        if !of_kind.is_empty() {
            page.check_table(title, &of_kind);
        }
    }
    page.table(
        "Cost and outcome of each run",
        &[
            "run",
            "dim",
            "particles",
            "steps",
            "wall time (s)",
            "particle-steps/s",
            "per core",
            "threads",
            "|energy error|",
            "outcome",
        ],
        &runs.iter().map(run_row).collect::<Vec<_>>(),
    );

    let mut ctx = Ctx {
        out: out.to_path_buf(),
        images: Vec::new(),
        skipped: Vec::new(),
        headlines: Vec::new(),
    };
    stability_table(&mut page, &runs);
    if let Some(h) = history {
        history_section(&mut page, &mut ctx, h);
    }
    fragment_size_section(&mut page, &mut ctx, &runs);
    convergence_sections(&mut page, &mut ctx, &runs);
    for run in &runs {
        run_section(&mut page, &mut ctx, run);
    }
    if !ctx.headlines.is_empty() {
        ctx.headlines.sort_by_key(|h| h.0);
        let figures = ctx
            .headlines
            .drain(..)
            .map(|(_, caption, file, section)| (caption, file, section))
            .collect();
        page.lead_with(
            "Headline results",
            "The project's headline claims as this report's runs show them, each figure \
             linked to the section that gives its numbers: fragment size against resolution \
             beside Grady–Kipp, the expanding tube's probes over the experiment, the Taylor \
             rods against Johnson & Cook, and error against CPU time. Provenance, the check \
             tables (gates, bounds, reports, each gate with the reason for its tolerance) \
             and every run follow.",
            figures,
        );
    }
    let index = out.join("index.html");
    page.write(&index)?;
    Ok(ReportOutcome {
        index,
        images: ctx.images,
        passed,
        failed,
        skipped: ctx.skipped,
        incomplete: runs
            .iter()
            .filter_map(|r| r.damaged.as_ref().map(|d| format!("{}: {d}", r.label)))
            .collect(),
    })
}

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

fn energy_error(s: &RunSummary) -> Option<f64> {
    Some(s.energy.relative_error)
}

fn run_row(r: &Run) -> Vec<String> {
    let Some(s) = &r.summary else {
        let mut row = vec![r.label.clone()];
        row.extend(std::iter::repeat_n("–".to_string(), 8));
        row.push(format!(
            "unreadable: {}",
            r.error.clone().unwrap_or_default()
        ));
        return row;
    };
    let per_core = s.particle_steps_per_second_per_core;
    let outcome = match s.outcome {
        Outcome::Failed => format!(
            "failed: {}",
            s.error
                .as_deref()
                .unwrap_or("stopped by the stability monitor")
        ),
        Outcome::Completed => "completed".into(),
    };
    vec![
        r.label.clone(),
        format!("{}", s.dimension),
        format!("{}", s.n_particles),
        format!("{}", s.steps),
        fmt_sig(s.wall_seconds, 3),
        fmt_sig(s.particle_steps_per_second, 3),
        fmt_sig(per_core, 3),
        format!("{}", s.threads),
        energy_error(s).map_or("–".into(), |e| fmt_sig(e.abs(), 2)),
        outcome,
    ]
}

// ---------------------------------------------------------------- provenance

fn provenance(page: &mut Report, runs: &[Run]) {
    page.provenance(
        "report code commit",
        git_commit().unwrap_or_else(|| "unknown (not a git checkout)".into()),
    );
    let mut commits: Vec<String> = runs
        .iter()
        .filter_map(|r| r.summary.as_ref())
        .map(|s| s.git_commit.clone().unwrap_or_else(|| "unknown".into()))
        .collect();
    commits.dedup();
    let run_commits = if commits.len() <= 1 {
        commits
            .first()
            .map_or("–".to_string(), |c| format!("{c} (all runs)"))
    } else {
        runs.iter()
            .filter_map(|r| {
                r.summary.as_ref().map(|s| {
                    format!(
                        "{}: {}",
                        r.label,
                        s.git_commit.as_deref().unwrap_or("unknown")
                    )
                })
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    page.provenance("commit of the runs", run_commits);
    page.provenance("date (report written)", utc_now());
    page.provenance("machine", uname());
    page.provenance("processor", cpu());
    let threads: Vec<String> = runs
        .iter()
        .filter_map(|r| {
            r.summary
                .as_ref()
                .map(|s| format!("{}: {}", r.label, s.threads))
        })
        .collect();
    page.provenance("worker threads per run", threads.join("; "));
    for r in runs {
        if let Some(s) = &r.summary {
            page.provenance(
                format!("case file, {}", r.label),
                format!(
                    "{} (as run, after tier and --set: {})",
                    s.case_file,
                    r.dir.join("case.toml").display()
                ),
            );
        }
    }
    page.provenance(
        "run directories",
        runs.iter()
            .map(|r| r.dir.display().to_string())
            .collect::<Vec<_>>()
            .join("; "),
    );
    page.provenance(
        "command",
        std::env::args().collect::<Vec<_>>().join(" ").to_string(),
    );
}

fn read_trim(p: &str) -> Option<String> {
    std::fs::read_to_string(p)
        .ok()
        .map(|s| s.trim().to_string())
}

/// `uname -a`-like: kernel name, host, release, version, machine.
pub fn uname() -> String {
    let parts = [
        read_trim("/proc/sys/kernel/ostype").unwrap_or_else(|| std::env::consts::OS.into()),
        read_trim("/proc/sys/kernel/hostname").unwrap_or_default(),
        read_trim("/proc/sys/kernel/osrelease").unwrap_or_default(),
        read_trim("/proc/sys/kernel/version").unwrap_or_default(),
        std::env::consts::ARCH.to_string(),
    ];
    parts
        .iter()
        .filter(|p| !p.is_empty())
        .cloned()
        .collect::<Vec<_>>()
        .join(" ")
}

/// Processor model (from /proc/cpuinfo) and core count.
pub fn cpu() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = info
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, m)| m.trim().to_string())
        .unwrap_or_else(|| "unknown model".into());
    let listed = info.lines().filter(|l| l.starts_with("processor")).count();
    let available = std::thread::available_parallelism().map_or(0, |n| n.get());
    let cores = if listed > 0 { listed } else { available };
    format!("{model}, {cores} logical cores ({available} available to this process)")
}

/// The current UTC date and time, ISO 8601.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86400), secs.rem_euclid(86400));
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

// ---------------------------------------------------------------- units

/// Unit of time for a run ending at `t_end`: (symbol, factor from seconds).
fn time_unit(t_end: f64) -> (&'static str, f64) {
    if t_end <= 2e-3 {
        ("µs", 1e6)
    } else if t_end <= 2.0 {
        ("ms", 1e3)
    } else {
        ("s", 1.0)
    }
}

/// Unit of length for a body of largest extent `extent` (m).
fn length_unit(extent: f64) -> LengthUnit {
    if extent < 0.05 {
        LengthUnit::Millimetre
    } else if extent < 0.5 {
        LengthUnit::Centimetre
    } else {
        LengthUnit::Metre
    }
}

/// Unit of a stress or pressure of magnitude up to `max_abs` (Pa).
/// One field map of a snapshot: file-name key, colour-bar label, the values, the
/// colour map, the fixed colour range if any, and the caption.
type MapEntry = (
    String,
    String,
    Vec<f64>,
    Colormap,
    Option<(f64, f64)>,
    String,
);

/// The von Mises map of the equivalent stresses `vm` (Pa), in the unit that suits
/// them; `formula` says how σ_eq was formed from the record's columns.
fn von_mises_map(vm: &[f64], formula: &str) -> MapEntry {
    let (u, f) = stress_unit(max_abs(vm));
    (
        "von_mises".into(),
        format!("von Mises stress σ_eq ({u})"),
        scaled(vm, f),
        Colormap::Viridis,
        None,
        format!("von Mises equivalent of the deviatoric stress, {formula}"),
    )
}

fn stress_unit(max_abs: f64) -> (&'static str, f64) {
    if max_abs >= 1e9 {
        ("GPa", 1e-9)
    } else if max_abs >= 1e6 {
        ("MPa", 1e-6)
    } else if max_abs >= 1e3 {
        ("kPa", 1e-3)
    } else {
        ("Pa", 1.0)
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter()
        .filter(|x| x.is_finite())
        .fold(0.0f64, |m, x| m.max(x.abs()))
}

fn range(v: &[f64]) -> (f64, f64) {
    v.iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        })
}

fn is_constant(v: &[f64]) -> bool {
    let (a, b) = range(v);
    !(b - a > 1e-12 * a.abs().max(b.abs()).max(f64::MIN_POSITIVE))
}

fn scaled(v: &[f64], k: f64) -> Vec<f64> {
    v.iter().map(|x| x * k).collect()
}

fn fmt_time(t: f64, unit: (&str, f64)) -> String {
    format!("t = {} {}", fmt_sig(t * unit.1, 4), unit.0)
}

// ---------------------------------------------------------------- sections

struct Ctx {
    out: PathBuf,
    images: Vec<Figure>,
    skipped: Vec<String>,
    /// The first figure drawn for each headline claim (its rank in
    /// [`headline_rank`]): caption, file, the section it was drawn in.
    headlines: Vec<(usize, String, String, Option<String>)>,
}

/// The headline claims of the project, in the order the report leads with them, and
/// the figure file that shows each: fragment size against resolution beside
/// Grady-Kipp, the expanding tube's probes over the experiment, the Taylor rods
/// against Johnson & Cook (the length over a ladder, or one rod's outline), and error
/// against CPU time.
fn headline_rank(file: &str) -> Option<usize> {
    if file.ends_with("_fragment_size_against_resolution.png") {
        Some(0)
    } else if file.ends_with("_visar_experiment.png") {
        Some(1)
    } else if file.starts_with("taylor")
        && (file.contains("final_length") || file.ends_with("_outline_against_johnson_cook.png"))
    {
        Some(2)
    } else if file.ends_with("_work_precision.png") {
        Some(3)
    } else {
        None
    }
}

impl Ctx {
    /// Adds the figure drawn by `draw` into `file`, or a note saying why it is missing.
    fn figure(
        &mut self,
        page: &mut Report,
        size: (u32, u32),
        file: String,
        caption: String,
        draw: impl FnOnce(&Path) -> Result<(), ReportError>,
    ) {
        let path = self.out.join(&file);
        match draw(&path) {
            Ok(()) => {
                if let Some(rank) = headline_rank(&file) {
                    if !self.headlines.iter().any(|h| h.0 == rank) {
                        let section = page.last_section().map(String::from);
                        self.headlines
                            .push((rank, caption.clone(), file.clone(), section));
                    }
                }
                page.image(caption, file);
                self.images.push(Figure { path, size });
            }
            Err(e) => {
                let msg = format!("{file} not drawn: {e}");
                page.text(format!("(Figure not drawn: {e}.)"));
                self.skipped.push(msg);
            }
        }
    }

    fn note_skip(&mut self, page: &mut Report, text: String) {
        page.text(text.clone());
        self.skipped.push(text);
    }
}

fn run_section(page: &mut Report, ctx: &mut Ctx, run: &Run) {
    page.section(format!("Run {}", run.label));
    let Some(s) = &run.summary else {
        page.text(format!(
            "{}: no readable record ({}).",
            run.dir.display(),
            run.error.clone().unwrap_or_default()
        ));
        return;
    };
    let info = &s.case_spec.case;
    page.text(format!(
        "{}. Verifies: {}.",
        info.description, info.verifies
    ));
    if let Some(d) = &run.damaged {
        page.text(format!(
            "The record is incomplete: {d}. The run's verdict is a failing bound \
             (run.record_intact); its figures are drawn from what still reads."
        ));
    }
    if let Some(e) = &run.error {
        page.text(format!("The checks could not be computed: {e}."));
    }
    page.table(
        "Parameters",
        &["quantity", "value"],
        &parameter_rows(run, s),
    );

    let t_end = s.end_time;
    let tu = time_unit(t_end);
    let last = s.snapshots.last().cloned();
    match &last {
        Some(snap_ref) => match read_recorded(&run.dir, snap_ref) {
            Ok(snap) => {
                if s.dimension == 1 {
                    profiles_1d(page, ctx, run, s, &snap, snap_ref.time, tu);
                } else {
                    field_maps_2d(page, ctx, run, s, &snap, snap_ref.time, tu);
                }
            }
            Err(e) => ctx.note_skip(page, format!("Snapshot {} unreadable: {e}", snap_ref.file)),
        },
        None => ctx.note_skip(page, format!("{}: the record has no snapshot.", run.label)),
    }
    histories(page, ctx, run, s, tu);
    match s.validation_kind() {
        Some("flyer_plate") => visar_overlay(page, ctx, run, tu),
        Some("expanding_tube") => tube_visar_overlay(page, ctx, run),
        Some("taylor_anvil") if s.dimension == 2 => taylor_outline(page, ctx, run, s),
        _ => {}
    }
    fragments(page, ctx, run, s, tu);
    flaws(page, ctx, run, s);
}

fn parameter_rows(run: &Run, s: &RunSummary) -> Vec<Vec<String>> {
    let mut rows: Vec<Vec<String>> = Vec::new();
    let mut put = |k: &str, v: String| rows.push(vec![k.to_string(), v]);
    put("case", s.case.clone());
    put("dimension", format!("{}-D", s.dimension));
    put("particles", s.n_particles.to_string());
    put("particle spacing Δx (m)", fmt_sig(s.spacing, 4));
    put("h / Δx", fmt_sig(s.case_spec.numerics.h_over_spacing, 3));
    put("mean neighbours", fmt_sig(s.mean_neighbours, 3));
    put("end time (s)", fmt_sig(s.end_time, 4));
    put("time reached (s)", fmt_sig(s.time_reached, 4));
    put("time steps", s.steps.to_string());
    put("initial time step (s)", fmt_sig(s.initial_dt, 3));
    put(
        "physics packages",
        s.packages
            .iter()
            .filter_map(|p| serde_json::to_value(p).ok()?.as_str().map(str::to_string))
            .collect::<Vec<_>>()
            .join(", "),
    );
    put(
        "materials",
        s.materials
            .iter()
            .map(|(k, v)| {
                if v.source.is_empty() {
                    k.clone()
                } else {
                    format!("{k} ({})", v.source)
                }
            })
            .collect::<Vec<_>>()
            .join("; "),
    );
    let e = &s.energy;
    let unit = energy_unit(s.dimension);
    put(
        &format!("energy E(0), E(end), boundary work ({unit})"),
        format!(
            "{}, {}, {}",
            fmt_sig(e.initial_total, 6),
            fmt_sig(e.final_total, 6),
            fmt_sig(e.boundary_work, 6)
        ),
    );
    put("wall time (s)", fmt_sig(s.wall_seconds, 3));
    put("case file", s.case_file.clone());
    put("record", run.dir.display().to_string());
    rows
}

fn energy_unit(dim: u32) -> &'static str {
    match dim {
        1 => "J/m²",
        2 => "J/m",
        _ => "J",
    }
}

/// Mass per particle's unit: per unit area (1-D), per unit depth (plane 2-D), kg
/// (3-D and axisymmetric rings).
fn mass_unit_of(s: &RunSummary) -> &'static str {
    if s.case_spec.case.geometry == GeometryName::Axisymmetric {
        "kg"
    } else {
        mass_unit(s.dimension)
    }
}

fn mass_unit(dim: u32) -> &'static str {
    match dim {
        1 => "kg/m²",
        2 => "kg/m",
        _ => "kg",
    }
}

/// The analytic reference profile of a 1-D run, if its kind has one: for each of
/// rho, p, vx, sxx the values on `grid` (NaN where the reference has no material).
struct Reference1d {
    label: String,
    /// Part of the domain worth showing (m), when the rest is undisturbed.
    view: Option<(f64, f64)>,
    fields: Vec<(&'static str, Vec<f64>)>,
}

fn reference_1d(run: &Run, s: &RunSummary, grid: &[f64]) -> Option<Result<Reference1d, String>> {
    let kind = s.validation_kind()?;
    match kind {
        "sod" => Some(
            sod_reference_profile(&run.dir, grid)
                .map(|(_, states)| Reference1d {
                    label: "exact Riemann solution (Toro 2009)".into(),
                    view: None,
                    fields: vec![
                        ("rho", states.iter().map(|g| g.rho).collect()),
                        ("p", states.iter().map(|g| g.p).collect()),
                        ("vx", states.iter().map(|g| g.u).collect()),
                    ],
                })
                .map_err(|e| e.to_string()),
        ),
        "piston" => Some(
            piston_reference(&run.dir)
                .map(|(t, sol)| {
                    let states: Vec<_> = grid.iter().map(|&x| sol.sample(x, t)).collect();
                    let f = |g: fn(&shatter_validation::PistonState) -> f64| {
                        states
                            .iter()
                            .map(|st| st.as_ref().map_or(f64::NAN, g))
                            .collect::<Vec<f64>>()
                    };
                    Reference1d {
                        label: "Rankine–Hugoniot (elastic precursor + plastic shock)".into(),
                        // The bar ahead of 1.5 × the precursor position is at rest.
                        view: Some((
                            grid[0],
                            grid[grid.len() - 1].min(1.5 * sol.front_positions(t).0),
                        )),
                        fields: vec![
                            ("rho", f(|s| s.rho)),
                            ("p", f(|s| s.p)),
                            ("vx", f(|s| s.u)),
                            ("sxx", f(|s| s.sxx)),
                        ],
                    }
                })
                .map_err(|e| e.to_string()),
        ),
        _ => None,
    }
}

fn profiles_1d(
    page: &mut Report,
    ctx: &mut Ctx,
    run: &Run,
    s: &RunSummary,
    snap: &Snapshot,
    t: f64,
    tu: (&str, f64),
) {
    let Some(x_unsorted) = snap.column("x") else {
        ctx.note_skip(page, format!("{}: snapshot has no x column.", run.label));
        return;
    };
    // Rows are in particle-id order (bodies one after another); lines need x order.
    let mut order: Vec<usize> = (0..x_unsorted.len()).collect();
    order.sort_by(|&a, &b| x_unsorted[a].total_cmp(&x_unsorted[b]));
    let sorted = |c: &[f64]| order.iter().map(|&i| c[i]).collect::<Vec<f64>>();
    let x = &sorted(x_unsorted)[..];
    let (x0, x1) = range(x);
    let n_grid = 4001;
    let grid: Vec<f64> = (0..n_grid)
        .map(|i| x0 + (x1 - x0) * i as f64 / (n_grid - 1) as f64)
        .collect();
    let reference = match reference_1d(run, s, &grid) {
        Some(Ok(r)) => Some(r),
        Some(Err(e)) => {
            ctx.note_skip(
                page,
                format!("{}: reference profile unavailable: {e}", run.label),
            );
            None
        }
        None => None,
    };
    let view = reference.as_ref().and_then(|r| r.view).unwrap_or((x0, x1));
    let lu = length_unit(view.1 - view.0);
    let k = lu.per_metre();
    let xs = scaled(x, k);
    let grid_scaled = scaled(&grid, k);
    page.text(format!(
        "Profiles at the last snapshot, {} ({} particles){}.",
        fmt_time(t, tu),
        x.len(),
        reference.as_ref().map_or(String::new(), |r| format!(
            "; dashed: the {}, computed from the record's own case and materials",
            r.label
        ))
    ));
    let fields: [(&str, &str, &str); 4] = [
        ("rho", "density", "ρ"),
        ("p", "pressure", "p"),
        ("vx", "velocity", "vₓ"),
        ("sxx", "deviatoric stress", "Sₓₓ"),
    ];
    for (col, name, sym) in fields {
        let Some(v) = snap.column(col).map(sorted) else {
            continue;
        };
        let v = &v[..];
        let reference_values = reference
            .as_ref()
            .and_then(|r| r.fields.iter().find(|(c, _)| *c == col));
        let (unit, factor) = match col {
            "rho" => ("kg/m³", 1.0),
            "vx" => ("m/s", 1.0),
            _ => stress_unit(max_abs(v).max(reference_values.map_or(0.0, |(_, r)| max_abs(r)))),
        };
        let vs = scaled(v, factor);
        let rs = reference_values.map(|(_, r)| scaled(r, factor));
        let mut series = vec![Series::new(
            format!("SPH, {} particles", x.len()),
            &xs,
            &vs,
            if x.len() <= 400 {
                SeriesStyle::LineMarkers
            } else {
                SeriesStyle::Line
            },
        )];
        if let (Some(r), Some(rv)) = (&reference, &rs) {
            series.push(Series::new(
                r.label.clone(),
                &grid_scaled,
                rv,
                SeriesStyle::Dashed,
            ));
        }
        let mut spec = ChartSpec::new(
            format!("{}: {name} at {}", run.label, fmt_time(t, tu)),
            format!("position x ({})", lu.symbol()),
            format!("{name} {sym} ({unit})"),
        )
        .size(1000, 620);
        if let Some(r) = reference.as_ref().and_then(|r| r.view) {
            spec = spec.x_range(r.0 * k, r.1 * k);
        }
        ctx.figure(
            page,
            spec.size,
            format!("{}_profile_{col}.png", run.label),
            format!(
                "{}: {name} {sym} against position at {}{}.",
                run.label,
                fmt_time(t, tu),
                if rs.is_some() {
                    " (solid: SPH; dashed: reference)"
                } else {
                    ""
                }
            ),
            |p| line_chart(p, &spec, &series),
        );
    }
}

fn field_maps_2d(
    page: &mut Report,
    ctx: &mut Ctx,
    run: &Run,
    s: &RunSummary,
    snap: &Snapshot,
    t: f64,
    tu: (&str, f64),
) {
    let (Some(x), Some(y)) = (snap.column("x"), snap.column("y")) else {
        ctx.note_skip(
            page,
            format!("{}: snapshot has no x, y columns.", run.label),
        );
        return;
    };
    let (rx, ry) = (range(x), range(y));
    let (ex, ey) = (rx.1 - rx.0, ry.1 - ry.0);
    let lu = length_unit(ex.max(ey));
    // Equal aspect: size the figure to the body so the map fills it.
    let aspect = if ex > 0.0 { ey / ex } else { 1.0 };
    // A slender body at equal aspect would be a thin strip with a squashed colour
    // bar: below 1:5 the vertical axis is stretched (and the caption says so).
    let slender = aspect < 0.2;
    let height = if slender {
        460
    } else {
        (170.0 + 700.0 * aspect).clamp(380.0, 900.0) as u32
    };
    let width = if aspect > 1.2 { 800 } else { 1000 };
    // Squares 6 % larger than the initial spacing, so that a stretched lattice does
    // not show rounding gaps between columns; an open crack is wider than that.
    let spacing = Some(1.06 * s.spacing);
    let not_to_scale = if slender {
        " Vertical axis stretched (not to scale)."
    } else {
        ""
    };
    page.text(format!(
        "Particle maps at the last snapshot, {} ({} particles; each drawn as a square of the \
         initial spacing){}.",
        fmt_time(t, tu),
        x.len(),
        if s.dimension == 3 {
            "; a 3-D run is projected onto the x-y plane, the nodes at every z overlaid"
        } else {
            ""
        }
    ));
    let base = |title: String, bar: String| {
        let mut f = FieldMap::new(title, bar);
        f.length_unit = lu;
        f.size = (width, height);
        f.particle_spacing = spacing;
        f.equal_aspect = !slender;
        f
    };
    let mut maps: Vec<MapEntry> = Vec::new();
    if let Some(rho) = snap.column("rho") {
        maps.push((
            "rho".into(),
            "density ρ (kg/m³)".into(),
            rho.to_vec(),
            Colormap::Viridis,
            None,
            "density".into(),
        ));
    }
    if let Some(p) = snap.column("p") {
        let (u, f) = stress_unit(max_abs(p));
        maps.push((
            "p".into(),
            format!("pressure p ({u})"),
            scaled(p, f),
            Colormap::Diverging,
            None,
            "pressure".into(),
        ));
    }
    for (col, sym) in [("vx", "vₓ"), ("vy", "vᵧ"), ("vz", "v_z")] {
        if let Some(v) = snap.column(col) {
            maps.push((
                col.into(),
                format!("velocity {sym} (m/s)"),
                v.to_vec(),
                Colormap::Diverging,
                None,
                format!("velocity component {sym}"),
            ));
        }
    }
    if let (Some(sxx), Some(syy), Some(szz), Some(sxy), Some(sxz), Some(syz)) = (
        snap.column("sxx"),
        snap.column("syy"),
        snap.column("szz"),
        snap.column("sxy"),
        snap.column("sxz"),
        snap.column("syz"),
    ) {
        // 3-D: the full deviatoric stress; von Mises σ_eq = √(3/2 S:S).
        let vm: Vec<f64> = (0..sxx.len())
            .map(|i| {
                let diagonal = sxx[i].powi(2) + syy[i].powi(2) + szz[i].powi(2);
                let shear = sxy[i].powi(2) + sxz[i].powi(2) + syz[i].powi(2);
                (1.5 * (diagonal + 2.0 * shear)).sqrt()
            })
            .collect();
        maps.push(von_mises_map(&vm, "√(3/2 S:S)"));
    } else if let (Some(sxx), Some(syy), Some(sxy)) =
        (snap.column("sxx"), snap.column("syy"), snap.column("sxy"))
    {
        // Plane strain: S_zz = -(S_xx + S_yy); von Mises σ_eq = √(3/2 S:S).
        let vm: Vec<f64> = (0..sxx.len())
            .map(|i| {
                let szz = -(sxx[i] + syy[i]);
                (1.5 * (sxx[i].powi(2) + syy[i].powi(2) + szz.powi(2) + 2.0 * sxy[i].powi(2)))
                    .sqrt()
            })
            .collect();
        maps.push(von_mises_map(&vm, "√(3/2 S:S) with S_zz = −(S_xx + S_yy)"));
    }
    if let Some(ep) = snap.column("plastic_strain") {
        maps.push((
            "plastic_strain".into(),
            "plastic strain εₚ (–)".into(),
            ep.to_vec(),
            Colormap::Viridis,
            None,
            "equivalent plastic strain".into(),
        ));
    }
    let damage = snap.column("damage");
    if let Some(d) = damage {
        maps.push((
            "damage".into(),
            "damage D (–)".into(),
            d.to_vec(),
            Colormap::Damage,
            Some((0.0, 1.0)),
            "tensile damage (0 intact, 1 failed)".into(),
        ));
    }
    for (col, bar, values, cmap, fixed, what) in maps {
        if is_constant(&values) {
            let v = values.first().copied().unwrap_or(f64::NAN);
            page.text(format!(
                "{what} is uniform ({}) at {}; no map drawn.",
                fmt_sig(v, 4),
                fmt_time(t, tu)
            ));
            continue;
        }
        let title = match col.as_str() {
            "von_mises" => "von Mises stress".to_string(),
            _ => what.clone(),
        };
        let mut spec = base(
            format!("{}: {title} at {}", run.label, fmt_time(t, tu)),
            bar,
        );
        spec.colormap = cmap;
        spec.range = fixed;
        ctx.figure(
            page,
            spec.size,
            format!("{}_map_{col}.png", run.label),
            format!("{}: {what}, {}.{not_to_scale}", run.label, fmt_time(t, tu)),
            |p| render_field_map(p, &spec, x, y, &values, None),
        );
    }
    // Intact material only: the fragments, coloured by their axial velocity.
    if let (Some(d), Some(vx)) = (damage, snap.column("vx")) {
        let threshold = shatter_solver::fragments::DEFAULT_DAMAGE_THRESHOLD;
        if d.iter().any(|&v| v > 0.0) && !d.iter().any(|&v| v >= threshold) {
            page.text(format!(
                "{}: no particle has reached damage D ≥ {threshold}; the map of intact \
                 material would equal the vₓ map, so it is not drawn.",
                run.label
            ));
        }
        if d.iter().any(|&v| v >= threshold) {
            let mask: Vec<bool> = d.iter().map(|&v| v < threshold).collect();
            let intact = mask.iter().filter(|m| **m).count();
            // The disk, as in the talk: radial velocity and damage of the intact
            // material; elsewhere the axial velocity.
            let disk = s.validation_kind() == Some("tensile_disk");
            let radial: Vec<f64>;
            let fields: Vec<(&str, &str, &[f64], Colormap)> = if disk {
                let vy = snap.column("vy").unwrap_or(vx);
                radial = (0..x.len())
                    .map(|i| {
                        let r = x[i].hypot(y[i]);
                        if r > 0.0 {
                            (vx[i] * x[i] + vy[i] * y[i]) / r
                        } else {
                            0.0
                        }
                    })
                    .collect();
                vec![
                    (
                        "intact",
                        "radial velocity v_r (m/s)",
                        &radial[..],
                        Colormap::Diverging,
                    ),
                    ("intact_damage", "damage D", d, Colormap::Viridis),
                ]
            } else {
                vec![("intact", "velocity vₓ (m/s)", vx, Colormap::Diverging)]
            };
            for (name, what, values, cmap) in fields {
                let mut spec = base(
                    format!(
                        "{}: intact material (D < {threshold}) at {}",
                        run.label,
                        fmt_time(t, tu)
                    ),
                    what.into(),
                );
                spec.colormap = cmap;
                ctx.figure(
                    page,
                    spec.size,
                    format!("{}_map_{name}.png", run.label),
                    format!(
                        "{}: only the particles with damage D < {threshold} ({intact} of {}), \
                         coloured by {what}; gaps are the cracks, each connected patch a \
                         fragment, {}.{not_to_scale}",
                        run.label,
                        d.len(),
                        fmt_time(t, tu)
                    ),
                    |p| render_field_map(p, &spec, x, y, values, Some(&mask)),
                );
            }
        }
    }
}

fn histories(page: &mut Report, ctx: &mut Ctx, run: &Run, s: &RunSummary, tu: (&str, f64)) {
    let file = s.history.as_str();
    let h = match shatter_validation::read_time_series_csv(run.dir.join(file)) {
        Ok(h) => h,
        Err(e) => {
            ctx.note_skip(page, format!("{}: no time history: {e}", run.label));
            return;
        }
    };
    let Some(time) = h.column("time") else { return };
    let ts = scaled(time, tu.1);
    let x_label = format!("time t ({})", tu.0);
    let eu = energy_unit(s.dimension);
    let e0 = Some(s.energy.initial_total);
    let cols = ["kinetic", "internal", "boundary_work", "total"];
    if cols.iter().all(|c| h.column(c).is_some()) {
        let kin = h.column("kinetic").unwrap();
        let int = h.column("internal").unwrap();
        let work = h.column("boundary_work").unwrap();
        let tot = h.column("total").unwrap();
        let budget: Vec<f64> = work.iter().map(|w| e0.unwrap_or(tot[0]) + w).collect();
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
    if let Some(err) = h.column("energy_error") {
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
    if let Some(dt) = h.column("dt") {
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
    let base_cols = shatter_validation::record::HISTORY_COLUMNS;
    let probes: Vec<(String, &[f64])> = h
        .columns
        .iter()
        .filter(|c| !base_cols.contains(&c.as_str()))
        .filter_map(|c| {
            let (probe, comp) = c.rsplit_once('_')?;
            let sym = match comp {
                "vx" => "vₓ",
                "vy" => "vᵧ",
                "vz" => "v_z",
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

/// A flyer plate's free-surface trace over the idealised two-wave trace, with the VISAR
/// trace metric in the caption.
/// The expanding tube's probes against the experiment's traces, the simulated times
/// moved by each probe's best shift (the experiments' time origin is arbitrary).
fn tube_visar_overlay(page: &mut Report, ctx: &mut Ctx, run: &Run) {
    let Ok(t) = tube_analysis_with(&run.dir, &read_recorded) else {
        return;
    };
    let mut owned: Vec<(String, Vec<f64>, Vec<f64>)> = Vec::new();
    let mut notes = Vec::new();
    for p in &t.probes {
        let Ok(sim) =
            shatter_validation::read_time_series_csv(run.dir.join(format!("visar_{}.csv", p.name)))
        else {
            continue;
        };
        let (Some(st), Some(sv)) = (sim.column("time"), sim.column("velocity")) else {
            continue;
        };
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
fn taylor_outline(page: &mut Report, ctx: &mut Ctx, run: &Run, s: &RunSummary) {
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
    let (Some(r), Some(z)) = (snap.column("x"), snap.column("y")) else {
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

fn visar_overlay(page: &mut Report, ctx: &mut Ctx, run: &Run, tu: (&str, f64)) {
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

fn fragments(page: &mut Report, ctx: &mut Ctx, run: &Run, s: &RunSummary, tu: (&str, f64)) {
    let mut curves: Vec<(String, Vec<f64>)> = Vec::new();
    for (i, snap) in s.snapshots.iter().enumerate() {
        let path = run.dir.join(format!("fragments_{i:03}.csv"));
        if !path.exists() {
            continue;
        }
        match shatter_validation::read_time_series_csv(&path) {
            Ok(t) => {
                if let Some(m) = t.column("mass") {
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
                .and_then(|snap| snap.column("mass").map(|m| m.iter().sum::<f64>()));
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
fn crack_direction_map(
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
        first.column("x"),
        first.column("y"),
        first.column("id"),
        last.column("id"),
        last.column("damage"),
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

/// `bins` logarithmic bins spanning [lo, hi] (0 < lo < hi), widened by 1e-9 at each
/// end so the extremes fall inside: their bins + 1 edges.
fn log_bin_edges(lo: f64, hi: f64, bins: usize) -> Vec<f64> {
    let (a, b) = (lo * (1.0 - 1e-9), hi * (1.0 + 1e-9));
    (0..=bins)
        .map(|i| a * (b / a).powf(i as f64 / bins as f64))
        .collect()
}

/// How many of `values` fall in each bin of `edges` (the outermost bins take what
/// lies beyond them).
fn bin_counts(values: &[f64], edges: &[f64]) -> Vec<f64> {
    let bins = edges.len() - 1;
    let mut counts = vec![0.0; bins];
    for &t in values {
        let i = edges.partition_point(|e| *e <= t).saturating_sub(1);
        counts[i.min(bins - 1)] += 1.0;
    }
    counts
}

fn flaws(page: &mut Report, ctx: &mut Ctx, run: &Run, s: &RunSummary) {
    let Some(file) = &s.flaws else {
        return;
    };
    let table = match shatter_validation::read_time_series_csv(run.dir.join(file)) {
        Ok(t) => t,
        Err(e) => {
            ctx.note_skip(page, format!("{}: {e}", run.label));
            return;
        }
    };
    let (Some(node), Some(thresholds)) = (table.column("node"), table.column("threshold")) else {
        ctx.note_skip(
            page,
            format!("{}: flaws file lacks node/threshold columns", run.label),
        );
        return;
    };
    let damage = s.case_spec.damage.as_ref();
    let k = damage.map(|d| d.weibull_k);
    let m = damage.map(|d| d.weibull_m);
    let volume = s.flaw_volume;
    if let (Some(k), Some(m), Some(v)) = (k, m, volume) {
        let (lo, hi) = range(thresholds);
        if lo > 0.0 && hi > lo {
            let edges = log_bin_edges(lo, hi, 24);
            let counts = bin_counts(thresholds, &edges);
            let law = |e: f64| k * v * e.powf(m);
            let expected: Vec<f64> = edges
                .windows(2)
                .enumerate()
                .map(|(i, w)| law(w[1]) - if i == 0 { 0.0 } else { law(w[0]) })
                .collect();
            let spec = ChartSpec::new(
                format!("{}: Weibull flaw activation thresholds", run.label),
                "activation threshold strain ε (–)",
                "flaws per bin",
            )
            .scales(Scale::Log, Scale::Log)
            .size(1000, 620);
            ctx.figure(
                page,
                spec.size,
                format!("{}_weibull_thresholds.png", run.label),
                format!(
                    "{}: histogram of the {} flaw thresholds (log bins) against the Weibull count \
                     law N(ε) = k V ε^m with k = {} m⁻³, m = {}, V = {} (the flaw volume \
                     recorded by the run): expected per bin N(ε_b) − N(ε_a).",
                    run.label,
                    thresholds.len(),
                    fmt_sig(k, 3),
                    fmt_sig(m, 3),
                    fmt_sig(v, 4)
                ),
                |p| histogram_with_expectation(p, &spec, &edges, &counts, &expected),
            );
        }
    }
    failed_node_thresholds(page, ctx, run, s, node, thresholds);
    let n_nodes = s.n_particles as usize;
    if n_nodes == 0 || thresholds.len() < n_nodes {
        return;
    }
    let mut per_node = vec![0usize; n_nodes];
    for &i in node {
        if let Some(c) = per_node.get_mut(i as usize) {
            *c += 1;
        }
    }
    let max_count = per_node.iter().copied().max().unwrap_or(0);
    let mut observed = vec![0.0; max_count + 1];
    for &c in &per_node {
        observed[c] += 1.0;
    }
    // Node-local seeding gives every node exactly flaws_per_node flaws; the Benz-Asphaug
    // sequence a zero-truncated Poisson count.
    let node_local = s
        .case_spec
        .damage
        .as_ref()
        .is_some_and(|d| d.seeding == SeedingName::NodeLocal);
    let mut expected = if node_local {
        let mut e = vec![0.0; max_count + 1];
        e[max_count] = n_nodes as f64;
        e
    } else {
        shatter_validation::flaws_per_node_expected(n_nodes, thresholds.len())
    };
    let len = observed.len().max(expected.len()).max(2);
    observed.resize(len, 0.0);
    expected.resize(len, 0.0);
    // Drop the far tail where fewer than 0.1 nodes are expected and none observed.
    let last = (1..len)
        .rev()
        .find(|&c| observed[c] > 0.0 || expected[c] >= 0.1)
        .unwrap_or(1);
    let len = (last + 2).min(len).max(2);
    observed.truncate(len);
    expected.truncate(len);
    // Counts c = 1, 2, …: one bin per count, centred on it (no node holds 0 flaws).
    let edges: Vec<f64> = (1..=len).map(|c| c as f64 - 0.5).collect();
    let spec = ChartSpec::new(
        format!("{}: flaws per node", run.label),
        "flaws held by a node c",
        "number of nodes",
    )
    .scales(Scale::Linear, Scale::Log)
    .size(1000, 620);
    let (obs, exp) = (observed[1..].to_vec(), expected[1..].to_vec());
    ctx.figure(
        page,
        spec.size,
        format!("{}_weibull_per_node.png", run.label),
        if node_local {
            format!(
                "{}: how many of the {n_nodes} nodes hold c flaws ({} flaws in all): node-local \
                 seeding draws exactly {max_count} per node from the node's own volume.",
                run.label,
                thresholds.len()
            )
        } else {
            format!(
                "{}: how many of the {n_nodes} nodes hold c flaws ({} flaws in all), against \
                 random assignment stopped when every node holds one (zero-truncated Poisson, \
                 weibull::flaws_per_node_expected).",
                run.label,
                thresholds.len()
            )
        },
        |p| histogram_with_expectation(p, &spec, &edges, &obs, &exp),
    );
}

/// The weakest flaw of each node that failed (D = 1 in the last snapshot) against
/// the weakest flaws of all flawed nodes, in log bins: damage grown from the flaws
/// fails the weak nodes first, so the failed nodes' histogram leans to the low
/// strains; failure blind to the flaws would follow the scaled histogram of all
/// nodes (the expectation drawn). The check `weibull.failed_nodes_weak_fraction`
/// gates the same data by the median.
fn failed_node_thresholds(
    page: &mut Report,
    ctx: &mut Ctx,
    run: &Run,
    s: &RunSummary,
    node: &[f64],
    thresholds: &[f64],
) {
    let weakest = shatter_validation::weibull::weakest_flaw_per_node(node, thresholds);
    let Some(last) = s.snapshots.last() else {
        return;
    };
    let Ok(snap) = read_recorded(&run.dir, last) else {
        return;
    };
    let (Some(ids), Some(damage)) = (snap.column("id"), snap.column("damage")) else {
        return;
    };
    let failed = shatter_validation::weibull::weakest_flaws_of_failed(ids, damage, &weakest);
    let all: Vec<f64> = weakest.values().copied().collect();
    let (lo, hi) = range(&all);
    if failed.is_empty() || lo <= 0.0 || hi <= lo {
        return;
    }
    let edges = log_bin_edges(lo, hi, 20);
    let observed = bin_counts(&failed, &edges);
    let scale = failed.len() as f64 / all.len() as f64;
    let expected: Vec<f64> = bin_counts(&all, &edges).iter().map(|c| c * scale).collect();
    let spec = ChartSpec::new(
        format!("{}: weakest flaw of the failed nodes", run.label),
        "weakest activation threshold of a node ε (–)",
        "failed nodes per bin",
    )
    .scales(Scale::Log, Scale::Log)
    .size(1000, 620);
    ctx.figure(
        page,
        spec.size,
        format!("{}_failed_node_thresholds.png", run.label),
        format!(
            "{}: the weakest flaw of each of the {} nodes failed at the end (bars) against \
             the weakest flaws of all {} flawed nodes scaled to that number (what failure \
             blind to the flaws would give, the line): the failed nodes' excess at low \
             strains is the flaws at work.",
            run.label,
            failed.len(),
            all.len()
        ),
        |p| histogram_with_expectation(p, &spec, &edges, &observed, &expected),
    );
}

// ------------------------------------------------------- stability, ladders

/// One row per run: how the stability monitor saw it.
fn stability_table(page: &mut Report, runs: &[Run]) {
    let rows: Vec<Vec<String>> = runs
        .iter()
        .filter_map(|r| {
            let s = r.summary.as_ref()?;
            let m = &s.monitor;
            let spacing = s.spacing;
            let min_pair = shatter_validation::read_time_series_csv(r.dir.join("history.csv"))
                .ok()
                .and_then(|h| {
                    h.column("min_pair_distance")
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

/// The error measure of a check for convergence plots: the relative deviation from
/// its reference, or the value itself for an error bounded from above.
fn check_error(c: &Check) -> Option<f64> {
    if c.tolerance > 0.0 && c.reference != 0.0 {
        Some(((c.value - c.reference) / c.reference).abs())
    } else if c.name.ends_with("error") {
        Some(c.value.abs())
    } else {
        None
    }
}

/// The sweep value of a ladder run (e.g. `v0=190` for the Taylor rod's speed), and its
/// seed where the ladder runs several: empty for a case without either. The runs of one
/// case at two sweep values are two problems, each with its own convergence; each seed
/// is its own ladder (the fragment-size section gives their statistics).
fn sweep_label(s: &RunSummary) -> String {
    let ladder = s.case_spec.ladder.as_ref();
    let keys = [
        ladder
            .and_then(|l| l.sweep.as_ref())
            .map(|w| w.key.as_str()),
        ladder
            .and_then(|l| l.seeds.as_ref())
            .map(|w| w.key.as_str()),
    ];
    let mut parts = Vec::new();
    for key in keys.into_iter().flatten() {
        if let Some(v) = s.case_value(key) {
            parts.push(format!("{}={v}", key.rsplit('.').next().unwrap_or(key)));
        }
    }
    parts.join(" ")
}

/// The tensile rod's mean fragment length over seeds against the particle spacing, one
/// series per speed, as a multiple of the Grady-Kipp size, with the standard error of
/// each rung's mean and the acceptance band of tests/fragmentation.rs. Drawn when the
/// runs hold the rod at two spacings or two seeds at least (a ladder).
fn fragment_size_section(page: &mut Report, ctx: &mut Ctx, runs: &[Run]) {
    // (v0, spacing) -> L/L_GK of each seed.
    let mut groups: Vec<((f64, f64), Vec<f64>)> = Vec::new();
    for r in runs {
        let Some(s) = r.summary.as_ref() else {
            continue;
        };
        if s.case != "tensile_rod" {
            continue;
        }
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

/// Runs of one case at one sweep value, at two or more spacings.
struct ConvergenceGroup<'a> {
    title: String,
    file_stem: String,
    runs: Vec<&'a Run>,
}

fn convergence_groups(runs: &[Run]) -> Vec<ConvergenceGroup<'_>> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in runs {
        if let Some(s) = &r.summary {
            let key = (s.case.clone(), sweep_label(s));
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
    }
    keys.into_iter()
        .filter_map(|(case, sweep)| {
            let group: Vec<&Run> = runs
                .iter()
                .filter(|r| {
                    r.summary
                        .as_ref()
                        .is_some_and(|s| s.case == case && sweep_label(s) == sweep)
                })
                .collect();
            let mut spacings: Vec<f64> = group
                .iter()
                .filter_map(|r| Some(r.summary.as_ref()?.spacing))
                .collect();
            spacings.sort_by(f64::total_cmp);
            spacings.dedup();
            (spacings.len() >= 2).then(|| ConvergenceGroup {
                title: if sweep.is_empty() {
                    case.clone()
                } else {
                    format!("{case} ({sweep})")
                },
                file_stem: if sweep.is_empty() {
                    sanitize(&case)
                } else {
                    format!("{}_{}", sanitize(&case), sanitize(&sweep))
                },
                runs: group,
            })
        })
        .collect()
}

/// One row of the zero-spacing table: a check with a reference, extrapolated from the
/// three finest spacings of a group (Richardson, `richardson_extrapolation`), or the
/// reason it could not be.
fn extrapolation_row(group: &ConvergenceGroup, name: &str) -> Option<Vec<String>> {
    let mut pts: Vec<(f64, f64, f64)> = group
        .runs
        .iter()
        .filter_map(|r| {
            let c = r.checks.iter().find(|c| c.name == name)?;
            let h = r.summary.as_ref()?.spacing;
            (c.value.is_finite()).then_some((h, c.value, c.reference))
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts.dedup_by(|a, b| a.0 == b.0);
    if pts.len() < 3 {
        return None;
    }
    let finest = &pts[..3];
    // Counts (breaks, flaws) have no smooth limit in h.
    if finest.iter().all(|p| p.1.fract() == 0.0) {
        return None;
    }
    let reference = finest[0].2;
    let values = finest
        .iter()
        .rev()
        .map(|p| fmt_sig(p.1, 4))
        .collect::<Vec<_>>()
        .join(" / ");
    let (limit, order, deviation) = match shatter_validation::richardson_extrapolation(
        [finest[0].0, finest[1].0, finest[2].0],
        [finest[0].1, finest[1].1, finest[2].1],
    ) {
        Some((limit, order)) => (
            fmt_sig(limit, 4),
            fmt_sig(order, 2),
            format!("{:+.1} %", 100.0 * (limit - reference) / reference),
        ),
        None => ("none (no asymptotic range)".into(), "—".into(), "—".into()),
    };
    let finest_deviation = format!("{:+.1} %", 100.0 * (finest[0].1 - reference) / reference);
    Some(vec![
        group.title.clone(),
        name.to_string(),
        finest
            .iter()
            .rev()
            .map(|p| fmt_sig(p.0, 3))
            .collect::<Vec<_>>()
            .join(" / "),
        values,
        fmt_sig(reference, 4),
        finest_deviation,
        limit,
        order,
        deviation,
    ])
}

/// The zero-spacing extrapolation of the recorded runs in `run_dirs` (a ladder's
/// rungs), as aligned text for the terminal: one line per case, sweep value and
/// referenced check with three or more spacings. Empty when there is none.
pub fn extrapolation_text(run_dirs: &[PathBuf]) -> String {
    let runs: Vec<Run> = run_dirs
        .iter()
        .map(|dir| {
            let (summary, checks, error) = load_run(dir);
            Run {
                dir: dir.clone(),
                label: dir.display().to_string(),
                summary,
                checks,
                error,
                damaged: None,
            }
        })
        .collect();
    let mut out = String::new();
    for row in convergence_groups(&runs)
        .iter()
        .flat_map(extrapolation_rows)
    {
        if out.is_empty() {
            out.push_str("extrapolated to zero spacing (Richardson, three finest rungs):\n");
        }
        out.push_str(&format!(
            "  {} {}: {} -> limit {} (order {}), reference {}: finest {}, limit {}\n",
            row[0], row[1], row[3], row[6], row[7], row[4], row[5], row[8]
        ));
    }
    out
}

/// The zero-spacing rows of every check of `group` that has a reference.
fn extrapolation_rows(group: &ConvergenceGroup) -> Vec<Vec<String>> {
    group.runs[0]
        .checks
        .iter()
        .filter(|c| c.tolerance > 0.0 && c.reference != 0.0)
        .filter_map(|c| extrapolation_row(group, &c.name))
        .collect()
}

/// For each case (and sweep value) run at two or more resolutions: every error-like
/// check against the spacing (log-log, with the observed order) and against the wall
/// time; with three or more, each check with a reference extrapolated to zero spacing.
fn convergence_sections(page: &mut Report, ctx: &mut Ctx, runs: &[Run]) {
    let groups = convergence_groups(runs);
    if groups.is_empty() {
        return;
    }
    page.section("Convergence and cost");
    page.text(
        "Cases run at several resolutions, each sweep value (e.g. an impact speed) on its \
         own: each error-like check (its relative deviation from the reference, or the error \
         itself) against the particle spacing, with the least-squares observed order, and \
         against the run's wall time.",
    );
    let extrapolated: Vec<Vec<String>> = groups.iter().flat_map(extrapolation_rows).collect();
    if !extrapolated.is_empty() {
        page.text(
            "Extrapolated to zero spacing: each check with a reference, from its three finest \
             spacings, by Richardson's f(h) = f∞ + C h^q through the three points (Roache \
             1998, §5.4). The deviation of f∞ from the reference is the model's, free of the \
             discretisation's; the finest run's deviation beside it is what the discretisation \
             adds. No limit is given where the differences do not shrink with h; counts (breaks, \
             flaws) are left out.",
        );
        page.table(
            "Checks extrapolated to zero spacing",
            &[
                "case",
                "check",
                "spacings Δx (m), coarse to fine",
                "values",
                "reference",
                "finest vs reference",
                "limit f∞",
                "order q",
                "limit vs reference",
            ],
            &extrapolated,
        );
    }
    for group in &groups {
        let title = &group.title;
        let names: Vec<String> = group.runs[0]
            .checks
            .iter()
            .filter(|c| check_error(c).is_some())
            .map(|c| c.name.clone())
            .collect();
        for name in names {
            let mut pts: Vec<(f64, f64, f64, String)> = group
                .runs
                .iter()
                .filter_map(|r| {
                    let s = r.summary.as_ref()?;
                    let e = check_error(r.checks.iter().find(|c| c.name == name)?)?;
                    Some((s.spacing, e, s.wall_seconds, r.label.clone()))
                })
                .filter(|p| p.1 > 0.0 && p.1.is_finite())
                .collect();
            if pts.len() < 2 {
                continue;
            }
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let hs: Vec<f64> = pts.iter().map(|p| p.0).collect();
            let es: Vec<f64> = pts.iter().map(|p| p.1).collect();
            let order = shatter_validation::observed_order(&hs, &es);
            let file = format!("{}_{}_convergence.png", group.file_stem, sanitize(&name));
            let spec = ChartSpec::new(
                format!("{title}: {name}"),
                "particle spacing Δx (m)",
                "error",
            );
            ctx.figure(
                page,
                shatter_reports::DEFAULT_SIZE,
                file,
                format!(
                    "{title}: {name} against resolution; observed order {}",
                    fmt_sig(order, 3)
                ),
                |p| convergence_plot(p, &spec, &hs, &es, order.is_finite().then_some(order)),
            );
            let points: Vec<(String, f64, f64)> =
                pts.iter().map(|p| (p.3.clone(), p.2, p.1)).collect();
            let file = format!("{}_{}_work_precision.png", group.file_stem, sanitize(&name));
            let spec = ChartSpec::new(
                format!("{title}: {name}, cost against error"),
                "wall time (s)",
                "error",
            );
            ctx.figure(
                page,
                shatter_reports::DEFAULT_SIZE,
                file,
                format!("{title}: {name} against wall time (work-precision), one marker per run"),
                |p| work_precision(p, &spec, &points),
            );
        }
    }
}

/// Days since 1970 of a `YYYY-MM-DD` night (civil-from-days inverse, Hinnant).
fn day_number(night: &str) -> Option<f64> {
    let mut it = night.split('-').map(|p| p.parse::<i64>().ok());
    let (y, m, d) = (it.next()??, it.next()??, it.next()??);
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let doy = (153 * (m + if m > 2 { -3 } else { 9 }) + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    Some((era * 146_097 + doe - 719_468) as f64)
}

/// Every metric of the nightly history over the nights, one line per run. The table
/// is `history.parquet` beside `path` when it reads, else `history.csv`.
fn history_section(page: &mut Report, ctx: &mut Ctx, path: &Path) {
    let Some((source, history)) = crate::nightly::read_history(path) else {
        return;
    };
    let rows: Vec<(f64, String, String, f64)> = history
        .into_iter()
        .filter_map(|r| Some((day_number(&r.night)?, r.run, r.metric, r.value)))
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A Taylor-like run: final length f(h) at spacing h and impact speed v0.
    fn run(v0: f64, h: f64, length: f64) -> Run {
        let mut summary = RunSummary::example();
        summary.case = "taylor_anvil".into();
        summary.dimension = 2;
        summary.spacing = h;
        summary.case_spec.loading = Some(shatter_cases::spec::LoadingSpec::Uniform {
            v0,
            direction: vec![0.0, -1.0],
        });
        summary.case_spec.ladder = Some(
            toml::from_str(
                "keys = [\"resolution.nx\"]\nquick = []\nfull = []\n\
                 sweep = { key = \"loading.v0\", values = [] }\n",
            )
            .unwrap(),
        );
        Run {
            dir: PathBuf::new(),
            label: format!("{h}_v0={v0}"),
            summary: Some(summary),
            checks: vec![Check {
                name: "taylor.final_length".into(),
                kind: shatter_validation::CheckKind::Gate,
                value: length,
                reference: 16.21e-3,
                tolerance: 0.05,
                passed: false,
                note: String::new(),
                reason: String::new(),
            }],
            error: None,
            damaged: None,
        }
    }

    /// Each sweep value converges on its own, and the zero-spacing limit of a quantity
    /// that follows f∞ + C h^q exactly is f∞ with order q, whatever the other speed's
    /// rungs hold.
    #[test]
    fn sweep_values_are_extrapolated_separately_to_their_own_limits() {
        let f = |limit: f64, h: f64| limit + 3.0 * h.powf(0.7);
        let hs = [3.175e-4, 1.5875e-4, 7.9375e-5, 3.96875e-5];
        let mut runs = Vec::new();
        for h in hs {
            runs.push(run(190.0, h, f(16.95e-3, h)));
            runs.push(run(130.0, h, 2.0 * f(10.0e-3, h)));
        }
        let groups = convergence_groups(&runs);
        let titles: Vec<&str> = groups.iter().map(|g| g.title.as_str()).collect();
        assert_eq!(
            titles,
            ["taylor_anvil (v0=190.0)", "taylor_anvil (v0=130.0)"]
        );
        assert!(groups.iter().all(|g| g.runs.len() == 4));
        let row = extrapolation_row(&groups[0], "taylor.final_length").unwrap();
        // The three finest of the four spacings.
        assert_eq!(row[2], "1.59e-4 / 7.94e-5 / 3.97e-5");
        assert_eq!(row[6], "0.01695");
        assert_eq!(row[7], "0.7");
        assert_eq!(row[8], format!("{:+.1} %", 100.0 * (16.95 / 16.21 - 1.0)));
        let other = extrapolation_row(&groups[1], "taylor.final_length").unwrap();
        assert_eq!(other[6], "0.02");
        // No asymptotic range, no limit.
        let mut wobbly = vec![run(190.0, hs[0], 0.018), run(190.0, hs[1], 0.017)];
        wobbly.push(run(190.0, hs[2], 0.0175));
        let row = extrapolation_row(&convergence_groups(&wobbly)[0], "taylor.final_length");
        assert_eq!(row.unwrap()[6], "none (no asymptotic range)");
        // A count is not extrapolated.
        let counts: Vec<Run> = [(hs[0], 3.0), (hs[1], 2.0), (hs[2], 2.0)]
            .into_iter()
            .map(|(h, n)| run(190.0, h, n))
            .collect();
        assert!(
            extrapolation_row(&convergence_groups(&counts)[0], "taylor.final_length").is_none()
        );
    }
}
