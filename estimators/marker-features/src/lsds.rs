//! One row of LSDS's slip-detection columns from our features.

use gentlegrip_core::MarkerFeatures;

/// The 13 features of an LSDS slip-detection row (without `c` and `time`), in
/// the file's column order: vx, vy, V_net, ent, delta_entropy, div, delta_div,
/// curl, delta_curl, theta, delta_theta, area, delta_area. Velocities in
/// pixels/s as LSDS; `ent` and `theta` are ours, not LSDS's quantities (see
/// the crate docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LsdsRow(pub [f64; 13]);

impl LsdsRow {
    /// Column names, in order.
    pub const COLUMNS: [&'static str; 13] = gentlegrip_datasets::lsds::FEATURES;

    /// The row of `f`, with velocities converted at `pixels_per_m` (image x
    /// right, y down: the pad's y, up, is negated).
    pub fn from_features(f: &MarkerFeatures, pixels_per_m: f64) -> Self {
        let (vx, vy) = (
            f.velocity_m_per_s.x * pixels_per_m,
            -f.velocity_m_per_s.y * pixels_per_m,
        );
        LsdsRow([
            vx,
            vy,
            vx.hypot(vy),
            f.entropy_bits,
            f.entropy_change_bits,
            f.divergence,
            f.divergence_rate_per_s,
            f.curl,
            f.curl_rate_per_s,
            f.rotation_rad,
            f.rotation_rate_rad_per_s,
            f.contact_fraction,
            f.contact_fraction_rate_per_s,
        ])
    }
}
