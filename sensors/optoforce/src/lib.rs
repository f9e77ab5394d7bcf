//! # gentlegrip-optoforce
//!
//! The OptoForce 3-axis fingertip sensors of *kaboli-deformable-dynamic-com*
//! (paper 001, §IV): one per finger of the 3-finger gripper, sampled at 333 Hz.
//! An OptoForce reports raw counts per axis; its DAQ turns them into newtons with
//! the sensitivity on the sensor's calibration sheet.
//!
//! [`SimOptoForce`] (`sim_optoforce`) reads the simulator's contact state: the true
//! pad-frame force (x lateral, y along lift, z normal) plus Gaussian noise,
//! quantised to whole counts at `sensitivity_counts_per_n`, reported as counts or
//! (default) converted back to newtons as the DAQ does.
//!
//! Parameters, with units and defaults: [`OptoForceModel`]. The rate (333 Hz) and the
//! 15 Hz low-pass are paper 001's; the noise (0.02 N per axis) and the sensitivity
//! (100 counts/N, of the order of an OMD-20 calibration sheet) are our assumptions.
//!
//! Each axis of each finger then passes the paper's 15 Hz low-pass stage,
//! [`filter::Butterworth2`] (second-order Butterworth; type and order are ours, the
//! paper names only the cut-off). A hardware driver reuses [`filter::LowPass3`].
//! The filter steps once per sensor sample, not once per pipeline read: read at
//! 50 Hz, each read filters the 6–7 samples of 333 Hz that passed (the simulator's
//! newest contact state, each with its own noise and quantisation).
//!
//! Frames: the sensor frame is the pad's (x lateral, y along the lift, z = f_N
//! normal; f_T = (x, y)). World-frame forces (f_x, f_y, f_z, z up) follow from each
//! finger's orientation and the grasp rotation; the `friction_weight` estimator
//! (crate `gentlegrip-friction-weight`) writes them.

use gentlegrip_core::{
    BuildContext, ContactFeed, ErrorKind, FeedSampler, Lifecycle, MAX_FINGERS, ParamsError,
    ReadStatus, SensorParams, SensorSpec, StageError, StartContext, TactileFrame, TactileSensor,
    TaxelQuantity, Time,
};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

pub mod filter;
use filter::LowPass3;

/// Most sensor instants one read filters (a 1 s gap at 333 Hz is cut to this).
const MAX_INSTANTS_PER_READ: u64 = 64;

/// What the sensor reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Report {
    /// Newtons, converted with the sensitivity (what the DAQ hands out).
    Newtons,
    /// Raw counts.
    Counts,
}

gentlegrip_core::params! {
    /// Parameters of the simulated OptoForce sensors, [`SimOptoForce`]
    /// (`sim_optoforce`), paper 001 §IV.
    pub struct OptoForceModel {
        /// Fingers with a sensor, from finger 0.
        pub fingers: usize = 3 => int("1", 1, 5),
        /// Sample rate (paper 001 §IV).
        pub rate_hz: f64 = 333.0 => float("Hz", 1.0, 10_000.0),
        /// Noise per axis (our assumption).
        pub noise_n: f64 = 0.02 => float("N", 0.0, 10.0),
        /// Counts per newton (our assumption, of the order of an OMD-20 sheet).
        pub sensitivity_counts_per_n: f64 = 100.0 => float("counts/N", 0.01, 1e6),
        /// What the sensor reports: `"newtons"` (what the DAQ hands out) or `"counts"`.
        pub report: Report = Report::Newtons => text("newtons"),
        /// Cut-off of the low-pass stage (paper 001 §IV; 0 turns the filter off).
        pub lowpass_hz: f64 = 15.0 => float("Hz", 0.0, 5_000.0),
    }
}

/// The simulated OptoForce sensors (`sim_optoforce`): parameters, the contact feed
/// once started, and one low-pass filter per finger.
pub struct SimOptoForce {
    model: OptoForceModel,
    live: Option<(FeedSampler, ChaCha8Rng)>,
    filters: [Option<LowPass3>; MAX_FINGERS],
}

impl SimOptoForce {
    /// Sensors with these parameters (not yet attached to a world; what `build` makes).
    pub fn new(model: OptoForceModel) -> Self {
        SimOptoForce {
            model,
            live: None,
            filters: [None; MAX_FINGERS],
        }
    }
}

#[typetag::serde(name = "sim_optoforce")]
impl SensorParams for OptoForceModel {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn TactileSensor>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(SimOptoForce::new(self.clone())))
    }
}

impl Lifecycle for SimOptoForce {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.filters = [None; MAX_FINGERS];
        if self.model.lowpass_hz > 0.0 {
            let f =
                LowPass3::new(self.model.lowpass_hz, self.model.rate_hz).ok_or(StageError::new(
                    ErrorKind::OutOfRange,
                    "lowpass_hz must lie below half of rate_hz",
                ))?;
            // The builder refuses more than MAX_FINGERS fingers, so this covers them all.
            self.filters
                .iter_mut()
                .take(self.model.fingers)
                .for_each(|slot| *slot = Some(f));
        }
        let feed = ContactFeed::take_from(ctx)?;
        self.live = Some((
            FeedSampler::new(feed.contacts, self.model.rate_hz),
            ChaCha8Rng::seed_from_u64(feed.noise_seed),
        ));
        Ok(())
    }

    fn reset(&mut self) {
        self.filters.iter_mut().flatten().for_each(LowPass3::reset);
    }
}

impl TactileSensor for SimOptoForce {
    fn spec(&self) -> SensorSpec {
        let quantity = match self.model.report {
            Report::Newtons => TaxelQuantity::ForceN,
            Report::Counts => TaxelQuantity::Counts,
        };
        SensorSpec::new(
            "OptoForce 3-axis (simulated)",
            self.model.fingers,
            self.model.rate_hz,
        )
        .with_taxels(1, quantity)
    }

    fn read(&mut self, now: Time, frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        let (sampler, rng) = self
            .live
            .as_mut()
            .ok_or(StageError::new(ErrorKind::NotStarted, "sensor not started"))?;
        let Some(sample) = sampler.sample(now) else {
            return Ok(ReadStatus::NoNewData);
        };
        if sample.state.fingers.len() < self.model.fingers {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "world has fewer fingers than sensors",
            ));
        }
        frame.stamp = sample.stamp;
        frame.sequence = sample.sequence;
        let m = &self.model;
        // The pipeline reads once per control tick (50 Hz in paper 001) while the
        // sensor samples at 333 Hz: every instant in between is a sample of its own
        // (fresh noise, quantised) that the low-pass must see, or the 15 Hz filter
        // would run at the tick rate and cut off near 2 Hz. The world's newest state
        // stands for the instants in between; the cap bounds the work after a gap.
        let instants = sample.instants.clamp(1, MAX_INSTANTS_PER_READ);
        let fingers = sample.state.fingers.iter().take(m.fingers);
        for (i, (c, filter)) in fingers.zip(&mut self.filters).enumerate() {
            let force = Vector3::new(c.shear_force_n.x, c.shear_force_n.y, c.normal_force_n);
            let mut out = Vector3::zeros();
            for _ in 0..instants {
                let noisy = force
                    + Vector3::from_fn(|_, _| m.noise_n * rng.sample::<f64, _>(StandardNormal));
                let counts = (noisy * m.sensitivity_counts_per_n).map(f64::round);
                let reported = match m.report {
                    Report::Counts => counts,
                    Report::Newtons => counts / m.sensitivity_counts_per_n,
                };
                out = match filter {
                    // A non-finite sample (a DAQ glitch) must not poison the filter's
                    // state for good: it passes through as NaN, so the supervisor
                    // rejects and counts this frame, and the filter resumes on the
                    // next finite sample.
                    Some(_) if !reported.iter().all(|v| v.is_finite()) => Vector3::repeat(f64::NAN),
                    Some(f) => f.step(reported),
                    None => reported,
                };
            }
            frame.taxels_of_mut(i)[0] = out;
        }
        Ok(ReadStatus::Fresh)
    }
}

gentlegrip_core::register_plugin!(OptoForceModel, kind: Sensor, name: "sim_optoforce",
    paper: "kaboli-deformable-dynamic-com (§IV: OptoForce per finger, 333 Hz)",
    equation: "counts = round(s · (f + n)), n ~ N(0, σ²); f = counts / s; 2nd-order Butterworth low-pass at 15 Hz",
    summary: "simulated OptoForce 3-axis sensor per finger",
    params: OptoForceModel::PARAMS);
