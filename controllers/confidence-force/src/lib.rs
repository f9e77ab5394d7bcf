//! # gentlegrip-confidence-force
//!
//! The grip-force rule of *slip-aware-handling-gelsight-vit* (paper 002,
//! §4.4) as the force target `confidence_force`. An object classifier (the
//! ViT, `vit_material`) writes class probabilities; the class is the most
//! probable one and the confidence C its probability. With thresholds
//! C_low < C_high and three force levels G_low < G_light < G_strong:
//!
//! - a **hard** object (eq 4.1): G_strong if C > C_high, G_light if
//!   C_low < C ≤ C_high, G_low if C ≤ C_low;
//! - a **deformable** object (eq 4.2): G_light if C > C_high, G_low if
//!   C ≤ C_low. The paper leaves C_low < C ≤ C_high open; we take G_low
//!   there (`deformable_middle = "low"`, the gentler; `"light"` is the other
//!   choice).
//!
//! Before any frame is classified every finger gets G_low: contact is made
//! gently, and the rule raises the force once it knows. The paper gives no
//! threshold and no force level; ours are parameters with these defaults,
//! fixed before any experiment ran (docs/design-notes.md, "ViT grasp"):
//! C_high 0.9, C_low 0.7 (with two classes C ≥ 0.5), G_strong 6 N,
//! G_light 2.5 N, G_low 1 N per finger. A class the rule does not name
//! counts as hard (the classifier's labels are checked on the first tick
//! they are known: neither name among them is a stage error).
//!
//! Open on release, hold while idle. Real-time safe; the only state is the
//! two label indices, found once.

use gentlegrip_core::{
    BuildContext, ErrorKind, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ParamsError,
    Provision, Requirement, Setpoints, SlipEstimate, StageError, TargetParams, TickContext,
};

gentlegrip_core::params! {
    /// Parameters of the `confidence_force` target (paper 002 eqs 4.1–4.2).
    pub struct ConfidenceForce {
        /// The classifier's label of hard objects.
        pub hard_label: String = "hard".to_string() => text("hard"),
        /// The classifier's label of deformable objects.
        pub deformable_label: String = "deformable".to_string() => text("deformable"),
        /// C_high: above it the classifier is trusted (ours).
        pub c_high: f64 = 0.9 => float("1", 0.0, 1.0),
        /// C_low: at or below it the classifier is doubted (ours).
        pub c_low: f64 = 0.7 => float("1", 0.0, 1.0),
        /// G_strong per finger (ours).
        pub strong_force_n: f64 = 6.0 => float("N", 0.0, 200.0),
        /// G_light per finger (ours).
        pub light_force_n: f64 = 2.5 => float("N", 0.0, 200.0),
        /// G_low per finger, also the force before any classification (ours).
        pub low_force_n: f64 = 1.0 => float("N", 0.0, 200.0),
        /// The deformable force for C_low < C ≤ C_high, which the paper leaves
        /// open: `low` or `light`.
        pub deformable_middle: String = "low".to_string() => text("low"),
    }
}

/// The decision of eqs 4.1–4.2.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GripLevel {
    /// G_strong.
    Strong,
    /// G_light.
    Light,
    /// G_low.
    Low,
}

/// The target: its parameters and the label indices, once found.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfidenceForceTarget {
    params: ConfidenceForce,
    middle_light: bool,
    /// (hard, deformable) indices among the belief's labels.
    labels: Option<(Option<usize>, Option<usize>)>,
}

#[typetag::serde(name = "confidence_force")]
impl TargetParams for ConfidenceForce {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        self.check_ranges()?;
        if self.c_low >= self.c_high {
            return Err(ParamsError::Invalid(format!(
                "c_low {} must be below c_high {}",
                self.c_low, self.c_high
            )));
        }
        if !(self.low_force_n <= self.light_force_n && self.light_force_n <= self.strong_force_n) {
            return Err(ParamsError::Invalid(
                "the forces must order low ≤ light ≤ strong".into(),
            ));
        }
        let middle_light = match self.deformable_middle.as_str() {
            "low" => false,
            "light" => true,
            other => {
                return Err(ParamsError::Invalid(format!(
                    "deformable_middle `{other}`: `low` or `light`"
                )));
            }
        };
        Ok(Box::new(ConfidenceForceTarget {
            params: self.clone(),
            middle_light,
            labels: None,
        }))
    }
}

impl Lifecycle for ConfidenceForceTarget {}

impl ConfidenceForceTarget {
    /// Eqs 4.1–4.2: the level for an object judged `deformable` (else hard)
    /// with confidence `c`.
    pub fn level(&self, deformable: bool, c: f64) -> GripLevel {
        let p = &self.params;
        match (deformable, c > p.c_high, c > p.c_low) {
            (false, true, _) => GripLevel::Strong,
            (false, false, true) => GripLevel::Light,
            (true, true, _) => GripLevel::Light,
            (true, false, true) if self.middle_light => GripLevel::Light,
            _ => GripLevel::Low,
        }
    }

    /// The force per finger of a level, N.
    pub fn force_n(&self, level: GripLevel) -> f64 {
        match level {
            GripLevel::Strong => self.params.strong_force_n,
            GripLevel::Light => self.params.light_force_n,
            GripLevel::Low => self.params.low_force_n,
        }
    }

    /// The level the belief's probabilities give (`None`: nothing classified yet).
    fn decide(&mut self, labels: &[String], p: &[f64]) -> Result<Option<GripLevel>, StageError> {
        let (top, c) =
            p.iter().enumerate().fold(
                (0, f64::NEG_INFINITY),
                |(i, m), (j, &v)| if v > m { (j, v) } else { (i, m) },
            );
        if !(c.is_finite() && c > 0.0) {
            return Ok(None);
        }
        let (hard, deformable) = *self.labels.get_or_insert_with(|| {
            let find = |name: &str| labels.iter().position(|l| l == name);
            (
                find(&self.params.hard_label),
                find(&self.params.deformable_label),
            )
        });
        if hard.is_none() && deformable.is_none() {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "neither the hard nor the deformable label is among the classifier's",
            ));
        }
        Ok(Some(self.level(deformable == Some(top), c)))
    }
}

impl ForceTarget for ConfidenceForceTarget {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::ObjectClass)]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        let b = &estimates.belief;
        let level = self
            .decide(&b.class_labels, &b.class_probabilities)?
            .unwrap_or(GripLevel::Low);
        out.set_all(FingerSetpoint::in_phase(
            ctx.task.phase,
            FingerSetpoint::Force(self.force_n(level)),
        ));
        out.wrist_angle_rad = ctx.task.wrist_angle_rad;
        Ok(())
    }
}

gentlegrip_core::register_plugin!(ConfidenceForce, kind: Target, name: "confidence_force",
    paper: "slip-aware-handling-gelsight-vit (§4.4, eqs 4.1–4.2: grip force from the ViT's class and confidence)",
    equation: "hard: G_strong (C > C_high), G_light (C_low < C ≤ C_high), G_low; deformable: G_light (C > C_high), else G_low",
    summary: "strong, light or low grip from the object class and the classifier's confidence",
    params: ConfidenceForce::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    fn target(middle: &str) -> ConfidenceForceTarget {
        ConfidenceForceTarget {
            params: ConfidenceForce::default(),
            middle_light: middle == "light",
            labels: None,
        }
    }

    #[test]
    fn the_bands_of_eqs_4_1_and_4_2() {
        let t = target("low");
        assert_eq!(t.level(false, 0.95), GripLevel::Strong);
        assert_eq!(t.level(false, 0.9), GripLevel::Light);
        assert_eq!(t.level(false, 0.8), GripLevel::Light);
        assert_eq!(t.level(false, 0.7), GripLevel::Low);
        assert_eq!(t.level(true, 0.95), GripLevel::Light);
        assert_eq!(t.level(true, 0.8), GripLevel::Low);
        assert_eq!(t.level(true, 0.6), GripLevel::Low);
        assert_eq!(target("light").level(true, 0.8), GripLevel::Light);
        assert_eq!(t.force_n(GripLevel::Strong), 6.0);
    }

    #[test]
    fn probabilities_pick_the_class_and_unknown_labels_are_an_error() {
        let mut t = target("low");
        let labels = vec!["hard".to_string(), "deformable".to_string()];
        assert_eq!(t.decide(&labels, &[0.0, 0.0]).unwrap(), None);
        assert_eq!(
            t.decide(&labels, &[0.05, 0.95]).unwrap(),
            Some(GripLevel::Light)
        );
        assert_eq!(
            t.decide(&labels, &[0.97, 0.03]).unwrap(),
            Some(GripLevel::Strong)
        );
        let mut u = target("low");
        let other = vec!["metal".to_string(), "foam".to_string()];
        assert!(u.decide(&other, &[0.9, 0.1]).is_err());
    }

    #[test]
    fn bad_thresholds_or_forces_are_refused() {
        let files = gentlegrip_core::FileBase::default();
        let ctx = BuildContext::new(&files);
        let swapped = ConfidenceForce {
            c_low: 0.95,
            ..Default::default()
        };
        assert!(swapped.build(&ctx).is_err());
        let unordered = ConfidenceForce {
            light_force_n: 10.0,
            ..Default::default()
        };
        assert!(unordered.build(&ctx).is_err());
        let odd = ConfidenceForce {
            deformable_middle: "strong".into(),
            ..Default::default()
        };
        assert!(odd.build(&ctx).is_err());
        assert!(ConfidenceForce::default().build(&ctx).is_ok());
    }
}
