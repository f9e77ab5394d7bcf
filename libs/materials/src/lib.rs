//! # gentlegrip-materials
//!
//! The four object materials of *multi-finger-biotac-force-control* (paper 004,
//! §4.1.1: paper, foam, plastic, metal) and how they are named among an object
//! belief's class labels (`material_paper` …). The estimator that writes the
//! material probabilities (`lstm_material`, eq 4) and the force target that reads
//! them (`material_slip_update`, eq 8) share these names through here, so the two
//! cannot drift apart.

/// Prefix of a material's class label in an object belief.
pub const LABEL_PREFIX: &str = "material_";

/// A material of paper 004.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Material {
    /// Paper.
    Paper,
    /// Foam.
    Foam,
    /// Plastic.
    Plastic,
    /// Metal.
    Metal,
}

impl Material {
    /// Every material, in the order of the detector's material head (eq 4).
    pub const ALL: [Material; 4] = [
        Material::Paper,
        Material::Foam,
        Material::Plastic,
        Material::Metal,
    ];

    /// The material's name (`paper`, `foam`, `plastic`, `metal`).
    pub const fn name(self) -> &'static str {
        match self {
            Material::Paper => "paper",
            Material::Foam => "foam",
            Material::Plastic => "plastic",
            Material::Metal => "metal",
        }
    }

    /// The material's class label in an object belief (`material_paper` …). Allocates.
    pub fn label(self) -> String {
        format!("{LABEL_PREFIX}{}", self.name())
    }

    /// From a class label or a bare name (`material_foam`, `foam`).
    pub fn from_label(label: &str) -> Option<Self> {
        let name = label.strip_prefix(LABEL_PREFIX).unwrap_or(label);
        Material::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The names of [`Material::ALL`], in the same order.
pub const NAMES: [&str; 4] = [
    Material::ALL[0].name(),
    Material::ALL[1].name(),
    Material::ALL[2].name(),
    Material::ALL[3].name(),
];

/// The most probable material among class `labels` with their `probabilities`
/// (paired in order); labels that name no material and non-finite probabilities
/// are passed over. `None` if no label is a material. Real-time safe.
pub fn most_probable(labels: &[String], probabilities: &[f64]) -> Option<Material> {
    labels
        .iter()
        .zip(probabilities)
        .filter_map(|(l, p)| Material::from_label(l).map(|m| (m, *p)))
        .filter(|(_, p)| p.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(m, _)| m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_and_names_round_trip() {
        assert_eq!(NAMES, ["paper", "foam", "plastic", "metal"]);
        for m in Material::ALL {
            assert_eq!(Material::from_label(&m.label()), Some(m));
            assert_eq!(Material::from_label(m.name()), Some(m));
        }
        assert_eq!(Material::Foam.label(), "material_foam");
        assert_eq!(Material::from_label("soft"), None);
        assert_eq!(Material::from_label("material_soft"), None);
    }

    #[test]
    fn the_most_probable_material_skips_other_labels_and_nan() {
        let labels: Vec<String> = ["paper", "metal", "hard", "material_foam"]
            .map(String::from)
            .into();
        let p = [0.2, 0.5, 0.9, f64::NAN];
        assert_eq!(most_probable(&labels, &p), Some(Material::Metal));
        let p = [0.2, 0.5, 0.9, 0.6];
        assert_eq!(most_probable(&labels, &p), Some(Material::Foam));
        assert_eq!(most_probable(&labels[2..3], &[1.0]), None);
        assert_eq!(most_probable(&[], &[]), None);
    }
}
