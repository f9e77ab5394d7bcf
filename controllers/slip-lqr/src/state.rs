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

/// The level states measured from an operating point: d, c, a (s and the
/// rates are zero in a still grasp, so they are not offset).
pub const LEVEL_STATES: [usize; 3] = [1, 3, 5];

/// `x` with its levels ([`LEVEL_STATES`]) measured from `origin`'s. Real-time safe.
pub fn from_origin(mut x: [f64; 7], origin: &[f64; 7]) -> [f64; 7] {
    for k in LEVEL_STATES {
        x[k] -= origin[k];
    }
    x
}
