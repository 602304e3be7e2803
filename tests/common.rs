//! Helpers shared by the acceptance tests.

use std::path::{Path, PathBuf};

/// Repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh, empty scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join("shatter-tests").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The case file `cases/<name>.toml`.
pub fn case_file(name: &str) -> PathBuf {
    root().join("cases").join(format!("{name}.toml"))
}

#[allow(dead_code)]
pub fn exists(p: &Path) -> bool {
    p.exists()
}
