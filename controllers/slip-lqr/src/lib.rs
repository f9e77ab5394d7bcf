//! # gentlegrip-slip-lqr
//!
//! Paper 002's gripper position control (*slip-aware-handling-gelsight-vit*,
//! §3.3–3.4) as a controller (`slip_lqr`): the state of its identified slip
//! dynamics, X = [s, d, ḋ, c, ċ, a, ȧ] (eq 3.2), is read from the estimates
//! every tick, and the finger position is moved to make the slip estimate s
//! follow a reference.
//!
//! - **Model.** `model = "paper"` is eq 3.4's A and B as printed (`gentlegrip-sindy`'s
//!   `paper002::eq_3_4`); a path names a SINDy model file (JSON, seven
//!   states named as eq 3.2, one input), linearised at the origin.
//! - **Feedback** (§3.3): u = −K(X − X_d) with K the LQR gain for Q = q·I and
//!   R = r (`gentlegrip-lqr`). The defaults q = 1, r = 0.01 are the authors'
//!   script's and give the thesis's printed K (its text says R = 1; see
//!   `gentlegrip-lqr`'s finding).
//! - **Feedforward** (§3.4, `feedforward = true`): the stable inverse of the
//!   reference (`gentlegrip-inversion`, eqs 3.7–3.11) gives X_d(t) and u_ff(t),
//!   and u = u_ff(t) − K(X − X_d(t)). Without it, the authors' feedback-only
//!   form u = −KX + y_d(t)/G_cl(0) (their script's DC-gain scaling, Fig 3.3).
//! - **Reference.** [`gentlegrip_inversion::SmoothRamp`]: s from
//!   `reference_from` to `reference_to` over `reference_duration_s`, starting
//!   `reference_start_s` after engagement (defaults: the authors' 0 → 10 in
//!   2 s). The inverse is computed once at build over
//!   [0, start + duration + `inverse_tail_s`], so pre-actuation earlier than
//!   engagement is cut off: the default start of 5 s leaves the slowest
//!   unstable zero (Re 0.477 /s) about e^{−2.4} of its lead.
//! - **Input.** u is read as a finger *opening* offset from the position at
//!   engagement, p = p₀ − u · `input_scale_m`: eq 3.3 makes positive u lower
//!   the divergence's acceleration and, through it, raise ṡ, which is what
//!   opening does. The thesis gives u no unit; the default scale
//!   5 mm per unit is the authors' script's `uinv*5/1000` read as metres
//!   (our reading). The offset is clamped to ±`max_offset_m`.
//! - **Grasp, then engage** (the paper's experiments start from a held
//!   rod). Until every finger's marker features show contact (fraction ≥
//!   `engage_contact_fraction`) the fingers close at
//!   `approach_speed_m_per_s`; at touch each goes `squeeze_m` further and
//!   stays there for `settle_s`; then the controller engages: p₀ is that
//!   position and the reference clock starts. An `Open` setpoint opens and
//!   starts over; `Hold` keeps the last command; force and position
//!   setpoints otherwise let the controller act (their values are not used:
//!   it regulates slip, not force).
//! - **Operating point.** Eq 3.4 is linearised about the origin, and the
//!   thesis does not say whether its features were offset. With
//!   `from_engagement = true` (default, our choice) the levels d, c, a are
//!   measured from each finger's values at engagement (s and the rates are
//!   not offset: they are zero in a still grasp), so a held grasp that does
//!   not slip is the model's equilibrium with u = 0 at p₀; with `false`, the
//!   raw features are the state.
//! - **Real time.** The design (LQR, inversion) runs at build; the tick reads
//!   seven estimates per finger, indexes the precomputed trajectory and
//!   allocates nothing.
//!
//! Parameters, with units and defaults: [`SlipLqrParams`].

mod plan;
mod state;

pub use plan::SlipPlan;
pub use state::{LEVEL_STATES, STATE_NAMES, from_origin, slip_state};

use gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES;
use gentlegrip_core::{
    ActuatorCommand, BuildContext, CommandMode, ControllerParams, ErrorKind, Estimates,
    FingerSetpoint, GripController, Lifecycle, ParamsError, Provision, Requirement, Setpoints,
    StageError, StartContext, TickContext, Time,
};
use gentlegrip_inversion::SmoothRamp;
use gentlegrip_sindy::{SindyModel, paper002};
use std::sync::Arc;

gentlegrip_core::params! {
    /// Parameters of [`SlipLqr`] (`slip_lqr`).
    pub struct SlipLqrParams {
        /// `paper` (eq 3.4 as printed) or a SINDy model file (JSON; states
        /// s, d, dd, c, dc, a, da and one input), relative to the pipeline file.
        pub model: String = String::from("paper") => text("paper"),
        /// State weight q of Q = q·I.
        pub q_weight: f64 = 1.0 => float("1", 0.0, 1e9),
        /// Input weight R (the authors' script: 0.01).
        pub r_weight: f64 = 0.01 => float("1", 1e-9, 1e9),
        /// Add the stable-inversion feedforward (§3.4); off: feedback alone (§3.3).
        pub feedforward: bool = true => flag,
        /// Slip estimate before the reference rises, the estimate's unit.
        pub reference_from: f64 = 0.0 => float("slip-estimate unit", -1e3, 1e3),
        /// Slip estimate after it (the authors': 10).
        pub reference_to: f64 = 10.0 => float("slip-estimate unit", -1e3, 1e3),
        /// When the rise starts after engagement, s.
        pub reference_start_s: f64 = 5.0 => float("s", 0.0, 600.0),
        /// How long the rise takes, s (the authors': 2).
        pub reference_duration_s: f64 = 2.0 => float("s", 0.01, 600.0),
        /// How long the inverse runs after the rise, s (the last sample holds after).
        pub inverse_tail_s: f64 = 15.0 => float("s", 0.0, 600.0),
        /// Sample interval of the inverse, s (the authors': 2 ms).
        pub inverse_dt_s: f64 = 0.002 => float("s", 1e-4, 0.1),
        /// Finger opening per unit of u, m (our reading of the authors' 5/1000).
        pub input_scale_m: f64 = 0.005 => float("m", 0.0, 0.1),
        /// Largest offset from the engagement position, m.
        pub max_offset_m: f64 = 0.01 => float("m", 0.0, 0.1),
        /// Closing speed before engagement, m/s.
        pub approach_speed_m_per_s: f64 = 0.02 => float("m/s", 0.0, 1.0),
        /// Measure the state from each finger's state at engagement (s from 0).
        pub from_engagement: bool = true => flag,
        /// Closing beyond the touch position before engaging, m (ours).
        pub squeeze_m: f64 = 0.001 => float("m", 0.0, 0.05),
        /// Time held at the squeeze before engaging, s (ours).
        pub settle_s: f64 = 0.5 => float("s", 0.0, 60.0),
        /// Contact fraction of the gel image at which a finger counts as touching.
        pub engage_contact_fraction: f64 = 0.02 => float("1", 0.0, 1.0),
    }
}

/// The controller: the design and the engagement state.
#[derive(Debug, Clone)]
pub struct SlipLqr {
    params: SlipLqrParams,
    plan: Arc<SlipPlan>,
    phase: Phase,
    base_m: Vec<f64>,
    /// Each finger's state at engagement, once a frame has given it.
    origin: Vec<Option<[f64; 7]>>,
}

/// Where the grasp is.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    /// Closing until every finger touches.
    Approach,
    /// At the squeeze position since this time.
    Settling(Time),
    /// Regulating slip since this time.
    Engaged(Time),
}

/// Eq 3.4's A and B, or a SINDy file's linear part with paper 002's states.
fn linear_model(
    ctx: &BuildContext<'_>,
    name: &str,
) -> Result<(nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>), ParamsError> {
    if name == "paper" {
        return Ok(paper002::eq_3_4());
    }
    let model: Arc<SindyModel> = ctx.load(name, CONFIG_FILE_MAX_BYTES, |bytes| {
        let text = std::str::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))?;
        SindyModel::from_json(text).map_err(|e| e.to_string())
    })?;
    if model.states != STATE_NAMES || model.inputs.len() != 1 {
        return Err(ParamsError::InvalidFile {
            path: ctx.resolve(name)?.to_string(),
            why: format!(
                "states {:?} and {} inputs: the controller reads paper 002's states {STATE_NAMES:?} and one input",
                model.states,
                model.inputs.len()
            ),
        });
    }
    Ok(model.linear_part())
}

#[typetag::serde(name = "slip_lqr")]
impl ControllerParams for SlipLqrParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn GripController>, ParamsError> {
        self.check_ranges()?;
        let (a, b) = linear_model(ctx, &self.model)?;
        let reference = SmoothRamp {
            start_s: self.reference_start_s,
            duration_s: self.reference_duration_s,
            from: self.reference_from,
            to: self.reference_to,
        };
        let plan = SlipPlan::design(
            &a,
            &b,
            self.q_weight,
            self.r_weight,
            reference,
            self.feedforward,
            self.inverse_tail_s,
            self.inverse_dt_s,
        )
        .map_err(|why| ParamsError::Invalid(format!("model `{}`: {why}", self.model)))?;
        Ok(Box::new(SlipLqr {
            params: self.clone(),
            plan: Arc::new(plan),
            phase: Phase::Approach,
            base_m: Vec::new(),
            origin: Vec::new(),
        }))
    }
}

impl SlipLqr {
    /// The design in use.
    pub fn plan(&self) -> &SlipPlan {
        &self.plan
    }
}

impl Lifecycle for SlipLqr {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.base_m = vec![0.0; ctx.gripper.fingers];
        self.origin = vec![None; ctx.gripper.fingers];
        self.phase = Phase::Approach;
        Ok(())
    }

    fn reset(&mut self) {
        self.phase = Phase::Approach;
        self.base_m.fill(0.0);
        self.origin.fill(None);
    }
}

impl GripController for SlipLqr {
    fn requirements(&self) -> Vec<Requirement> {
        vec![
            Requirement::Estimate(Provision::MarkerFeatures),
            Requirement::Estimate(Provision::SlipSeverity),
        ]
    }

    fn command_modes(&self) -> &'static [CommandMode] {
        &[CommandMode::PositionM]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        target: &Setpoints,
        out: &mut ActuatorCommand,
    ) -> Result<(), StageError> {
        if self.base_m.len() != out.fingers.len() {
            return Err(StageError::new(
                ErrorKind::NotStarted,
                "controller not started",
            ));
        }
        let p = &self.params;
        let (lo, hi) = (ctx.gripper_spec.command_min, ctx.gripper_spec.command_max);
        if target.fingers.contains(&FingerSetpoint::Open) {
            self.phase = Phase::Approach;
            self.origin.fill(None);
            out.fingers.fill(lo);
            return Ok(());
        }
        if target.fingers.iter().all(|s| *s == FingerSetpoint::Hold) {
            return Ok(());
        }
        let touching = |i: usize| {
            estimates
                .marker_features
                .get(i)
                .is_some_and(|f| f.valid && f.contact_fraction >= p.engage_contact_fraction)
        };
        let since = match self.phase {
            Phase::Approach => {
                if (0..out.fingers.len()).all(touching) {
                    for (base, value) in self.base_m.iter_mut().zip(out.fingers.iter_mut()) {
                        *base = (*value + p.squeeze_m).clamp(lo, hi);
                        *value = *base;
                    }
                    self.phase = Phase::Settling(ctx.now);
                } else {
                    let step = p.approach_speed_m_per_s * ctx.period.as_secs_f64();
                    for (i, value) in out.fingers.iter_mut().enumerate() {
                        if !touching(i) {
                            *value = (*value + step).clamp(lo, hi);
                        }
                    }
                }
                return Ok(());
            }
            Phase::Settling(at) => {
                if ctx.now.saturating_sub(at).as_secs_f64() < p.settle_s {
                    out.fingers.copy_from_slice(&self.base_m);
                    return Ok(());
                }
                self.phase = Phase::Engaged(ctx.now);
                ctx.now
            }
            Phase::Engaged(at) => at,
        };
        let t = ctx.now.saturating_sub(since).as_secs_f64();
        for (i, value) in out.fingers.iter_mut().enumerate() {
            let (Some(features), Some(severity)) = (
                estimates.marker_features.get(i),
                estimates.slip_severity.get(i),
            ) else {
                continue;
            };
            if !features.valid {
                // No frame yet: keep the last command.
                continue;
            }
            let mut x = slip_state(features, severity);
            if p.from_engagement {
                let origin = *self.origin[i].get_or_insert(x);
                x = from_origin(x, &origin);
            }
            let u = self.plan.input(t, &x);
            if !u.is_finite() {
                // A non-finite estimate: keep the last command rather than send NaN.
                continue;
            }
            let offset = (-u * p.input_scale_m).clamp(-p.max_offset_m, p.max_offset_m);
            *value = (self.base_m[i] + offset).clamp(lo, hi);
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(SlipLqrParams, kind: Controller, name: "slip_lqr",
    paper: "slip-aware-handling-gelsight-vit (§3.3–3.4: LQR on the SINDy slip model with stable-inversion feedforward)",
    equation: "u = u_ff(t) − K(X − X_d(t)), X = [s, d, ḋ, c, ċ, a, ȧ]; K = LQR(A, B, qI, r); p = p₀ − u·scale",
    summary: "finger position from paper 002's slip state: LQR feedback plus stable-inversion feedforward on a slip reference",
    params: SlipLqrParams::PARAMS);
