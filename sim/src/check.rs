//! The start-time half of `gentlegrip check`: build and start a pipeline's stages
//! the way a trial does, then stop them, so that every check a stage makes when it
//! starts (a missing weights file, a filter above Nyquist, a calibration for another
//! sensor) is reported before anything runs.

use crate::error::SimError;
use crate::object::ObjectSpec;
use crate::run::{PHYSICS_STEP, SIMULATED_HANDS, wire};
use crate::world::World;
use gentlegrip_core::handoff::handoff;
use gentlegrip_core::{
    BuildContext, ContactFeed, ContactState, ErrorKind, PipelineBuilder, PipelineConfig, Resources,
    StageRole, StartContext, StartOutcome, Time,
};

/// What [`start_check`] started.
#[derive(Debug, Clone, PartialEq)]
pub enum StartCheck {
    /// The actuator is a simulated hand: every stage was built and started against
    /// a simulated world holding `object`, exactly as `gentlegrip run` starts them,
    /// then stopped.
    InWorld {
        /// The object the world held.
        object: String,
    },
    /// The actuator is not simulated: the stages that need no device were started
    /// (and stopped again); the others are listed with the reason.
    WithoutWorld {
        /// Stages started: (role, type name).
        started: Vec<(StageRole, &'static str)>,
        /// Stages not started: (role, type name, why).
        not_started: Vec<(StageRole, &'static str, String)>,
    },
}

/// Seed of the world's sensor noise in a check (any fixed value: nothing is read).
const CHECK_SEED: u64 = 1;

/// The object a check's world holds: `gentlegrip run`'s default apple, narrowed
/// to fit a hand whose pads open less than the apple's width.
fn probe_object(open_width_m: f64) -> ObjectSpec {
    let mut o = ObjectSpec::default_apple();
    if o.width_m >= open_width_m {
        o.width_m = (0.5 * open_width_m).max(ObjectSpec::WIDTH_M.min);
        o.radius_m = o.radius_m.min(0.5 * o.width_m);
    }
    o
}

/// Build and start every stage of `config` as a trial would, then stop them.
///
/// With a simulated hand (one of [`SIMULATED_HANDS`]) the pipeline is built, its
/// stages started against a simulated world and stopped again. Otherwise no world
/// exists to start the actuator or a device's sensor against: the estimators, the
/// detector, the target and the controller are started; the sensor is started with
/// a contact feed no world publishes to (a simulated model starts; a driver that
/// finds no device, bus or port is listed as not started); the actuator is never
/// started (`check` opens no gripper).
///
/// Any other start failure is an error naming the file, line:column and stage.
pub fn start_check(config: &PipelineConfig) -> Result<StartCheck, SimError> {
    let builder = config.into_builder(&BuildContext::new(&config.files))?;
    let (actuator, spec) = builder.actuator();
    if SIMULATED_HANDS.contains(&actuator) {
        let (mut pipeline, hand, ports) = wire(
            actuator,
            &spec,
            |r| builder.build(r).map_err(|e| config.locate(e).into()),
            CHECK_SEED,
        )?;
        let object = probe_object(hand.open_width_m);
        let name = object.name.clone();
        let world = World::new(object, hand, PHYSICS_STEP, ports);
        pipeline.stop(Time::ZERO);
        world?;
        return Ok(StartCheck::InWorld { object: name });
    }
    start_without_world(config, builder)
}

/// Whether a sensor's start failure means "no device here" rather than a bad parameter.
fn wants_a_device(kind: ErrorKind) -> bool {
    matches!(
        kind,
        ErrorKind::MissingResource | ErrorKind::Disconnected | ErrorKind::Timeout | ErrorKind::Bus
    )
}

fn start_without_world(
    config: &PipelineConfig,
    mut builder: PipelineBuilder,
) -> Result<StartCheck, SimError> {
    let (sensor_spec, gripper_spec) = builder.specs();
    let (_world_end, contacts) = handoff(ContactState::new(gripper_spec.fingers));
    let mut resources = Resources::new().with(ContactFeed {
        contacts,
        noise_seed: CHECK_SEED,
    });
    let mut ctx = StartContext {
        sensor: &sensor_spec,
        gripper: &gripper_spec,
        control_period: builder.control_period(),
        resources: &mut resources,
    };
    let actuator = builder.actuator().0;
    // The actuator is left out: `check` opens no gripper.
    let mut order = builder.start_order(false);
    let outcome = order.start(&mut ctx, |role, e| {
        role == StageRole::Sensor && wants_a_device(e.kind())
    });
    order.stop(&outcome.started);
    drop(order);
    let StartOutcome {
        started,
        tolerated,
        failure,
    } = outcome;
    if let Some(e) = failure {
        return Err(config.locate(e).into());
    }
    let mut not_started: Vec<_> = tolerated
        .into_iter()
        .map(|(role, name, e)| (role, name, format!("needs its device: {e}")))
        .collect();
    not_started.push((
        StageRole::Actuator,
        actuator,
        format!(
            "not a simulated gripper ({}), and `check` opens no device",
            SIMULATED_HANDS.join(", ")
        ),
    ));
    Ok(StartCheck::WithoutWorld {
        started,
        not_started,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_probe_fits_any_hand() {
        assert_eq!(probe_object(0.10), ObjectSpec::default_apple());
        let narrow = probe_object(0.04);
        assert!(
            narrow.width_m < 0.04 && narrow.check().is_ok(),
            "{narrow:?}"
        );
    }
}
