//! One clear message per bad input: the file, the key (with its line where known)
//! and what is allowed.

use std::fmt;
use std::path::PathBuf;

/// An input a case cannot be built from.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseError {
    pub file: PathBuf,
    pub line: Option<usize>,
    /// Dotted key path (`resolution.nx`), empty when the error is about the file itself.
    pub key: String,
    pub message: String,
}

impl CaseError {
    pub fn new(
        file: impl Into<PathBuf>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        CaseError {
            file: file.into(),
            line: None,
            key: key.into(),
            message: message.into(),
        }
    }

    pub fn at_line(mut self, line: Option<usize>) -> Self {
        self.line = line;
        self
    }

    /// Turns a TOML parse or schema error into a one-line message with its line.
    pub fn from_toml(file: impl Into<PathBuf>, source: &str, err: &toml::de::Error) -> Self {
        let line = err
            .span()
            .map(|s| source[..s.start.min(source.len())].matches('\n').count() + 1);
        let message = err.message().trim().replace('\n', " ");
        CaseError {
            file: file.into(),
            line,
            key: String::new(),
            message,
        }
    }
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if !self.key.is_empty() {
            write!(f, ": `{}`", self.key)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for CaseError {}

/// Line of the first `key = ...` assignment in `source` (1-based), for errors found
/// after parsing, when the parser's spans are gone.
pub fn line_of_key(source: &str, dotted_key: &str) -> Option<usize> {
    let last = dotted_key
        .rsplit('.')
        .find(|part| part.parse::<usize>().is_err())?;
    source
        .lines()
        .position(|l| {
            let t = l.trim_start();
            t.strip_prefix(last)
                .is_some_and(|rest| rest.trim_start().starts_with('='))
        })
        .map(|i| i + 1)
}
