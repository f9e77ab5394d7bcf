use crate::model::{MagneticModel, TAXELS};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// One calibration sample: a taxel's field reading and the reference force on its dome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CalibrationSample {
    /// Taxel index 0–3.
    pub taxel: usize,
    /// Measured field (noisy, quantised), µT.
    pub field_ut: [f64; 3],
    /// Reference force from the arm's F/T sensor, N.
    pub force_n: [f64; 3],
}

/// Most presses per taxel of a simulated session: 10,000 (the default is 150).
/// That is 400,000 samples (about 22 MB), fitted in seconds; a count like 10^8
/// would ask for hundreds of gigabytes.
pub const MAX_PRESSES: usize = 10_000;

/// Why a simulated calibration session cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SessionError {
    /// The press count is outside 1..=[`MAX_PRESSES`].
    #[error("{0} presses per taxel is outside 1..={MAX_PRESSES}")]
    Presses(usize),
    /// The largest normal force is not a positive finite number of newtons.
    #[error("largest normal force {0} N is not a positive finite number")]
    MaxNormal(f64),
}

/// A calibration session as in paper 000 §II-A: each bare dome (no silicone skin,
/// so no skin coupling or relaxation) is pressed and sheared in random directions
/// while the arm's F/T sensor records the reference force. `presses` presses per
/// taxel, each sampled at 10 points while loading; normal force up to `max_normal_n`,
/// shear up to 0.6 of the normal force. F/T noise 0.02 N per axis. The counts are
/// checked before anything is allocated.
pub fn calibration_session(
    model: &MagneticModel,
    seed: u64,
    presses: usize,
    max_normal_n: f64,
) -> Result<Vec<CalibrationSample>, SessionError> {
    if !(1..=MAX_PRESSES).contains(&presses) {
        return Err(SessionError::Presses(presses));
    }
    if !(max_normal_n.is_finite() && max_normal_n > 0.0) {
        return Err(SessionError::MaxNormal(max_normal_n));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::with_capacity(TAXELS * presses * 10);
    for taxel in 0..TAXELS {
        for _ in 0..presses {
            let peak = max_normal_n * rng.random::<f64>();
            let shear_ratio = 0.6 * rng.random::<f64>();
            let angle = std::f64::consts::TAU * rng.random::<f64>();
            for step in 1..=10 {
                let fz = peak * step as f64 / 10.0;
                let force = Vector3::new(
                    shear_ratio * fz * angle.cos(),
                    shear_ratio * fz * angle.sin(),
                    fz,
                );
                let noise =
                    Vector3::from_fn(|_, _| model.noise_ut * rng.sample::<f64, _>(StandardNormal));
                let field = model.quantise(model.field_ut(taxel, force) + noise);
                let reference =
                    force + Vector3::from_fn(|_, _| 0.02 * rng.sample::<f64, _>(StandardNormal));
                out.push(CalibrationSample {
                    taxel,
                    field_ut: [field.x, field.y, field.z],
                    force_n: [reference.x, reference.y, reference.z],
                });
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sessions_are_reproducible_and_cover_every_taxel() {
        let m = MagneticModel::default();
        let a = calibration_session(&m, 3, 20, 5.0).unwrap();
        let b = calibration_session(&m, 3, 20, 5.0).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.len(), 4 * 20 * 10);
        for k in 0..4 {
            assert!(a.iter().any(|s| s.taxel == k && s.force_n[2] > 1.0));
        }
    }

    #[test]
    fn press_counts_are_bounded_before_any_allocation() {
        let m = MagneticModel::default();
        // 10^8 presses once aborted allocating 224 GB.
        assert_eq!(
            calibration_session(&m, 1, 100_000_000, 5.0),
            Err(SessionError::Presses(100_000_000))
        );
        assert_eq!(
            calibration_session(&m, 1, 0, 5.0),
            Err(SessionError::Presses(0))
        );
        assert!(matches!(
            calibration_session(&m, 1, 10, f64::NAN),
            Err(SessionError::MaxNormal(_))
        ));
    }
}
