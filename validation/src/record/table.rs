//! The CSV tables of a record: named columns of numbers, and their readers.

use super::{RecordError, read_text};
use std::path::Path;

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

/// Read a snapshot CSV.
pub fn read_snapshot(path: impl AsRef<Path>) -> Result<Snapshot, RecordError> {
    let path = path.as_ref();
    Snapshot::parse_csv(&read_text(path)?, path)
}

/// Read a time-series CSV (same format as a snapshot).
pub fn read_time_series_csv(path: impl AsRef<Path>) -> Result<TimeSeries, RecordError> {
    read_snapshot(path)
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
