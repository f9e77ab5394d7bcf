//! The rig's default sensor: an ideal 3-axis force sensor per finger with Gaussian noise.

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

/// One 3-axis force taxel per finger reading the world's true contact force plus
/// white Gaussian noise of standard deviation `noise_n`, sampled at `rate_hz`.
///
/// Pad frame: x lateral, y along lift, z normal. No calibration is needed (it
/// reports newtons); this is the reference instrument of the simulator, not a
/// model of a real tactile sensor — those live in `sensors/`.
#[derive(Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimForceSensor {
    /// Fingers covered, from finger 0 (default 2; 1 models paper 000's single sensorised finger).
    pub fingers: usize,
    /// Sample rate, Hz (default 100 Hz).
    pub rate_hz: f64,
    /// Noise standard deviation per axis, newtons (default 0.01 N).
    pub noise_n: f64,
    #[serde(skip)]
    live: Option<Live>,
}

struct Live {
    sampler: FeedSampler,
    rng: ChaCha8Rng,
}

impl Default for SimForceSensor {
    fn default() -> Self {
        SimForceSensor {
            fingers: 2,
            rate_hz: 100.0,
            noise_n: 0.01,
            live: None,
        }
    }
}

impl SimForceSensor {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::int("fingers", "1", 2, 1, 5, "fingers covered, from finger 0"),
        ParamSpec::float("rate_hz", "Hz", 100.0, 1.0, 10_000.0, "sample rate"),
        ParamSpec::float(
            "noise_n",
            "N",
            0.01,
            0.0,
            10.0,
            "noise standard deviation per axis",
        ),
    ];
}

impl Lifecycle for SimForceSensor {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let feed = ContactFeed::take_from(ctx)?;
        self.live = Some(Live {
            sampler: FeedSampler::new(feed.contacts, self.rate_hz),
            rng: ChaCha8Rng::seed_from_u64(feed.noise_seed),
        });
        Ok(())
    }
}

#[typetag::serde(name = "sim_force_sensor")]
impl TactileSensor for SimForceSensor {
    fn spec(&self) -> SensorSpec {
        SensorSpec::new("simulated 3-axis force", self.fingers, self.rate_hz)
            .with_taxels(1, TaxelQuantity::ForceN)
    }

    fn read(&mut self, now: Time, frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        let live = self
            .live
            .as_mut()
            .ok_or(StageError::new(ErrorKind::NotStarted, "sensor not started"))?;
        let Some(sample) = live.sampler.sample(now) else {
            return Ok(ReadStatus::NoNewData);
        };
        let state = sample.state;
        if state.fingers.len() < self.fingers {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "world has fewer fingers than the sensor",
            ));
        }
        frame.stamp = sample.stamp;
        frame.sequence = sample.sequence;
        let sigma = self.noise_n;
        for (f, contact) in state.fingers.iter().take(self.fingers).enumerate() {
            let mut noise = || sigma * live.rng.sample::<f64, _>(StandardNormal);
            let v = Vector3::new(
                contact.shear_force_n.x + noise(),
                contact.shear_force_n.y + noise(),
                contact.normal_force_n + noise(),
            );
            frame.taxels_of_mut(f)[0] = v;
        }
        Ok(ReadStatus::Fresh)
    }
}

gentlegrip_core::register_plugin!(SimForceSensor, kind: Sensor, name: "sim_force_sensor",
    paper: "simulator",
    equation: "f = f_true + n, n ~ N(0, noise_n²) per axis",
    summary: "ideal 3-axis force per finger with Gaussian noise (the rig's reference sensor)",
    params: SimForceSensor::PARAMS);
