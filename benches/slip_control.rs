//! Paper 002's per-tick control work on one finger, without the camera
//! image's statistics (`gelsight/features-63-markers` times those, once per
//! new frame):
//!
//! - `slip_control/row-forest-lqr`: the marker features as an LSDS row, the
//!   committed rate-feature forest's P(slip), the eq 3.2 state and one
//!   `slip_lqr` input (feedforward on);
//! - `slip_control/row-boosting-lqr`: the same with the committed
//!   all-feature boosting model;
//! - `slip_control/strain-forest-lqr`: with the marker field's strain
//!   (63 markers, 8-neighbour affine fits) computed first;
//! - `slip_control/severity-lstm-window`: one window (5 frames × 13
//!   features) through the committed severity LSTM.
//!
//! Budgets (issue 14): ≤ 5 µs for features + classifier + LQR step, ≤ 20 µs
//! for one LSTM window.

use criterion::{Criterion, criterion_group, criterion_main};
use gentlegrip_core::{MarkerFeatures, SlipSeverity, Time};
use gentlegrip_datasets::lsds::LsdsRow;
use gentlegrip_inversion::SmoothRamp;
use gentlegrip_marker_tracker::MarkerNeighbours;
use gentlegrip_sindy::paper002;
use gentlegrip_slip_classifier::SlipClassifier;
use gentlegrip_slip_lqr::{SlipPlan, slip_state};
use gentlegrip_slip_severity::forward::LstmForward;
use gentlegrip_slip_severity::train::Trained;
use nalgebra::Vector2;
use std::hint::black_box;

fn classifier(name: &str) -> Option<SlipClassifier> {
    let path = gentlegrip_experiments::presets::source_tree_folder()
        .join("../models")
        .join(name);
    let text = std::fs::read_to_string(&path).ok()?;
    SlipClassifier::from_json(&text).ok()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("slip_control");
    let (a, b) = paper002::eq_3_4();
    let Ok(plan) = SlipPlan::design(&a, &b, 1.0, 0.01, SmoothRamp::paper002(), true, 15.0, 0.002)
    else {
        return;
    };
    let features = MarkerFeatures {
        valid: true,
        stamp: Time::from_millis(40),
        frame_interval_s: 0.04,
        tracked_markers: 63,
        velocity_m_per_s: Vector2::new(1e-4, -2e-3),
        net_velocity_m_per_s: 2e-3,
        divergence: 0.17,
        curl: 0.03,
        rotation_rad: 0.01,
        contact_fraction: 0.13,
        entropy_bits: 174.0,
        divergence_rate_per_s: 0.07,
        curl_rate_per_s: -0.15,
        rotation_rate_rad_per_s: -0.4,
        contact_fraction_rate_per_s: 0.004,
        entropy_change_bits: 5.7,
    };
    let severity = SlipSeverity {
        valid: true,
        stamp: features.stamp,
        velocity: 2.0,
        severity: 0.2,
    };
    let step = |classifier: &SlipClassifier, f: &MarkerFeatures, t: f64| {
        let row = LsdsRow::from_features(f, 17_204.3).0;
        let p = classifier.slip_probability(&row);
        let x = slip_state(f, &severity);
        (p, plan.input(t, &x))
    };
    for (name, file) in [
        ("row-forest-lqr", "lsds-slip-forest-rates.json"),
        ("row-boosting-lqr", "lsds-slip-boosting-all.json"),
    ] {
        let Some(classifier) = classifier(file) else {
            eprintln!("skipped slip_control/{name}: no {file}");
            continue;
        };
        let mut t = 0.0;
        group.bench_function(name, |b| {
            b.iter(|| {
                t = (t + 0.02) % 20.0;
                black_box(step(&classifier, black_box(&features), t))
            })
        });
    }
    if let Some(classifier) = classifier("lsds-slip-forest-rates.json") {
        // A 7 × 9 grid at 2 mm, displaced by a small shear and a spread.
        let rest: Vec<[f64; 2]> = (0..63)
            .map(|k| [(k % 9) as f64 * 2e-3, (k / 9) as f64 * 2e-3])
            .collect();
        let shifted: Vec<[f64; 2]> = rest
            .iter()
            .map(|p| [1e-5 + 0.01 * (p[0] - 8e-3), -2e-5 + 0.01 * (p[1] - 6e-3)])
            .collect();
        let neighbours = MarkerNeighbours::new(&rest, 1.5);
        let mut t = 0.0;
        group.bench_function("strain-forest-lqr", |b| {
            b.iter(|| {
                t = (t + 0.02) % 20.0;
                let strain = neighbours.local_strain(|k| shifted[k], |_| true);
                let f = MarkerFeatures {
                    divergence: strain.divergence,
                    curl: strain.curl,
                    ..features
                };
                black_box(step(&classifier, &f, t))
            })
        });
    }
    let weights =
        gentlegrip_experiments::presets::source_tree_folder().join("../models/lsds-severity.bpk");
    match Trained::load(&weights) {
        Ok(Trained::Lstm(net, scaling)) => {
            if let Some(mut forward) = LstmForward::of(&net, &scaling) {
                let row = LsdsRow::from_features(&features, 17_204.3).0;
                let window = [row; 5];
                group.bench_function("severity-lstm-window", |b| {
                    b.iter(|| black_box(forward.predict(black_box(&window))))
                });
            }
        }
        _ => eprintln!(
            "skipped slip_control/severity-lstm-window: no LSTM at {}",
            weights.display()
        ),
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
