//! `start_check`: stages start as a trial starts them; without a simulated hand,
//! what needs no device starts and the rest is listed.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ActuatorCommand, ActuatorParams, BuildContext, CommandMode, ErrorKind, GripperActuator,
    GripperSpec, GripperState, Lifecycle, ParamsError, PipelineConfig, ReadStatus, SensorParams,
    SensorSpec, StageError, StageRole, StartContext, TactileFrame, TactileSensor, TaxelQuantity,
    Time,
};
use gentlegrip_sim::{StartCheck, start_check};
use serde::{Deserialize, Serialize};

// The pipeline's plugins.
use gentlegrip_baseline as _;
use gentlegrip_taxel_force as _;

/// A gripper on a test bench: not one the simulator drives.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct BenchGripper {}

impl Lifecycle for BenchGripper {
    fn start(&mut self, _ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        panic!("check must never start a gripper it cannot simulate");
    }
}

// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_bench_gripper")]
impl ActuatorParams for BenchGripper {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn GripperActuator>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl GripperActuator for BenchGripper {
    fn spec(&self) -> GripperSpec {
        GripperSpec {
            model: "bench jaw".into(),
            fingers: 2,
            command_mode: CommandMode::PositionM,
            command_min: 0.0,
            command_max: 0.04,
            max_command_rate_hz: 1000.0,
            has_wrist: false,
            wrist_limit_rad: 0.0,
            force_limit: gentlegrip_core::ForceLimit::Device { rate_hz: 1000.0 },
        }
    }
    fn read_state(&mut self, now: Time, state: &mut GripperState) -> Result<(), StageError> {
        state.stamp = now;
        Ok(())
    }
    fn command(&mut self, _now: Time, _command: &ActuatorCommand) -> Result<(), StageError> {
        Ok(())
    }
}
gentlegrip_core::register_plugin!(BenchGripper, kind: Actuator, name: "test_bench_gripper",
    paper: "test", equation: "-", summary: "bench gripper", params: &[]);

/// A sensor driver whose start fails as `fault` says: "" starts, "unplugged" finds
/// no device, "bad" refuses its parameters.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct DeviceSensor {
    fault: String,
}

impl Lifecycle for DeviceSensor {
    fn start(&mut self, _ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        match self.fault.as_str() {
            "unplugged" => Err(StageError::new(
                ErrorKind::Disconnected,
                "no pad on the bus",
            )),
            "bad" => Err(StageError::new(ErrorKind::OutOfRange, "gain out of range")),
            _ => Ok(()),
        }
    }
}

// Test stages are their own parameters: building clones them.
#[typetag::serde(name = "test_device_sensor")]
impl SensorParams for DeviceSensor {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn TactileSensor>, ParamsError> {
        Ok(Box::new(self.clone()))
    }
}
impl TactileSensor for DeviceSensor {
    fn spec(&self) -> SensorSpec {
        SensorSpec::new("device pad", 2, 100.0).with_taxels(1, TaxelQuantity::ForceN)
    }
    fn read(&mut self, _now: Time, _frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        Ok(ReadStatus::NoNewData)
    }
}
gentlegrip_core::register_plugin!(DeviceSensor, kind: Sensor, name: "test_device_sensor",
    paper: "test", equation: "-", summary: "device sensor", params: &[
        ParamSpec::text("fault", "", "how start fails")]);

fn pipeline(sensor: &str, actuator: &str) -> String {
    format!(
        "name = \"c\"\n\n[sensor]\n{sensor}\n\n[[estimators]]\ntype = \"taxel_force\"\n\n[target]\ntype = \"constant_force\"\n\n[controller]\ntype = \"force_to_position\"\n\n[actuator]\n{actuator}\n"
    )
}

fn check(text: &str) -> Result<StartCheck, String> {
    let config = PipelineConfig::from_toml(text, "c.toml").map_err(|e| e.to_string())?;
    start_check(&config).map_err(|e| e.to_string())
}

#[test]
fn a_simulated_hand_starts_every_stage_in_a_world() {
    let r = check(&pipeline(
        "type = \"sim_force_sensor\"",
        "type = \"sim_parallel_jaw\"",
    ));
    assert_eq!(
        r,
        Ok(StartCheck::InWorld {
            object: "apple".into()
        })
    );
    // A hand narrower than the apple still starts: the world's object is narrowed.
    let r = check(&pipeline(
        "type = \"sim_force_sensor\"",
        "type = \"sim_parallel_jaw\"\nopen_width_m = 0.05",
    ));
    assert!(matches!(r, Ok(StartCheck::InWorld { .. })), "{r:?}");
}

#[test]
fn without_a_simulated_hand_what_needs_no_device_starts() {
    let r = check(&pipeline(
        "type = \"sim_force_sensor\"",
        "type = \"test_bench_gripper\"",
    ))
    .unwrap();
    let StartCheck::WithoutWorld {
        started,
        not_started,
    } = r
    else {
        panic!("{r:?}")
    };
    let roles: Vec<StageRole> = started.iter().map(|(r, _)| *r).collect();
    assert_eq!(
        roles,
        [
            StageRole::Sensor,
            StageRole::Estimator(0),
            StageRole::Target,
            StageRole::Controller
        ]
    );
    assert_eq!(not_started.len(), 1);
    assert_eq!(not_started[0].0, StageRole::Actuator);
    assert!(not_started[0].2.contains("not a simulated gripper"));
}

#[test]
fn a_sensor_without_its_device_is_listed_but_a_bad_one_fails_located() {
    let r = check(&pipeline(
        "type = \"test_device_sensor\"\nfault = \"unplugged\"",
        "type = \"test_bench_gripper\"",
    ))
    .unwrap();
    let StartCheck::WithoutWorld { not_started, .. } = r else {
        panic!("{r:?}")
    };
    assert_eq!(not_started[0].0, StageRole::Sensor);
    assert!(not_started[0].2.contains("no pad on the bus"));

    let e = check(&pipeline(
        "type = \"test_device_sensor\"\nfault = \"bad\"",
        "type = \"test_bench_gripper\"",
    ))
    .unwrap_err();
    assert!(
        e.starts_with("c.toml:3:1: key `sensor`") && e.contains("gain out of range"),
        "{e}"
    );
}
