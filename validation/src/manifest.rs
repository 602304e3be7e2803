//! The manifest of a run's record: every output file the run wrote, with its size
//! and CRC-32, listed in `summary.json` under `manifest`. Readers verify a record
//! against it before they use it, so a truncated, overwritten or bit-flipped file is
//! named instead of being read as if it were whole.
//!
//! `summary.json` itself is not listed (it holds the list, and the checks are written
//! into it after the run); a record without a manifest (written before records carried
//! one) verifies as it reads.

use crate::record::{ManifestEntry, RecordError, RunSummary};
use std::path::Path;

/// The CRC-32 (IEEE) of `bytes`.
pub fn crc32(bytes: &[u8]) -> u32 {
    crc32fast::hash(bytes)
}

impl ManifestEntry {
    /// The entry of `file` as it is now in `run_dir`.
    pub fn of(run_dir: &Path, file: &str) -> Result<Self, RecordError> {
        let path = run_dir.join(file);
        let bytes = std::fs::read(&path).map_err(|source| RecordError::Io { path, source })?;
        Ok(ManifestEntry {
            file: file.to_string(),
            bytes: bytes.len() as u64,
            crc32: format!("{:08x}", crc32(&bytes)),
        })
    }
}

/// The manifest of `files` (relative to `run_dir`) as they are now, in the given order.
pub fn manifest_of(run_dir: &Path, files: &[String]) -> Result<Vec<ManifestEntry>, RecordError> {
    files
        .iter()
        .map(|f| ManifestEntry::of(run_dir, f))
        .collect()
}

/// Checks every file the summary's manifest lists against its size and checksum; the
/// error names the first file that is missing, of another size or another checksum.
pub fn verify_record(run_dir: &Path, summary: &RunSummary) -> Result<(), RecordError> {
    let damaged = |path: std::path::PathBuf, what: String| RecordError::Damaged { path, what };
    for e in &summary.manifest {
        let path = run_dir.join(&e.file);
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(err) if err.kind() == std::io::ErrorKind::NotFound => {
                return Err(damaged(path, "is missing".into()));
            }
            Err(source) => return Err(RecordError::Io { path, source }),
        };
        if bytes.len() as u64 != e.bytes {
            let what = if (bytes.len() as u64) < e.bytes {
                format!("is truncated ({} of {} bytes)", bytes.len(), e.bytes)
            } else {
                format!("has {} bytes, the manifest {}", bytes.len(), e.bytes)
            };
            return Err(damaged(path, what));
        }
        let crc = format!("{:08x}", crc32(&bytes));
        if crc != e.crc32 {
            return Err(damaged(
                path,
                format!("fails its checksum (crc32 {crc}, the manifest {})", e.crc32),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_verifies_until_a_file_is_cut_flipped_or_removed() {
        let dir = std::env::temp_dir().join(format!("shatter-manifest-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("a.csv"), "x,y\n1,2\n3,4\n").unwrap();
        std::fs::write(dir.join("b.csv"), "t\n0\n").unwrap();
        let files = vec!["a.csv".to_string(), "b.csv".to_string()];
        let m = manifest_of(&dir, &files).unwrap();
        assert_eq!(m[0].bytes, 12);
        assert_eq!(m[1].crc32, format!("{:08x}", crc32(b"t\n0\n")));
        let mut summary = RunSummary::example();
        assert!(
            verify_record(&dir, &summary).is_ok(),
            "no manifest: as it reads"
        );
        summary.manifest = m;
        verify_record(&dir, &summary).unwrap();

        std::fs::write(dir.join("a.csv"), "x,y\n1,2\n").unwrap();
        let e = verify_record(&dir, &summary).unwrap_err().to_string();
        assert!(e.ends_with("a.csv is truncated (8 of 12 bytes)"), "{e}");
        std::fs::write(dir.join("a.csv"), "x,y\n1,2\n3,5\n").unwrap();
        let e = verify_record(&dir, &summary).unwrap_err().to_string();
        assert!(e.contains("a.csv fails its checksum"), "{e}");
        std::fs::write(dir.join("a.csv"), "x,y\n1,2\n3,4\n").unwrap();
        std::fs::remove_file(dir.join("b.csv")).unwrap();
        let e = verify_record(&dir, &summary).unwrap_err().to_string();
        assert!(e.ends_with("b.csv is missing"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
