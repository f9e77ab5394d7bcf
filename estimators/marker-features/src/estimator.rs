//! The `marker_features` estimator: per finger, the features of the newest
//! camera frame against the previous one and the no-contact reference.

use gentlegrip_core::{
    BuildContext, ContactEstimator, ErrorKind, Estimates, EstimatorParams, Lifecycle,
    MarkerFeatures, MarkerSample, ParamsError, Provision, Requirement, StageError, StartContext,
    TactileFrame, TickContext, Time,
};
use gentlegrip_marker_tracker::{
    AffineField, ContactImage, ContactImageConfig, GreyFrame, MarkerNeighbours, luma_from_rgb,
};
use nalgebra::Vector2;

gentlegrip_core::params! {
    /// Parameters of [`MarkerFeaturesEstimator`] (`marker_features`). The
    /// thesis gives none of these: they are ours.
    pub struct MarkerFeaturesParams {
        /// A marker's neighbourhood for the local divergence and curl, in marker
        /// spacings (1.5 takes a square grid's 8 neighbours).
        pub neighbour_reach: f64 = 1.5 => float("spacings", 1.0, 4.0),
        /// Side of the blocks the contact fraction is judged on.
        pub block_px: usize = 8 => int("px", 1, 64),
        /// Mean absolute difference from the reference above which a block is in contact.
        pub contact_threshold: f64 = 6.0 => float("grey levels", 0.0, 255.0),
    }
}

/// The estimator: parameters and, once started, each finger's state.
pub struct MarkerFeaturesEstimator {
    params: MarkerFeaturesParams,
    fingers: Vec<FingerState>,
    width: usize,
    height: usize,
    channels: usize,
    last_sequence: Option<u64>,
}

/// One finger's memory between frames.
struct FingerState {
    neighbours: MarkerNeighbours,
    rest: Vec<[f64; 2]>,
    previous: Vec<MarkerSample>,
    reference: Vec<u8>,
    grey: Vec<u8>,
    has_reference: bool,
    has_previous: bool,
    stamp: Time,
    features: MarkerFeatures,
}

impl MarkerFeaturesEstimator {
    /// An estimator with these parameters (not started).
    pub fn new(params: MarkerFeaturesParams) -> Self {
        MarkerFeaturesEstimator {
            params,
            fingers: Vec::new(),
            width: 0,
            height: 0,
            channels: 0,
            last_sequence: None,
        }
    }
}

#[typetag::serde(name = "marker_features")]
impl EstimatorParams for MarkerFeaturesParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(MarkerFeaturesEstimator::new(self.clone())))
    }
}

impl Lifecycle for MarkerFeaturesEstimator {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let spec = ctx.sensor;
        let image = spec.image.ok_or(StageError::new(
            ErrorKind::MissingResource,
            "marker features need a camera image per finger",
        ))?;
        if image.channels != 1 && image.channels != 3 {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "marker features read grey (1 channel) or RGB (3 channel) images",
            ));
        }
        let (n, pixels) = (spec.markers_per_finger, image.width * image.height);
        self.width = image.width;
        self.height = image.height;
        self.channels = image.channels;
        self.last_sequence = None;
        self.fingers = (0..spec.fingers)
            .map(|_| FingerState {
                neighbours: MarkerNeighbours::with_capacity(n),
                rest: vec![[0.0; 2]; n],
                previous: vec![MarkerSample::default(); n],
                reference: vec![0; pixels],
                grey: vec![0; pixels],
                has_reference: false,
                has_previous: false,
                stamp: Time::ZERO,
                features: MarkerFeatures::default(),
            })
            .collect();
        Ok(())
    }

    fn reset(&mut self) {
        // The image reference stays (it is the untouched gel); the history goes.
        for f in &mut self.fingers {
            f.has_previous = false;
            f.features = MarkerFeatures::default();
        }
    }
}

impl ContactEstimator for MarkerFeaturesEstimator {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Markers(3), Requirement::Image]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![Provision::MarkerFeatures]
    }

    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        if self.fingers.is_empty() {
            return Err(StageError::new(
                ErrorKind::NotStarted,
                "estimator not started",
            ));
        }
        // A new image, not a new frame: beside a load cell the camera's frames
        // come a tenth as often as the sensor's samples.
        let fresh = self.last_sequence != Some(frame.image_sequence);
        self.last_sequence = Some(frame.image_sequence);
        for (i, (state, out)) in self
            .fingers
            .iter_mut()
            .zip(estimates.marker_features.iter_mut())
            .enumerate()
        {
            if fresh {
                let image = frame.image_of(i);
                if self.channels == 3 {
                    luma_from_rgb(image, &mut state.grey).map_err(|_| {
                        StageError::new(ErrorKind::InvalidData, "image size differs from the spec")
                    })?;
                } else {
                    state.grey.copy_from_slice(image);
                }
                state.update(
                    &self.params,
                    frame.image_stamp,
                    frame.markers_of(i),
                    self.width,
                    self.height,
                )?;
            }
            if state.has_previous {
                *out = MarkerFeatures {
                    valid: true,
                    ..state.features
                };
            }
        }
        Ok(())
    }
}

impl FingerState {
    /// Take a new frame (already in `self.grey`) with its markers.
    fn update(
        &mut self,
        p: &MarkerFeaturesParams,
        stamp: Time,
        markers: &[MarkerSample],
        width: usize,
        height: usize,
    ) -> Result<(), StageError> {
        let bad_size =
            || StageError::new(ErrorKind::InvalidData, "image size differs from the spec");
        if !self.has_reference {
            self.reference.copy_from_slice(&self.grey);
            for (r, m) in self.rest.iter_mut().zip(markers) {
                *r = [m.position_m.x, m.position_m.y];
            }
            self.neighbours.rebuild(&self.rest, p.neighbour_reach);
            self.has_reference = true;
        }
        let reference = GreyFrame::new(width, height, &self.reference).map_err(|_| bad_size())?;
        let now = GreyFrame::new(width, height, &self.grey).map_err(|_| bad_size())?;
        let cfg = ContactImageConfig {
            block_px: p.block_px,
            threshold: p.contact_threshold,
        };
        let picture = ContactImage::measure(&reference, &now, &cfg).map_err(|_| bad_size())?;
        let disp = |k: usize| {
            let d = markers[k].displacement_m;
            [d.x, d.y]
        };
        let tracked = |k: usize| markers[k].tracked;
        let strain = self.neighbours.local_strain(disp, tracked);
        let rotation =
            AffineField::fit(&self.rest, disp, tracked).map_or(0.0, |f| f.rotation_rad().abs());
        let dt = if self.has_previous {
            stamp.saturating_sub(self.stamp).as_secs_f64()
        } else {
            0.0
        };
        let (mut velocity, mut moving) = (Vector2::zeros(), 0usize);
        if dt > 0.0 {
            for (now, before) in markers.iter().zip(&self.previous) {
                if now.tracked && before.tracked {
                    velocity += (now.displacement_m - before.displacement_m) / dt;
                    moving += 1;
                }
            }
        }
        if moving > 0 {
            velocity /= moving as f64;
        }
        let last = self.features;
        let rate = |now: f64, before: f64| if dt > 0.0 { (now - before) / dt } else { 0.0 };
        self.features = MarkerFeatures {
            valid: true,
            stamp,
            frame_interval_s: dt,
            tracked_markers: markers.iter().filter(|m| m.tracked).count(),
            velocity_m_per_s: velocity,
            net_velocity_m_per_s: velocity.norm(),
            divergence: strain.divergence,
            curl: strain.curl,
            rotation_rad: rotation,
            contact_fraction: picture.fraction,
            entropy_bits: picture.entropy_bits,
            divergence_rate_per_s: rate(strain.divergence, last.divergence),
            curl_rate_per_s: rate(strain.curl, last.curl),
            rotation_rate_rad_per_s: rate(rotation, last.rotation_rad),
            contact_fraction_rate_per_s: rate(picture.fraction, last.contact_fraction),
            entropy_change_bits: if self.has_previous {
                picture.entropy_bits - last.entropy_bits
            } else {
                0.0
            },
        };
        self.previous.copy_from_slice(markers);
        self.stamp = stamp;
        self.has_previous = true;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gentlegrip_core::{
        CommandMode, GripperSpec, GripperState, ImageSpec, Resources, SensorSpec, TaskContext,
    };

    /// A 3 × 3 grid 2 mm apart, rotated by `angle` and shifted up by `shift_m`.
    fn markers(angle: f64, shift_m: f64) -> Vec<MarkerSample> {
        (0..9)
            .map(|k| {
                let p = Vector2::new((k % 3) as f64 - 1.0, (k / 3) as f64 - 1.0) * 2e-3;
                let (c, s) = (angle.cos(), angle.sin());
                let turned = Vector2::new(c * p.x - s * p.y, s * p.x + c * p.y);
                MarkerSample {
                    position_m: p,
                    displacement_m: turned - p + Vector2::new(0.0, shift_m),
                    tracked: true,
                }
            })
            .collect()
    }

    #[test]
    fn rotation_curl_and_velocity_of_a_hand_made_field() {
        let spec = SensorSpec::new("grid", 1, 25.0)
            .with_markers(9)
            .with_image(ImageSpec {
                width: 16,
                height: 16,
                channels: 1,
            });
        let gripper_spec = GripperSpec::stand_in(1, CommandMode::ForceN, 0.0, 1.0);
        let mut e = MarkerFeaturesEstimator::new(MarkerFeaturesParams::default());
        e.start(&mut StartContext {
            sensor: &spec,
            gripper: &gripper_spec,
            control_period: Time::from_millis(40),
            resources: &mut Resources::new(),
        })
        .unwrap();
        let (task, gripper) = (TaskContext::default(), GripperState::new(1));
        let mut frame = TactileFrame::for_spec(&spec);
        let mut estimates = Estimates::new(1);
        let mut step = |seq: u64, m: &[MarkerSample]| {
            frame.sequence = seq;
            frame.image_sequence = seq;
            frame.stamp = Time::from_millis(40 * seq);
            frame.image_stamp = frame.stamp;
            frame.markers_of_mut(0).copy_from_slice(m);
            let ctx = TickContext {
                now: frame.stamp,
                period: Time::from_millis(40),
                frame_fresh: true,
                task: &task,
                gripper: &gripper,
                sensor: &spec,
                gripper_spec: &gripper_spec,
            };
            e.process(&ctx, &frame, &mut estimates).unwrap();
            estimates.marker_features[0]
        };
        let first = step(0, &markers(0.0, 0.0));
        assert!(first.valid && first.net_velocity_m_per_s == 0.0);
        let f = step(1, &markers(0.01, 0.2e-3));
        // Rigid rotation by 0.01 rad: curl 2 sin θ in every neighbourhood, no divergence beyond cos θ − 1.
        assert!((f.rotation_rad - 0.01).abs() < 1e-12, "{f:?}");
        assert!((f.curl - 2.0 * 0.01f64.sin()).abs() < 1e-9, "{f:?}");
        assert!(f.divergence < 1e-4, "{f:?}");
        // The grid's mean moved 0.2 mm up in 40 ms: 5 mm/s (the rotation's mean is zero).
        assert!(
            (f.velocity_m_per_s - Vector2::new(0.0, 5e-3)).norm() < 1e-9,
            "{f:?}"
        );
        assert!((f.frame_interval_s - 0.04).abs() < 1e-12);
        assert!((f.curl_rate_per_s - f.curl / 0.04).abs() < 1e-6);
        // The same frame again (no new sequence): the same features, still valid.
        let again = step(1, &markers(0.5, 0.0));
        assert_eq!(again, f);
    }
}
