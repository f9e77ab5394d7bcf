//! A simulated GelSight beside closed-loop grasps: the features at a slip's
//! onset, and the render API's checks.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::Time;
use gentlegrip_experiments::ExperimentError;
use gentlegrip_experiments::gelsight_frames::{
    FeatureSample, GelSightRequest, feature_series, render,
};
use gentlegrip_gelsight::GelSightModel;
use gentlegrip_marker_features::MarkerFeaturesParams;
use gentlegrip_sim::{Catalog, Scenario};

fn run(object: &str) -> Vec<FeatureSample> {
    let config = gentlegrip_experiments::presets::get("baseline-constant-force")
        .unwrap()
        .config()
        .unwrap();
    let catalog = Catalog::builtin("default").unwrap();
    feature_series(
        &config,
        catalog.get(object).unwrap(),
        &Scenario::grasp_lift_hold(),
        &GelSightModel::default(),
        &MarkerFeaturesParams::default(),
        1,
    )
    .unwrap()
}

/// (max net velocity m/s, mean curl) of finger 0 over [from, to) seconds.
fn window(s: &[FeatureSample], from: f64, to: f64) -> (f64, f64) {
    let w: Vec<_> = s
        .iter()
        .filter(|x| (from..to).contains(&x.time.as_secs_f64()))
        .map(|x| x.features[0])
        .collect();
    assert!(!w.is_empty(), "no frame in [{from}, {to})");
    let v = w.iter().map(|f| f.net_velocity_m_per_s).fold(0.0, f64::max);
    let c = w.iter().map(|f| f.curl).sum::<f64>() / w.len() as f64;
    (v, c)
}

#[test]
fn load_raises_velocity_and_curl_but_steady_sliding_leaves_the_markers_still() {
    // The 2 N grip holds the 150 g apple; the 200 g wooden block (μ 0.5) needs
    // 1.96 N per finger and slides down the pads through the lift (2–4 s).
    let block = run("wooden-block");
    let apple = run("apple");
    let sliding = |s: &[FeatureSample]| {
        s.iter()
            .filter(|x| (3.0..3.9).contains(&x.time.as_secs_f64()))
            .all(|x| x.truth.slip_velocity_m_per_s.abs() > 1e-3)
    };
    assert!(sliding(&block), "the block slides through the lift");
    assert!(!sliding(&apple), "the apple holds");
    for (name, s) in [("wooden-block", &block), ("apple", &apple)] {
        let (v_pressed, c_pressed) = window(s, 1.5, 1.95);
        let (v_onset, _) = window(s, 1.95, 2.2);
        let (v_steady, c_steady) = window(s, 3.0, 3.9);
        println!(
            "{name}: V_net max pressed {:.3} mm/s, lift onset {:.3} mm/s, 3–3.9 s {:.3} mm/s; \
             curl mean pressed {c_pressed:.4}, 3–3.9 s {c_steady:.4}",
            v_pressed * 1e3,
            v_onset * 1e3,
            v_steady * 1e3
        );
        // LSDS's signs: net velocity and curl rise when the load comes on.
        assert!(v_onset > 10.0 * v_pressed, "{name}");
        assert!(c_steady > 5.0 * c_pressed, "{name}");
        // Steady sliding of a smooth object is a steady field (see the crate
        // docs): markers move at the onset only, unlike LSDS's slip recordings.
        assert!(v_steady < v_onset / 10.0, "{name}");
    }
}

#[test]
fn the_render_api_refuses_instants_after_the_end_and_fingers_the_hand_lacks() {
    let config = gentlegrip_experiments::presets::get("baseline-constant-force")
        .unwrap()
        .config()
        .unwrap();
    let catalog = Catalog::builtin("default").unwrap();
    let apple = catalog.get("apple").unwrap();
    let scenario = Scenario::grasp_lift_hold();
    let ask = |times: Vec<Time>, finger: usize| GelSightRequest {
        model: GelSightModel::default(),
        finger,
        times,
        seed: 1,
    };
    let late = render(
        &config,
        apple,
        &scenario,
        &ask(vec![Time::from_millis(60_001)], 0),
        &|_| {},
    );
    assert!(
        matches!(late, Err(ExperimentError::InvalidOption { ref option, .. }) if option == "at")
    );
    let finger = render(
        &config,
        apple,
        &scenario,
        &ask(vec![Time::ZERO], 2),
        &|_| {},
    );
    assert!(
        matches!(finger, Err(ExperimentError::InvalidOption { ref option, .. }) if option == "finger")
    );
    let frames = render(
        &config,
        apple,
        &scenario,
        &ask(vec![Time::from_millis(2500), Time::ZERO], 1),
        &|_| {},
    )
    .unwrap();
    assert_eq!(frames.len(), 2);
    assert_eq!(
        frames[0].time,
        Time::from_millis(2500),
        "in the order asked"
    );
    assert!(frames[0].contact.in_contact && !frames[1].contact.in_contact);
    assert!(
        frames
            .iter()
            .all(|f| f.tracked == 63 && f.tracking_rms_px < 0.2)
    );
}
