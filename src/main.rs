//! `shatter`: SPH for breaking metals, with its verification and validation harness.

use clap::{Parser, Subcommand};
use shatter::analysis::check_run;
use shatter::load::load_case;
use shatter::report::write_report;
use shatter::runner::{RunOptions, run_case};
use shatter::suite::{catalogue, format_table, load_catalogue, resolve_case_path, run_suite};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "shatter",
    version,
    about = "SPH for breaking metals, with its own verification and validation harness.\nWith no command: run the quick suite and print its checks."
)]
struct Cli {
    /// Worker threads (default: all cores). Results are identical at any count.
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// The nightly job: every case at its full tier (ladders rung by rung), then the
    /// report and the history table. Interrupted, it resumes on the next call:
    /// finished runs are not redone, a running one restarts from its checkpoint.
    Nightly {
        /// Output directory.
        #[arg(long, default_value = "out/nightly")]
        out: PathBuf,
        /// Only these cases (default: the whole catalogue).
        #[arg(long = "case")]
        cases: Vec<String>,
        /// Tier of every run (full by default; quick for a rehearsal).
        #[arg(long, default_value = "full")]
        tier: String,
        /// Checkpoint interval of each run (minutes).
        #[arg(long, default_value_t = 2.0)]
        checkpoint_minutes: f64,
        /// No progress bar (there is none either when stderr is not a terminal).
        #[arg(long)]
        quiet: bool,
    },
    /// Run a case's convergence ladder (its [ladder] rungs, at both sweep values) and
    /// write out/<case>/ladder.csv, e.g. `shatter ladder tensile-rod --tier full`.
    Ladder {
        case: String,
        /// quick or full.
        #[arg(long, default_value = "quick")]
        tier: String,
        /// Output directory (default out/ladder).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar (there is none either when stderr is not a terminal).
        #[arg(long)]
        quiet: bool,
    },
    /// Run one case (a name from `shatter list` or a path to a case file).
    Run {
        case: String,
        /// Override a case field by its dotted path, e.g. --set resolution.nx=200.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output directory (default out/<case>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Apply the case's tier overrides first (quick or full).
        #[arg(long)]
        tier: Option<String>,
        /// No progress bar (there is none either when stderr is not a terminal).
        #[arg(long)]
        quiet: bool,
        /// Write a checkpoint every N steps.
        #[arg(long, value_name = "N")]
        checkpoint_every: Option<u64>,
        /// Write a checkpoint every M minutes of wall time.
        #[arg(long, value_name = "M")]
        checkpoint_minutes: Option<f64>,
        /// Continue from the checkpoint in the output directory, if there is one.
        #[arg(long)]
        resume: bool,
    },
    /// Time the solver's step on a case: particle-steps/s per core, threads, neighbours
    /// and peak memory per particle, e.g. `shatter bench tensile_rod --set
    /// resolution.nx=400 --set resolution.ny=100`.
    Bench {
        case: String,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Apply the case's tier overrides first (quick or full).
        #[arg(long)]
        tier: Option<String>,
        /// Timed steps (after 5 untimed ones).
        #[arg(long, default_value_t = 50)]
        steps: u64,
    },
    /// List the case catalogue.
    List,
    /// Write an HTML report (index.html, PNGs beside it) of recorded runs.
    Report {
        /// Run directories (each with a summary.json), e.g. out/sod out/piston.
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// Output directory for index.html and its images.
        #[arg(long, default_value = "out/report")]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if n == 0 {
            eprintln!("error: --threads must be at least 1");
            return ExitCode::from(2);
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .expect("thread pool set once");
    }
    // The whole command runs on a worker of the pool: a parallel loop started from a
    // worker runs at once on it and the others steal its halves, where one started
    // from outside the pool is queued and the caller sleeps until it is done. A step
    // is some forty parallel loops, and the queueing and waking cost a 10,000-node
    // step a third of its time on two threads.
    rayon::scope(move |_| run(cli))
}

fn run(cli: Cli) -> ExitCode {
    match cli.command {
        None => quick_suite(),
        Some(Command::Report { runs, out }) => match write_report(&runs, &out) {
            Ok(r) => {
                println!("{}", report_line(&r));
                for s in &r.skipped {
                    println!("  note: {s}");
                }
                for s in &r.incomplete {
                    println!("  record incomplete: {s}");
                }
                checks_exit(r.failed == 0)
            }
            Err(e) => input_error(e),
        },
        Some(Command::Ladder {
            case,
            tier,
            out,
            quiet,
        }) => {
            // `tensile-rod` and `tensile_rod` both name cases/tensile_rod.toml.
            let path = if std::path::Path::new(&case).exists() {
                PathBuf::from(&case)
            } else {
                resolve_case_path(&case.replace('-', "_"))
            };
            let out = out.unwrap_or_else(|| PathBuf::from("out/ladder"));
            match shatter::ladder::run_ladder(&path, &tier, &out, !quiet) {
                Ok(rows) => {
                    print!("{}", shatter::ladder::format_rows(&rows));
                    let dirs: Vec<PathBuf> = rows.iter().map(|r| r.dir.clone()).collect();
                    print!("{}", shatter::report::extrapolation_text(&dirs));
                    let name = rows.first().map(|r| r.case.clone()).unwrap_or_default();
                    let dir = out.join(name);
                    println!(
                        "ladder table: {} (and ladder.parquet)",
                        dir.join("ladder.csv").display()
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => input_error(e),
            }
        }
        Some(Command::Bench {
            case,
            set,
            tier,
            steps,
        }) => {
            let path = resolve_case_path(&case);
            let Some(loaded) = load_or_report(&path, tier.as_deref(), &set) else {
                return ExitCode::from(2);
            };
            let result = match loaded.spec.case.dimension {
                1 => bench_case::<1>(&loaded, steps),
                2 => bench_case::<2>(&loaded, steps),
                3 => bench_case::<3>(&loaded, steps),
                d => Err(format!("no solver for dimension {d}")),
            };
            match result {
                Ok(line) => {
                    println!("{line}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        Some(Command::Nightly {
            out,
            cases,
            tier,
            checkpoint_minutes,
            quiet,
        }) => {
            let options = shatter::nightly::NightlyOptions {
                cases,
                tier,
                progress: !quiet,
                checkpoint_minutes,
            };
            match shatter::nightly::run_nightly(&out, &options) {
                Ok(n) => {
                    println!(
                        "nightly: {} runs ({} run now, {} done earlier): {} checks passed, {} failed",
                        n.run_dirs.len(),
                        n.ran,
                        n.skipped,
                        n.passed_checks,
                        n.failed_checks
                    );
                    println!(
                        "history: {} (and history.parquet)",
                        out.join("history.csv").display()
                    );
                    let history = out.join("history.csv");
                    match shatter::report::write_report_with_history(
                        &n.run_dirs,
                        &out.join("report"),
                        Some(&history),
                    ) {
                        Ok(r) => println!("report: {}", r.index.display()),
                        Err(e) => eprintln!("error: report not written: {e}"),
                    }
                    checks_exit(n.failed_checks == 0)
                }
                Err(e) => input_error(e),
            }
        }
        Some(Command::List) => {
            for path in catalogue() {
                match load_case(&path, None, &[]) {
                    Ok(c) => println!(
                        "{:<20} {}-D  {}\n{:<20}      verifies: {}",
                        c.spec.case.name,
                        c.spec.case.dimension,
                        c.spec.case.description,
                        "",
                        c.spec.case.verifies
                    ),
                    Err(e) => println!("{}", e),
                }
            }
            ExitCode::SUCCESS
        }
        Some(Command::Run {
            case,
            set,
            out,
            tier,
            quiet,
            checkpoint_every,
            checkpoint_minutes,
            resume,
        }) => {
            let path = resolve_case_path(&case);
            let Some(loaded) = load_or_report(&path, tier.as_deref(), &set) else {
                return ExitCode::from(2);
            };
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&loaded.spec.case.name));
            let outcome = match run_case(
                &loaded,
                &dir,
                &RunOptions {
                    progress: !quiet,
                    label: None,
                    checkpoint_every_steps: checkpoint_every,
                    checkpoint_every_minutes: checkpoint_minutes,
                    resume,
                },
            ) {
                Ok(o) => o,
                Err(e) => return input_error(e),
            };
            let s = &outcome.summary;
            println!(
                "{}: {} particles, {} steps in {:.2} s ({:.3e} particle-steps/s, {:.3e} per core on {} threads) -> {}",
                s.case,
                s.n_particles,
                s.steps,
                s.wall_seconds,
                s.particle_steps_per_second,
                s.particle_steps_per_second / s.threads as f64,
                s.threads,
                dir.display()
            );
            if let Some(f) = &outcome.failure {
                eprintln!("error: run stopped: {f}");
            }
            match check_run(&dir) {
                Ok(checks) => {
                    for c in &checks {
                        println!(
                            "  {:<44} {:<6} {:>12.5e} ref {:>12.5e} tol {:>9.2e}  {}",
                            c.name,
                            c.kind.label(),
                            c.value,
                            c.reference,
                            c.tolerance,
                            shatter::suite::verdict(c)
                        );
                        if !c.reason.is_empty() {
                            println!("    reason: {}", c.reason);
                        }
                    }
                    println!("  {}", shatter_validation::Tally::of_checks(&checks));
                    checks_exit(outcome.failure.is_none() && checks.iter().all(|c| c.passed))
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
    }
}

/// The case, or `None` after printing its one-line error (bad input exits 2).
fn load_or_report(
    path: &std::path::Path,
    tier: Option<&str>,
    set: &[String],
) -> Option<shatter_cases::LoadedCase> {
    load_case(path, tier, set)
        .map_err(|e| eprintln!("error: {e}"))
        .ok()
}

fn quick_suite() -> ExitCode {
    let cases = match load_catalogue("quick") {
        Ok(c) => c,
        Err(e) => return input_error(e),
    };
    let out = PathBuf::from("out/quick");
    let entries = run_suite(&cases, &out, true);
    let (table, passed, failed) = format_table(&entries);
    print!("{table}");
    println!(
        "quick suite: {passed} passed, {failed} failed: {} ({})",
        shatter::suite::tally(&entries),
        out.display()
    );
    let dirs: Vec<PathBuf> = entries.iter().map(|e| e.dir.clone()).collect();
    let report_ok = match write_report(&dirs, &PathBuf::from("out/report")) {
        Ok(r) => {
            println!("{}", report_line(&r));
            true
        }
        Err(e) => {
            eprintln!("error: report not written: {e}");
            false
        }
    };
    checks_exit(failed == 0 && report_ok)
}

/// The exit of a command that ends in checks: success when all `passed`, else 1.
fn checks_exit(passed: bool) -> ExitCode {
    if passed {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// Prints the error that stopped a command before its checks (bad input, an
/// unreadable record or folder) and exits 2.
fn input_error(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(2)
}

/// The line a written report is announced with: its page and its counts.
fn report_line(r: &shatter::report::ReportOutcome) -> String {
    format!(
        "report: {} ({} checks passed, {} failed, {} figures)",
        r.index.display(),
        r.passed,
        r.failed,
        r.images.len()
    )
}

/// Peak resident memory of this process (VmHWM), in bytes, where /proc has it.
fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// CPU time (user + system) of this process so far, in seconds, where /proc has it:
/// on a shared machine particle-steps per CPU-second is steadier than wall time.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// `shatter bench`: build the case, take 5 untimed steps, time `steps` more.
fn bench_case<const D: usize>(
    case: &shatter_cases::LoadedCase,
    steps: u64,
) -> Result<String, String> {
    let scene = shatter_cases::build_scene::<D>(case);
    let mut sim = shatter_solver::Simulation::new(scene).map_err(|e| e.to_string())?;
    for _ in 0..5 {
        sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
    }
    let n = sim.state.len();
    let start = std::time::Instant::now();
    let cpu_start = cpu_seconds();
    for _ in 0..steps {
        sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
    }
    let seconds = start.elapsed().as_secs_f64();
    let cpu = match (cpu_start, cpu_seconds()) {
        (Some(a), Some(b)) if b > a => format!(
            "; {:.3e} particle-steps per CPU-second",
            n as f64 * steps as f64 / (b - a)
        ),
        _ => String::new(),
    };
    let threads = rayon::current_num_threads();
    let rate = (n as f64 * steps as f64) / seconds;
    let memory = peak_memory_bytes()
        .map(|b| format!("{:.0} B", b as f64 / n as f64))
        .unwrap_or_else(|| "n/a".into());
    Ok(format!(
        "{}: {n} particles, {:.1} neighbours, {steps} steps in {seconds:.3} s: {rate:.3e} particle-steps/s, {:.3e} per core on {threads} threads; peak memory {memory} per particle{cpu}",
        case.spec.case.name,
        sim.mean_neighbours(),
        rate / threads as f64,
    ))
}
