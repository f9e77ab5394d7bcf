use crate::model::{MagneticModel, TAXELS, TaxelState};
use gentlegrip_core::{
    BuildContext, ContactFeed, ErrorKind, FeedSampler, Lifecycle, ParamsError, ReadStatus,
    SensorParams, SensorSpec, StageError, StartContext, TactileFrame, TactileSensor, TaxelQuantity,
    Time,
};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The simulated 2×2 magnetic fingertip (`sim_magnetic_2x2`): reads the world's
/// contact on finger 0 (paper 000 sensorises one finger of the jaw) through
/// [`MagneticModel`] (its parameters) and reports 4 taxels of raw field in µT. The
/// runtime stage: the model plus, once started, the world feed, the noise generator
/// and each taxel's relaxation state.
#[derive(Default)]
pub struct SimMagnetic2x2 {
    model: MagneticModel,
    live: Option<Live>,
}

struct Live {
    sampler: FeedSampler,
    rng: ChaCha8Rng,
    taxels: [TaxelState; TAXELS],
    last_stamp: Option<Time>,
}

impl SimMagnetic2x2 {
    /// A sensor reading through `model` (what `build` makes; not yet attached to a world).
    pub fn new(model: MagneticModel) -> Self {
        SimMagnetic2x2 { model, live: None }
    }

    /// The model it reads through.
    pub fn model(&self) -> &MagneticModel {
        &self.model
    }
}

impl From<MagneticModel> for SimMagnetic2x2 {
    fn from(model: MagneticModel) -> Self {
        SimMagnetic2x2::new(model)
    }
}

#[typetag::serde(name = "sim_magnetic_2x2")]
impl SensorParams for MagneticModel {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn TactileSensor>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(SimMagnetic2x2::new(self.clone())))
    }
}

impl Lifecycle for SimMagnetic2x2 {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let feed = ContactFeed::take_from(ctx)?;
        self.live = Some(Live {
            sampler: FeedSampler::new(feed.contacts, self.model.rate_hz),
            rng: ChaCha8Rng::seed_from_u64(feed.noise_seed),
            taxels: [TaxelState::default(); TAXELS],
            last_stamp: None,
        });
        Ok(())
    }
}

impl TactileSensor for SimMagnetic2x2 {
    fn spec(&self) -> SensorSpec {
        SensorSpec::new(
            "2x2 MLX90393 magnetic fingertip (simulated)",
            1,
            self.model.rate_hz,
        )
        .with_taxels(TAXELS, TaxelQuantity::MagneticFieldUt)
    }

    fn read(&mut self, now: Time, frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        let live = self
            .live
            .as_mut()
            .ok_or(StageError::new(ErrorKind::NotStarted, "sensor not started"))?;
        let Some(sample) = live.sampler.sample(now) else {
            return Ok(ReadStatus::NoNewData);
        };
        let Some(contact) = sample.state.fingers.first() else {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "world has no fingers",
            ));
        };
        let dt_s = live
            .last_stamp
            .map_or(0.0, |t| sample.stamp.saturating_sub(t).as_secs_f64());
        live.last_stamp = Some(sample.stamp);
        frame.stamp = sample.stamp;
        frame.sequence = sample.sequence;
        let model = &self.model;
        let applied = Vector3::new(
            contact.shear_force_n.x,
            contact.shear_force_n.y,
            contact.normal_force_n,
        );
        let shares = model.load_shares(contact.location_m);
        for (k, taxel) in frame.taxels_of_mut(0).iter_mut().enumerate() {
            let seen = model.through_skin(&mut live.taxels[k], applied * shares[k], dt_s);
            let noise =
                Vector3::from_fn(|_, _| model.noise_ut * live.rng.sample::<f64, _>(StandardNormal));
            *taxel = model.quantise(model.field_ut(k, seen) + noise);
        }
        Ok(ReadStatus::Fresh)
    }
}

gentlegrip_core::register_plugin!(MagneticModel, kind: Sensor, name: "sim_magnetic_2x2",
    paper: "gentle-grasping-magnetic-sensors (§II-A: 2×2 MLX90393 fingertip, 100 Hz)",
    equation: "B = B_rest + G·[fx, fy − c·fz, fz/(1 + fz/f_sat)] + mixing + noise, quantised; slow skin relaxation",
    summary: "simulated magnetic 2x2 fingertip: raw 3-axis field per taxel in µT",
    params: MagneticModel::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn build_checks_the_ranges_and_makes_the_2x2_sensor() {
        let files = gentlegrip_core::FileBase::WorkingDir;
        let ctx = BuildContext::new(&files);
        let sensor = MagneticModel::default()
            .build(&ctx)
            .expect("defaults build");
        let spec = sensor.spec();
        assert_eq!((spec.fingers, spec.taxels_per_finger), (1, TAXELS));
        let stalled = MagneticModel {
            rate_hz: 0.0,
            ..MagneticModel::default()
        };
        assert!(matches!(
            stalled.build(&ctx),
            Err(ParamsError::OutOfRange(_))
        ));
    }
}
