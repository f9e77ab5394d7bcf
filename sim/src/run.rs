//! One simulated trial: a world, a pipeline and a scenario stepped together.

use crate::error::SimError;
use crate::hand::{HandLink, HandModel, Side};
use crate::hertz::minimum_grip_force_n;
use crate::object::ObjectSpec;
use crate::scenario::{PhaseKind, Scenario};
use crate::slip_score::{SlipScore, SlipScorer};
use crate::world::{GRAVITY_M_PER_S2, Truth, World, WorldPorts};

/// The actuator types the simulator drives.
pub const SIMULATED_HANDS: [&str; 3] = ["sim_parallel_jaw", "sim_robotiq_3f", "sim_torque_hand"];
use gentlegrip_core::handoff::handoff;
use gentlegrip_core::{
    ActuatorCommand, BuildContext, ContactFeed, ContactState, FingerSetpoint, GripperState,
    Interventions, Pipeline, PipelineBuilder, PipelineConfig, Resources, Time,
};
use std::sync::{Arc, OnceLock};

/// Physics step of the world (1 kHz).
pub const PHYSICS_STEP: Time = Time::from_millis(1);

/// Fingers whose own forces a [`TraceRow`] records (every simulated hand has at
/// most three; absent fingers read NaN).
pub const TRACE_FINGERS: usize = 3;

/// The most rows a trial's time series holds: 65,536 (about 11 MB of [`TraceRow`]s).
///
/// Every built-in scenario fits whole at any control rate (the longest runs 43 s,
/// and the world ticks the pipeline at most once per 1 ms physics step). A longer
/// run keeps every second row each time its trace fills and from then on records
/// every second tick of those it did, so the trace still spans the whole run at a
/// uniform, coarser spacing while its memory stays bounded.
pub const TRACE_MAX_ROWS: usize = 1 << 16;

/// One row of a trial's time series, taken at every control tick (every
/// 2^k-th tick of a run longer than [`TRACE_MAX_ROWS`] ticks).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct TraceRow {
    /// Time, seconds.
    pub t_s: f64,
    /// True normal force of finger 0, newtons.
    pub true_force_n: f64,
    /// The pipeline's estimated normal force of finger 0, newtons (NaN if none).
    pub measured_force_n: f64,
    /// The pipeline's estimated tangential force of finger 0 along the lift, newtons:
    /// the load the object hangs on the pad (−y in the pad frame; NaN if none).
    pub measured_load_n: f64,
    /// The slip detector's metric for finger 0 (α_d for `force_ratio`; 0 when none).
    pub slip_metric: f64,
    /// Whether the slip detector judged finger 0 slipping.
    pub slip_flag: bool,
    /// The force target's setpoint for finger 0, newtons (NaN if not a force).
    pub target_force_n: f64,
    /// True friction force on the object, newtons.
    pub friction_n: f64,
    /// Finger 0 position, metres from open.
    pub finger_pos_m: f64,
    /// Commanded finger 0 position, metres.
    pub command_m: f64,
    /// Object height, metres.
    pub object_height_m: f64,
    /// Arm height, metres.
    pub arm_height_m: f64,
    /// Object velocity relative to the pads, m/s.
    pub slip_velocity_m_per_s: f64,
    /// The pipeline's estimated normal force |f_N| per finger, newtons (NaN if none).
    pub finger_normal_n: [f64; TRACE_FINGERS],
    /// The pipeline's estimated tangential force |f_T| per finger, newtons (NaN if none).
    pub finger_tangential_n: [f64; TRACE_FINGERS],
    /// Whether the slip detector judged any finger slipping.
    pub any_slip: bool,
    /// Distance between the pads of the two sides from the finger positions,
    /// metres: open width − mean side-A position − mean side-B position (paper 001's
    /// deformation indicator P1 vs (P2 + P3)/2, in metres).
    pub pad_separation_m: f64,
    /// Grasp rotation θ (arm plus wrist), radians.
    pub rotation_rad: f64,
    /// Object mass now (it grows while pouring), kilograms.
    pub mass_kg: f64,
    /// The pipeline's believed friction coefficient μ of finger 0 (NaN until an
    /// estimator has estimated it).
    pub believed_friction: f64,
    /// A scheduled fault acts ([`crate::FaultSpec`]).
    pub fault_active: bool,
}

/// What happened in a trial, scored against ground truth.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct TrialOutcome {
    /// Object name.
    pub object: String,
    /// Pipeline name.
    pub pipeline: String,
    /// Seed.
    pub seed: u64,
    /// Lifted and held: in the pads, at least 80 % of the arm's rise off the table.
    pub lifted: bool,
    /// Broke.
    pub broken: bool,
    /// Slid out of the grasp.
    pub dropped: bool,
    /// Lifted, not broken, not dropped.
    pub success: bool,
    /// Largest true grip force, newtons.
    pub max_grip_force_n: f64,
    /// f_g: mean true grip force over the final hold phase, newtons.
    pub mean_hold_force_n: f64,
    /// t_g: time from first contact (true force above 0.05 N) until the true grip
    /// force first comes within 5 % of f_g, seconds (NaN without a trace or contact),
    /// to the trace's row spacing (one tick unless the run outgrew [`TRACE_MAX_ROWS`]).
    pub time_to_grip_s: f64,
    /// The true minimum per-finger force that holds the object at its final mass:
    /// the F solving 2 (μF + τA(F)) = m g, newtons.
    pub minimum_force_n: f64,
    /// f_g minus the true minimum force, newtons (positive: squeezing harder than needed).
    pub overload_n: f64,
    /// Work done squeezing, Σ ∫ F dd over loading, joules.
    pub squeeze_work_j: f64,
    /// ∫ max(0, F − F_min) dt from the lift on, newton-seconds.
    pub excess_impulse_n_s: f64,
    /// Largest indentation, metres.
    pub max_indentation_m: f64,
    /// Permanent indentation at the end, metres.
    pub permanent_indentation_m: f64,
    /// Largest deformation as a share of the object width, percent (2d / w).
    pub max_deformation_pct: f64,
    /// Total gross-slip distance, metres.
    pub slip_distance_m: f64,
    /// Object height at the end, metres.
    pub final_height_m: f64,
    /// Object mass at the end (after any pouring), kilograms.
    pub final_mass_kg: f64,
    /// The trial's true static friction coefficient μ_s (the catalog's, varied
    /// by the scenario's [`crate::TrialVariation`]).
    pub friction_static: f64,
    /// Supervisor interventions.
    pub interventions: Interventions,
    /// Ticks in which a stage failed.
    pub faulted_ticks: u64,
    /// Commands with a non-finite finger value that reached the hand (the
    /// supervisor's NaN guard keeps this 0).
    pub non_finite_commands: u64,
    /// The slip detector scored against the true stick→slip transitions
    /// (see [`crate::slip_score`]).
    pub slip_score: SlipScore,
    /// The largest true finger-0 force in the [`FIRST_CONTACT_WINDOW`] after
    /// first contact (true force above 0.05 N), newtons (NaN without contact).
    pub first_contact_peak_n: f64,
    /// The true finger-0 force at the end of that window, newtons (NaN without
    /// contact or if the trial ended first): the level the peak overshoots.
    pub first_contact_settled_n: f64,
    /// Control ticks run.
    pub ticks: u64,
    /// Simulated time, seconds.
    pub sim_time_s: f64,
}

/// What [`SimRun::step_observed`] shows each tick: the pipeline's record and
/// the world's truth.
pub type TickObserver<'a> = dyn FnMut(&gentlegrip_core::TickRecord<'_>, &Truth) + 'a;

/// A world, a pipeline and a scenario, ready to step.
pub struct SimRun {
    world: World,
    pipeline: Pipeline,
    scenario: Scenario,
    seed: u64,
    now: Time,
    end: Time,
    next_tick: Time,
    trace: Vec<TraceRow>,
    record: bool,
    /// Ticks the scenario needs (an upper estimate).
    trace_ticks: usize,
    /// Rows the trace may hold: `trace_ticks`, at most [`TRACE_MAX_ROWS`]; a run
    /// longer than that thins its trace when full.
    trace_limit: usize,
    /// A row is recorded every this many ticks (doubles each time the trace thins).
    trace_every: u64,
    /// Ticks run so far.
    ticks_run: u64,
    max_force_n: f64,
    max_indentation_m: f64,
    hold_force_sum: f64,
    hold_steps: u64,
    hold_start: Time,
    lift_start: Time,
    min_force_start_n: f64,
    min_force_end_n: f64,
    mass_start_kg: f64,
    mass_end_kg: f64,
    excess_impulse_n_s: f64,
    faulted_ticks: u64,
    slip_scorer: SlipScorer,
    first_contact: Option<Time>,
    first_contact_peak_n: f64,
    first_contact_settled_n: f64,
    /// The object's class, passed to the pipeline as vision would (paper 003).
    object_class: Option<gentlegrip_core::ClassName>,
}

/// How long after first contact the contact's force peak is looked for: 1.5 s.
/// Paper 000's eq 1, run from its pre-grasp posture, peaks about 1 s after
/// touching (its slow pole is −1.38 s⁻¹); the papers' presets close for 2 s or
/// more before they lift, and a light grip settles within this window.
pub const FIRST_CONTACT_WINDOW: Time = Time::from_millis(1500);

impl SimRun {
    /// Attach the pipeline in `config` to a new world holding `object`, to play `scenario`.
    /// The pipeline must use the rig's simulated sensor and gripper (`sim_*` types).
    /// Each call builds fresh stages from `config` (files it names come from the
    /// process's shared cache).
    pub fn new(
        config: &PipelineConfig,
        object: ObjectSpec,
        scenario: Scenario,
        seed: u64,
    ) -> Result<Self, SimError> {
        let builder = config.into_builder(&BuildContext::new(&config.files))?;
        let (actuator, spec) = builder.actuator();
        Self::attach(
            actuator,
            &spec,
            |r| builder.build(r).map_err(|e| config.locate(e).into()),
            object,
            scenario,
            seed,
        )
    }

    /// The same for a pipeline assembled in code.
    pub fn from_builder(
        builder: PipelineBuilder,
        object: ObjectSpec,
        scenario: Scenario,
        seed: u64,
    ) -> Result<Self, SimError> {
        let (actuator, spec) = builder.actuator();
        Self::attach(
            actuator,
            &spec,
            |r| Ok(builder.build(r)?),
            object,
            scenario,
            seed,
        )
    }

    fn attach(
        actuator: &str,
        spec: &gentlegrip_core::GripperSpec,
        build: impl FnOnce(&mut Resources) -> Result<Pipeline, SimError>,
        object: ObjectSpec,
        scenario: Scenario,
        seed: u64,
    ) -> Result<Self, SimError> {
        object.validate("<object>")?;
        scenario
            .validate()
            .map_err(|(path, why)| SimError::InvalidScenario {
                scenario: scenario.name.clone(),
                key: gentlegrip_core::toml_file::path_text(&path),
                why,
            })?;
        let (mut pipeline, hand, ports) = wire(actuator, spec, build, seed)?;
        let object = scenario.variation.apply(&object, seed);
        let mut world = World::new(object, hand, PHYSICS_STEP, ports)?;
        world.inject_faults(&scenario.faults, seed);
        if let Some(clearance_m) = scenario.pregrasp_clearance_m {
            world.start_at_pregrasp(clearance_m);
            pipeline.sync_command_to_gripper(Time::ZERO)?;
        }
        let end = scenario.duration();
        let ticks = end.as_nanos() / pipeline.period().as_nanos().max(1) + 2;
        let ticks = usize::try_from(ticks).unwrap_or(usize::MAX);
        let hold_start = scenario.start_of_last(PhaseKind::Hold).unwrap_or(end);
        let lift_start = scenario
            .start_of_last(PhaseKind::Lift)
            .unwrap_or(Time::ZERO);
        let mass_start_kg = world.object().mass_kg;
        let poured: f64 = scenario
            .phases
            .iter()
            .map(|p| p.pour_rate_kg_per_s * p.duration_s)
            .sum();
        let mass_end_kg = mass_start_kg + poured;
        let min_force = |m: f64| {
            let o = world.object();
            minimum_grip_force_n(
                world.hertz(),
                o.friction_static,
                o.shear_strength_pa,
                2,
                m * GRAVITY_M_PER_S2,
            )
        };
        let (min_force_start_n, min_force_end_n) =
            (min_force(mass_start_kg), min_force(mass_end_kg));
        let object_class = gentlegrip_core::ClassName::new(&world.object().class);
        Ok(SimRun {
            object_class,
            world,
            pipeline,
            scenario,
            seed,
            now: Time::ZERO,
            end,
            next_tick: Time::ZERO,
            trace: Vec::with_capacity(ticks.min(TRACE_MAX_ROWS)),
            record: true,
            trace_ticks: ticks,
            trace_limit: ticks.min(TRACE_MAX_ROWS),
            trace_every: 1,
            ticks_run: 0,
            max_force_n: 0.0,
            max_indentation_m: 0.0,
            hold_force_sum: 0.0,
            hold_steps: 0,
            hold_start,
            lift_start,
            min_force_start_n,
            min_force_end_n,
            mass_start_kg,
            mass_end_kg,
            excess_impulse_n_s: 0.0,
            faulted_ticks: 0,
            slip_scorer: SlipScorer::new(),
            first_contact: None,
            first_contact_peak_n: f64::NAN,
            first_contact_settled_n: f64::NAN,
        })
    }

    /// Stop the pipeline without running the scenario (the gripper holds its
    /// last safe command); [`SimRun::run`] stops it by itself.
    pub fn stop(&mut self) {
        self.pipeline.stop(self.now);
    }

    /// The first contact's peak force and the level it settles to.
    fn watch_first_contact(&mut self, force: f64) {
        match self.first_contact {
            None if force > CONTACT_FORCE_N => {
                self.first_contact = Some(self.now);
                self.first_contact_peak_n = force;
            }
            Some(t0) if self.first_contact_settled_n.is_nan() => {
                self.first_contact_peak_n = self.first_contact_peak_n.max(force);
                if self.now.saturating_sub(t0) >= FIRST_CONTACT_WINDOW {
                    self.first_contact_settled_n = force;
                }
            }
            _ => {}
        }
    }

    /// The true minimum per-finger force at mass `m`, interpolated between the
    /// start and end masses (exact when τ = 0, where it is linear in m).
    fn minimum_force_at(&self, mass_kg: f64) -> f64 {
        let span = self.mass_end_kg - self.mass_start_kg;
        if span <= 0.0 {
            return self.min_force_start_n;
        }
        let s = ((mass_kg - self.mass_start_kg) / span).clamp(0.0, 1.0);
        self.min_force_start_n + s * (self.min_force_end_n - self.min_force_start_n)
    }

    /// The object as simulated (after the scenario's variation).
    pub fn object(&self) -> &ObjectSpec {
        self.world.object()
    }

    /// Stop recording the time series (for long runs and benchmarks).
    pub fn without_trace(mut self) -> Self {
        self.record = false;
        self.trace = Vec::new();
        self
    }

    /// Hold at most `rows` rows of time series (rounded down to an even number, at
    /// least 2) instead of [`TRACE_MAX_ROWS`], thinning it as a longer run does.
    /// Allocates.
    pub fn with_trace_rows(mut self, rows: usize) -> Self {
        // Even, so that the tick after a full trace falls on the thinned spacing.
        self.trace_limit = self.trace_ticks.min(rows.max(2) & !1);
        self.trace = Vec::with_capacity(self.trace_limit);
        self
    }

    /// Whether this tick's row goes into the trace; thins a full trace to every
    /// second row first when the run is longer than the trace holds. Real-time
    /// safe: no allocation (thinning moves rows within the trace's buffer, once
    /// per doubling of the run).
    fn trace_this_tick(&mut self) -> bool {
        let tick = self.ticks_run;
        self.ticks_run += 1;
        if !self.record || !tick.is_multiple_of(self.trace_every) {
            return false;
        }
        if self.trace.len() < self.trace_limit {
            return true;
        }
        if self.trace_ticks <= self.trace_limit {
            // The scenario's own length, reached: nothing more to keep (as before the cap).
            return false;
        }
        // Rows sit at ticks 0, e, 2e, …; keeping the even ones leaves ticks 0, 2e,
        // 4e, …, and this tick (a full, even number of rows times e) is the next.
        let kept = self.trace.len().div_ceil(2);
        for k in 0..kept {
            self.trace[k] = self.trace[2 * k];
        }
        self.trace.truncate(kept);
        self.trace_every *= 2;
        true
    }

    /// Whether the scenario has ended.
    pub fn finished(&self) -> bool {
        self.now >= self.end
    }

    /// The pipeline.
    pub fn pipeline(&self) -> &Pipeline {
        &self.pipeline
    }

    /// Ground truth of the last step.
    pub fn truth(&self) -> &Truth {
        self.world.truth()
    }

    /// Every pad's contact as the last step published it (see [`World::contacts`]).
    pub fn contacts(&self) -> &gentlegrip_core::ContactState {
        self.world.contacts()
    }

    /// Advance one physics step and tick the pipeline when a tick is due.
    /// Returns whether it ticked. Real-time safe (no allocation).
    pub fn step(&mut self) -> bool {
        let due = self.advance_world();
        if due {
            self.tick();
        }
        due
    }

    /// Advance the world by one physics step; returns whether a control tick is now due.
    /// Real-time safe.
    pub fn advance_world(&mut self) -> bool {
        let drive = self.scenario.drive_at(self.now);
        self.world.step(drive);
        self.now = self.world.truth().now;
        let truth = *self.world.truth();
        self.slip_scorer.on_step(&truth);
        let force = truth.grip_force_n[0];
        self.watch_first_contact(force);
        self.max_force_n = self.max_force_n.max(truth.max_grip_force_n());
        self.max_indentation_m = self.max_indentation_m.max(truth.max_indentation_m());
        if self.now > self.hold_start {
            self.hold_force_sum += force;
            self.hold_steps += 1;
        }
        if self.now > self.lift_start {
            let excess = force - self.minimum_force_at(truth.mass_kg);
            self.excess_impulse_n_s += excess.max(0.0) * PHYSICS_STEP.as_secs_f64();
        }
        self.now >= self.next_tick
    }

    /// [`SimRun::step`], showing each tick's record and the world's truth to
    /// `observe` (an experiment's recorder) as it happens.
    pub fn step_observed(&mut self, observe: &mut TickObserver<'_>) -> bool {
        let due = self.advance_world();
        if due {
            self.tick_observed(Some(observe));
        }
        due
    }

    /// Run one control tick of the pipeline at the current time and record it.
    /// Call when [`SimRun::advance_world`] says one is due. Real-time safe.
    pub fn tick(&mut self) {
        self.tick_observed(None);
    }

    fn tick_observed(&mut self, observe: Option<&mut TickObserver<'_>>) {
        // A slow-tick fault starts the next tick late (a missed deadline).
        self.next_tick += self.pipeline.period() + self.world.tick_delay(self.now);
        let mut task = self.scenario.task_at(self.now);
        task.object_class = self.object_class;
        let truth = *self.world.truth();
        let record = self.trace_this_tick();
        let r = self.pipeline.tick(self.now, &task);
        if let Some(observe) = observe {
            observe(&r, &truth);
        }
        self.faulted_ticks += u64::from(r.fault.is_some());
        self.slip_scorer
            .on_tick(self.now, r.slip.iter().any(|s| s.is_slipping()));
        if record {
            let target = match r.target.fingers[0] {
                FingerSetpoint::Force(f) => f,
                _ => f64::NAN,
            };
            let c = &r.estimates.contacts[0];
            let believed_friction = r
                .estimates
                .belief
                .friction
                .first()
                .filter(|b| b.known)
                .map_or(f64::NAN, |b| b.value);
            let slip = r.slip.first().copied().unwrap_or_default();
            let per_finger = |f: fn(&gentlegrip_core::ContactEstimate) -> f64| {
                std::array::from_fn(|i| {
                    r.estimates
                        .contacts
                        .get(i)
                        .filter(|c| c.valid)
                        .map_or(f64::NAN, f)
                })
            };
            self.trace.push(TraceRow {
                t_s: self.now.as_secs_f64(),
                true_force_n: truth.grip_force_n[0],
                measured_force_n: if c.valid { c.normal_n() } else { f64::NAN },
                measured_load_n: if c.valid { -c.force_n.y } else { f64::NAN },
                slip_metric: slip.metric,
                slip_flag: slip.is_slipping(),
                target_force_n: target,
                friction_n: truth.friction_n,
                finger_pos_m: truth.finger_pos_m[0],
                command_m: r.commanded.fingers[0],
                object_height_m: truth.object_height_m,
                arm_height_m: truth.arm_height_m,
                slip_velocity_m_per_s: truth.slip_velocity_m_per_s,
                finger_normal_n: per_finger(|c| c.normal_n()),
                finger_tangential_n: per_finger(|c| c.tangential_n()),
                any_slip: r.slip.iter().any(|s| s.is_slipping()),
                pad_separation_m: self.pad_separation_m(&truth),
                rotation_rad: truth.rotation_rad,
                mass_kg: truth.mass_kg,
                believed_friction,
                fault_active: truth.fault_active,
            });
        }
    }

    /// Distance between the two sides' pads from the finger positions, metres.
    fn pad_separation_m(&self, truth: &Truth) -> f64 {
        let hand = self.world.hand();
        let mean_of = |side: Side| {
            let (sum, k) = hand
                .sides
                .iter()
                .zip(&truth.finger_pos_m)
                .filter(|(s, _)| **s == side)
                .fold((0.0, 0.0), |(sum, k), (_, p)| (sum + p, k + 1.0));
            if k > 0.0 { sum / k } else { 0.0 }
        };
        hand.open_width_m - mean_of(Side::A) - mean_of(Side::B)
    }

    /// Run to the end of the scenario and score it; returns the outcome and the time series.
    pub fn run(mut self) -> (TrialOutcome, Vec<TraceRow>) {
        while !self.finished() {
            self.step();
        }
        self.pipeline.stop(self.now);
        let truth = *self.world.truth();
        let lifted = truth.in_contact
            && !truth.dropped
            && truth.arm_height_m > 0.0
            && truth.object_height_m >= 0.8 * truth.arm_height_m;
        let object = self.world.object();
        let f_g = if self.hold_steps > 0 {
            self.hold_force_sum / self.hold_steps as f64
        } else {
            0.0
        };
        let outcome = TrialOutcome {
            object: object.name.clone(),
            pipeline: self.pipeline.name().to_string(),
            seed: self.seed,
            lifted,
            broken: truth.broken,
            dropped: truth.dropped,
            success: lifted && !truth.broken && !truth.dropped,
            max_grip_force_n: self.max_force_n,
            mean_hold_force_n: f_g,
            time_to_grip_s: time_to_grip_s(&self.trace, f_g),
            minimum_force_n: self.min_force_end_n,
            overload_n: f_g - self.min_force_end_n,
            squeeze_work_j: self.world.squeeze_work_j(),
            excess_impulse_n_s: self.excess_impulse_n_s,
            max_indentation_m: self.max_indentation_m,
            permanent_indentation_m: truth.max_permanent_indentation_m(),
            max_deformation_pct: 100.0 * 2.0 * self.max_indentation_m / object.width_m,
            slip_distance_m: self.world.slip_distance_m(),
            final_height_m: truth.object_height_m,
            final_mass_kg: truth.mass_kg,
            friction_static: object.friction_static,
            interventions: *self.pipeline.total_interventions(),
            faulted_ticks: self.faulted_ticks,
            non_finite_commands: self.world.non_finite_commands(),
            slip_score: self.slip_scorer.score(),
            first_contact_peak_n: self.first_contact_peak_n,
            first_contact_settled_n: self.first_contact_settled_n,
            ticks: self.pipeline.ticks(),
            sim_time_s: self.now.as_secs_f64(),
        };
        (outcome, self.trace)
    }
}

/// Build and start a pipeline whose actuator is a simulated hand, wired to the
/// ports of a world yet to be made: the pipeline, the hand it drives and the
/// world's ends of the ports. The one way a trial (and `check`) starts stages.
pub(crate) fn wire(
    actuator: &str,
    spec: &gentlegrip_core::GripperSpec,
    build: impl FnOnce(&mut Resources) -> Result<Pipeline, SimError>,
    seed: u64,
) -> Result<(Pipeline, HandModel, WorldPorts), SimError> {
    if !SIMULATED_HANDS.contains(&actuator) {
        return Err(SimError::NotSimulated(actuator.to_string()));
    }
    let (contacts_tx, contacts_rx) = handoff(ContactState::new(spec.fingers));
    let (state_tx, state_rx) = handoff(GripperState::new(spec.fingers));
    let (cmd_tx, cmd_rx) = handoff(ActuatorCommand::new(spec.command_mode, spec.fingers));
    let model = Arc::new(OnceLock::new());
    let mut resources = Resources::new();
    resources.insert(ContactFeed {
        contacts: contacts_rx,
        noise_seed: seed ^ 0x5EED_F0E5,
    });
    resources.insert(HandLink {
        model: Arc::clone(&model),
        commands: cmd_tx,
        state: state_rx,
    });
    let pipeline = build(&mut resources)?;
    let hand = model
        .get()
        .cloned()
        .ok_or_else(|| SimError::NotSimulated(actuator.to_string()))?;
    let ports = WorldPorts {
        contacts: contacts_tx,
        gripper: state_tx,
        commands: cmd_rx,
    };
    Ok((pipeline, hand, ports))
}

/// Force above which a finger counts as touching for t_g, newtons.
pub const CONTACT_FORCE_N: f64 = 0.05;

/// t_g from a trace: first contact to the first row within 5 % of `f_g`.
fn time_to_grip_s(trace: &[TraceRow], f_g: f64) -> f64 {
    let Some(first) = trace.iter().find(|r| r.true_force_n > CONTACT_FORCE_N) else {
        return f64::NAN;
    };
    trace
        .iter()
        .find(|r| r.t_s >= first.t_s && (r.true_force_n - f_g).abs() <= 0.05 * f_g)
        .map_or(f64::NAN, |r| r.t_s - first.t_s)
}
