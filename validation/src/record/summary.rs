//! `summary.json`: what a run was, how it went and where its files are.

use super::{RecordError, SnapshotRef, read_text};
use crate::check::Check;
use serde::{Deserialize, Serialize};
use shatter_cases::spec::{CaseSpec, LoadingSpec, MaterialSpec, PackageName};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The summary of a run, in its run directory.
pub const SUMMARY_FILE: &str = "summary.json";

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
            history: super::HISTORY_FILE.into(),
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

/// Read `summary.json` of the run directory `run_dir`.
pub fn read_summary(run_dir: impl AsRef<Path>) -> Result<RunSummary, RecordError> {
    let path = run_dir.as_ref().join(SUMMARY_FILE);
    serde_json::from_str(&read_text(&path)?).map_err(|source| RecordError::Json { path, source })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::read_snapshot;

    fn temp_dir(tag: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("shatter-validation-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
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
