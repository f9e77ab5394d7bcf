//! Object catalogs: TOML files of objects with their properties and sources.

use crate::error::SimError;
use crate::files::InputFile;
use crate::object::ObjectSpec;
use gentlegrip_class_priors::PriorCatalog;
use gentlegrip_core::toml_file::{FileError, KeySegment};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A named list of objects.
///
/// ```toml
/// name = "my-objects"
/// source = "where the numbers come from"
///
/// [[objects]]
/// name = "apple"
/// mass_kg = 0.15
/// width_m = 0.07
/// radius_m = 0.035
/// elastic_modulus_pa = 3.0e6
/// friction_static = 0.6
/// friction_kinetic = 0.5
/// source = "assumption"
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Catalog {
    /// Catalog name.
    pub name: String,
    /// Where the values come from, for the catalog as a whole.
    #[serde(default)]
    pub source: String,
    /// The objects.
    pub objects: Vec<ObjectSpec>,
}

impl Catalog {
    /// Names of the built-in catalogs: the object catalogs, then the class-prior
    /// catalogs (`produce`), which list each class's class-average instance.
    pub fn builtin_names() -> Vec<&'static str> {
        let mut names = <Self as InputFile>::builtin_names();
        names.extend(PriorCatalog::builtin_names());
        names
    }

    /// A built-in catalog by name; a class-prior catalog's name gives
    /// [`Self::class_averages`] of it.
    pub fn builtin(name: &str) -> Result<Self, SimError> {
        match PriorCatalog::builtin(name) {
            Ok(priors) => Ok(Self::class_averages(&priors)),
            Err(_) => <Self as InputFile>::builtin(name).map_err(|e| match e {
                SimError::Unknown { what, name, .. } => SimError::Unknown {
                    what,
                    name,
                    known: Self::builtin_names().join(", "),
                },
                other => other,
            }),
        }
    }

    /// One object per class of `priors`, every property at the class mean,
    /// named after its class (paper 003's class-average objects).
    pub fn class_averages(priors: &PriorCatalog) -> Self {
        Catalog {
            name: priors.name.clone(),
            source: format!(
                "class-average instances of the prior catalog `{}`: {}",
                priors.name, priors.source
            ),
            objects: priors
                .classes
                .iter()
                .map(crate::classes::class_average_instance)
                .collect(),
        }
    }

    /// Read a catalog file; errors name the file, line:column and key.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SimError> {
        <Self as InputFile>::load(path.as_ref())
    }

    /// Parse catalog text; `origin` names it in messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, SimError> {
        <Self as InputFile>::parse(text, origin)
    }

    fn check_values(&self, text: &str, origin: &str) -> Result<(), SimError> {
        if self.objects.is_empty() {
            return Err(FileError::at(
                text,
                origin,
                &[KeySegment::Key("objects".into())],
                "a catalog needs at least one object",
            )
            .into());
        }
        for (i, o) in self.objects.iter().enumerate() {
            let at = |key: &str| {
                vec![
                    KeySegment::Key("objects".into()),
                    KeySegment::Index(i),
                    KeySegment::Key(key.into()),
                ]
            };
            if let Err((key, why)) = o.check() {
                return Err(FileError::at(
                    text,
                    origin,
                    &at(key),
                    format!("object `{}`: {why}", o.name),
                )
                .into());
            }
            if self.objects[..i].iter().any(|p| p.name == o.name) {
                return Err(FileError::at(
                    text,
                    origin,
                    &at("name"),
                    format!("object `{}` appears twice", o.name),
                )
                .into());
            }
        }
        Ok(())
    }

    /// The object called `name`.
    pub fn get(&self, name: &str) -> Result<&ObjectSpec, SimError> {
        self.objects
            .iter()
            .find(|o| o.name == name)
            .ok_or_else(|| SimError::Unknown {
                what: "object",
                name: name.to_string(),
                known: self
                    .objects
                    .iter()
                    .map(|o| o.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
}

impl InputFile for Catalog {
    const WHAT: &'static str = "catalog";
    const BUILTIN: &'static [(&'static str, &'static str)] = &[
        ("default", include_str!("../catalogs/default.toml")),
        (
            "gentle-grasping",
            include_str!("../catalogs/gentle-grasping.toml"),
        ),
        (
            "deformable-com",
            include_str!("../catalogs/deformable-com.toml"),
        ),
        (
            "biotac-materials",
            include_str!("../catalogs/biotac-materials.toml"),
        ),
        ("vit-train", include_str!("../catalogs/vit-train.toml")),
        ("vit-unseen", include_str!("../catalogs/vit-unseen.toml")),
    ];

    fn check(&self, text: &str, origin: &str) -> Result<(), SimError> {
        self.check_values(text, origin)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_parse() {
        for name in Catalog::builtin_names() {
            let c = Catalog::builtin(name).unwrap_or_else(|e| panic!("{e}"));
            assert!(!c.objects.is_empty());
        }
    }

    #[test]
    fn paper_catalogs_have_the_papers_object_counts() {
        assert_eq!(
            Catalog::builtin("gentle-grasping").unwrap().objects.len(),
            28
        );
        assert_eq!(
            Catalog::builtin("deformable-com").unwrap().objects.len(),
            10
        );
        let b = Catalog::builtin("biotac-materials").unwrap();
        assert_eq!(b.objects.len(), 12);
        for m in ["paper", "foam", "plastic", "metal"] {
            assert_eq!(b.objects.iter().filter(|o| o.class == m).count(), 3, "{m}");
        }
    }

    const ONE: &str = "name = \"t\"\n\n[[objects]]\nname = \"a\"\nmass_kg = 0.1\nwidth_m = 0.05\nradius_m = 0.02\nelastic_modulus_pa = 1e6\nfriction_static = 0.5\nfriction_kinetic = 0.4\n";

    #[test]
    fn a_valid_catalog_loads_and_finds_objects() {
        let c = Catalog::from_toml(ONE, "t.toml").unwrap();
        assert_eq!(c.get("a").unwrap().mass_kg, 0.1);
        let e = c.get("b").unwrap_err().to_string();
        assert!(e.contains("unknown object `b`; known: a"), "{e}");
    }

    fn error(text: &str) -> String {
        Catalog::from_toml(text, "t.toml").unwrap_err().to_string()
    }

    #[test]
    fn negative_mass_names_line_and_key() {
        let e = error(&ONE.replace("mass_kg = 0.1", "mass_kg = -0.1"));
        assert!(e.starts_with("t.toml:5:"), "{e}");
        assert!(e.contains("objects[0].mass_kg"), "{e}");
    }

    #[test]
    fn nan_is_refused() {
        let e = error(&ONE.replace("width_m = 0.05", "width_m = nan"));
        assert!(e.contains("objects[0].width_m"), "{e}");
    }

    #[test]
    fn friction_out_of_range_is_refused() {
        let e = error(&ONE.replace("friction_static = 0.5", "friction_static = 7.0"));
        assert!(
            e.contains("objects[0].friction_static") && e.contains("(0, 3]"),
            "{e}"
        );
        let e = error(&ONE.replace("friction_kinetic = 0.4", "friction_kinetic = 0.9"));
        assert!(e.contains("friction_kinetic"), "{e}");
    }

    #[test]
    fn unknown_and_missing_keys_are_refused() {
        let e = error(&ONE.replace("mass_kg", "mass_g"));
        assert!(e.contains("mass_g") && e.starts_with("t.toml:"), "{e}");
        let e = error(&ONE.replace("radius_m = 0.02\n", ""));
        assert!(e.contains("radius_m"), "{e}");
    }

    #[test]
    fn finite_but_absurd_values_are_refused_with_line_and_key() {
        // (replace, with, key, line): each value is a finite (or NaN/inf) number no
        // graspable object has; the message names the file, line:column and key.
        let cases = [
            ("mass_kg = 0.1", "mass_kg = 1e308", "mass_kg", 5),
            ("width_m = 0.05", "width_m = 1e-9", "width_m", 6),
            ("radius_m = 0.02", "radius_m = 1e-300", "radius_m", 7),
            (
                "elastic_modulus_pa = 1e6",
                "elastic_modulus_pa = 1e-300",
                "elastic_modulus_pa",
                8,
            ),
        ];
        for (from, to, key, line) in cases {
            let e = error(&ONE.replace(from, to));
            assert!(e.starts_with(&format!("t.toml:{line}:")), "{to}: {e}");
            assert!(e.contains(&format!("key `objects[0].{key}`")), "{to}: {e}");
            assert!(e.contains("is outside ["), "{to}: {e}");
        }
        for offset in ["nan", "inf", "-inf", "5.0"] {
            let e = error(&format!("{ONE}com_offset_m = {offset}\n"));
            assert!(
                e.starts_with("t.toml:11:") && e.contains("key `objects[0].com_offset_m`"),
                "{offset}: {e}"
            );
        }
        for (key, value) in [
            ("break_force_n", "1e300"),
            ("yield_force_n", "0.0"),
            ("thermal_effusivity", "1e-300"),
            ("shear_strength_pa", "1e300"),
        ] {
            let e = error(&format!("{ONE}{key} = {value}\n"));
            assert!(
                e.starts_with("t.toml:11:") && e.contains(&format!("objects[0].{key}")),
                "{key} = {value}: {e}"
            );
        }
    }

    #[test]
    fn flat_faces_and_every_built_in_object_lie_in_range() {
        let c = Catalog::from_toml(&ONE.replace("radius_m = 0.02", "radius_m = inf"), "t.toml");
        assert!(c.is_ok(), "{c:?}");
        for name in Catalog::builtin_names() {
            for o in Catalog::builtin(name).unwrap().objects {
                o.check()
                    .unwrap_or_else(|(k, w)| panic!("{name}: {}: {k}: {w}", o.name));
            }
        }
    }

    #[test]
    fn duplicate_names_are_refused() {
        let twice = format!("{ONE}{}", &ONE[ONE.find("[[objects]]").unwrap()..]);
        assert!(error(&twice).contains("appears twice"));
    }
}
