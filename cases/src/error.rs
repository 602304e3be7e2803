//! One clear message per bad input: the file, the key (with its line where known)
//! and what is allowed.

use std::fmt;
use std::path::PathBuf;
use toml::de::{DeTable, DeValue};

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
            message: one_line(&message.into()),
        }
    }

    pub fn at_line(mut self, line: Option<usize>) -> Self {
        self.line = line;
        self
    }

    /// Turns a TOML parse or schema error into a one-line message with its line and
    /// the dotted key it is about.
    pub fn from_toml(file: impl Into<PathBuf>, source: &str, err: &toml::de::Error) -> Self {
        let offset = err.span().map(|s| s.start.min(source.len()));
        let mut line = offset.map(|o| line_at(source, o));
        let raw = one_line(err.message());
        let tables = schema_key(err).or_else(|| is_schema_message(&raw).then(Vec::new));
        let (key, message) = match (tables, offset) {
            // A schema error: the deserializer knows the tables it was in.
            (Some(tables), _) => {
                let mut key = index_arrays(source, &tables, offset.unwrap_or(0));
                if let Some(field) = field_named(&raw) {
                    key.push(field);
                }
                if tables.is_empty() && raw.starts_with("missing field") {
                    // Its span is the whole file.
                    line = None;
                }
                let key = key.join(".");
                let message = humanize(&raw, &key);
                (key, message)
            }
            // A syntax error: name the statement it falls in.
            (None, Some(at)) => {
                let message = if raw == "duplicate key" {
                    "TOML syntax error: duplicate key; give each key once per table".to_string()
                } else {
                    format!("TOML syntax error: {raw}")
                };
                match statement_at(source, at) {
                    Some((key, key_line)) => {
                        line = Some(key_line);
                        (key, message)
                    }
                    None => (String::new(), message),
                }
            }
            (None, None) => (String::new(), raw),
        };
        CaseError {
            file: file.into(),
            line,
            key,
            message,
        }
    }

    /// A schema error from `toml::Value::try_into` (no source text), about the value
    /// given for `given_key` (a dotted key of the case).
    pub fn from_value(file: impl Into<PathBuf>, given_key: &str, err: &toml::de::Error) -> Self {
        let raw = one_line(err.message());
        let mut found = schema_key(err).unwrap_or_default();
        if let Some(field) = field_named(&raw) {
            found.push(field);
        }
        // The deserializer does not count list entries: put the indices of the given
        // key back where its path and the found one agree.
        let given: Vec<&str> = given_key.split('.').collect();
        let named: Vec<&str> = given
            .iter()
            .copied()
            .filter(|p| p.parse::<usize>().is_err())
            .collect();
        let key =
            if !found.is_empty() && found.len() >= named.len() && found[..named.len()] == named[..]
            {
                let mut key: Vec<String> = given.iter().map(|s| s.to_string()).collect();
                key.extend(found[named.len()..].iter().cloned());
                key.join(".")
            } else if found.is_empty() {
                given_key.to_string()
            } else {
                found.join(".")
            };
        let message = humanize(&raw, &key);
        CaseError::new(file, key, message)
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

/// Line (1-based) of the key `dotted_key` in `source`, e.g. `bodies.1.density` (list
/// entries by number) or `materials.x.eos.eta_min` (also inside inline tables), for
/// errors found after parsing. `None` when the file does not write that key (a
/// default, or a value from the library).
pub fn line_of_key(source: &str, dotted_key: &str) -> Option<usize> {
    let doc = DeTable::parse(source).ok()?;
    let mut parts = dotted_key.split('.');
    let first = parts.next()?;
    let (mut key_span, mut node) = lookup(doc.get_ref(), first)?;
    for part in parts {
        match node {
            DeValue::Table(t) => {
                let (span, value) = lookup(t, part)?;
                key_span = span;
                node = value;
            }
            DeValue::Array(a) => {
                let idx: usize = part.parse().ok()?;
                let item = a.get(idx)?;
                // An entry of an array of tables: its `[[header]]` is the place.
                key_span = item.span();
                node = item.get_ref();
            }
            _ => return None,
        }
    }
    Some(line_at(source, key_span.start.min(source.len())))
}

fn lookup<'a, 'i>(
    table: &'a DeTable<'i>,
    key: &str,
) -> Option<(std::ops::Range<usize>, &'a DeValue<'i>)> {
    table
        .iter()
        .find(|(k, _)| k.get_ref().as_ref() == key)
        .map(|(k, v)| (k.span(), v.get_ref()))
}

fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn line_at(source: &str, offset: usize) -> usize {
    source[..offset.min(source.len())].matches('\n').count() + 1
}

/// serde's messages, as opposed to the TOML parser's.
fn is_schema_message(message: &str) -> bool {
    [
        "invalid type",
        "invalid value",
        "invalid length",
        "unknown field",
        "missing field",
        "duplicate field",
        "unknown variant",
    ]
    .iter()
    .any(|p| message.starts_with(p))
}

/// The tables the deserializer was in, outermost first (toml keeps them private but
/// prints them as "in `a.b`" when it has no input to quote).
fn schema_key(err: &toml::de::Error) -> Option<Vec<String>> {
    let mut bare = err.clone();
    bare.set_input(None);
    let text = bare.to_string();
    let path = text
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix("in `")?.strip_suffix('`'))?;
    Some(path.split('.').map(str::to_string).collect())
}

/// The key a message names: "unknown field `nxx`", "missing field `end`".
fn field_named(message: &str) -> Option<String> {
    ["unknown field `", "missing field `"].iter().find_map(|p| {
        let rest = message.strip_prefix(p)?;
        Some(rest[..rest.find('`')?].to_string())
    })
}

/// Puts the entry numbers of arrays of tables (`[[bodies]]`) into a key path: the
/// entry is the one whose header last precedes `offset`.
fn index_arrays(source: &str, tables: &[String], offset: usize) -> Vec<String> {
    let mut out = Vec::new();
    for (k, part) in tables.iter().enumerate() {
        out.push(part.clone());
        let header = format!("[[{}]]", tables[..=k].join("."));
        let count = source[..offset.min(source.len())]
            .lines()
            .filter(|l| l.trim_start().starts_with(&header))
            .count();
        if count > 0 {
            out.push((count - 1).to_string());
        }
    }
    out
}

/// The table header (as a key path with entry numbers) in force at `offset`, and
/// the line of that header.
fn header_at(source: &str, offset: usize) -> (Vec<String>, usize) {
    let before = &source[..offset.min(source.len())];
    let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
    let mut path = Vec::new();
    let mut line = 0;
    for (i, l) in before.lines().enumerate() {
        let t = l.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split("]]").next()) {
            let name = name.trim().to_string();
            let n = counts.entry(name.clone()).or_insert(0);
            *n += 1;
            path = name.split('.').map(|s| s.trim().to_string()).collect();
            path.push((*n - 1).to_string());
            line = i + 1;
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.split(']').next()) {
            path = name.split('.').map(|s| s.trim().to_string()).collect();
            line = i + 1;
        }
    }
    (path, line)
}

/// The `key = value` statement a syntax error at `offset` falls in: its dotted key
/// (with the table's) and its line.
fn statement_at(source: &str, offset: usize) -> Option<(String, usize)> {
    let (header, header_line) = header_at(source, offset);
    let error_line = line_at(source, offset);
    let lines: Vec<&str> = source.lines().collect();
    // The last assignment at or before the error, below the header.
    (header_line..error_line.min(lines.len()))
        .rev()
        .find_map(|i| {
            let l = lines[i].trim_start();
            let (k, _) = l.split_once('=')?;
            let k = k.trim();
            let plain = !k.is_empty()
                && k.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "_-.\" ".contains(c));
            plain.then(|| {
                let mut key = header.clone();
                key.extend(k.split('.').map(|s| s.trim().trim_matches('"').to_string()));
                (key.join("."), i + 1)
            })
        })
        .or_else(|| (!header.is_empty()).then(|| (header.join("."), header_line)))
}

/// serde's wording in the words of the case file: keys, values, lists and tables;
/// `key` is the dotted key the message is about.
fn humanize(message: &str, key: &str) -> String {
    if let Some(rest) = message.strip_prefix("unknown field ") {
        return match rest.split_once(", expected ") {
            Some((field, allowed)) => {
                let allowed = allowed.strip_prefix("one of ").unwrap_or(allowed);
                format!("unknown key {field}; allowed here: {allowed}")
            }
            None => format!(
                "unknown key {}; this table takes no keys",
                rest.split(',').next().unwrap_or(rest)
            ),
        };
    }
    if message.starts_with("missing field ") {
        let parts: Vec<&str> = key.split('.').collect();
        let table = &parts[..parts.len().saturating_sub(1)];
        let place = match table.split_last() {
            None => "the top level of the file".to_string(),
            Some((n, head)) if n.parse::<usize>().is_ok() => {
                format!("entry {n} of [[{}]]", head.join("."))
            }
            Some(_) => format!("[{}]", table.join(".")),
        };
        return format!("is required but missing from {place}");
    }
    if let Some(rest) = message.strip_prefix("unknown variant ") {
        if let Some((value, allowed)) = rest.split_once(", expected ") {
            let allowed = allowed.strip_prefix("one of ").unwrap_or(allowed);
            return format!("unknown value {value}; allowed: {allowed}");
        }
    }
    for (prefix, what) in [("invalid type: ", true), ("invalid value: ", false)] {
        if let Some(rest) = message.strip_prefix(prefix) {
            if let Some((got, expected)) = rest.rsplit_once(", expected ") {
                let got = describe_found(got, what);
                return format!("expected {}, got {got}", describe_expected(expected));
            }
        }
    }
    message.to_string()
}

fn describe_expected(expected: &str) -> String {
    match expected {
        "usize" | "u64" | "u32" | "u16" | "u8" => "a whole number ≥ 0".into(),
        "i64" | "i32" | "isize" => "a whole number".into(),
        "f64" | "f32" => "a number".into(),
        "a boolean" | "bool" => "true or false".into(),
        "a sequence" => "a list [a, b, ...]".into(),
        "a map" => "a table".into(),
        e if e.starts_with("struct ") || e.starts_with("internally tagged enum") => {
            "a table".into()
        }
        e if e.starts_with("an array of length ") => {
            format!("a list of {}", &e["an array of length ".len()..])
        }
        e => e.to_string(),
    }
}

fn describe_found(found: &str, is_type: bool) -> String {
    let found = found.replace('`', "");
    if !is_type {
        return found
            .strip_prefix("integer ")
            .or_else(|| found.strip_prefix("floating point "))
            .map(str::to_string)
            .unwrap_or(found);
    }
    if found == "sequence" {
        "a list".into()
    } else if found == "map" {
        "a table".into()
    } else if let Some(s) = found.strip_prefix("string ") {
        format!("the string {s}")
    } else if let Some(v) = found
        .strip_prefix("integer ")
        .or_else(|| found.strip_prefix("floating point "))
    {
        format!("the number {v}")
    } else if let Some(v) = found.strip_prefix("boolean ") {
        format!("the boolean {v}")
    } else {
        found
    }
}
