//! A force target written in a downstream crate: parameters declared once, a build
//! step to the runtime stage, registered, loaded from TOML and run in the simulator —
//! the shape every user plugin takes.
//!
//! Run it with `cargo run -p gentlegrip-examples --example custom_plugin`.

use gentlegrip_core::{
    BuildContext, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ParamsError, PipelineConfig,
    Setpoints, SlipEstimate, StageError, TargetParams, TaskPhase, TickContext, Time,
};
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun, TrialOutcome};

// The plugin crates the pipeline below uses: naming them keeps their registrations.
use gentlegrip_baseline as _;
use gentlegrip_taxel_force as _;

gentlegrip_core::params! {
    /// Parameters of [`RampForce`] (`example_ramp_force`): ramp the grip force linearly
    /// from `start_n` to `end_n` over `ramp_s` seconds after the grasp begins, then
    /// hold `end_n`.
    ///
    /// 1. Declare the parameters once with `params!`: the struct, its `Default`, the
    ///    unit, default and range of each (listed by `gentlegrip plugins`, checked in
    ///    files) come from this one declaration.
    /// 2. Implement the role's params trait, with `#[typetag::serde(name = "...")]`
    ///    naming the type used in pipeline files: `build` turns parameters into the
    ///    runtime stage (and may load files through the context, once per process).
    /// 3. Implement `Lifecycle` and the stage trait on the runtime type, which holds
    ///    the parameters and the state of one grasp.
    /// 4. Register the params type so `gentlegrip plugins` lists it.
    pub struct RampParams {
        /// Force at the start of the grasp.
        pub start_n: f64 = 0.5 => float("N", 0.0, 50.0),
        /// Force after the ramp.
        pub end_n: f64 = 2.5 => float("N", 0.0, 50.0),
        /// Ramp duration.
        pub ramp_s: f64 = 1.0 => float("s", 0.001, 60.0),
    }
}

/// The runtime stage: the parameters and the state of the current grasp.
pub struct RampForce {
    params: RampParams,
    grasp_started: Option<Time>,
}

#[typetag::serde(name = "example_ramp_force")]
impl TargetParams for RampParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(RampForce {
            params: self.clone(),
            grasp_started: None,
        }))
    }
}

impl Lifecycle for RampForce {
    fn reset(&mut self) {
        self.grasp_started = None;
    }
}

impl ForceTarget for RampForce {
    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        _estimates: &Estimates,
        _slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        if ctx.task.phase == TaskPhase::Release {
            out.set_all(FingerSetpoint::Open);
            return Ok(());
        }
        if ctx.task.phase == TaskPhase::Idle {
            out.set_all(FingerSetpoint::Hold);
            return Ok(());
        }
        let started = *self.grasp_started.get_or_insert(ctx.now);
        let p = &self.params;
        let s = (ctx.now - started).as_secs_f64() / p.ramp_s;
        let f = p.start_n + (p.end_n - p.start_n) * s.clamp(0.0, 1.0);
        out.set_all(FingerSetpoint::Force(f));
        Ok(())
    }
}

gentlegrip_core::register_plugin!(RampParams, kind: Target, name: "example_ramp_force",
    paper: "example", equation: "f_d(t) = f_0 + (f_1 − f_0) · min(1, t / T)",
    summary: "linear force ramp (a downstream plugin example)",
    params: RampParams::PARAMS);

/// The pipeline, as a user would write it in a file.
pub const PIPELINE: &str = r#"
name = "example-ramp"
control_rate_hz = 50.0

[sensor]
type = "sim_force_sensor"

[[estimators]]
type = "taxel_force"

[target]
type = "example_ramp_force"
start_n = 0.5
end_n = 2.5
ramp_s = 1.5

[controller]
type = "force_to_position"

[actuator]
type = "sim_parallel_jaw"
"#;

/// Load the pipeline with the custom target and run one grasp of the default apple.
pub fn run_example(seed: u64) -> anyhow::Result<TrialOutcome> {
    let config = PipelineConfig::from_toml(PIPELINE, "example-ramp.toml")?;
    let run = SimRun::new(
        &config,
        ObjectSpec::default_apple(),
        Scenario::grasp_lift_hold(),
        seed,
    )?;
    let (outcome, _trace) = run.run();
    Ok(outcome)
}

#[allow(dead_code)]
fn main() -> anyhow::Result<()> {
    let o = run_example(1)?;
    println!(
        "{}: success {} (max grip {:.2} N, mean hold {:.2} N, slip {:.1} mm)",
        o.pipeline,
        o.success,
        o.max_grip_force_n,
        o.mean_hold_force_n,
        o.slip_distance_m * 1e3
    );
    Ok(())
}
