//! Scenario scripts: what the task asks, and how the arm moves, over time.

use crate::error::SimError;
use gentlegrip_core::{TaskContext, TaskPhase, Time};
use serde::{Deserialize, Serialize};

/// A phase name as written in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseKind {
    /// Close onto the object; the arm is still.
    Grasp,
    /// The arm lifts at `lift_speed_m_per_s`.
    Lift,
    /// The arm holds still.
    Hold,
    /// The gripper opens.
    Release,
}

impl From<PhaseKind> for TaskPhase {
    fn from(k: PhaseKind) -> Self {
        match k {
            PhaseKind::Grasp => TaskPhase::Grasp,
            PhaseKind::Lift => TaskPhase::Lift,
            PhaseKind::Hold => TaskPhase::Hold,
            PhaseKind::Release => TaskPhase::Release,
        }
    }
}

/// One step of a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Phase {
    /// What happens.
    pub kind: PhaseKind,
    /// How long, in seconds.
    pub duration_s: f64,
    /// Arm vertical speed during the phase, m/s (up positive; default 0).
    #[serde(default)]
    pub lift_speed_m_per_s: f64,
}

/// A timed script of phases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name for messages.
    pub name: String,
    /// Phases in order.
    pub phases: Vec<Phase>,
}

impl Scenario {
    /// Grasp for 2 s, lift 2 cm at 10 mm/s, hold for 2 s.
    pub fn grasp_lift_hold() -> Self {
        Scenario {
            name: "grasp-lift-hold".into(),
            phases: vec![
                Phase {
                    kind: PhaseKind::Grasp,
                    duration_s: 2.0,
                    lift_speed_m_per_s: 0.0,
                },
                Phase {
                    kind: PhaseKind::Lift,
                    duration_s: 2.0,
                    lift_speed_m_per_s: 0.01,
                },
                Phase {
                    kind: PhaseKind::Hold,
                    duration_s: 2.0,
                    lift_speed_m_per_s: 0.0,
                },
            ],
        }
    }

    /// The same with the hold phase lengthened to `hold_s` seconds.
    pub fn with_hold_s(mut self, hold_s: f64) -> Self {
        if let Some(p) = self
            .phases
            .iter_mut()
            .rev()
            .find(|p| p.kind == PhaseKind::Hold)
        {
            p.duration_s = hold_s;
        }
        self
    }

    /// Check durations and speeds; `origin` names the file.
    pub fn validate(&self, origin: &str) -> Result<(), SimError> {
        let bad = |why: String| SimError::InvalidScenario {
            origin: origin.to_string(),
            scenario: self.name.clone(),
            why,
        };
        if self.phases.is_empty() {
            return Err(bad("has no phases".into()));
        }
        for (i, p) in self.phases.iter().enumerate() {
            if !(p.duration_s.is_finite() && p.duration_s > 0.0) {
                return Err(bad(format!(
                    "phases[{i}].duration_s = {} must be positive (s)",
                    p.duration_s
                )));
            }
            if !(p.lift_speed_m_per_s.is_finite() && p.lift_speed_m_per_s.abs() <= 1.0) {
                return Err(bad(format!(
                    "phases[{i}].lift_speed_m_per_s = {} is outside [-1, 1] m/s",
                    p.lift_speed_m_per_s
                )));
            }
        }
        Ok(())
    }

    /// Total duration.
    pub fn duration(&self) -> Time {
        Time::from_secs_f64(self.phases.iter().map(|p| p.duration_s).sum())
    }

    /// The phase in force at `t` (the last one after the end).
    pub fn phase_at(&self, t: Time) -> &Phase {
        let mut end = 0.0;
        let s = t.as_secs_f64();
        for p in &self.phases {
            end += p.duration_s;
            if s < end {
                return p;
            }
        }
        // validate() guarantees at least one phase.
        &self.phases[self.phases.len() - 1]
    }

    /// The task context at `t`.
    pub fn task_at(&self, t: Time) -> TaskContext {
        TaskContext::in_phase(self.phase_at(t).kind.into())
    }
}
