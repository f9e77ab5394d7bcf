//! The rig's default sensor: an ideal 3-axis force sensor per finger with Gaussian noise.

use gentlegrip_core::{
    BuildContext, ContactFeed, ErrorKind, FeedSampler, Lifecycle, ParamsError, ReadStatus,
    SensorParams, SensorSpec, StageError, StartContext, TactileFrame, TactileSensor, TaxelQuantity,
    Time,
};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

gentlegrip_core::params! {
    /// Parameters of [`SimForceSensor`] (`sim_force_sensor`).
    pub struct SimForceSensorParams {
        /// Fingers covered, from finger 0 (1 models paper 000's single sensorised finger).
        pub fingers: usize = 2 => int("1", 1, 5),
        /// Sample rate.
        pub rate_hz: f64 = 100.0 => float("Hz", 1.0, 10_000.0),
        /// Noise standard deviation per axis.
        pub noise_n: f64 = 0.01 => float("N", 0.0, 10.0),
    }
}

/// One 3-axis force taxel per finger reading the world's true contact force plus
/// white Gaussian noise of standard deviation `noise_n`, sampled at `rate_hz`.
///
/// Pad frame: x lateral, y along lift, z normal. No calibration is needed (it
/// reports newtons); this is the reference instrument of the simulator, not a
/// model of a real tactile sensor — those live in `sensors/`.
pub struct SimForceSensor {
    params: SimForceSensorParams,
    live: Option<Live>,
}

struct Live {
    sampler: FeedSampler,
    rng: ChaCha8Rng,
}

impl SimForceSensor {
    /// A sensor with these parameters (not yet attached to a world).
    pub fn new(params: SimForceSensorParams) -> Self {
        SimForceSensor { params, live: None }
    }
}

#[typetag::serde(name = "sim_force_sensor")]
impl SensorParams for SimForceSensorParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn TactileSensor>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(SimForceSensor::new(self.clone())))
    }
}

impl Lifecycle for SimForceSensor {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let feed = ContactFeed::take_from(ctx)?;
        self.live = Some(Live {
            sampler: FeedSampler::new(feed.contacts, self.params.rate_hz),
            rng: ChaCha8Rng::seed_from_u64(feed.noise_seed),
        });
        Ok(())
    }
}

impl TactileSensor for SimForceSensor {
    fn spec(&self) -> SensorSpec {
        SensorSpec::new(
            "simulated 3-axis force",
            self.params.fingers,
            self.params.rate_hz,
        )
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
        if state.fingers.len() < self.params.fingers {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "world has fewer fingers than the sensor",
            ));
        }
        frame.stamp = sample.stamp;
        frame.sequence = sample.sequence;
        let sigma = self.params.noise_n;
        for (f, contact) in state.fingers.iter().take(self.params.fingers).enumerate() {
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

gentlegrip_core::register_plugin!(SimForceSensorParams, kind: Sensor, name: "sim_force_sensor",
    paper: "simulator",
    equation: "f = f_true + n, n ~ N(0, noise_n²) per axis",
    summary: "ideal 3-axis force per finger with Gaussian noise (the rig's reference sensor)",
    params: SimForceSensorParams::PARAMS);
