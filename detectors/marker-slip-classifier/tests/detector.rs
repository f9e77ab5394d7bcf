//! `forest_slip` and `boosted_slip` on the committed LSDS models: the
//! classifier's probability from the marker features, the slip call, no
//! allocation per tick, and typed build errors.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_core::{
    BuildContext, CommandMode, DetectorParams, Estimates, FileBase, GripperSpec, GripperState,
    ImageSpec, MarkerFeatures, ParamsError, Resources, SensorSpec, SlipDetector, SlipEstimate,
    SlipState, StartContext, TactileFrame, TaskContext, TickContext, Time,
};
use gentlegrip_marker_slip_classifier::{BoostedSlipParams, ForestSlipParams};
use gentlegrip_slip_classifier::SlipClassifier;
use nalgebra::Vector2;
use std::path::PathBuf;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const PIXELS_PER_M: f64 = 17_204.3;

/// The first row of LSDS's Slip and NoSlip files (training rows of the
/// committed models: this checks the plumbing, not generalisation).
const SLIP_ROW: [f64; 13] = [
    4.159704445,
    39.88879502,
    40.10510079,
    952.5324642,
    581.5153384,
    0.062599558,
    -0.588390012,
    0.12763793,
    1.441985644,
    0.0,
    -2.675469532,
    0.152604167,
    0.557502129,
];
const NO_SLIP_ROW: [f64; 13] = [
    0.377582166,
    0.009968669,
    0.377713736,
    174.2347329,
    5.719821602,
    0.173999297,
    0.070456732,
    0.034585181,
    -0.147238039,
    0.249158326,
    -0.412552494,
    0.129088542,
    0.003731393,
];

fn model(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../models")
        .join(name)
}

/// Marker features whose LSDS row is `row` (the inverse of `LsdsRow::from_features`).
fn features_of(row: &[f64; 13], k: u64) -> MarkerFeatures {
    MarkerFeatures {
        valid: true,
        stamp: Time::from_millis(40 * k),
        frame_interval_s: 0.04,
        tracked_markers: 63,
        velocity_m_per_s: Vector2::new(row[0] / PIXELS_PER_M, -row[1] / PIXELS_PER_M),
        net_velocity_m_per_s: row[2] / PIXELS_PER_M,
        entropy_bits: row[3],
        entropy_change_bits: row[4],
        divergence: row[5],
        divergence_rate_per_s: row[6],
        curl: row[7],
        curl_rate_per_s: row[8],
        rotation_rad: row[9],
        rotation_rate_rad_per_s: row[10],
        contact_fraction: row[11],
        contact_fraction_rate_per_s: row[12],
    }
}

fn started(params: &dyn DetectorParams) -> Box<dyn SlipDetector> {
    let mut detector = params
        .build(&BuildContext::new(&FileBase::WorkingDir))
        .unwrap();
    let spec = sensor_spec();
    let gripper_spec = GripperSpec::stand_in(1, CommandMode::PositionM, 0.0, 0.05);
    detector
        .start(&mut StartContext {
            sensor: &spec,
            gripper: &gripper_spec,
            control_period: Time::from_millis(10),
            resources: &mut Resources::new(),
        })
        .unwrap();
    detector
}

fn sensor_spec() -> SensorSpec {
    SensorSpec::new("gel", 1, 25.0)
        .with_markers(63)
        .with_image(ImageSpec {
            width: 4,
            height: 4,
            channels: 3,
        })
}

/// What a tick needs besides the detector, built once.
struct Bench {
    spec: SensorSpec,
    gripper_spec: GripperSpec,
    task: TaskContext,
    gripper: GripperState,
    frame: TactileFrame,
    estimates: Estimates,
    slip: [SlipEstimate; 1],
}

impl Bench {
    fn new() -> Self {
        let spec = sensor_spec();
        Bench {
            gripper_spec: GripperSpec::stand_in(1, CommandMode::PositionM, 0.0, 0.05),
            task: TaskContext::default(),
            gripper: GripperState::new(1),
            frame: TactileFrame::for_spec(&spec),
            estimates: Estimates::new(1),
            slip: [SlipEstimate::default()],
            spec,
        }
    }

    /// Run `detector` on `features` at tick `k`; the finger's estimate.
    fn tick(
        &mut self,
        detector: &mut dyn SlipDetector,
        features: MarkerFeatures,
        k: u64,
    ) -> SlipEstimate {
        self.estimates.marker_features[0] = features;
        let ctx = TickContext {
            now: Time::from_millis(10 * k),
            period: Time::from_millis(10),
            frame_fresh: true,
            task: &self.task,
            gripper: &self.gripper,
            sensor: &self.spec,
            gripper_spec: &self.gripper_spec,
        };
        detector
            .process(&ctx, &self.frame, &self.estimates, &mut self.slip)
            .unwrap();
        self.slip[0]
    }
}

fn detectors() -> Vec<(String, Box<dyn SlipDetector>)> {
    let mut out = Vec::new();
    for set in ["all", "rates"] {
        let name = format!("lsds-slip-forest-{set}.json");
        let params = ForestSlipParams {
            model: model(&name).display().to_string(),
            ..ForestSlipParams::default()
        };
        out.push((name, started(&params)));
        let name = format!("lsds-slip-boosting-{set}.json");
        let params = BoostedSlipParams {
            model: model(&name).display().to_string(),
            ..BoostedSlipParams::default()
        };
        out.push((name, started(&params)));
    }
    out
}

#[test]
fn every_committed_model_calls_an_lsds_slip_frame_slip_and_a_still_one_not() {
    for (name, mut detector) in detectors() {
        let classifier =
            SlipClassifier::from_json(&std::fs::read_to_string(model(&name)).unwrap()).unwrap();
        let mut bench = Bench::new();
        let mut unwritten = features_of(&SLIP_ROW, 0);
        unwritten.valid = false;
        assert_eq!(
            bench.tick(detector.as_mut(), unwritten, 0).state,
            SlipState::Unknown,
            "{name}"
        );
        for (k, (row, slipping)) in [(SLIP_ROW, true), (NO_SLIP_ROW, false)]
            .into_iter()
            .enumerate()
        {
            let out = bench.tick(
                detector.as_mut(),
                features_of(&row, k as u64 + 1),
                k as u64 + 1,
            );
            let want = classifier.slip_probability(&row);
            assert!(
                (out.metric - want).abs() < 1e-9,
                "{name}: {} vs {want}",
                out.metric
            );
            assert_eq!(out.is_slipping(), slipping, "{name}: P = {}", out.metric);
            assert!((out.confidence - want.max(1.0 - want)).abs() < 1e-12);
        }
        // No contact in the frame: no call on slip.
        let mut lifted = features_of(&NO_SLIP_ROW, 9);
        lifted.contact_fraction = 0.0;
        assert_eq!(
            bench.tick(detector.as_mut(), lifted, 9).state,
            SlipState::NoContact
        );
    }
}

#[test]
fn the_tick_allocates_nothing() {
    for (name, mut detector) in detectors() {
        let mut bench = Bench::new();
        bench.tick(detector.as_mut(), features_of(&SLIP_ROW, 0), 0);
        let (allocs, bytes) = counted(|| {
            for k in 1..300u64 {
                let row = if k % 2 == 0 { SLIP_ROW } else { NO_SLIP_ROW };
                // A new frame every fourth tick; the others repeat the estimate.
                bench.tick(detector.as_mut(), features_of(&row, k / 4), k);
            }
        });
        assert_eq!((allocs, bytes), (0, 0), "{name}");
    }
}

#[test]
fn a_missing_wrong_or_broken_model_is_a_build_error() {
    let ctx_files = FileBase::WorkingDir;
    let ctx = BuildContext::new(&ctx_files);
    let err = |r: Result<Box<dyn SlipDetector>, ParamsError>| r.err().unwrap().to_string();
    assert!(err(ForestSlipParams::default().build(&ctx)).contains("train lsds-slip"));
    let missing = ForestSlipParams {
        model: "/nonexistent/forest.json".into(),
        ..ForestSlipParams::default()
    };
    assert!(missing.build(&ctx).is_err());
    // A boosting file given to the forest detector, and the other way round.
    let crossed = ForestSlipParams {
        model: model("lsds-slip-boosting-all.json").display().to_string(),
        ..ForestSlipParams::default()
    };
    assert!(err(crossed.build(&ctx)).contains("holds gradient boosting"));
    let crossed = BoostedSlipParams {
        model: model("lsds-slip-forest-all.json").display().to_string(),
        ..BoostedSlipParams::default()
    };
    assert!(err(crossed.build(&ctx)).contains("holds random forest"));
    // A file for another feature count (one name dropped from the header).
    let text = std::fs::read_to_string(model("lsds-slip-forest-rates.json")).unwrap();
    let short = text.replacen("\"vx\",", "", 1);
    let dir =
        std::env::temp_dir().join(format!("gentlegrip-slip-classifier-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("short.json");
    std::fs::write(&path, short).unwrap();
    let short = ForestSlipParams {
        model: path.display().to_string(),
        ..ForestSlipParams::default()
    };
    assert!(err(short.build(&ctx)).contains("names 7 features, the model reads 8"));
}
