//! Acceptance checks as recorded in a run's summary.

use serde::{Deserialize, Deserializer, Serialize};

/// One named acceptance check. A NaN value (a metric that could not be computed)
/// always fails. JSON has no NaN: serde_json writes it as `null`, and `null` reads
/// back as NaN.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Check {
    /// What is checked.
    pub name: String,
    /// Measured value.
    #[serde(deserialize_with = "nullable_f64")]
    pub value: f64,
    /// Reference value or bound.
    #[serde(deserialize_with = "nullable_f64")]
    pub reference: f64,
    /// Tolerance; its meaning depends on the constructor (see each).
    #[serde(deserialize_with = "nullable_f64")]
    pub tolerance: f64,
    /// Whether the check passed.
    pub passed: bool,
    /// Free-form remark (source of the reference, units, ...).
    #[serde(default)]
    pub note: String,
}

fn nullable_f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

impl Check {
    fn new(
        name: impl Into<String>,
        value: f64,
        reference: f64,
        tolerance: f64,
        passed: bool,
    ) -> Self {
        Self {
            name: name.into(),
            value,
            reference,
            tolerance,
            passed,
            note: String::new(),
        }
    }

    /// Passes if |value - reference| ≤ rel_tol · |reference|; `tolerance` = rel_tol
    /// (dimensionless). A zero reference then demands an exact match.
    pub fn within_relative(
        name: impl Into<String>,
        value: f64,
        reference: f64,
        rel_tol: f64,
    ) -> Self {
        let passed = (value - reference).abs() <= rel_tol * reference.abs();
        Self::new(name, value, reference, rel_tol, passed)
    }

    /// Passes if |value - reference| ≤ abs_tol; `tolerance` = abs_tol (units of value).
    pub fn within_absolute(
        name: impl Into<String>,
        value: f64,
        reference: f64,
        abs_tol: f64,
    ) -> Self {
        let passed = (value - reference).abs() <= abs_tol;
        Self::new(name, value, reference, abs_tol, passed)
    }

    /// Passes if value ≥ minimum; `reference` = minimum, `tolerance` = 0.
    pub fn at_least(name: impl Into<String>, value: f64, minimum: f64) -> Self {
        Self::new(name, value, minimum, 0.0, value >= minimum)
    }

    /// Passes if value ≤ maximum; `reference` = maximum, `tolerance` = 0.
    pub fn at_most(name: impl Into<String>, value: f64, maximum: f64) -> Self {
        Self::new(name, value, maximum, 0.0, value <= maximum)
    }

    /// The same check with `note` set.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.note = note.into();
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn semantics() {
        assert!(Check::within_relative("a", 1.019, 1.0, 0.02).passed);
        assert!(!Check::within_relative("a", 1.021, 1.0, 0.02).passed);
        assert!(!Check::within_relative("a", -1.0, 1.0, 0.5).passed);
        assert!(Check::within_relative("a", -1.01, -1.0, 0.02).passed);
        assert!(Check::within_absolute("b", 0.3, 0.0, 0.5).passed);
        assert!(!Check::within_absolute("b", -0.6, 0.0, 0.5).passed);
        assert!(Check::at_least("c", 2.0, 2.0).passed);
        assert!(!Check::at_least("c", 1.9, 2.0).passed);
        assert!(Check::at_most("d", 2.0, 2.0).passed);
        assert!(!Check::at_most("d", 2.1, 2.0).passed);
        for c in [
            Check::within_relative("n", f64::NAN, 1.0, 0.1),
            Check::within_absolute("n", f64::NAN, 1.0, 0.1),
            Check::at_least("n", f64::NAN, 1.0),
            Check::at_most("n", f64::NAN, 1.0),
        ] {
            assert!(!c.passed);
        }
        let c = Check::at_most("d", 1.0, 2.0);
        assert_eq!((c.reference, c.tolerance), (2.0, 0.0));
    }

    #[test]
    fn json_round_trip_with_nan_and_missing_note() {
        let c = Check::within_relative("period", 0.25, 0.254, 0.05).with_note("Gray 2001");
        let back: Check = serde_json::from_str(&serde_json::to_string(&c).unwrap()).unwrap();
        assert_eq!(back, c);
        let nan = Check::at_least("x", f64::NAN, 1.0);
        let json = serde_json::to_string(&nan).unwrap();
        assert!(json.contains("\"value\":null"));
        let back: Check = serde_json::from_str(&json).unwrap();
        assert!(back.value.is_nan() && !back.passed);
        let bare: Check = serde_json::from_str(
            r#"{"name":"n","value":1.0,"reference":1.0,"tolerance":0.0,"passed":true}"#,
        )
        .unwrap();
        assert_eq!(bare.note, "");
    }
}
