//! Paper 002's LQR (§3.3): eq 3.4 with Q = I gives SciPy's gains for R = 1
//! and R = 0.01, and R = 0.01 (the authors' script) gives the thesis's gain
//! and closed-loop poles; a textbook case and bad input.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_lqr::{LqrError, care, care_residual, lqr, matrix_sign};
use gentlegrip_sindy::paper002;
use nalgebra::DMatrix;

/// The thesis's gain for eq 3.4 (MATLAB's `lqr`, printed as for Q = I₇, R = 1).
const THESIS_K: [f64; 7] = [901.33, 506.56, 344.62, -1059.2, -189.45, -828.16, -224.57];
/// Its closed-loop poles, (re, im).
const THESIS_POLES: [(f64, f64); 7] = [
    (-3.699, 2.3894),
    (-3.699, -2.3894),
    (-1.6276, 0.3548),
    (-1.6276, -0.3548),
    (-0.74503, 0.0),
    (-0.34157, 2.6507),
    (-0.34157, -2.6507),
];

/// SciPy's `solve_continuous_are` for eq 3.4, Q = I, R = 1 (`scripts/lqr_reference.py`).
const SCIPY_K_R1: [f64; 7] = [
    406.3129644441,
    192.4333876558,
    156.2948895802,
    -298.6979247262,
    -72.779584321,
    -358.0479192851,
    -108.2326790736,
];

/// The same for R = 0.01, the authors' script's weight.
const SCIPY_K_R001: [f64; 7] = [
    901.3288699878,
    506.5555544042,
    344.62176993,
    -1059.1954694843,
    -189.4491905837,
    -828.1592435771,
    -224.5704265209,
];

fn nearest_poles_match(m: &DMatrix<f64>, want: &[(f64, f64)], tol: f64) {
    let mut poles: Vec<(f64, f64)> = m
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    for w in want {
        let (i, d) = poles
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p.0 - w.0).hypot(p.1 - w.1)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!(d < tol, "pole {w:?}: nearest at distance {d}");
        poles.remove(i);
    }
}

#[test]
fn eq_3_4_with_q_i_and_r_1_gives_scipys_gain_not_the_theses() {
    let (a, b) = paper002::eq_3_4();
    let (q, r) = (DMatrix::identity(7, 7), DMatrix::identity(1, 1));
    let p = care(&a, &b, &q, &r).unwrap();
    let residual = care_residual(&a, &b, &q, &r, &p);
    assert!(residual < 1e-8 * p.norm(), "{residual}");
    let k = lqr(&a, &b, &q, &r).unwrap();
    for (got, want) in k.iter().zip(SCIPY_K_R1) {
        assert!((got - want).abs() <= 1e-7 * want.abs(), "{got} vs {want}");
    }
    // The closed loop is stable; it is not the thesis's gain.
    assert!(
        (&a - &b * &k)
            .complex_eigenvalues()
            .iter()
            .all(|z| z.re < 0.0)
    );
    assert!((k[(0, 0)] - THESIS_K[0]).abs() > 100.0);
    // The thesis's own K on eq 3.4 gives the closed-loop poles it reports, so
    // A and B are as printed: its Q or R differed from the stated I and 1.
    let thesis_k = DMatrix::from_row_slice(1, 7, &THESIS_K);
    nearest_poles_match(&(&a - &b * thesis_k), &THESIS_POLES, 2e-2);
}

#[test]
fn r_of_one_hundredth_as_in_the_authors_script_gives_the_theses_gain_and_poles() {
    let (a, b) = paper002::eq_3_4();
    let k = lqr(
        &a,
        &b,
        &DMatrix::identity(7, 7),
        &DMatrix::from_element(1, 1, 0.01),
    )
    .unwrap();
    for (got, want) in k.iter().zip(SCIPY_K_R001) {
        assert!(
            (got - want).abs() <= 1e-7 * want.abs(),
            "{got} vs SciPy {want}"
        );
    }
    // The thesis prints five significant digits.
    for (got, want) in k.iter().zip(THESIS_K) {
        assert!(
            (got - want).abs() <= 1e-4 * want.abs(),
            "{got} vs thesis {want}"
        );
    }
    nearest_poles_match(&(&a - &b * &k), &THESIS_POLES, 2e-3);
}

#[test]
fn the_sign_function_splits_stable_from_unstable_and_refuses_the_axis() {
    // diag(−2, 3) in a skewed basis: sign = V diag(−1, 1) V⁻¹.
    let v = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
    let v_inv = v.clone().try_inverse().unwrap();
    let m = &v * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-2.0, 3.0])) * &v_inv;
    let s = matrix_sign(m).unwrap();
    let want = &v * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![-1.0, 1.0])) * &v_inv;
    assert!((&s - &want).norm() < 1e-12, "{s}");
    // A rotation's eigenvalues ±i lie on the axis.
    let rot = DMatrix::from_row_slice(2, 2, &[0.0, -1.0, 1.0, 0.0]);
    assert!(matches!(matrix_sign(rot), Err(LqrError::NoSolution)));
    assert!(matches!(
        matrix_sign(DMatrix::zeros(2, 3)),
        Err(LqrError::Shape { .. })
    ));
}

#[test]
fn a_double_integrator_has_the_closed_form_gain() {
    // ẍ = u, Q = I, R = 1: K = [1, √3].
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let k = lqr(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1)).unwrap();
    assert!(
        (k[(0, 0)] - 1.0).abs() < 1e-10 && (k[(0, 1)] - 3f64.sqrt()).abs() < 1e-10,
        "{k}"
    );
}

#[test]
fn bad_input_is_a_typed_error() {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    let q = DMatrix::identity(2, 2);
    assert!(matches!(
        lqr(&a, &b, &q, &DMatrix::zeros(1, 1)),
        Err(LqrError::SingularR)
    ));
    assert!(matches!(
        lqr(&a, &b, &DMatrix::identity(3, 3), &DMatrix::identity(1, 1)),
        Err(LqrError::Shape { .. })
    ));
    // An unstable mode the input cannot reach: no stabilising solution.
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
    assert!(lqr(&a, &b, &q, &DMatrix::identity(1, 1)).is_err());
}
