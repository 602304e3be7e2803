//! Reading a run's recorded outputs.
//!
//! A run directory holds `summary.json` ([`RunSummary`]: the case as run, dimension,
//! particle count, timing, outcome, energy, snapshot list, checks), snapshot CSVs (columns such as x, y,
//! vx, vy, rho, p, e, h, mass, material, damage, plastic_strain, sxx, syy, sxy, in SI
//! units) and time-series CSVs (e.g. time, kinetic, internal, boundary_work, total).
//! CSVs are a header row of names then rows of comma-separated numbers, no quoting.

use crate::check::Check;
use serde::{Deserialize, Serialize};
use shatter_cases::spec::{CaseSpec, LoadingSpec, MaterialSpec, PackageName};
use std::collections::BTreeMap;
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

/// The flaw table of a damage run, one row per Weibull flaw: the node that carries
/// it and its activation strain.
pub const FLAWS_FILE: &str = "flaws.csv";
/// The columns of [`FLAWS_FILE`], in order.
pub const FLAW_COLUMNS: [&str; 2] = ["node", "threshold"];
/// The columns of a probe's VISAR trace ([`visar_file`]), in order: time (s) and
/// the velocity the probe records (m/s).
pub const VISAR_COLUMNS: [&str; 2] = ["time", "velocity"];

/// The file of probe `probe`'s VISAR trace in a run directory.
pub fn visar_file(probe: &str) -> String {
    format!("visar_{probe}.csv")
}

/// A run's Weibull flaws, as [`FLAWS_FILE`] holds them.
#[derive(Clone, Debug, PartialEq)]
pub struct Flaws {
    /// The node of each flaw (an index of the initial particles).
    pub node: Vec<f64>,
    /// The activation strain of each flaw.
    pub threshold: Vec<f64>,
}

/// Reads a flaw table written with [`FLAW_COLUMNS`].
pub fn read_flaws(path: impl AsRef<Path>) -> Result<Flaws, RecordError> {
    let [node, threshold] = read_columns(path.as_ref(), FLAW_COLUMNS)?;
    Ok(Flaws { node, threshold })
}

/// Reads probe `probe`'s VISAR trace in `run_dir`: (times, velocities).
pub fn read_visar(run_dir: &Path, probe: &str) -> Result<(Vec<f64>, Vec<f64>), RecordError> {
    let [t, v] = read_columns(&run_dir.join(visar_file(probe)), VISAR_COLUMNS)?;
    Ok((t, v))
}

/// The named columns of the table at `path`, or an error naming the first missing.
fn read_columns<const N: usize>(
    path: &Path,
    names: [&str; N],
) -> Result<[Vec<f64>; N], RecordError> {
    let table = read_time_series_csv(path)?;
    let mut out: [Vec<f64>; N] = std::array::from_fn(|_| Vec::new());
    for (o, name) in out.iter_mut().zip(names) {
        *o = table
            .column(name)
            .ok_or_else(|| RecordError::Csv {
                path: path.to_owned(),
                line: 1,
                message: format!("no column `{name}`"),
            })?
            .to_vec();
    }
    Ok(out)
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

/// `summary.json` of a run: what the run was (its resolved case and materials), how it
/// went (outcome, monitor, energy budget), where its files are, and the checks.
/// The runner writes it and every reader reads these fields; the JSON keys are the
/// field names.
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
    /// The case file the run was loaded from.
    pub case_file: String,
    /// The case as run: tier, overrides and reference paths applied.
    pub case_spec: CaseSpec,
    /// The end time the case asks for (s).
    pub end_time: f64,
    /// The energy budget at the end.
    pub energy: EnergyRecord,
    /// Why the run stopped early, if it did.
    pub error: Option<String>,
    /// The flawed volume the Weibull flaws were drawn for (m^dim), damage runs only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flaw_volume: Option<f64>,
    /// The flaw table, relative to the run directory, damage runs only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flaws: Option<String>,
    /// The fragment table of the last snapshot, damage runs only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fragments: Option<String>,
    /// The energy time series, relative to the run directory.
    pub history: String,
    /// The first time step (s).
    pub initial_dt: f64,
    /// Every file of the record with its size and checksum.
    #[serde(default)]
    pub manifest: Vec<ManifestEntry>,
    /// Every material the bodies name, as resolved from the case or the library.
    pub materials: BTreeMap<String, MaterialSpec>,
    /// Mean neighbour count at the end.
    pub mean_neighbours: f64,
    /// What the stability monitor saw.
    pub monitor: MonitorRecord,
    /// Number of Weibull flaws drawn, damage runs only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n_flaws: Option<u64>,
    /// Whether the run reached its end time.
    pub outcome: Outcome,
    /// The physics packages the case switched on.
    pub packages: Vec<PackageName>,
    /// Throughput per worker thread.
    pub particle_steps_per_second_per_core: f64,
    /// The base lattice spacing (m).
    pub spacing: f64,
    /// Simulation time reached (s).
    pub time_reached: f64,
    /// The quick-suite variant this run is (readers label it `<case>_<variant>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub variant: Option<String>,
    /// The VTK series (`.pvd`) of the snapshots, when written.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vtk_series: Option<String>,
}

/// One file of a record, as the summary's manifest lists it (see [`crate::manifest`]).
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct ManifestEntry {
    /// File, relative to the run directory.
    pub file: String,
    /// Size in bytes.
    pub bytes: u64,
    /// CRC-32 (IEEE) of the file's bytes, as 8 lower-case hex digits.
    pub crc32: String,
}

/// Whether a run reached its end time.
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The run reached its end time.
    Completed,
    /// The stability monitor stopped it.
    Failed,
}

/// The energy budget at the end of a run (J, per unit depth in 2-D).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq)]
pub struct EnergyRecord {
    /// Total energy at the start.
    pub initial_total: f64,
    /// Total energy at the end.
    pub final_total: f64,
    /// Kinetic energy at the end.
    pub kinetic: f64,
    /// Internal energy at the end.
    pub internal: f64,
    /// Work the boundaries did on the particles.
    pub boundary_work: f64,
    /// The energy the error is measured against.
    pub scale: f64,
    /// (E_end - E_0 - W_boundary) / scale.
    pub relative_error: f64,
}

/// What the stability monitor saw over a run.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct MonitorRecord {
    /// `completed`, or the kind of failure that stopped the run.
    pub outcome: String,
    /// The smallest time step over the first.
    pub min_dt_over_initial: f64,
    /// The largest |relative energy error| over the history.
    pub max_energy_error: f64,
    /// Warnings raised, one per kind.
    pub warnings: Vec<MonitorWarningRecord>,
    /// Density updates the configured bounds clamped.
    pub density_clamps: u64,
}

/// One kind of monitor warning.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct MonitorWarningRecord {
    /// Kind of warning.
    pub kind: String,
    /// The first occurrence, described.
    pub first: String,
    /// How often it was raised.
    pub count: u64,
}

impl RunSummary {
    /// Whether the run reached its end time.
    pub fn completed(&self) -> bool {
        self.outcome == Outcome::Completed
    }

    /// The case's `[validation]` table, if it has one.
    pub fn validation(&self) -> Option<&toml::Table> {
        self.case_spec.validation.as_ref()
    }

    /// A number the case's `[validation]` table states (integers read as numbers).
    pub fn validation_number(&self, key: &str) -> Option<f64> {
        let v = self.validation()?.get(key)?;
        v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
    }

    /// The speed v0 (m/s) of the case's loading field (a stretch, an expansion or a
    /// uniform velocity), if it has one.
    pub fn loading_v0(&self) -> Option<f64> {
        match self.case_spec.loading.as_ref()? {
            LoadingSpec::AxialStretch { v0, .. }
            | LoadingSpec::RadialExpansion { v0, .. }
            | LoadingSpec::Uniform { v0, .. } => Some(*v0),
            _ => None,
        }
    }

    /// The value of the case's dotted `key` (e.g. `damage.seed`), as JSON: what a
    /// ladder's sweep or seeds key set for this run.
    pub fn case_value(&self, key: &str) -> Option<serde_json::Value> {
        let mut v = serde_json::to_value(&self.case_spec).ok()?;
        for part in key.split('.') {
            v = v.get_mut(part)?.take();
        }
        Some(v)
    }

    /// The material of body `index`.
    pub fn material_of_body(&self, index: usize) -> Option<&MaterialSpec> {
        let body = self.case_spec.bodies.get(index)?;
        self.materials.get(&body.material)
    }

    /// A summary of a one-particle run of a minimal case, for tests of the readers:
    /// change the fields a test needs.
    pub fn example() -> RunSummary {
        let case_spec: CaseSpec = toml::from_str(
            r#"
            [case]
            name = "example"
            dimension = 1
            description = "a minimal case"
            verifies = "nothing"
            [time]
            end = 1.0
            [resolution]
            nx = 1
            length = 1.0
            [physics]
            packages = []
            [[bodies]]
            name = "gas"
            material = "gas"
            shape = { kind = "line", min = 0.0, max = 1.0 }
            density = 1.0
            pressure = 1.0
            "#,
        )
        .expect("the example case reads");
        RunSummary {
            case: "example".into(),
            dimension: 1,
            n_particles: 1,
            steps: 1,
            wall_seconds: 1.0,
            particle_steps_per_second: 1.0,
            threads: 1,
            git_commit: None,
            snapshots: Vec::new(),
            checks: Vec::new(),
            case_file: "example.toml".into(),
            case_spec,
            end_time: 1.0,
            energy: EnergyRecord {
                initial_total: 1.0,
                final_total: 1.0,
                kinetic: 0.0,
                internal: 1.0,
                boundary_work: 0.0,
                scale: 1.0,
                relative_error: 0.0,
            },
            error: None,
            flaw_volume: None,
            flaws: None,
            fragments: None,
            history: "history.csv".into(),
            initial_dt: 1e-3,
            manifest: Vec::new(),
            materials: BTreeMap::new(),
            mean_neighbours: 2.0,
            monitor: MonitorRecord {
                outcome: "completed".into(),
                min_dt_over_initial: 1.0,
                max_energy_error: 0.0,
                warnings: Vec::new(),
                density_clamps: 0,
            },
            n_flaws: None,
            outcome: Outcome::Completed,
            packages: Vec::new(),
            particle_steps_per_second_per_core: 1.0,
            spacing: 1.0,
            time_reached: 1.0,
            variant: None,
            vtk_series: None,
        }
    }

    /// The label readers give the run: `<case>` or `<case>_<variant>`.
    pub fn label(&self) -> String {
        match &self.variant {
            Some(v) => format!("{}_{v}", self.case),
            None => self.case.clone(),
        }
    }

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
        let mut summary = serde_json::to_value(RunSummary::example()).unwrap();
        let fields = serde_json::json!({
            "case": "sod", "dimension": 1, "n_particles": 400, "steps": 1234,
            "wall_seconds": 0.5, "particle_steps_per_second": 987000.0, "threads": 2,
            "git_commit": null,
            "snapshots": [{"time": 0.0, "file": "s0.csv"}, {"time": 0.2, "file": "s1.csv"}],
            "checks": [{"name": "p*", "value": 0.303, "reference": 0.30313,
                        "tolerance": 0.01, "passed": true}]
        });
        for (k, v) in fields.as_object().unwrap() {
            summary[k] = v.clone();
        }
        std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
        std::fs::write(dir.join("s1.csv"), "x,vx,rho\n0.1,0,1\n0.9,0.5,0.125\n").unwrap();
        let s = read_summary(&dir).unwrap();
        assert_eq!(
            (s.case.as_str(), s.dimension, s.n_particles, s.threads),
            ("sod", 1, 400, 2)
        );
        assert_eq!(s.git_commit, None);
        assert_eq!(s.checks[0].note, "");
        assert_eq!(s.nearest_snapshot(0.15).unwrap().file, "s1.csv");
        let snap = read_snapshot(s.snapshot_path(&dir, 1).unwrap()).unwrap();
        assert_eq!(snap.column("vx").unwrap(), &[0.0, 0.5]);
        // Round trip keeps every field.
        let back: RunSummary = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
        assert_eq!(back, s);
        std::fs::write(dir.join("summary.json"), r#"{"case": "sod"}"#).unwrap();
        let e = read_summary(&dir).unwrap_err();
        assert!(matches!(e, RecordError::Json { .. }));
        assert!(e.to_string().contains("summary.json"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
