//! Tracking the slip reference: on eq 3.4 itself (the thesis's Figs 3.3 and
//! 3.6), and in the simulator on the rod with `slip_lqr`.

use crate::error::{ExperimentError, Result};
use gentlegrip_core::PipelineConfig;
use gentlegrip_inversion::{Reference, SmoothRamp};
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun};
use gentlegrip_sindy::paper002;
use gentlegrip_slip_lqr::{SlipLqrParams, SlipPlan};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// One tracking run's time series, every control tick.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Series {
    /// Time since the reference's clock started (engagement), s.
    pub t_s: Vec<f64>,
    /// The reference y_d.
    pub reference: Vec<f64>,
    /// The output: the model's s, or the severity estimator's (NaN while it has none).
    pub output: Vec<f64>,
    /// On the model, the input u; in the simulator, the commanded position of
    /// finger 0, m.
    pub input: Vec<f64>,
    /// The rod's true slip speed, cm/s (simulator runs; empty on the model).
    pub true_slip_cm_per_s: Vec<f64>,
}

impl Series {
    /// RMS of output − reference from the reference's start on, over the
    /// samples with an output.
    pub fn rms_error(&self, from_s: f64) -> f64 {
        let (sum, n) = self
            .t_s
            .iter()
            .zip(self.output.iter().zip(&self.reference))
            .filter(|(t, (y, _))| **t >= from_s && y.is_finite())
            .fold((0.0, 0usize), |(s, n), (_, (y, r))| {
                (s + (y - r).powi(2), n + 1)
            });
        if n == 0 {
            f64::NAN
        } else {
            (sum / n as f64).sqrt()
        }
    }

    /// Mean true slip speed from `from_s` on, cm/s.
    pub fn mean_true_slip_cm_per_s(&self, from_s: f64) -> f64 {
        let v: Vec<f64> = self
            .t_s
            .iter()
            .zip(&self.true_slip_cm_per_s)
            .filter(|(t, _)| **t >= from_s)
            .map(|(_, v)| v.abs())
            .collect();
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    }
}

/// Eq 3.4 under `plan` from rest, RK4 with u held over each 2 ms step, for
/// `duration_s`: the thesis's own simulation (feedback alone when the plan
/// has no feedforward).
pub fn on_the_model(plan: &SlipPlan, duration_s: f64) -> Series {
    let (a, b) = paper002::eq_3_4();
    let b = DVector::from_column_slice(b.as_slice());
    let dt = 0.002;
    let steps = (duration_s / dt).round() as usize;
    let mut x = match plan.states.first() {
        Some(x0) => DVector::from_column_slice(x0),
        None => DVector::zeros(7),
    };
    let mut out = Series::default();
    let f = |x: &DVector<f64>, u: f64, a: &DMatrix<f64>| a * x + &b * u;
    for k in 0..steps {
        let t = k as f64 * dt;
        let mut state = [0.0; 7];
        state.copy_from_slice(x.as_slice());
        let u = plan.input(t, &state);
        let mut y = [0.0];
        plan.reference.derivatives(t, &mut y);
        out.t_s.push(t);
        out.reference.push(y[0]);
        out.output.push(x[0]);
        out.input.push(u);
        let k1 = f(&x, u, &a);
        let k2 = f(&(&x + &k1 * (dt / 2.0)), u, &a);
        let k3 = f(&(&x + &k2 * (dt / 2.0)), u, &a);
        let k4 = f(&(&x + &k3 * dt), u, &a);
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    out
}

/// What a simulator run ended with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimEnd {
    /// When the controller engaged (scenario time), s; NaN if it never did.
    pub engaged_at_s: f64,
    /// How far the rod slid through the fingers, m.
    pub slid_m: f64,
    /// Whether it slid out (more than half its length).
    pub dropped: bool,
    /// Largest grip force on finger 0, N.
    pub max_grip_force_n: f64,
    /// Share of engaged ticks with finger 0's offset at `max_offset_m`.
    pub saturated_share: f64,
}

/// `config` with `controller` on `object` in `scenario`; the series from
/// engagement on (the controller's clock, found as the controller finds it:
/// every finger touching, then `settle_s`).
pub fn in_the_simulator(
    config: &PipelineConfig,
    controller: &SlipLqrParams,
    object: &ObjectSpec,
    scenario: &Scenario,
    seed: u64,
) -> Result<(Series, SimEnd)> {
    let mut config = config.clone();
    config.controller = Box::new(controller.clone());
    let mut run = SimRun::new(&config, object.clone(), scenario.clone(), seed)
        .map_err(ExperimentError::from)?
        .without_trace();
    let reference = SmoothRamp {
        start_s: controller.reference_start_s,
        duration_s: controller.reference_duration_s,
        from: controller.reference_from,
        to: controller.reference_to,
    };
    let mut touched: Option<f64> = None;
    let mut engaged: Option<f64> = None;
    let mut series = Series::default();
    let mut start_offset: Option<f64> = None;
    let mut end = SimEnd {
        engaged_at_s: f64::NAN,
        slid_m: 0.0,
        dropped: false,
        max_grip_force_n: 0.0,
        saturated_share: 0.0,
    };
    let mut base: Option<f64> = None;
    let mut last_command = 0.0;
    let mut saturated = 0usize;
    let length = object.height_m.unwrap_or(object.width_m);
    while !run.finished() {
        run.step_observed(&mut |r, truth| {
            let now = r.now.as_secs_f64();
            end.max_grip_force_n = end.max_grip_force_n.max(truth.grip_force_n[0]);
            let touching = r
                .estimates
                .marker_features
                .iter()
                .all(|f| f.valid && f.contact_fraction >= controller.engage_contact_fraction);
            match (touched, engaged) {
                (None, _) if touching => touched = Some(now),
                (Some(at), None) if now - at >= controller.settle_s - 1e-9 => {
                    engaged = Some(now);
                    start_offset = Some(truth.arm_height_m - truth.object_height_m);
                    // The settle position, held until this tick.
                    base = Some(last_command);
                }
                _ => {}
            }
            last_command = r.requested.fingers[0];
            let Some(t0) = engaged else { return };
            if let Some(b) = base {
                let offset = (r.requested.fingers[0] - b).abs();
                saturated += usize::from(offset >= controller.max_offset_m - 1e-9);
            }
            let t = now - t0;
            let mut y = [0.0];
            reference.derivatives(t, &mut y);
            let s = r
                .estimates
                .slip_severity
                .first()
                .filter(|s| s.valid)
                .map_or(f64::NAN, |s| s.velocity);
            series.t_s.push(t);
            series.reference.push(y[0]);
            series.output.push(s);
            series.input.push(r.commanded.fingers[0]);
            series
                .true_slip_cm_per_s
                .push(100.0 * truth.slip_velocity_m_per_s);
            let slid =
                (truth.arm_height_m - truth.object_height_m - start_offset.unwrap_or(0.0)).abs();
            end.slid_m = end.slid_m.max(slid);
        });
    }
    end.engaged_at_s = engaged.unwrap_or(f64::NAN);
    end.saturated_share = saturated as f64 / series.t_s.len().max(1) as f64;
    end.dropped = end.slid_m > length / 2.0;
    Ok((series, end))
}
