//! `gentlegrip lqr`: the LQR gain of a slip-dynamics model (paper 002 §3.3),
//! its open- and closed-loop poles and its zeros.

use anyhow::{Context, Result, bail};
use gentlegrip_inversion::{InternalDynamics, LinearSiso};
use gentlegrip_sindy::{SindyModel, paper002};
use nalgebra::{Complex, DMatrix};
use std::fmt::Write as _;
use std::path::Path;

/// The thesis's printed gain for eq 3.4 (§3.3).
pub const THESIS_K: [f64; 7] = [901.33, 506.56, 344.62, -1059.2, -189.45, -828.16, -224.57];

/// A linear model for the regulator: A, B, the output row C and state names.
#[derive(Debug, Clone)]
pub struct LinearModel {
    /// What the model is, for the report.
    pub label: String,
    /// State names.
    pub states: Vec<String>,
    /// A (n × n).
    pub a: DMatrix<f64>,
    /// B (n × 1).
    pub b: DMatrix<f64>,
    /// C (1 × n): the output is the first state.
    pub c: DMatrix<f64>,
}

/// `paper` (eq 3.4 as printed), `paper-eq-3-3` (eq 3.3's linear part) or a
/// SINDy model file (JSON, one input; linearised at the origin). The output
/// is the first state (the slip estimate s).
pub fn model(name: &str) -> Result<LinearModel> {
    let (label, states, a, b) = match name {
        "paper" => {
            let (a, b) = paper002::eq_3_4();
            (
                "paper 002 eq 3.4 (A and B as printed)".to_string(),
                names(),
                a,
                b,
            )
        }
        "paper-eq-3-3" => {
            let (a, b) = paper002::eq_3_3().linear_part();
            (
                "the linear part of paper 002 eq 3.3".to_string(),
                names(),
                a,
                b,
            )
        }
        path => {
            let path = Path::new(path);
            let text = std::fs::read_to_string(path).with_context(|| {
                format!(
                    "--model {}: not `paper`, `paper-eq-3-3` or a readable SINDy model file",
                    path.display()
                )
            })?;
            let model = SindyModel::from_json(&text)
                .with_context(|| format!("{}: not a usable SINDy model", path.display()))?;
            if model.inputs.len() != 1 {
                bail!(
                    "{}: {} inputs: the regulator needs one",
                    path.display(),
                    model.inputs.len()
                );
            }
            let (a, b) = model.linear_part();
            (
                format!("{}, linearised at the origin", path.display()),
                model.states.clone(),
                a,
                b,
            )
        }
    };
    let n = a.nrows();
    let mut c = DMatrix::zeros(1, n);
    c[(0, 0)] = 1.0;
    Ok(LinearModel {
        label,
        states,
        a,
        b,
        c,
    })
}

fn names() -> Vec<String> {
    paper002::STATES.iter().map(|s| s.to_string()).collect()
}

/// Q from `--q`: one value (Q = qI) or one per state (diagonal).
pub fn weight_q(values: &[f64], n: usize) -> Result<DMatrix<f64>> {
    if values.iter().any(|v| !v.is_finite() || *v < 0.0) {
        bail!("--q {values:?}: weights must be finite and ≥ 0");
    }
    match values.len() {
        1 => Ok(DMatrix::identity(n, n) * values[0]),
        k if k == n => Ok(DMatrix::from_diagonal(
            &nalgebra::DVector::from_column_slice(values),
        )),
        k => bail!("--q has {k} values: give one (Q = qI) or {n}, one per state"),
    }
}

/// The report: K, the poles before and after, the zeros.
pub fn report(model: &LinearModel, q: &DMatrix<f64>, r: f64) -> Result<String> {
    if !(r.is_finite() && r > 0.0) {
        bail!("--r {r}: must be positive");
    }
    let rm = DMatrix::from_element(1, 1, r);
    let k = gentlegrip_lqr::lqr(&model.a, &model.b, q, &rm)
        .with_context(|| format!("LQR on {}", model.label))?;
    let system = LinearSiso::new(model.a.clone(), model.b.clone(), model.c.clone())?;
    let closed = system.with_feedback(&k)?;
    let mut s = String::new();
    let _ = writeln!(s, "model      {}", model.label);
    let diag: Vec<String> = q.diagonal().iter().map(|v| format!("{v}")).collect();
    let _ = writeln!(s, "weights    Q = diag({}), R = {r}", diag.join(", "));
    let _ = writeln!(s, "K (u = −Kx)");
    for (name, v) in model.states.iter().zip(k.iter()) {
        let _ = writeln!(s, "  {name:<6} {v:>12.4}");
    }
    if model.label.starts_with("paper 002 eq 3.4") {
        let printed: Vec<String> = THESIS_K.iter().map(|v| format!("{v}")).collect();
        let _ = writeln!(
            s,
            "  thesis: [{}], printed for Q = I, R = 1; the authors' script uses R = 0.01",
            printed.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "open-loop poles    {}",
        complex_list(
            &model
                .a
                .complex_eigenvalues()
                .iter()
                .copied()
                .collect::<Vec<_>>()
        )
    );
    let _ = writeln!(
        s,
        "closed-loop poles  {}",
        complex_list(
            &closed
                .a()
                .complex_eigenvalues()
                .iter()
                .copied()
                .collect::<Vec<_>>()
        )
    );
    match InternalDynamics::new(&system) {
        Ok(dynamics) => {
            let _ = writeln!(
                s,
                "zeros              {} (relative degree {}; feedback leaves them in place)",
                complex_list(&dynamics.zeros()),
                dynamics.relative_degree()
            );
        }
        Err(e) => {
            let _ = writeln!(s, "zeros              none computed: {e}");
        }
    }
    Ok(s)
}

/// Values sorted by real part, pairs as `a ± bi`.
fn complex_list(values: &[Complex<f64>]) -> String {
    let mut v: Vec<Complex<f64>> = values.to_vec();
    v.sort_by(|x, y| x.re.total_cmp(&y.re).then(y.im.total_cmp(&x.im)));
    let mut out = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let z = v[i];
        if z.im.abs() > 1e-9 * z.norm().max(1.0) {
            out.push(format!("{:.4} ± {:.4}i", z.re, z.im.abs()));
            // Skip the conjugate.
            i += if i + 1 < v.len() && (v[i + 1].re - z.re).abs() < 1e-9 * z.norm().max(1.0) {
                2
            } else {
                1
            };
        } else {
            out.push(format!("{:.4}", z.re));
            i += 1;
        }
    }
    out.join(", ")
}
