//! Object properties the world simulates.

use crate::error::SimError;
use serde::{Deserialize, Serialize};

fn default_poisson() -> f64 {
    0.45
}

/// A typical plastic's √(k ρ c), W s^½ m⁻² K⁻¹ (k 0.2 W/(m K), ρ 1000 kg/m³,
/// c 1800 J/(kg K)): objects that do not say theirs feel like plastic.
pub const DEFAULT_THERMAL_EFFUSIVITY: f64 = 600.0;

fn default_effusivity() -> f64 {
    DEFAULT_THERMAL_EFFUSIVITY
}

/// A graspable object, as written in a catalog. Every value is SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Name used on the command line (`--object`).
    pub name: String,
    /// Mass in kilograms.
    pub mass_kg: f64,
    /// Distance between the two grasped faces in metres.
    pub width_m: f64,
    /// Local radius of curvature at the grasp in metres (`inf` for flat faces).
    pub radius_m: f64,
    /// Elastic modulus E in pascals.
    pub elastic_modulus_pa: f64,
    /// Poisson ratio ν (default 0.45).
    #[serde(default = "default_poisson")]
    pub poisson_ratio: f64,
    /// Static friction coefficient μ against the finger pad.
    pub friction_static: f64,
    /// Kinetic friction coefficient μ_k ≤ μ.
    pub friction_kinetic: f64,
    /// Interfacial shear strength τ in pascals (paper 003 eq 1; default 0).
    #[serde(default)]
    pub shear_strength_pa: f64,
    /// Normal force per finger at which the object breaks, newtons (none: unbreakable).
    #[serde(default)]
    pub break_force_n: Option<f64>,
    /// Normal force per finger above which the object deforms permanently, newtons
    /// (perfectly plastic; none: elastic).
    #[serde(default)]
    pub yield_force_n: Option<f64>,
    /// Horizontal offset of the centre of mass from the grasp axis, metres (default 0):
    /// the weight then twists the object about the closing axis.
    #[serde(default)]
    pub com_offset_m: f64,
    /// Thermal effusivity √(k ρ c) of the surface, W s^½ m⁻² K⁻¹ (default
    /// [`DEFAULT_THERMAL_EFFUSIVITY`], a plastic): what a warm thermal sensor
    /// such as the BioTac's thermistor feels of the material.
    #[serde(default = "default_effusivity")]
    pub thermal_effusivity: f64,
    /// Class label used by classifiers and experiments (material such as "metal",
    /// hardness, produce class); empty if none.
    #[serde(default)]
    pub class: String,
    /// Where the values come from (paper, measurement, assumption).
    #[serde(default)]
    pub source: String,
}

impl ObjectSpec {
    /// A 150 g apple-like sphere, the simulator's default object.
    ///
    /// Values are assumptions of order-of-magnitude realism, not measurements:
    /// apple flesh moduli of a few MPa and μ ≈ 0.6 against silicone are typical.
    pub fn default_apple() -> Self {
        ObjectSpec {
            name: "apple".into(),
            mass_kg: 0.15,
            width_m: 0.07,
            radius_m: 0.035,
            elastic_modulus_pa: 3.0e6,
            poisson_ratio: 0.35,
            friction_static: 0.6,
            friction_kinetic: 0.5,
            shear_strength_pa: 0.0,
            break_force_n: None,
            yield_force_n: None,
            com_offset_m: 0.0,
            // Fruit is mostly water: k 0.5 W/(m K), ρ 1000 kg/m³, c 3600 J/(kg K).
            thermal_effusivity: 1350.0,
            class: String::new(),
            source: "assumption: typical apple size, mass and flesh modulus".into(),
        }
    }

    /// Check every property is finite and physically meaningful; `origin` names where it came from.
    pub fn validate(&self, origin: &str) -> Result<(), SimError> {
        self.check().map_err(|(key, why)| SimError::InvalidObject {
            origin: origin.to_string(),
            object: self.name.clone(),
            key: key.to_string(),
            why,
        })
    }

    /// The offending key and why, if a property is not finite or out of its physical range.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if self.name.trim().is_empty() {
            return Err(("name", "must not be empty".into()));
        }
        let positive = [
            ("mass_kg", self.mass_kg, "kg"),
            ("width_m", self.width_m, "m"),
            ("elastic_modulus_pa", self.elastic_modulus_pa, "Pa"),
            (
                "thermal_effusivity",
                self.thermal_effusivity,
                "W s^1/2 m^-2 K^-1",
            ),
        ];
        for (key, v, unit) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((
                    key,
                    format!("{v} must be a positive finite number of {unit}"),
                ));
            }
        }
        if self.radius_m.is_nan() || self.radius_m <= 0.0 {
            return Err((
                "radius_m",
                format!(
                    "{} must be positive (m), or inf for a flat face",
                    self.radius_m
                ),
            ));
        }
        if !(0.0..0.5).contains(&self.poisson_ratio) {
            return Err((
                "poisson_ratio",
                format!("{} is outside [0, 0.5)", self.poisson_ratio),
            ));
        }
        if !(self.friction_static > 0.0 && self.friction_static <= 3.0) {
            return Err((
                "friction_static",
                format!("{} is outside (0, 3]", self.friction_static),
            ));
        }
        if !(self.friction_kinetic > 0.0 && self.friction_kinetic <= self.friction_static) {
            return Err((
                "friction_kinetic",
                format!(
                    "{} must be in (0, friction_static = {}]",
                    self.friction_kinetic, self.friction_static
                ),
            ));
        }
        if !(self.shear_strength_pa.is_finite() && self.shear_strength_pa >= 0.0) {
            return Err((
                "shear_strength_pa",
                format!("{} must be ≥ 0 Pa", self.shear_strength_pa),
            ));
        }
        for (key, v) in [
            ("break_force_n", self.break_force_n),
            ("yield_force_n", self.yield_force_n),
        ] {
            if let Some(f) = v
                && !(f.is_finite() && f > 0.0)
            {
                return Err((key, format!("{f} must be a positive number of N")));
            }
        }
        Ok(())
    }

    /// Weight m g in newtons.
    pub fn weight_n(&self) -> f64 {
        self.mass_kg * crate::GRAVITY_M_PER_S2
    }
}
