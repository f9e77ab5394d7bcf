//! Objects drawn from class priors (paper 003): an instance of a
//! [`ClassPrior`] from `gentlegrip-class-priors` as an [`ObjectSpec`].
//!
//! Each property is drawn from its log-normal within [`DRAW_Z_LIMIT`]
//! standard deviations (in log space), and [`check_catalog`] makes sure that
//! whole band lies in the property's physical range, so every instance of a
//! checked catalog is a valid object.

use crate::error::SimError;
use crate::object::{ObjectSpec, PhysicalRange};
use gentlegrip_class_priors::{ClassPrior, PriorCatalog};

/// Draws lie within this many standard deviations of ln X: 4 keeps all but
/// 6 in 100,000 draws of a property as the log-normal gives them.
pub const DRAW_Z_LIMIT: f64 = 4.0;

/// The physical range of the object field each prior of a class becomes.
fn range_of(key: &str) -> Option<PhysicalRange> {
    Some(match key {
        "mass_kg" => ObjectSpec::MASS_KG,
        "width_m" => ObjectSpec::WIDTH_M,
        "radius_m" => ObjectSpec::RADIUS_M,
        "elastic_modulus_pa" => ObjectSpec::ELASTIC_MODULUS_PA,
        "friction_static" => ObjectSpec::FRICTION_STATIC,
        "shear_strength_pa" => ObjectSpec::SHEAR_STRENGTH_PA,
        "yield_force_n" => ObjectSpec::FORCE_LIMIT_N,
        _ => return None,
    })
}

/// Check that every instance `catalog` can draw is a valid object: each
/// property's band of ±[`DRAW_Z_LIMIT`] σ inside its physical range, and the
/// Poisson ratio in its range.
pub fn check_catalog(catalog: &PriorCatalog) -> Result<(), SimError> {
    for class in &catalog.classes {
        let invalid = |key: &str, why: String| SimError::InvalidObject {
            origin: format!("prior catalog `{}`", catalog.name),
            object: class.name.clone(),
            key: key.to_string(),
            why,
        };
        for (key, prior) in class.properties() {
            let range = range_of(key).ok_or_else(|| {
                invalid(key, "a prior the simulator has no object field for".into())
            })?;
            let d = prior.distribution();
            let (lo, hi) = (d.at_z(-DRAW_Z_LIMIT), d.at_z(DRAW_Z_LIMIT));
            if !(range.allows(lo) && range.allows(hi)) {
                return Err(invalid(
                    key,
                    format!(
                        "draws in [{lo:.4e}, {hi:.4e}] reach outside the physical range {}",
                        range.text()
                    ),
                ));
            }
        }
        if !ObjectSpec::POISSON_RATIO.allows(class.poisson_ratio) {
            return Err(invalid(
                "poisson_ratio",
                format!(
                    "{} is outside {}",
                    class.poisson_ratio,
                    ObjectSpec::POISSON_RATIO.text()
                ),
            ));
        }
    }
    Ok(())
}

/// The class-average instance of `class` (every property at its mean),
/// named after the class: what `Catalog::builtin("produce")` lists.
pub fn class_average_instance(class: &ClassPrior) -> ObjectSpec {
    instance(class, class.name.clone(), |p| p.mean)
}

/// Draw instance `index` of `class` (named `<class>-<index>`), its class
/// recorded in [`ObjectSpec::class`]. Draws of a catalog that passed
/// [`check_catalog`] are valid objects.
pub fn sample_instance(
    class: &ClassPrior,
    index: usize,
    rng: &mut (impl rand::Rng + ?Sized),
) -> ObjectSpec {
    instance(class, format!("{}-{index}", class.name), |p| {
        p.distribution().sample_within(rng, DRAW_Z_LIMIT)
    })
}

fn instance(
    class: &ClassPrior,
    name: String,
    mut draw: impl FnMut(&gentlegrip_class_priors::PropertyPrior) -> f64,
) -> ObjectSpec {
    let mu = draw(&class.friction_static);
    let mass_kg = draw(&class.mass_kg);
    let width_m = draw(&class.width_m);
    let radius_m = draw(&class.radius_m);
    let elastic_modulus_pa = draw(&class.elastic_modulus_pa);
    let shear_strength_pa = draw(&class.shear_strength_pa);
    let yield_force_n = class.yield_force_n.as_ref().map(&mut draw);
    ObjectSpec {
        name,
        mass_kg,
        width_m,
        radius_m,
        elastic_modulus_pa,
        poisson_ratio: class.poisson_ratio,
        friction_static: mu,
        friction_kinetic: mu * class.kinetic_ratio,
        stribeck_speed_m_per_s: crate::object::DEFAULT_STRIBECK_SPEED_M_PER_S,
        shear_strength_pa,
        break_force_n: None,
        yield_force_n,
        com_offset_m: 0.0,
        height_m: None,
        liquid_mass_kg: 0.0,
        thermal_effusivity: crate::object::DEFAULT_THERMAL_EFFUSIVITY,
        class: class.name.clone(),
        source: format!("drawn from the class prior `{}`", class.name),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn the_produce_priors_draw_valid_objects_near_their_means() {
        let catalog = PriorCatalog::builtin("produce").unwrap();
        check_catalog(&catalog).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        for class in &catalog.classes {
            let objects: Vec<ObjectSpec> = (0..400)
                .map(|i| sample_instance(class, i, &mut rng))
                .collect();
            for o in &objects {
                o.check()
                    .unwrap_or_else(|(k, w)| panic!("{}: {k}: {w}", o.name));
                assert_eq!(o.class, class.name);
            }
            let mean = objects.iter().map(|o| o.mass_kg).sum::<f64>() / objects.len() as f64;
            assert!(
                (mean / class.mass_kg.mean - 1.0).abs() < 0.1,
                "{}: {mean}",
                class.name
            );
        }
    }

    #[test]
    fn a_catalog_that_could_draw_an_impossible_object_is_refused() {
        let mut catalog = PriorCatalog::builtin("produce").unwrap();
        // μ ≈ 2 with a 100 % spread: +4 σ is far beyond the range's 3.
        catalog.classes[0].friction_static.mean = 2.0;
        catalog.classes[0].friction_static.sd = 2.0;
        let e = check_catalog(&catalog).unwrap_err().to_string();
        assert!(
            e.contains("friction_static") && e.contains("physical range"),
            "{e}"
        );
    }
}
