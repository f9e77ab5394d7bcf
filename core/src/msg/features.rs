use crate::time::Time;
use nalgebra::Vector2;

/// One finger's marker features from an optical tactile sensor (GelSight-style),
/// the quantities paper 002 (*slip-aware-handling-gelsight-vit*, §2–3) classifies
/// slip and estimates slip severity from. Written by a marker-features estimator
/// each tick from the newest camera frame; cleared every tick like the contact
/// estimates.
///
/// Pad frame as in [`crate::TactileFrame`] (x lateral, y along the lift). The
/// divergence and curl are strains (displacement per distance), so they are the
/// same in pixels and in metres. Which LSDS column each field corresponds to, and
/// where the two differ, is in the `gentlegrip-marker-features` crate's docs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MarkerFeatures {
    /// Whether an estimator wrote this entry during the current tick.
    pub valid: bool,
    /// When the camera frame the features come from was taken.
    pub stamp: Time,
    /// Time since the previous camera frame, seconds (0 for the first).
    pub frame_interval_s: f64,
    /// Markers tracked in this frame (lost and merged ones left out).
    pub tracked_markers: usize,
    /// Mean marker velocity over the tracked markers, m/s (LSDS `vx`, `vy`).
    pub velocity_m_per_s: Vector2<f64>,
    /// Magnitude of the mean velocity, m/s (LSDS `V_net`).
    pub net_velocity_m_per_s: f64,
    /// Mean over markers of |∂d_x/∂x + ∂d_y/∂y| of the displacement field, 1 (LSDS `div`).
    pub divergence: f64,
    /// Mean over markers of |∂d_y/∂x − ∂d_x/∂y|, 1 (LSDS `curl`).
    pub curl: f64,
    /// Magnitude of the rotation of the field's affine fit, radians.
    pub rotation_rad: f64,
    /// Fraction of the frame in contact, from the image, in [0, 1] (LSDS `area`).
    pub contact_fraction: f64,
    /// Shannon entropy of the frame's difference from the no-contact reference, bits.
    pub entropy_bits: f64,
    /// Rate of change of `divergence`, 1/s (LSDS `delta_div`).
    pub divergence_rate_per_s: f64,
    /// Rate of change of `curl`, 1/s (LSDS `delta_curl`).
    pub curl_rate_per_s: f64,
    /// Rate of change of `rotation_rad`, rad/s.
    pub rotation_rate_rad_per_s: f64,
    /// Rate of change of `contact_fraction`, 1/s (LSDS `delta_area`).
    pub contact_fraction_rate_per_s: f64,
    /// Change of `entropy_bits` since the previous frame, bits (LSDS
    /// `delta_entropy`, which is not divided by the interval).
    pub entropy_change_bits: f64,
}

impl MarkerFeatures {
    /// The speed of the mean marker motion in m/s, or `None` when not written this tick.
    pub fn net_velocity(&self) -> Option<f64> {
        self.valid.then_some(self.net_velocity_m_per_s)
    }
    /// The mean velocity as a vector, m/s.
    pub fn velocity(&self) -> Vector2<f64> {
        self.velocity_m_per_s
    }
}

/// One finger's slip velocity estimated from recent marker features (paper
/// 002's slip-severity network), written when a new camera frame has come
/// and repeated until the next.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlipSeverity {
    /// Whether an estimator wrote this entry during the current tick.
    pub valid: bool,
    /// When the newest camera frame behind the estimate was taken.
    pub stamp: Time,
    /// Estimated slip velocity in the model's target unit (LSDS: cm/s; the
    /// estimator's docs name it), ≥ 0.
    pub velocity: f64,
    /// The velocity as a grade in [0, 1] against the estimator's full-severity
    /// velocity.
    pub severity: f64,
}
