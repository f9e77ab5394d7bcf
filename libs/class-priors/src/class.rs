//! One class's prior: θ = (E, m, μ, τ) and the geometry the simulator needs.

use crate::log_normal::LogNormal;
use serde::{Deserialize, Serialize};

/// One property's prior with the source of its numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropertyPrior {
    /// Arithmetic mean, in the property's unit.
    pub mean: f64,
    /// Arithmetic standard deviation, same unit.
    pub sd: f64,
    /// Where the numbers come from, or `assumed: …` with the reasoning.
    pub source: String,
}

impl PropertyPrior {
    /// The log-normal with this mean and sd.
    pub fn distribution(&self) -> LogNormal {
        LogNormal {
            mean: self.mean,
            sd: self.sd,
        }
    }
}

/// Paper 003's object properties θ = (E, m, μ, τ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Theta {
    /// Elastic modulus E, Pa.
    pub elastic_modulus_pa: f64,
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Static friction coefficient μ against the pad.
    pub friction: f64,
    /// Interfacial shear strength τ, Pa.
    pub shear_strength_pa: f64,
}

impl Theta {
    /// Number of properties.
    pub const DIM: usize = 4;
    /// Property names in [`Self::to_array`] order, for reports.
    pub const NAMES: [&'static str; Self::DIM] = ["E", "m", "μ", "τ"];

    /// [E, m, μ, τ].
    pub fn to_array(self) -> [f64; Self::DIM] {
        [
            self.elastic_modulus_pa,
            self.mass_kg,
            self.friction,
            self.shear_strength_pa,
        ]
    }

    /// Write these properties, with standard deviations `sd`, into an
    /// object belief at `now`: E, τ, μ of every finger, and the weight m g.
    /// Real-time safe.
    pub fn write_to(
        &self,
        sd: &Theta,
        belief: &mut gentlegrip_core::ObjectBelief,
        now: gentlegrip_core::Time,
    ) {
        let g = gentlegrip_minimum_force::GRAVITY_M_PER_S2;
        belief
            .elastic_modulus_pa
            .set(self.elastic_modulus_pa, sd.elastic_modulus_pa, now);
        belief
            .shear_strength_pa
            .set(self.shear_strength_pa, sd.shear_strength_pa, now);
        for mu in belief.friction.iter_mut() {
            mu.set(self.friction, sd.friction, now);
        }
        belief.weight_n.set(self.mass_kg * g, sd.mass_kg * g, now);
    }

    /// From [E, m, μ, τ].
    pub fn from_array(a: [f64; Self::DIM]) -> Self {
        Theta {
            elastic_modulus_pa: a[0],
            mass_kg: a[1],
            friction: a[2],
            shear_strength_pa: a[3],
        }
    }
}

/// A class of objects (a produce class): a log-normal prior per property,
/// independent of each other (diagonal covariance: with a handful of instances
/// per class, no source gives correlations), plus the class's geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClassPrior {
    /// Class name (at most [`gentlegrip_core::ClassName::MAX_BYTES`] bytes).
    pub name: String,
    /// Elastic modulus E of the flesh or skin under the pad, Pa.
    pub elastic_modulus_pa: PropertyPrior,
    /// Mass m, kg.
    pub mass_kg: PropertyPrior,
    /// Static friction coefficient μ against the pad.
    pub friction_static: PropertyPrior,
    /// Interfacial shear strength τ against the pad, Pa (`mean = 0, sd = 0`: none).
    pub shear_strength_pa: PropertyPrior,
    /// Width between the jaws, m.
    pub width_m: PropertyPrior,
    /// Local radius of curvature at the contact, m.
    pub radius_m: PropertyPrior,
    /// Poisson ratio ν (fixed per class; default 0.45, near-incompressible flesh).
    #[serde(default = "default_poisson")]
    pub poisson_ratio: f64,
    /// Kinetic friction as a fraction of static, in (0, 1] (default 0.85).
    #[serde(default = "default_kinetic_ratio")]
    pub kinetic_ratio: f64,
    /// Normal force per finger at which an instance bruises permanently, N (none: elastic).
    #[serde(default)]
    pub yield_force_n: Option<PropertyPrior>,
}

fn default_poisson() -> f64 {
    0.45
}

fn default_kinetic_ratio() -> f64 {
    0.85
}

impl ClassPrior {
    /// The four property priors in [`Theta::to_array`] order.
    pub fn theta_priors(&self) -> [LogNormal; Theta::DIM] {
        [
            self.elastic_modulus_pa.distribution(),
            self.mass_kg.distribution(),
            self.friction_static.distribution(),
            self.shear_strength_pa.distribution(),
        ]
    }

    /// The class-average properties (arithmetic means): paper 003's Class Prior baseline.
    pub fn mean_theta(&self) -> Theta {
        Theta::from_array(self.theta_priors().map(|d| d.mean))
    }

    /// One draw of θ.
    pub fn sample_theta(&self, rng: &mut (impl rand::Rng + ?Sized)) -> Theta {
        let priors = self.theta_priors();
        let mut out = [0.0; Theta::DIM];
        for (o, d) in out.iter_mut().zip(priors) {
            *o = d.sample(rng);
        }
        Theta::from_array(out)
    }

    /// ln p(θ | c), the sum of the four log densities.
    pub fn ln_prior(&self, theta: &Theta) -> f64 {
        self.theta_priors()
            .iter()
            .zip(theta.to_array())
            .map(|(d, x)| d.ln_pdf(x))
            .sum()
    }

    /// Every property prior with its key, for checks and reports.
    pub fn properties(&self) -> Vec<(&'static str, &PropertyPrior)> {
        let mut out = vec![
            ("elastic_modulus_pa", &self.elastic_modulus_pa),
            ("mass_kg", &self.mass_kg),
            ("friction_static", &self.friction_static),
            ("shear_strength_pa", &self.shear_strength_pa),
            ("width_m", &self.width_m),
            ("radius_m", &self.radius_m),
        ];
        if let Some(y) = &self.yield_force_n {
            out.push(("yield_force_n", y));
        }
        out
    }
}
