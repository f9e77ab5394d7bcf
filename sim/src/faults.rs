//! Fault injection: the faults a scenario schedules (`[[faults]]`) and the
//! injector the world and the run apply them with.
//!
//! A fault acts for `duration_s` from `start_s` on one link of the rig, so it
//! reaches any pipeline the same way a fault of the device would:
//!
//! | kind | where | what the pipeline sees |
//! |---|---|---|
//! | `sensor_dropout` | contacts → sensor | no new contact state: the sensor reads no new data |
//! | `stuck_sensor` | contacts → sensor | the contact state frozen at the fault's start, newly stamped |
//! | `non_finite_burst` | contacts → sensor | NaN in every measured quantity (forces, contact geometry, slip) of every finger |
//! | `bias_drift` | contacts → sensor | normal forces offset by `rate_n_per_s` × time since the start |
//! | `noise_burst` | contacts → sensor | Gaussian noise of `sd_n` on every force |
//! | `latency` | contacts → sensor | the contact state of `delay_s` ago |
//! | `actuator_lag` | pipeline → hand | the command that was newest `delay_s` ago |
//! | `actuator_stall` | hand | the fingers do not move, whatever is commanded |
//! | `dropped_commands` | pipeline → hand | no command arrives: the hand keeps the last |
//! | `slow_tick` | control loop | each control tick starts `delay_s` late (a deadline miss) |
//!
//! The ground truth records when a fault is active ([`crate::Truth::fault_active`]).
//! Real-time safe once built: the buffers a latency or lag needs are allocated
//! when the injector is made.

use crate::run::PHYSICS_STEP;
use gentlegrip_core::{ActuatorCommand, ContactState, Time};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// The longest delay a latency, lag or slow-tick fault may add, seconds.
pub const MAX_FAULT_DELAY_S: f64 = 1.0;

/// The largest bias drift rate, N/s, and noise sd, N, a fault may have.
pub const MAX_FAULT_FORCE_N: f64 = 100.0;

/// What goes wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// No new contact state reaches the sensor.
    SensorDropout,
    /// The sensor sees the contact state frozen at the fault's start.
    StuckSensor,
    /// NaN in every measured quantity reaches the sensor.
    NonFiniteBurst,
    /// The normal forces drift by `rate_n_per_s`.
    BiasDrift,
    /// Gaussian noise of `sd_n` on every force.
    NoiseBurst,
    /// The sensor sees the contact state of `delay_s` ago.
    Latency,
    /// The hand executes the command of `delay_s` ago.
    ActuatorLag,
    /// The fingers do not move.
    ActuatorStall,
    /// No command reaches the hand.
    DroppedCommands,
    /// Control ticks start `delay_s` late.
    SlowTick,
}

impl FaultKind {
    /// Every kind, in the order of the docs' table.
    pub const ALL: [FaultKind; 10] = [
        FaultKind::SensorDropout,
        FaultKind::StuckSensor,
        FaultKind::NonFiniteBurst,
        FaultKind::BiasDrift,
        FaultKind::NoiseBurst,
        FaultKind::Latency,
        FaultKind::ActuatorLag,
        FaultKind::ActuatorStall,
        FaultKind::DroppedCommands,
        FaultKind::SlowTick,
    ];

    /// The name a scenario file uses (`sensor_dropout`).
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::SensorDropout => "sensor_dropout",
            FaultKind::StuckSensor => "stuck_sensor",
            FaultKind::NonFiniteBurst => "non_finite_burst",
            FaultKind::BiasDrift => "bias_drift",
            FaultKind::NoiseBurst => "noise_burst",
            FaultKind::Latency => "latency",
            FaultKind::ActuatorLag => "actuator_lag",
            FaultKind::ActuatorStall => "actuator_stall",
            FaultKind::DroppedCommands => "dropped_commands",
            FaultKind::SlowTick => "slow_tick",
        }
    }

    /// The parameter this kind needs, if any: (key, unit).
    pub fn parameter(self) -> Option<(&'static str, &'static str)> {
        match self {
            FaultKind::BiasDrift => Some(("rate_n_per_s", "N/s")),
            FaultKind::NoiseBurst => Some(("sd_n", "N")),
            FaultKind::Latency | FaultKind::ActuatorLag | FaultKind::SlowTick => {
                Some(("delay_s", "s"))
            }
            _ => None,
        }
    }
}

/// One scheduled fault, as a scenario's `[[faults]]` entry writes it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// What goes wrong.
    pub kind: FaultKind,
    /// When it begins, seconds from the scenario's start (≥ 0).
    pub start_s: f64,
    /// How long it lasts, seconds (> 0).
    pub duration_s: f64,
    /// `latency`, `actuator_lag`, `slow_tick`: the delay, seconds, in (0, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay_s: Option<f64>,
    /// `bias_drift`: the drift rate of the normal forces, N/s (non-zero, |·| ≤ 100).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_n_per_s: Option<f64>,
    /// `noise_burst`: the noise's standard deviation, N, in (0, 100].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sd_n: Option<f64>,
}

impl FaultSpec {
    /// A fault of `kind` from `start_s` for `duration_s`, its parameter (if it
    /// has one) `value`.
    pub fn new(kind: FaultKind, start_s: f64, duration_s: f64, value: f64) -> Self {
        let mut f = FaultSpec {
            kind,
            start_s,
            duration_s,
            delay_s: None,
            rate_n_per_s: None,
            sd_n: None,
        };
        match kind.parameter().map(|(key, _)| key) {
            Some("delay_s") => f.delay_s = Some(value),
            Some("rate_n_per_s") => f.rate_n_per_s = Some(value),
            Some("sd_n") => f.sd_n = Some(value),
            _ => {}
        }
        f
    }

    /// Check the fault against its physical ranges and its kind's parameter:
    /// `Err((key, why))`.
    pub fn validate(&self, scenario_duration_s: f64) -> Result<(), (&'static str, String)> {
        if !(self.start_s.is_finite() && self.start_s >= 0.0) {
            return Err((
                "start_s",
                format!("{} must be finite and ≥ 0 s", self.start_s),
            ));
        }
        if self.start_s >= scenario_duration_s {
            return Err((
                "start_s",
                format!(
                    "{} s is after the scenario's end ({scenario_duration_s} s)",
                    self.start_s
                ),
            ));
        }
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err((
                "duration_s",
                format!("{} must be finite and > 0 s", self.duration_s),
            ));
        }
        let given = [
            ("delay_s", self.delay_s),
            ("rate_n_per_s", self.rate_n_per_s),
            ("sd_n", self.sd_n),
        ];
        let wanted = self.kind.parameter().map(|(key, _)| key);
        for (key, value) in given {
            match (value, Some(key) == wanted) {
                (Some(_), false) => {
                    return Err((key, format!("is not a parameter of `{}`", self.kind.name())));
                }
                (None, true) => {
                    return Err((key, format!("`{}` needs it", self.kind.name())));
                }
                (Some(v), true) => {
                    let ok = match key {
                        "delay_s" => v.is_finite() && v > 0.0 && v <= MAX_FAULT_DELAY_S,
                        "rate_n_per_s" => v.is_finite() && v != 0.0 && v.abs() <= MAX_FAULT_FORCE_N,
                        _ => v.is_finite() && v > 0.0 && v <= MAX_FAULT_FORCE_N,
                    };
                    if !ok {
                        let range = match key {
                            "delay_s" => format!("(0, {MAX_FAULT_DELAY_S}] s"),
                            "rate_n_per_s" => format!("non-zero, at most {MAX_FAULT_FORCE_N} N/s"),
                            _ => format!("(0, {MAX_FAULT_FORCE_N}] N"),
                        };
                        return Err((key, format!("{v} is outside {range}")));
                    }
                }
                (None, false) => {}
            }
        }
        Ok(())
    }

    /// When it begins.
    pub fn start(&self) -> Time {
        Time::from_secs_f64(self.start_s)
    }

    /// When it ends.
    pub fn end(&self) -> Time {
        Time::from_secs_f64(self.start_s + self.duration_s)
    }

    /// Whether it acts at `now`.
    pub fn is_active(&self, now: Time) -> bool {
        now >= self.start() && now < self.end()
    }

    /// Its parameter's value (0 if it has none).
    fn value(&self) -> f64 {
        self.delay_s
            .or(self.rate_n_per_s)
            .or(self.sd_n)
            .unwrap_or(0.0)
    }
}

/// A ring of the last `len` values, written every physics step.
#[derive(Debug, Clone)]
struct History<T> {
    slots: Vec<T>,
    next: usize,
    filled: usize,
}

impl<T> History<T> {
    fn new(slots: Vec<T>) -> Self {
        History {
            slots,
            next: 0,
            filled: 0,
        }
    }

    /// The slot to write this step's value into.
    fn push_slot(&mut self) -> &mut T {
        let i = self.next;
        self.next = (self.next + 1) % self.slots.len();
        self.filled = (self.filled + 1).min(self.slots.len());
        &mut self.slots[i]
    }

    /// The value written `steps` steps before the newest (the oldest kept if
    /// fewer were written).
    fn back(&self, steps: usize) -> &T {
        let n = self.slots.len();
        let steps = steps.min(self.filled.saturating_sub(1));
        &self.slots[(self.next + n - 1 - steps) % n]
    }
}

/// The contact state a stuck sensor repeats, and whether it was taken yet.
#[derive(Debug, Clone)]
struct Frozen {
    state: ContactState,
    taken: bool,
}

/// The newest command as the hand would have taken it: ever received, its stamp, its value.
#[derive(Debug, Clone)]
pub(crate) struct SeenCommand {
    pub ever_received: bool,
    pub stamp: Time,
    pub value: ActuatorCommand,
}

/// The faults of one run, applied at the rig's links.
#[derive(Debug, Clone)]
pub(crate) struct FaultInjector {
    faults: Vec<FaultSpec>,
    rng: ChaCha8Rng,
    /// Per fault, the contact state a stuck sensor repeats (taken at the
    /// window's first step; a fault has one window).
    stuck: Vec<Option<Frozen>>,
    contacts: Option<History<ContactState>>,
    commands: Option<History<SeenCommand>>,
}

fn steps_of(delay_s: f64) -> usize {
    (delay_s / PHYSICS_STEP.as_secs_f64()).round() as usize
}

impl FaultInjector {
    /// The injector of `faults` for a hand of `fingers` fingers commanded in
    /// `mode`; allocates every buffer the run will need.
    pub fn new(
        faults: &[FaultSpec],
        fingers: usize,
        mode: gentlegrip_core::CommandMode,
        seed: u64,
    ) -> Self {
        let longest = |kind: FaultKind| {
            faults
                .iter()
                .filter(|f| f.kind == kind)
                .map(|f| steps_of(f.value()))
                .max()
        };
        let contacts = longest(FaultKind::Latency)
            .map(|n| History::new(vec![ContactState::new(fingers); n + 1]));
        let commands = longest(FaultKind::ActuatorLag).map(|n| {
            History::new(vec![
                SeenCommand {
                    ever_received: false,
                    stamp: Time::ZERO,
                    value: ActuatorCommand::new(mode, fingers),
                };
                n + 1
            ])
        });
        FaultInjector {
            stuck: faults
                .iter()
                .map(|f| {
                    (f.kind == FaultKind::StuckSensor).then(|| Frozen {
                        state: ContactState::new(fingers),
                        taken: false,
                    })
                })
                .collect(),
            faults: faults.to_vec(),
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0xFA17_5EED),
            contacts,
            commands,
        }
    }

    /// No faults.
    pub fn none() -> Self {
        FaultInjector {
            faults: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(0),
            stuck: Vec::new(),
            contacts: None,
            commands: None,
        }
    }

    fn active(&self, now: Time, kind: FaultKind) -> Option<&FaultSpec> {
        self.faults
            .iter()
            .find(|f| f.kind == kind && f.is_active(now))
    }

    /// Whether any fault acts at `now`.
    pub fn any_active(&self, now: Time) -> bool {
        self.faults.iter().any(|f| f.is_active(now))
    }

    /// Whether the fingers are stalled at `now`.
    pub fn stalled(&self, now: Time) -> bool {
        self.active(now, FaultKind::ActuatorStall).is_some()
    }

    /// Whether commands are dropped at `now`.
    pub fn commands_dropped(&self, now: Time) -> bool {
        self.active(now, FaultKind::DroppedCommands).is_some()
    }

    /// How late a control tick due at `now` starts.
    pub fn tick_delay(&self, now: Time) -> Time {
        self.active(now, FaultKind::SlowTick)
            .map_or(Time::ZERO, |f| Time::from_secs_f64(f.value()))
    }

    /// Apply the sensor-side faults to this step's true contact `state`;
    /// returns whether it is published (false: a dropout).
    pub fn sensor(&mut self, now: Time, state: &mut ContactState) -> bool {
        if self.faults.is_empty() {
            return true;
        }
        if let Some(history) = &mut self.contacts {
            history.push_slot().copy_from(state);
            if let Some(f) = self
                .faults
                .iter()
                .find(|f| f.kind == FaultKind::Latency && f.is_active(now))
            {
                state.copy_from(history.back(steps_of(f.value())));
            }
        }
        let mut publish = true;
        for (f, stuck) in self.faults.iter().zip(&mut self.stuck) {
            if !f.is_active(now) {
                continue;
            }
            match f.kind {
                FaultKind::SensorDropout => publish = false,
                FaultKind::StuckSensor => {
                    if let Some(frozen) = stuck {
                        if !frozen.taken {
                            frozen.state.copy_from(state);
                            frozen.taken = true;
                        }
                        let stamp = state.stamp;
                        state.copy_from(&frozen.state);
                        state.stamp = stamp;
                    }
                }
                FaultKind::NonFiniteBurst => {
                    // Every measured quantity: a camera's geometry as well as
                    // a force sensor's forces.
                    for c in &mut state.fingers {
                        c.normal_force_n = f64::NAN;
                        c.shear_force_n.fill(f64::NAN);
                        c.contact_radius_m = f64::NAN;
                        c.location_m.fill(f64::NAN);
                        c.slip_velocity_m_per_s.fill(f64::NAN);
                        c.indentation_m = f64::NAN;
                        c.pad_indentation_m = f64::NAN;
                        c.shear_displacement_m.fill(f64::NAN);
                        c.load_ratio = f64::NAN;
                    }
                }
                FaultKind::BiasDrift => {
                    let bias = f.value() * now.saturating_sub(f.start()).as_secs_f64();
                    for c in &mut state.fingers {
                        c.normal_force_n += bias;
                    }
                }
                FaultKind::NoiseBurst => {
                    let sd = f.value();
                    for c in &mut state.fingers {
                        c.normal_force_n += sd * self.rng.sample::<f64, _>(StandardNormal);
                        c.shear_force_n.x += sd * self.rng.sample::<f64, _>(StandardNormal);
                        c.shear_force_n.y += sd * self.rng.sample::<f64, _>(StandardNormal);
                    }
                }
                _ => {}
            }
        }
        publish
    }

    /// Record the newest command (`ever_received`, `stamp`, `value`) for a lag
    /// and return the one the hand takes at `now` while a lag acts: the newest
    /// of `delay_s` ago. `None`: take the newest as it is.
    pub fn lagged_command(
        &mut self,
        now: Time,
        ever_received: bool,
        stamp: Time,
        value: &ActuatorCommand,
    ) -> Option<&SeenCommand> {
        let history = self.commands.as_mut()?;
        {
            let slot = history.push_slot();
            slot.ever_received = ever_received;
            slot.stamp = stamp;
            slot.value.copy_from(value);
        }
        let lag = self
            .faults
            .iter()
            .find(|f| f.kind == FaultKind::ActuatorLag && f.is_active(now))
            .map(|f| steps_of(f.value()))?;
        Some(history.back(lag))
    }

    /// Whether no fault is scheduled.
    pub fn is_empty(&self) -> bool {
        self.faults.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gentlegrip_core::{CommandMode, FingerContact};

    fn state(now_ms: u64, force: f64) -> ContactState {
        let mut s = ContactState::new(2);
        s.stamp = Time::from_millis(now_ms);
        for c in &mut s.fingers {
            *c = FingerContact {
                in_contact: true,
                normal_force_n: force,
                ..FingerContact::default()
            };
        }
        s
    }

    #[test]
    fn every_kinds_name_is_the_one_a_scenario_file_writes() {
        for kind in FaultKind::ALL {
            let written = serde_json::to_string(&kind).unwrap();
            assert_eq!(written, format!("\"{}\"", kind.name()));
        }
    }

    #[test]
    fn each_kind_needs_its_parameter_and_only_it() {
        let ok = FaultSpec::new(FaultKind::Latency, 1.0, 0.5, 0.1);
        assert_eq!(ok.validate(10.0), Ok(()));
        let missing = FaultSpec {
            delay_s: None,
            ..ok
        };
        assert_eq!(missing.validate(10.0).unwrap_err().0, "delay_s");
        let foreign = FaultSpec {
            sd_n: Some(1.0),
            ..ok
        };
        assert_eq!(foreign.validate(10.0).unwrap_err().0, "sd_n");
        let late = FaultSpec::new(FaultKind::SensorDropout, 12.0, 1.0, 0.0);
        assert_eq!(late.validate(10.0).unwrap_err().0, "start_s");
        for (kind, bad) in [
            (FaultKind::Latency, 2.0),
            (FaultKind::BiasDrift, 0.0),
            (FaultKind::NoiseBurst, f64::NAN),
        ] {
            let key = kind.parameter().unwrap().0;
            assert_eq!(
                FaultSpec::new(kind, 0.0, 1.0, bad)
                    .validate(10.0)
                    .unwrap_err()
                    .0,
                key
            );
        }
        let never = FaultSpec::new(FaultKind::ActuatorStall, 0.0, 0.0, 0.0);
        assert_eq!(never.validate(10.0).unwrap_err().0, "duration_s");
    }

    #[test]
    fn sensor_faults_change_what_the_sensor_sees_only_in_their_window() {
        let faults = [
            FaultSpec::new(FaultKind::SensorDropout, 0.010, 0.005, 0.0),
            FaultSpec::new(FaultKind::BiasDrift, 0.020, 0.010, 100.0),
            FaultSpec::new(FaultKind::StuckSensor, 0.040, 0.010, 0.0),
            FaultSpec::new(FaultKind::NonFiniteBurst, 0.060, 0.002, 0.0),
            FaultSpec::new(FaultKind::Latency, 0.070, 0.010, 0.005),
        ];
        let mut inj = FaultInjector::new(&faults, 2, CommandMode::PositionM, 1);
        let mut seen = Vec::new();
        for ms in 0..90u64 {
            let mut s = state(ms, ms as f64);
            let published = inj.sensor(Time::from_millis(ms), &mut s);
            seen.push((published, s.fingers[0].normal_force_n));
        }
        assert!(seen[..10].iter().all(|&(p, _)| p));
        assert!(seen[10..15].iter().all(|&(p, _)| !p), "dropout");
        assert_eq!(seen[15], (true, 15.0));
        // 100 N/s for 5 ms: +0.5 N.
        assert!((seen[25].1 - 25.5).abs() < 1e-9, "{}", seen[25].1);
        assert_eq!(seen[30].1, 30.0, "the drift ends with its window");
        assert!(seen[40..50].iter().all(|&(_, f)| f == 40.0), "stuck at 40");
        assert_eq!(seen[50].1, 50.0);
        assert!(seen[60].1.is_nan() && seen[61].1.is_nan() && seen[62].1 == 62.0);
        assert!(seen[70..80].iter().all(|&(_, f)| f > 0.0));
        assert_eq!(seen[75].1, 70.0, "5 ms late");
        assert_eq!(seen[80].1, 80.0);
    }

    #[test]
    fn a_lag_hands_the_command_of_delay_ago_and_a_slow_tick_delays() {
        let faults = [
            FaultSpec::new(FaultKind::ActuatorLag, 0.010, 0.010, 0.004),
            FaultSpec::new(FaultKind::SlowTick, 0.0, 1.0, 0.03),
        ];
        let mut inj = FaultInjector::new(&faults, 1, CommandMode::PositionM, 1);
        let mut taken = Vec::new();
        for ms in 0..20u64 {
            let mut value = ActuatorCommand::new(CommandMode::PositionM, 1);
            value.fingers[0] = ms as f64;
            let got =
                inj.lagged_command(Time::from_millis(ms), true, Time::from_millis(ms), &value);
            taken.push(got.map_or(ms as f64, |c| c.value.fingers[0]));
        }
        assert_eq!(taken[9], 9.0);
        assert_eq!(taken[15], 11.0, "4 ms late");
        assert_eq!(inj.tick_delay(Time::from_millis(5)), Time::from_millis(30));
        assert_eq!(inj.tick_delay(Time::from_secs_f64(2.0)), Time::ZERO);
        let value = ActuatorCommand::new(CommandMode::PositionM, 1);
        assert!(
            FaultInjector::none()
                .lagged_command(Time::ZERO, true, Time::ZERO, &value)
                .is_none()
        );
    }
}
