//! What one grasp of `experiment firm-grasp` measures, and Table 1's metrics
//! over many grasps.
//!
//! Definitions (the paper names its metrics but does not define them; these
//! are ours):
//! - **F**: the force per jaw the approach commands at the end of the hold
//!   (its force target's setpoint), against the true least holding force
//!   F_min = f(θ) of the instance (eq 5, two jaws).
//! - **E, m, (μ, τ)**: the approach's belief at the end of the hold against
//!   the instance's true values; m from the believed weight / g; (μ, τ) is
//!   the mean of μ's and τ's absolute percentage errors.
//! - **MAPE**: the mean over grasps of |estimate − truth| / truth, in %.
//! - **Overload**: the mean over grasps of max(0, f_g − F_min), N, with f_g
//!   the mean true grip force over the final hold.
//! - **Work**: the mean work the pads do squeezing the object, Σ ∫ F dd over
//!   loading, mJ.
//! - **Impulse**: the mean excess impulse ∫ max(0, F − F_min) dt from the lift
//!   on, N s.
//! - **Success**: lifted, held to the end, not broken, %.
//! - **Bruised** (ours; the paper reports none): a permanent dent deeper than
//!   0.1 mm, %. The simulator's yielding produce stops the force at its
//!   yield force and keeps the dent.

use gentlegrip_core::{FingerSetpoint, TickRecord};
use gentlegrip_minimum_force::GRAVITY_M_PER_S2;
use gentlegrip_sim::{ObjectSpec, TrialOutcome};
use serde::Serialize;

/// The approach's belief at one tick, as the experiment reads it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct BeliefSample {
    /// Time, s.
    pub t_s: f64,
    /// Commanded force per jaw (finger 0's setpoint), N (NaN if not a force).
    pub force_n: f64,
    /// Believed least holding force, N (NaN: unknown).
    pub min_force_n: f64,
    /// Believed E, Pa (NaN: unknown).
    pub elastic_modulus_pa: f64,
    /// Believed m, kg (NaN: unknown).
    pub mass_kg: f64,
    /// Believed μ of finger 0 (NaN: unknown).
    pub friction: f64,
    /// Believed τ, Pa (NaN: unknown).
    pub shear_strength_pa: f64,
    /// True grip force of finger 0, N.
    pub true_force_n: f64,
}

impl BeliefSample {
    /// Read one tick.
    pub fn of(r: &TickRecord<'_>, true_force_n: f64) -> Self {
        let b = &r.estimates.belief;
        let v = |x: &gentlegrip_core::BeliefValue| x.get().unwrap_or(f64::NAN);
        BeliefSample {
            t_s: r.now.as_secs_f64(),
            force_n: match r.target.fingers.first() {
                Some(FingerSetpoint::Force(f)) => *f,
                _ => f64::NAN,
            },
            min_force_n: v(&b.min_grip_force_n),
            elastic_modulus_pa: v(&b.elastic_modulus_pa),
            mass_kg: v(&b.weight_n) / GRAVITY_M_PER_S2,
            friction: b.friction.first().map_or(f64::NAN, v),
            shear_strength_pa: v(&b.shear_strength_pa),
            true_force_n,
        }
    }
}

/// One grasp of one approach.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Grasp {
    /// The approach (pipeline name).
    pub approach: String,
    /// The instance (`<class>-<index>`).
    pub object: String,
    /// Its class.
    pub class: String,
    /// True F_min per jaw, N.
    pub true_min_force_n: f64,
    /// True E, Pa.
    pub true_elastic_modulus_pa: f64,
    /// True m, kg.
    pub true_mass_kg: f64,
    /// True μ.
    pub true_friction: f64,
    /// True τ, Pa.
    pub true_shear_strength_pa: f64,
    /// The belief at the last tick.
    pub end: BeliefSample,
    /// f_g − F_min, N.
    pub hold_excess_n: f64,
    /// Squeeze work, J.
    pub squeeze_work_j: f64,
    /// Excess impulse, N s.
    pub excess_impulse_n_s: f64,
    /// Lifted, held, not broken.
    pub success: bool,
    /// Permanent indentation at the end (the instance bruised), m.
    pub permanent_indentation_m: f64,
}

impl Grasp {
    /// From a finished trial of `object` and the last tick's belief.
    pub fn of(
        approach: &str,
        object: &ObjectSpec,
        outcome: &TrialOutcome,
        end: BeliefSample,
    ) -> Self {
        Grasp {
            approach: approach.to_string(),
            object: object.name.clone(),
            class: object.class.clone(),
            true_min_force_n: outcome.minimum_force_n,
            true_elastic_modulus_pa: object.elastic_modulus_pa,
            true_mass_kg: object.mass_kg,
            true_friction: object.friction_static,
            true_shear_strength_pa: object.shear_strength_pa,
            end,
            hold_excess_n: outcome.overload_n,
            squeeze_work_j: outcome.squeeze_work_j,
            excess_impulse_n_s: outcome.excess_impulse_n_s,
            success: outcome.success,
            permanent_indentation_m: outcome.permanent_indentation_m,
        }
    }

    /// Whether the grasp left a permanent dent (more than 0.1 mm).
    pub fn bruised(&self) -> bool {
        self.permanent_indentation_m > BRUISE_M
    }
}

/// A permanent indentation deeper than this is a bruise: 0.1 mm.
pub const BRUISE_M: f64 = 1e-4;

/// |estimate − truth| / truth in % (NaN when either is not finite or truth is 0).
pub fn ape(estimate: f64, truth: f64) -> f64 {
    if estimate.is_finite() && truth.is_finite() && truth != 0.0 {
        100.0 * (estimate - truth).abs() / truth.abs()
    } else {
        f64::NAN
    }
}

/// Table 1's row for one approach.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// The approach.
    pub approach: String,
    /// Grasps.
    pub grasps: usize,
    /// MAPE of F, %.
    pub mape_force_pct: f64,
    /// MAPE of E, % (NaN: the approach estimates no E).
    pub mape_elastic_modulus_pct: f64,
    /// MAPE of m, %.
    pub mape_mass_pct: f64,
    /// Mean of μ's and τ's MAPE, %.
    pub mape_friction_adhesion_pct: f64,
    /// Mean overload, N.
    pub overload_n: f64,
    /// Mean squeeze work, mJ.
    pub work_mj: f64,
    /// Mean excess impulse, N s.
    pub impulse_n_s: f64,
    /// Success, %.
    pub success_pct: f64,
    /// Grasps that bruised the instance (permanent dent > [`BRUISE_M`]), %: ours,
    /// the paper reports none.
    pub bruised_pct: f64,
}

/// The mean of `values`' finite entries, NaN unless every entry is finite:
/// an approach that estimates a property for some grasps only reports none.
pub(crate) fn all_finite_mean(values: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for v in values {
        if !v.is_finite() {
            return f64::NAN;
        }
        sum += v;
        n += 1;
    }
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

/// The share of `grasps` for which `f` holds, %.
fn share(grasps: &[&Grasp], f: fn(&Grasp) -> bool) -> f64 {
    100.0 * grasps.iter().filter(|g| f(g)).count() as f64 / grasps.len().max(1) as f64
}

impl Row {
    /// Table 1's metrics over `grasps` (all of one approach).
    pub fn of(approach: &str, grasps: &[&Grasp]) -> Self {
        let mean = |f: &dyn Fn(&Grasp) -> f64| all_finite_mean(grasps.iter().map(|g| f(g)));
        Row {
            approach: approach.to_string(),
            grasps: grasps.len(),
            mape_force_pct: mean(&|g| ape(g.end.force_n, g.true_min_force_n)),
            mape_elastic_modulus_pct: mean(&|g| {
                ape(g.end.elastic_modulus_pa, g.true_elastic_modulus_pa)
            }),
            mape_mass_pct: mean(&|g| ape(g.end.mass_kg, g.true_mass_kg)),
            mape_friction_adhesion_pct: mean(&|g| {
                0.5 * (ape(g.end.friction, g.true_friction)
                    + ape(g.end.shear_strength_pa, g.true_shear_strength_pa))
            }),
            overload_n: mean(&|g| g.hold_excess_n.max(0.0)),
            work_mj: mean(&|g| 1e3 * g.squeeze_work_j),
            impulse_n_s: mean(&|g| g.excess_impulse_n_s),
            success_pct: share(grasps, |g| g.success),
            bruised_pct: share(grasps, Grasp::bruised),
        }
    }
}

/// Paper 003's Table 1, for the report: (approach, MAPE F, E, m, (μ,τ) %, overload N,
/// work mJ, impulse N s, success %); NaN where the paper prints none.
pub const PAPER_TABLE_1: [(&str, [f64; 8]); 3] = [
    (
        "Naïve",
        [249.5, f64::NAN, f64::NAN, f64::NAN, 2.01, 3.32, 2.15, 99.6],
    ),
    (
        "Class Prior",
        [207.0, 107.4, 150.3, 98.7, 1.63, 3.63, 1.95, 89.0],
    ),
    ("Ours", [38.8, 56.3, 49.3, 49.8, 0.39, 2.25, 0.66, 99.1]),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentage_errors_and_partial_estimates() {
        assert_eq!(ape(3.0, 2.0), 50.0);
        assert_eq!(ape(1.0, 2.0), 50.0);
        assert!(ape(f64::NAN, 2.0).is_nan() && ape(1.0, 0.0).is_nan());
        assert!((all_finite_mean([1.0, 3.0].into_iter()) - 2.0).abs() < 1e-12);
        assert!(all_finite_mean([1.0, f64::NAN].into_iter()).is_nan());
        assert!(all_finite_mean(std::iter::empty()).is_nan());
    }
}

/// One line of grasps.csv.
#[derive(Debug, Clone, Serialize)]
pub struct CsvRow<'a> {
    /// The approach.
    pub approach: &'a str,
    /// The instance.
    pub object: &'a str,
    /// Its class.
    pub class: &'a str,
    /// Commanded force per jaw at the end, N.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub force_n: f64,
    /// True F_min per jaw, N.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub true_min_force_n: f64,
    /// Believed E, Pa.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub elastic_modulus_pa: f64,
    /// True E, Pa.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub true_elastic_modulus_pa: f64,
    /// Believed m, kg.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub mass_kg: f64,
    /// True m, kg.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub true_mass_kg: f64,
    /// Believed μ.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub friction: f64,
    /// True μ.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub true_friction: f64,
    /// Believed τ, Pa.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub shear_strength_pa: f64,
    /// True τ, Pa.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub true_shear_strength_pa: f64,
    /// f_g − F_min, N.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub hold_excess_n: f64,
    /// Squeeze work, J.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub squeeze_work_j: f64,
    /// Excess impulse, N s.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub excess_impulse_n_s: f64,
    /// Success.
    pub success: bool,
    /// Permanent indentation, m.
    #[serde(serialize_with = "crate::csv_rows::display")]
    pub permanent_indentation_m: f64,
}

impl<'a> CsvRow<'a> {
    /// The line of `g`.
    pub fn of(g: &'a Grasp) -> Self {
        CsvRow {
            approach: &g.approach,
            object: &g.object,
            class: &g.class,
            force_n: g.end.force_n,
            true_min_force_n: g.true_min_force_n,
            elastic_modulus_pa: g.end.elastic_modulus_pa,
            true_elastic_modulus_pa: g.true_elastic_modulus_pa,
            mass_kg: g.end.mass_kg,
            true_mass_kg: g.true_mass_kg,
            friction: g.end.friction,
            true_friction: g.true_friction,
            shear_strength_pa: g.end.shear_strength_pa,
            true_shear_strength_pa: g.true_shear_strength_pa,
            hold_excess_n: g.hold_excess_n,
            squeeze_work_j: g.squeeze_work_j,
            excess_impulse_n_s: g.excess_impulse_n_s,
            success: g.success,
            permanent_indentation_m: g.permanent_indentation_m,
        }
    }
}
