//! The one order in which a pipeline's stages start, shared by
//! [`PipelineBuilder::build`](super::PipelineBuilder::build) and the start-time
//! check of a configuration, so that a check starts the stages as a run does.

use super::builder::{BuildError, StageRole};
use crate::error::StageError;
use crate::stage::{
    ContactEstimator, ForceTarget, GripController, GripperActuator, Lifecycle, SlipDetector,
    StartContext, TactileSensor,
};

/// A pipeline's stages, borrowed and listed in the order they start: sensor,
/// actuator, estimators in chain order, detector, target, controller.
pub struct StartOrder<'a> {
    stages: Vec<(StageRole, &'static str, &'a mut dyn Lifecycle)>,
}

/// What [`StartOrder::start`] did.
#[derive(Debug)]
pub struct StartOutcome {
    /// Stages started: (role, type name), in start order.
    pub started: Vec<(StageRole, &'static str)>,
    /// Stages whose failure the caller tolerated: (role, type name, error).
    pub tolerated: Vec<(StageRole, &'static str, StageError)>,
    /// The first failure not tolerated; no stage after it was started.
    pub failure: Option<BuildError>,
}

impl<'a> StartOrder<'a> {
    /// List the stages; an actuator of `None` is left out (a check opens no gripper).
    pub fn new(
        names: &super::builder::StageNames,
        sensor: &'a mut (dyn TactileSensor + 'static),
        actuator: Option<&'a mut (dyn GripperActuator + 'static)>,
        estimators: &'a mut [Box<dyn ContactEstimator>],
        detector: Option<&'a mut (dyn SlipDetector + 'static)>,
        target: &'a mut (dyn ForceTarget + 'static),
        controller: &'a mut (dyn GripController + 'static),
    ) -> Self {
        let mut stages: Vec<(StageRole, &'static str, &'a mut dyn Lifecycle)> =
            vec![(StageRole::Sensor, names.sensor, sensor)];
        if let Some(a) = actuator {
            stages.push((StageRole::Actuator, names.actuator, a));
        }
        for (i, e) in estimators.iter_mut().enumerate() {
            stages.push((
                StageRole::Estimator(i),
                names.of(StageRole::Estimator(i)),
                &mut **e,
            ));
        }
        if let Some(d) = detector {
            stages.push((StageRole::Detector, names.of(StageRole::Detector), d));
        }
        stages.push((StageRole::Target, names.target, target));
        stages.push((StageRole::Controller, names.controller, controller));
        StartOrder { stages }
    }

    /// Start the stages in order, stopping at the first failure that `tolerate`
    /// (given the stage's role and error) does not accept; that failure becomes
    /// [`BuildError::Start`] naming the stage. A tolerated failure is recorded and
    /// the next stage is started.
    pub fn start(
        &mut self,
        ctx: &mut StartContext<'_>,
        mut tolerate: impl FnMut(StageRole, &StageError) -> bool,
    ) -> StartOutcome {
        let mut outcome = StartOutcome {
            started: Vec::new(),
            tolerated: Vec::new(),
            failure: None,
        };
        for (role, name, stage) in &mut self.stages {
            match stage.start(ctx) {
                Ok(()) => outcome.started.push((*role, *name)),
                Err(e) if tolerate(*role, &e) => outcome.tolerated.push((*role, *name, e)),
                Err(source) => {
                    outcome.failure = Some(BuildError::Start {
                        role: *role,
                        stage: name.to_string(),
                        source,
                    });
                    break;
                }
            }
        }
        outcome
    }

    /// Stop every stage listed in `started` (what [`Self::start`] returned).
    pub fn stop(&mut self, started: &[(StageRole, &'static str)]) {
        for (role, _, stage) in &mut self.stages {
            if started.iter().any(|(r, _)| r == role) {
                stage.stop();
            }
        }
    }
}
