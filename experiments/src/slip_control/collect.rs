//! The paper's three data experiments (§3.1) on the simulated rod: the
//! finger position scripted, the state of eq 3.2 and the input recorded at
//! every camera frame.

use crate::error::{ExperimentError, Result};
use gentlegrip_core::{
    ActuatorCommand, BuildContext, CommandMode, ControllerParams, Estimates, GripController,
    Lifecycle, ParamsError, PipelineConfig, Provision, Requirement, Setpoints, StageError,
    StartContext, TickContext, Time,
};
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun};
use gentlegrip_slip_lqr::{SlipLqrParams, from_origin, slip_state};
use serde::{Deserialize, Serialize};

/// The grasp before the script: `slip_lqr`'s own approach speed, touch
/// threshold and squeeze (its defaults), so the data and the controller
/// start from the same grasp.
fn grasp() -> SlipLqrParams {
    SlipLqrParams::default()
}

/// A finger-position script: after touch and the squeeze, the offset from
/// that position (closing positive, metres) as a function of time, held
/// `step_s` per entry of `offsets_m`, cycling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PositionScript {
    /// Each step's offset, m; or, with `incremental`, each step's change.
    pub offsets_m: Vec<f64>,
    /// How long each step lasts, s.
    pub step_s: f64,
    /// The entries are changes added to the last offset (experiment 2).
    pub incremental: bool,
    /// The offset stays within ± this, m.
    pub limit_m: f64,
}

impl PositionScript {
    /// The offset `t_s` after the script starts.
    pub fn offset_m(&self, t_s: f64) -> f64 {
        if self.offsets_m.is_empty() || self.step_s <= 0.0 {
            return 0.0;
        }
        let k = (t_s / self.step_s).floor().max(0.0) as usize;
        let n = self.offsets_m.len();
        let value = if self.incremental {
            (0..=k)
                .map(|i| self.offsets_m[i % n])
                .fold(0.0, |acc, d| (acc + d).clamp(-self.limit_m, self.limit_m))
        } else {
            self.offsets_m[k % n]
        };
        value.clamp(-self.limit_m, self.limit_m)
    }
}

#[typetag::serde(name = "experiment_position_script")]
impl ControllerParams for PositionScript {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn GripController>, ParamsError> {
        Ok(Box::new(ScriptedGrip {
            script: self.clone(),
            grasp: grasp(),
            touched: None,
            base_m: Vec::new(),
        }))
    }
}

/// The scripted controller: approach, squeeze, then the script.
#[derive(Debug)]
struct ScriptedGrip {
    script: PositionScript,
    grasp: SlipLqrParams,
    touched: Option<Time>,
    base_m: Vec<f64>,
}

impl Lifecycle for ScriptedGrip {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> std::result::Result<(), StageError> {
        self.base_m = vec![0.0; ctx.gripper.fingers];
        self.touched = None;
        Ok(())
    }
}

impl GripController for ScriptedGrip {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(Provision::MarkerFeatures)]
    }

    fn command_modes(&self) -> &'static [CommandMode] {
        &[CommandMode::PositionM]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        _target: &Setpoints,
        out: &mut ActuatorCommand,
    ) -> std::result::Result<(), StageError> {
        let (lo, hi) = (ctx.gripper_spec.command_min, ctx.gripper_spec.command_max);
        match self.touched {
            None => {
                let all = estimates
                    .marker_features
                    .iter()
                    .all(|f| f.valid && f.contact_fraction >= self.grasp.engage_contact_fraction);
                if all {
                    self.touched = Some(ctx.now);
                    for (b, v) in self.base_m.iter_mut().zip(&out.fingers) {
                        *b = (v + self.grasp.squeeze_m).clamp(lo, hi);
                    }
                    out.fingers.copy_from_slice(&self.base_m);
                } else {
                    let step = self.grasp.approach_speed_m_per_s * ctx.period.as_secs_f64();
                    out.fingers
                        .iter_mut()
                        .for_each(|v| *v = (*v + step).clamp(lo, hi));
                }
            }
            Some(at) => {
                let offset = self
                    .script
                    .offset_m(ctx.now.saturating_sub(at).as_secs_f64());
                for (v, b) in out.fingers.iter_mut().zip(&self.base_m) {
                    *v = (b + offset).clamp(lo, hi);
                }
            }
        }
        Ok(())
    }
}

/// One recorded sample (a new camera frame on finger 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    /// Time in the scenario, s.
    pub t_s: f64,
    /// The state of eq 3.2 (levels measured from the first frame after touch).
    pub x: [f64; 7],
    /// The input u: the finger's opening from the squeeze position (1 mm past
    /// touch, where the script starts), in units of `slip_lqr`'s input scale.
    pub u: f64,
    /// The object's true slip speed, m/s.
    pub true_slip_m_per_s: f64,
}

/// Run `config` (its controller replaced by `script`) on `object` in
/// `scenario` and record finger 0 at every new camera frame after touch.
/// `input_scale_m` converts the finger offset into u.
pub fn collect(
    config: &PipelineConfig,
    object: &ObjectSpec,
    scenario: &Scenario,
    script: &PositionScript,
    input_scale_m: f64,
    seed: u64,
) -> Result<Vec<Sample>> {
    let mut config = config.clone();
    config.controller = Box::new(script.clone());
    let mut run = SimRun::new(&config, object.clone(), scenario.clone(), seed)
        .map_err(ExperimentError::from)?
        .without_trace();
    let mut samples = Vec::new();
    let mut origin: Option<[f64; 7]> = None;
    let mut base: Option<f64> = None;
    let mut last_stamp = None;
    let touch = grasp().engage_contact_fraction;
    while !run.finished() {
        run.step_observed(&mut |r, truth| {
            let (Some(f), Some(s)) = (
                r.estimates.marker_features.first(),
                r.estimates.slip_severity.first(),
            ) else {
                return;
            };
            let touching = r
                .estimates
                .marker_features
                .iter()
                .all(|f| f.valid && f.contact_fraction >= touch);
            if base.is_none() && touching {
                // The script starts from the squeeze at touch: the next command.
                base = Some(r.commanded.fingers[0]);
            }
            let Some(p0) = base else { return };
            if !f.valid || last_stamp == Some(f.stamp) {
                return;
            }
            last_stamp = Some(f.stamp);
            let raw = slip_state(f, s);
            let o = *origin.get_or_insert(raw);
            samples.push(Sample {
                t_s: r.now.as_secs_f64(),
                x: from_origin(raw, &o),
                u: (p0 - r.commanded.fingers[0]) / input_scale_m,
                true_slip_m_per_s: truth.slip_velocity_m_per_s,
            });
        });
    }
    Ok(samples)
}
