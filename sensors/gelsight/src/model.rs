//! The simulated GelSight Mini's parameters, with units, defaults and sources.

use serde::{Deserialize, Serialize};

/// What the sensor puts in the frame's markers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkerSource {
    /// The marker tracker's output on the rendered image (what a real sensor
    /// with a tracker gives, lost and merged markers included).
    Tracked,
    /// The true marker positions (ground truth, for checking features).
    True,
}

gentlegrip_core::params! {
    /// Parameters of the simulated GelSight Mini, [`crate::SimGelSight`] (`sim_gelsight`).
    ///
    /// Frame size, rate and gel size are the GelSight Mini's (GelSight Inc.
    /// product sheet: 18.6 × 14.3 mm sensing area, 25 fps; the 320 × 240 stream
    /// is the downsampled one papers 002 and 003 use). The 7 × 9 marker grid is
    /// the Mini's marker gel; its pitch and marker size are read off its
    /// pictures, not measured. Gel thickness, lighting, vignetting, blur and
    /// noise are our assumptions, chosen to look like the sensor's frames; the
    /// Poisson ratio is silicone's (nearly incompressible).
    pub struct GelSightModel {
        /// Fingers with a sensor, from finger 0 (papers 002 and 003: both jaws).
        pub fingers: usize = 2 => int("1", 1, 5),
        /// Frame rate (GelSight Mini).
        pub rate_hz: f64 = 25.0 => float("Hz", 1.0, 1000.0),
        /// Frame width (the Mini's downsampled stream).
        pub width_px: usize = 320 => int("px", 32, 2048),
        /// Frame height.
        pub height_px: usize = 240 => int("px", 32, 2048),
        /// Width of the gel the frame shows (GelSight Mini: 18.6 mm); pixels are square.
        pub gel_width_m: f64 = 0.0186 => float("m", 1e-3, 0.2),
        /// Rows of markers.
        pub marker_rows: usize = 7 => int("1", 1, 64),
        /// Columns of markers.
        pub marker_cols: usize = 9 => int("1", 1, 64),
        /// Distance between neighbouring markers (read off pictures of the Mini's gel).
        pub marker_pitch_m: f64 = 0.002 => float("m", 1e-4, 0.05),
        /// Gaussian width σ of a marker's dark spot (about 0.4 mm across).
        pub marker_sigma_m: f64 = 1e-4 => float("m", 1e-6, 1e-2),
        /// Fraction of light a marker's centre absorbs.
        pub marker_darkness: f64 = 0.6 => float("1", 0.0, 1.0),
        /// Thickness of the gel layer (our assumption; sets the normal spreading).
        pub gel_thickness_m: f64 = 0.004 => float("m", 1e-4, 0.05),
        /// Poisson ratio of the gel (silicone, nearly incompressible).
        pub gel_poisson_ratio: f64 = 0.49 => float("1", 0.0, 0.5),
        /// Level of a flat, untouched gel before vignetting (our assumption).
        pub flat_level: f64 = 170.0 => float("grey levels", 1.0, 255.0),
        /// Share of the flat level that is ambient light, the rest the three lights.
        pub ambient: f64 = 0.3 => float("1", 0.0, 1.0),
        /// Elevation of the three coloured lights above the gel's plane (our assumption).
        pub light_elevation_deg: f64 = 30.0 => float("deg", 1.0, 89.0),
        /// Darkening at the frame's corners (radial, quadratic; our assumption).
        pub vignetting: f64 = 0.25 => float("1", 0.0, 0.9),
        /// Gaussian blur of the optics, σ (3-tap kernel; 0 turns it off).
        pub blur_sigma_px: f64 = 0.7 => float("px", 0.0, 1.5),
        /// Camera noise per channel, one standard deviation (our assumption).
        pub noise_std: f64 = 2.0 => float("grey levels", 0.0, 50.0),
        /// What the frame's markers carry: `"tracked"` (the tracker on the rendered
        /// image) or `"true"` (the true positions).
        pub markers: MarkerSource = MarkerSource::Tracked => text("tracked"),
        /// Rate of a load cell behind each gel measuring the jaw's normal force
        /// F_load (paper 003: bending-beam load cells at 250 Hz; the shear too
        /// with `load_cell_shear`); 0: none. With
        /// one the sensor samples at this rate, the force in one taxel per
        /// finger, and renders a new image only at the camera's `rate_hz`.
        pub load_cell_rate_hz: f64 = 0.0 => float("Hz", 0.0, 10_000.0),
        /// The load cell's noise, one standard deviation per axis (our assumption).
        pub load_cell_noise_n: f64 = 0.01 => float("N", 0.0, 10.0),
        /// The load cell measures the shear too (a three-axis cell: the taxel
        /// carries f_x, f_y, f_z in the pad frame); off, the normal force only
        /// (paper 003's bending beam). On for pipelines whose slip detector reads
        /// tangential force, such as paper 000's Δf_y/Δf_z (issue 19's hybrid).
        pub load_cell_shear: bool = false => flag,
    }
}

impl GelSightModel {
    /// Whether a load cell sits behind each gel.
    pub fn has_load_cell(&self) -> bool {
        self.load_cell_rate_hz > 0.0
    }

    /// The rate the sensor samples at: the load cell's, else the camera's.
    pub fn sample_rate_hz(&self) -> f64 {
        if self.has_load_cell() {
            self.load_cell_rate_hz
        } else {
            self.rate_hz
        }
    }

    /// Metres per pixel.
    pub fn pixel_m(&self) -> f64 {
        self.gel_width_m / self.width_px as f64
    }

    /// Markers per finger.
    pub fn markers_per_finger(&self) -> usize {
        self.marker_rows * self.marker_cols
    }
}
