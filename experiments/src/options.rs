//! Options as data: every experiment declares its options as a list of
//! [`ParamSpec`]s (name, unit, default, range, doc), and a caller fills an
//! [`OptionValues`] from that list, so a command line (or any other front end)
//! is generated from the list rather than written per experiment.

use crate::error::{ExperimentError, Result};
use gentlegrip_core::registry::{ParamSpec, ParamValue};
use std::path::PathBuf;

/// One option's value.
#[derive(Debug, Clone, PartialEq)]
pub enum OptionValue {
    /// A real number.
    Float(f64),
    /// A whole number that may be negative.
    Int(i64),
    /// A whole number of at least 0 (seeds take the whole `u64` range).
    Unsigned(u64),
    /// A flag.
    Bool(bool),
    /// Text: a name, a path, or a comma-separated list of names.
    Text(String),
}

impl OptionValue {
    /// The value a spec's default stands for.
    pub fn of_default(default: ParamValue) -> Self {
        match default {
            ParamValue::Float(v) => OptionValue::Float(v),
            ParamValue::Int(v) => {
                u64::try_from(v).map_or(OptionValue::Int(v), OptionValue::Unsigned)
            }
            ParamValue::Bool(v) => OptionValue::Bool(v),
            ParamValue::Str(v) => OptionValue::Text(v.to_string()),
        }
    }

    /// The value as text, as [`OptionValues::set_text`] reads it back.
    pub fn text(&self) -> String {
        match self {
            OptionValue::Float(v) => v.to_string(),
            OptionValue::Int(v) => v.to_string(),
            OptionValue::Unsigned(v) => v.to_string(),
            OptionValue::Bool(v) => v.to_string(),
            OptionValue::Text(v) => v.clone(),
        }
    }
}

/// The spec called `name` in `specs`.
pub fn spec_named<'a>(specs: &'a [ParamSpec], name: &str) -> Option<&'a ParamSpec> {
    specs.iter().find(|s| s.name == name)
}

/// Refuse `value` of the option `spec` when it lies outside the spec's range
/// (`100000000 is outside 1..=10000`, `NaN is outside [0, 1]`).
pub fn check_range(spec: &ParamSpec, value: f64, shown: &dyn std::fmt::Display) -> Result<()> {
    if spec.allows(value) {
        return Ok(());
    }
    let range = match spec.default {
        ParamValue::Int(_) if spec.max.is_finite() => format!("{}..={}", spec.min, spec.max),
        ParamValue::Int(_) => format!("{}..", spec.min),
        _ => spec.range_text(),
    };
    Err(ExperimentError::invalid(
        spec.name,
        format!("{shown} is outside {range}"),
    ))
}

/// Refuse `value` of the option `name` of `specs` when it lies outside its range;
/// an option `specs` does not declare is not checked.
pub fn check_named(
    specs: &[ParamSpec],
    name: &str,
    value: f64,
    shown: &dyn std::fmt::Display,
) -> Result<()> {
    spec_named(specs, name).map_or(Ok(()), |s| check_range(s, value, shown))
}

/// The values of one experiment's options, every option present (its default
/// until set).
#[derive(Debug, Clone, PartialEq)]
pub struct OptionValues {
    specs: &'static [ParamSpec],
    values: Vec<OptionValue>,
}

impl OptionValues {
    /// Every option of `specs` at its default.
    pub fn defaults(specs: &'static [ParamSpec]) -> Self {
        OptionValues {
            specs,
            values: specs
                .iter()
                .map(|s| OptionValue::of_default(s.default))
                .collect(),
        }
    }

    /// The options these values are for.
    pub fn specs(&self) -> &'static [ParamSpec] {
        self.specs
    }

    fn index(&self, name: &str) -> Result<usize> {
        self.specs
            .iter()
            .position(|s| s.name == name)
            .ok_or_else(|| {
                let known: Vec<&str> = self.specs.iter().map(|s| s.name).collect();
                ExperimentError::invalid(
                    name,
                    format!("is not an option here; known: {}", known.join(", ")),
                )
            })
    }

    /// Set the option `name`; the value must be of the option's kind (a whole
    /// number is taken for a real one). Ranges are checked when the experiment runs.
    pub fn set(&mut self, name: &str, value: OptionValue) -> Result<&mut Self> {
        let i = self.index(name)?;
        let spec = &self.specs[i];
        let value = match (spec.default, value) {
            (ParamValue::Float(_), OptionValue::Int(v)) => OptionValue::Float(v as f64),
            (ParamValue::Float(_), OptionValue::Unsigned(v)) => OptionValue::Float(v as f64),
            (ParamValue::Float(_), v @ OptionValue::Float(_))
            | (ParamValue::Int(_), v @ (OptionValue::Int(_) | OptionValue::Unsigned(_)))
            | (ParamValue::Bool(_), v @ OptionValue::Bool(_))
            | (ParamValue::Str(_), v @ OptionValue::Text(_)) => v,
            (_, v) => {
                return Err(ExperimentError::invalid(
                    name,
                    format!("{} is not {}", v.text(), kind_text(spec.default)),
                ));
            }
        };
        self.values[i] = value;
        Ok(self)
    }

    /// Set the option `name` from text, read as the option's kind.
    pub fn set_text(&mut self, name: &str, text: &str) -> Result<&mut Self> {
        let i = self.index(name)?;
        let spec = &self.specs[i];
        let not = || {
            ExperimentError::invalid(name, format!("`{text}` is not {}", kind_text(spec.default)))
        };
        let value = match spec.default {
            ParamValue::Float(_) => OptionValue::Float(text.trim().parse().map_err(|_| not())?),
            ParamValue::Int(_) => match text.trim().parse::<u64>() {
                Ok(v) => OptionValue::Unsigned(v),
                Err(_) => OptionValue::Int(text.trim().parse().map_err(|_| not())?),
            },
            ParamValue::Bool(_) => OptionValue::Bool(text.trim().parse().map_err(|_| not())?),
            ParamValue::Str(_) => OptionValue::Text(text.to_string()),
        };
        self.values[i] = value;
        Ok(self)
    }

    /// The value of the option `name`.
    pub fn get(&self, name: &str) -> Result<&OptionValue> {
        Ok(&self.values[self.index(name)?])
    }

    /// A whole number of at least 0.
    pub fn u64(&self, name: &str) -> Result<u64> {
        match self.get(name)? {
            OptionValue::Unsigned(v) => Ok(*v),
            OptionValue::Int(v) => u64::try_from(*v)
                .map_err(|_| ExperimentError::invalid(name, format!("{v} is below 0"))),
            v => Err(ExperimentError::invalid(
                name,
                format!("{} is not a whole number", v.text()),
            )),
        }
    }

    /// A whole number of at least 0 that fits a `usize`.
    pub fn usize(&self, name: &str) -> Result<usize> {
        let v = self.u64(name)?;
        usize::try_from(v).map_err(|_| ExperimentError::invalid(name, format!("{v} is too large")))
    }

    /// A real number.
    pub fn f64(&self, name: &str) -> Result<f64> {
        match self.get(name)? {
            OptionValue::Float(v) => Ok(*v),
            OptionValue::Int(v) => Ok(*v as f64),
            OptionValue::Unsigned(v) => Ok(*v as f64),
            v => Err(ExperimentError::invalid(
                name,
                format!("{} is not a number", v.text()),
            )),
        }
    }

    /// Text.
    pub fn text(&self, name: &str) -> Result<&str> {
        match self.get(name)? {
            OptionValue::Text(v) => Ok(v),
            v => Err(ExperimentError::invalid(
                name,
                format!("{} is not text", v.text()),
            )),
        }
    }

    /// A comma-separated list of names, each trimmed; empty text is the empty list.
    pub fn list(&self, name: &str) -> Result<Vec<String>> {
        Ok(self
            .text(name)?
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect())
    }

    /// A path; empty text is none.
    pub fn path(&self, name: &str) -> Result<Option<PathBuf>> {
        let text = self.text(name)?;
        Ok((!text.is_empty()).then(|| PathBuf::from(text)))
    }
}

fn kind_text(default: ParamValue) -> &'static str {
    match default {
        ParamValue::Float(_) => "a number",
        ParamValue::Int(_) => "a whole number",
        ParamValue::Bool(_) => "true or false",
        ParamValue::Str(_) => "text",
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;

    static SPECS: [ParamSpec; 4] = [
        ParamSpec::int("trials", "1", 15, 1, 10_000, "Trials."),
        ParamSpec::int("seed", "1", 1, 0, i64::MAX, "Seed."),
        ParamSpec::float("learning_rate", "1", 1e-3, 0.0, 1.0, "Rate."),
        ParamSpec::text("objects", "", "Names."),
    ];

    #[test]
    fn values_start_at_the_defaults_and_read_back_typed() {
        let mut v = OptionValues::defaults(&SPECS);
        assert_eq!(v.u64("trials").unwrap(), 15);
        assert_eq!(v.f64("learning_rate").unwrap(), 1e-3);
        assert!(v.list("objects").unwrap().is_empty());
        v.set_text("objects", "a, b,").unwrap();
        assert_eq!(v.list("objects").unwrap(), ["a", "b"]);
        v.set_text("seed", "18446744073709551615").unwrap();
        assert_eq!(v.u64("seed").unwrap(), u64::MAX);
        v.set("learning_rate", OptionValue::Unsigned(1)).unwrap();
        assert_eq!(v.f64("learning_rate").unwrap(), 1.0);
    }

    #[test]
    fn errors_name_the_option_field() {
        let mut v = OptionValues::defaults(&SPECS);
        let e = v.set_text("trials", "many").unwrap_err().to_string();
        assert_eq!(e, "trials `many` is not a whole number");
        let e = v.set_text("trails", "1").unwrap_err().to_string();
        assert!(
            e.starts_with("trails is not an option here; known: trials"),
            "{e}"
        );
        v.set_text("trials", "-3").unwrap();
        assert_eq!(
            v.u64("trials").unwrap_err().to_string(),
            "trials -3 is below 0"
        );
        let e = check_range(&SPECS[0], 1e8, &100_000_000).unwrap_err();
        assert_eq!(e.to_string(), "trials 100000000 is outside 1..=10000");
        let e = check_range(&SPECS[2], f64::NAN, &f64::NAN).unwrap_err();
        assert_eq!(e.to_string(), "learning_rate NaN is outside [0, 1]");
        assert!(v.set("objects", OptionValue::Bool(true)).is_err());
    }
}
