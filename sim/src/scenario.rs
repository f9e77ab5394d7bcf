//! Scenario scripts: what the task asks, and how the arm and the world move, over time.

use crate::error::SimError;
use crate::faults::FaultSpec;
use crate::files::InputFile;
use crate::variation::TrialVariation;
use crate::world::Drive;
use gentlegrip_core::toml_file::{self, KeySegment};
use gentlegrip_core::{TaskContext, TaskPhase, Time};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The longest a scenario may run in total, seconds of simulated time: one hour.
///
/// The longest built-in protocol runs 43 s and `gentlegrip run --hold-s` offers
/// holds of up to an hour, so an hour covers every use; at the 1 kHz physics
/// step that is 3.6 million steps (seconds of wall time), and the trace of a run
/// stays bounded however long it is ([`crate::run::TRACE_MAX_ROWS`]).
pub const MAX_SCENARIO_DURATION_S: f64 = 3600.0;

/// A phase name as written in a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PhaseKind {
    /// The arm approaches; the gripper does nothing (task phase `Idle`).
    Approach,
    /// Close onto the object; the arm is still (task phase `Grasp`).
    Close,
    /// The arm lifts at `lift_speed_m_per_s` (task phase `Lift`).
    Lift,
    /// The arm holds still (task phase `Hold`).
    Hold,
    /// Mass is added at `pour_rate_kg_per_s` while the arm holds (task phase `Hold`).
    Pour,
    /// An external vertical force `push_force_n` acts on the object (task phase `Hold`).
    Push,
    /// The arm rotates the grasp at `rotation_rate_rad_per_s` (task phase `Hold`).
    Rotate,
    /// The gripper opens (task phase `Release`).
    Release,
}

impl From<PhaseKind> for TaskPhase {
    fn from(k: PhaseKind) -> Self {
        match k {
            PhaseKind::Approach => TaskPhase::Idle,
            PhaseKind::Close => TaskPhase::Grasp,
            PhaseKind::Lift => TaskPhase::Lift,
            PhaseKind::Hold | PhaseKind::Pour | PhaseKind::Push | PhaseKind::Rotate => {
                TaskPhase::Hold
            }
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
    /// Arm vertical speed, m/s (up positive; default 0).
    #[serde(default)]
    pub lift_speed_m_per_s: f64,
    /// Mass added per second, kg/s (pour phases; default 0).
    #[serde(default)]
    pub pour_rate_kg_per_s: f64,
    /// External vertical force on the object, newtons (up positive; push phases; default 0).
    #[serde(default)]
    pub push_force_n: f64,
    /// Rotation rate of the grasp by the arm, rad/s (rotate phases; default 0).
    #[serde(default)]
    pub rotation_rate_rad_per_s: f64,
    /// Rate at which the centre of mass moves sideways, m/s (contents sloshing; default 0).
    #[serde(default)]
    pub com_shift_rate_m_per_s: f64,
}

impl Phase {
    /// A phase of `kind` lasting `duration_s` seconds with nothing else set.
    pub fn new(kind: PhaseKind, duration_s: f64) -> Self {
        Phase {
            kind,
            duration_s,
            lift_speed_m_per_s: 0.0,
            pour_rate_kg_per_s: 0.0,
            push_force_n: 0.0,
            rotation_rate_rad_per_s: 0.0,
            com_shift_rate_m_per_s: 0.0,
        }
    }
}

/// A timed script of phases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name for messages.
    pub name: String,
    /// Free text: the protocol it follows.
    #[serde(default)]
    pub description: String,
    /// Phases in order.
    pub phases: Vec<Phase>,
    /// The pre-grasp posture: each pad starts this far from the object's surface,
    /// metres, in [0, 0.05] (none: the fingers start fully open). A planner that
    /// sees the object puts the hand there before a grasp begins (paper 000 §III:
    /// a fixed pre-grasp posture next to the object).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pregrasp_clearance_m: Option<f64>,
    /// How the trials of this scenario differ from each other beyond sensor
    /// noise (default: [`TrialVariation::default`]).
    #[serde(default)]
    pub variation: TrialVariation,
    /// Faults injected at the sensor and hand links or the control loop
    /// (`[[faults]]`; none by default): see [`crate::faults`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultSpec>,
}

impl Scenario {
    /// Close for 2 s, lift 2 cm at 10 mm/s, hold for 2 s.
    pub fn grasp_lift_hold() -> Self {
        let mut lift = Phase::new(PhaseKind::Lift, 2.0);
        lift.lift_speed_m_per_s = 0.01;
        Scenario {
            name: "grasp-lift-hold".into(),
            description: "close 2 s, lift 20 mm at 10 mm/s, hold 2 s".into(),
            phases: vec![
                Phase::new(PhaseKind::Close, 2.0),
                lift,
                Phase::new(PhaseKind::Hold, 2.0),
            ],
            pregrasp_clearance_m: None,
            variation: TrialVariation::default(),
            faults: Vec::new(),
        }
    }

    /// Names of the built-in scenarios.
    pub fn builtin_names() -> Vec<&'static str> {
        <Self as InputFile>::builtin_names()
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Result<Self, SimError> {
        <Self as InputFile>::builtin(name)
    }

    /// Read a scenario file; errors name the file, line:column and key.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SimError> {
        <Self as InputFile>::load(path.as_ref())
    }

    /// Parse scenario text; `origin` names it in messages.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, SimError> {
        <Self as InputFile>::parse(text, origin)
    }

    fn check_values(&self, text: &str, origin: &str) -> Result<(), SimError> {
        self.validate()
            .map_err(|(path, why)| toml_file::FileError::at(text, origin, &path, why).into())
    }

    /// Check durations, speeds, rates and forces; returns the offending key path and why.
    pub fn validate(&self) -> Result<(), (Vec<KeySegment>, String)> {
        if self.phases.is_empty() {
            return Err((
                vec![KeySegment::Key("phases".into())],
                "a scenario needs at least one phase".into(),
            ));
        }
        for (i, p) in self.phases.iter().enumerate() {
            let at = |key: &str| {
                vec![
                    KeySegment::Key("phases".into()),
                    KeySegment::Index(i),
                    KeySegment::Key(key.into()),
                ]
            };
            if !(p.duration_s.is_finite()
                && p.duration_s > 0.0
                && p.duration_s <= MAX_SCENARIO_DURATION_S)
            {
                return Err((
                    at("duration_s"),
                    format!(
                        "{} is outside (0, {MAX_SCENARIO_DURATION_S}] s",
                        p.duration_s
                    ),
                ));
            }
            if !(p.lift_speed_m_per_s.is_finite() && p.lift_speed_m_per_s.abs() <= 1.0) {
                return Err((
                    at("lift_speed_m_per_s"),
                    format!("{} is outside [-1, 1] m/s", p.lift_speed_m_per_s),
                ));
            }
            if !(p.pour_rate_kg_per_s.is_finite() && (0.0..=10.0).contains(&p.pour_rate_kg_per_s)) {
                return Err((
                    at("pour_rate_kg_per_s"),
                    format!("{} is outside [0, 10] kg/s", p.pour_rate_kg_per_s),
                ));
            }
            if !(p.rotation_rate_rad_per_s.is_finite() && p.rotation_rate_rad_per_s.abs() <= 10.0) {
                return Err((
                    at("rotation_rate_rad_per_s"),
                    format!("{} is outside [-10, 10] rad/s", p.rotation_rate_rad_per_s),
                ));
            }
            if !(p.com_shift_rate_m_per_s.is_finite() && p.com_shift_rate_m_per_s.abs() <= 1.0) {
                return Err((
                    at("com_shift_rate_m_per_s"),
                    format!("{} is outside [-1, 1] m/s", p.com_shift_rate_m_per_s),
                ));
            }
            if !(p.push_force_n.is_finite() && p.push_force_n.abs() <= 1000.0) {
                return Err((
                    at("push_force_n"),
                    format!("{} is outside [-1000, 1000] N", p.push_force_n),
                ));
            }
        }
        let total_s: f64 = self.phases.iter().map(|p| p.duration_s).sum();
        for (i, f) in self.faults.iter().enumerate() {
            f.validate(total_s).map_err(|(key, why)| {
                (
                    vec![
                        KeySegment::Key("faults".into()),
                        KeySegment::Index(i),
                        KeySegment::Key(key.into()),
                    ],
                    why,
                )
            })?;
        }
        if let Some(c) = self.pregrasp_clearance_m
            && !(c.is_finite() && (0.0..=0.05).contains(&c))
        {
            return Err((
                vec![KeySegment::Key("pregrasp_clearance_m".into())],
                format!("{c} is outside [0, 0.05] m"),
            ));
        }
        let v = &self.variation;
        if !(v.friction_sd.is_finite() && (0.0..=1.0).contains(&v.friction_sd)) {
            return Err((
                vec![
                    KeySegment::Key("variation".into()),
                    KeySegment::Key("friction_sd".into()),
                ],
                format!("{} is outside [0, 1]", v.friction_sd),
            ));
        }
        if !(v.placement_sd_m.is_finite() && (0.0..=0.05).contains(&v.placement_sd_m)) {
            return Err((
                vec![
                    KeySegment::Key("variation".into()),
                    KeySegment::Key("placement_sd_m".into()),
                ],
                format!("{} is outside [0, 0.05] m", v.placement_sd_m),
            ));
        }
        let total_s: f64 = self.phases.iter().map(|p| p.duration_s).sum();
        if total_s > MAX_SCENARIO_DURATION_S {
            return Err((
                vec![KeySegment::Key("phases".into())],
                format!(
                    "the phases last {total_s} s in all; a scenario may last at most {MAX_SCENARIO_DURATION_S} s"
                ),
            ));
        }
        Ok(())
    }

    /// The same scenario with its last hold phase lengthened to `hold_s` seconds.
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

    /// Total duration.
    pub fn duration(&self) -> Time {
        Time::from_secs_f64(self.phases.iter().map(|p| p.duration_s).sum())
    }

    /// The phase in force at `t` (the last one after the end; `None` only for no phases).
    pub fn phase_at(&self, t: Time) -> Option<&Phase> {
        let mut end = 0.0;
        let s = t.as_secs_f64();
        for p in &self.phases {
            end += p.duration_s;
            if s < end {
                return Some(p);
            }
        }
        self.phases.last()
    }

    /// When the last phase of `kind` starts, if there is one.
    pub fn start_of_last(&self, kind: PhaseKind) -> Option<Time> {
        let mut start = 0.0;
        let mut found = None;
        for p in &self.phases {
            if p.kind == kind {
                found = Some(start);
            }
            start += p.duration_s;
        }
        found.map(Time::from_secs_f64)
    }

    /// The task context at `t`.
    pub fn task_at(&self, t: Time) -> TaskContext {
        TaskContext::in_phase(self.phase_at(t).map_or(TaskPhase::Idle, |p| p.kind.into()))
    }

    /// What the world is driven by at `t`.
    pub fn drive_at(&self, t: Time) -> Drive {
        self.phase_at(t).map_or(Drive::default(), |p| Drive {
            arm_speed_m_per_s: p.lift_speed_m_per_s,
            pour_rate_kg_per_s: p.pour_rate_kg_per_s,
            external_force_n: p.push_force_n,
            rotation_rate_rad_per_s: p.rotation_rate_rad_per_s,
            com_shift_rate_m_per_s: p.com_shift_rate_m_per_s,
        })
    }
}

impl InputFile for Scenario {
    const WHAT: &'static str = "scenario";
    const BUILTIN: &'static [(&'static str, &'static str)] = &[
        (
            "grasp-lift-hold",
            include_str!("../scenarios/grasp-lift-hold.toml"),
        ),
        (
            "gentle-grasping",
            include_str!("../scenarios/gentle-grasping.toml"),
        ),
        (
            "pour-and-push",
            include_str!("../scenarios/pour-and-push.toml"),
        ),
        (
            "deformable-com-pour",
            include_str!("../scenarios/deformable-com-pour.toml"),
        ),
        (
            "deformable-com-rotate",
            include_str!("../scenarios/deformable-com-rotate.toml"),
        ),
        (
            "deformable-com-heavy-pour",
            include_str!("../scenarios/deformable-com-heavy-pour.toml"),
        ),
        (
            "multi-finger-disturbance",
            include_str!("../scenarios/multi-finger-disturbance.toml"),
        ),
        ("firm-grasp", include_str!("../scenarios/firm-grasp.toml")),
        ("vit-press", include_str!("../scenarios/vit-press.toml")),
        ("vit-grasp", include_str!("../scenarios/vit-grasp.toml")),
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
        for name in Scenario::builtin_names() {
            Scenario::builtin(name).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn bad_values_are_located() {
        let text = "name = \"x\"\n[[phases]]\nkind = \"close\"\nduration_s = 1.0\n[[phases]]\nkind = \"pour\"\nduration_s = 2.0\npour_rate_kg_per_s = -0.1\n";
        let e = Scenario::from_toml(text, "s.toml").unwrap_err().to_string();
        assert!(e.starts_with("s.toml:8:"), "{e}");
        assert!(
            e.contains("phases[1].pour_rate_kg_per_s") && e.contains("[0, 10] kg/s"),
            "{e}"
        );
        let text = "name = \"x\"\n[[phases]]\nkind = \"squeeze\"\nduration_s = 1.0\n";
        let e = Scenario::from_toml(text, "s.toml").unwrap_err().to_string();
        assert!(e.contains("phases[0].kind") && e.contains("squeeze"), "{e}");
        let e = Scenario::from_toml("name = \"x\"\nphases = []\n", "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("at least one phase"), "{e}");
    }

    #[test]
    fn faults_parse_and_bad_ones_are_located() {
        let base = "name = \"x\"\n[[phases]]\nkind = \"close\"\nduration_s = 3.0\n";
        let ok = format!(
            "{base}[[faults]]\nkind = \"latency\"\nstart_s = 1.0\nduration_s = 0.5\ndelay_s = 0.05\n"
        );
        let s = Scenario::from_toml(&ok, "s.toml").unwrap();
        assert_eq!(s.faults.len(), 1);
        assert_eq!(s.faults[0].delay_s, Some(0.05));
        for (fault, line, key) in [
            (
                "kind = \"latency\"\nstart_s = 1.0\nduration_s = 0.5\n",
                5,
                "faults[0].delay_s",
            ),
            (
                "kind = \"sensor_dropout\"\nstart_s = 1.0\nduration_s = 0.5\nsd_n = 1.0\n",
                9,
                "faults[0].sd_n",
            ),
            (
                "kind = \"stuck_sensor\"\nstart_s = 5.0\nduration_s = 0.5\n",
                7,
                "faults[0].start_s",
            ),
            (
                "kind = \"bias_drift\"\nstart_s = 1.0\nduration_s = -1.0\nrate_n_per_s = 1.0\n",
                8,
                "faults[0].duration_s",
            ),
        ] {
            let text = format!("{base}[[faults]]\n{fault}");
            let e = Scenario::from_toml(&text, "s.toml")
                .unwrap_err()
                .to_string();
            assert!(e.contains(key), "{e}");
            // A given value is located at its line; a missing one at its table's.
            assert!(e.starts_with(&format!("s.toml:{line}:")), "{e}");
        }
        let text =
            format!("{base}[[faults]]\nkind = \"gremlins\"\nstart_s = 1.0\nduration_s = 0.5\n");
        let e = Scenario::from_toml(&text, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("gremlins"), "{e}");
    }

    #[test]
    fn long_phases_and_long_scenarios_are_refused() {
        // A 1e6 s phase once passed and grew the trace without bound.
        let text = "name = \"x\"\n[[phases]]\nkind = \"hold\"\nduration_s = 1e6\n";
        let e = Scenario::from_toml(text, "s.toml").unwrap_err().to_string();
        assert!(
            e.contains("phases[0].duration_s") && e.contains("3600"),
            "{e}"
        );
        let mut s = Scenario::grasp_lift_hold();
        assert!(s.validate().is_ok());
        s = s.with_hold_s(MAX_SCENARIO_DURATION_S);
        let (path, why) = s.validate().unwrap_err();
        assert_eq!(toml_file::path_text(&path), "phases");
        assert!(why.contains("at most 3600 s"), "{why}");
    }

    #[test]
    fn phases_and_drive_follow_the_clock() {
        let s = Scenario::grasp_lift_hold();
        assert_eq!(s.task_at(Time::from_millis(100)).phase, TaskPhase::Grasp);
        assert_eq!(s.drive_at(Time::from_millis(2500)).arm_speed_m_per_s, 0.01);
        assert_eq!(s.task_at(Time::from_millis(5000)).phase, TaskPhase::Hold);
        assert_eq!(
            s.start_of_last(PhaseKind::Hold),
            Some(Time::from_secs_f64(4.0))
        );
        assert_eq!(s.duration(), Time::from_millis(6000));
    }
}
