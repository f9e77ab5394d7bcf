//! The `marker_features` estimator on simulated GelSight frames: tracked
//! markers give the features the true markers give; a press spreads, a shear
//! turns, motion shows as velocity; the estimator allocates nothing per tick.
//! (Here rather than in the estimator's crate: a plugin crate may not depend
//! on another plugin, even for its tests.)
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_core::{
    CommandMode, ContactEstimator, ErrorKind, Estimates, FingerContact, GripperSpec, GripperState,
    Lifecycle, MarkerFeatures, ReadStatus, Resources, SensorSpec, StartContext, TactileFrame,
    TactileSensor, TaskContext, TickContext, Time, attach_feed,
};
use gentlegrip_experiments::gelsight_frames::FeatureStage;
use gentlegrip_gelsight::{GelSightModel, MarkerSource, SimGelSight};
use gentlegrip_marker_features::{LsdsRow, MarkerFeaturesEstimator, MarkerFeaturesParams};
use nalgebra::Vector2;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Untouched for 0.2 s, pressed to 2 N by 1 s, sheared up to Q/T = 0.8 by 2 s,
/// sliding from 2.2 s: the traction drops to a kinetic level (μ_k/μ_s = 2/3)
/// and the stick zone vanishes.
fn contact_at(ms: u64) -> FingerContact {
    let t = ms as f64 / 1000.0;
    let press = ((t - 0.2) / 0.8).clamp(0.0, 1.0);
    let shear = ((t - 1.0) / 1.0).clamp(0.0, 1.0);
    let slide = t >= 2.2;
    FingerContact {
        in_contact: press > 0.0,
        normal_force_n: 2.0 * press,
        contact_radius_m: 3e-3 * press.sqrt(),
        indentation_m: 0.6e-3 * press,
        pad_indentation_m: 0.6e-3 * press,
        shear_displacement_m: Vector2::new(0.0, if slide { 0.12e-3 } else { 0.18e-3 * shear }),
        load_ratio: if slide { 1.0 } else { 0.8 * shear },
        ..FingerContact::default()
    }
}

struct Run {
    sensor: SimGelSight,
    feed: gentlegrip_core::handoff::Publisher<gentlegrip_core::ContactState>,
    frame: TactileFrame,
    features: FeatureStage,
}

impl Run {
    fn new(source: MarkerSource) -> Run {
        let mut sensor = SimGelSight::new(GelSightModel {
            fingers: 1,
            markers: source,
            ..GelSightModel::default()
        });
        let feed = attach_feed(&mut sensor, 1, 4).unwrap();
        let spec = sensor.spec();
        Run {
            sensor,
            feed,
            frame: TactileFrame::for_spec(&spec),
            features: FeatureStage::start(&spec, &MarkerFeaturesParams::default()).unwrap(),
        }
    }

    /// Advance to `ms`; the features if a frame came.
    fn step(&mut self, ms: u64) -> Option<MarkerFeatures> {
        let t = Time::from_millis(ms);
        self.feed.publish_with(t, |s| {
            s.stamp = t;
            s.fingers[0] = contact_at(ms);
        });
        let fresh = self.sensor.read(t, &mut self.frame).unwrap() == ReadStatus::Fresh;
        let features = self.features.process(t, fresh, &self.frame).unwrap()[0];
        fresh.then_some(features)
    }
}

fn series(source: MarkerSource) -> Vec<(u64, MarkerFeatures)> {
    let mut run = Run::new(source);
    (0..=3000)
        .filter_map(|ms| run.step(ms).map(|f| (ms, f)))
        .collect()
}

#[test]
fn tracked_markers_give_the_features_of_the_true_markers() {
    let tracked = series(MarkerSource::Tracked);
    let truth = series(MarkerSource::True);
    assert_eq!(tracked.len(), truth.len());
    let (mut div, mut curl, mut vel, mut rot) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for ((_, a), (_, b)) in tracked.iter().zip(&truth) {
        assert_eq!(a.tracked_markers, 63);
        div = div.max((a.divergence - b.divergence).abs());
        curl = curl.max((a.curl - b.curl).abs());
        vel = vel.max((a.velocity_m_per_s - b.velocity_m_per_s).norm());
        rot = rot.max((a.rotation_rad - b.rotation_rad).abs());
    }
    println!(
        "largest tracked − true difference over {} frames: divergence {div:.2e}, curl {curl:.2e}, \
         velocity {:.3} mm/s, rotation {rot:.2e} rad",
        tracked.len(),
        vel * 1e3
    );
    // Tolerances: the tracker's ~0.06 px noise (3.6 µm) over a 34 px spacing is
    // a strain of ~2e-3 per marker before averaging, and over a 40 ms frame a
    // velocity of ~0.1 mm/s per marker before averaging over 63.
    assert!(div < 2e-3, "divergence {div}");
    assert!(curl < 2e-3, "curl {curl}");
    assert!(vel < 0.05e-3, "velocity {vel} m/s");
    assert!(rot < 2e-4, "rotation {rot} rad");
}

#[test]
fn a_press_spreads_the_field_a_shear_turns_it_and_the_onset_of_slip_moves_it() {
    let s = series(MarkerSource::Tracked);
    let at = |ms: u64| s.iter().find(|(t, _)| *t >= ms).unwrap().1;
    let (untouched, pressed, sheared, sliding) = (at(120), at(1000), at(2000), at(2600));
    assert!(
        pressed.divergence > 5.0 * untouched.divergence.max(1e-4),
        "{pressed:?}"
    );
    assert!(pressed.contact_fraction > 0.05 && untouched.contact_fraction == 0.0);
    assert!(pressed.entropy_bits > untouched.entropy_bits);
    assert!(
        sheared.curl > 5.0 * pressed.curl,
        "{sheared:?} vs {pressed:?}"
    );
    // The jump into gross slip at 2.2 s moves the markers within one frame.
    let onset = s
        .iter()
        .filter(|(t, _)| (2200..=2240).contains(t))
        .map(|(_, f)| f.net_velocity_m_per_s)
        .fold(0.0, f64::max);
    let held = s
        .iter()
        .filter(|(t, _)| (2000..2200).contains(t))
        .map(|(_, f)| f.net_velocity_m_per_s)
        .fold(0.0, f64::max);
    assert!(onset > 10.0 * held, "onset {onset} m/s vs held {held} m/s");
    // Steady sliding of a smooth object leaves the field still again.
    assert!(sliding.net_velocity_m_per_s < onset / 10.0);
    // The LSDS row carries the same values, velocities in pixels/s.
    let row = LsdsRow::from_features(&sliding, 320.0 / 0.0186);
    assert_eq!(row.0[5], sliding.divergence);
    assert!((row.0[2] - sliding.net_velocity_m_per_s * 320.0 / 0.0186).abs() < 1e-9);
}

#[test]
fn the_estimator_ticks_without_allocating() {
    let mut run = Run::new(MarkerSource::Tracked);
    for ms in 0..=400 {
        run.step(ms);
    }
    let (allocs, bytes) = counted(|| {
        for ms in 401..=3000 {
            run.step(ms);
        }
    });
    assert_eq!((allocs, bytes), (0, 0), "{allocs} allocation(s)");
}

#[test]
fn a_sensor_without_an_image_is_refused_at_start() {
    let spec = SensorSpec::new("taxels only", 2, 100.0).with_markers(63);
    let gripper = GripperSpec::stand_in(2, CommandMode::ForceN, 0.0, 1.0);
    let mut e = MarkerFeaturesEstimator::new(MarkerFeaturesParams::default());
    let err = e
        .start(&mut StartContext {
            sensor: &spec,
            gripper: &gripper,
            control_period: Time::from_millis(1),
            resources: &mut Resources::new(),
        })
        .unwrap_err();
    assert_eq!(err.kind(), ErrorKind::MissingResource);
    // Not started: a typed error, not a panic.
    let frame = TactileFrame::for_spec(&spec);
    let ctx = TickContext {
        now: Time::ZERO,
        period: Time::from_millis(1),
        frame_fresh: true,
        task: &TaskContext::default(),
        gripper: &GripperState::new(2),
        sensor: &spec,
        gripper_spec: &gripper,
    };
    let err = e.process(&ctx, &frame, &mut Estimates::new(2)).unwrap_err();
    assert_eq!(err.kind(), ErrorKind::NotStarted);
}
