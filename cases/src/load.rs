//! Reading a case file and the material library, applying tiers and `--set`
//! overrides, and refusing unphysical values.

use crate::dimensions::{bbox, extent, overlap_box};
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
        validate(path, &source, &spec, &materials)?;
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

fn positive(path: &Path, source: &str, key: &str, value: f64, what: &str) -> Result<(), CaseError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(
            CaseError::new(path, key, format!("must be a positive {what}, got {value}"))
                .at_line(line_of_key(source, key)),
        )
    }
}

/// Refuses unphysical or inconsistent values with the key that holds them.
pub fn validate(
    path: &Path,
    source: &str,
    spec: &CaseSpec,
    materials: &BTreeMap<String, MaterialSpec>,
) -> Result<(), CaseError> {
    let err = |key: &str, msg: String| {
        Err(CaseError::new(path, key, msg).at_line(line_of_key(source, key)))
    };
    let dim = spec.case.dimension;
    crate::dimensions::check_case(path, source, spec)?;
    positive(path, source, "time.end", spec.time.end, "time in seconds")?;
    for (k, &t) in spec.time.snapshots.iter().enumerate() {
        if !(0.0..=spec.time.end).contains(&t) {
            return err(
                "time.snapshots",
                format!(
                    "snapshot {k} at {t} s is outside [0, time.end = {}]",
                    spec.time.end
                ),
            );
        }
    }
    if let Some(dt) = spec.time.history_interval {
        positive(path, source, "time.history_interval", dt, "time in seconds")?;
    }
    if spec.resolution.nx == 0 {
        return err(
            "resolution.nx",
            "must be a whole number of particles ≥ 1, got 0".into(),
        );
    }
    if spec.resolution.ny == Some(0) {
        return err(
            "resolution.ny",
            "must be a whole number of particles ≥ 1, got 0".into(),
        );
    }
    positive(
        path,
        source,
        "resolution.length",
        spec.resolution.length,
        "length in metres",
    )?;
    if let Some(h) = spec.resolution.height {
        positive(path, source, "resolution.height", h, "length in metres")?;
    }
    positive(
        path,
        source,
        "numerics.h_over_spacing",
        spec.numerics.h_over_spacing,
        "ratio (1.2-1.5 for the cubic spline)",
    )?;
    if !(spec.numerics.cfl > 0.0 && spec.numerics.cfl <= 1.0) {
        return err(
            "numerics.cfl",
            format!("must lie in (0, 1], got {}", spec.numerics.cfl),
        );
    }
    if !spec.physics.packages.contains(&PackageName::Hydro) {
        return err(
            "physics.packages",
            "must include \"hydro\" (continuity, momentum and energy)".into(),
        );
    }
    if spec.physics.packages.contains(&PackageName::Plasticity)
        && !spec
            .physics
            .packages
            .contains(&PackageName::DeviatoricStress)
    {
        return err(
            "physics.packages",
            "\"plasticity\" needs \"deviatoric_stress\"".into(),
        );
    }
    for (k, v) in spec.variants.iter().enumerate() {
        let plain = !v.name.is_empty()
            && v.name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if !plain || spec.variants[..k].iter().any(|w| w.name == v.name) {
            return err(
                &format!("variants.{k}.name"),
                format!(
                    "must be a distinct name of lower-case letters, digits and `_` (it names the run `{}_<name>`), got `{}`",
                    spec.case.name, v.name
                ),
            );
        }
    }
    let damage_on = spec.physics.packages.contains(&PackageName::TensileDamage);
    match (&spec.damage, damage_on) {
        (None, true) => return err(
            "damage",
            "the \"tensile_damage\" package needs a [damage] table with weibull_k and weibull_m"
                .into(),
        ),
        (Some(d), _) => {
            positive(
                path,
                source,
                "damage.weibull_k",
                d.weibull_k,
                "flaw density in flaws per m³",
            )?;
            positive(
                path,
                source,
                "damage.weibull_m",
                d.weibull_m,
                "Weibull exponent",
            )?;
            if let Some(t) = d.thickness {
                positive(path, source, "damage.thickness", t, "thickness in metres")?;
            }
            if !(d.crack_speed_fraction > 0.0 && d.crack_speed_fraction <= 1.0) {
                return err(
                    "damage.crack_speed_fraction",
                    format!(
                        "must lie in (0, 1] (c_g/c_l; 0.4 for Grady-Kipp), got {}",
                        d.crack_speed_fraction
                    ),
                );
            }
            if d.flaws_per_node == 0 {
                return err("damage.flaws_per_node", "must be at least 1".into());
            }
            // The flaws are compared with σ_t/E: a material with no shear modulus (a
            // fluid) has no Young's modulus, and its flaws would never activate.
            if damage_on {
                for body in &spec.bodies {
                    let flawed = d.materials.is_empty() || d.materials.contains(&body.material);
                    let fluid = materials
                        .get(&body.material)
                        .is_some_and(|m| matches!(m.strength, StrengthSpec::None));
                    if flawed && fluid {
                        return err(
                            "damage.materials",
                            format!(
                                "would put flaws on `{}` (body `{}`), which has no strength and so no Young's modulus; list the solid materials that carry flaws",
                                body.material, body.name
                            ),
                        );
                    }
                }
            }
            for m in &d.materials {
                if !spec.bodies.iter().any(|b| &b.material == m) {
                    let used: Vec<String> = spec
                        .bodies
                        .iter()
                        .map(|b| format!("`{}`", b.material))
                        .collect();
                    return err(
                        "damage.materials",
                        format!(
                            "names `{m}`, which no body is made of; the bodies' materials: {}",
                            used.join(", ")
                        ),
                    );
                }
            }
        }
        (None, false) => {}
    }
    if spec.bodies.is_empty() {
        return err("bodies", "a case needs at least one body".into());
    }
    for (name, m) in materials {
        validate_material(path, source, name, m)?;
    }
    for (k, b) in spec.bodies.iter().enumerate() {
        let key = |f: &str| format!("bodies.{k}.{f}");
        if !(b.density > 0.0 && b.density.is_finite()) {
            return Err(CaseError::new(
                path,
                key("density"),
                format!("must be a positive density in kg/m³, got {}", b.density),
            )
            .at_line(line_of_key(source, &key("density"))));
        }
        positive(
            path,
            source,
            &key("spacing_factor"),
            b.spacing_factor,
            "factor",
        )?;
        crate::dimensions::check_shape(path, source, spec, k, &b.shape)?;
        if let Some(v) = &b.velocity {
            if v.len() != dim {
                return err(
                    &key("velocity"),
                    format!("needs {dim} components, got {}", v.len()),
                );
            }
        }
        match (b.pressure, &materials[&b.material].eos) {
            (Some(_), EosSpec::IdealGas { .. }) | (None, _) => {}
            (Some(_), _) => return err(&key("pressure"), "an initial pressure is only accepted for an ideal gas; give specific_internal_energy".into()),
        }
        if b.initial_deviatoric_stress.is_some() && dim != 2 {
            return err(
                &key("initial_deviatoric_stress"),
                "is [S_xx, S_yy, S_xy] of a 2-D case".into(),
            );
        }
        if let Some(c) = b.radial_clearance {
            let (ShapeSpec::Rectangle { min, max }, GeometryName::Axisymmetric) =
                (&b.shape, spec.case.geometry)
            else {
                return err(
                    &key("radial_clearance"),
                    "applies to a rectangle in an axisymmetric case (r = x)".into(),
                );
            };
            let (dx, _) = crate::lattice::base_spacing(spec);
            let room = (max[0] - min[0]) / (dx * b.spacing_factor);
            if !(c >= 0.0 && c < room - 1.0) {
                return err(
                    &key("radial_clearance"),
                    format!(
                        "must lie in [0, {:.2}) spacings (the body spans {room:.2} spacings in r at this resolution), got {c}",
                        room - 1.0
                    ),
                );
            }
        }
        if let Some(j) = b.jitter {
            if !(0.0..0.5).contains(&j) {
                return err(
                    &key("jitter"),
                    format!(
                        "must lie in [0, 0.5) (a fraction of the spacing, 0.1 = ±10 %), got {j}"
                    ),
                );
            }
        }
    }
    if let Some(LoadingSpec::Uniform { v0, direction }) = &spec.loading {
        let v0 = *v0;
        if !v0.is_finite() {
            return err(
                "loading.v0",
                format!("must be a finite speed in m/s, got {v0}"),
            );
        }
        let along = match dim {
            1 => direction[0].abs(),
            2 => direction[0].hypot(direction[1]),
            _ => direction.iter().map(|d| d * d).sum::<f64>().sqrt(),
        };
        if !(along.is_finite() && along > 0.0) {
            let axes = if dim == 3 { "[x, y, z]" } else { "[x, y]" };
            return err(
                "loading.direction",
                format!("must be a non-zero finite vector {axes}, got {direction:?}"),
            );
        }
    }
    if let Some(LoadingSpec::RadialInflow { speed }) = spec.loading {
        positive(path, source, "loading.speed", speed, "speed in m/s")?;
    }
    if let Some(LoadingSpec::RadialMode { radius, root, .. }) = spec.loading {
        positive(path, source, "loading.radius", radius, "length in metres")?;
        positive(path, source, "loading.root", root, "number")?;
    }
    if spec.case.geometry == GeometryName::Axisymmetric {
        if dim != 2 {
            return err(
                "case.geometry",
                format!("\"axisymmetric\" needs dimension = 2 (x = r, y = z), got {dim}"),
            );
        }
        if spec.physics.density == DensityName::Summation {
            return err(
                "physics.density",
                "axisymmetric geometry integrates the continuity equation; summed density is not implemented".into(),
            );
        }
        if spec.physics.packages.contains(&PackageName::Xsph) {
            return err(
                "physics.packages",
                "\"xsph\" is not implemented in axisymmetric geometry".into(),
            );
        }
        if spec.damage.as_ref().is_some_and(|d| d.thickness.is_some()) {
            return err(
                "damage.thickness",
                "has no meaning in axisymmetric geometry: a node's flaw volume is its ring's, 2π r A".into(),
            );
        }
        for (k, b) in spec.bodies.iter().enumerate() {
            let (lo, _) = bbox(&b.shape);
            if lo[0] < 0.0 {
                return err(
                    &format!("bodies.{k}.shape"),
                    format!(
                        "reaches r = {} < 0; in axisymmetric geometry x = r ≥ 0",
                        lo[0]
                    ),
                );
            }
        }
        for (k, b) in spec.boundaries.iter().enumerate() {
            if let BoundarySpec::Mirror { normal, .. } = b {
                if normal.first().is_some_and(|&nx| nx != 0.0) {
                    return err(
                        &format!("boundaries.{k}.normal"),
                        "in axisymmetric geometry a mirror is a plane z = const (normal [0, ±1]); the axis r = 0 is implied".into(),
                    );
                }
            }
        }
    }
    for (a, ba) in spec.bodies.iter().enumerate() {
        for (b, bb) in spec.bodies.iter().enumerate().skip(a + 1) {
            if let Some(overlap) = overlap_box(&ba.shape, &bb.shape) {
                return err(
                    &format!("bodies.{b}.shape"),
                    format!(
                        "overlaps body {a} (`{}`) in {overlap}; bodies must not share space",
                        ba.name
                    ),
                );
            }
        }
    }
    for (k, probe) in spec.output.probes.iter().enumerate() {
        if probe.region.min.len() != dim || probe.region.max.len() != dim {
            return err(
                &format!("output.probes.{k}.region"),
                format!("min and max need {dim} components"),
            );
        }
        let inside = spec.bodies.iter().any(|b| {
            let s = crate::lattice::spacing(spec).map(|d| d * b.spacing_factor);
            crate::lattice::lattice_touches(
                &b.shape,
                s,
                &probe.region.min,
                &probe.region.max,
                bbox(&b.shape),
            )
        });
        if !inside {
            return err(
                &format!("output.probes.{k}.region"),
                format!(
                    "probe `{}` holds no particle of any body: move its region onto the material, which lies within {}",
                    probe.name,
                    extent(spec)
                ),
            );
        }
    }
    // Every format can be written in every scene (1-D to 3-D, planar or (r, z)); the
    // list must hold a table the checks and the report read.
    if !(spec.output.writes(OutputFormat::Csv) || spec.output.writes(OutputFormat::Parquet)) {
        return err(
            "output.formats",
            "the checks and the report read the snapshots as CSV or Parquet: list `csv` or `parquet` (allowed: `csv`, `vtk`, `parquet`)".into(),
        );
    }
    for (k, bnd) in spec.boundaries.iter().enumerate() {
        match bnd {
            BoundarySpec::Held {
                region,
                motion,
                velocity,
            } => {
                if region.min.len() != dim || region.max.len() != dim {
                    return err(
                        &format!("boundaries.{k}.region"),
                        format!("min and max need {dim} components"),
                    );
                }
                if let Some(v) = velocity {
                    if v.len() != dim {
                        return err(
                            &format!("boundaries.{k}.velocity"),
                            format!("needs {dim} components"),
                        );
                    }
                }
                if *motion == HeldMotion::RigidRotation
                    && !matches!(spec.loading, Some(LoadingSpec::RigidRotation { .. }))
                {
                    return err(
                        &format!("boundaries.{k}.motion"),
                        "\"rigid_rotation\" follows a [loading] of kind \"rigid_rotation\"".into(),
                    );
                }
            }
            BoundarySpec::Mirror { point, normal } => {
                if point.len() != dim || normal.len() != dim {
                    return err(
                        &format!("boundaries.{k}"),
                        format!("point and normal need {dim} components"),
                    );
                }
                let n: f64 = normal.iter().map(|x| x * x).sum::<f64>().sqrt();
                if !(n > 0.0) {
                    return err(
                        &format!("boundaries.{k}.normal"),
                        "must be a non-zero vector".into(),
                    );
                }
            }
        }
    }
    Ok(())
}

fn validate_material(
    path: &Path,
    source: &str,
    name: &str,
    m: &MaterialSpec,
) -> Result<(), CaseError> {
    let key = |f: &str| format!("materials.{name}.{f}");
    match &m.eos {
        EosSpec::IdealGas { gamma } => {
            if !(*gamma > 1.0) {
                return Err(CaseError::new(
                    path,
                    key("eos.gamma"),
                    format!("must exceed 1, got {gamma}"),
                )
                .at_line(line_of_key(source, &key("eos.gamma"))));
            }
        }
        EosSpec::Linear { rho0, bulk_modulus } => {
            positive(path, source, &key("eos.rho0"), *rho0, "density in kg/m³")?;
            positive(
                path,
                source,
                &key("eos.bulk_modulus"),
                *bulk_modulus,
                "modulus in Pa",
            )?;
        }
        EosSpec::MieGruneisen {
            rho0,
            c0,
            eta_min,
            eta_max,
            min_pressure,
            ..
        } => {
            positive(path, source, &key("eos.rho0"), *rho0, "density in kg/m³")?;
            positive(path, source, &key("eos.c0"), *c0, "sound speed in m/s")?;
            if !(*eta_min > 0.0 && eta_min < eta_max) {
                return Err(CaseError::new(path, key("eos.eta_min"), format!("the compression bounds need 0 < eta_min < eta_max, got [{eta_min}, {eta_max}]"))
                    .at_line(line_of_key(source, &key("eos.eta_min"))));
            }
            if let Some(p) = min_pressure {
                if !(p.is_finite() && *p <= 0.0) {
                    return Err(CaseError::new(path, key("eos.min_pressure"), format!("must be a finite pressure ≤ 0 Pa (the most tension the material carries), got {p}"))
                        .at_line(line_of_key(source, &key("eos.min_pressure"))));
                }
            }
        }
    }
    match &m.strength {
        StrengthSpec::None => {}
        StrengthSpec::Elastic { shear_modulus } => positive(
            path,
            source,
            &key("strength.shear_modulus"),
            *shear_modulus,
            "modulus in Pa",
        )?,
        StrengthSpec::ElasticPlastic {
            shear_modulus,
            yield_stress,
        } => {
            positive(
                path,
                source,
                &key("strength.shear_modulus"),
                *shear_modulus,
                "modulus in Pa",
            )?;
            positive(
                path,
                source,
                &key("strength.yield_stress"),
                *yield_stress,
                "stress in Pa",
            )?;
        }
        StrengthSpec::SteinbergGuinan {
            g0,
            y0,
            y_max,
            tm0,
            atomic_weight,
            ..
        } => {
            positive(path, source, &key("strength.g0"), *g0, "modulus in Pa")?;
            positive(path, source, &key("strength.y0"), *y0, "stress in Pa")?;
            positive(path, source, &key("strength.tm0"), *tm0, "temperature in K")?;
            positive(
                path,
                source,
                &key("strength.atomic_weight"),
                *atomic_weight,
                "molar mass in kg/mol",
            )?;
            if y_max < y0 {
                return Err(CaseError::new(
                    path,
                    key("strength.y_max"),
                    format!("must be at least y0 = {y0}, got {y_max}"),
                )
                .at_line(line_of_key(source, &key("strength.y_max"))));
            }
        }
    }
    Ok(())
}
