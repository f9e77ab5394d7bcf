//! A force target written in a downstream crate, registered, loaded from TOML and
//! run in the simulator — the shape every user plugin takes.
//!
//! Run it with `cargo run -p gentlegrip-examples --example custom_plugin`.

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    Estimates, FingerSetpoint, ForceTarget, Lifecycle, PipelineConfig, Setpoints, SlipEstimate,
    StageError, TaskPhase, TickContext, Time,
};
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun, TrialOutcome};
use serde::{Deserialize, Serialize};

// The plugin crates the pipeline below uses: naming them keeps their registrations.
use gentlegrip_baseline as _;
use gentlegrip_taxel_force as _;

/// Ramp the grip force linearly from `start_n` to `end_n` over `ramp_s` seconds
/// after the grasp begins, then hold `end_n`.
///
/// 1. Derive `Serialize`, `Deserialize` and `Default`; `#[serde(default, deny_unknown_fields)]`
///    makes every parameter optional and catches typos.
/// 2. Implement `Lifecycle` (all methods have defaults) and the stage trait, with
///    `#[typetag::serde(name = "...")]` naming the type used in pipeline files.
/// 3. Register a descriptor so `gentlegrip plugins` lists it and files are range-checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RampForce {
    /// Force at the start of the grasp, newtons (default 0.5 N).
    pub start_n: f64,
    /// Force after the ramp, newtons (default 2.5 N).
    pub end_n: f64,
    /// Ramp duration, seconds (default 1 s).
    pub ramp_s: f64,
    #[serde(skip)]
    grasp_started: Option<Time>,
}

impl Default for RampForce {
    fn default() -> Self {
        RampForce {
            start_n: 0.5,
            end_n: 2.5,
            ramp_s: 1.0,
            grasp_started: None,
        }
    }
}

impl RampForce {
    /// Parameters with units and allowed ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "start_n",
            "N",
            0.5,
            0.0,
            50.0,
            "force at the start of the grasp",
        ),
        ParamSpec::float("end_n", "N", 2.5, 0.0, 50.0, "force after the ramp"),
        ParamSpec::float("ramp_s", "s", 1.0, 0.001, 60.0, "ramp duration"),
    ];
}

impl Lifecycle for RampForce {
    fn reset(&mut self) {
        self.grasp_started = None;
    }
}

#[typetag::serde(name = "example_ramp_force")]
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
        let s = (ctx.now - started).as_secs_f64() / self.ramp_s;
        let f = self.start_n + (self.end_n - self.start_n) * s.clamp(0.0, 1.0);
        out.set_all(FingerSetpoint::Force(f));
        Ok(())
    }
}

gentlegrip_core::register_plugin!(RampForce, kind: Target, name: "example_ramp_force",
    paper: "example", equation: "f_d(t) = f_0 + (f_1 − f_0) · min(1, t / T)",
    summary: "linear force ramp (a downstream plugin example)",
    params: RampForce::PARAMS);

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
        config,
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
