//! The per-object thresholds f_Nε and f̄_N that the paper chose by stiffness.

use gentlegrip_kaboli_regulation::KaboliRegulationParams;
use gentlegrip_sim::ObjectSpec;
use gentlegrip_sim::batch::PipelineSource;
use serde::Serialize;

/// f_Nε range, N (§IV-B).
pub const CONTACT_FORCE_RANGE_N: (f64, f64) = (0.2, 0.5);

/// f̄_N range, N (§IV-C).
pub const NORMAL_BOUND_RANGE_N: (f64, f64) = (2.0, 5.0);

/// The per-object thresholds the paper chose by stiffness.
#[derive(Debug, Clone, Serialize)]
pub struct ObjectBounds {
    /// Object name.
    pub object: String,
    /// Its elastic modulus, Pa.
    pub modulus_pa: f64,
    /// f_Nε, N.
    pub contact_force_n: f64,
    /// f̄_N, N.
    pub normal_bound_n: f64,
}

/// f_Nε and f̄_N for every object of `catalog`: log-linear in the elastic modulus
/// between the softest (lower ends) and the stiffest object (upper ends).
pub fn object_bounds(catalog: &[ObjectSpec]) -> Vec<ObjectBounds> {
    let logs: Vec<f64> = catalog.iter().map(|o| o.elastic_modulus_pa.ln()).collect();
    let lo = logs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lerp = |(a, b): (f64, f64), s: f64| a + (b - a) * s;
    catalog
        .iter()
        .zip(&logs)
        .map(|(o, &l)| {
            let s = if hi > lo { (l - lo) / (hi - lo) } else { 0.5 };
            ObjectBounds {
                object: o.name.clone(),
                modulus_pa: o.elastic_modulus_pa,
                contact_force_n: lerp(CONTACT_FORCE_RANGE_N, s),
                normal_bound_n: lerp(NORMAL_BOUND_RANGE_N, s),
            }
        })
        .collect()
}

/// `source` with the object's f_Nε and f̄_N set on its `kaboli_regulation` target's
/// parameters; other targets (the built-in grasp) are returned unchanged. The
/// values are range-checked when a trial builds the pipeline.
pub fn with_object_bounds(source: &PipelineSource, b: &ObjectBounds) -> PipelineSource {
    let mut config = source.config.clone();
    let Some(target) = config
        .target
        .as_any_mut()
        .downcast_mut::<KaboliRegulationParams>()
    else {
        return source.clone();
    };
    target.contact_force_n = b.contact_force_n;
    target.normal_bound_n = b.normal_bound_n;
    PipelineSource {
        origin: format!(
            "{} (f_Nε {:.2} N, f̄_N {:.2} N for {})",
            source.origin, b.contact_force_n, b.normal_bound_n, b.object
        ),
        config,
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;
    use gentlegrip_sim::Catalog;

    #[test]
    fn bounds_span_the_papers_ranges_by_stiffness() {
        let catalog = Catalog::builtin("deformable-com").unwrap();
        let b = object_bounds(&catalog.objects);
        let by = |name: &str| b.iter().find(|x| x.object == name).unwrap();
        let soft = catalog
            .objects
            .iter()
            .min_by(|a, b| a.elastic_modulus_pa.total_cmp(&b.elastic_modulus_pa))
            .unwrap();
        let stiff = catalog
            .objects
            .iter()
            .max_by(|a, b| a.elastic_modulus_pa.total_cmp(&b.elastic_modulus_pa))
            .unwrap();
        assert_eq!(by(&soft.name).normal_bound_n, 2.0);
        assert_eq!(by(&soft.name).contact_force_n, 0.2);
        assert!((by(&stiff.name).normal_bound_n - 5.0).abs() < 1e-12);
        assert!((by(&stiff.name).contact_force_n - 0.5).abs() < 1e-12);
        // Stiffer never gets a lower bound.
        for x in &b {
            for y in &b {
                if x.modulus_pa < y.modulus_pa {
                    assert!(x.normal_bound_n < y.normal_bound_n);
                }
            }
        }
    }
}
