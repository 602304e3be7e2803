//! Bad input, fuzzed (robustness issue): arbitrary bytes and mutated valid files into
//! the case loader, the record's CSV readers and the reference-data readers. None
//! may panic or hang: each input must return (Ok or an error) within a second, and
//! the whole run within its budget.
//!
//! CI runs `SHATTER_FUZZ_CASES` inputs per target (default 3000: about 5 s); a
//! longer run: `SHATTER_FUZZ_CASES=1000000 cargo test --release --test acceptance fuzz`.

use crate::common::{root, scratch};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use shatter_validation::Snapshot;
use shatter_validation::reference::{parse_fragment_masses, parse_visar_trace};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Inputs per target.
fn cases() -> u32 {
    std::env::var("SHATTER_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000)
}

/// A slower input than this is a hang.
const PER_INPUT: Duration = Duration::from_secs(1);

/// Runs `strategy` through `body` for `cases()` inputs on a worker thread, failing if
/// an input panics, takes longer than `PER_INPUT`, or the run never finishes (then
/// the input in flight is shown).
fn fuzz<S>(name: &str, strategy: S, body: fn(&S::Value))
where
    S: Strategy + Send + 'static,
    S::Value: std::fmt::Debug + Clone + Send + 'static,
{
    let n = cases();
    let current: Arc<Mutex<Option<String>>> = Arc::new(Mutex::new(None));
    let seen = current.clone();
    let (tx, rx) = std::sync::mpsc::channel();
    let name_owned = name.to_string();
    std::thread::spawn(move || {
        let mut runner = TestRunner::new(Config {
            cases: n,
            failure_persistence: None,
            // Shrinking re-runs inputs; keep it short.
            max_shrink_iters: 200,
            ..Config::default()
        });
        let result = runner.run(&strategy, |input| {
            *seen.lock().unwrap() = Some(format!("{input:?}"));
            let t0 = Instant::now();
            let caught = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| body(&input)));
            if caught.is_err() {
                return Err(TestCaseError::fail("panicked"));
            }
            let took = t0.elapsed();
            if took > PER_INPUT {
                return Err(TestCaseError::fail(format!("took {took:?}")));
            }
            Ok(())
        });
        let _ = tx.send(result.map_err(|e| format!("{name_owned}: {e}")));
    });
    // Generous: a per-input budget for every input would be far too long.
    let budget = Duration::from_secs(60) + PER_INPUT * (n / 100).max(1);
    match rx.recv_timeout(budget) {
        Ok(Ok(())) => {}
        Ok(Err(e)) => panic!("{e}"),
        Err(_) => panic!(
            "{name}: no result within {budget:?}: a hang, on input {}",
            current.lock().unwrap().clone().unwrap_or_default()
        ),
    }
}

/// Tokens a mutation may insert: TOML structure, extreme numbers, known keys.
const TOKENS: &[&str] = &[
    "-",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "1e-320",
    "[",
    "]",
    "=",
    "\"",
    "'",
    "\n",
    "{",
    "}",
    ".",
    ",",
    "#",
    "\\",
    "[[bodies]]\n",
    "[[boundaries]]\n",
    "[loading]\n",
    "kind = \"radial_inflow\"\n",
    "jitter = 0.49\n",
    "seed = 18446744073709551615\n",
    "99999999999",
    "999999999999999999999",
    "nx = 0\n",
    "[tiers.quick]\n",
    "\u{0}",
    "\u{feff}",
    "é",
    "true",
    "[]",
];

#[derive(Clone, Debug)]
enum Mutation {
    Replace(usize, u8),
    Insert(usize, u8),
    Delete(usize, usize),
    Token(usize, usize),
    DuplicateLine(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Replace(p, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Insert(p, b)),
        (any::<usize>(), 1usize..40).prop_map(|(p, n)| Mutation::Delete(p, n)),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(p, t)| Mutation::Token(p, t)),
        any::<usize>().prop_map(Mutation::DuplicateLine),
    ]
}

fn mutate(mut bytes: Vec<u8>, mutations: &[Mutation]) -> Vec<u8> {
    for m in mutations {
        let len = bytes.len();
        let at = |p: usize| if len == 0 { 0 } else { p % (len + 1) };
        match *m {
            Mutation::Replace(p, b) if len > 0 => bytes[p % len] = b,
            Mutation::Replace(..) => {}
            Mutation::Insert(p, b) => bytes.insert(at(p), b),
            Mutation::Delete(p, n) => {
                let s = at(p).min(len);
                bytes.drain(s..(s + n).min(len));
            }
            Mutation::Token(p, t) => {
                let s = at(p);
                bytes.splice(s..s, TOKENS[t].bytes());
            }
            Mutation::DuplicateLine(p) => {
                let text = bytes.clone();
                let lines: Vec<&[u8]> = text.split(|&b| b == b'\n').collect();
                let k = p % lines.len();
                let mut out = Vec::new();
                for (i, l) in lines.iter().enumerate() {
                    out.extend_from_slice(l);
                    out.push(b'\n');
                    if i == k {
                        out.extend_from_slice(l);
                        out.push(b'\n');
                    }
                }
                bytes = out;
            }
        }
    }
    bytes
}

/// The shipped case files, as seeds for the mutations.
fn shipped_cases() -> Vec<Vec<u8>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("cases"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml") && !p.ends_with("materials.toml"))
        .collect();
    files.sort();
    files.push(root().join("tests/bad_cases/valid.toml"));
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

thread_local! {
    static CASE_FILE: PathBuf = {
        let dir = scratch(&format!("fuzz-{:?}", std::thread::current().id()).replace(['(', ')'], ""));
        dir.join("case.toml")
    };
}

/// Writes `bytes` as a case file and loads it plain, at the quick tier and with an
/// override; any result but a panic is fine.
fn load_bytes(bytes: &[u8]) {
    CASE_FILE.with(|path| {
        std::fs::write(path, bytes).unwrap();
        let _ = shatter::load::load_case(path, None, &[]);
        let _ = shatter::load::load_case(path, Some("quick"), &["time.end=1e-3".into()]);
    });
}

#[test]
fn case_loader_survives_arbitrary_bytes() {
    fuzz(
        "case loader, arbitrary bytes",
        proptest::collection::vec(any::<u8>(), 0..2048),
        |b| load_bytes(b),
    );
}

#[test]
fn case_loader_survives_mutated_case_files() {
    let seeds = shipped_cases();
    assert!(seeds.len() >= 10, "{} seed files", seeds.len());
    let strategy = (
        proptest::sample::select(seeds),
        proptest::collection::vec(mutation(), 1..8),
    )
        .prop_map(|(seed, ms)| mutate(seed, &ms));
    fuzz("case loader, mutated case files", strategy, |b| {
        load_bytes(b)
    });
}

/// Overrides are input too: `--set KEY=VALUE` with keys and values from the case
/// schema's vocabulary and arbitrary text.
#[test]
fn case_loader_survives_arbitrary_overrides() {
    let keys = proptest::sample::select(vec![
        "resolution.nx",
        "resolution.ny",
        "time.end",
        "bodies.0.jitter",
        "bodies.0.seed",
        "bodies.0.shape.radius",
        "bodies.0.shape",
        "loading.speed",
        "loading.kind",
        "loading",
        "physics.packages",
        "numerics.cfl",
        "bodies.9.density",
        "tiers",
        "output.probes.0.region.max",
        "boundaries.0.normal",
        "materials.x.eos",
        "",
    ]);
    let values = prop_oneof![
        proptest::sample::select(vec![
            "0",
            "-1",
            "1e308",
            "nan",
            "inf",
            "[]",
            "[1,2]",
            "{}",
            "\"x\"",
            "true",
            "99999999999999999999",
            "100000000",
            "0.5",
            "[\"hydro\"]",
            "{ kind = \"radial_inflow\", speed = 1 }",
        ])
        .prop_map(str::to_string),
        "[ -~]{0,24}",
    ];
    let case = (0usize..3, keys, values).prop_map(|(c, k, v)| (c, format!("{k}={v}")));
    fuzz("case loader, overrides", case, |(c, o)| {
        let name = ["noh", "oscillating_plate", "sod"][*c];
        let path = root().join("cases").join(format!("{name}.toml"));
        let _ = shatter::load::load_case(&path, Some("quick"), &[o.clone()]);
    });
}

/// A run's CSVs (snapshots, histories, fragments) through `Snapshot::parse_csv` and,
/// from a file, `read_time_series_csv` (non-UTF-8 bytes included).
#[test]
fn record_csv_readers_survive_arbitrary_bytes() {
    let seed = b"time,kinetic,internal,boundary_work,total,energy_error,dt,min_pair_distance\n\
0,1,0,0,1,0,1e-6,0.002\n1e-5,0.9,0.1,0,1,1e-9,1e-6,0.0019\n"
        .to_vec();
    let strategy = prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..1024),
        proptest::collection::vec(mutation(), 1..8).prop_map(move |ms| mutate(seed.clone(), &ms)),
    ];
    fuzz("record CSV readers", strategy, |b| {
        let text = String::from_utf8_lossy(b);
        if let Ok(s) = Snapshot::parse_csv(&text, Path::new("fuzz.csv")) {
            // A parsed table is rectangular.
            assert!(s.data.iter().all(|c| c.len() == s.n_rows()));
            assert_eq!(s.columns.len(), s.data.len());
        }
        CASE_FILE.with(|p| {
            let p = p.with_file_name("history.csv");
            std::fs::write(&p, b).unwrap();
            let _ = shatter_validation::read_time_series_csv(&p);
        });
    });
}

/// The first lines of the real reference files, as seeds.
fn reference_head(name: &str, lines: usize) -> Vec<u8> {
    let path = root().join("data/expanding_tube").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .take(lines)
        .collect::<Vec<_>>()
        .join("\n")
        .into_bytes()
}

#[test]
fn reference_readers_survive_arbitrary_bytes() {
    let visar = reference_head("25_mm.txt", 200);
    let frags = reference_head("Aeromet-3mm-frag-masses.txt", 40);
    let strategy = prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..1024),
        (
            proptest::sample::select(vec![visar, frags]),
            proptest::collection::vec(mutation(), 1..8)
        )
            .prop_map(|(seed, ms)| mutate(seed, &ms)),
    ];
    fuzz("reference readers", strategy, |b| {
        let text = String::from_utf8_lossy(b);
        if let Ok(t) = parse_visar_trace(&text, Path::new("fuzz.txt")) {
            assert!(!t.is_empty());
            assert!(t.iter().all(|p| p.0.is_finite() && p.1.is_finite()));
        }
        if let Ok(m) = parse_fragment_masses(&text, Path::new("fuzz.txt")) {
            assert!(!m.is_empty() && m.iter().all(|&x| x > 0.0 && x.is_finite()));
        }
        CASE_FILE.with(|p| {
            let p = p.with_file_name("trace.txt");
            std::fs::write(&p, b).unwrap();
            let _ = shatter_validation::reference::read_visar_trace(&p);
            let _ = shatter_validation::reference::read_fragment_masses(&p);
        });
    });
}
