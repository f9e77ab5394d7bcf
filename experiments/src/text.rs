//! Small pieces of the reports' text shared by every table.

/// A mean ± sd pair as text with `digits` decimals, or "–" when the mean is not a
/// number (no trial gave a value): the one way every table prints one.
pub fn pm(v: (f64, f64), digits: usize) -> String {
    if v.0.is_finite() {
        format!("{:.*}±{:.*}", digits, v.0, digits, v.1)
    } else {
        "–".to_string()
    }
}
