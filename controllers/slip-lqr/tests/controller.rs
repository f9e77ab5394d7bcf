//! `slip_lqr`: the design's inputs, the grasp phases, the commanded offsets,
//! no allocation per tick, and typed build errors.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_core::{
    ActuatorCommand, BuildContext, CommandMode, ControllerParams, Estimates, FileBase,
    FingerSetpoint, GripController, GripperSpec, GripperState, MarkerFeatures, ParamsError,
    Resources, SensorSpec, Setpoints, SlipSeverity, StartContext, TaskContext, TickContext, Time,
};
use gentlegrip_inversion::{Reference, SmoothRamp};
use gentlegrip_sindy::paper002;
use gentlegrip_slip_lqr::{SlipLqrParams, SlipPlan};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const PERIOD_MS: u64 = 20;

fn plan(feedforward: bool) -> SlipPlan {
    let (a, b) = paper002::eq_3_4();
    SlipPlan::design(
        &a,
        &b,
        1.0,
        0.01,
        SmoothRamp::paper002(),
        feedforward,
        10.0,
        0.002,
    )
    .unwrap()
}

#[test]
fn the_plan_is_the_theses_gain_with_feedforward_or_the_dc_scaled_reference_without() {
    let with = plan(true);
    assert!((with.gain[0] - 901.33).abs() < 0.01 && (with.gain[3] + 1059.2).abs() < 0.01);
    // On the desired trajectory the feedback term vanishes: u = u_ff.
    for k in [0, 1000, 1500, 2000, 5000] {
        let t = k as f64 * with.dt_s;
        assert!((with.input(t, &with.states[k]) - with.inputs[k]).abs() < 1e-9);
    }
    // After the inverse's end the last sample holds.
    let last = with.inputs.len() - 1;
    assert_eq!(with.input(1e3, &with.states[last]), with.inputs[last]);
    // Without feedforward: u = −Kx + y_d/G_cl(0).
    let without = plan(false);
    assert!(without.inputs.is_empty());
    let x = [0.5, -0.1, 0.2, 0.01, 0.0, 0.3, -0.2];
    let mut y = [0.0];
    SmoothRamp::paper002().derivatives(2.0, &mut y);
    let kx: f64 = without.gain.iter().zip(&x).map(|(k, x)| k * x).sum();
    assert!((without.input(2.0, &x) - (-kx + y[0] * without.reference_gain)).abs() < 1e-9);
}

/// Everything a tick needs, built once.
struct Bench {
    controller: Box<dyn GripController>,
    spec: SensorSpec,
    gripper_spec: GripperSpec,
    task: TaskContext,
    gripper: GripperState,
    estimates: Estimates,
    target: Setpoints,
    out: ActuatorCommand,
}

impl Bench {
    fn new(params: &SlipLqrParams) -> Self {
        let mut controller = params
            .build(&BuildContext::new(&FileBase::WorkingDir))
            .unwrap();
        let spec = SensorSpec::new("gel", 2, 25.0).with_markers(63);
        let gripper_spec = GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.05);
        controller
            .start(&mut StartContext {
                sensor: &spec,
                gripper: &gripper_spec,
                control_period: Time::from_millis(PERIOD_MS),
                resources: &mut Resources::new(),
            })
            .unwrap();
        let mut target = Setpoints::new(2);
        target.set_all(FingerSetpoint::Force(2.0));
        Bench {
            controller,
            spec,
            gripper_spec,
            task: TaskContext::default(),
            gripper: GripperState::new(2),
            estimates: Estimates::new(2),
            target,
            out: ActuatorCommand::new(CommandMode::PositionM, 2),
        }
    }

    /// One tick at `k` with contact fraction `area` and slip velocity `s`.
    fn tick(&mut self, k: u64, area: f64, s: f64) -> [f64; 2] {
        for (f, v) in self
            .estimates
            .marker_features
            .iter_mut()
            .zip(self.estimates.slip_severity.iter_mut())
        {
            *f = MarkerFeatures {
                valid: true,
                stamp: Time::from_millis(40 * (k * PERIOD_MS / 40)),
                contact_fraction: area,
                divergence: 0.1 * area,
                ..MarkerFeatures::default()
            };
            *v = SlipSeverity {
                valid: area > 0.0,
                stamp: f.stamp,
                velocity: s,
                severity: 0.0,
            };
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
        self.controller
            .process(&ctx, &self.estimates, &self.target, &mut self.out)
            .unwrap();
        [self.out.fingers[0], self.out.fingers[1]]
    }
}

#[test]
fn approach_squeeze_settle_then_the_plans_offsets_and_open_starts_over() {
    let params = SlipLqrParams::default();
    let mut bench = Bench::new(&params);
    // No contact: close at the approach speed.
    let p = bench.tick(0, 0.0, 0.0);
    let step = params.approach_speed_m_per_s * PERIOD_MS as f64 / 1000.0;
    assert!((p[0] - step).abs() < 1e-12, "{p:?}");
    bench.tick(1, 0.0, 0.0);
    // Touch: squeeze further, then hold there while settling.
    let p = bench.tick(2, 0.3, 0.0);
    let base = 2.0 * step + params.squeeze_m;
    assert!((p[0] - base).abs() < 1e-12, "{p:?}");
    let settle_ticks = (params.settle_s * 1000.0 / PERIOD_MS as f64) as u64;
    for k in 3..2 + settle_ticks {
        assert_eq!(bench.tick(k, 0.3, 0.0), [base, base]);
    }
    // Engaged: a still grasp measured from itself is the origin, so the
    // command is the plan's input at X = 0.
    let (a, b) = paper002::eq_3_4();
    let plan = SlipPlan::design(
        &a,
        &b,
        params.q_weight,
        params.r_weight,
        SmoothRamp {
            start_s: params.reference_start_s,
            duration_s: params.reference_duration_s,
            from: params.reference_from,
            to: params.reference_to,
        },
        true,
        params.inverse_tail_s,
        params.inverse_dt_s,
    )
    .unwrap();
    let engaged = 2 + settle_ticks;
    for k in engaged..engaged + 400 {
        let t = (k - engaged) as f64 * PERIOD_MS as f64 / 1000.0;
        let want = (base - plan.input(t, &[0.0; 7]) * params.input_scale_m)
            .clamp(base - params.max_offset_m, base + params.max_offset_m)
            .clamp(0.0, 0.05);
        let p = bench.tick(k, 0.3, 0.0);
        assert!((p[0] - want).abs() < 1e-12, "t {t}: {} vs {want}", p[0]);
    }
    // A non-finite feature keeps the last command instead of sending NaN.
    let last = bench.tick(engaged + 400, 0.3, 0.0);
    bench.estimates.marker_features[0].divergence = f64::NAN;
    bench.estimates.marker_features[1].divergence = f64::NAN;
    let ctx_k = engaged + 401;
    let p = {
        // One tick with the NaN left in place (tick() would overwrite it).
        let ctx = TickContext {
            now: Time::from_millis(ctx_k * PERIOD_MS),
            period: Time::from_millis(PERIOD_MS),
            frame_fresh: true,
            task: &bench.task,
            gripper: &bench.gripper,
            sensor: &bench.spec,
            gripper_spec: &bench.gripper_spec,
        };
        bench
            .controller
            .process(&ctx, &bench.estimates, &bench.target, &mut bench.out)
            .unwrap();
        [bench.out.fingers[0], bench.out.fingers[1]]
    };
    assert_eq!(p, last);
    // Open: the open end, and the next grip starts with the approach.
    bench.target.set_all(FingerSetpoint::Open);
    assert_eq!(bench.tick(1000, 0.3, 0.0), [0.0, 0.0]);
    bench.target.set_all(FingerSetpoint::Force(2.0));
    let p = bench.tick(1001, 0.0, 0.0);
    assert!((p[0] - step).abs() < 1e-12);
}

#[test]
fn an_engaged_tick_allocates_nothing() {
    for feedforward in [true, false] {
        let mut bench = Bench::new(&SlipLqrParams {
            feedforward,
            ..SlipLqrParams::default()
        });
        for k in 0..100 {
            bench.tick(k, if k < 3 { 0.0 } else { 0.3 }, 0.0);
        }
        let (allocs, bytes) = counted(|| {
            for k in 100..1100 {
                bench.tick(k, 0.3, 0.01 * (k % 7) as f64);
            }
        });
        assert_eq!((allocs, bytes), (0, 0), "feedforward {feedforward}");
    }
}

#[test]
fn an_unusable_model_is_a_build_error() {
    let files = FileBase::WorkingDir;
    let ctx = BuildContext::new(&files);
    let build = |model: String| {
        SlipLqrParams {
            model,
            ..SlipLqrParams::default()
        }
        .build(&ctx)
        .err()
        .map(|e: ParamsError| e.to_string())
        .unwrap_or_default()
    };
    assert!(!build("/nonexistent/model.json".into()).is_empty());
    let dir = std::env::temp_dir().join(format!("gentlegrip-slip-lqr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Another state set.
    let mut model = paper002::eq_3_3();
    model.states[0] = "v".into();
    model.terms =
        gentlegrip_sindy::PolynomialLibrary::names(&["v", "d", "dd", "c", "dc", "a", "da", "u"]);
    let path = dir.join("states.json");
    std::fs::write(&path, serde_json::to_string(&model).unwrap()).unwrap();
    assert!(build(path.display().to_string()).contains("paper 002's states"));
    // No input effect: B = 0 cannot stabilise eq 3.3's unstable modes.
    let mut model = paper002::eq_3_3();
    let u = model.terms.iter().position(|t| t == "u").unwrap();
    model.coefficients.column_mut(u).fill(0.0);
    let path = dir.join("no-input.json");
    std::fs::write(&path, serde_json::to_string(&model).unwrap()).unwrap();
    assert!(
        build(path.display().to_string()).contains("LQR"),
        "{}",
        build(path.display().to_string())
    );
    // The model file as eq 3.3 itself works.
    let path = dir.join("eq33.json");
    std::fs::write(&path, serde_json::to_string(&paper002::eq_3_3()).unwrap()).unwrap();
    assert_eq!(build(path.display().to_string()), "");
}
