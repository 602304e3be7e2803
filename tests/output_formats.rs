//! Snapshots in every format: a 2-D tensile rod (damage, fragments) and an (r, z)
//! Taylor rod written as CSV, Parquet and VTK read back — Parquet with polars, the
//! `.vtu` files with vtkio, the `.pvd` series by its elements — field by field
//! against the CSV; the checks read the Parquet tables; a resumed run writes the
//! same bytes in every format as one run straight through at another thread count;
//! and VTK's own reader (python3-vtk9) opens the series of a short 2-D run.

use crate::common::{case_file, scratch};
use shatter::runner::{RunOptions, run_case};
use shatter_validation::{RunSummary, Snapshot, SnapshotRef, read_snapshot, read_summary};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use vtkio::model::{Attribute, CellType, DataSet, IOBuffer, Piece, VertexNumbers};

const ALL_FORMATS: &str = "output.formats=[\"csv\", \"vtk\", \"parquet\"]";

/// Runs `case` (quick tier) in process with `overrides` into a fresh scratch folder.
fn run(case: &str, tag: &str, overrides: &[&str]) -> (PathBuf, RunSummary) {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let loaded = shatter::load::load_case(&case_file(case), Some("quick"), &overrides)
        .expect("the case loads");
    let dir = scratch(&format!("formats-{tag}"));
    let outcome = run_case(&loaded, &dir, &RunOptions::default()).expect("the run is recorded");
    assert!(outcome.failure.is_none(), "{case}: {:?}", outcome.failure);
    let summary = read_summary(&dir).unwrap();
    (dir, summary)
}

/// The f64 values of a vtkio buffer.
fn floats(buf: &IOBuffer) -> Vec<f64> {
    match buf {
        IOBuffer::F64(v) => v.clone(),
        IOBuffer::U32(v) => v.iter().map(|&x| x as f64).collect(),
        IOBuffer::I32(v) => v.iter().map(|&x| x as f64).collect(),
        other => panic!("unexpected VTK buffer type {:?}", other.scalar_type()),
    }
}

/// The `.vtu` of one snapshot: number of points, points (3 per particle), cell
/// types, and the point data by name with its component count.
struct Vtu {
    points: Vec<f64>,
    cells: usize,
    all_vertices: bool,
    data: Vec<(String, u32, Vec<f64>)>,
}

fn read_vtu(path: &Path) -> Vtu {
    let vtk = vtkio::Vtk::import(path).unwrap_or_else(|e| panic!("{path:?}: {e:?}"));
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("{path:?} is not an unstructured grid");
    };
    assert_eq!(pieces.len(), 1, "one piece");
    let Piece::Inline(piece) = pieces.into_iter().next().unwrap() else {
        panic!("{path:?}: the piece is inline");
    };
    let (connectivity, offsets) = match &piece.cells.cell_verts {
        VertexNumbers::XML {
            connectivity,
            offsets,
        } => (connectivity.clone(), offsets.clone()),
        VertexNumbers::Legacy { .. } => panic!("XML cells expected"),
    };
    let cells = piece.cells.types.len();
    // One cell per point, cell k holding point k alone.
    let one_each = connectivity.iter().copied().eq(0..cells as u64)
        && offsets.iter().copied().eq(1..=cells as u64);
    let data = piece
        .data
        .point
        .iter()
        .map(|a| match a {
            Attribute::DataArray(d) => (d.name.clone(), d.elem.num_comp(), floats(&d.data)),
            Attribute::Field { name, .. } => panic!("unexpected field data {name}"),
        })
        .collect();
    Vtu {
        points: floats(&piece.points),
        cells,
        all_vertices: one_each && piece.cells.types.iter().all(|t| *t == CellType::Vertex),
        data,
    }
}

impl Vtu {
    fn field(&self, name: &str, components: u32) -> &[f64] {
        let (_, n, v) = self
            .data
            .iter()
            .find(|(n, _, _)| n == name)
            .unwrap_or_else(|| panic!("no point data `{name}`"));
        assert_eq!(*n, components, "`{name}` has {components} components");
        v
    }
}

/// The `(time, file)` elements of a `.pvd` collection.
fn pvd_entries(path: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    let attr = |tag: &str, name: &str| -> String {
        let key = format!("{name}=\"");
        let start = tag
            .find(&key)
            .unwrap_or_else(|| panic!("no {name} in {tag}"))
            + key.len();
        tag[start..start + tag[start..].find('"').unwrap()].to_string()
    };
    text.split("<DataSet ")
        .skip(1)
        .map(|tag| {
            let tag = &tag[..tag.find("/>").unwrap()];
            (attr(tag, "timestep").parse().unwrap(), attr(tag, "file"))
        })
        .collect()
}

/// Every field of every snapshot of `dir` in Parquet and VTK equals the CSV's (the
/// CSV's text reads back to the very f64, so "to rounding" is exact here); the
/// `.pvd` lists each `.vtu` at its snapshot's time; the manifest lists every file.
fn assert_formats_agree(dir: &Path, summary: &RunSummary, dimension: usize) {
    let manifest: Vec<String> = summary.manifest.iter().cloned().map(|e| e.file).collect();
    shatter_validation::verify_record(dir, summary).expect("the record verifies");
    assert!(summary.snapshots.len() >= 2, "several snapshots to compare");
    assert_eq!(
        summary.vtk_series.as_deref(),
        Some(shatter::snapshot::PVD_FILE)
    );
    assert!(manifest.iter().any(|f| f == shatter::snapshot::PVD_FILE));
    let series = pvd_entries(&dir.join(shatter::snapshot::PVD_FILE));
    assert_eq!(
        series.len(),
        summary.snapshots.len(),
        "one series entry per snapshot"
    );
    for (s, (time, file)) in summary.snapshots.iter().zip(&series) {
        assert_eq!(*time, s.time, "the .pvd time is the snapshot's");
        assert_eq!(Some(file), s.vtk.as_ref());
        for f in s.files() {
            assert!(manifest.iter().any(|m| m == f), "{f} is in the manifest");
        }
        let csv = read_snapshot(dir.join(&s.file)).unwrap();
        assert!(s.file.ends_with(".csv"));
        let n = csv.n_rows();
        assert!(n > 0);

        // Parquet: the same names in the same order, typed, the same values.
        let df = shatter::table::read_parquet(&dir.join(s.parquet.as_ref().unwrap())).unwrap();
        let names: Vec<String> = df.columns().iter().map(|c| c.name().to_string()).collect();
        assert_eq!(names, csv.columns, "{}: the CSV's columns", s.file);
        let parquet =
            shatter::snapshot::read_parquet_snapshot(&dir.join(s.parquet.as_ref().unwrap()))
                .unwrap();
        for c in df.columns() {
            let expected = match c.name().as_str() {
                "material" | "id" => polars::prelude::DataType::UInt64,
                "fragment" => polars::prelude::DataType::Int64,
                _ => polars::prelude::DataType::Float64,
            };
            assert_eq!(c.dtype(), &expected, "type of `{}`", c.name());
        }
        for name in &csv.columns {
            let (a, b) = (csv.column(name).unwrap(), parquet.column(name).unwrap());
            assert!(
                a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                "{}: `{name}` differs between CSV and Parquet",
                s.file
            );
        }

        // VTK: positions and velocities as 3-vectors padded with 0, the deviatoric
        // stress as a 3×3 tensor completed trace-free, the scalars by their names.
        let vtu = read_vtu(&dir.join(s.vtk.as_ref().unwrap()));
        assert_eq!(vtu.cells, n, "one cell per particle");
        assert!(vtu.all_vertices, "each cell a VTK_VERTEX of its own point");
        let col = |name: &str| csv.column(name).unwrap();
        let axes = ["x", "y", "z"];
        let vel = ["vx", "vy", "vz"];
        let velocity = vtu.field("velocity", 3);
        for i in 0..n {
            for k in 0..3 {
                let (p, v) = if k < dimension {
                    (col(axes[k])[i], col(vel[k])[i])
                } else {
                    (0.0, 0.0)
                };
                assert_eq!(vtu.points[3 * i + k], p, "point {i} axis {k}");
                assert_eq!(velocity[3 * i + k], v, "velocity {i} axis {k}");
            }
        }
        if csv.column("sxx").is_some() {
            assert_tensor_agrees(vtu.field("deviatoric_stress", 9), &csv, dimension);
        }
        let tensor_or_vector = [
            "x", "y", "z", "vx", "vy", "vz", "sxx", "syy", "szz", "sxy", "sxz", "syz",
        ];
        for name in csv
            .columns
            .iter()
            .filter(|c| !tensor_or_vector.contains(&c.as_str()))
        {
            assert_eq!(vtu.field(name, 1), col(name), "{}: `{name}` in VTK", s.file);
        }
    }
}

/// The VTK tensor of every particle against the CSV's components: symmetric, the
/// in-plane block the CSV's, the out-of-plane diagonal the trace-free completion
/// (S_yy = S_zz = -S_xx/2 in 1-D, S_zz = -(S_xx + S_yy) in 2-D), no out-of-plane shear.
fn assert_tensor_agrees(tensor: &[f64], csv: &Snapshot, dimension: usize) {
    let names = [
        ["sxx", "sxy", "sxz"],
        ["sxy", "syy", "syz"],
        ["sxz", "syz", "szz"],
    ];
    for i in 0..csv.n_rows() {
        let t = &tensor[9 * i..9 * i + 9];
        let s = |a: usize, b: usize| csv.column(names[a][b]).unwrap()[i];
        let out_of_plane = match dimension {
            1 => -0.5 * s(0, 0),
            2 => -(s(0, 0) + s(1, 1)),
            _ => f64::NAN,
        };
        for a in 0..3 {
            for b in 0..3 {
                let expected = if a < dimension && b < dimension {
                    s(a, b)
                } else if a == b {
                    out_of_plane
                } else {
                    0.0
                };
                assert_eq!(t[3 * a + b], expected, "particle {i}: S[{a}][{b}]");
            }
        }
    }
}

/// The 2-D rod (with damage: the fragment column), the (r, z) Taylor rod and the 1-D
/// flyer plate at their quick tiers, cut short, with three snapshots each in every
/// format.
#[test]
fn rod_taylor_and_flyer_snapshots_agree_in_csv_parquet_and_vtk() {
    let (rod, rod_summary) = run(
        "tensile_rod",
        "rod",
        &["time.end=40e-6", "time.snapshots=[0.0, 20e-6]", ALL_FORMATS],
    );
    assert_formats_agree(&rod, &rod_summary, 2);
    let last = read_snapshot(rod.join(&rod_summary.snapshots[2].file)).unwrap();
    let fragment = last.column("fragment").expect("the rod records fragments");
    let fragments = shatter_validation::read_time_series_csv(rod.join("fragments_002.csv"))
        .unwrap()
        .n_rows();
    assert!(
        fragment.iter().all(|&f| f >= -1.0 && f < fragments as f64),
        "every fragment index is a row of fragments_002.csv or -1"
    );
    assert!(fragments >= 1, "the intact rod is one fragment");

    let (taylor, taylor_summary) = run(
        "taylor_anvil",
        "taylor",
        &["time.end=6e-6", "time.snapshots=[0.0, 3e-6]", ALL_FORMATS],
    );
    assert_eq!(
        taylor_summary.case_spec.case.geometry,
        shatter_cases::spec::GeometryName::Axisymmetric
    );
    assert_formats_agree(&taylor, &taylor_summary, 2);
    // In (r, z) the points are (r, z, 0): every x is a radius.
    let vtu = read_vtu(&taylor.join(taylor_summary.snapshots[2].vtk.as_ref().unwrap()));
    assert!(vtu.points.chunks(3).all(|p| p[0] >= 0.0 && p[2] == 0.0));

    // 1-D with strength: the flyer plate, points (x, 0, 0), S_yy = S_zz = -S_xx/2.
    let (flyer, flyer_summary) = run(
        "flyer_plate",
        "flyer",
        &[
            "time.end=0.4e-6",
            "time.snapshots=[0.0, 0.2e-6]",
            ALL_FORMATS,
        ],
    );
    assert_formats_agree(&flyer, &flyer_summary, 1);
}

/// The checks read the Parquet tables where the run wrote them, and find what the CSV
/// gives; a snapshot recorded as Parquet only is read without a CSV.
#[test]
fn checks_from_parquet_equal_checks_from_csv() {
    let (dir, summary) = run(
        "tensile_rod",
        "checks",
        &["time.end=40e-6", "output.formats=[\"csv\", \"parquet\"]"],
    );
    let from_csv = shatter_validation::verification::analyse(&dir).unwrap();
    let from_parquet = shatter::analysis::check_run(&dir).unwrap();
    assert!(!from_csv.is_empty());
    // Compared through their Debug text: a report check's tolerance is NaN, unequal to
    // itself under ==.
    let text = |c: &[shatter_validation::Check]| format!("{c:?}");
    assert_eq!(text(&from_csv), text(&from_parquet));
    let last = summary.snapshots.last().unwrap();
    let parquet_only = SnapshotRef {
        file: "no-such-file.csv".into(),
        ..last.clone()
    };
    let a = shatter::snapshot::read_recorded(&dir, &parquet_only).expect("read from Parquet");
    let b: Snapshot = read_snapshot(dir.join(&last.file)).unwrap();
    assert_eq!(a.columns, b.columns);
    assert_eq!(a.n_rows(), b.n_rows());

    // Without CSV the table is the Parquet file, and the checks are the same.
    let (dir, summary) = run(
        "tensile_rod",
        "checks-parquet-only",
        &["time.end=40e-6", "output.formats=[\"parquet\"]"],
    );
    let last = summary.snapshots.last().unwrap();
    assert!(last.file.ends_with(".parquet") && last.parquet.as_ref() == Some(&last.file));
    assert!(!dir.join(last.file.replace(".parquet", ".csv")).exists());
    assert_eq!(
        text(&shatter::analysis::check_run(&dir).unwrap()),
        text(&from_parquet)
    );
}

/// The rod at 100×25 to 100 µs in every format, checkpointed every 20 steps and
/// killed once a checkpoint exists, then resumed: every file of its manifest has the
/// bytes of the same run made straight through on one thread.
#[test]
fn a_resumed_run_writes_every_format_byte_identical() {
    let base = scratch("formats-resume");
    let args = [
        "run",
        "tensile_rod",
        "--quiet",
        "--set",
        "time.end=100e-6",
        "--set",
        "time.snapshots=[0.0, 30e-6, 60e-6]",
        "--set",
        ALL_FORMATS,
    ];
    let shatter = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_shatter"));
        c.stdout(Stdio::null()).stderr(Stdio::piped());
        c
    };
    let resumed = base.join("resumed");
    let mut child = shatter()
        .args(args)
        .args(["--checkpoint-every", "20", "--out"])
        .arg(&resumed)
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    // Past the first snapshots, so that the resumed run carries written ones along.
    while !(resumed.join("checkpoint.bin").exists() && resumed.join("snapshot_001.vtu").exists())
        && child.try_wait().unwrap().is_none()
    {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no checkpoint came"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let _ = child.kill();
    let _ = child.wait();
    assert!(
        resumed.join("checkpoint.bin").exists(),
        "the run was killed before it finished"
    );
    let o = shatter()
        .args(args)
        .args(["--resume", "--out"])
        .arg(&resumed)
        .output()
        .unwrap();
    // Exit 1 is a finished run whose gates failed (the rod cut short is unbroken).
    crate::common::assert_finished(&o);
    let straight = base.join("straight");
    let o = shatter()
        .args(["--threads", "1"])
        .args(args)
        .arg("--out")
        .arg(&straight)
        .output()
        .unwrap();
    // Exit 1 is a finished run whose gates failed (the rod cut short is unbroken).
    crate::common::assert_finished(&o);
    let summary = read_summary(&straight).unwrap();
    let files: Vec<String> = summary.manifest.iter().cloned().map(|e| e.file).collect();
    for ext in [".csv", ".parquet", ".vtu", ".pvd"] {
        assert!(
            files.iter().any(|f| f.ends_with(ext)),
            "a {ext} in the manifest"
        );
    }
    for file in &files {
        assert!(
            std::fs::read(resumed.join(file)).unwrap()
                == std::fs::read(straight.join(file)).unwrap(),
            "{file} differs after the resume"
        );
    }
    assert_eq!(read_summary(&resumed).unwrap().snapshots, summary.snapshots);
}

/// An interpreter whose Python imports `vtk`: Debian's /usr/bin/python3 first (where
/// python3-vtk9 installs), then `python3` on the PATH.
fn python_with_vtk() -> Option<PathBuf> {
    ["/usr/bin/python3", "python3"]
        .into_iter()
        .map(PathBuf::from)
        .find(|p| {
            Command::new(p)
                .args(["-c", "import vtk"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .is_ok_and(|s| s.success())
        })
}

/// Reads a `.pvd` series with VTK's own XML reader: the times and files from the
/// collection, each `.vtu` through vtkXMLUnstructuredGridReader; prints per entry
/// `time points cells min max` of the point data `field`.
const VTK_READER: &str = r#"
import sys, os, xml.etree.ElementTree as ET
import vtk
pvd, field = sys.argv[1], sys.argv[2]
for ds in ET.parse(pvd).getroot().iter("DataSet"):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(os.path.dirname(pvd), ds.get("file")))
    r.Update()
    if r.GetErrorCode() != 0:
        sys.exit("vtk cannot read " + ds.get("file"))
    g = r.GetOutput()
    lo, hi = g.GetPointData().GetArray(field).GetRange()
    print(ds.get("timestep"), g.GetNumberOfPoints(), g.GetNumberOfCells(), repr(lo), repr(hi))
"#;

/// VTK's own reader opens the series of a short 2-D rod: per snapshot its time, its
/// particle count and the range of the density are the run's own (summary.json, and
/// the CSV snapshot). Where python3-vtk9 is absent the test says it skipped; under
/// CI (`CI=true`, where .ci/run installs it) its absence is a failure.
#[test]
fn vtk_reads_the_series_of_a_2d_run() {
    let Some(python) = python_with_vtk() else {
        let why =
            "no python3 with the vtk module (apt-get install -y python3-vtk9; .ci/run does this)";
        assert!(
            std::env::var("CI").map_or(true, |v| v != "true"),
            "vtk_reads_the_series_of_a_2d_run under CI: {why}"
        );
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr().lock(),
            "SKIPPED vtk_reads_the_series_of_a_2d_run: {why}"
        );
        return;
    };
    let (dir, summary) = run(
        "tensile_rod",
        "vtk-reader",
        &[
            "time.end=20e-6",
            "time.snapshots=[0.0, 10e-6]",
            "output.formats=[\"csv\", \"vtk\"]",
        ],
    );
    let out = Command::new(&python)
        .args(["-c", VTK_READER])
        .arg(dir.join(shatter::snapshot::PVD_FILE))
        .arg("rho")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), summary.snapshots.len(), "{stdout}");
    for (line, s) in lines.iter().zip(&summary.snapshots) {
        let f: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(f[0].parse::<f64>().unwrap(), s.time);
        let (points, cells): (u64, u64) = (f[1].parse().unwrap(), f[2].parse().unwrap());
        assert_eq!((points, cells), (summary.n_particles, summary.n_particles));
        let rho = read_snapshot(dir.join(&s.file)).unwrap();
        let rho = rho.column("rho").unwrap();
        let lo = rho.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = rho.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        // Python's repr of a double reads back to the same double.
        assert_eq!(f[3].parse::<f64>().unwrap(), lo);
        assert_eq!(f[4].parse::<f64>().unwrap(), hi);
    }
    let (_, last) = lines.last().unwrap().split_once(' ').unwrap();
    let f: Vec<f64> = last
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert!(
        f[3] > f[2],
        "the stretched rod's density has a range: {line:?}",
        line = lines.last()
    );
}
