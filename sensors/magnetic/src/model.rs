use gentlegrip_core::registry::ParamSpec;
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Taxels per fingertip (2×2).
pub const TAXELS: usize = 4;

/// The force-to-field map of one fingertip. All defaults are assumptions of
/// plausible magnitude (paper 000 gives no transduction constants).
///
/// For taxel k with dome force f = (fx, fy, fz) in newtons:
/// - normal response saturates: s = fz / (1 + fz / `saturation_force_n`);
/// - through the silicone skin (in use, not during calibration) the dome also sees a
///   shear f_y − `skin_coupling` · f_z — the normal/shear coupling paper 000 §II-A notes.
///   The sign follows the paper's account (§II-D, §III-B): the coupled reading moves
///   with the load the object hangs on the pad (−y in gentlegrip's pad frame), so
///   squeezing alone makes Δf_y/Δf_z small and positive, not a slip;
/// - B = B_rest,k + (`shear_gain_ut_per_n` · fx, `shear_gain_ut_per_n` · fy,
///   −`normal_gain_ut_per_n` · s) + `cross_gain_ut_per_n2` · (fx·s, fy·s, fx² + fy²)
///   (a weak nonlinear mixing, so a cubic fit is needed and not exact);
/// - the silicone relaxes slowly: on unloading a share `relaxation_fraction` of the
///   force removed lingers and decays with time constant `relaxation_s` (a standard
///   linear solid's slow branch); loading is immediate;
/// - each axis gets Gaussian noise `noise_ut` and is quantised to `lsb_ut`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MagneticModel {
    /// Sample rate, Hz (default 100 Hz, paper 000 §III).
    pub rate_hz: f64,
    /// Taxel pitch of the 2×2 grid, m (default 6 mm).
    pub taxel_pitch_m: f64,
    /// Spread of a contact's load over the taxels (Gaussian σ), m (default 4 mm).
    pub load_spread_m: f64,
    /// Field change per newton of normal force, µT/N (default 250).
    pub normal_gain_ut_per_n: f64,
    /// Field change per newton of shear force, µT/N (default 150).
    pub shear_gain_ut_per_n: f64,
    /// Weak quadratic mixing of shear and normal, µT/N² (default 8).
    pub cross_gain_ut_per_n2: f64,
    /// Normal force at which the dome's response halves its slope, N (default 6 N).
    pub saturation_force_n: f64,
    /// Shear the skin adds per newton of normal force (default 0.12).
    pub skin_coupling: f64,
    /// Silicone relaxation time constant on unloading, s (default 0.6 s).
    pub relaxation_s: f64,
    /// Share of a removed load that lingers while the silicone relaxes (default 0.15).
    pub relaxation_fraction: f64,
    /// Noise per axis, µT (default 1.0 µT).
    pub noise_ut: f64,
    /// Quantisation step, µT (default 0.161 µT, an MLX90393 XY LSB at gain 7).
    pub lsb_ut: f64,
    /// Rest field of the magnets along z, µT (default −4000 µT; each taxel is offset a little).
    pub rest_field_ut: f64,
}

impl Default for MagneticModel {
    fn default() -> Self {
        MagneticModel {
            rate_hz: 100.0,
            taxel_pitch_m: 0.006,
            load_spread_m: 0.004,
            normal_gain_ut_per_n: 250.0,
            shear_gain_ut_per_n: 150.0,
            cross_gain_ut_per_n2: 8.0,
            saturation_force_n: 6.0,
            skin_coupling: 0.12,
            relaxation_s: 0.6,
            relaxation_fraction: 0.15,
            noise_ut: 1.0,
            lsb_ut: 0.161,
            rest_field_ut: -4000.0,
        }
    }
}

/// A taxel's memory for the silicone's relaxation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TaxelState {
    /// The slowly relaxing envelope of the applied force, N.
    pub envelope_n: Vector3<f64>,
    /// Force the dome sees, N.
    pub dome_force_n: Vector3<f64>,
}

impl MagneticModel {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float("rate_hz", "Hz", 100.0, 1.0, 1000.0, "sample rate"),
        ParamSpec::float("taxel_pitch_m", "m", 0.006, 1e-4, 0.05, "2×2 grid pitch"),
        ParamSpec::float(
            "load_spread_m",
            "m",
            0.004,
            1e-4,
            0.05,
            "spread of a contact over the taxels",
        ),
        ParamSpec::float(
            "normal_gain_ut_per_n",
            "µT/N",
            250.0,
            1.0,
            1e5,
            "normal field gain",
        ),
        ParamSpec::float(
            "shear_gain_ut_per_n",
            "µT/N",
            150.0,
            1.0,
            1e5,
            "shear field gain",
        ),
        ParamSpec::float(
            "cross_gain_ut_per_n2",
            "µT/N²",
            8.0,
            0.0,
            1e4,
            "quadratic shear-normal mixing",
        ),
        ParamSpec::float(
            "saturation_force_n",
            "N",
            6.0,
            0.1,
            1000.0,
            "normal response half-slope force",
        ),
        ParamSpec::float(
            "skin_coupling",
            "1",
            0.12,
            0.0,
            1.0,
            "shear added by the skin per unit normal force",
        ),
        ParamSpec::float(
            "relaxation_s",
            "s",
            0.6,
            0.0,
            60.0,
            "silicone relaxation on unloading",
        ),
        ParamSpec::float(
            "relaxation_fraction",
            "1",
            0.15,
            0.0,
            1.0,
            "share of a removed load that lingers",
        ),
        ParamSpec::float("noise_ut", "µT", 1.0, 0.0, 1000.0, "noise per axis"),
        ParamSpec::float("lsb_ut", "µT", 0.161, 0.0, 100.0, "quantisation step"),
        ParamSpec::float(
            "rest_field_ut",
            "µT",
            -4000.0,
            -50_000.0,
            50_000.0,
            "rest field along z",
        ),
    ];

    /// Position of taxel `k` on the pad, m (row-major 2×2 grid, centred).
    pub fn taxel_position_m(&self, k: usize) -> Vector2<f64> {
        let h = 0.5 * self.taxel_pitch_m;
        let x = if k.is_multiple_of(2) { -h } else { h };
        let y = if k < 2 { h } else { -h };
        Vector2::new(x, y)
    }

    /// Share of a contact centred at `location_m` carried by each taxel (sums to 1).
    pub fn load_shares(&self, location_m: Vector2<f64>) -> [f64; TAXELS] {
        let mut w = [0.0; TAXELS];
        let s2 = 2.0 * self.load_spread_m * self.load_spread_m;
        for (k, wk) in w.iter_mut().enumerate() {
            *wk = (-(self.taxel_position_m(k) - location_m).norm_squared() / s2).exp();
        }
        let total: f64 = w.iter().sum();
        w.map(|x| x / total)
    }

    /// Rest field of taxel `k`: the magnets differ a little (a fixed per-taxel offset).
    pub fn rest_field_ut(&self, k: usize) -> Vector3<f64> {
        let offsets = [
            (12.0, -8.0, 35.0),
            (-6.0, 10.0, -20.0),
            (4.0, 5.0, 15.0),
            (-9.0, -3.0, -30.0),
        ];
        let (x, y, z) = offsets[k % TAXELS];
        Vector3::new(x, y, self.rest_field_ut + z)
    }

    /// The field of taxel `k` (before noise and quantisation) for the force its dome sees.
    pub fn field_ut(&self, k: usize, dome_force_n: Vector3<f64>) -> Vector3<f64> {
        let f = dome_force_n;
        let fz = f.z.max(0.0);
        let s = fz / (1.0 + fz / self.saturation_force_n);
        let c = self.cross_gain_ut_per_n2;
        self.rest_field_ut(k)
            + Vector3::new(
                self.shear_gain_ut_per_n * f.x + c * f.x * s,
                self.shear_gain_ut_per_n * f.y + c * f.y * s,
                -self.normal_gain_ut_per_n * s + c * (f.x * f.x + f.y * f.y),
            )
    }

    /// The force a dome sees in use, through the silicone skin: the applied force plus
    /// the skin's normal-to-shear coupling, with relaxation on unloading over `dt_s`.
    pub fn through_skin(
        &self,
        state: &mut TaxelState,
        applied_n: Vector3<f64>,
        dt_s: f64,
    ) -> Vector3<f64> {
        let coupled = Vector3::new(
            applied_n.x,
            applied_n.y - self.skin_coupling * applied_n.z.max(0.0),
            applied_n.z,
        );
        let alpha = if self.relaxation_s > 0.0 {
            1.0 - (-dt_s / self.relaxation_s).exp()
        } else {
            1.0
        };
        for i in 0..3 {
            let env = &mut state.envelope_n[i];
            // The envelope follows loading at once and relaxes slowly on unloading.
            if coupled[i].abs() >= env.abs() || coupled[i].signum() != env.signum() {
                *env = coupled[i];
            } else {
                *env += (coupled[i] - *env) * alpha;
            }
            state.dome_force_n[i] = coupled[i] + self.relaxation_fraction * (*env - coupled[i]);
        }
        state.dome_force_n
    }

    /// Quantise a field to the sensor's step.
    pub fn quantise(&self, b: Vector3<f64>) -> Vector3<f64> {
        if self.lsb_ut > 0.0 {
            b.map(|x| (x / self.lsb_ut).round() * self.lsb_ut)
        } else {
            b
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_sum_to_one_and_favour_the_nearest_taxel() {
        let m = MagneticModel::default();
        let w = m.load_shares(m.taxel_position_m(2));
        assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(w[2] > w[0] && w[2] > w[1] && w[2] > w[3]);
        let c = m.load_shares(Vector2::zeros());
        assert!(c.iter().all(|x| (x - 0.25).abs() < 1e-12));
    }

    #[test]
    fn normal_response_is_monotone_and_saturating() {
        let m = MagneticModel::default();
        let b = |fz: f64| m.field_ut(0, Vector3::new(0.0, 0.0, fz)).z;
        assert!(
            b(1.0) < b(0.0) && b(2.0) < b(1.0),
            "field magnitude grows with load"
        );
        let slope_low = b(0.0) - b(0.5);
        let slope_high = b(8.0) - b(8.5);
        assert!(slope_high < 0.6 * slope_low, "saturates");
    }

    #[test]
    fn the_skin_couples_normal_into_shear() {
        let m = MagneticModel::default();
        let mut s = TaxelState::default();
        let seen = m.through_skin(&mut s, Vector3::new(0.0, 0.0, 2.0), 0.01);
        // Pressing reads as load along −y (the direction an object pulls the pad).
        assert!((seen.y + 0.24).abs() < 1e-12, "{}", seen.y);
    }

    #[test]
    fn unloading_relaxes_slowly() {
        let m = MagneticModel::default();
        let mut s = TaxelState::default();
        m.through_skin(&mut s, Vector3::new(0.0, 0.0, 3.0), 0.01);
        let after = m.through_skin(&mut s, Vector3::zeros(), 0.01);
        // 15 % of the removed 3 N lingers, less one step of decay.
        assert!(
            (after.z - 0.15 * 3.0).abs() < 0.01,
            "right after release: {}",
            after.z
        );
        for _ in 0..600 {
            m.through_skin(&mut s, Vector3::zeros(), 0.01);
        }
        assert!(
            s.dome_force_n.z < 0.001,
            "relaxed after 6 s (10 time constants)"
        );
    }
}
