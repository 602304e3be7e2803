//! Reading a case file and the material library and applying tiers and `--set`
//! overrides; [`crate::checks`] then refuses unphysical values.

use crate::error::{CaseError, line_of_key};
use crate::spec::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A case ready to build: the validated spec, the materials it uses and where it came from.
#[derive(Clone, Debug)]
pub struct LoadedCase {
    pub path: PathBuf,
    pub source: String,
    pub spec: CaseSpec,
    /// Every material the bodies name, resolved from the case or the library.
    pub materials: BTreeMap<String, MaterialSpec>,
    /// The quick-suite variant this is (`VariantSpec::name`), if any.
    pub variant: Option<String>,
}

impl LoadedCase {
    /// The case's name, with its variant's: `tensile_rod`, `tensile_rod_v100`.
    pub fn label(&self) -> String {
        match &self.variant {
            Some(v) => format!("{}_{v}", self.spec.case.name),
            None => self.spec.case.name.clone(),
        }
    }
}

/// The case at `path` at `tier` as its variant `name`: the variant's `set` applied as
/// overrides after the tier, and its open gates added to `[validation] open`.
pub fn load_variant(path: &Path, tier: &str, name: &str) -> Result<LoadedCase, CaseError> {
    load_variant_with(path, tier, name, &|_, _, _| Ok(()))
}

/// [`load_variant`] with a further check of the spec, as [`load_case_with`].
pub fn load_variant_with(
    path: &Path,
    tier: &str,
    name: &str,
    check: SpecCheck,
) -> Result<LoadedCase, CaseError> {
    let base = load_case_with(path, Some(tier), &[], check)?;
    let Some(v) = base.spec.variants.iter().find(|v| v.name == name) else {
        let known: Vec<&str> = base.spec.variants.iter().map(|v| v.name.as_str()).collect();
        return Err(CaseError::new(
            path,
            "variants",
            format!(
                "has no variant `{name}`; the case's variants: {}",
                known.join(", ")
            ),
        ));
    };
    let overrides: Vec<String> = v
        .set
        .iter()
        .map(|(k, value)| format!("{k}={value}"))
        .collect();
    let mut case = load_case_with(path, Some(tier), &overrides, check)?;
    if !v.open.is_empty() {
        let validation = case.spec.validation.get_or_insert_with(toml::Table::new);
        let open = validation
            .entry("open")
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let Some(t) = open.as_table_mut() {
            for (check, why) in &v.open {
                t.insert(check.clone(), toml::Value::String(why.clone()));
            }
        }
    }
    case.variant = Some(name.to_string());
    Ok(case)
}

/// The material library shipped in `cases/materials.toml`.
pub fn default_library_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("materials.toml")
}

/// Folder of the shipped case files.
pub fn default_case_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

pub fn read_library(path: &Path) -> Result<BTreeMap<String, MaterialSpec>, CaseError> {
    let source = std::fs::read_to_string(path)
        .map_err(|e| CaseError::new(path, "", format!("cannot read the material library: {e}")))?;
    toml::from_str(&source).map_err(|e| CaseError::from_toml(path, &source, &e))
}

/// A further check of a loaded case's spec, run after this crate's own (with the
/// case file's path and text, for the line of a refused key): the program passes the
/// verification case's check of the `[validation]` table, which may also rewrite the
/// table (reference files to absolute paths).
pub type SpecCheck<'a> = &'a dyn Fn(&mut CaseSpec, &Path, &str) -> Result<(), CaseError>;

/// Reads `path`, applies the overrides of `tier` (if any) and then `overrides`
/// (`key=value` strings), and validates the result.
pub fn load_case(
    path: &Path,
    tier: Option<&str>,
    overrides: &[String],
) -> Result<LoadedCase, CaseError> {
    load_case_with(path, tier, overrides, &|_, _, _| Ok(()))
}

/// [`load_case`], then `check`; a value `check` refuses that a tier or `--set` gave is
/// named with its origin, as this crate's own refusals are.
pub fn load_case_with(
    path: &Path,
    tier: Option<&str>,
    overrides: &[String],
    check: SpecCheck,
) -> Result<LoadedCase, CaseError> {
    let source = std::fs::read_to_string(path).map_err(|e| {
        let message = if e.kind() == std::io::ErrorKind::NotFound {
            "no such case file; give the path of a case file or a case name from `shatter list`"
                .to_string()
        } else {
            format!("cannot read the case file: {e}")
        };
        CaseError::new(path, "", message)
    })?;
    let spec: CaseSpec =
        toml::from_str(&source).map_err(|e| CaseError::from_toml(path, &source, &e))?;
    let mut pairs: Vec<Override> = Vec::new();
    if let Some(tier) = tier {
        match spec.tiers.get(tier) {
            Some(table) => pairs.extend(table.iter().map(|(k, v)| Override {
                key: k.clone(),
                value: v.clone(),
                origin: format!("[tiers.{tier}]"),
            })),
            None if tier == "full" || tier == "quick" => {}
            None => {
                let mut known: Vec<String> = spec.tiers.keys().map(|k| format!("`{k}`")).collect();
                for t in ["`quick`", "`full`"] {
                    if !known.iter().any(|k| k == t) {
                        known.push(t.to_string());
                    }
                }
                return Err(CaseError::new(
                    path,
                    "tiers",
                    format!("no tier `{tier}`; allowed: {}", known.join(", ")),
                ));
            }
        }
    }
    for o in overrides {
        let (k, v) = o.split_once('=').ok_or_else(|| {
            CaseError::new(
                path,
                o.trim(),
                format!(
                    "--set {o} has no value: an override is written KEY=VALUE, e.g. --set resolution.nx=200"
                ),
            )
        })?;
        if k.trim().is_empty() {
            return Err(CaseError::new(
                path,
                "",
                format!(
                    "--set {o} has no key: an override is written KEY=VALUE, e.g. --set resolution.nx=200"
                ),
            ));
        }
        pairs.push(Override {
            key: k.trim().to_string(),
            value: parse_value(v.trim()),
            origin: format!("--set {o}"),
        });
    }
    let spec = if pairs.is_empty() {
        spec
    } else {
        apply_overrides(path, &spec, &pairs)?
    };
    let mut spec = spec;
    let library = read_library(&default_library_path())?;
    let checked = resolve_materials(path, &source, &spec, &library).and_then(|materials| {
        crate::checks::validate(path, &source, &spec, &materials)?;
        check(&mut spec, path, &source)?;
        Ok(materials)
    });
    // A refused value an override gave is the override's fault, not the file's line.
    let materials = checked.map_err(|mut e| {
        let by = pairs.iter().rev().find(|o| {
            e.key == o.key
                || e.key.starts_with(&format!("{}.", o.key))
                || o.key.starts_with(&format!("{}.", e.key))
        });
        if let Some(o) = by {
            e.line = None;
            e.message = format!("{} (set by {})", e.message, o.origin);
        }
        e
    })?;
    Ok(LoadedCase {
        path: path.to_path_buf(),
        source,
        spec,
        materials,
        variant: None,
    })
}

/// A command-line value as TOML: numbers, booleans and arrays as such, anything else a string.
pub fn parse_value(text: &str) -> toml::Value {
    let doc = format!("v = {text}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(text.to_string())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

/// One `key = value` applied over the case file, and where it came from (a `--set`
/// or a tier) for the messages.
struct Override {
    key: String,
    value: toml::Value,
    origin: String,
}

fn apply_overrides(
    path: &Path,
    spec: &CaseSpec,
    pairs: &[Override],
) -> Result<CaseSpec, CaseError> {
    let mut root = toml::Value::try_from(spec)
        .map_err(|e| CaseError::new(path, "", format!("internal: {e}")))?;
    let mut result = spec.clone();
    // One at a time, so that a refusal names the override that caused it.
    for o in pairs {
        set_path(path, &mut root, &o.key, o.value.clone()).map_err(|mut e| {
            e.message = format!("{} (set by {})", e.message, o.origin);
            e
        })?;
        result = root.clone().try_into::<CaseSpec>().map_err(|e| {
            let mut e = CaseError::from_value(path, &o.key, &e);
            e.message = format!("{} (set by {})", e.message, o.origin);
            e
        })?;
    }
    Ok(result)
}

fn set_path(
    path: &Path,
    root: &mut toml::Value,
    key: &str,
    value: toml::Value,
) -> Result<(), CaseError> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut node = root;
    for (depth, part) in parts.iter().enumerate() {
        let last = depth + 1 == parts.len();
        let here = parts[..=depth].join(".");
        node = match node {
            toml::Value::Table(t) => {
                if last {
                    let value = match t.get(*part) {
                        // An integer given for a float field stays a float.
                        Some(toml::Value::Float(_)) => match value {
                            toml::Value::Integer(i) => toml::Value::Float(i as f64),
                            v => v,
                        },
                        Some(_) => value,
                        None if t.is_empty() => value,
                        None => {
                            // Optional keys may be absent; the schema check after the
                            // overrides refuses names it does not know.
                            value
                        }
                    };
                    t.insert(part.to_string(), value);
                    return Ok(());
                }
                // A table the case leaves out (an optional one, or a misspelt one):
                // start it empty and let the schema check judge the result.
                t.entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(a) => {
                let idx: usize = part.parse().map_err(|_| {
                    CaseError::new(
                        path,
                        here.clone(),
                        format!(
                            "is a list: index its entries by number, 0 to {}",
                            a.len().saturating_sub(1)
                        ),
                    )
                })?;
                let len = a.len();
                if idx >= len {
                    return Err(CaseError::new(
                        path,
                        here,
                        match len {
                            0 => format!("no entry {idx}: the list is empty"),
                            1 => format!("no entry {idx}: the list has one entry, 0"),
                            n => format!("no entry {idx}: the list has entries 0 to {}", n - 1),
                        },
                    ));
                }
                if last {
                    a[idx] = value;
                    return Ok(());
                }
                &mut a[idx]
            }
            _ => {
                return Err(CaseError::new(
                    path,
                    here,
                    "is a value, not a table: it has no keys below it",
                ));
            }
        };
    }
    Ok(())
}

fn resolve_materials(
    path: &Path,
    source: &str,
    spec: &CaseSpec,
    library: &BTreeMap<String, MaterialSpec>,
) -> Result<BTreeMap<String, MaterialSpec>, CaseError> {
    let mut used = BTreeMap::new();
    for (k, body) in spec.bodies.iter().enumerate() {
        let m = spec
            .materials
            .get(&body.material)
            .or_else(|| library.get(&body.material))
            .ok_or_else(|| {
                let mut known: Vec<&str> = library
                    .keys()
                    .chain(spec.materials.keys())
                    .map(String::as_str)
                    .collect();
                known.sort();
                known.dedup();
                let known: Vec<String> = known.iter().map(|k| format!("`{k}`")).collect();
                let key = format!("bodies.{k}.material");
                CaseError::new(
                    path,
                    key.as_str(),
                    format!(
                        "unknown material `{}`; known: {}, or define it under [materials.{}] in the case",
                        body.material,
                        known.join(", "),
                        body.material
                    ),
                )
                .at_line(line_of_key(source, &key))
            })?;
        used.insert(body.material.clone(), m.clone());
    }
    Ok(used)
}
