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
//! Parameters, with units and defaults: [`GmmContactParams`]. From the paper:
//! K = 3 components ([`K`], §3.2) and α = 0.9 (`contact_posterior`, eq 6). Ours:
//! `newtons_per_count` (eq 7's sum calibrated against the simulated BioTac; a
//! hardware user calibrates it), `pressed` (BioTac electrodes fall under load),
//! the idle rest average and the contact threshold; the EM cap and tolerance are
//! scikit-learn's defaults.
//!
//! Deviation, stated: the paper does not say whether the image holds raw or tared
//! values; with raw BioTac values the highest cluster would be the *unpressed*
//! electrodes, so we tare.

pub mod gmm;

use gentlegrip_core::{
    BuildContext, ContactEstimator, ElectrodeGrid, ErrorKind, Estimates, EstimatorParams,
    Lifecycle, MAX_FINGERS, ParamsError, Provision, Requirement, StageError, StartContext,
    TactileFrame, TaskPhase, TickContext,
};
use gentlegrip_electrode_grid::ImageFill;
use gmm::{EmSettings, MAX_SAMPLES, Mixture};
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

/// Components of the mixture (paper 004: K = 3).
pub const K: usize = 3;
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

gentlegrip_core::params! {
    /// Parameters of [`GmmContact`] (`gmm_contact`), paper 004 §3.2.
    pub struct GmmContactParams {
        /// α: posterior of the contact cluster at or above which a pixel is in contact (eq 6).
        pub contact_posterior: f64 = 0.9 => float("1", 0.0, 1.0),
        /// Force per count of eq 7's sum.
        pub newtons_per_count: f64 = 0.0022 => float("N/count", 0.0, 1.0),
        /// `"falls"` or `"rises"`: how a pressed electrode moves.
        pub pressed: Pressed = Pressed::Falls => text("falls"),
        /// Rest-average window while idle.
        pub baseline_window_s: f64 = 0.5 => float("s", 0.0, 60.0),
        /// In contact above this force.
        pub contact_threshold_n: f64 = 0.2 => float("N", 0.0, 100.0),
        /// EM iteration cap.
        pub max_iter: usize = 100 => int("1", 1, 10_000),
        /// EM stop on the change of the mean log-likelihood.
        pub tol: f64 = 1e-3 => float("1", 0.0, 1.0),
    }
}

impl GmmContactParams {
    fn settings(&self) -> EmSettings {
        EmSettings {
            reg_covar: 1e-6,
            tol: self.tol,
            max_iter: self.max_iter,
        }
    }
}

/// The estimator (`gmm_contact`): the parameters and, once started, the sensor's
/// image recipe and each finger's rest average.
#[derive(Debug, Clone, PartialEq)]
pub struct GmmContact {
    params: GmmContactParams,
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

impl GmmContact {
    /// An estimator with these parameters (what `build` makes).
    pub fn new(params: GmmContactParams) -> Self {
        GmmContact { params, live: None }
    }
}

#[typetag::serde(name = "gmm_contact")]
impl EstimatorParams for GmmContactParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(GmmContact::new(self.clone())))
    }
}

impl Lifecycle for GmmContact {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let grid = ctx.sensor.electrode_grid.clone().ok_or(StageError::new(
            ErrorKind::MissingResource,
            "the sensor declares no electrode grid",
        ))?;
        let fill = ImageFill::new(&grid).ok_or(StageError::new(
            ErrorKind::InvalidData,
            "the sensor's electrode grid puts two electrodes on one pixel or one outside",
        ))?;
        let electrodes = ctx.sensor.electrodes_per_finger;
        if electrodes > MAX_ELECTRODES || grid.len() > MAX_SAMPLES {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "at most 32 electrodes and a 64-pixel image",
            ));
        }
        let period = ctx.control_period.as_secs_f64().max(1e-9);
        self.live = Some(Live {
            grid,
            fill,
            electrodes,
            baseline_ticks: (self.params.baseline_window_s / period).round().max(1.0) as u32,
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
        let p = &self.params;
        let settings = p.settings();
        let (alpha, scale, threshold, pressed) = (
            p.contact_posterior,
            p.newtons_per_count,
            p.contact_threshold_n,
            p.pressed,
        );
        let live = self.live.as_mut().ok_or(StageError::new(
            ErrorKind::NotStarted,
            "estimator not started",
        ))?;
        let n = live.electrodes;
        // The builder refuses more than MAX_FINGERS fingers: `min` never truncates.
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

gentlegrip_core::register_plugin!(GmmContactParams, kind: Estimator, name: "gmm_contact",
    paper: "multi-finger-biotac-force-control (§3.2, Figs 5-6, eqs 5-7; K = 3, α = 0.9)",
    equation: "GMM(K=3) on the tactile image; contact: P_c(e) ≥ α; f = Σ_C P_c(e_i) e_i; p = centroid of C",
    summary: "contact force and location from the electrode image by a Gaussian mixture",
    params: GmmContactParams::PARAMS);
