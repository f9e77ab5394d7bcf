//! # gentlegrip-class-prior
//!
//! The **Class Prior** baseline of *how-firm-should-a-grasp-be* (paper 003,
//! Table 1) as the estimator `class_prior`: the application names the
//! object's class before the grasp ([`gentlegrip_core::TaskContext::object_class`];
//! the paper's robot gets it from vision), and the estimator writes the
//! class-average properties θ̄ = (Ē, m̄, μ̄, τ̄) of the class prior
//! p(θ | c) and the least grip force eq 5 gives for them,
//! F_min = f(θ̄) = min{F : jaws · (μ̄F + τ̄A(F)) ≥ m̄g}, with A(F) from
//! eq 2 for the contact of the class's mean radius against the pad.
//!
//! Writes ([`gentlegrip_core::ObjectBelief`]): `elastic_modulus_pa`,
//! `shear_strength_pa`, `friction` (every finger), `weight_n` (m̄g) and
//! `min_grip_force_n`, each with the prior's sd (F_min's sd is 0: the
//! baseline knows no spread of its own force). A tick without a class
//! writes nothing (a force target falls back to its own force); a class the
//! catalog lacks is a stage error ([`ErrorKind::InvalidData`]), so the
//! supervisor holds instead of squeezing by a guess.
//!
//! Parameters, units and defaults: [`ClassPriorParams`]. The pad's defaults
//! are the simulated parallel jaw's (1 MPa, ν 0.48, 20 mm): a real gripper's
//! pads are named here.

use gentlegrip_class_priors::{ClassPrior, PriorCatalog, Theta};
use gentlegrip_core::{
    BuildContext, ClassName, ContactEstimator, ErrorKind, Estimates, EstimatorParams, Lifecycle,
    ParamsError, Provision, StageError, TactileFrame, TickContext,
};
use gentlegrip_minimum_force::{HeldObject, Pad};

gentlegrip_core::params! {
    /// Parameters of [`ClassPriorEstimator`] (`class_prior`), paper 003's Class Prior baseline.
    pub struct ClassPriorParams {
        /// A built-in prior catalog (`produce`), used when `catalog_file` is empty.
        pub catalog: String = "produce".to_string() => text("produce"),
        /// A prior catalog file (TOML, as `gentlegrip-class-priors` reads it); overrides `catalog`.
        pub catalog_file: String = String::new() => text(""),
        /// Elastic modulus of the pad.
        pub pad_modulus_pa: f64 = 1.0e6 => float("Pa", 1e3, 1e12),
        /// Poisson ratio of the pad.
        pub pad_poisson_ratio: f64 = 0.48 => float("1", 0.0, 0.4999),
        /// Radius of curvature of the pad (a flat pad: a very large radius).
        pub pad_radius_m: f64 = 0.02 => float("m", 1e-4, 1e6),
        /// Pads sharing the load (eq 1 per jaw: a parallel gripper has two).
        pub jaws: usize = 2 => int("1", 1, 8),
    }
}

/// What the estimator writes for one class, computed at build time.
#[derive(Debug, Clone, PartialEq)]
struct ClassBelief {
    name: ClassName,
    mean: Theta,
    sd: Theta,
    min_force_n: f64,
}

/// The estimator (`class_prior`): one precomputed belief per class of its
/// catalog, and the class of the current object once looked up.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassPriorEstimator {
    classes: Vec<ClassBelief>,
    current: Option<(ClassName, Option<usize>)>,
}

/// F_min = f(θ̄) for `class` against the pad in `p`.
pub fn class_average_minimum_force_n(
    class: &ClassPrior,
    p: &ClassPriorParams,
) -> Result<f64, gentlegrip_minimum_force::MinimumForceError> {
    let theta = class.mean_theta();
    let pad = Pad {
        modulus_pa: p.pad_modulus_pa,
        poisson_ratio: p.pad_poisson_ratio,
        radius_m: p.pad_radius_m,
    };
    pad.minimum_force_n(
        &HeldObject {
            modulus_pa: theta.elastic_modulus_pa,
            poisson_ratio: class.poisson_ratio,
            radius_m: class.radius_m.mean,
            friction: theta.friction,
            shear_strength_pa: theta.shear_strength_pa,
            mass_kg: theta.mass_kg,
        },
        u32::try_from(p.jaws).unwrap_or(u32::MAX),
    )
}

#[typetag::serde(name = "class_prior")]
impl EstimatorParams for ClassPriorParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        let catalog = PriorCatalog::for_stage(&self.catalog, &self.catalog_file, ctx)?;
        let mut classes = Vec::with_capacity(catalog.classes.len());
        for class in &catalog.classes {
            let min_force_n = class_average_minimum_force_n(class, self).map_err(|e| {
                ParamsError::Invalid(format!("class `{}`: no minimum force: {e}", class.name))
            })?;
            let name = ClassName::new(&class.name).ok_or_else(|| {
                ParamsError::Invalid(format!("class name `{}` is too long", class.name))
            })?;
            classes.push(ClassBelief {
                name,
                mean: class.mean_theta(),
                sd: Theta::from_array(class.theta_priors().map(|d| d.sd)),
                min_force_n,
            });
        }
        Ok(Box::new(ClassPriorEstimator {
            classes,
            current: None,
        }))
    }
}

impl ClassPriorEstimator {
    /// The belief index of `name`, looked up once per change of class.
    fn lookup(&mut self, name: ClassName) -> Option<usize> {
        match self.current {
            Some((cached, index)) if cached == name => index,
            _ => {
                let index = self.classes.iter().position(|c| c.name == name);
                self.current = Some((name, index));
                index
            }
        }
    }
}

impl Lifecycle for ClassPriorEstimator {
    fn reset(&mut self) {
        self.current = None;
    }
}

impl ContactEstimator for ClassPriorEstimator {
    fn provides(&self) -> Vec<Provision> {
        vec![
            Provision::Friction,
            Provision::Weight,
            Provision::MaterialProperties,
            Provision::MinimumGripForce,
        ]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        let Some(name) = ctx.task.object_class else {
            return Ok(());
        };
        let Some(i) = self.lookup(name) else {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "the object's class is not in the prior catalog",
            ));
        };
        let c = &self.classes[i];
        let b = &mut estimates.belief;
        c.mean.write_to(&c.sd, b, ctx.now);
        b.min_grip_force_n.set(c.min_force_n, 0.0, ctx.now);
        Ok(())
    }
}

gentlegrip_core::register_plugin!(ClassPriorParams, kind: Estimator, name: "class_prior",
    paper: "how-firm-should-a-grasp-be (Table 1's Class Prior: eq 1 with class-average properties)",
    equation: "F_min = min{F : jaws (μ̄F + τ̄A(F; Ē, R̄)) ≥ m̄g}, θ̄ the class prior's means",
    summary: "class-average E, m, μ, τ and the least grip force they need, from the object's class",
    params: ClassPriorParams::PARAMS);
