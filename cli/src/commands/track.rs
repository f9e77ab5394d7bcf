//! `gentlegrip track gelsight`: the marker tracker and the marker features on
//! recorded GelSight frames (a folder of PNGs), written as LSDS-style CSV.

use anyhow::{Context, Result};
use gentlegrip_experiments::gelsight_frames::{self, CameraSample};
use gentlegrip_experiments::outputs;
use gentlegrip_gelsight::camera::PngFolder;
use gentlegrip_marker_features::{LsdsRow, MarkerFeaturesParams};
use std::fmt::Write as _;
use std::path::Path;

/// Most frames read from a folder.
pub const MAX_FRAMES: usize = 1_000_000;

/// Track every frame in `frames` (the first shows the untouched gel), write
/// the features to `out` and return the summary to print.
pub fn track(frames: &Path, rate_hz: f64, gel_width_m: f64, out: &Path) -> Result<String> {
    if !(gel_width_m.is_finite() && gel_width_m > 0.0) {
        anyhow::bail!("--gel-width-m {gel_width_m} is not a positive width");
    }
    outputs::ready_file(out)?;
    let mut camera = PngFolder::open(frames, rate_hz)?;
    let n = camera.len();
    let samples = gelsight_frames::camera_features(
        &mut camera,
        gel_width_m,
        &MarkerFeaturesParams::default(),
        MAX_FRAMES,
    )
    .with_context(|| format!("tracking the frames of {}", frames.display()))?;
    let pixels_per_m = camera.image_spec_width() as f64 / gel_width_m;
    std::fs::write(out, csv(&samples, pixels_per_m))
        .with_context(|| format!("writing {}", out.display()))?;
    let mut s = String::new();
    let tracked: usize = samples.iter().map(|x| x.track.tracked).sum();
    let markers = samples.first().map_or(0, |x| x.track.tracked);
    let fastest = samples
        .iter()
        .map(|x| x.features.net_velocity_m_per_s * pixels_per_m)
        .fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "{n} frames from {}: {markers} markers in the reference, {:.1} tracked per frame on average",
        frames.display(),
        tracked as f64 / samples.len().max(1) as f64
    );
    let _ = writeln!(s, "  fastest mean marker motion  {fastest:.2} px/s");
    let _ = writeln!(s, "  features (LSDS columns)     {}", out.display());
    Ok(s)
}

fn csv(samples: &[CameraSample], pixels_per_m: f64) -> String {
    let mut s = format!(
        "c,time,{},tracked,lost,merged\n",
        LsdsRow::COLUMNS.join(",")
    );
    for x in samples {
        let row = LsdsRow::from_features(&x.features, pixels_per_m);
        let values: Vec<String> = row.0.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            x.frame.sequence,
            x.features.frame_interval_s,
            values.join(","),
            x.track.tracked,
            x.track.lost,
            x.track.merged
        );
    }
    s
}
