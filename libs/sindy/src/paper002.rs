//! Paper 002's identified slip dynamics (§3.2), as printed.
//!
//! The state is X = [s, d, dd, c, dc, a, da]: slip estimate, divergence and
//! its rate, curl and its rate, contact area and its rate. The input u is
//! the gripper finger's position change.
//!
//! - [`eq_3_3`] is the nonlinear model, with the quadratic terms s², d², c²,
//!   dc² and a². "dc^2" is read as (dc)², the square of the state dc, like its
//!   neighbours.
//! - [`eq_3_4`] is the linear part the thesis writes out as A and B.
//!
//! The two disagree in three coefficients, and eq 3.4 is the one that gives the
//! thesis's open-loop poles (test):
//!
//! | entry | eq 3.3 | eq 3.4 |
//! |---|---|---|
//! | ṡ on da | 0.492 | 0.452 |
//! | dd' on s | 10.199 | 10.183 |
//! | da' on dd | 0.164 | 0.134 |

use crate::{PolynomialLibrary, SindyModel};
use nalgebra::DMatrix;

/// The state names, in order.
pub const STATES: [&str; 7] = ["s", "d", "dd", "c", "dc", "a", "da"];
/// The input's name.
pub const INPUT: &str = "u";

/// The open-loop poles the thesis reports for eq 3.4 (§3.3), (re, im).
pub const OPEN_LOOP_POLES: [(f64, f64); 7] = [
    (-1.3864, 2.5428),
    (-1.3864, -2.5428),
    (0.73078, 0.0),
    (1.4533, 1.5853),
    (1.4533, -1.5853),
    (0.44521, 2.3142),
    (0.44521, -2.3142),
];

/// Eq 3.3, the nonlinear model.
pub fn eq_3_3() -> SindyModel {
    let names: Vec<&str> = STATES.iter().copied().chain([INPUT]).collect();
    let terms = PolynomialLibrary::names(&names);
    let mut xi = DMatrix::zeros(STATES.len(), terms.len());
    let col = |t: &str| terms.iter().position(|x| x == t).unwrap_or(0);
    let rows: [&[(&str, f64)]; 7] = [
        &[
            ("s", -0.454),
            ("d", -1.897),
            ("dd", -0.236),
            ("c", 7.477),
            ("dc", 0.825),
            ("a", 2.793),
            ("da", 0.492),
            ("s^2", 0.147),
            ("d^2", 1.154),
            ("c^2", -31.430),
            ("dc^2", 1.582),
            ("a^2", -2.634),
        ],
        &[("dd", 1.0)],
        &[
            ("s", 10.199),
            ("d", 17.524),
            ("dd", 0.549),
            ("c", -53.334),
            ("dc", 0.391),
            ("a", -23.795),
            ("da", 0.561),
            ("u", -0.257),
            ("s^2", -2.301),
            ("d^2", -10.863),
            ("c^2", 191.650),
            ("dc^2", 0.356),
            ("a^2", 7.019),
        ],
        &[("dc", 1.0)],
        &[
            ("s", 0.944),
            ("d", 2.451),
            ("c", -11.155),
            ("dc", 0.735),
            ("a", -2.424),
            ("s^2", -0.224),
            ("d^2", -1.311),
            ("c^2", 24.932),
            ("dc^2", 0.186),
            ("a^2", 0.795),
        ],
        &[("da", 1.0)],
        &[
            ("s", 9.376),
            ("d", 17.169),
            ("dd", 0.164),
            ("c", -49.205),
            ("dc", -0.056),
            ("a", -19.844),
            ("da", 0.925),
            ("u", -0.456),
            ("s^2", -2.302),
            ("d^2", -9.271),
            ("c^2", 202.462),
            ("dc^2", -0.383),
        ],
    ];
    for (i, row) in rows.iter().enumerate() {
        for &(t, v) in row.iter() {
            xi[(i, col(t))] = v;
        }
    }
    SindyModel {
        states: STATES.iter().map(|s| s.to_string()).collect(),
        inputs: vec![INPUT.to_string()],
        terms,
        coefficients: xi,
        interactions: true,
    }
}

/// Eq 3.4's A (7 × 7) and B (7 × 1), as printed.
pub fn eq_3_4() -> (DMatrix<f64>, DMatrix<f64>) {
    let a = DMatrix::from_row_slice(
        7,
        7,
        &[
            -0.4540, -1.8970, -0.2360, 7.4770, 0.8250, 2.7930, 0.4520, //
            0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, //
            10.1830, 17.5240, 0.5490, -53.3340, 0.3910, -23.7950, 0.5610, //
            0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, //
            0.9440, 2.4510, 0.0, -11.1550, 0.7350, -2.4240, 0.0, //
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, //
            9.3760, 17.1690, 0.1340, -49.2050, -0.0560, -19.8440, 0.9250,
        ],
    );
    let b = DMatrix::from_row_slice(7, 1, &[0.0, 0.0, -0.2570, 0.0, 0.0, 0.0, -0.4560]);
    (a, b)
}
