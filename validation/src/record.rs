//! Reading a run's recorded outputs.
//!
//! A run directory holds `summary.json` (case, dimension, particle count, timing,
//! snapshot list, checks and any other fields), snapshot CSVs (columns such as x, y,
//! vx, vy, rho, p, e, h, mass, material, damage, plastic_strain, sxx, syy, sxy, in SI
//! units) and time-series CSVs (e.g. time, kinetic, internal, boundary_work, total).
//! CSVs are a header row of names then rows of comma-separated numbers, no quoting.

use crate::check::Check;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Errors reading recorded outputs; each names the file (and line, for CSVs).
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// A CSV line could not be parsed.
    #[error("{path}:{line}: {message}")]
    Csv {
        /// File.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file does not match the record's manifest (missing, cut short or changed).
    #[error("{path} {what}")]
    Damaged {
        /// File.
        path: PathBuf,
        /// What is wrong with it, e.g. `is truncated (512 of 2048 bytes)`.
        what: String,
    },
    /// The summary is not valid JSON for a [`RunSummary`].
    #[error("{path}: {source}")]
    Json {
        /// File.
        path: PathBuf,
        /// Cause (with its line and column).
        source: serde_json::Error,
    },
}

/// The first columns of every run's `history.csv`, in order (probe velocities follow
/// as `<probe>_vx`, `<probe>_vy`).
pub const HISTORY_COLUMNS: [&str; 8] = [
    "time",
    "kinetic",
    "internal",
    "boundary_work",
    "total",
    "energy_error",
    "dt",
    "min_pair_distance",
];

/// One entry of the summary's snapshot list.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct SnapshotRef {
    /// Simulation time (s).
    pub time: f64,
    /// The snapshot's table, relative to the run directory: the CSV file, or the
    /// Parquet file when the run wrote no CSV.
    pub file: String,
    /// The same table as Parquet (typed columns, the CSV's names), when written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parquet: Option<String>,
    /// The snapshot as a VTK XML unstructured grid (`.vtu`), when written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vtk: Option<String>,
}

impl SnapshotRef {
    /// A snapshot recorded as the CSV table `file` only.
    pub fn csv(time: f64, file: impl Into<String>) -> Self {
        SnapshotRef {
            time,
            file: file.into(),
            parquet: None,
            vtk: None,
        }
    }

    /// Every file of the snapshot, the table first.
    pub fn files(&self) -> Vec<&str> {
        let mut files = vec![self.file.as_str()];
        for f in [&self.parquet, &self.vtk].into_iter().flatten() {
            if *f != self.file {
                files.push(f);
            }
        }
        files
    }
}

/// Reads a snapshot of a run directory. The checks take one so that the program can
/// read Parquet where the run wrote it; [`read_csv_snapshot`] reads the CSV table.
pub type SnapshotReader<'r> = &'r dyn Fn(&Path, &SnapshotRef) -> Result<Snapshot, RecordError>;

/// Reads the snapshot's table `file` in `run_dir` as CSV.
pub fn read_csv_snapshot(run_dir: &Path, snapshot: &SnapshotRef) -> Result<Snapshot, RecordError> {
    read_snapshot(run_dir.join(&snapshot.file))
}

/// `summary.json` of a run. Fields beyond the contract are kept in `extra`.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct RunSummary {
    /// Case name.
    pub case: String,
    /// Spatial dimension.
    pub dimension: u32,
    /// Number of particles.
    pub n_particles: u64,
    /// Time steps taken.
    pub steps: u64,
    /// Wall-clock time (s).
    pub wall_seconds: f64,
    /// Throughput.
    pub particle_steps_per_second: f64,
    /// Worker threads.
    pub threads: u32,
    /// Commit of the code that ran, if known.
    #[serde(default)]
    pub git_commit: Option<String>,
    /// Snapshots written, in time order.
    #[serde(default)]
    pub snapshots: Vec<SnapshotRef>,
    /// Acceptance checks the run recorded.
    #[serde(default)]
    pub checks: Vec<Check>,
    /// Any other fields.
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

impl RunSummary {
    /// Path of snapshot `index` inside `run_dir`.
    pub fn snapshot_path(&self, run_dir: &Path, index: usize) -> Option<PathBuf> {
        self.snapshots.get(index).map(|s| run_dir.join(&s.file))
    }

    /// The snapshot entry whose time is nearest `time`.
    pub fn nearest_snapshot(&self, time: f64) -> Option<&SnapshotRef> {
        self.snapshots
            .iter()
            .min_by(|a, b| (a.time - time).abs().total_cmp(&(b.time - time).abs()))
    }
}

/// A table of named columns, stored column-major.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Snapshot {
    /// Column names, in file order.
    pub columns: Vec<String>,
    /// `data[c][row]`: one vector per column, all of the same length.
    pub data: Vec<Vec<f64>>,
}

/// A time series has the same layout as a snapshot.
pub type TimeSeries = Snapshot;

impl Snapshot {
    /// Column `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c == name)
            .map(|i| self.data[i].as_slice())
    }

    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// Parse CSV text; `path` only names the source in errors. Blank lines are skipped;
    /// fields are trimmed; values parse as f64 (so `NaN` and `inf` are accepted).
    pub fn parse_csv(text: &str, path: &Path) -> Result<Self, RecordError> {
        let err = |line: usize, message: String| RecordError::Csv {
            path: path.to_owned(),
            line,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| err(1, "empty file, no header".into()))?;
        let columns: Vec<String> = header.split(',').map(|s| s.trim().to_owned()).collect();
        for (i, c) in columns.iter().enumerate() {
            if c.is_empty() {
                return Err(err(1, format!("empty column name at position {}", i + 1)));
            }
            if columns[..i].contains(c) {
                return Err(err(1, format!("duplicate column {c:?}")));
            }
        }
        let mut data = vec![Vec::new(); columns.len()];
        for (i, line) in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != columns.len() {
                return Err(err(
                    i + 1,
                    format!("{} fields, header has {}", fields.len(), columns.len()),
                ));
            }
            for (col, (f, name)) in data.iter_mut().zip(fields.iter().zip(&columns)) {
                let v = f.trim().parse::<f64>().map_err(|_| {
                    err(
                        i + 1,
                        format!("column {name:?}: {:?} is not a number", f.trim()),
                    )
                })?;
                col.push(v);
            }
        }
        Ok(Self { columns, data })
    }
}

fn read_text(path: &Path) -> Result<String, RecordError> {
    std::fs::read_to_string(path).map_err(|source| RecordError::Io {
        path: path.to_owned(),
        source,
    })
}

/// Read a snapshot CSV.
pub fn read_snapshot(path: impl AsRef<Path>) -> Result<Snapshot, RecordError> {
    let path = path.as_ref();
    Snapshot::parse_csv(&read_text(path)?, path)
}

/// Read a time-series CSV (same format as a snapshot).
pub fn read_time_series_csv(path: impl AsRef<Path>) -> Result<TimeSeries, RecordError> {
    read_snapshot(path)
}

/// Read `summary.json` of the run directory `run_dir`.
pub fn read_summary(run_dir: impl AsRef<Path>) -> Result<RunSummary, RecordError> {
    let path = run_dir.as_ref().join("summary.json");
    serde_json::from_str(&read_text(&path)?).map_err(|source| RecordError::Json { path, source })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("shatter-validation-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn snapshot_columns() {
        let s = Snapshot::parse_csv(
            "x,rho, p\n0.0,1.0,2.5\n\n0.5, 0.125 ,NaN\r\n",
            Path::new("s.csv"),
        )
        .unwrap();
        assert_eq!(s.columns, ["x", "rho", "p"]);
        assert_eq!(s.n_rows(), 2);
        assert_eq!(s.column("rho").unwrap(), &[1.0, 0.125]);
        assert!(s.column("p").unwrap()[1].is_nan());
        assert!(s.column("vx").is_none());
        let h = Snapshot::parse_csv("time,total\n", Path::new("h.csv")).unwrap();
        assert_eq!(h.n_rows(), 0);
    }

    #[test]
    fn csv_errors_name_file_and_line() {
        let e = Snapshot::parse_csv("x,rho\n1,2\n3\n", Path::new("run/s.csv")).unwrap_err();
        assert_eq!(e.to_string(), "run/s.csv:3: 1 fields, header has 2");
        let e = Snapshot::parse_csv("x,rho\n1,2\n3,abc\n", Path::new("s.csv")).unwrap_err();
        assert!(matches!(e, RecordError::Csv { line: 3, .. }), "{e}");
        assert!(e.to_string().contains("\"rho\""));
        let e = Snapshot::parse_csv("x,x\n", Path::new("s.csv")).unwrap_err();
        assert!(matches!(e, RecordError::Csv { line: 1, .. }));
        assert!(Snapshot::parse_csv("", Path::new("s.csv")).is_err());
        let e = read_snapshot("/nonexistent/shatter/s.csv").unwrap_err();
        assert!(e.to_string().starts_with("/nonexistent/shatter/s.csv:"));
    }

    #[test]
    fn run_directory() {
        let dir = temp_dir("run");
        let summary = r#"{
            "case": "sod", "dimension": 1, "n_particles": 400, "steps": 1234,
            "wall_seconds": 0.5, "particle_steps_per_second": 987000.0, "threads": 2,
            "git_commit": null,
            "snapshots": [{"time": 0.0, "file": "s0.csv"}, {"time": 0.2, "file": "s1.csv"}],
            "checks": [{"name": "p*", "value": 0.303, "reference": 0.30313,
                        "tolerance": 0.01, "passed": true}],
            "kernel": "cubic", "cfl": 0.3
        }"#;
        std::fs::write(dir.join("summary.json"), summary).unwrap();
        std::fs::write(dir.join("s1.csv"), "x,vx,rho\n0.1,0,1\n0.9,0.5,0.125\n").unwrap();
        let s = read_summary(&dir).unwrap();
        assert_eq!(
            (s.case.as_str(), s.dimension, s.n_particles, s.threads),
            ("sod", 1, 400, 2)
        );
        assert_eq!(s.git_commit, None);
        assert_eq!(s.checks[0].note, "");
        assert_eq!(s.extra["kernel"], "cubic");
        assert_eq!(s.extra["cfl"], 0.3);
        assert_eq!(s.nearest_snapshot(0.15).unwrap().file, "s1.csv");
        let snap = read_snapshot(s.snapshot_path(&dir, 1).unwrap()).unwrap();
        assert_eq!(snap.column("vx").unwrap(), &[0.0, 0.5]);
        // Round trip keeps the extra fields.
        let back: RunSummary = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        std::fs::write(dir.join("summary.json"), r#"{"case": "sod"}"#).unwrap();
        let e = read_summary(&dir).unwrap_err();
        assert!(matches!(e, RecordError::Json { .. }));
        assert!(e.to_string().contains("summary.json"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
