//! Runs one case: scene → solver → recorded outputs (snapshots, histories,
//! summary.json), with a progress bar.

use crate::integrity::{Identity, RefusedCheckpoint};
use crate::io::{CsvTable, WriteError, prepare_dir, write_atomic};
use indicatif::{ProgressBar, ProgressStyle};
use shatter_cases::LoadedCase;
use shatter_cases::spec::{OutputFormat, PackageName, ProbeComponentName};
use shatter_solver::Vector;
use shatter_solver::probe::{Probe, ProbeComponent};
use shatter_solver::{Simulation, SolverError};
use shatter_validation::{
    EnergyRecord, MonitorRecord, MonitorWarningRecord, Outcome, RunSummary, SnapshotRef,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What went wrong outside the physics.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error("{case}: {source}")]
    Solver { case: String, source: SolverError },
    /// The checkpoint to resume from is damaged, of another format or another case.
    #[error(transparent)]
    Checkpoint(#[from] crate::integrity::RefusedCheckpoint),
    /// Another run holds the output folder.
    #[error(transparent)]
    Lock(#[from] crate::lock::LockError),
    /// A file just written could not be read back for the manifest.
    #[error(transparent)]
    Record(#[from] shatter_validation::RecordError),
}

/// A finished (or stopped) run.
#[derive(Debug)]
pub struct RunOutcome {
    pub dir: PathBuf,
    pub summary: RunSummary,
    /// Set when the stability monitor stopped the run; the record is still written.
    pub failure: Option<SolverError>,
}

/// Options of one run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// A progress bar on stderr (drawn only when stderr is a terminal): the label, the
    /// simulated time, the fraction of the end time and the estimated time left.
    pub progress: bool,
    /// What the bar calls the run (default: the case name), e.g. a ladder's
    /// `[3/12] tensile_rod 200x50_v0=10_seed=2`.
    pub label: Option<String>,
    /// Write `checkpoint.bin` every this many steps.
    pub checkpoint_every_steps: Option<u64>,
    /// ... and/or every this many minutes of wall time.
    pub checkpoint_every_minutes: Option<f64>,
    /// Continue from `checkpoint.bin` in the output directory if there is one.
    pub resume: bool,
}

/// What the run loop itself carries between steps (floats as bits: exact).
#[derive(serde::Serialize, serde::Deserialize)]
struct LoopState {
    next_snapshot: usize,
    next_history: u64,
    max_kinetic: u64,
    e0: u64,
    snapshots: Vec<(u64, String)>,
    last_fragments: Option<String>,
    wall_before: f64,
    history: String,
    visar: Vec<String>,
}

/// Writes the checkpoint (header, checksums and the run's identity: see
/// [`crate::integrity`]) atomically, so a kill mid-write leaves the previous one.
fn write_checkpoint(
    dir: &Path,
    identity: &Identity,
    state: &LoopState,
    sim_bytes: &[u8],
) -> Result<(), WriteError> {
    let json = serde_json::to_value(state).expect("loop state serialises");
    let bytes = crate::integrity::encode(identity, json, sim_bytes);
    write_atomic(&dir.join(crate::integrity::CHECKPOINT_FILE), &bytes)
}

/// The checkpoint of `dir`, verified and of this very run; `None` when there is none.
fn read_checkpoint(
    dir: &Path,
    identity: &Identity,
) -> Result<Option<(LoopState, Vec<u8>)>, RefusedCheckpoint> {
    let Some(c) = crate::integrity::read_checkpoint(dir, identity)? else {
        return Ok(None);
    };
    let state = serde_json::from_value(c.loop_state).map_err(|e| RefusedCheckpoint {
        path: dir.join(crate::integrity::CHECKPOINT_FILE),
        reason: format!("is corrupt (unreadable run-loop state: {e})"),
        other_case: false,
    })?;
    Ok(Some((state, c.solver)))
}

/// Runs `case` and records it in `out_dir`.
pub fn run_case(
    case: &LoadedCase,
    out_dir: &Path,
    options: &RunOptions,
) -> Result<RunOutcome, RunError> {
    match case.spec.case.dimension {
        1 => run_dim::<1>(case, out_dir, options),
        2 => run_dim::<2>(case, out_dir, options),
        3 => run_dim::<3>(case, out_dir, options),
        d => unreachable!("validated dimension {d}"),
    }
}

fn run_dim<const D: usize>(
    case: &LoadedCase,
    out_dir: &Path,
    options: &RunOptions,
) -> Result<RunOutcome, RunError> {
    let spec = &case.spec;
    prepare_dir(out_dir)?;
    // Held to the end of the run: no second run writes into this folder meanwhile.
    let mut lock = crate::lock::OutputLock::acquire(out_dir)?;
    let identity = Identity::of(case);
    // Verified before anything is written: a refused checkpoint leaves the folder as it was.
    let resumed = if options.resume {
        read_checkpoint(out_dir, &identity)?
    } else {
        None
    };
    if let Some(note) = lock.taken_over.take() {
        eprintln!("note: {note}");
    }
    write_atomic(&out_dir.join("case.toml"), identity.case.as_bytes())?;

    let scene = shatter_cases::build_scene::<D>(case);
    let flaw_record = match (&scene.flaws, &spec.damage) {
        (Some(flaws), Some(damage)) => {
            let mut table = CsvTable::new(&shatter_validation::FLAW_COLUMNS);
            for node in 0..scene.particles.len() {
                for &t in flaws.of(node) {
                    table.row(&[node as f64, t]);
                }
            }
            table.write(&out_dir.join(shatter_validation::FLAWS_FILE))?;
            let spacing = shatter_cases::build::base_spacing(spec).0;
            let volume: f64 = shatter_cases::build::flaw_volumes(
                &scene.particles,
                damage,
                spacing,
                spec.case.geometry,
                &case
                    .materials
                    .keys()
                    .map(|n| n.as_str())
                    .collect::<Vec<_>>(),
            )
            .iter()
            .sum();
            Some((volume, flaws.total()))
        }
        _ => None,
    };
    let probes: Vec<Probe> = spec
        .output
        .probes
        .iter()
        .map(|p| {
            let component = match p.component {
                ProbeComponentName::X => ProbeComponent::Axis(0),
                ProbeComponentName::Y => ProbeComponent::Axis(1),
                ProbeComponentName::Z => ProbeComponent::Axis(2),
                ProbeComponentName::Radial => ProbeComponent::Radial,
            };
            let lo = Vector::<D>::from_fn(|k, _| p.region.min[k]);
            let hi = Vector::<D>::from_fn(|k, _| p.region.max[k]);
            Probe::select(&p.name, component, &scene.particles, &lo, &hi)
        })
        .collect();
    let mut visar: Vec<CsvTable> = probes
        .iter()
        .map(|_| CsvTable::new(&shatter_validation::VISAR_COLUMNS))
        .collect();
    let has = |p: PackageName| spec.physics.packages.contains(&p);
    let strength = has(PackageName::DeviatoricStress);
    let started = Instant::now();
    let solver_error = |source| RunError::Solver {
        case: spec.case.name.clone(),
        source,
    };
    let mut sim = match &resumed {
        Some((_, bytes)) => Simulation::restore(scene, bytes).map_err(solver_error)?,
        None => Simulation::new(scene).map_err(solver_error)?,
    };

    let t_end = spec.time.end;
    let mut snapshot_times: Vec<f64> = spec.time.snapshots.clone();
    snapshot_times.push(t_end);
    snapshot_times.sort_by(f64::total_cmp);
    snapshot_times.dedup();
    let history_dt = spec.time.history_interval.unwrap_or(t_end / 200.0);

    let mut history_columns: Vec<String> = shatter_validation::record::HISTORY_COLUMNS
        .iter()
        .map(|s| s.to_string())
        .collect();
    for p in &probes {
        for c in ["vx", "vy", "vz"].iter().take(D) {
            history_columns.push(format!("{}_{c}", p.name));
        }
    }
    let cols: Vec<&str> = history_columns.iter().map(String::as_str).collect();
    let mut history = CsvTable::new(&cols);
    let mut e0 = sim.energy().total();
    let mut max_kinetic: f64 = 0.0;
    let mut snapshots = Vec::new();
    let mut next_snapshot = 0;
    let mut next_history = 0.0;
    let damage_on = has(PackageName::TensileDamage);
    let mut last_fragments: Option<String> = None;
    let mut wall_before = 0.0;
    if let Some((state, _)) = resumed {
        next_snapshot = state.next_snapshot;
        next_history = f64::from_bits(state.next_history);
        max_kinetic = f64::from_bits(state.max_kinetic);
        e0 = f64::from_bits(state.e0);
        snapshots = state
            .snapshots
            .into_iter()
            .enumerate()
            .map(|(k, (t, file))| SnapshotRef {
                file,
                ..snapshot_ref(k, f64::from_bits(t), spec)
            })
            .collect();
        last_fragments = state.last_fragments;
        wall_before = state.wall_before;
        history = CsvTable::from_text(state.history, cols.len());
        for (trace, text) in visar.iter_mut().zip(state.visar) {
            *trace = CsvTable::from_text(text, 2);
        }
    }
    let e0 = e0;
    let mut last_checkpoint = (sim.step, Instant::now());
    let mut min_dt = f64::INFINITY;
    let mut max_energy_error: f64 = 0.0;

    let bar = if options.progress {
        let b = ProgressBar::new(1000);
        b.set_style(
            ProgressStyle::with_template("{prefix:>18} [{bar:30}] {percent:>3}% t={msg} eta {eta}")
                .unwrap()
                .progress_chars("=> "),
        );
        b.set_prefix(
            options
                .label
                .clone()
                .unwrap_or_else(|| spec.case.name.clone()),
        );
        b
    } else {
        ProgressBar::hidden()
    };

    let record_history = |sim: &Simulation<D>,
                          history: &mut CsvTable,
                          visar: &mut Vec<CsvTable>,
                          max_kinetic: &mut f64| {
        let e = sim.energy();
        *max_kinetic = max_kinetic.max(e.kinetic);
        let scale = energy_scale(e0, e.boundary_work, *max_kinetic);
        let err = (e.total() - e0 - e.boundary_work) / scale;
        let mut row = vec![
            sim.time,
            e.kinetic,
            e.internal,
            e.boundary_work,
            e.total(),
            err,
            sim.last_vote.dt,
            sim.min_pair_distance(),
        ];
        for (p, trace) in probes.iter().zip(visar.iter_mut()) {
            for k in 0..D {
                row.push(
                    Probe {
                        component: ProbeComponent::Axis(k),
                        ..p.clone()
                    }
                    .sample(&sim.state),
                );
            }
            trace.row(&[sim.time, p.sample(&sim.state)]);
        }
        history.row(&row);
        err
    };

    // Fragments are sought among the materials that carry flaws (all, unless the
    // case's damage.materials names some): the expanding tube's, not its Lexan's.
    let breakable: Vec<bool> = case
        .materials
        .keys()
        .map(|name| {
            spec.damage
                .as_ref()
                .is_none_or(|d| d.materials.is_empty() || d.materials.iter().any(|m| m == name))
        })
        .collect();
    let mut failure = None;
    let eps = 1e-12 * t_end;
    loop {
        while next_snapshot < snapshot_times.len()
            && snapshot_times[next_snapshot] <= sim.time + eps
        {
            let snapshot = snapshot_ref(next_snapshot, sim.time, spec);
            let labels = if damage_on {
                let (fragments, labels) = fragments_of(&sim, &breakable);
                let frag_file = fragments_file(next_snapshot);
                write_fragments::<D>(&fragments, &out_dir.join(&frag_file))?;
                last_fragments = Some(frag_file);
                Some(labels)
            } else {
                None
            };
            let fields = crate::snapshot::Fields::of(&sim, strength, labels.as_deref());
            if spec.output.writes(OutputFormat::Csv) {
                fields.write_csv(&out_dir.join(&snapshot.file))?;
            }
            if let Some(file) = &snapshot.parquet {
                fields.write_parquet(&out_dir.join(file))?;
            }
            snapshots.push(snapshot);
            if let Some(file) = &snapshots[next_snapshot].vtk {
                fields.write_vtu(&out_dir.join(file))?;
                // The series so far: a stopped run still opens as one.
                crate::snapshot::write_pvd(out_dir, &snapshots)?;
            }
            next_snapshot += 1;
        }
        if next_history <= sim.time + eps {
            max_energy_error = max_energy_error
                .max(record_history(&sim, &mut history, &mut visar, &mut max_kinetic).abs());
            next_history += history_dt;
        }
        if sim.time >= t_end - eps {
            break;
        }
        let due_steps = options
            .checkpoint_every_steps
            .is_some_and(|n| sim.step >= last_checkpoint.0 + n);
        let due_time = options
            .checkpoint_every_minutes
            .is_some_and(|m| last_checkpoint.1.elapsed().as_secs_f64() >= 60.0 * m);
        if due_steps || due_time {
            let state = LoopState {
                next_snapshot,
                next_history: next_history.to_bits(),
                max_kinetic: max_kinetic.to_bits(),
                e0: e0.to_bits(),
                snapshots: snapshots
                    .iter()
                    .map(|s| (s.time.to_bits(), s.file.clone()))
                    .collect(),
                last_fragments: last_fragments.clone(),
                wall_before: wall_before + started.elapsed().as_secs_f64(),
                history: history.text().to_string(),
                visar: visar.iter().map(|v| v.text().to_string()).collect(),
            };
            write_checkpoint(out_dir, &identity, &state, &sim.checkpoint())?;
            last_checkpoint = (sim.step, Instant::now());
        }
        let target = [
            snapshot_times.get(next_snapshot).cloned().unwrap_or(t_end),
            next_history,
            t_end,
        ]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
        // The physics' own step, before any cut to land on an output time.
        min_dt = min_dt.min(sim.proposed_dt());
        match sim.step(target - sim.time) {
            Ok(_) => {}
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
        if (sim.time - target).abs() <= eps {
            sim.time = target;
        }
        bar.set_position((1000.0 * sim.time / t_end) as u64);
        bar.set_message(format!("{:.3e} s", sim.time));
    }
    bar.finish_and_clear();
    if failure.is_some() {
        max_energy_error = max_energy_error
            .max(record_history(&sim, &mut history, &mut visar, &mut max_kinetic).abs());
    }
    history.write(&out_dir.join("history.csv"))?;
    for (p, trace) in probes.iter().zip(&visar) {
        trace.write(&out_dir.join(shatter_validation::visar_file(&p.name)))?;
    }

    let wall = wall_before + started.elapsed().as_secs_f64();
    if failure.is_none() {
        // A finished run needs no checkpoint; a failed one keeps it for inspection.
        let _ = std::fs::remove_file(out_dir.join("checkpoint.bin"));
    }
    let threads = rayon::current_num_threads();
    let n = sim.state.len();
    let pss = n as f64 * sim.step as f64 / wall.max(1e-9);
    let e = sim.energy();
    let scale = energy_scale(e0, e.boundary_work, max_kinetic);
    // Every file of the record with its size and checksum, read back from disk
    // (summary.json itself, holding the list, is not in it).
    let mut files = vec!["case.toml".to_string()];
    if flaw_record.is_some() {
        files.push(shatter_validation::FLAWS_FILE.into());
    }
    for (k, s) in snapshots.iter().enumerate() {
        files.extend(s.files().into_iter().map(String::from));
        if damage_on {
            files.push(fragments_file(k));
        }
    }
    let vtk_series = if spec.output.writes(OutputFormat::Vtk) {
        // Also when the run stopped before its first snapshot: an empty series.
        crate::snapshot::write_pvd(out_dir, &snapshots)?;
        files.push(crate::snapshot::PVD_FILE.into());
        Some(crate::snapshot::PVD_FILE.to_string())
    } else {
        None
    };
    files.push("history.csv".into());
    files.extend(
        probes
            .iter()
            .map(|p| shatter_validation::visar_file(&p.name)),
    );
    let manifest = shatter_validation::manifest::manifest_of(out_dir, &files)?;
    let summary = RunSummary {
        case: spec.case.name.clone(),
        dimension: D as u32,
        n_particles: n as u64,
        steps: sim.step,
        wall_seconds: wall,
        particle_steps_per_second: pss,
        threads: threads as u32,
        git_commit: crate::provenance::git_commit(),
        snapshots,
        checks: Vec::new(),
        case_file: case.path.display().to_string(),
        case_spec: spec.clone(),
        end_time: t_end,
        energy: EnergyRecord {
            initial_total: e0,
            final_total: e.total(),
            kinetic: e.kinetic,
            internal: e.internal,
            boundary_work: e.boundary_work,
            scale,
            relative_error: (e.total() - e0 - e.boundary_work) / scale,
        },
        error: failure.as_ref().map(|f| f.to_string()),
        flaw_volume: flaw_record.map(|(volume, _)| volume),
        flaws: flaw_record.map(|_| shatter_validation::FLAWS_FILE.to_string()),
        fragments: last_fragments.clone(),
        history: "history.csv".into(),
        initial_dt: sim.initial_dt,
        manifest,
        materials: case.materials.clone(),
        mean_neighbours: sim.mean_neighbours(),
        monitor: MonitorRecord {
            outcome: failure
                .as_ref()
                .map_or("completed", |f| f.kind())
                .to_string(),
            min_dt_over_initial: min_dt / sim.initial_dt,
            max_energy_error,
            warnings: sim
                .warnings
                .iter()
                .map(|w| MonitorWarningRecord {
                    kind: w.kind.to_string(),
                    first: w.first.clone(),
                    count: w.count,
                })
                .collect(),
            density_clamps: sim.density_clamps,
        },
        n_flaws: flaw_record.map(|(_, count)| count as u64),
        outcome: if failure.is_some() {
            Outcome::Failed
        } else {
            Outcome::Completed
        },
        packages: spec.physics.packages.clone(),
        particle_steps_per_second_per_core: pss / threads as f64,
        spacing: shatter_cases::build::base_spacing(spec).0,
        time_reached: sim.time,
        variant: case.variant.clone(),
        vtk_series,
    };
    write_summary(out_dir, &summary)?;
    drop(lock);
    Ok(RunOutcome {
        dir: out_dir.to_path_buf(),
        summary,
        failure,
    })
}

/// The energy against which conservation is measured: the initial total, the
/// boundary work, or (for a body started at rest and energy zero) the largest
/// kinetic energy seen.
fn energy_scale(e0: f64, boundary_work: f64, max_kinetic: f64) -> f64 {
    let s = e0.abs().max(boundary_work.abs());
    if s > 0.0 {
        s
    } else {
        max_kinetic.max(f64::MIN_POSITIVE)
    }
}

pub fn write_summary(dir: &Path, summary: &RunSummary) -> Result<(), WriteError> {
    let text = serde_json::to_string_pretty(summary).expect("summary serialises");
    write_atomic(&dir.join("summary.json"), text.as_bytes())
}

/// The files of snapshot `k` at `time` in the case's formats: the table `file` is
/// the CSV, or the Parquet file when no CSV is written.
fn snapshot_ref(k: usize, time: f64, spec: &shatter_cases::spec::CaseSpec) -> SnapshotRef {
    let out = &spec.output;
    let parquet = out
        .writes(OutputFormat::Parquet)
        .then(|| format!("snapshot_{k:03}.parquet"));
    SnapshotRef {
        time,
        file: if out.writes(OutputFormat::Csv) {
            format!("snapshot_{k:03}.csv")
        } else {
            parquet.clone().expect("the case lists csv or parquet")
        },
        parquet,
        vtk: out
            .writes(OutputFormat::Vtk)
            .then(|| format!("snapshot_{k:03}.vtu")),
    }
}

/// The fragment table of snapshot `k`.
fn fragments_file(k: usize) -> String {
    format!("fragments_{k:03}.csv")
}

/// Fragments (friends-of-friends over nodes below the damage threshold) of the
/// current state, heaviest first, and each node's fragment index (by state index).
fn fragments_of<const D: usize>(
    sim: &Simulation<D>,
    breakable: &[bool],
) -> (Vec<shatter_solver::fragments::Fragment>, Vec<Option<u32>>) {
    use shatter_solver::fragments::{DEFAULT_DAMAGE_THRESHOLD, find_fragments, linking_length};
    let s = &sim.state;
    // Nodes of other materials count as fully damaged: never in a fragment.
    let damage: Vec<f64> = (0..s.len())
        .map(|i| {
            if breakable
                .get(s.material[i] as usize)
                .copied()
                .unwrap_or(true)
            {
                s.damage[i]
            } else {
                1.0
            }
        })
        .collect();
    find_fragments(
        &s.position,
        &s.velocity,
        &s.mass,
        &s.smoothing_length,
        &damage,
        &s.id,
        DEFAULT_DAMAGE_THRESHOLD,
        linking_length(&sim.physics),
    )
}

/// The fragment table: one row per fragment, heaviest first.
fn write_fragments<const D: usize>(
    fragments: &[shatter_solver::fragments::Fragment],
    path: &Path,
) -> Result<(), WriteError> {
    let axes = ["x", "y", "z"];
    let vel = ["vx", "vy", "vz"];
    let mut cols: Vec<&str> = vec!["fragment", "mass", "nodes"];
    cols.extend_from_slice(&axes[..D]);
    cols.extend_from_slice(&vel[..D]);
    cols.extend_from_slice(&["xmin", "xmax"]);
    let mut t = CsvTable::new(&cols);
    for (k, f) in fragments.iter().enumerate() {
        let mut row = vec![k as f64, f.mass, f.nodes as f64];
        row.extend_from_slice(&f.centre_of_mass);
        row.extend_from_slice(&f.velocity);
        row.extend_from_slice(&[f.axis_extent.0, f.axis_extent.1]);
        t.row(&row);
    }
    t.write(path)
}
