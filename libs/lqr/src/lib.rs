//! # gentlegrip-lqr
//!
//! The continuous-time linear-quadratic regulator. For ẋ = Ax + Bu and the cost
//! ∫ xᵀQx + uᵀRu dt, the optimal feedback is u = −Kx with K = R⁻¹BᵀP, where P
//! is the stabilising solution of the continuous algebraic Riccati equation
//! (CARE) AᵀP + PA − PBR⁻¹BᵀP + Q = 0. This is what MATLAB's `lqr` returns;
//! paper 002 (§3.3) uses it with Q = I (and R = 0.01: see the finding below).
//!
//! **Method: the matrix sign function** (Roberts 1980; Byers 1987). The
//! Hamiltonian H = [A, −BR⁻¹Bᵀ; −Q, −Aᵀ] has no eigenvalue on the imaginary
//! axis when (A, B) is stabilisable and (A, Q^{1/2}) detectable. Its sign
//! W = sign(H) comes from Newton's iteration Z ← (cZ + Z⁻¹/c)/2 with
//! determinant scaling c = |det Z|^{−1/2n}. P then solves the overdetermined
//! system [W₁₂; W₂₂ + I]·P = −[W₁₁ + I; W₂₁] by least squares. nalgebra has
//! no Riccati solver and no ordered Schur form, which the other classical
//! method, Laub's, needs.
//!
//! Tests: the gain equals SciPy's `solve_continuous_are` for paper 002's eq 3.4
//! with Q = I and R = 1 or R = 0.01 (`scripts/lqr_reference.py`), and a double
//! integrator's closed form.
//!
//! **Finding: the thesis's R is 0.01, not 1.** The thesis prints
//! K = [901.33, 506.56, 344.62, −1059.2, −189.45, −828.16, −224.57] as MATLAB's
//! `lqr` with Q = I and R = 1. For eq 3.4's printed A and B, R = 1 gives
//! K = [406.31, 192.43, 156.29, −298.70, −72.78, −358.05, −108.23] (SciPy and
//! this crate agree). The authors' published script (`main.mlx` in
//! github.com/macs-lab/ivslip-gripper-control, step 2) sets `R = 0.01`, and
//! with it both SciPy and this crate give the thesis's K to its printed digits
//! and its closed-loop poles (tests).
//!
//! **Where it fails.** A pair (A, B) that cannot stabilise an unstable mode, or
//! a Q that leaves one unobserved, puts Hamiltonian eigenvalues on the
//! imaginary axis; [`matrix_sign`] then has no answer and [`care`] returns
//! [`LqrError::NoSolution`]. Badly scaled problems (a condition number of H
//! near 1/ε) lose digits in the Newton inverses; the residual
//! [`care_residual`] says how much.

use nalgebra::DMatrix;

/// Why no stabilising solution was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LqrError {
    /// Matrices whose sizes do not fit together.
    #[error("{what}")]
    Shape {
        /// What is wrong.
        what: String,
    },
    /// R is not invertible (it must be positive definite).
    #[error("R is singular: it must be positive definite")]
    SingularR,
    /// The sign iteration met a singular matrix or did not converge: the
    /// Hamiltonian has eigenvalues on (or too near) the imaginary axis, so the
    /// system is not stabilisable or not detectable.
    #[error("no stabilising Riccati solution: the system is not stabilisable and detectable")]
    NoSolution,
}

/// Newton steps of the sign iteration at most.
const MAX_STEPS: usize = 100;

/// The matrix sign function of a square matrix `m` by Newton's iteration
/// Z ← (cZ + Z⁻¹/c)/2 with determinant scaling c = |det Z|^{−1/n}.
///
/// sign(M) has the eigenvectors of M with each eigenvalue replaced by the sign
/// of its real part, so (I − sign M)/2 and (I + sign M)/2 project onto the
/// stable and unstable invariant subspaces. An eigenvalue on (or within
/// rounding of) the imaginary axis has no sign: the iteration then meets a
/// singular matrix or does not settle, and the result is
/// [`LqrError::NoSolution`].
pub fn matrix_sign(m: DMatrix<f64>) -> Result<DMatrix<f64>, LqrError> {
    let n = m.nrows();
    if m.ncols() != n || n == 0 {
        return Err(LqrError::Shape {
            what: format!(
                "sign of a {:?} matrix: it must be square and not empty",
                m.shape()
            ),
        });
    }
    let mut z = m;
    let mut settled = false;
    for _ in 0..MAX_STEPS {
        let inv = z.clone().try_inverse().ok_or(LqrError::NoSolution)?;
        let det = z.determinant().abs();
        let c = if det.is_finite() && det > 0.0 {
            det.powf(-1.0 / n as f64)
        } else {
            1.0
        };
        let next = 0.5 * (c * &z + inv / c);
        let change = (&next - &z).norm() / next.norm().max(f64::MIN_POSITIVE);
        z = next;
        if change < 1e-13 {
            settled = true;
            break;
        }
    }
    // Z² = I holds for a sign; a matrix with an eigenvalue near the axis
    // wanders instead of settling.
    let eye = DMatrix::<f64>::identity(n, n);
    if !z.iter().all(|v| v.is_finite()) || (!settled && (&z * &z - &eye).norm() > 1e-6 * n as f64) {
        return Err(LqrError::NoSolution);
    }
    Ok(z)
}

/// The stabilising solution P of AᵀP + PA − PBR⁻¹BᵀP + Q = 0.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LqrError> {
    let n = a.nrows();
    let m = b.ncols();
    if a.ncols() != n || b.nrows() != n || q.shape() != (n, n) || r.shape() != (m, m) {
        return Err(LqrError::Shape {
            what: format!(
                "A {:?}, B {:?}, Q {:?}, R {:?}: need n × n, n × m, n × n, m × m",
                a.shape(),
                b.shape(),
                q.shape(),
                r.shape()
            ),
        });
    }
    let r_inv = r.clone().try_inverse().ok_or(LqrError::SingularR)?;
    let g = b * r_inv * b.transpose();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let z = matrix_sign(h)?;
    let w11 = z.view((0, 0), (n, n));
    let w12 = z.view((0, n), (n, n));
    let w21 = z.view((n, 0), (n, n));
    let w22 = z.view((n, n), (n, n));
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w22 + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-12)
        .map_err(|_| LqrError::NoSolution)?;
    // Symmetrise: P is symmetric in exact arithmetic.
    let p = 0.5 * (&p + p.transpose());
    if !p.iter().all(|v| v.is_finite()) {
        return Err(LqrError::NoSolution);
    }
    // Stabilising: every closed-loop pole of A − BR⁻¹BᵀP in the left half plane
    // (an uncontrollable unstable mode still gives the sign iteration an answer).
    let closed = a - &g * &p;
    if closed
        .complex_eigenvalues()
        .iter()
        .any(|z| z.re.is_nan() || z.re >= 0.0)
    {
        return Err(LqrError::NoSolution);
    }
    Ok(p)
}

/// The LQR gain K = R⁻¹BᵀP (m × n), for u = −Kx.
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LqrError> {
    let p = care(a, b, q, r)?;
    let r_inv = r.clone().try_inverse().ok_or(LqrError::SingularR)?;
    Ok(r_inv * b.transpose() * p)
}

/// The residual ‖AᵀP + PA − PBR⁻¹BᵀP + Q‖ (Frobenius) of a candidate P.
pub fn care_residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let r_inv = r
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::zeros(r.nrows(), r.ncols()));
    (a.transpose() * p + p * a - p * b * r_inv * b.transpose() * p + q).norm()
}
