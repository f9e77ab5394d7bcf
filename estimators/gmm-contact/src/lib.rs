//! # gentlegrip-gmm-contact
//!
//! Contact force and contact location from a tactile electrode image, as in
//! *multi-finger-biotac-force-control* (paper 004, §3.2, Figs 5–6, eqs 5–7), as
//! the estimator `gmm_contact`.
//!
//! Per finger and tick:
//! 1. **Tare.** While the task is idle (fingers open) the estimator averages each
//!    electrode over the first `baseline_window_s`; a pressed electrode's value is
//!    its change from that rest value, signed so that pressing is positive
//!    (`pressed = "falls"`: BioTac impedance electrodes fall under load).
//! 2. **Tactile image.** The values go onto the sensor's electrode grid (BioTac:
//!    8 × 5) and every empty pixel takes the mean of its non-empty neighbours.
//! 3. **Clustering (eq 5).** A 1-D Gaussian mixture with K = 3 components
//!    (contact, intermediate, non-contact) is fitted to the 40 pixel values by EM
//!    ([`gmm::Mixture`]: deterministic quantile start, scikit-learn's iteration,
//!    at most `max_iter` steps, no allocation).
//! 4. **Contact region (eq 6).** The component with the highest mean is the
//!    contact cluster c; a pixel is in contact when its posterior P_c(e) ≥ α.
//! 5. **Force (eq 7).** f = Σ_{i ∈ C} P_c(e_i) e_i over the contact pixels, in the
//!    image's units (counts), converted to newtons by `newtons_per_count`.
//! 6. **Location.** The mean of a Gaussian fitted to the contact pixels'
//!    coordinates (their centroid), in metres from the image centre (x across the
//!    finger, y towards the tip); the area is the contact pixels times pitch².
//!
//! | parameter | unit | default | source |
//! |---|---|---|---|
//! | `components` | – | 3 | K = 3 (paper 004 §3.2) |
//! | `contact_posterior` | 1 | 0.9 | α = 0.9 (eq 6) |
//! | `newtons_per_count` | N/count | 0.0022 | ours: calibration of eq 7's sum against the simulated BioTac (a hardware user calibrates it) |
//! | `pressed` | – | `"falls"` | ours: BioTac electrodes fall under load (`"rises"` for sensors that rise) |
//! | `baseline_window_s` | s | 0.5 | ours: rest average while idle |
//! | `contact_threshold_n` | N | 0.2 | ours: in contact above this force |
//! | `max_iter` | – | 100 | EM iteration cap (scikit-learn's default) |
//! | `tol` | 1 | 1e-3 | EM stop on the mean log-likelihood change (scikit-learn's default) |
//!
//! Deviation, stated: the paper does not say whether the image holds raw or tared
//! values; with raw BioTac values the highest cluster would be the *unpressed*
//! electrodes, so we tare.

pub mod gmm;

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ContactEstimator, ElectrodeGrid, ErrorKind, Estimates, ImageFill, Lifecycle, Provision,
    Requirement, StageError, StartContext, TactileFrame, TaskPhase, TickContext,
};
use gmm::{EmSettings, MAX_SAMPLES, Mixture};
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Components of the mixture (paper 004: K = 3).
pub const K: usize = 3;
const MAX_FINGERS: usize = 5;
const MAX_ELECTRODES: usize = 32;

/// Which way an electrode moves when pressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pressed {
    /// The reading falls under load (BioTac impedance electrodes).
    Falls,
    /// The reading rises under load.
    Rises,
}

/// One finger's contact from its tactile image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImageContact {
    /// Eq 7's Σ P_c(e_i) e_i over the contact pixels, image units (counts).
    pub force_counts: f64,
    /// Contact pixels.
    pub pixels: usize,
    /// Centroid of the contact pixels, (row, column), pixel units.
    pub centroid: (f64, f64),
    /// The fitted mixture.
    pub mixture: Mixture<K>,
}

/// Eqs 5–7 on one filled image (row-major, `grid.len()` pixels). Real-time safe.
/// `None` when the image is empty, too large or not finite.
pub fn image_contact(
    grid: &ElectrodeGrid,
    image: &[f64],
    contact_posterior: f64,
    settings: &EmSettings,
) -> Option<ImageContact> {
    if image.len() != grid.len() || image.len() > MAX_SAMPLES {
        return None;
    }
    let start = Mixture::<K>::quantile_start(image, settings.reg_covar)?;
    let mixture = Mixture::fit(image, start, settings)?;
    let c = mixture.highest();
    let (mut force, mut n, mut sr, mut sc) = (0.0, 0usize, 0.0, 0.0);
    for (i, &e) in image.iter().enumerate() {
        let p = mixture.posterior(e)[c];
        if p >= contact_posterior {
            force += p * e;
            n += 1;
            sr += (i / grid.cols) as f64;
            sc += (i % grid.cols) as f64;
        }
    }
    let centroid = if n > 0 {
        (sr / n as f64, sc / n as f64)
    } else {
        (f64::NAN, f64::NAN)
    };
    Some(ImageContact {
        force_counts: force,
        pixels: n,
        centroid,
        mixture,
    })
}

/// The estimator (`gmm_contact`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GmmContact {
    /// α: posterior at or above which a pixel is in contact (default 0.9).
    pub contact_posterior: f64,
    /// Newtons per count of eq 7's sum (default 0.0022 N/count).
    pub newtons_per_count: f64,
    /// Which way a pressed electrode moves (default falls).
    pub pressed: Pressed,
    /// Rest-average window while idle, s (default 0.5 s).
    pub baseline_window_s: f64,
    /// In contact above this force, N (default 0.2 N).
    pub contact_threshold_n: f64,
    /// EM iteration cap (default 100).
    pub max_iter: usize,
    /// EM stop on the change of the mean log-likelihood (default 1e-3).
    pub tol: f64,
    #[serde(skip)]
    live: Option<Live>,
}

#[derive(Debug, Clone, PartialEq)]
struct Live {
    grid: ElectrodeGrid,
    fill: ImageFill,
    electrodes: usize,
    baseline_ticks: u32,
    sums: [[f64; MAX_ELECTRODES]; MAX_FINGERS],
    samples: [u32; MAX_FINGERS],
    values: [f64; MAX_ELECTRODES],
    image: [f64; MAX_SAMPLES],
}

impl Default for GmmContact {
    fn default() -> Self {
        GmmContact {
            contact_posterior: 0.9,
            newtons_per_count: 0.0022,
            pressed: Pressed::Falls,
            baseline_window_s: 0.5,
            contact_threshold_n: 0.2,
            max_iter: 100,
            tol: 1e-3,
            live: None,
        }
    }
}

impl GmmContact {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::float(
            "contact_posterior",
            "1",
            0.9,
            0.0,
            1.0,
            "α: posterior of the contact cluster for a contact pixel",
        ),
        ParamSpec::float(
            "newtons_per_count",
            "N/count",
            0.0022,
            0.0,
            1.0,
            "force per count of eq 7's sum",
        ),
        ParamSpec::text(
            "pressed",
            "falls",
            "\"falls\" or \"rises\": how a pressed electrode moves",
        ),
        ParamSpec::float(
            "baseline_window_s",
            "s",
            0.5,
            0.0,
            60.0,
            "rest average while idle",
        ),
        ParamSpec::float(
            "contact_threshold_n",
            "N",
            0.2,
            0.0,
            100.0,
            "in contact above this force",
        ),
        ParamSpec::int("max_iter", "1", 100, 1, 10_000, "EM iteration cap"),
        ParamSpec::float(
            "tol",
            "1",
            1e-3,
            0.0,
            1.0,
            "EM stop on the mean log-likelihood change",
        ),
    ];

    fn settings(&self) -> EmSettings {
        EmSettings {
            reg_covar: 1e-6,
            tol: self.tol,
            max_iter: self.max_iter,
        }
    }
}

impl Lifecycle for GmmContact {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let grid = ctx.sensor.electrode_grid.clone().ok_or(StageError::new(
            ErrorKind::MissingResource,
            "the sensor declares no electrode grid",
        ))?;
        let fill = grid.image_fill().ok_or(StageError::new(
            ErrorKind::InvalidData,
            "the sensor's electrode grid puts two electrodes on one pixel or one outside",
        ))?;
        let electrodes = ctx.sensor.electrodes_per_finger;
        if electrodes > MAX_ELECTRODES
            || grid.len() > MAX_SAMPLES
            || ctx.sensor.fingers > MAX_FINGERS
        {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "at most 5 fingers, 32 electrodes and a 64-pixel image",
            ));
        }
        let period = ctx.control_period.as_secs_f64().max(1e-9);
        self.live = Some(Live {
            grid,
            fill,
            electrodes,
            baseline_ticks: (self.baseline_window_s / period).round().max(1.0) as u32,
            sums: [[0.0; MAX_ELECTRODES]; MAX_FINGERS],
            samples: [0; MAX_FINGERS],
            values: [0.0; MAX_ELECTRODES],
            image: [0.0; MAX_SAMPLES],
        });
        Ok(())
    }

    fn reset(&mut self) {
        if let Some(l) = &mut self.live {
            l.sums = [[0.0; MAX_ELECTRODES]; MAX_FINGERS];
            l.samples = [0; MAX_FINGERS];
        }
    }
}

#[typetag::serde(name = "gmm_contact")]
impl ContactEstimator for GmmContact {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Electrodes(1), Requirement::ElectrodeGrid]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![Provision::ContactForce, Provision::ContactLocation]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        let settings = self.settings();
        let (alpha, scale, threshold, pressed) = (
            self.contact_posterior,
            self.newtons_per_count,
            self.contact_threshold_n,
            self.pressed,
        );
        let live = self.live.as_mut().ok_or(StageError::new(
            ErrorKind::NotStarted,
            "estimator not started",
        ))?;
        let n = live.electrodes;
        let fingers = frame.fingers().min(MAX_FINGERS);
        for finger in 0..fingers {
            let raw = frame.electrodes_of(finger);
            let taring = ctx.task.phase == TaskPhase::Idle || live.samples[finger] == 0;
            if taring && live.samples[finger] < live.baseline_ticks {
                for (s, r) in live.sums[finger].iter_mut().zip(raw) {
                    *s += r;
                }
                live.samples[finger] += 1;
            }
            let count = f64::from(live.samples[finger].max(1));
            for ((v, r), s) in live.values[..n].iter_mut().zip(raw).zip(&live.sums[finger]) {
                let rest = s / count;
                *v = match pressed {
                    Pressed::Falls => rest - r,
                    Pressed::Rises => r - rest,
                };
            }
            let m = live.grid.len();
            live.fill.fill(&live.values[..n], &mut live.image[..m]);
            let Some(contact) = image_contact(&live.grid, &live.image[..m], alpha, &settings)
            else {
                estimates.contacts[finger].valid = false;
                continue;
            };
            let c = &mut estimates.contacts[finger];
            let force_n = (contact.force_counts * scale).max(0.0);
            c.set_force(Vector3::new(0.0, 0.0, force_n), threshold);
            let pitch = live.grid.pitch_m;
            let (row, col) = contact.centroid;
            c.location_m = if contact.pixels > 0 {
                Vector2::new(
                    (col - 0.5 * (live.grid.cols as f64 - 1.0)) * pitch,
                    (0.5 * (live.grid.rows as f64 - 1.0) - row) * pitch,
                )
            } else {
                Vector2::zeros()
            };
            c.area_m2 = contact.pixels as f64 * pitch * pitch;
        }
        Ok(())
    }
}

gentlegrip_core::register_plugin!(GmmContact, kind: Estimator, name: "gmm_contact",
    paper: "multi-finger-biotac-force-control (§3.2, Figs 5-6, eqs 5-7; K = 3, α = 0.9)",
    equation: "GMM(K=3) on the tactile image; contact: P_c(e) ≥ α; f = Σ_C P_c(e_i) e_i; p = centroid of C",
    summary: "contact force and location from the electrode image by a Gaussian mixture",
    params: GmmContact::PARAMS);
