//! The degree-2 polynomial library, in pysindy's term order.

/// The constant, every variable, and every product of two variables
/// (`combinations_with_replacement` order), over `vars` variables; or, without
/// interactions (pysindy's `include_interaction=False`, which paper 002's
/// authors used), the constant, the variables and their squares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PolynomialLibrary {
    vars: usize,
    interactions: bool,
}

impl PolynomialLibrary {
    /// The full degree-2 library over `vars` variables (states then inputs).
    pub fn new(vars: usize) -> Self {
        PolynomialLibrary {
            vars,
            interactions: true,
        }
    }

    /// The library with or without the cross products.
    pub fn with_interactions(vars: usize, interactions: bool) -> Self {
        PolynomialLibrary { vars, interactions }
    }

    /// Whether the cross products are in.
    pub fn interactions(&self) -> bool {
        self.interactions
    }

    /// Terms: 1 + n + n(n + 1)/2 with interactions, 1 + 2n without.
    pub fn len(&self) -> usize {
        if self.interactions {
            1 + self.vars + self.vars * (self.vars + 1) / 2
        } else {
            1 + 2 * self.vars
        }
    }

    /// Whether the library is empty (never: it has the constant).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The full library's term names for variables `names`: `1`, `a`, …,
    /// `a^2`, `a b`, ….
    pub fn names(names: &[&str]) -> Vec<String> {
        Self::new(names.len()).term_names(names)
    }

    /// This library's term names for variables `names` (one per variable).
    pub fn term_names(&self, names: &[&str]) -> Vec<String> {
        let mut out = vec!["1".to_string()];
        out.extend(names.iter().map(|n| n.to_string()));
        for i in 0..names.len() {
            for j in i..names.len() {
                if i == j {
                    out.push(format!("{}^2", names[i]));
                } else if self.interactions {
                    out.push(format!("{} {}", names[i], names[j]));
                }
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
                if i == j || self.interactions {
                    out[k] = var(i) * var(j);
                    k += 1;
                }
            }
        }
    }
}
