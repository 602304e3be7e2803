//! The `[validation]` table of a case: which reference its run is checked against and
//! the numbers that reference needs. Each kind lists the keys it reads, so a misspelt
//! or foreign key (`rod_lenght`, a tube's `peak_tolerance` on a rod) is refused at load
//! with the kind's allowed keys, instead of being ignored and its default used.
//!
//! The table stays as written in the case (the record carries it as given); this
//! schema checks it.

use crate::error::{CaseError, line_of_key};
use serde::Deserialize;
use std::path::Path;

/// The kinds of reference and their keys. `energy_tolerance` (the bound on the energy
/// budget's relative error) is read for every kind.
#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[allow(dead_code)]
enum ValidationSpec {
    Sod(Sod),
    Piston(Piston),
    Plate(Plate),
    CylinderBreathing(CylinderBreathing),
    Spinning(Spinning),
    TensileRod(TensileRod),
    FlyerPlate(FlyerPlate),
    TensileDisk(TensileDisk),
    Noh(Noh),
    TaylorAnvil(TaylorAnvil),
    ExpandingTube(ExpandingTube),
    Clumping(Clumping),
    Robustness(Robustness),
}

/// Sod's shock tube against the exact Riemann solution.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Sod {
    diaphragm: Option<f64>,
    window: Option<[f64; 2]>,
    l1_tolerance: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The elastic-plastic piston against Rankine-Hugoniot.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Piston {
    piston_velocity: Option<f64>,
    front_tolerance: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The oscillating plate against thin-plate theory.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Plate {
    length: Option<f64>,
    thickness: Option<f64>,
    period_tolerance: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The breathing cylinder against its Bessel-root period.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct CylinderBreathing {
    radius: Option<f64>,
    probe: Option<String>,
    period_tolerance: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The rigidly spinning body against exact rotation.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Spinning {
    omega: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The tensile rod's fragments against Grady-Kipp.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct TensileRod {
    rod_length: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The flyer plate's VISAR trace against the HEL, the impact speed and the arrival.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct FlyerPlate {
    impact_velocity: Option<f64>,
    probe: Option<String>,
    arrival_tolerance: Option<f64>,
    precursor_tolerance: Option<f64>,
    plateau_tolerance: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The tensile disk: symmetry, mirrors, rim turn-around, fragments.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct TensileDisk {
    radius: Option<f64>,
    rim_probes: Option<Vec<String>>,
    energy_tolerance: Option<f64>,
}

/// Noh's implosion against its exact post-shock state.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Noh {
    post_shock_window: Option<[f64; 2]>,
    wall_radius: Option<f64>,
    bin_width: Option<f64>,
    density_tolerance: Option<f64>,
    shock_tolerance: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The Taylor anvil against Johnson & Cook (1983).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct TaylorAnvil {
    wall: Option<f64>,
    length_tolerance: Option<f64>,
    diameter_tolerance: Option<f64>,
    rest_kinetic_fraction: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The expanding tube's probes against the VISAR records.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct ExpandingTube {
    probes: Option<Vec<String>>,
    references: Option<Vec<String>>,
    fragment_masses: Option<String>,
    peak_tolerance: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// The stretched bar's clumping metric.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Clumping {
    clumping_threshold: Option<f64>,
    energy_tolerance: Option<f64>,
}

/// A hard run's stability.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct Robustness {
    max_energy_error: Option<f64>,
    references: Option<Vec<String>>,
    fragment_masses: Option<String>,
    energy_tolerance: Option<f64>,
}

/// Refuses a `[validation]` table with no or an unknown `kind`, a key its kind does
/// not read, or a value of the wrong type, naming the key and the allowed ones.
///
/// Every kind also takes `open`: a table of the kind's gates that are open (a known
/// failure under study), each with its reason, which the checks then show as figures
/// with what the gate would have said (`open = { "rod.breaks" = "why" }`).
pub fn check_table(path: &Path, source: &str, table: &toml::Table) -> Result<(), CaseError> {
    let mut table = table.clone();
    if let Some(open) = table.remove("open") {
        let ok = open.as_table().is_some_and(|t| {
            t.values()
                .all(|v| v.as_str().is_some_and(|s| !s.trim().is_empty()))
        });
        if !ok {
            let err = CaseError::new(
                path,
                "validation.open",
                "must be a table of check names, each with its reason as text, e.g. open = { \"rod.breaks\" = \"why it is open\" }",
            );
            return Err(err.at_line(line_of_key(source, "validation.open")));
        }
    }
    let Err(e) = toml::Value::Table(table).try_into::<ValidationSpec>() else {
        return Ok(());
    };
    let message = e.message();
    let err = if message.starts_with("unknown variant") || message.contains("field `kind`") {
        let mut err = CaseError::from_value(path, "validation.kind", &e);
        err.key = "validation.kind".into();
        if message.contains("missing field `kind`") {
            err.message = "is required: the kind of reference the run is checked against".into();
        }
        err
    } else {
        let mut err = CaseError::from_value(path, "validation", &e);
        if !err.key.starts_with("validation") {
            err.key = format!("validation.{}", err.key);
        }
        err
    };
    let line = line_of_key(source, &err.key).or_else(|| line_of_key(source, "validation"));
    Err(err.at_line(line))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(text: &str) -> Result<(), CaseError> {
        let table: toml::Table = toml::from_str(text).unwrap();
        check_table(Path::new("case.toml"), text, &table)
    }

    #[test]
    fn every_kind_takes_its_own_keys() {
        assert!(check("kind = \"tensile_rod\"\nrod_length = 0.2\n").is_ok());
        assert!(
            check("kind = \"noh\"\npost_shock_window = [0.05, 0.15]\nwall_radius = 0.03\n").is_ok()
        );
        assert!(check("kind = \"taylor_anvil\"\nwall = 0.0\nenergy_tolerance = 1\n").is_ok());
    }

    #[test]
    fn open_gates_are_a_table_of_reasons() {
        assert!(
            check("kind = \"tensile_rod\"\nopen = { \"rod.breaks\" = \"under study\" }\n").is_ok()
        );
        for bad in [
            "open = [\"rod.breaks\"]",
            "open = { \"rod.breaks\" = 1 }",
            "open = { \"rod.breaks\" = \" \" }",
        ] {
            let e = check(&format!("kind = \"tensile_rod\"\n{bad}\n")).unwrap_err();
            assert_eq!(e.key, "validation.open", "{bad}: {e}");
        }
    }

    #[test]
    fn a_misspelt_key_is_named_with_the_allowed_ones() {
        let e = check("kind = \"tensile_rod\"\nrod_lenght = 0.3\n").unwrap_err();
        assert_eq!(e.key, "validation.rod_lenght", "{e}");
        assert!(
            e.message.contains("rod_length") && e.message.contains("energy_tolerance"),
            "{e}"
        );
        // Another kind's key is foreign here.
        let e = check("kind = \"tensile_rod\"\npeak_tolerance = 0.25\n").unwrap_err();
        assert_eq!(e.key, "validation.peak_tolerance", "{e}");
    }

    #[test]
    fn kind_must_be_known_and_present() {
        let e = check("kind = \"tensile_rood\"\n").unwrap_err();
        assert_eq!(e.key, "validation.kind", "{e}");
        assert!(
            e.message.contains("tensile_rod") && e.message.contains("expanding_tube"),
            "{e}"
        );
        let e = check("rod_length = 0.2\n").unwrap_err();
        assert_eq!(e.key, "validation.kind", "{e}");
    }

    #[test]
    fn a_value_of_the_wrong_type_is_refused() {
        let e = check("kind = \"tensile_rod\"\nrod_length = \"long\"\n").unwrap_err();
        assert!(e.key.starts_with("validation"), "{e}");
        assert!(e.message.contains("got"), "{e}");
    }
}
