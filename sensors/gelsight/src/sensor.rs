//! The simulated GelSight Mini as a pipeline sensor (`sim_gelsight`): at 25 Hz
//! it renders each finger's frame from the simulator's contact state, runs the
//! marker tracker on it, and hands the pipeline the RGB images and the markers.
//! With a load cell (paper 003) it samples the jaw's normal force (and, with
//! `load_cell_shear`, the shear: a three-axis cell) at the load cell's rate
//! and renders a new image at each of the camera's instants
//! ([`gentlegrip_core::TactileFrame::image_stamp`] says when).

use crate::frame_tracker::FrameTracker;
use crate::model::{GelSightModel, MarkerSource};
use crate::render::{GelRenderer, RenderError};
use gentlegrip_core::TaxelQuantity;
use gentlegrip_core::{
    BuildContext, ContactFeed, ErrorKind, FeedSampler, ImageSpec, Lifecycle, MarkerSample,
    ParamsError, ReadStatus, SensorParams, SensorSpec, StageError, StartContext, TactileFrame,
    TactileSensor, Time,
};
use gentlegrip_marker_tracker::{TrackError, TrackerConfig};
use nalgebra::{Vector2, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The simulated GelSight Mini sensors (`sim_gelsight`): parameters, and once
/// started the contact feed, the renderer and one tracker per finger.
pub struct SimGelSight {
    model: GelSightModel,
    live: Option<Live>,
}

struct Live {
    sampler: FeedSampler,
    renderer: GelRenderer,
    trackers: Vec<FrameTracker>,
    markers_px: Vec<[f64; 2]>,
    /// The load cell's noise.
    rng: ChaCha8Rng,
    /// The camera's next instant.
    next_image: Time,
    /// Images taken so far.
    images: u64,
    /// The latest image, markers and stamp: a read between camera instants
    /// writes them again (the pipeline reads into alternating frames, and a
    /// read must fill every channel).
    last_images: Vec<u8>,
    last_markers: Vec<MarkerSample>,
    last_image_stamp: Time,
}

impl SimGelSight {
    /// Sensors with these parameters (not yet attached to a world; what `build` makes).
    pub fn new(model: GelSightModel) -> Self {
        SimGelSight { model, live: None }
    }
}

#[typetag::serde(name = "sim_gelsight")]
impl SensorParams for GelSightModel {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn TactileSensor>, ParamsError> {
        self.check_ranges()?;
        if self.has_load_cell() && self.load_cell_rate_hz < self.rate_hz {
            return Err(ParamsError::Invalid(format!(
                "load_cell_rate_hz {} is below the camera's rate_hz {}: the load cell sets the sample rate, so it must be at least the camera's",
                self.load_cell_rate_hz, self.rate_hz
            )));
        }
        if self.load_cell_shear && !self.has_load_cell() {
            return Err(ParamsError::Invalid(
                "load_cell_shear needs a load cell: set load_cell_rate_hz".into(),
            ));
        }
        Ok(Box::new(SimGelSight::new(self.clone())))
    }
}

/// The tracker settings for a model's frames: the defaults, with the match
/// radius kept under half the marker pitch.
pub fn tracker_config(model: &GelSightModel) -> TrackerConfig {
    let pitch_px = model.marker_pitch_m / model.pixel_m();
    let cfg = TrackerConfig::default();
    TrackerConfig {
        match_radius_px: cfg.match_radius_px.min(0.45 * pitch_px),
        ..cfg
    }
}

/// A tracker error as a stage error (a fixed message, so the tick allocates nothing).
fn track_error(e: TrackError) -> StageError {
    let message = match e {
        TrackError::WrongSize { .. } => "frame size differs from the tracker's",
        TrackError::Empty { .. } => "frame of zero width or height",
        TrackError::NoReference => "marker tracker has no reference frame",
        TrackError::NoMarkersInReference => "no marker in the untouched gel's frame",
        TrackError::AllMarkersLost { .. } => "every marker lost",
        _ => "marker tracking failed",
    };
    StageError::new(ErrorKind::InvalidData, message)
}

/// A render error as a stage error.
fn render_error(e: RenderError) -> StageError {
    let message = match e {
        RenderError::WrongSize { .. } => "image buffer size differs from the spec's",
        RenderError::InvalidContact { .. } => "contact state with a non-finite or negative value",
    };
    StageError::new(ErrorKind::InvalidData, message)
}

impl Lifecycle for SimGelSight {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let feed = ContactFeed::take_from(ctx)?;
        let m = &self.model;
        let mut renderer = GelRenderer::new(m, feed.noise_seed);
        let mut rgb = vec![0; renderer.frame_bytes()];
        let mut markers_px = vec![[0.0; 2]; m.markers_per_finger()];
        let mut trackers = Vec::with_capacity(m.fingers);
        // The reference is each finger's frame at no contact.
        for _ in 0..m.fingers {
            renderer
                .render(&Default::default(), &mut rgb, &mut markers_px)
                .map_err(render_error)?;
            let mut t = FrameTracker::new(m.width_px, m.height_px, m.pixel_m(), tracker_config(m))
                .map_err(track_error)?;
            // True markers need no tracker reference (frames too coarse for the
            // tracker, e.g. paper 003's 80 × 60, still give true markers).
            if m.markers == MarkerSource::True {
                trackers.push(t);
                continue;
            }
            let found = t.set_reference(&rgb).map_err(track_error)?;
            if found != m.markers_per_finger() {
                return Err(StageError::new(
                    ErrorKind::OutOfRange,
                    "the tracker does not find every marker of the untouched gel: marker size, \
                     darkness or pitch out of the tracker's reach",
                ));
            }
            trackers.push(t);
        }
        self.live = Some(Live {
            sampler: FeedSampler::new(feed.contacts, m.sample_rate_hz()),
            renderer,
            trackers,
            markers_px,
            rng: ChaCha8Rng::seed_from_u64(feed.noise_seed ^ 0x10AD_CE11),
            next_image: Time::ZERO,
            images: 0,
            // Kept only where images come slower than the samples.
            last_images: vec![
                0;
                usize::from(m.has_load_cell())
                    * m.fingers
                    * m.width_px
                    * m.height_px
                    * 3
            ],
            last_markers: vec![
                MarkerSample::default();
                usize::from(m.has_load_cell()) * m.fingers * m.markers_per_finger()
            ],
            last_image_stamp: Time::ZERO,
        });
        Ok(())
    }
}

impl TactileSensor for SimGelSight {
    fn spec(&self) -> SensorSpec {
        let spec = SensorSpec::new(
            if self.model.has_load_cell() {
                "GelSight Mini with load cell (simulated)"
            } else {
                "GelSight Mini (simulated)"
            },
            self.model.fingers,
            self.model.sample_rate_hz(),
        )
        .with_markers(self.model.markers_per_finger())
        .with_image(ImageSpec {
            width: self.model.width_px,
            height: self.model.height_px,
            channels: 3,
        });
        if self.model.has_load_cell() {
            spec.with_taxels(1, TaxelQuantity::ForceN)
        } else {
            spec
        }
    }

    fn read(&mut self, now: Time, frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        let live = self
            .live
            .as_mut()
            .ok_or(StageError::new(ErrorKind::NotStarted, "sensor not started"))?;
        let Some(sample) = live.sampler.sample(now) else {
            return Ok(ReadStatus::NoNewData);
        };
        let m = &self.model;
        if sample.state.fingers.len() < m.fingers {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "world has fewer fingers than sensors",
            ));
        }
        frame.stamp = sample.stamp;
        frame.sequence = sample.sequence;
        if m.has_load_cell() {
            // A load cell behind the gel: the normal force (a bending beam), or
            // all three axes (a three-axis cell).
            for (i, contact) in sample.state.fingers.iter().take(m.fingers).enumerate() {
                let mut noise = || m.load_cell_noise_n * live.rng.sample::<f64, _>(StandardNormal);
                let shear = if m.load_cell_shear {
                    Vector2::new(
                        contact.shear_force_n.x + noise(),
                        contact.shear_force_n.y + noise(),
                    )
                } else {
                    Vector2::zeros()
                };
                let normal = contact.normal_force_n + noise();
                frame.taxels_of_mut(i)[0] = Vector3::new(shear.x, shear.y, normal);
            }
            if sample.stamp < live.next_image {
                if live.images > 0 {
                    frame.images.copy_from_slice(&live.last_images);
                    frame.markers.copy_from_slice(&live.last_markers);
                    frame.image_stamp = live.last_image_stamp;
                    frame.image_sequence = live.images - 1;
                }
                return Ok(ReadStatus::Fresh);
            }
        }
        // The camera's instants: k / rate_hz, the first at the first sample.
        let period = Time::period_of_hz(m.rate_hz);
        while live.next_image <= sample.stamp {
            live.next_image += period;
        }
        frame.image_stamp = sample.stamp;
        frame.image_sequence = live.images;
        live.images += 1;
        for (i, contact) in sample.state.fingers.iter().take(m.fingers).enumerate() {
            live.renderer
                .render(contact, frame.image_of_mut(i), &mut live.markers_px)
                .map_err(render_error)?;
            let tracker = &mut live.trackers[i];
            match m.markers {
                MarkerSource::True => {
                    let rest = live.renderer.rest_markers_px();
                    for ((out, now_px), rest) in frame
                        .markers_of_mut(i)
                        .iter_mut()
                        .zip(&live.markers_px)
                        .zip(rest)
                    {
                        let (r, n) = (tracker.to_pad(*rest), tracker.to_pad(*now_px));
                        *out = MarkerSample {
                            position_m: r,
                            displacement_m: n - r,
                            tracked: true,
                        };
                    }
                }
                MarkerSource::Tracked => {
                    // Split borrows: the image is read while the markers are written.
                    let (images, markers) = frame.image_and_markers_mut(i);
                    tracker.track(images, markers).map_err(track_error)?;
                }
            }
        }
        if m.has_load_cell() {
            if live.last_images.len() != frame.images.len()
                || live.last_markers.len() != frame.markers.len()
            {
                return Err(StageError::new(
                    ErrorKind::InvalidData,
                    "frame sized for another sensor",
                ));
            }
            live.last_images.copy_from_slice(&frame.images);
            live.last_markers.copy_from_slice(&frame.markers);
            live.last_image_stamp = frame.image_stamp;
        }
        Ok(ReadStatus::Fresh)
    }
}
