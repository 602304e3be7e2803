//! Writing a run's record: atomic file writes and CSV tables.

use std::io::Write;
use std::path::{Path, PathBuf};

/// A failed write, naming the file.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {source}")]
pub struct WriteError {
    pub path: PathBuf,
    #[source]
    pub source: std::io::Error,
}

/// Writes `bytes` to a temporary file beside `path` and renames it into place, so a
/// kill at any moment leaves either the old file or the new one, never a torn one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let err = |source| WriteError {
        path: path.to_path_buf(),
        source,
    };
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    let mut f = std::fs::File::create(&tmp).map_err(err)?;
    f.write_all(bytes).map_err(err)?;
    f.sync_all().map_err(err)?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(err)
}

/// Creates `dir` and proves it writable before a run starts.
pub fn prepare_dir(dir: &Path) -> Result<(), WriteError> {
    std::fs::create_dir_all(dir).map_err(|source| WriteError {
        path: dir.to_path_buf(),
        source,
    })?;
    write_atomic(&dir.join(".write-probe"), b"ok")?;
    std::fs::remove_file(dir.join(".write-probe")).map_err(|source| WriteError {
        path: dir.to_path_buf(),
        source,
    })
}

/// A CSV table with a header, numbers in full precision (`{:e}` round-trips f64).
pub struct CsvTable {
    text: String,
    width: usize,
}

impl CsvTable {
    pub fn new(columns: &[&str]) -> Self {
        let mut text = columns.join(",");
        text.push('\n');
        CsvTable {
            text,
            width: columns.len(),
        }
    }

    pub fn row(&mut self, values: &[f64]) {
        debug_assert_eq!(values.len(), self.width);
        for (k, v) in values.iter().enumerate() {
            if k > 0 {
                self.text.push(',');
            }
            // Shortest representation that reads back to the same f64.
            self.text.push_str(&format!("{v:?}"));
        }
        self.text.push('\n');
    }

    /// A table continued from its text (header included) and column count.
    pub fn from_text(text: String, width: usize) -> Self {
        CsvTable { text, width }
    }

    pub fn text(&self) -> &str {
        &self.text
    }

    pub fn write(&self, path: &Path) -> Result<(), WriteError> {
        write_atomic(path, self.text.as_bytes())
    }
}
