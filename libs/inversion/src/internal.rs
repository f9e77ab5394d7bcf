//! The normal form's internal dynamics (thesis eqs 3.7–3.10).

use crate::{InversionError, LinearSiso};
use nalgebra::{Complex, DMatrix, DVector, RowDVector};

/// The internal dynamics of a [`LinearSiso`] along an output it is made to
/// follow exactly:
///
/// - η̇ = A_inv η + B_inv Y_d,
/// - u = C_inv η + D_inv Y_d,
/// - x = T⁻¹[ζ; η],
///
/// where ζ = [y, ẏ, …, y^{(r−1)}] and Y_d = [y_d, …, y_d^{(r)}] (r + 1
/// values).
#[derive(Debug, Clone, PartialEq)]
pub struct InternalDynamics {
    relative_degree: usize,
    t: DMatrix<f64>,
    t_inv_left: DMatrix<f64>,
    t_inv_right: DMatrix<f64>,
    a_inv: DMatrix<f64>,
    b_inv: DMatrix<f64>,
    c_inv: RowDVector<f64>,
    d_inv: RowDVector<f64>,
}

/// A completion row is kept when it raises the smallest singular value of the
/// rows so far above this (the rows are unit vectors or normalised).
const RANK_TOLERANCE: f64 = 1e-8;

impl InternalDynamics {
    /// The internal dynamics with T_b chosen here: unit rows e_j, first j
    /// first, each kept if it is independent of the rows above it.
    pub fn new(system: &LinearSiso) -> Result<Self, InversionError> {
        let n = system.order();
        let r = system.relative_degree()?;
        let top = output_rows(system, r);
        let mut rows: Vec<RowDVector<f64>> = (0..r)
            .map(|i| {
                let row = top.row(i).into_owned();
                let norm = row.norm();
                row / norm
            })
            .collect();
        let mut t_b = DMatrix::zeros(n - r, n);
        let mut kept = 0;
        for j in 0..n {
            if kept == n - r {
                break;
            }
            let mut e = RowDVector::zeros(n);
            e[j] = 1.0;
            rows.push(e.clone());
            if smallest_singular_value(&rows) > RANK_TOLERANCE {
                t_b.row_mut(kept).copy_from(&e);
                kept += 1;
            } else {
                rows.pop();
            }
        }
        Self::with_completion(system, t_b)
    }

    /// The internal dynamics with a given T_b ((n − r) × n), e.g. the
    /// thesis's rows e₂, e₃, e₄, e₅, e₇ of eq 3.9.
    pub fn with_completion(system: &LinearSiso, t_b: DMatrix<f64>) -> Result<Self, InversionError> {
        let n = system.order();
        let r = system.relative_degree()?;
        if t_b.shape() != (n - r, n) {
            return Err(InversionError::Shape {
                what: format!("T_b {:?}: need {} × {n} (n − r rows)", t_b.shape(), n - r),
            });
        }
        if !t_b.iter().all(|v| v.is_finite()) {
            return Err(InversionError::NonFinite { what: "T_b" });
        }
        let a = system.a();
        let b = system.b();
        let top = output_rows(system, r);
        let mut t = DMatrix::zeros(n, n);
        t.view_mut((0, 0), (r, n)).copy_from(&top);
        t.view_mut((r, 0), (n - r, n)).copy_from(&t_b);
        let scale = t.norm();
        let t_inv = t
            .clone()
            .try_inverse()
            .filter(|inv| inv.norm() * scale < 1e12)
            .ok_or(InversionError::SingularTransform)?;
        let t_inv_left = t_inv.columns(0, r).into_owned();
        let t_inv_right = t_inv.columns(r, n - r).into_owned();
        // y^{(r)} = A_y x + B_y u.
        let a_y = top.row(r - 1) * a;
        let b_y = (top.row(r - 1) * b)[0];
        // Along u = (y^{(r)} − A_y x)/B_y: ẋ = M x + (B/B_y) y^{(r)}.
        let m = a - b * &a_y / b_y;
        let b_over = b / b_y;
        let a_inv = &t_b * &m * &t_inv_right;
        let mut b_inv = DMatrix::zeros(n - r, r + 1);
        b_inv
            .view_mut((0, 0), (n - r, r))
            .copy_from(&(&t_b * &m * &t_inv_left));
        b_inv.column_mut(r).copy_from(&(&t_b * &b_over));
        let c_inv = -(&a_y * &t_inv_right) / b_y;
        let mut d_inv = RowDVector::zeros(r + 1);
        d_inv
            .columns_mut(0, r)
            .copy_from(&(-(&a_y * &t_inv_left) / b_y));
        d_inv[r] = 1.0 / b_y;
        Ok(InternalDynamics {
            relative_degree: r,
            t,
            t_inv_left,
            t_inv_right,
            a_inv,
            b_inv,
            c_inv,
            d_inv,
        })
    }

    /// The relative degree r.
    pub fn relative_degree(&self) -> usize {
        self.relative_degree
    }

    /// T = [C; CA; …; CA^{r−1}; T_b] (eq 3.8).
    pub fn transform(&self) -> &DMatrix<f64> {
        &self.t
    }

    /// A_inv ((n − r) × (n − r)).
    pub fn a_inv(&self) -> &DMatrix<f64> {
        &self.a_inv
    }

    /// B_inv ((n − r) × (r + 1)).
    pub fn b_inv(&self) -> &DMatrix<f64> {
        &self.b_inv
    }

    /// C_inv (1 × (n − r)).
    pub fn c_inv(&self) -> &RowDVector<f64> {
        &self.c_inv
    }

    /// D_inv (1 × (r + 1)).
    pub fn d_inv(&self) -> &RowDVector<f64> {
        &self.d_inv
    }

    /// The transmission zeros: A_inv's eigenvalues (n − r of them).
    pub fn zeros(&self) -> Vec<Complex<f64>> {
        if self.a_inv.is_empty() {
            return Vec::new();
        }
        self.a_inv.complex_eigenvalues().iter().copied().collect()
    }

    /// The state x = T⁻¹[ζ; η] for output derivatives ζ (the first r of
    /// `y_derivatives`, which holds r + 1) and internal state η (n − r).
    /// Crate-private: [`crate::stable_inverse`] sizes both.
    pub(crate) fn state(&self, y_derivatives: &[f64], eta: &DVector<f64>) -> DVector<f64> {
        let r = self.relative_degree;
        let zeta = DVector::from_iterator(r, y_derivatives.iter().copied().take(r));
        &self.t_inv_left * zeta + &self.t_inv_right * eta
    }

    /// The input u = C_inv η + D_inv Y_d (Y_d: r + 1 values, η: n − r).
    /// Crate-private: [`crate::stable_inverse`] sizes both.
    pub(crate) fn input(&self, y_derivatives: &DVector<f64>, eta: &DVector<f64>) -> f64 {
        (&self.c_inv * eta)[0] + (&self.d_inv * y_derivatives)[0]
    }
}

/// [C; CA; …; CA^{r−1}] (r × n).
fn output_rows(system: &LinearSiso, r: usize) -> DMatrix<f64> {
    let n = system.order();
    let mut out = DMatrix::zeros(r, n);
    let mut row = system.c().clone();
    for i in 0..r {
        out.row_mut(i).copy_from(&row);
        row = &row * system.a();
    }
    out
}

/// The smallest singular value of the stacked rows.
fn smallest_singular_value(rows: &[RowDVector<f64>]) -> f64 {
    let m = DMatrix::from_rows(rows);
    m.singular_values().min()
}
