//! The simulated OptoForce: rest within noise, linear in load, 333 Hz, counts.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::registry::{self, PluginKind};
use gentlegrip_core::{
    BuildContext, ContactState, FileBase, ReadStatus, SensorParams, TactileFrame, TactileSensor,
    TaxelQuantity, Time, attach_feed,
};
use gentlegrip_optoforce::{OptoForceModel, Report, SimOptoForce};

fn run(model: OptoForceModel, normal_n: f64) -> (Vec<nalgebra::Vector3<f64>>, usize) {
    let mut s = SimOptoForce::new(model);
    let mut tx = attach_feed(&mut s, 3, 4).unwrap();
    let mut f = TactileFrame::for_spec(&s.spec());
    let mut out = Vec::new();
    let mut fresh = 0;
    for ms in 0..1000 {
        let mut st = ContactState::new(3);
        for c in &mut st.fingers {
            c.normal_force_n = normal_n;
        }
        tx.publish(Time::from_millis(ms), st);
        if s.read(Time::from_millis(ms), &mut f).unwrap() == ReadStatus::Fresh {
            fresh += 1;
            out.push(f.taxels_of(1)[0]);
        }
    }
    (out, fresh)
}

#[test]
fn samples_at_333_hz() {
    let (_, fresh) = run(OptoForceModel::default(), 0.0);
    assert!((332..=334).contains(&fresh), "{fresh} samples in 1 s");
}

#[test]
fn rest_is_within_noise_and_load_is_linear() {
    let mean =
        |v: &[nalgebra::Vector3<f64>]| v.iter().sum::<nalgebra::Vector3<f64>>() / v.len() as f64;
    let (rest, _) = run(OptoForceModel::default(), 0.0);
    assert!(mean(&rest).abs().max() < 0.01, "{:?}", mean(&rest));
    let (two, _) = run(OptoForceModel::default(), 2.0);
    let (four, _) = run(OptoForceModel::default(), 4.0);
    assert!((mean(&two).z - 2.0).abs() < 0.01 && (mean(&four).z - 4.0).abs() < 0.01);
}

#[test]
fn counts_are_whole_and_scaled() {
    // Raw counts are whole only before the low-pass stage.
    let model = OptoForceModel {
        report: Report::Counts,
        lowpass_hz: 0.0,
        ..OptoForceModel::default()
    };
    assert_eq!(
        SimOptoForce::new(model.clone()).spec().taxel_quantity,
        TaxelQuantity::Counts
    );
    let (v, _) = run(model, 1.5);
    assert!(v.iter().all(|x| x.z.fract() == 0.0));
    let mean = v.iter().map(|x| x.z).sum::<f64>() / v.len() as f64;
    assert!((mean - 150.0).abs() < 1.0, "{mean}");
}

#[test]
fn the_low_pass_stage_cuts_the_noise_and_keeps_the_mean() {
    let raw = OptoForceModel {
        lowpass_hz: 0.0,
        ..OptoForceModel::default()
    };
    let (r, _) = run(raw, 1.5);
    let (f, _) = run(OptoForceModel::default(), 1.5);
    let sd = |v: &[nalgebra::Vector3<f64>]| {
        let tail = &v[v.len() / 2..];
        let m = tail.iter().map(|x| x.z).sum::<f64>() / tail.len() as f64;
        let var = tail.iter().map(|x| (x.z - m).powi(2)).sum::<f64>() / tail.len() as f64;
        (m, var.sqrt())
    };
    let ((m_raw, sd_raw), (m_f, sd_f)) = (sd(&r), sd(&f));
    assert!((m_f - m_raw).abs() < 0.01, "{m_f} vs {m_raw}");
    // 15 Hz of a 166 Hz noise band keeps about √(15·π/2 / 166) ≈ 0.38 of white noise's σ.
    assert!(sd_f < 0.5 * sd_raw, "{sd_f} vs {sd_raw}");
}

#[test]
fn read_at_the_control_rate_the_filter_keeps_its_15_hz_response() {
    // The pipeline reads at 50 Hz; the filter must still run at 333 Hz. A 15 Hz
    // second-order Butterworth passes 90 % of a step within about 30 ms; run once
    // per 20 ms read it would cut off near 2 Hz and need about 200 ms.
    let mut s = SimOptoForce::new(OptoForceModel::default());
    let mut tx = attach_feed(&mut s, 3, 4).unwrap();
    let mut f = TactileFrame::for_spec(&s.spec());
    let step_ms = 500;
    let mut reached_ms = None;
    for ms in 0..1000 {
        let mut st = ContactState::new(3);
        for c in &mut st.fingers {
            c.normal_force_n = if ms >= step_ms { 4.0 } else { 0.0 };
        }
        tx.publish(Time::from_millis(ms), st);
        if ms % 20 == 0
            && s.read(Time::from_millis(ms), &mut f).unwrap() == ReadStatus::Fresh
            && ms >= step_ms
            && reached_ms.is_none()
            && f.taxels_of(0)[0].z >= 0.9 * 4.0
        {
            reached_ms = Some(ms - step_ms);
        }
    }
    let reached_ms = reached_ms.unwrap();
    assert!(reached_ms <= 60, "90 % of the step after {reached_ms} ms");
}

#[test]
fn a_nan_sample_is_reported_once_and_does_not_poison_the_filter() {
    // The supervisor rejects (and counts) a frame with NaN; the sensor must report
    // the glitch as NaN and recover on the next finite sample.
    let mut s = SimOptoForce::new(OptoForceModel::default());
    let mut tx = attach_feed(&mut s, 3, 4).unwrap();
    let mut f = TactileFrame::for_spec(&s.spec());
    let mut frames = Vec::new();
    for ms in 0..200 {
        let mut st = ContactState::new(3);
        for c in &mut st.fingers {
            c.normal_force_n = if ms == 100 { f64::NAN } else { 2.0 };
        }
        tx.publish(Time::from_millis(ms), st);
        if s.read(Time::from_millis(ms), &mut f).unwrap() == ReadStatus::Fresh {
            frames.push((ms, f.taxels_of(0)[0]));
        }
    }
    let bad: Vec<u64> = frames
        .iter()
        .filter(|(_, v)| !v.z.is_finite())
        .map(|(ms, _)| *ms)
        .collect();
    assert_eq!(bad, [100], "exactly the glitch frame is NaN");
    let (_, last) = frames.last().unwrap();
    assert!((last.z - 2.0).abs() < 0.05, "recovered to {}", last.z);
}

#[test]
fn registered_as_sim_optoforce_and_built_from_a_file_table() {
    let d = registry::find(PluginKind::Sensor, "sim_optoforce").unwrap();
    registry::check_descriptor(d).unwrap();
    let files = FileBase::default();
    let ctx = BuildContext::new(&files);
    let params: Box<dyn SensorParams> =
        toml::from_str("type = \"sim_optoforce\"\nfingers = 2\nreport = \"counts\"").unwrap();
    let spec = params.build(&ctx).unwrap().spec();
    assert_eq!(
        (spec.fingers, spec.taxel_quantity),
        (2, TaxelQuantity::Counts)
    );
    let too_many = OptoForceModel {
        fingers: 6,
        ..OptoForceModel::default()
    };
    assert!(
        too_many.build(&ctx).is_err(),
        "more fingers than MAX_FINGERS"
    );
}
