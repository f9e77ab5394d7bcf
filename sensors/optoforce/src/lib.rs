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
//! | parameter | unit | default |
//! |---|---|---|
//! | `fingers` | – | 3 |
//! | `rate_hz` | Hz | 333 (paper 001) |
//! | `noise_n` | N | 0.02 per axis (assumption) |
//! | `sensitivity_counts_per_n` | counts/N | 100 (assumption of the order of an OMD-20 sheet) |
//! | `report` | – | `"newtons"` or `"counts"` |
//! | `lowpass_hz` | Hz | 15 (paper 001 §IV); 0 turns the filter off |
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

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ContactFeed, ErrorKind, FeedSampler, Lifecycle, ReadStatus, SensorSpec, StageError,
    StartContext, TactileFrame, TactileSensor, TaxelQuantity, Time,
};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

pub mod filter;
use filter::LowPass3;

const MAX_FINGERS: usize = 5;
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

/// Parameters of the simulated OptoForce sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OptoForceModel {
    /// Fingers with a sensor, from finger 0 (default 3).
    pub fingers: usize,
    /// Sample rate, Hz (default 333 Hz, paper 001 §IV).
    pub rate_hz: f64,
    /// Noise per axis, N (default 0.02 N).
    pub noise_n: f64,
    /// Counts per newton (default 100).
    pub sensitivity_counts_per_n: f64,
    /// Newtons or counts (default newtons).
    pub report: Report,
    /// Cut-off of the low-pass stage, Hz (default 15 Hz, paper 001; 0: off).
    pub lowpass_hz: f64,
}

impl Default for OptoForceModel {
    fn default() -> Self {
        OptoForceModel {
            fingers: 3,
            rate_hz: 333.0,
            noise_n: 0.02,
            sensitivity_counts_per_n: 100.0,
            report: Report::Newtons,
            lowpass_hz: 15.0,
        }
    }
}

impl OptoForceModel {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::int(
            "fingers",
            "1",
            3,
            1,
            5,
            "fingers with a sensor, from finger 0",
        ),
        ParamSpec::float("rate_hz", "Hz", 333.0, 1.0, 10_000.0, "sample rate"),
        ParamSpec::float("noise_n", "N", 0.02, 0.0, 10.0, "noise per axis"),
        ParamSpec::float(
            "sensitivity_counts_per_n",
            "counts/N",
            100.0,
            0.01,
            1e6,
            "counts per newton",
        ),
        ParamSpec::text("report", "newtons", "\"newtons\" or \"counts\""),
        ParamSpec::float(
            "lowpass_hz",
            "Hz",
            15.0,
            0.0,
            5_000.0,
            "low-pass cut-off (0: off)",
        ),
    ];
}

/// The simulated OptoForce sensors (`sim_optoforce`).
#[derive(Default)]
pub struct SimOptoForce {
    model: OptoForceModel,
    live: Option<(FeedSampler, ChaCha8Rng)>,
    filters: [Option<LowPass3>; MAX_FINGERS],
}

impl From<OptoForceModel> for SimOptoForce {
    fn from(model: OptoForceModel) -> Self {
        SimOptoForce {
            model,
            live: None,
            filters: [None; MAX_FINGERS],
        }
    }
}

impl<'de> Deserialize<'de> for SimOptoForce {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        OptoForceModel::deserialize(d).map(Self::from)
    }
}

impl Serialize for SimOptoForce {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.model.serialize(s)
    }
}

impl Lifecycle for SimOptoForce {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        if self.model.fingers > MAX_FINGERS {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "at most 5 OptoForce fingers",
            ));
        }
        self.filters = [None; MAX_FINGERS];
        if self.model.lowpass_hz > 0.0 {
            let f =
                LowPass3::new(self.model.lowpass_hz, self.model.rate_hz).ok_or(StageError::new(
                    ErrorKind::OutOfRange,
                    "lowpass_hz must lie below half of rate_hz",
                ))?;
            self.filters[..self.model.fingers].fill(Some(f));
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

#[typetag::serde(name = "sim_optoforce")]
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
        for (i, c) in sample.state.fingers.iter().take(m.fingers).enumerate() {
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
                out = match &mut self.filters[i] {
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

gentlegrip_core::register_plugin!(SimOptoForce, kind: Sensor, name: "sim_optoforce",
    paper: "kaboli-deformable-dynamic-com (§IV: OptoForce per finger, 333 Hz)",
    equation: "counts = round(s · (f + n)), n ~ N(0, σ²); f = counts / s; 2nd-order Butterworth low-pass at 15 Hz",
    summary: "simulated OptoForce 3-axis sensor per finger",
    params: OptoForceModel::PARAMS);
