//! Typed tables written twice from the same cells: as CSV (what tests and people
//! grep) and as Parquet through polars (typed columns, for the report and for
//! notebooks). The nightly history and the ladder tables are such tables.
//!
//! Parquet is written uncompressed: polars-io's `parquet` feature builds every codec
//! anyway, so the codec does not change the build; these tables are kilobytes, and the
//! dictionary and run-length encodings Parquet applies regardless already pack the
//! repeated strings (nights, commits, runs, metric names). Uncompressed costs no CPU
//! and any Parquet reader opens it.

use crate::io::{WriteError, write_atomic};
use polars::prelude::*;
use std::path::{Path, PathBuf};

/// How a float column is printed in the CSV; the Parquet column keeps the full f64.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FloatFormat {
    /// `{:e}`: the shortest text that reads back to the same f64.
    Shortest,
    /// `{:.N}`: N digits after the point.
    Fixed(usize),
    /// `{:.Ne}`: N digits after the point of the mantissa.
    Scientific(usize),
}

impl FloatFormat {
    fn format(self, v: f64) -> String {
        match self {
            FloatFormat::Shortest => format!("{v:e}"),
            FloatFormat::Fixed(n) => format!("{v:.n$}"),
            FloatFormat::Scientific(n) => format!("{v:.n$e}"),
        }
    }
}

/// The cells of one column; `None` is an empty CSV cell and a Parquet null.
#[derive(Clone, Debug, PartialEq)]
pub enum Cells {
    /// Parquet `String` (UTF-8).
    Text(Vec<String>),
    /// Parquet `UInt64`.
    UInt(Vec<Option<u64>>),
    /// Parquet `Int64`.
    Int(Vec<Option<i64>>),
    /// Parquet `Float64`.
    Float(Vec<Option<f64>>, FloatFormat),
}

impl Cells {
    fn len(&self) -> usize {
        match self {
            Cells::Text(v) => v.len(),
            Cells::UInt(v) => v.len(),
            Cells::Int(v) => v.len(),
            Cells::Float(v, _) => v.len(),
        }
    }

    fn csv_cell(&self, row: usize) -> String {
        match self {
            Cells::Text(v) => v[row].clone(),
            Cells::UInt(v) => v[row].map(|x| x.to_string()).unwrap_or_default(),
            Cells::Int(v) => v[row].map(|x| x.to_string()).unwrap_or_default(),
            Cells::Float(v, f) => v[row].map(|x| f.format(x)).unwrap_or_default(),
        }
    }
}

/// Named columns of equal length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    pub columns: Vec<(String, Cells)>,
}

/// A table that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: {source}")]
    Polars { path: PathBuf, source: PolarsError },
}

impl Table {
    pub fn push(&mut self, name: impl Into<String>, cells: Cells) {
        debug_assert!(self.columns.is_empty() || cells.len() == self.height());
        self.columns.push((name.into(), cells));
    }

    /// Rows (of the first column; all have the same length).
    pub fn height(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }

    /// The CSV text: a header of the column names, then one line per row.
    pub fn to_csv(&self) -> String {
        let names: Vec<&str> = self.columns.iter().map(|(n, _)| n.as_str()).collect();
        let mut text = names.join(",");
        text.push('\n');
        for row in 0..self.height() {
            let cells: Vec<String> = self.columns.iter().map(|(_, c)| c.csv_cell(row)).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        text
    }

    /// The table as a polars DataFrame with typed columns.
    pub fn to_dataframe(&self) -> PolarsResult<DataFrame> {
        let columns: Vec<Column> = self
            .columns
            .iter()
            .map(|(name, cells)| {
                let name = PlSmallStr::from_str(name);
                match cells {
                    Cells::Text(v) => Column::new(name, v),
                    Cells::UInt(v) => Column::new(name, v),
                    Cells::Int(v) => Column::new(name, v),
                    Cells::Float(v, _) => Column::new(name, v),
                }
            })
            .collect();
        DataFrame::new(self.height(), columns)
    }

    /// The table as Parquet bytes (uncompressed; see the module note).
    pub fn to_parquet(&self) -> PolarsResult<Vec<u8>> {
        let mut df = self.to_dataframe()?;
        let mut bytes = Vec::new();
        ParquetWriter::new(&mut bytes)
            .with_compression(ParquetCompression::Uncompressed)
            .finish(&mut df)?;
        Ok(bytes)
    }

    /// Writes the CSV to `path` (atomically: temporary file, then rename).
    pub fn write_csv(&self, path: &Path) -> Result<(), WriteError> {
        write_atomic(path, self.to_csv().as_bytes())
    }

    /// Writes the Parquet table to `path`, atomically like the CSV.
    pub fn write_parquet(&self, path: &Path) -> Result<(), WriteError> {
        let bytes = self.to_parquet().map_err(|e| WriteError {
            path: path.to_path_buf(),
            source: std::io::Error::other(e.to_string()),
        })?;
        write_atomic(path, &bytes)
    }
}

/// Reads a Parquet table with polars.
pub fn read_parquet(path: &Path) -> Result<DataFrame, TableError> {
    let file = std::fs::File::open(path).map_err(|source| TableError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    ParquetReader::new(file)
        .finish()
        .map_err(|source| TableError::Polars {
            path: path.to_path_buf(),
            source,
        })
}

/// The strings of column `name` (an error when it is missing or not a string column).
pub fn str_column(df: &DataFrame, name: &str) -> PolarsResult<Vec<Option<String>>> {
    Ok(df
        .column(name)?
        .str()?
        .iter()
        .map(|s| s.map(str::to_string))
        .collect())
}

/// The f64 values of column `name` (an error when it is missing or not Float64).
pub fn f64_column(df: &DataFrame, name: &str) -> PolarsResult<Vec<Option<f64>>> {
    Ok(df.column(name)?.f64()?.iter().collect())
}

/// The u64 values of column `name` (an error when it is missing or not UInt64).
pub fn u64_column(df: &DataFrame, name: &str) -> PolarsResult<Vec<Option<u64>>> {
    Ok(df.column(name)?.u64()?.iter().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut t = Table::default();
        t.push("name", Cells::Text(vec!["a/1".into(), "b".into()]));
        t.push("count", Cells::UInt(vec![Some(3), None]));
        t.push(
            "value",
            Cells::Float(vec![Some(0.1), Some(f64::NAN)], FloatFormat::Shortest),
        );
        t.push(
            "time",
            Cells::Float(vec![None, Some(1.23456)], FloatFormat::Fixed(3)),
        );
        t.push(
            "speed",
            Cells::Float(vec![Some(12345.678), None], FloatFormat::Scientific(2)),
        );
        t
    }

    #[test]
    fn csv_prints_each_column_in_its_format_and_nulls_empty() {
        assert_eq!(
            sample().to_csv(),
            "name,count,value,time,speed\na/1,3,1e-1,,1.23e4\nb,,NaN,1.235,\n"
        );
    }

    #[test]
    fn parquet_round_trips_types_values_and_nulls() {
        let dir = std::env::temp_dir().join("shatter-lib-tests").join("table");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("sample.parquet");
        sample().write_parquet(&path).unwrap();
        let df = read_parquet(&path).unwrap();
        assert_eq!(df.height(), 2);
        let types: Vec<DataType> = df.columns().iter().map(|c| c.dtype().clone()).collect();
        assert_eq!(
            types,
            [
                DataType::String,
                DataType::UInt64,
                DataType::Float64,
                DataType::Float64,
                DataType::Float64
            ]
        );
        assert_eq!(
            str_column(&df, "name").unwrap(),
            [Some("a/1".to_string()), Some("b".to_string())]
        );
        assert_eq!(u64_column(&df, "count").unwrap(), [Some(3), None]);
        let value = f64_column(&df, "value").unwrap();
        assert_eq!(value[0], Some(0.1));
        assert!(value[1].unwrap().is_nan());
        assert_eq!(f64_column(&df, "time").unwrap(), [None, Some(1.23456)]);
        assert_eq!(f64_column(&df, "speed").unwrap(), [Some(12345.678), None]);
        assert!(
            f64_column(&df, "name").is_err(),
            "a string column is not f64"
        );
        // Written atomically: no temporary file is left beside it.
        assert!(!path.with_extension("parquet.tmp").exists());
    }
}
