//! `gentlegrip calibrate magnetic`: fit paper 000's per-taxel cubic calibration.

use anyhow::{Context, Result};
use gentlegrip_core::read_capped::{DATA_FILE_MAX_BYTES, read_text};
use gentlegrip_experiments::csv_rows::{self, display};
use gentlegrip_magnetic::{MagneticModel, TAXELS, calibration_session};
use gentlegrip_polynomial_calibration::{Calibration, Sample, fit, read_session_csv};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Where the calibration samples come from.
pub enum Source<'a> {
    /// A recorded session CSV (`taxel,bx_ut,by_ut,bz_ut,fx_n,fy_n,fz_n`).
    File(&'a Path),
    /// The simulator's calibration rig: `presses` presses per taxel up to `max_normal_n`.
    Simulated {
        /// Presses per taxel.
        presses: usize,
        /// Largest normal force, N.
        max_normal_n: f64,
        /// Seed of the session.
        seed: u64,
    },
}

/// Samples from a session file or the simulated rig.
pub fn samples(source: &Source<'_>) -> Result<(Vec<Sample>, String)> {
    Ok(match source {
        Source::File(path) => {
            let origin = path.display().to_string();
            let text = read_text(path, DATA_FILE_MAX_BYTES)
                .with_context(|| format!("cannot read {origin}"))?;
            (read_session_csv(&text, &origin)?, origin)
        }
        Source::Simulated {
            presses,
            max_normal_n,
            seed,
        } => {
            let session =
                calibration_session(&MagneticModel::default(), *seed, *presses, *max_normal_n)
                    .context("--presses / --max-normal-n")?;
            let samples = session
                .into_iter()
                .map(|s| Sample {
                    taxel: s.taxel,
                    field_ut: s.field_ut,
                    force_n: s.force_n,
                })
                .collect();
            (samples, format!("<simulated session, seed {seed}>"))
        }
    })
}

/// A row of a session CSV: one press of one taxel, field µT and force N.
#[derive(Serialize)]
struct SessionCsvRow {
    taxel: usize,
    #[serde(serialize_with = "display")]
    bx_ut: f64,
    #[serde(serialize_with = "display")]
    by_ut: f64,
    #[serde(serialize_with = "display")]
    bz_ut: f64,
    #[serde(serialize_with = "display")]
    fx_n: f64,
    #[serde(serialize_with = "display")]
    fy_n: f64,
    #[serde(serialize_with = "display")]
    fz_n: f64,
}

/// Write samples as a session CSV.
pub fn write_session(path: &Path, samples: &[Sample]) -> Result<()> {
    let rows = samples.iter().map(|x| SessionCsvRow {
        taxel: x.taxel,
        bx_ut: x.field_ut[0],
        by_ut: x.field_ut[1],
        bz_ut: x.field_ut[2],
        fx_n: x.force_n[0],
        fy_n: x.force_n[1],
        fz_n: x.force_n[2],
    });
    Ok(csv_rows::write_file(path, rows)?)
}

/// Fit and report; the report lists per-axis RMSE and R² on the test split.
pub fn run(samples: &[Sample], origin: &str, split_seed: u64) -> Result<(Calibration, String)> {
    let cal = fit(samples, TAXELS, split_seed, origin)?;
    let mut r = String::new();
    let _ = writeln!(
        r,
        "calibrated {} taxel(s) from {origin}: {} train / {} test samples (seeded 80/20 split, seed {split_seed})",
        cal.taxels.len(),
        cal.train_samples,
        cal.test_samples
    );
    for (axis, name) in ["Fx", "Fy", "Fz"].iter().enumerate() {
        let _ = writeln!(
            r,
            "  {name}: RMSE {:.4} N, R² {:.4}",
            cal.test.rmse_n[axis], cal.test.r2[axis]
        );
    }
    Ok((cal, r))
}
