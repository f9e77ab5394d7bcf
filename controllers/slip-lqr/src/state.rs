//! Paper 002's state (eq 3.2) from one finger's estimates.

use gentlegrip_core::{MarkerFeatures, SlipSeverity};

/// The state's names, in order (eq 3.2).
pub const STATE_NAMES: [&str; 7] = ["s", "d", "dd", "c", "dc", "a", "da"];

/// X = [s, d, ḋ, c, ċ, a, ȧ] for one finger: s the slip velocity from the
/// severity estimator (0 while it has none), d and c the divergence and curl
/// of the marker field with their rates, a the contact fraction and its rate.
/// Real-time safe.
pub fn slip_state(features: &MarkerFeatures, severity: &SlipSeverity) -> [f64; 7] {
    let s = if severity.valid {
        severity.velocity
    } else {
        0.0
    };
    [
        s,
        features.divergence,
        features.divergence_rate_per_s,
        features.curl,
        features.curl_rate_per_s,
        features.contact_fraction,
        features.contact_fraction_rate_per_s,
    ]
}
