//! The repository is self-contained: every file a case names is inside it, and a copy
//! of the repository alone in an empty folder (nothing beside it) loads every case at
//! its quick tier with all its reference data read.

use crate::common::{root, scratch};
use std::path::{Component, Path, PathBuf};

/// `base.join(name)` with `.` and `..` folded away without touching the disk, so a
/// path that leaves the tree is seen as such even where its target is missing.
fn lexical_join(base: &Path, name: &str) -> PathBuf {
    let mut out = PathBuf::new();
    for c in base.join(name).components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// Whether a TOML string reads as a file name: one word (prose such as a description
/// has spaces) with a path separator or a file extension of the kinds the cases use.
fn names_a_file(s: &str) -> bool {
    !s.is_empty()
        && !s.contains(char::is_whitespace)
        && (s.contains('/')
            || s.contains('\\')
            || [".txt", ".csv", ".toml", ".dat", ".json", ".parquet"]
                .iter()
                .any(|ext| s.ends_with(ext)))
}

/// Every string value of a TOML tree with its dotted key.
fn strings(prefix: &str, value: &toml::Value, out: &mut Vec<(String, String)>) {
    match value {
        toml::Value::String(s) => out.push((prefix.to_string(), s.clone())),
        toml::Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                strings(&format!("{prefix}[{i}]"), v, out);
            }
        }
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                strings(&key, v, out);
            }
        }
        _ => {}
    }
}

/// The file names in `case_file` (a TOML text) that do not resolve, relative to the
/// case file's folder, to an existing file inside `repo`: (key, value, why).
fn files_outside(repo: &Path, case_file: &Path, text: &str) -> Vec<(String, String, String)> {
    let value: toml::Value =
        toml::from_str(text).unwrap_or_else(|e| panic!("{}: not TOML: {e}", case_file.display()));
    let mut all = Vec::new();
    strings("", &value, &mut all);
    let base = case_file.parent().unwrap();
    all.into_iter()
        .filter(|(_, s)| names_a_file(s))
        .filter_map(|(key, s)| {
            let why = if Path::new(&s).is_absolute() {
                "an absolute path".to_string()
            } else {
                let target = lexical_join(base, &s);
                if !target.starts_with(repo) {
                    format!(
                        "resolves to {}, outside {}",
                        target.display(),
                        repo.display()
                    )
                } else if !target.is_file() {
                    format!("resolves to {}, which is not a file", target.display())
                } else {
                    return None;
                }
            };
            Some((key, s, why))
        })
        .collect()
}

/// Every `.toml` in `cases/`, the material library included (not the crate's
/// Cargo.toml).
fn case_tomls(repo: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo.join("cases"))
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|e| e == "toml")
                && p.file_name().is_some_and(|n| n != "Cargo.toml")
        })
        .collect();
    files.sort();
    files
}

#[test]
fn no_case_file_points_outside_the_repository() {
    let repo = root();
    let files = case_tomls(&repo);
    assert!(files.len() > 10, "cases/ holds {} TOML files", files.len());
    let mut bad = Vec::new();
    let mut named = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let found = files_outside(&repo, f, &text);
        named += text.matches("../data/").count();
        bad.extend(
            found
                .into_iter()
                .map(|(k, s, why)| format!("{}: {k} = \"{s}\": {why}", f.display())),
        );
    }
    assert!(
        bad.is_empty(),
        "case files name files outside the repository:\n{}",
        bad.join("\n")
    );
    // The expanding tube names its three VISAR traces and the fragment masses.
    assert!(
        named >= 4,
        "only {named} references to data/ in the case files"
    );
    // The check itself refuses what it must: a path out of the tree, an absolute
    // path, a missing file.
    let tube = repo.join("cases/expanding_tube.toml");
    for (text, expected) in [
        ("[v]\nf = \"../../shared/reference/a.txt\"\n", "outside"),
        ("[v]\nf = \"/etc/hosts.txt\"\n", "absolute"),
        ("[v]\nf = \"../data/no_such_file.txt\"\n", "not a file"),
    ] {
        let found = files_outside(&repo, &tube, text);
        assert!(
            found.len() == 1 && found[0].2.contains(expected),
            "{text}: {found:?}"
        );
    }
}

/// Copies the repository's own files (no build output, no run output, no git
/// metadata) from `from` into `to`.
fn copy_tree(from: &Path, to: &Path, top: bool) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        if top && ["target", "out", ".git"].iter().any(|n| name == *n) {
            continue;
        }
        let kind = entry.file_type().unwrap();
        if kind.is_dir() {
            copy_tree(&entry.path(), &to.join(&name), false);
        } else if kind.is_file() {
            std::fs::copy(entry.path(), to.join(&name)).unwrap();
        }
    }
}

#[test]
fn a_copy_of_the_repository_alone_loads_every_case_with_its_data() {
    // An empty folder with the copy as its only entry: no ../shared beside it.
    let outer = scratch("alone");
    let copy = outer.join("shatter");
    copy_tree(&root(), &copy, true);
    assert_eq!(std::fs::read_dir(&outer).unwrap().count(), 1);
    let copy = std::fs::canonicalize(&copy).unwrap();
    let cases: Vec<PathBuf> = case_tomls(&copy)
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n != "materials.toml"))
        .collect();
    assert!(cases.len() > 10, "{} cases in the copy", cases.len());
    let mut data_files = 0;
    for case in &cases {
        let loaded = shatter::load::load_case(case, Some("quick"), &[])
            .unwrap_or_else(|e| panic!("the copy cannot load {}: {e}", case.display()));
        // Reference files are recorded by absolute path once read: each is the copy's.
        let mut resolved = Vec::new();
        if let Some(v) = &loaded.spec.validation {
            strings("validation", &toml::Value::Table(v.clone()), &mut resolved);
        }
        for (key, s) in resolved.into_iter().filter(|(_, s)| names_a_file(s)) {
            assert!(
                Path::new(&s).starts_with(&copy),
                "{}: {key} = {s} is not inside the copy {}",
                case.display(),
                copy.display()
            );
            data_files += 1;
        }
    }
    assert!(
        data_files >= 4,
        "{data_files} data files read from the copy"
    );
}

/// The tolerance keys of `[validation]` tables in `text` (a case file) that have no
/// comment beside them, on the same line or the lines directly above: (line, key).
/// A tolerance key is one ending in `_tolerance` or `max_energy_error`.
fn tolerances_without_reason(text: &str) -> Vec<(usize, String)> {
    let mut in_validation = false;
    let mut comment_above = false;
    let mut missing = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.starts_with('[') {
            in_validation = t == "[validation]";
        }
        let key = t.split('=').next().unwrap_or("").trim().trim_matches('"');
        let is_tolerance = t.contains('=')
            && !t.starts_with('#')
            && (key.ends_with("_tolerance") || key.ends_with("max_energy_error"));
        // A tier's override (`"validation.x_tolerance" = ...`) counts as well.
        if is_tolerance && (in_validation || key.starts_with("validation.")) {
            let trailing = t.split_once('#').is_some();
            if !trailing && !comment_above {
                missing.push((i + 1, key.to_string()));
            }
        }
        // Only a comment line directly above a key is beside it.
        comment_above = t.starts_with('#');
    }
    missing
}

/// Every tolerance of every shipped case has its reason beside it in the case file
/// (the experiment's scatter, the measured discretisation error, the property it
/// bounds, or that it has no measured basis yet).
#[test]
fn every_tolerance_in_a_case_file_has_a_reason_beside_it() {
    let repo = root();
    let mut missing = Vec::new();
    for file in case_tomls(&repo) {
        let text = std::fs::read_to_string(&file).unwrap();
        for (line, key) in tolerances_without_reason(&text) {
            missing.push(format!("{}:{line} {key}", file.display()));
        }
    }
    assert!(
        missing.is_empty(),
        "tolerances without a reason: {missing:?}"
    );
    // The scan sees a bare key, a commented one and a tier's override.
    let sample = "[validation]\nkind = \"x\"\na_tolerance = 1\n# why\nb_tolerance = 2\n\
                  c_tolerance = 3 # why\n[tiers.quick]\n\"validation.a_tolerance\" = 4\n";
    let keys: Vec<String> = tolerances_without_reason(sample)
        .into_iter()
        .map(|(_, k)| k)
        .collect();
    assert_eq!(keys, ["a_tolerance", "validation.a_tolerance"]);
}
