//! # gentlegrip-inversion
//!
//! Stable inversion (Devasia, Chen & Paden, IEEE TAC 41(7), 1996) of a
//! single-input single-output linear system ẋ = Ax + Bu, y = Cx: given a
//! desired output y_d(t), find a bounded state trajectory x_d(t) and input
//! u_ff(t) with ẋ_d = Ax_d + Bu_ff and Cx_d = y_d. Paper 002 (§3.4) uses it
//! as the feedforward of its slip controller, because its identified model
//! (eq 3.4) has zeros in the right half plane, so the causal inverse is
//! unstable.
//!
//! **Steps**, with the thesis's equation numbers:
//! 1. [`LinearSiso::relative_degree`]: the first r with CA^{r−1}B ≠ 0 (2 for
//!    eq 3.4).
//! 2. [`InternalDynamics`] (eqs 3.7–3.10): the coordinates z = T x with
//!    T = [C; CA; …; CA^{r−1}; T_b] split x into the output and its
//!    derivatives, ζ, and n − r internal states η. From
//!    y^{(r)} = A_y x + B_y u with A_y = CA^r and B_y = CA^{r−1}B, the input
//!    that makes y follow y_d is u = B_y⁻¹(y_d^{(r)} − A_y x), and along it
//!    η̇ = A_inv η + B_inv Y_d, u = C_inv η + D_inv Y_d, with
//!    Y_d = [y_d, ẏ_d, …, y_d^{(r)}] and the four matrices of eq 3.10. The
//!    eigenvalues of A_inv are the system's transmission zeros, whichever
//!    T_b is chosen.
//! 3. [`stable_inverse`] (eq 3.11): A_inv is split into its stable and
//!    unstable invariant subspaces by the spectral projectors
//!    P_s = (I − sign A_inv)/2 and P_u = (I + sign A_inv)/2 (the matrix sign
//!    function of `gentlegrip-lqr`, instead of the thesis's hand-ordered
//!    eigenvectors, so complex pairs need no bookkeeping). The stable part is
//!    integrated forward from its equilibrium at the start, the unstable part
//!    backward from its equilibrium at the end (RK4 on the sample grid,
//!    re-projected every step so rounding cannot feed the other subspace).
//! 4. The inverse input: u_ff = C_inv η + D_inv Y_d, and the desired state
//!    x_d = T⁻¹[ζ_d; η]. Eq 3.12 is garbled in the extraction; this is the
//!    input it stands for, derived from eq 3.10. The thesis evaluates it with
//!    eq 3.3's quadratic terms added along the desired states; this crate
//!    inverts the linear model, whose inverse is exact for it.
//!
//! The pre-actuation this buys is the price of right-half-plane zeros: u_ff
//! starts before y_d moves, by a few time constants of the unstable zeros.
//!
//! **Where it fails**, each a typed [`InversionError`]: the output does not
//! depend on the input at any derivative (no relative degree); a zero on or
//! within rounding of the imaginary axis (no split, so no bounded inverse); a
//! reference that does not give the r derivatives needed; shapes that do not
//! fit; a T_b that leaves T singular.
//!
//! Everything here runs offline, before the control loop: it allocates. The
//! controller reads the sampled trajectory.

mod internal;
mod inverse;
mod reference;
mod system;

pub use internal::InternalDynamics;
pub use inverse::{InverseTrajectory, stable_inverse};
pub use reference::{Reference, SmoothRamp};
pub use system::LinearSiso;

/// Why a system cannot be inverted, or an input was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InversionError {
    /// Matrices or vectors whose sizes do not fit together.
    #[error("{what}")]
    Shape {
        /// What is wrong.
        what: String,
    },
    /// A matrix entry or parameter that is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which matrix or parameter.
        what: &'static str,
    },
    /// CA^{k}B = 0 for every k < n: the input never reaches the output.
    #[error(
        "the output does not depend on the input (CA^k B = 0 for every k < n): no relative degree"
    )]
    NoRelativeDegree,
    /// The chosen T_b leaves T = [C; …; CA^{r−1}; T_b] singular.
    #[error("T = [C; CA; …; T_b] is singular: T_b must complete the output rows to a basis")]
    SingularTransform,
    /// A transmission zero on (or too near) the imaginary axis: the internal
    /// dynamics have no stable/unstable split, so no bounded inverse exists.
    #[error("a zero lies on or near the imaginary axis: no bounded stable inverse")]
    ZeroOnImaginaryAxis,
    /// The reference gives fewer derivatives than the relative degree needs.
    #[error("the reference gives derivatives up to order {available}, the inverse needs {needed}")]
    ReferenceOrder {
        /// Derivatives the reference provides.
        available: usize,
        /// The relative degree.
        needed: usize,
    },
    /// A time grid that is empty, reversed or too fine.
    #[error("time grid: {what}")]
    Grid {
        /// What is wrong.
        what: String,
    },
}
