//! The controller's offline design: the model's gain, and the feedforward
//! trajectory from stable inversion. Built once, before the loop.

use gentlegrip_inversion::{InternalDynamics, LinearSiso, SmoothRamp, stable_inverse};
use gentlegrip_lqr::lqr;
use nalgebra::DMatrix;

/// What the loop reads: K, the feedback-only reference gain, and the sampled
/// desired state and input.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipPlan {
    /// K of u = −Kx.
    pub gain: [f64; 7],
    /// 1/G_cl(0): the reference gain of feedback alone, u = −Kx + y_d/G_cl(0).
    pub reference_gain: f64,
    /// The reference.
    pub reference: SmoothRamp,
    /// Sample interval of the inverse, s (0 when there is none).
    pub dt_s: f64,
    /// Desired states x_d, one per sample from t = 0 (empty without feedforward).
    pub states: Vec<[f64; 7]>,
    /// Feedforward inputs u_ff, one per sample.
    pub inputs: Vec<f64>,
}

impl SlipPlan {
    /// Design for A (7 × 7), B (7 × 1), output s, weights Q = qI and R = r;
    /// with `feedforward`, the stable inverse of `reference` over
    /// [0, end + tail_s] every `dt_s`.
    #[allow(clippy::too_many_arguments)] // the design's inputs, each named
    pub fn design(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: f64,
        r: f64,
        reference: SmoothRamp,
        feedforward: bool,
        tail_s: f64,
        dt_s: f64,
    ) -> Result<Self, String> {
        if a.shape() != (7, 7) || b.shape() != (7, 1) {
            return Err(format!(
                "A {:?} and B {:?}: the slip state has 7 entries and one input",
                a.shape(),
                b.shape()
            ));
        }
        let k = lqr(
            a,
            b,
            &(DMatrix::identity(7, 7) * q),
            &DMatrix::from_element(1, 1, r),
        )
        .map_err(|e| format!("LQR: {e}"))?;
        let mut c = DMatrix::zeros(1, 7);
        c[(0, 0)] = 1.0;
        let plant = LinearSiso::new(a.clone(), b.clone(), c).map_err(|e| e.to_string())?;
        let closed = plant.with_feedback(&k).map_err(|e| e.to_string())?;
        let dc = closed
            .a()
            .clone()
            .try_inverse()
            .map(|inv| -(plant.c() * inv * plant.b())[0])
            .filter(|g| g.is_finite() && g.abs() > 1e-12)
            .ok_or("the closed loop has no DC gain from the input to s")?;
        let mut gain = [0.0; 7];
        gain.copy_from_slice(k.as_slice());
        let mut plan = SlipPlan {
            gain,
            reference_gain: 1.0 / dc,
            reference,
            dt_s: 0.0,
            states: Vec::new(),
            inputs: Vec::new(),
        };
        if feedforward {
            reference.validate().map_err(|e| e.to_string())?;
            let dynamics = InternalDynamics::new(&plant).map_err(|e| e.to_string())?;
            let end = reference.start_s + reference.duration_s + tail_s;
            let inverse = stable_inverse(&dynamics, &reference, 0.0, end, dt_s)
                .map_err(|e| format!("stable inversion: {e}"))?;
            plan.dt_s = dt_s;
            plan.states = inverse
                .states
                .iter()
                .map(|x| {
                    let mut s = [0.0; 7];
                    s.copy_from_slice(x.as_slice());
                    s
                })
                .collect();
            plan.inputs = inverse.inputs;
        }
        Ok(plan)
    }

    /// The input at `t_s` since engagement for state `x`: with feedforward,
    /// u_ff(t) − K(x − x_d(t)) (the last sample held after the end); without,
    /// −Kx + y_d(t)/G_cl(0). Real-time safe.
    pub fn input(&self, t_s: f64, x: &[f64; 7]) -> f64 {
        let feedback = |x_d: &[f64; 7]| -> f64 {
            self.gain
                .iter()
                .zip(x.iter().zip(x_d))
                .map(|(k, (x, xd))| k * (x - xd))
                .sum()
        };
        if self.inputs.is_empty() {
            let mut y = [0.0; 1];
            gentlegrip_inversion::Reference::derivatives(&self.reference, t_s, &mut y);
            -feedback(&[0.0; 7]) + y[0] * self.reference_gain
        } else {
            // The sample at or before t; the nudge keeps t = k·dt from
            // landing one sample early through rounding.
            let k = ((t_s / self.dt_s + 1e-9).floor().max(0.0) as usize).min(self.inputs.len() - 1);
            self.inputs[k] - feedback(&self.states[k])
        }
    }
}
