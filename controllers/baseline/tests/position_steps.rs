//! `position_steps` through its lifecycle: the touch force until a finger
//! touches, the staircase from each finger's position at first touch, a new
//! staircase after release, and no allocation per tick (the target is in no
//! preset, so the every-preset zero-allocation test does not reach it).
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_baseline::PositionSteps;
use gentlegrip_core::{
    BuildContext, CommandMode, Estimates, FileBase, FingerSetpoint, ForceTarget, GripperSpec,
    GripperState, Resources, SensorSpec, Setpoints, StartContext, TargetParams, TaskContext,
    TaskPhase, TickContext, Time,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const PERIOD_MS: u64 = 10;

struct Bench {
    target: Box<dyn ForceTarget>,
    spec: SensorSpec,
    gripper_spec: GripperSpec,
    task: TaskContext,
    gripper: GripperState,
    estimates: Estimates,
    out: Setpoints,
}

impl Bench {
    fn new(params: &PositionSteps) -> Self {
        let mut target = params
            .build(&BuildContext::new(&FileBase::WorkingDir))
            .unwrap();
        let spec = SensorSpec::new("gel", 2, 25.0);
        let gripper_spec = GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.05);
        target
            .start(&mut StartContext {
                sensor: &spec,
                gripper: &gripper_spec,
                control_period: Time::from_millis(PERIOD_MS),
                resources: &mut Resources::new(),
            })
            .unwrap();
        Bench {
            target,
            spec,
            gripper_spec,
            task: TaskContext::default(),
            gripper: GripperState::new(2),
            estimates: Estimates::new(2),
            out: Setpoints::new(2),
        }
    }

    /// One tick at `k` in `phase`, the fingers at `positions`, touching or
    /// not; the setpoints are in `self.out`. Allocates nothing itself.
    fn step(&mut self, k: u64, phase: TaskPhase, positions: [f64; 2], touch: bool) {
        self.task.phase = phase;
        self.gripper.positions.copy_from_slice(&positions);
        for c in &mut self.estimates.contacts {
            c.valid = true;
            c.in_contact = touch;
        }
        let ctx = TickContext {
            now: Time::from_millis(k * PERIOD_MS),
            period: Time::from_millis(PERIOD_MS),
            frame_fresh: true,
            task: &self.task,
            gripper: &self.gripper,
            sensor: &self.spec,
            gripper_spec: &self.gripper_spec,
        };
        self.target
            .process(&ctx, &self.estimates, &[], &mut self.out)
            .unwrap();
    }

    /// [`Self::step`], returning a copy of the setpoints.
    fn tick(
        &mut self,
        k: u64,
        phase: TaskPhase,
        positions: [f64; 2],
        touch: bool,
    ) -> Vec<FingerSetpoint> {
        self.step(k, phase, positions, touch);
        self.out.fingers.clone()
    }
}

#[test]
fn touch_force_then_a_staircase_from_first_touch_and_a_new_one_after_release() {
    let params = PositionSteps {
        step_m: 1e-4,
        steps: 3,
        interval_s: 0.05,
        touch_force_n: 0.1,
    };
    let mut b = Bench::new(&params);
    let force = FingerSetpoint::Force(0.1);
    assert_eq!(
        b.tick(0, TaskPhase::Grasp, [0.01, 0.011], false),
        [force, force]
    );
    // Commanded positions, within float rounding.
    let at = |got: Vec<FingerSetpoint>, want: [f64; 2]| {
        let ok = got.len() == 2
            && got
                .iter()
                .zip(want)
                .all(|(s, w)| matches!(s, FingerSetpoint::Position(p) if (p - w).abs() < 1e-12));
        assert!(ok, "{got:?}, want positions {want:?}");
    };
    // First touch at tick 1: positions kept, no step yet.
    at(
        b.tick(1, TaskPhase::Grasp, [0.012, 0.013], true),
        [0.012, 0.013],
    );
    at(
        b.tick(5, TaskPhase::Grasp, [0.012, 0.013], true),
        [0.012, 0.013],
    );
    // One interval (5 ticks) later, one step; later positions do not move the origin.
    at(
        b.tick(6, TaskPhase::Grasp, [0.02, 0.02], true),
        [0.0121, 0.0131],
    );
    // Lifting keeps the staircase; it stops at the last step.
    at(
        b.tick(100, TaskPhase::Lift, [0.02, 0.02], true),
        [0.0123, 0.0133],
    );
    // Release opens; the next grasp starts over at its own first touch.
    let open = b.tick(101, TaskPhase::Release, [0.02, 0.02], true);
    assert_eq!(open, [FingerSetpoint::Open, FingerSetpoint::Open]);
    at(
        b.tick(102, TaskPhase::Grasp, [0.005, 0.006], true),
        [0.005, 0.006],
    );
}

#[test]
fn a_tick_allocates_nothing() {
    let mut b = Bench::new(&PositionSteps::default());
    b.tick(0, TaskPhase::Grasp, [0.01, 0.01], false);
    // Touch at tick 11, a release from tick 600 to 699, a second grasp after.
    let (allocs, _) = counted(|| {
        for k in 1..2_000u64 {
            let phase = if k % 700 < 600 {
                TaskPhase::Grasp
            } else {
                TaskPhase::Release
            };
            b.step(k, phase, [0.01, 0.01], k > 10);
        }
    });
    // The counted ticks covered the touch force, the staircase (the last
    // tick is on it), a release and a second first touch.
    assert!(
        matches!(b.out.fingers[0], FingerSetpoint::Position(_)),
        "{:?}",
        b.out.fingers
    );
    assert_eq!(allocs, 0, "position_steps allocated in its ticks");
}
