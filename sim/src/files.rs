//! The one way every simulator input file (catalog, class catalog, scenario) is
//! read: built in by name, or from a TOML file, checked, errors located.

use crate::error::SimError;
use gentlegrip_core::toml_file;
use serde::de::DeserializeOwned;
use std::path::Path;

/// A TOML input with built-in instances and a located check of its values.
pub(crate) trait InputFile: DeserializeOwned + Sized {
    /// What it is, for messages ("catalog", "scenario").
    const WHAT: &'static str;
    /// Built-in instances: (name, TOML text).
    const BUILTIN: &'static [(&'static str, &'static str)];

    /// Check values beyond their types; errors locate the key in `text`.
    fn check(&self, text: &str, origin: &str) -> Result<(), SimError>;

    fn builtin_names() -> Vec<&'static str> {
        Self::BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    fn builtin(name: &str) -> Result<Self, SimError> {
        let (_, text) = Self::BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| SimError::Unknown {
                what: Self::WHAT,
                name: name.to_string(),
                known: Self::builtin_names().join(", "),
            })?;
        Self::parse(text, &format!("<built-in {} {name}>", Self::WHAT))
    }

    fn load(path: &Path) -> Result<Self, SimError> {
        let (value, text): (Self, String) = toml_file::read(path)?;
        value.check(&text, &path.display().to_string())?;
        Ok(value)
    }

    fn parse(text: &str, origin: &str) -> Result<Self, SimError> {
        let value: Self = toml_file::from_str(text, origin)?;
        value.check(text, origin)?;
        Ok(value)
    }
}
