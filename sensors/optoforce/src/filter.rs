//! The 15 Hz low-pass stage of paper 001 (§IV: "sampled at 333 Hz and then processed
//! by a 15 Hz low-pass filter"). The paper names neither the filter type nor its
//! order; ours is a **second-order Butterworth** (maximally flat pass band, −3 dB at
//! the cut-off, −40 dB/decade beyond), discretised with the bilinear transform and
//! frequency pre-warping so the cut-off lands exactly at `cutoff_hz`. One biquad per
//! axis, direct form II transposed. Real-time safe: no allocation.

use nalgebra::Vector3;

/// A second-order Butterworth low-pass section for one signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Butterworth2 {
    b: [f64; 3],
    a: [f64; 2],
    z: [f64; 2],
    primed: bool,
}

impl Butterworth2 {
    /// A low-pass at `cutoff_hz` for samples at `sample_rate_hz`. Returns `None` unless
    /// 0 < cutoff < sample_rate / 2 (the Nyquist limit) and both are finite.
    pub fn new(cutoff_hz: f64, sample_rate_hz: f64) -> Option<Self> {
        if !(cutoff_hz.is_finite() && sample_rate_hz.is_finite())
            || cutoff_hz <= 0.0
            || cutoff_hz >= 0.5 * sample_rate_hz
        {
            return None;
        }
        // Pre-warped analogue cut-off, then the bilinear transform of
        // H(s) = ω² / (s² + √2 ω s + ω²).
        let k = (std::f64::consts::PI * cutoff_hz / sample_rate_hz).tan();
        let q = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + q * k + k * k);
        let b0 = k * k * norm;
        Some(Butterworth2 {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - q * k + k * k) * norm],
            z: [0.0; 2],
            primed: false,
        })
    }

    /// Filter one sample. The first sample primes the state to steady state at its
    /// value, so a sensor that starts under load does not ring from zero.
    pub fn step(&mut self, x: f64) -> f64 {
        if !self.primed {
            // Steady state for a constant input x: y = x (unit DC gain).
            self.z[0] = x * (1.0 - self.b[0]);
            self.z[1] = x * (self.b[2] - self.a[1]);
            self.primed = true;
        }
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// Forget the state (the next sample primes it again).
    pub fn reset(&mut self) {
        self.z = [0.0; 2];
        self.primed = false;
    }

    /// Gain |H| at `f_hz` for samples at `sample_rate_hz`.
    pub fn gain_at(&self, f_hz: f64, sample_rate_hz: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f_hz / sample_rate_hz;
        let (c1, s1) = (w.cos(), -w.sin());
        let (c2, s2) = ((2.0 * w).cos(), -(2.0 * w).sin());
        let num = (
            self.b[0] + self.b[1] * c1 + self.b[2] * c2,
            self.b[1] * s1 + self.b[2] * s2,
        );
        let den = (
            1.0 + self.a[0] * c1 + self.a[1] * c2,
            self.a[0] * s1 + self.a[1] * s2,
        );
        (num.0.hypot(num.1)) / (den.0.hypot(den.1))
    }
}

/// Three [`Butterworth2`] sections, one per force axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LowPass3 {
    axes: [Butterworth2; 3],
}

impl LowPass3 {
    /// See [`Butterworth2::new`].
    pub fn new(cutoff_hz: f64, sample_rate_hz: f64) -> Option<Self> {
        Butterworth2::new(cutoff_hz, sample_rate_hz).map(|f| LowPass3 { axes: [f; 3] })
    }

    /// Filter one 3-axis sample.
    pub fn step(&mut self, x: Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            self.axes[0].step(x.x),
            self.axes[1].step(x.y),
            self.axes[2].step(x.z),
        )
    }

    /// Forget the state.
    pub fn reset(&mut self) {
        self.axes.iter_mut().for_each(Butterworth2::reset);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_off_is_minus_3_db_and_dc_passes() {
        let f = Butterworth2::new(15.0, 333.0).expect("valid");
        assert!((f.gain_at(0.0, 333.0) - 1.0).abs() < 1e-12);
        assert!((f.gain_at(15.0, 333.0) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9);
        // Second order: about −40 dB/decade well above the cut-off (bilinear: more near Nyquist).
        assert!(
            f.gain_at(150.0, 333.0) < 0.012,
            "{}",
            f.gain_at(150.0, 333.0)
        );
    }

    #[test]
    fn a_step_settles_without_overshoot_beyond_butterworths_4_percent() {
        let mut f = Butterworth2::new(15.0, 333.0).expect("valid");
        f.step(0.0);
        let ys: Vec<f64> = (0..200).map(|_| f.step(1.0)).collect();
        let peak = ys.iter().cloned().fold(f64::MIN, f64::max);
        assert!(peak < 1.05 && peak > 1.0, "{peak}");
        assert!((ys[199] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_first_sample_primes_to_steady_state() {
        let mut f = Butterworth2::new(15.0, 333.0).expect("valid");
        for _ in 0..5 {
            assert!((f.step(2.5) - 2.5).abs() < 1e-12);
        }
    }

    #[test]
    fn invalid_cut_offs_are_refused() {
        assert!(Butterworth2::new(0.0, 333.0).is_none());
        assert!(Butterworth2::new(200.0, 333.0).is_none());
        assert!(Butterworth2::new(f64::NAN, 333.0).is_none());
    }
}
