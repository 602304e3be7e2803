//! The page's overview: provenance (commit, machine, time, case files) and the cost and outcome of each run.

use super::run::Run;
use crate::provenance::cpu;
use crate::provenance::git_commit;
use crate::provenance::uname;
use crate::provenance::utc_now;
use shatter_reports::{Report, fmt_sig};
use shatter_validation::Outcome;

pub(super) fn provenance(page: &mut Report, runs: &[Run]) {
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

pub(super) fn run_row(r: &Run) -> Vec<String> {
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
        fmt_sig(s.energy.relative_error.abs(), 2),
        outcome,
    ]
}
