//! The degree-2 polynomial library, in pysindy's term order.

/// The constant, every variable, and every product of two variables
/// (`combinations_with_replacement` order), over `vars` variables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PolynomialLibrary {
    vars: usize,
}

impl PolynomialLibrary {
    /// The library over `vars` variables (states then inputs).
    pub fn new(vars: usize) -> Self {
        PolynomialLibrary { vars }
    }

    /// Terms: 1 + n + n(n + 1)/2.
    pub fn len(&self) -> usize {
        1 + self.vars + self.vars * (self.vars + 1) / 2
    }

    /// Whether the library is empty (never: it has the constant).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The terms' names for variables `names`: `1`, `a`, …, `a^2`, `a b`, ….
    pub fn names(names: &[&str]) -> Vec<String> {
        let mut out = vec!["1".to_string()];
        out.extend(names.iter().map(|n| n.to_string()));
        for i in 0..names.len() {
            for j in i..names.len() {
                out.push(if i == j {
                    format!("{}^2", names[i])
                } else {
                    format!("{} {}", names[i], names[j])
                });
            }
        }
        out
    }

    /// The terms at `z` into `out` ([`Self::len`] values). Allocation-free.
    pub fn evaluate(&self, z: &[f64], out: &mut [f64]) {
        self.evaluate_with(|i| z[i], out);
    }

    /// The terms with variable `i` read from `var(i)` (states and inputs kept
    /// apart by the caller) into `out`. Allocation-free.
    pub fn evaluate_with(&self, var: impl Fn(usize) -> f64, out: &mut [f64]) {
        out[0] = 1.0;
        for i in 0..self.vars {
            out[1 + i] = var(i);
        }
        let mut k = 1 + self.vars;
        for i in 0..self.vars {
            for j in i..self.vars {
                out[k] = var(i) * var(j);
                k += 1;
            }
        }
    }
}
