//! `shatter`: SPH for breaking metals, with its verification and validation harness.

use clap::{Parser, Subcommand};
use shatter::analysis::check_run;
use shatter::report::write_report;
use shatter::runner::{RunOptions, run_case};
use shatter::suite::{catalogue, format_table, load_catalogue, resolve_case_path, run_suite};
use shatter_cases::load_case;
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
        /// No progress bar.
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
    match cli.command {
        None => quick_suite(),
        Some(Command::Report { runs, out }) => match write_report(&runs, &out) {
            Ok(r) => {
                println!(
                    "report: {} ({} checks passed, {} failed, {} figures)",
                    r.index.display(),
                    r.passed,
                    r.failed,
                    r.images.len()
                );
                for s in &r.skipped {
                    println!("  note: {s}");
                }
                if r.failed == 0 {
                    ExitCode::SUCCESS
                } else {
                    ExitCode::FAILURE
                }
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(2)
            }
        },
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
            let loaded = match load_case(&path, tier.as_deref(), &set) {
                Ok(c) => c,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(&loaded.spec.case.name));
            let outcome = match run_case(
                &loaded,
                &dir,
                &RunOptions {
                    progress: !quiet,
                    checkpoint_every_steps: checkpoint_every,
                    checkpoint_every_minutes: checkpoint_minutes,
                    resume,
                },
            ) {
                Ok(o) => o,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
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
                            "  {:<44} {:>12.5e} ref {:>12.5e} tol {:>9.2e}  {}",
                            c.name,
                            c.value,
                            c.reference,
                            c.tolerance,
                            if c.passed { "pass" } else { "FAIL" }
                        );
                    }
                    if outcome.failure.is_some() || checks.iter().any(|c| !c.passed) {
                        ExitCode::FAILURE
                    } else {
                        ExitCode::SUCCESS
                    }
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
    }
}

fn quick_suite() -> ExitCode {
    let cases = match load_catalogue("quick") {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let out = PathBuf::from("out/quick");
    let entries = run_suite(&cases, &out, true);
    let (table, passed, failed) = format_table(&entries);
    print!("{table}");
    println!(
        "quick suite: {passed} passed, {failed} failed ({})",
        out.display()
    );
    let dirs: Vec<PathBuf> = entries.iter().map(|e| e.dir.clone()).collect();
    let report_ok = match write_report(&dirs, &PathBuf::from("out/report")) {
        Ok(r) => {
            println!(
                "report: {} ({} checks passed, {} failed, {} figures)",
                r.index.display(),
                r.passed,
                r.failed,
                r.images.len()
            );
            true
        }
        Err(e) => {
            eprintln!("error: report not written: {e}");
            false
        }
    };
    if failed == 0 && report_ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
