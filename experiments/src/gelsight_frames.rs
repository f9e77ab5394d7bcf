//! GelSight frames of a simulated grasp: run a pipeline on an object through a
//! scenario and, at chosen instants, render what a GelSight Mini on one of the
//! fingers would see, with the marker tracker's result against the true
//! markers. What `gentlegrip render gelsight` prints and writes.
//!
//! The frames show the world's contact state whatever sensor the pipeline
//! reads, so any preset can be looked at through a GelSight.

use crate::error::{ExperimentError, Result};
use crate::experiment::{Progress, ProgressFn};
use gentlegrip_core::{
    CommandMode, ContactEstimator, Estimates, FingerContact, GripperSpec, GripperState, Lifecycle,
    MarkerFeatures, MarkerSample, PipelineConfig, ReadStatus, Resources, SensorSpec, StartContext,
    TactileFrame, TactileSensor, TaskContext, TickContext, Time, attach_feed,
};
use gentlegrip_gelsight::camera::{CameraError, CameraFrame, GelSightCamera};
use gentlegrip_gelsight::{FrameTracker, GelRenderer, GelSightModel, SimGelSight, tracker_config};
use gentlegrip_marker_features::{MarkerFeaturesEstimator, MarkerFeaturesParams};
use gentlegrip_marker_tracker::{MarkerState, MarkerTracker, TrackSummary};
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun, Truth};

/// One rendered instant.
#[derive(Debug, Clone)]
pub struct GelSightMoment {
    /// The instant, on the scenario's clock.
    pub time: Time,
    /// The finger's contact state the frame shows.
    pub contact: FingerContact,
    /// The world's ground truth at that instant.
    pub truth: Truth,
    /// The RGB frame, row-major, 3 bytes per pixel.
    pub rgb: Vec<u8>,
    /// The true marker positions, pixels.
    pub true_markers_px: Vec<[f64; 2]>,
    /// Markers the tracker found.
    pub tracked: usize,
    /// RMS distance of the tracked markers from the true ones, pixels.
    pub tracking_rms_px: f64,
    /// Largest true marker displacement from rest, pixels.
    pub max_displacement_px: f64,
    /// The markers' rest positions, pixels.
    pub rest_markers_px: Vec<[f64; 2]>,
}

/// What to render.
#[derive(Debug, Clone)]
pub struct GelSightRequest {
    /// The sensor's parameters.
    pub model: GelSightModel,
    /// The finger the sensor sits on.
    pub finger: usize,
    /// The instants, in any order (each at most the scenario's length).
    pub times: Vec<Time>,
    /// Seed of the simulation and of the camera noise.
    pub seed: u64,
}

/// Every frame instant of the sensor's rate from 0 to `end` (a video's times).
pub fn frame_times(model: &GelSightModel, end: Time) -> Vec<Time> {
    let period = Time::period_of_hz(model.rate_hz).as_nanos().max(1);
    (0..=end.as_nanos() / period)
        .map(|k| Time::from_nanos(k * period))
        .collect()
}

/// Run `config` on `object` through `scenario` and render the requested instants.
pub fn render(
    config: &PipelineConfig,
    object: &ObjectSpec,
    scenario: &Scenario,
    request: &GelSightRequest,
    progress: &ProgressFn<'_>,
) -> Result<Vec<GelSightMoment>> {
    let m = &request.model;
    m.check_ranges()
        .map_err(|e| ExperimentError::InvalidOption {
            option: "model".into(),
            why: e.to_string(),
        })?;
    let end = scenario.duration();
    if let Some(late) = request.times.iter().find(|t| **t > end) {
        return Err(ExperimentError::InvalidOption {
            option: "at".into(),
            why: format!(
                "{} s is after the end of scenario `{}` ({} s)",
                late.as_secs_f64(),
                scenario.name,
                end.as_secs_f64()
            ),
        });
    }
    let mut sim = SimRun::new(config, object.clone(), scenario.clone(), request.seed)?;
    let fingers = sim.contacts().fingers.len();
    if request.finger >= fingers {
        return Err(ExperimentError::InvalidOption {
            option: "finger".into(),
            why: format!(
                "{} is not a finger of this hand (0..{fingers})",
                request.finger
            ),
        });
    }
    let mut renderer = GelRenderer::new(m, request.seed);
    let mut rgb = vec![0; renderer.frame_bytes()];
    let mut truth_px = vec![[0.0; 2]; m.markers_per_finger()];
    let mut markers = vec![MarkerSample::default(); m.markers_per_finger()];
    let fail = |why: String| ExperimentError::Data {
        origin: "GelSight model".into(),
        why,
    };
    let mut tracker = FrameTracker::new(m.width_px, m.height_px, m.pixel_m(), tracker_config(m))
        .map_err(|e| fail(e.to_string()))?;
    renderer
        .render(&FingerContact::default(), &mut rgb, &mut truth_px)
        .map_err(|e| fail(e.to_string()))?;
    tracker
        .set_reference(&rgb)
        .map_err(|e| fail(e.to_string()))?;
    let rest = renderer.rest_markers_px().to_vec();

    // The tracker follows the markers frame by frame at the sensor's rate, as
    // on the real stream, so it sees every instant the sensor would up to the
    // last one asked for; the requested instants are rendered in between.
    let last = request.times.iter().copied().max().unwrap_or(Time::ZERO);
    let mut instants: Vec<(Time, Option<usize>)> = frame_times(m, last)
        .into_iter()
        .map(|t| (t, None))
        .chain(request.times.iter().enumerate().map(|(i, &t)| (t, Some(i))))
        .collect();
    instants.sort_by_key(|&(t, asked)| (t, asked.is_some()));
    let mut out: Vec<Option<GelSightMoment>> = vec![None; request.times.len()];
    let total = instants.len() as u64;
    for (done, &(at, asked)) in instants.iter().enumerate() {
        while sim.truth().now < at && !sim.finished() {
            sim.step();
        }
        let contact = sim.contacts().fingers[request.finger];
        renderer
            .render(&contact, &mut rgb, &mut truth_px)
            .map_err(|e| fail(e.to_string()))?;
        tracker
            .track(&rgb, &mut markers)
            .map_err(|e| fail(e.to_string()))?;
        if let Some(i) = asked {
            let tracker = tracker.tracker();
            out[i] = Some(moment(
                at,
                contact,
                *sim.truth(),
                &rgb,
                &truth_px,
                &rest,
                tracker,
            ));
        }
        if done % 16 == 0 || done as u64 + 1 == total {
            progress(Progress {
                done: done as u64 + 1,
                total,
                label: "rendering",
                detail: "",
            });
        }
    }
    sim.stop();
    Ok(out.into_iter().flatten().collect())
}

/// The moment's record: the frame, and the tracker's result against the true markers.
fn moment(
    time: Time,
    contact: FingerContact,
    truth: Truth,
    rgb: &[u8],
    truth_px: &[[f64; 2]],
    rest: &[[f64; 2]],
    tracker: &MarkerTracker,
) -> GelSightMoment {
    let field = tracker.field();
    let (mut tracked, mut sq) = (0usize, 0.0);
    for ((state, p), t) in field.states().iter().zip(field.positions()).zip(truth_px) {
        if *state == MarkerState::Tracked {
            sq += (p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2);
            tracked += 1;
        }
    }
    let max_displacement_px = truth_px
        .iter()
        .zip(rest)
        .map(|(t, r)| (t[0] - r[0]).hypot(t[1] - r[1]))
        .fold(0.0, f64::max);
    GelSightMoment {
        time,
        contact,
        truth,
        rgb: rgb.to_vec(),
        true_markers_px: truth_px.to_vec(),
        tracked,
        tracking_rms_px: if tracked > 0 {
            (sq / tracked as f64).sqrt()
        } else {
            f64::NAN
        },
        max_displacement_px,
        rest_markers_px: rest.to_vec(),
    }
}

/// Frames side by side, left to right, with `gap_px` white columns between.
pub fn strip(frames: &[&[u8]], width: usize, height: usize, gap_px: usize) -> (usize, Vec<u8>) {
    let n = frames.len();
    let total_w = n * width + n.saturating_sub(1) * gap_px;
    let mut out = vec![255; total_w * height * 3];
    for (k, f) in frames.iter().enumerate() {
        let x0 = k * (width + gap_px);
        for y in 0..height {
            let src = &f[3 * y * width..3 * (y + 1) * width];
            let at = 3 * (y * total_w + x0);
            out[at..at + 3 * width].copy_from_slice(src);
        }
    }
    (total_w, out)
}

/// One camera frame's marker features during a grasp.
#[derive(Debug, Clone)]
pub struct FeatureSample {
    /// The frame's instant.
    pub time: Time,
    /// Per finger with a sensor.
    pub features: Vec<MarkerFeatures>,
    /// The world's ground truth at that instant.
    pub truth: Truth,
}

/// Run `config` on `object` through `scenario` with a simulated GelSight
/// (`model`) on every finger it names, looking at the grasp from the side:
/// the sensor and the `marker_features` estimator run on the world's contact
/// state, outside the pipeline (which keeps its own sensor). One sample per
/// camera frame.
pub fn feature_series(
    config: &PipelineConfig,
    object: &ObjectSpec,
    scenario: &Scenario,
    model: &GelSightModel,
    params: &MarkerFeaturesParams,
    seed: u64,
) -> Result<Vec<FeatureSample>> {
    let mut sim = SimRun::new(config, object.clone(), scenario.clone(), seed)?;
    let hand_fingers = sim.contacts().fingers.len();
    let model = GelSightModel {
        fingers: model.fingers.min(hand_fingers),
        ..model.clone()
    };
    let mut sensor = SimGelSight::new(model);
    let mut feed = attach_feed(&mut sensor, hand_fingers, seed)?;
    let spec = sensor.spec();
    let mut features = FeatureStage::start(&spec, params)?;
    let mut frame = TactileFrame::for_spec(&spec);
    let mut out = Vec::new();
    while !sim.finished() {
        sim.step();
        let now = sim.truth().now;
        let contacts = sim.contacts();
        feed.publish_with(now, |s| s.copy_from(contacts));
        if sensor.read(now, &mut frame)? == ReadStatus::Fresh {
            out.push(FeatureSample {
                time: now,
                features: features.process(now, true, &frame)?.to_vec(),
                truth: *sim.truth(),
            });
        }
    }
    sim.stop();
    Ok(out)
}

/// The `marker_features` estimator run outside a pipeline, on frames a caller
/// reads itself (a simulated sensor beside a grasp, a camera recording, a test).
pub struct FeatureStage {
    estimator: MarkerFeaturesEstimator,
    spec: SensorSpec,
    gripper_spec: GripperSpec,
    task: TaskContext,
    gripper: GripperState,
    estimates: Estimates,
}

impl FeatureStage {
    /// The estimator with `params`, started for frames of `spec`.
    pub fn start(spec: &SensorSpec, params: &MarkerFeaturesParams) -> Result<Self> {
        let fingers = spec.fingers;
        let gripper_spec = GripperSpec::stand_in(fingers, CommandMode::ForceN, 0.0, 1.0);
        let mut estimator = MarkerFeaturesEstimator::new(params.clone());
        estimator.start(&mut StartContext {
            sensor: spec,
            gripper: &gripper_spec,
            control_period: Time::from_millis(1),
            resources: &mut Resources::new(),
        })?;
        Ok(FeatureStage {
            estimator,
            spec: spec.clone(),
            gripper_spec,
            task: TaskContext::default(),
            gripper: GripperState::new(fingers),
            estimates: Estimates::new(fingers),
        })
    }

    /// One tick on `frame` at `now` (`frame_fresh`: whether it is new this
    /// tick); every finger's features. Allocation-free.
    pub fn process(
        &mut self,
        now: Time,
        frame_fresh: bool,
        frame: &TactileFrame,
    ) -> Result<&[MarkerFeatures]> {
        let ctx = TickContext {
            now,
            period: Time::from_millis(1),
            frame_fresh,
            task: &self.task,
            gripper: &self.gripper,
            sensor: &self.spec,
            gripper_spec: &self.gripper_spec,
        };
        self.estimator.process(&ctx, frame, &mut self.estimates)?;
        Ok(&self.estimates.marker_features)
    }
}

/// One camera frame's features.
#[derive(Debug, Clone)]
pub struct CameraSample {
    /// The frame's stamp and number.
    pub frame: CameraFrame,
    /// The features.
    pub features: MarkerFeatures,
    /// Markers tracked, lost and merged in the frame.
    pub track: TrackSummary,
}

/// The marker features of every frame of `camera` (a recording, or a live
/// camera until `max_frames`): the first frame is the reference and must show
/// the gel untouched; `gel_width_m` is the width the frame shows (GelSight
/// Mini: 18.6 mm).
pub fn camera_features(
    camera: &mut dyn GelSightCamera,
    gel_width_m: f64,
    params: &MarkerFeaturesParams,
    max_frames: usize,
) -> Result<Vec<CameraSample>> {
    let image = camera.image_spec();
    let camera_error = |e: CameraError| ExperimentError::Data {
        origin: "camera".into(),
        why: e.to_string(),
    };
    let track_error = |e: gentlegrip_marker_tracker::TrackError| ExperimentError::Data {
        origin: "camera frames".into(),
        why: e.to_string(),
    };
    let mut rgb = vec![0; image.bytes()];
    let Some(first) = camera.next_frame(&mut rgb).map_err(camera_error)? else {
        return Ok(Vec::new());
    };
    let pixel_m = gel_width_m / image.width as f64;
    let pitch_guess = GelSightModel::default();
    let mut tracker = FrameTracker::new(
        image.width,
        image.height,
        pixel_m,
        tracker_config(&GelSightModel {
            gel_width_m,
            width_px: image.width,
            ..pitch_guess
        }),
    )
    .map_err(track_error)?;
    let markers = tracker.set_reference(&rgb).map_err(track_error)?;
    let spec = SensorSpec::new("GelSight camera", 1, 25.0)
        .with_markers(markers)
        .with_image(image);
    let mut features = FeatureStage::start(&spec, params)?;
    let mut frame = TactileFrame::for_spec(&spec);
    let mut out = Vec::new();
    let mut next = Some(first);
    while let Some(info) = next {
        frame.image_of_mut(0).copy_from_slice(&rgb);
        frame.stamp = info.stamp;
        frame.sequence = info.sequence;
        frame.image_stamp = info.stamp;
        frame.image_sequence = info.sequence;
        let (img, marks) = frame.image_and_markers_mut(0);
        let track = tracker.track(img, marks).map_err(track_error)?;
        out.push(CameraSample {
            frame: info,
            features: features.process(info.stamp, true, &frame)?[0],
            track,
        });
        if out.len() >= max_frames {
            break;
        }
        next = camera.next_frame(&mut rgb).map_err(camera_error)?;
    }
    Ok(out)
}

/// Draw each marker's displacement into `rgb` (`width` pixels wide) as a line
/// from its rest position to rest + `gain` × displacement, in `colour`: marker
/// motion of a few pixels made visible in a picture.
pub fn draw_displacements(
    rgb: &mut [u8],
    width: usize,
    rest: &[[f64; 2]],
    now: &[[f64; 2]],
    gain: f64,
    colour: [u8; 3],
) {
    let height = rgb.len() / (3 * width.max(1));
    for (r, n) in rest.iter().zip(now) {
        let (dx, dy) = ((n[0] - r[0]) * gain, (n[1] - r[1]) * gain);
        let steps = dx.abs().max(dy.abs()).ceil().max(1.0) as usize;
        for k in 0..=steps {
            let f = k as f64 / steps as f64;
            let (x, y) = ((r[0] + f * dx).round(), (r[1] + f * dy).round());
            if x >= 0.0 && y >= 0.0 && (x as usize) < width && (y as usize) < height {
                let at = 3 * (y as usize * width + x as usize);
                rgb[at..at + 3].copy_from_slice(&colour);
            }
        }
    }
}
