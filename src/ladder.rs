//! Convergence ladders: a case run over the resolutions of its `[ladder]` (and its
//! sweep, e.g. the rod's two speeds), with one table row per run.

use crate::analysis::check_run;
use crate::io::{WriteError, write_atomic};
use crate::runner::{RunError, RunOptions, run_case};
use shatter_cases::{CaseError, load_case};
use shatter_validation::Check;
use std::path::{Path, PathBuf};

/// One run of a ladder: its overrides and where it is recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct Rung {
    pub label: String,
    pub overrides: Vec<String>,
}

/// The rungs of `tier` ("quick" or "full") of the case at `path`.
pub fn rungs(path: &Path, tier: &str) -> Result<Vec<Rung>, CaseError> {
    let case = load_case(path, None, &[])?;
    let Some(ladder) = &case.spec.ladder else {
        return Err(CaseError::new(
            path,
            "ladder",
            "this case has no [ladder] table (keys and the quick and full rungs)",
        ));
    };
    let values = match tier {
        "quick" => &ladder.quick,
        "full" => &ladder.full,
        other => {
            return Err(CaseError::new(
                path,
                "ladder",
                format!("no tier `{other}`; allowed: `quick`, `full`"),
            ));
        }
    };
    let sweep: Vec<Option<(String, toml::Value)>> = match &ladder.sweep {
        Some(s) => s
            .values
            .iter()
            .map(|v| Some((s.key.clone(), v.clone())))
            .collect(),
        None => vec![None],
    };
    let mut out = Vec::new();
    for extra in &sweep {
        for rung in values {
            if rung.len() != ladder.keys.len() {
                return Err(CaseError::new(
                    path,
                    "ladder",
                    format!(
                        "each rung needs {} values, one per key {:?}",
                        ladder.keys.len(),
                        ladder.keys
                    ),
                ));
            }
            let mut overrides: Vec<String> = ladder
                .keys
                .iter()
                .zip(rung)
                .map(|(k, v)| format!("{k}={v}"))
                .collect();
            let mut label = vec![
                rung.iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join("x"),
            ];
            if let Some((k, v)) = extra {
                overrides.push(format!("{k}={v}"));
                label.push(format!("{}={v}", k.rsplit('.').next().unwrap_or(k)));
            }
            out.push(Rung {
                label: label.join("_"),
                overrides,
            });
        }
    }
    Ok(out)
}

/// One row of a ladder table.
#[derive(Clone, Debug)]
pub struct LadderRow {
    pub case: String,
    pub rung: Rung,
    pub dir: PathBuf,
    pub particles: u64,
    pub steps: u64,
    pub wall_seconds: f64,
    pub particle_steps_per_second: f64,
    pub threads: u32,
    pub checks: Vec<Check>,
    /// Extra figures of the case's reference (e.g. the rod's fragments), by name.
    pub figures: Vec<(String, f64)>,
    pub error: Option<String>,
}

/// Why a ladder could not run.
#[derive(Debug, thiserror::Error)]
pub enum LadderError {
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error(transparent)]
    Run(#[from] RunError),
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Runs every rung of `tier` into `out/<case>/<rung>` and writes `out/<case>/ladder.csv`.
pub fn run_ladder(
    path: &Path,
    tier: &str,
    out: &Path,
    progress: bool,
) -> Result<Vec<LadderRow>, LadderError> {
    let mut rows = Vec::new();
    let name = load_case(path, None, &[])?.spec.case.name;
    for rung in rungs(path, tier)? {
        let case = load_case(path, None, &rung.overrides)?;
        let dir = out.join(&name).join(&rung.label);
        let outcome = run_case(
            &case,
            &dir,
            &RunOptions {
                progress,
                ..Default::default()
            },
        )?;
        let (checks, error) = match check_run(&dir) {
            Ok(c) => (c, outcome.failure.map(|f| f.to_string())),
            Err(e) => (Vec::new(), Some(e.to_string())),
        };
        let mut figures = Vec::new();
        if let Ok(f) = shatter_validation::acceptance::rod_fragments(&dir) {
            figures.push(("breaks".into(), f.breaks as f64));
            figures.push(("expected_breaks".into(), f.expected_breaks));
            figures.push(("mean_fragment_length".into(), f.mean_length));
            figures.push(("grady_kipp_size".into(), f.expected_size));
            figures.push(("size_ratio".into(), f.mean_length / f.expected_size));
        }
        if let Ok((deviation, p, total, coupon)) =
            shatter_validation::acceptance::flaw_statistics(&dir)
        {
            figures.push(("count_law_deviation".into(), deviation));
            figures.push(("flaws_per_node_chi2_p".into(), p));
            figures.push(("flaws".into(), total));
            figures.push(("coupon_collector".into(), coupon));
        }
        let s = &outcome.summary;
        rows.push(LadderRow {
            case: name.clone(),
            rung,
            dir,
            particles: s.n_particles,
            steps: s.steps,
            wall_seconds: s.wall_seconds,
            particle_steps_per_second: s.particle_steps_per_second,
            threads: s.threads,
            checks,
            figures,
            error,
        });
    }
    write_table(&rows, &out.join(&name).join("ladder.csv"))?;
    Ok(rows)
}

/// The ladder as CSV: run, particles, steps, wall time, speed, then every figure and
/// check value (columns named after them).
pub fn write_table(rows: &[LadderRow], path: &Path) -> Result<(), WriteError> {
    let mut names: Vec<String> = Vec::new();
    for r in rows {
        for (n, _) in &r.figures {
            if !names.contains(n) {
                names.push(n.clone());
            }
        }
        for c in &r.checks {
            if !names.contains(&c.name) {
                names.push(c.name.clone());
            }
        }
    }
    let mut text = String::from(
        "rung,particles,steps,wall_seconds,particle_steps_per_second,per_core,threads",
    );
    for n in &names {
        text.push(',');
        text.push_str(n);
    }
    text.push('\n');
    for r in rows {
        text.push_str(&format!(
            "{},{},{},{:.3},{:.4e},{:.4e},{}",
            r.rung.label,
            r.particles,
            r.steps,
            r.wall_seconds,
            r.particle_steps_per_second,
            r.particle_steps_per_second / r.threads.max(1) as f64,
            r.threads
        ));
        for n in &names {
            let v = r
                .figures
                .iter()
                .find(|(k, _)| k == n)
                .map(|(_, v)| *v)
                .or_else(|| r.checks.iter().find(|c| &c.name == n).map(|c| c.value));
            text.push(',');
            if let Some(v) = v {
                text.push_str(&format!("{v:.6e}"));
            }
        }
        text.push('\n');
    }
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(|source| WriteError {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    write_atomic(path, text.as_bytes())
}

/// The table as aligned text for the terminal.
pub fn format_rows(rows: &[LadderRow]) -> String {
    let mut out = format!(
        "{:<22} {:>9} {:>7} {:>9} {:>11}",
        "rung", "particles", "steps", "wall (s)", "steps/s/core"
    );
    let names: Vec<&str> = rows
        .first()
        .map(|r| r.figures.iter().map(|(n, _)| n.as_str()).collect())
        .unwrap_or_default();
    for n in &names {
        out.push_str(&format!(" {:>14}", n));
    }
    out.push('\n');
    for r in rows {
        out.push_str(&format!(
            "{:<22} {:>9} {:>7} {:>9.1} {:>11.3e}",
            r.rung.label,
            r.particles,
            r.steps,
            r.wall_seconds,
            r.particle_steps_per_second / r.threads.max(1) as f64
        ));
        for (_, v) in &r.figures {
            out.push_str(&format!(" {:>14.4e}", v));
        }
        if let Some(e) = &r.error {
            out.push_str(&format!("  error: {e}"));
        }
        out.push('\n');
    }
    out
}
