//! A named list of class priors, built in or read from TOML, checked on load.

use crate::class::ClassPrior;
use crate::error::PriorError;
use gentlegrip_core::ClassName;
use gentlegrip_core::toml_file::{self, FileError, KeySegment};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The built-in catalogs: (name, TOML text).
const BUILTIN: &[(&str, &str)] = &[
    ("produce", include_str!("../catalogs/produce.toml")),
    (
        "paper000-groups",
        include_str!("../catalogs/paper000-groups.toml"),
    ),
];

/// A named list of class priors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PriorCatalog {
    /// Catalog name.
    pub name: String,
    /// Where the catalog as a whole comes from, and how its values were chosen.
    #[serde(default)]
    pub source: String,
    /// The classes.
    pub classes: Vec<ClassPrior>,
}

impl PriorCatalog {
    /// Names of the built-in catalogs.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTIN.iter().map(|(n, _)| *n).collect()
    }

    /// A built-in catalog by name.
    pub fn builtin(name: &str) -> Result<Self, PriorError> {
        let (_, text) =
            BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| PriorError::UnknownCatalog {
                    name: name.to_string(),
                    known: Self::builtin_names().join(", "),
                })?;
        Self::from_toml(text, &format!("<built-in prior catalog {name}>"))
    }

    /// Read a catalog file; errors name the file, line:column and key.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, PriorError> {
        let path = path.as_ref();
        let (catalog, text): (Self, String) = toml_file::read(path)?;
        catalog.check(&text, &path.display().to_string())?;
        Ok(catalog)
    }

    /// Parse catalog text; `origin` names it in messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, PriorError> {
        let catalog: Self = toml_file::from_str(text, origin)?;
        catalog.check(text, origin)?;
        Ok(catalog)
    }

    /// What a stage's parameters name: the file `file` if not empty (read
    /// through the build context, so it resolves and is cached as every stage
    /// file is), else the built-in catalog `builtin`.
    pub fn for_stage(
        builtin: &str,
        file: &str,
        ctx: &gentlegrip_core::BuildContext<'_>,
    ) -> Result<std::sync::Arc<Self>, gentlegrip_core::ParamsError> {
        if file.is_empty() {
            return Self::builtin(builtin)
                .map(std::sync::Arc::new)
                .map_err(|e| gentlegrip_core::ParamsError::Invalid(e.to_string()));
        }
        ctx.load(
            file,
            gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
            |bytes| {
                let text = std::str::from_utf8(bytes).map_err(|e| format!("not UTF-8: {e}"))?;
                Self::from_toml(text, file).map_err(|e| e.to_string())
            },
        )
    }

    /// The class called `name`.
    pub fn get(&self, name: &str) -> Result<&ClassPrior, PriorError> {
        self.index_of(name)
            .map(|i| &self.classes[i])
            .ok_or_else(|| PriorError::UnknownClass {
                name: name.to_string(),
                catalog: self.name.clone(),
                known: self.names().join(", "),
            })
    }

    /// Index of the class called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.classes.iter().position(|c| c.name == name)
    }

    /// The class names in catalog order.
    pub fn names(&self) -> Vec<&str> {
        self.classes.iter().map(|c| c.name.as_str()).collect()
    }

    fn check(&self, text: &str, origin: &str) -> Result<(), FileError> {
        let at = |i: usize, key: &str, why: String| {
            let mut path = vec![KeySegment::Key("classes".into()), KeySegment::Index(i)];
            if !key.is_empty() {
                path.push(KeySegment::Key(key.into()));
            }
            FileError::at(text, origin, &path, why)
        };
        if self.classes.is_empty() {
            return Err(FileError::at(
                text,
                origin,
                &[KeySegment::Key("classes".into())],
                "the catalog has no class",
            ));
        }
        for (i, c) in self.classes.iter().enumerate() {
            if ClassName::new(&c.name).is_none() {
                return Err(at(
                    i,
                    "name",
                    format!(
                        "class name `{}` must be 1 to {} bytes",
                        c.name,
                        ClassName::MAX_BYTES
                    ),
                ));
            }
            if self.classes[..i].iter().any(|d| d.name == c.name) {
                return Err(at(i, "name", format!("class `{}` appears twice", c.name)));
            }
            for (key, p) in c.properties() {
                let problem = p.distribution().problem().or_else(|| {
                    let needs_positive = key != "shear_strength_pa";
                    (needs_positive && p.mean <= 0.0)
                        .then(|| format!("mean {} must be > 0", p.mean))
                });
                if let Some(why) = problem {
                    return Err(at(i, key, format!("class `{}`: {why}", c.name)));
                }
                if p.source.trim().is_empty() {
                    return Err(at(
                        i,
                        key,
                        format!(
                            "class `{}`: `source` is empty (cite a measurement or say `assumed: …`)",
                            c.name
                        ),
                    ));
                }
            }
            if !(0.0..0.5).contains(&c.poisson_ratio) {
                return Err(at(
                    i,
                    "poisson_ratio",
                    format!(
                        "class `{}`: {} must be in [0, 0.5)",
                        c.name, c.poisson_ratio
                    ),
                ));
            }
            if !(c.kinetic_ratio > 0.0 && c.kinetic_ratio <= 1.0) {
                return Err(at(
                    i,
                    "kinetic_ratio",
                    format!("class `{}`: {} must be in (0, 1]", c.name, c.kinetic_ratio),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::class::Theta;
    use rand::SeedableRng;

    const ONE: &str = r#"name = "t"
[[classes]]
name = "c"
elastic_modulus_pa = { mean = 1e6, sd = 2e5, source = "s" }
mass_kg = { mean = 0.1, sd = 0.02, source = "s" }
friction_static = { mean = 0.5, sd = 0.1, source = "s" }
shear_strength_pa = { mean = 0.0, sd = 0.0, source = "s" }
width_m = { mean = 0.05, sd = 0.005, source = "s" }
radius_m = { mean = 0.02, sd = 0.002, source = "s" }
"#;

    #[test]
    fn the_built_in_catalog_loads_and_every_class_samples_positive_properties() {
        let c = PriorCatalog::builtin("produce").unwrap();
        assert!(c.classes.len() >= 20, "{}", c.classes.len());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for class in &c.classes {
            let mean = class.mean_theta();
            assert!(class.ln_prior(&mean).is_finite(), "{}", class.name);
            for _ in 0..100 {
                let t = class.sample_theta(&mut rng);
                assert!(t.to_array().iter().all(|x| x.is_finite() && *x >= 0.0));
                assert!(t.elastic_modulus_pa > 0.0 && t.mass_kg > 0.0 && t.friction > 0.0);
            }
        }
    }

    #[test]
    fn the_prior_density_is_highest_near_the_class_and_absent_outside_it() {
        let c = PriorCatalog::from_toml(ONE, "t.toml").unwrap();
        let class = c.get("c").unwrap();
        let near = class.mean_theta();
        let far = Theta {
            elastic_modulus_pa: 5e6,
            ..near
        };
        assert!(class.ln_prior(&near) > class.ln_prior(&far));
        // τ is a fixed zero: any other value is impossible.
        let sticky = Theta {
            shear_strength_pa: 10.0,
            ..near
        };
        assert_eq!(class.ln_prior(&sticky), f64::NEG_INFINITY);
    }

    #[test]
    fn bad_values_are_located() {
        for (from, to, line, key) in [
            (
                "mean = 1e6, sd = 2e5",
                "mean = -1e6, sd = 2e5",
                4,
                "elastic_modulus_pa",
            ),
            (
                "mean = 0.1, sd = 0.02",
                "mean = nan, sd = 0.02",
                5,
                "mass_kg",
            ),
            (
                "mean = 0.5, sd = 0.1",
                "mean = 0.0, sd = 0.0",
                6,
                "friction_static",
            ),
            (
                "mean = 0.05, sd = 0.005",
                "mean = 0.05, sd = -1.0",
                8,
                "width_m",
            ),
            (
                "radius_m = { mean = 0.02, sd = 0.002, source = \"s\" }",
                "radius_m = { mean = 0.02, sd = 0.002, source = \" \" }",
                9,
                "radius_m",
            ),
        ] {
            let text = ONE.replace(from, to);
            let e = PriorCatalog::from_toml(&text, "t.toml")
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with(&format!("t.toml:{line}:"))
                    && e.contains(&format!("classes[0].{key}")),
                "{to}: {e}"
            );
        }
        let twice = format!("{ONE}{}", &ONE[ONE.find("[[classes]]").unwrap()..]);
        let e = PriorCatalog::from_toml(&twice, "t.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("appears twice"), "{e}");
        let long = ONE.replace("name = \"c\"", &format!("name = \"{}\"", "x".repeat(40)));
        assert!(
            PriorCatalog::from_toml(&long, "t.toml")
                .unwrap_err()
                .to_string()
                .contains("bytes")
        );
        let unknown = ONE.replace("name = \"c\"", "name = \"c\"\ncolour = \"red\"");
        assert!(PriorCatalog::from_toml(&unknown, "t.toml").is_err());
    }

    #[test]
    fn unknown_classes_and_catalogs_are_typed_errors() {
        let c = PriorCatalog::from_toml(ONE, "t.toml").unwrap();
        assert!(matches!(
            c.get("pear"),
            Err(PriorError::UnknownClass { .. })
        ));
        assert!(matches!(
            PriorCatalog::builtin("vegetables"),
            Err(PriorError::UnknownCatalog { .. })
        ));
        assert!(matches!(
            PriorCatalog::load("/nonexistent/priors.toml"),
            Err(PriorError::File(_))
        ));
    }
}
