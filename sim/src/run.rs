//! One simulated trial: a world, a pipeline and a scenario stepped together.

use crate::error::SimError;
use crate::jaw::JawLink;
use crate::object::ObjectSpec;
use crate::scenario::Scenario;
use crate::world::{Truth, World, WorldPorts};
use gentlegrip_core::handoff::handoff;
use gentlegrip_core::{
    ActuatorCommand, CommandMode, ContactFeed, ContactState, FingerSetpoint, GripperState,
    Interventions, Pipeline, PipelineConfig, Resources, Time,
};
use std::sync::{Arc, OnceLock};

/// Physics step of the world (1 kHz).
pub const PHYSICS_STEP: Time = Time::from_millis(1);

/// One row of a trial's time series, taken at every control tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TraceRow {
    /// Time, seconds.
    pub t_s: f64,
    /// True normal force of finger 0, newtons.
    pub true_force_n: f64,
    /// The pipeline's estimated normal force of finger 0, newtons (NaN if none).
    pub measured_force_n: f64,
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
}

/// What happened in a trial, scored against ground truth.
#[derive(Debug, Clone, PartialEq)]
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
    /// Mean true grip force over the final hold phase, newtons.
    pub mean_hold_force_n: f64,
    /// Largest indentation, metres.
    pub max_indentation_m: f64,
    /// Largest deformation as a share of the object width, percent (2d / w).
    pub max_deformation_pct: f64,
    /// Total gross-slip distance, metres.
    pub slip_distance_m: f64,
    /// Object height at the end, metres.
    pub final_height_m: f64,
    /// Supervisor interventions.
    pub interventions: Interventions,
    /// Ticks in which a stage failed.
    pub faulted_ticks: u64,
    /// Control ticks run.
    pub ticks: u64,
    /// Simulated time, seconds.
    pub sim_time_s: f64,
}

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
    max_force_n: f64,
    max_indentation_m: f64,
    hold_force_sum: f64,
    hold_steps: u64,
    hold_start: Time,
    faulted_ticks: u64,
}

impl SimRun {
    /// Attach the pipeline in `config` to a new world holding `object`, to play `scenario`.
    /// The pipeline must use the rig's simulated sensor and gripper (`sim_*` types).
    pub fn new(
        config: PipelineConfig,
        object: ObjectSpec,
        scenario: Scenario,
        seed: u64,
    ) -> Result<Self, SimError> {
        object.validate("<object>")?;
        scenario.validate("<scenario>")?;
        let actuator = config.actuator.typetag_name();
        if actuator != "sim_parallel_jaw" {
            return Err(SimError::NotSimulated(actuator.to_string()));
        }
        let (contacts_tx, contacts_rx) = handoff(ContactState::new(2));
        let (state_tx, state_rx) = handoff(GripperState::new(2));
        let (cmd_tx, cmd_rx) = handoff(ActuatorCommand::new(CommandMode::PositionM, 2));
        let model = Arc::new(OnceLock::new());
        let mut resources = Resources::new();
        resources.insert(ContactFeed {
            contacts: contacts_rx,
            noise_seed: seed ^ 0x5EED_F0E5,
        });
        resources.insert(JawLink {
            model: Arc::clone(&model),
            commands: cmd_tx,
            state: state_rx,
        });
        let pipeline = config.build(&mut resources)?;
        let jaw = model.get().cloned().unwrap_or_default();
        let world = World::new(
            object,
            jaw,
            PHYSICS_STEP,
            WorldPorts {
                contacts: contacts_tx,
                gripper: state_tx,
                commands: cmd_rx,
            },
        )?;
        let end = scenario.duration();
        let ticks = end.as_nanos() / pipeline.period().as_nanos().max(1) + 2;
        let hold_start = Time::from_secs_f64(
            scenario
                .phases
                .iter()
                .rev()
                .skip(1)
                .map(|p| p.duration_s)
                .sum(),
        );
        Ok(SimRun {
            world,
            pipeline,
            scenario,
            seed,
            now: Time::ZERO,
            end,
            next_tick: Time::ZERO,
            trace: Vec::with_capacity(usize::try_from(ticks).unwrap_or(0)),
            record: true,
            max_force_n: 0.0,
            max_indentation_m: 0.0,
            hold_force_sum: 0.0,
            hold_steps: 0,
            hold_start,
            faulted_ticks: 0,
        })
    }

    /// Stop recording the time series (for long runs and benchmarks).
    pub fn without_trace(mut self) -> Self {
        self.record = false;
        self.trace = Vec::new();
        self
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
        let speed = self.scenario.phase_at(self.now).lift_speed_m_per_s;
        self.world.step(speed);
        self.now = self.world.truth().now;
        let truth = self.world.truth();
        self.max_force_n = self.max_force_n.max(truth.grip_force_n[0]);
        self.max_indentation_m = self.max_indentation_m.max(truth.indentation_m);
        if self.now >= self.hold_start {
            self.hold_force_sum += truth.grip_force_n[0];
            self.hold_steps += 1;
        }
        self.now >= self.next_tick
    }

    /// Run one control tick of the pipeline at the current time and record it.
    /// Call when [`SimRun::advance_world`] says one is due. Real-time safe.
    pub fn tick(&mut self) {
        self.next_tick += self.pipeline.period();
        let task = self.scenario.task_at(self.now);
        let truth = *self.world.truth();
        let r = self.pipeline.tick(self.now, &task);
        self.faulted_ticks += u64::from(r.fault.is_some());
        if self.record && self.trace.len() < self.trace.capacity() {
            let target = match r.target.fingers[0] {
                FingerSetpoint::Force(f) => f,
                _ => f64::NAN,
            };
            let c = &r.estimates.contacts[0];
            self.trace.push(TraceRow {
                t_s: self.now.as_secs_f64(),
                true_force_n: truth.grip_force_n[0],
                measured_force_n: if c.valid { c.normal_n() } else { f64::NAN },
                target_force_n: target,
                friction_n: truth.friction_n,
                finger_pos_m: truth.finger_pos_m[0],
                command_m: r.commanded.fingers[0],
                object_height_m: truth.object_height_m,
                arm_height_m: truth.arm_height_m,
                slip_velocity_m_per_s: truth.slip_velocity_m_per_s,
            });
        }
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
        let outcome = TrialOutcome {
            object: object.name.clone(),
            pipeline: self.pipeline.name().to_string(),
            seed: self.seed,
            lifted,
            broken: truth.broken,
            dropped: truth.dropped,
            success: lifted && !truth.broken && !truth.dropped,
            max_grip_force_n: self.max_force_n,
            mean_hold_force_n: if self.hold_steps > 0 {
                self.hold_force_sum / self.hold_steps as f64
            } else {
                0.0
            },
            max_indentation_m: self.max_indentation_m,
            max_deformation_pct: 100.0 * 2.0 * self.max_indentation_m / object.width_m,
            slip_distance_m: self.world.slip_distance_m(),
            final_height_m: truth.object_height_m,
            interventions: *self.pipeline.total_interventions(),
            faulted_ticks: self.faulted_ticks,
            ticks: self.pipeline.ticks(),
            sim_time_s: self.now.as_secs_f64(),
        };
        (outcome, self.trace)
    }
}
