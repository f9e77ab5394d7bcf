//! Paper 002's stable inversion (§3.4) on its eq 3.4, textbook systems, and
//! bad input.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_inversion::{
    InternalDynamics, InverseTrajectory, InversionError, LinearSiso, Reference, SmoothRamp,
    stable_inverse,
};
use gentlegrip_lqr::lqr;
use gentlegrip_sindy::paper002;
use nalgebra::{DMatrix, DVector};

/// The zeros the thesis reports for its closed loop (§3.3), (re, im).
const THESIS_ZEROS: [(f64, f64); 5] = [
    (-5.6425, 0.0),
    (0.47693, 2.8228),
    (0.47693, -2.8228),
    (1.2191, 0.0),
    (-0.49936, 0.0),
];

fn paper_system() -> LinearSiso {
    let (a, b) = paper002::eq_3_4();
    let mut c = DMatrix::zeros(1, 7);
    c[(0, 0)] = 1.0;
    LinearSiso::new(a, b, c).unwrap()
}

/// The thesis's gain (Q = I, R = 0.01: see gentlegrip-lqr's finding).
fn paper_gain(system: &LinearSiso) -> DMatrix<f64> {
    let b = DMatrix::from_column_slice(7, 1, system.b().as_slice());
    lqr(
        system.a(),
        &b,
        &DMatrix::identity(7, 7),
        &DMatrix::from_element(1, 1, 0.01),
    )
    .unwrap()
}

fn assert_zeros(dynamics: &InternalDynamics, want: &[(f64, f64)], tol: f64) {
    let mut zeros: Vec<(f64, f64)> = dynamics.zeros().iter().map(|z| (z.re, z.im)).collect();
    assert_eq!(zeros.len(), want.len());
    for w in want {
        let (i, d) = zeros
            .iter()
            .enumerate()
            .map(|(i, z)| (i, (z.0 - w.0).hypot(z.1 - w.1)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!(d < tol, "zero {w:?}: nearest at distance {d} in {zeros:?}");
        zeros.remove(i);
    }
}

#[test]
fn eq_3_4_has_relative_degree_2_and_the_theses_zeros_with_or_without_feedback() {
    let open = paper_system();
    assert_eq!(open.relative_degree().unwrap(), 2);
    assert_zeros(&InternalDynamics::new(&open).unwrap(), &THESIS_ZEROS, 1e-3);
    // The thesis lists them for A − BK: state feedback leaves zeros in place.
    let closed = open.with_feedback(&paper_gain(&open)).unwrap();
    assert_zeros(
        &InternalDynamics::new(&closed).unwrap(),
        &THESIS_ZEROS,
        1e-3,
    );
}

#[test]
fn the_theses_completion_rows_give_eq_3_9_and_the_same_zeros() {
    let system = paper_system();
    let mut t_b = DMatrix::zeros(5, 7);
    for (row, col) in [1, 2, 3, 4, 6].into_iter().enumerate() {
        t_b[(row, col)] = 1.0;
    }
    let dynamics = InternalDynamics::with_completion(&system, t_b).unwrap();
    let t = dynamics.transform();
    // Row 1 is C, row 2 is CA: eq 3.4's first row.
    assert_eq!(t[(0, 0)], 1.0);
    for j in 0..7 {
        assert_eq!(t[(1, j)], system.a()[(0, j)]);
    }
    assert_zeros(&dynamics, &THESIS_ZEROS, 1e-3);
    // Rows e₁ and e₂ with C = e₁ repeat a row: refused.
    let mut bad = DMatrix::zeros(5, 7);
    for (row, col) in [0, 1, 2, 3, 4].into_iter().enumerate() {
        bad[(row, col)] = 1.0;
    }
    assert_eq!(
        InternalDynamics::with_completion(&system, bad),
        Err(InversionError::SingularTransform)
    );
}

/// ẋ = Ax + B·u(t) from `x0`, RK4 with u held over each sample, u from
/// `control(k, x)`. Returns y = x₁ at each sample.
fn simulate(
    system: &LinearSiso,
    x0: DVector<f64>,
    samples: usize,
    dt: f64,
    control: impl Fn(usize, &DVector<f64>) -> f64,
) -> Vec<f64> {
    let (a, b) = (system.a(), system.b());
    let mut x = x0;
    let mut y = Vec::with_capacity(samples);
    for k in 0..samples {
        y.push((system.c() * &x)[0]);
        let u = control(k, &x);
        let f = |x: &DVector<f64>| a * x + b * u;
        let k1 = f(&x);
        let k2 = f(&(&x + &k1 * (dt / 2.0)));
        let k3 = f(&(&x + &k2 * (dt / 2.0)));
        let k4 = f(&(&x + &k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    y
}

fn rms(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len() as f64).sqrt()
}

fn paper_inverse(system: &LinearSiso) -> InverseTrajectory {
    let dynamics = InternalDynamics::new(system).unwrap();
    stable_inverse(&dynamics, &SmoothRamp::paper002(), -20.0, 24.0, 0.002).unwrap()
}

#[test]
fn the_inverse_is_a_bounded_solution_of_eq_3_4_that_pre_actuates() {
    let system = paper_system();
    let inv = paper_inverse(&system);
    let dt = inv.dt_s;
    let scale = inv.states.iter().map(|x| x.amax()).fold(0.0, f64::max);
    assert!(scale.is_finite() && scale < 1e3, "{scale}");
    let mut worst: f64 = 0.0;
    for k in 1..inv.len() - 1 {
        // C x_d = y_d, and ẋ_d = A x_d + B u_ff (central differences).
        assert!((inv.states[k][0] - inv.output[k]).abs() < 1e-9 * scale);
        let x_dot = (&inv.states[k + 1] - &inv.states[k - 1]) / (2.0 * dt);
        let model = system.a() * &inv.states[k] + system.b() * inv.inputs[k];
        worst = worst.max((x_dot - model).amax());
    }
    // The ramp's third derivative jumps at its ends, which central
    // differences see as O(dt) there; elsewhere the residual is O(dt²).
    assert!(worst < 1e-2 * scale, "residual {worst} of {scale}");
    // Right-half-plane zeros: the input moves before the reference does (at
    // 1 s), and it has settled at both ends of the window.
    let peak = inv.inputs.iter().fold(0.0f64, |m, u| m.max(u.abs()));
    let before = (0..inv.index_at(1.0))
        .map(|k| inv.inputs[k].abs())
        .fold(0.0f64, f64::max);
    assert!(before > 0.05 * peak, "pre-actuation {before} of {peak}");
    assert!(
        inv.inputs[0].abs() < 1e-3 * peak,
        "{} of {peak}",
        inv.inputs[0]
    );
    // At rest after the ramp: u = y/G(0), G(0) = −CA⁻¹B.
    let dc_gain = -(system.c() * system.a().clone().try_inverse().unwrap() * system.b())[0];
    let last = inv.inputs[inv.len() - 1];
    assert!(
        (last - 10.0 / dc_gain).abs() < 1e-3 * peak,
        "{last} vs {}",
        10.0 / dc_gain
    );
}

#[test]
fn feedforward_with_feedback_tracks_where_feedback_alone_lags() {
    // The thesis's Figs 3.3 and 3.6 on its own model.
    let system = paper_system();
    let k = paper_gain(&system);
    let inv = paper_inverse(&system);
    let n = inv.len();
    let dt = inv.dt_s;
    let gain_row = k.row(0).into_owned();
    let with_ff = simulate(&system, inv.states[0].clone(), n, dt, |i, x| {
        inv.inputs[i] - (&gain_row * (x - &inv.states[i]))[0]
    });
    // Feedback alone, the authors' way: u = −Kx + y_d / G_cl(0).
    let closed = system.with_feedback(&k).unwrap();
    let dc_gain = -(system.c() * closed.a().clone().try_inverse().unwrap() * system.b())[0];
    let alone = simulate(&system, DVector::zeros(7), n, dt, |i, x| {
        inv.output[i] / dc_gain - (&gain_row * x)[0]
    });
    let ff_error = rms(&with_ff, &inv.output);
    let fb_error = rms(&alone, &inv.output);
    eprintln!("RMS ff+fb {ff_error}, fb {fb_error}");
    assert!(ff_error < 0.01, "feedforward + feedback RMS {ff_error}");
    assert!(
        fb_error > 20.0 * ff_error,
        "feedback alone RMS {fb_error} vs {ff_error}"
    );
}

#[test]
fn a_non_minimum_phase_textbook_system() {
    // G(s) = (1 − s)/((s + 1)(s + 2)) in controllable form: A = [0 1; −2 −3],
    // B = [0; 1], C = [1, −1]. Relative degree 1, one zero at +1.
    let system = LinearSiso::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[1.0, -1.0]),
    )
    .unwrap();
    assert_eq!(system.relative_degree().unwrap(), 1);
    let dynamics = InternalDynamics::new(&system).unwrap();
    assert_zeros(&dynamics, &[(1.0, 0.0)], 1e-12);
    let ramp = SmoothRamp {
        start_s: 0.0,
        duration_s: 1.0,
        from: 0.0,
        to: 1.0,
    };
    let inv = stable_inverse(&dynamics, &ramp, -10.0, 12.0, 0.001).unwrap();
    // The unstable zero at +1 makes the input anticipate by ~e^{t}: at −1 s
    // it is still about e⁻¹ of its value at 0.
    let at = |t: f64| inv.inputs[inv.index_at(t)];
    let ratio = at(-1.0) / at(0.0);
    assert!((ratio - (-1f64).exp()).abs() < 0.01, "{ratio}");
    // At rest at the end: u = y/G(0) = 2.
    assert!((at(12.0) - 2.0).abs() < 1e-6, "{}", at(12.0));
}

#[test]
fn bad_input_is_a_typed_error() {
    let eye = |n| DMatrix::<f64>::identity(n, n);
    assert!(matches!(
        LinearSiso::new(eye(2), DMatrix::zeros(3, 1), DMatrix::zeros(1, 2)),
        Err(InversionError::Shape { .. })
    ));
    let mut a = eye(2);
    a[(0, 1)] = f64::NAN;
    assert!(matches!(
        LinearSiso::new(a, DMatrix::zeros(2, 1), DMatrix::zeros(1, 2)),
        Err(InversionError::NonFinite { what: "A" })
    ));
    // The input drives x₁, the output reads x₂, nothing couples them.
    let decoupled = LinearSiso::new(
        -eye(2),
        DMatrix::from_row_slice(2, 1, &[1.0, 0.0]),
        DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
    )
    .unwrap();
    assert_eq!(
        decoupled.relative_degree(),
        Err(InversionError::NoRelativeDegree)
    );
    // G(s) = s/((s + 1)(s + 2)): a zero at the origin has no split.
    let differentiator = LinearSiso::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -2.0, -3.0]),
        DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
        DMatrix::from_row_slice(1, 2, &[0.0, 1.0]),
    )
    .unwrap();
    let dynamics = InternalDynamics::new(&differentiator).unwrap();
    let ramp = SmoothRamp::paper002();
    assert_eq!(
        stable_inverse(&dynamics, &ramp, 0.0, 5.0, 0.01),
        Err(InversionError::ZeroOnImaginaryAxis)
    );
    // A triple integrator needs ÿ's derivative, which the ramp does not give.
    let triple = LinearSiso::new(
        DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]),
        DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 1.0]),
        DMatrix::from_row_slice(1, 3, &[1.0, 0.0, 0.0]),
    )
    .unwrap();
    let dynamics = InternalDynamics::new(&triple).unwrap();
    assert_eq!(
        stable_inverse(&dynamics, &ramp, 0.0, 5.0, 0.01),
        Err(InversionError::ReferenceOrder {
            available: 2,
            needed: 3
        })
    );
    let paper = InternalDynamics::new(&paper_system()).unwrap();
    for (start, end, dt) in [(0.0, 5.0, 0.0), (5.0, 0.0, 0.01), (0.0, 1e9, 1e-6)] {
        assert!(matches!(
            stable_inverse(&paper, &ramp, start, end, dt),
            Err(InversionError::Grid { .. })
        ));
    }
    assert!(matches!(
        stable_inverse(&paper, &ramp, 0.0, f64::NAN, 0.01),
        Err(InversionError::NonFinite { .. })
    ));
    assert!(matches!(
        paper_system().with_feedback(&DMatrix::zeros(1, 6)),
        Err(InversionError::Shape { .. })
    ));
    let mut y = [0.0; 3];
    ramp.derivatives(2.0, &mut y);
    assert!(
        (y[0] - 5.0).abs() < 1e-12,
        "the ramp is half way at its middle: {y:?}"
    );
}
