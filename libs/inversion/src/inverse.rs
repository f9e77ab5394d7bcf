//! The bounded, non-causal inverse of a reference (thesis eq 3.11).

use crate::{InternalDynamics, InversionError, Reference};
use gentlegrip_lqr::matrix_sign;
use nalgebra::{DMatrix, DVector};

/// The most samples one trajectory may hold (each keeps an n-vector of the
/// desired state and two of internal state while it is built: about 240 MB
/// for eq 3.4's seven states).
pub const MAX_SAMPLES: usize = 1_000_000;

/// A reference's inverse, sampled every `dt_s` from `start_s`.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseTrajectory {
    /// Time of the first sample, s.
    pub start_s: f64,
    /// Sample interval, s.
    pub dt_s: f64,
    /// The reference's output y_d at each sample.
    pub output: Vec<f64>,
    /// The desired state x_d at each sample (n values).
    pub states: Vec<DVector<f64>>,
    /// The feedforward input u_ff at each sample.
    pub inputs: Vec<f64>,
}

impl InverseTrajectory {
    /// Time of sample `k`, s.
    pub fn time_s(&self, k: usize) -> f64 {
        self.start_s + k as f64 * self.dt_s
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.inputs.len()
    }

    /// Whether there are no samples (never, for a trajectory built here).
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }

    /// The sample at or before `t_s`, clamped to the first and last.
    pub fn index_at(&self, t_s: f64) -> usize {
        let k = ((t_s - self.start_s) / self.dt_s).floor();
        if k.is_nan() || k <= 0.0 {
            0
        } else {
            (k as usize).min(self.len().saturating_sub(1))
        }
    }
}

/// The stable inverse of `reference` over [`start_s`, `end_s`] every `dt_s`.
///
/// The reference is taken to rest at its end values outside the window, so
/// the stable internal states start at their equilibrium for Y_d(start) and
/// the unstable ones end at their equilibrium for Y_d(end). Choose the window
/// a few unstable-zero time constants wider than the reference's motion on
/// each side: what is cut off is lost pre-actuation.
pub fn stable_inverse(
    dynamics: &InternalDynamics,
    reference: &dyn Reference,
    start_s: f64,
    end_s: f64,
    dt_s: f64,
) -> Result<InverseTrajectory, InversionError> {
    let r = dynamics.relative_degree();
    if reference.max_order() < r {
        return Err(InversionError::ReferenceOrder {
            available: reference.max_order(),
            needed: r,
        });
    }
    if !(start_s.is_finite() && end_s.is_finite() && dt_s.is_finite()) {
        return Err(InversionError::NonFinite {
            what: "the time grid",
        });
    }
    if dt_s <= 0.0 || end_s <= start_s {
        return Err(InversionError::Grid {
            what: format!("[{start_s}, {end_s}] s every {dt_s} s: need start < end and dt > 0"),
        });
    }
    let steps = ((end_s - start_s) / dt_s).round();
    if steps < 1.0 || steps >= MAX_SAMPLES as f64 {
        return Err(InversionError::Grid {
            what: format!("{steps} steps: need 1 to {MAX_SAMPLES}"),
        });
    }
    let samples = steps as usize + 1;
    let a = dynamics.a_inv();
    let b = dynamics.b_inv();
    let m = a.nrows();
    let y_at = |t: f64| {
        let mut y = DVector::zeros(r + 1);
        reference.derivatives(t, y.as_mut_slice());
        y
    };
    let (p_s, p_u) = if m == 0 {
        (DMatrix::zeros(0, 0), DMatrix::zeros(0, 0))
    } else {
        let sign = matrix_sign(a.clone()).map_err(|_| InversionError::ZeroOnImaginaryAxis)?;
        let eye = DMatrix::<f64>::identity(m, m);
        (0.5 * (&eye - &sign), 0.5 * (&eye + &sign))
    };
    // The equilibrium η = −A⁻¹B Y for a reference at rest (A_inv is
    // invertible: a zero at the origin would have stopped the split).
    let a_lu = a.clone().lu();
    let equilibrium = |y: &DVector<f64>| -> DVector<f64> {
        if m == 0 {
            return DVector::zeros(0);
        }
        a_lu.solve(&(b * y))
            .map(|v| -v)
            .unwrap_or_else(|| DVector::zeros(m))
    };
    let time = |k: usize| start_s + k as f64 * dt_s;
    let pb_s = &p_s * b;
    let pb_u = &p_u * b;
    let mut eta_s = vec![DVector::zeros(m); samples];
    let mut eta_u = vec![DVector::zeros(m); samples];
    eta_s[0] = &p_s * equilibrium(&y_at(start_s));
    for k in 0..samples - 1 {
        let next = rk4(a, &pb_s, &y_at, &eta_s[k], time(k), dt_s);
        eta_s[k + 1] = &p_s * next;
    }
    eta_u[samples - 1] = &p_u * equilibrium(&y_at(time(samples - 1)));
    for k in (1..samples).rev() {
        let prev = rk4(a, &pb_u, &y_at, &eta_u[k], time(k), -dt_s);
        eta_u[k - 1] = &p_u * prev;
    }
    let mut out = InverseTrajectory {
        start_s,
        dt_s,
        output: Vec::with_capacity(samples),
        states: Vec::with_capacity(samples),
        inputs: Vec::with_capacity(samples),
    };
    for k in 0..samples {
        let y = y_at(time(k));
        let eta = &eta_s[k] + &eta_u[k];
        out.output.push(y[0]);
        out.states.push(dynamics.state(y.as_slice(), &eta));
        out.inputs.push(dynamics.input(&y, &eta));
    }
    Ok(out)
}

/// One classical Runge–Kutta step of η̇ = Aη + B Y(t) from `t` by `h`.
fn rk4(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    y_at: &dyn Fn(f64) -> DVector<f64>,
    eta: &DVector<f64>,
    t: f64,
    h: f64,
) -> DVector<f64> {
    let f = |t: f64, x: &DVector<f64>| a * x + b * y_at(t);
    let k1 = f(t, eta);
    let k2 = f(t + h / 2.0, &(eta + &k1 * (h / 2.0)));
    let k3 = f(t + h / 2.0, &(eta + &k2 * (h / 2.0)));
    let k4 = f(t + h, &(eta + &k3 * h));
    eta + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}
