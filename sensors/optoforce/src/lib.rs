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
}

impl Default for OptoForceModel {
    fn default() -> Self {
        OptoForceModel {
            fingers: 3,
            rate_hz: 333.0,
            noise_n: 0.02,
            sensitivity_counts_per_n: 100.0,
            report: Report::Newtons,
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
    ];
}

/// The simulated OptoForce sensors (`sim_optoforce`).
#[derive(Default)]
pub struct SimOptoForce {
    model: OptoForceModel,
    live: Option<(FeedSampler, ChaCha8Rng)>,
}

impl From<OptoForceModel> for SimOptoForce {
    fn from(model: OptoForceModel) -> Self {
        SimOptoForce { model, live: None }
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
        let feed = ContactFeed::take_from(ctx)?;
        self.live = Some((
            FeedSampler::new(feed.contacts, self.model.rate_hz),
            ChaCha8Rng::seed_from_u64(feed.noise_seed),
        ));
        Ok(())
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
        for (i, c) in sample.state.fingers.iter().take(m.fingers).enumerate() {
            let force = Vector3::new(c.shear_force_n.x, c.shear_force_n.y, c.normal_force_n);
            let noisy =
                force + Vector3::from_fn(|_, _| m.noise_n * rng.sample::<f64, _>(StandardNormal));
            let counts = (noisy * m.sensitivity_counts_per_n).map(f64::round);
            frame.taxels_of_mut(i)[0] = match m.report {
                Report::Counts => counts,
                Report::Newtons => counts / m.sensitivity_counts_per_n,
            };
        }
        Ok(ReadStatus::Fresh)
    }
}

gentlegrip_core::register_plugin!(SimOptoForce, kind: Sensor, name: "sim_optoforce",
    paper: "kaboli-deformable-dynamic-com (§IV: OptoForce per finger, 333 Hz)",
    equation: "counts = round(s · (f + n)), n ~ N(0, σ²); f = counts / s",
    summary: "simulated OptoForce 3-axis sensor per finger",
    params: OptoForceModel::PARAMS);
