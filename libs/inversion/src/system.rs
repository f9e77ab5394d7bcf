//! The single-input single-output linear system and its relative degree.

use crate::InversionError;
use nalgebra::{DMatrix, DVector, RowDVector};

/// ẋ = Ax + Bu, y = Cx, with n states, one input and one output.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSiso {
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: RowDVector<f64>,
}

/// CA^{k}B counts as zero at or below this fraction of ‖C‖‖A‖^k‖B‖
/// (Frobenius norms), so the test does not depend on the model's time unit.
const MARKOV_TOLERANCE: f64 = 1e-10;

impl LinearSiso {
    /// The system from A (n × n), B (n × 1) and C (1 × n), all finite.
    pub fn new(a: DMatrix<f64>, b: DMatrix<f64>, c: DMatrix<f64>) -> Result<Self, InversionError> {
        let n = a.nrows();
        if n == 0 || a.ncols() != n || b.shape() != (n, 1) || c.shape() != (1, n) {
            return Err(InversionError::Shape {
                what: format!(
                    "A {:?}, B {:?}, C {:?}: need n × n, n × 1 and 1 × n with n ≥ 1",
                    a.shape(),
                    b.shape(),
                    c.shape()
                ),
            });
        }
        for (m, what) in [(&a, "A"), (&b, "B"), (&c, "C")] {
            if !m.iter().all(|v| v.is_finite()) {
                return Err(InversionError::NonFinite { what });
            }
        }
        Ok(LinearSiso {
            b: b.column(0).into_owned(),
            c: c.row(0).into_owned(),
            a,
        })
    }

    /// Number of states n.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// A.
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// B, as a column.
    pub fn b(&self) -> &DVector<f64> {
        &self.b
    }

    /// C, as a row.
    pub fn c(&self) -> &RowDVector<f64> {
        &self.c
    }

    /// The same system under state feedback u = −Kx + v: A − BK, B, C.
    /// Feedback moves the poles and leaves the zeros where they are.
    pub fn with_feedback(&self, k: &DMatrix<f64>) -> Result<Self, InversionError> {
        let n = self.order();
        if k.shape() != (1, n) {
            return Err(InversionError::Shape {
                what: format!("K {:?}: need 1 × {n}", k.shape()),
            });
        }
        let b = DMatrix::from_column_slice(n, 1, self.b.as_slice());
        let c = DMatrix::from_row_slice(1, n, self.c.as_slice());
        LinearSiso::new(&self.a - &b * k, b, c)
    }

    /// The relative degree r: the first k in 1..=n with CA^{k−1}B ≠ 0, i.e.
    /// how many times y must be differentiated before u appears.
    pub fn relative_degree(&self) -> Result<usize, InversionError> {
        let scale = self.c.norm() * self.b.norm();
        let a_norm = self.a.norm();
        let mut row = self.c.clone();
        for k in 1..=self.order() {
            let markov = (&row * &self.b)[0];
            if markov.abs() > MARKOV_TOLERANCE * scale * a_norm.powi(k as i32 - 1) {
                return Ok(k);
            }
            row = &row * &self.a;
        }
        Err(InversionError::NoRelativeDegree)
    }
}
