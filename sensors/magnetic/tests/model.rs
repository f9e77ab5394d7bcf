//! The simulated magnetic fingertip: rest within noise, monotone in load, coupled, relaxing.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{ContactState, ReadStatus, TactileFrame, TactileSensor, Time, attach_feed};
use gentlegrip_magnetic::{MagneticModel, SimMagnetic2x2};

fn sensor() -> (
    SimMagnetic2x2,
    gentlegrip_core::handoff::Publisher<ContactState>,
    TactileFrame,
) {
    let mut s = SimMagnetic2x2::from(MagneticModel::default());
    let tx = attach_feed(&mut s, 2, 9).unwrap();
    let frame = TactileFrame::for_spec(&s.spec());
    (s, tx, frame)
}

/// Mean field of the 4 taxels after holding `normal_n` (and `shear_n` along y) for `hold_ms`.
fn mean_field(
    s: &mut SimMagnetic2x2,
    tx: &mut gentlegrip_core::handoff::Publisher<ContactState>,
    f: &mut TactileFrame,
    t0: u64,
    normal_n: f64,
    shear_n: f64,
    hold_ms: u64,
) -> (nalgebra::Vector3<f64>, u64) {
    let mut sum = nalgebra::Vector3::zeros();
    let mut n = 0.0;
    let mut t = t0;
    for _ in 0..hold_ms {
        let mut state = ContactState::new(2);
        state.fingers[0].normal_force_n = normal_n;
        state.fingers[0].shear_force_n.y = shear_n;
        state.fingers[0].in_contact = normal_n > 0.0;
        tx.publish(Time::from_millis(t), state);
        if s.read(Time::from_millis(t), f).unwrap() == ReadStatus::Fresh && t >= t0 + hold_ms / 2 {
            sum += f.taxels_of(0).iter().sum::<nalgebra::Vector3<f64>>() / 4.0;
            n += 1.0;
        }
        t += 1;
    }
    (sum / n, t)
}

#[test]
fn at_rest_the_field_is_within_noise_of_the_rest_field() {
    let (mut s, mut tx, mut f) = sensor();
    let m = MagneticModel::default();
    let (b, _) = mean_field(&mut s, &mut tx, &mut f, 0, 0.0, 0.0, 500);
    let rest = (0..4)
        .map(|k| m.rest_field_ut(k))
        .sum::<nalgebra::Vector3<f64>>()
        / 4.0;
    // 25 samples × 4 taxels averaged: σ ≈ 1 µT / 10.
    assert!((b - rest).abs().max() < 0.6, "{b:?} vs {rest:?}");
}

#[test]
fn normal_load_moves_the_field_monotonically() {
    let (mut s, mut tx, mut f) = sensor();
    let mut t = 0;
    let mut last = f64::INFINITY;
    for load in [0.0, 0.5, 1.0, 2.0, 4.0] {
        let (b, t2) = mean_field(&mut s, &mut tx, &mut f, t, load, 0.0, 400);
        t = t2;
        assert!(
            b.z < last,
            "B_z falls as the load grows: {} at {load} N",
            b.z
        );
        last = b.z;
    }
}

#[test]
fn pressing_shows_the_skins_shear_coupling() {
    let (mut s, mut tx, mut f) = sensor();
    let (rest, t) = mean_field(&mut s, &mut tx, &mut f, 0, 0.0, 0.0, 400);
    let (pressed, _) = mean_field(&mut s, &mut tx, &mut f, t, 3.0, 0.0, 400);
    // Pure normal load, yet B_y moves: a centred 3 N contact puts 0.75 N on each
    // taxel, and the skin turns it into 0.12 × 0.75 N × 150 µT/N ≈ 13.5 µT of shear field,
    // along −y: it reads as load in the lift direction, as paper 000 §II-D describes.
    let shift = pressed.y - rest.y;
    assert!((shift + 13.5).abs() < 1.5, "{shift} µT");
}

#[test]
fn release_relaxes_slowly() {
    let (mut s, mut tx, mut f) = sensor();
    let (rest, t) = mean_field(&mut s, &mut tx, &mut f, 0, 0.0, 0.0, 300);
    let (_, t) = mean_field(&mut s, &mut tx, &mut f, t, 3.0, 0.0, 300);
    let (soon, t) = mean_field(&mut s, &mut tx, &mut f, t, 0.0, 0.0, 100);
    let (late, _) = mean_field(&mut s, &mut tx, &mut f, t + 3000, 0.0, 0.0, 400);
    // 15 % of 0.75 N per taxel lingers, decaying with 0.6 s: ≈ 25 µT some 75 ms after release.
    let lingering = rest.z - soon.z;
    assert!(
        lingering > 10.0 && lingering < 40.0,
        "just after release the dome still sees load: {lingering} µT"
    );
    assert!((late.z - rest.z).abs() < 5.0, "relaxed after seconds");
}
