//! Slip severity (paper 002 §2.3): a tiny synthetic fit always; the paper's
//! protocol (train v1, v2; test v3) when ../shared/data/lsds is present.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

use gentlegrip_datasets::lsds::SeverityRun;
use gentlegrip_slip_severity::forward::LstmForward;
use gentlegrip_slip_severity::train::{Kind, Settings, Trained, scores, train, windows};
use std::path::{Path, PathBuf};

fn synthetic(seed: u64, rows: usize) -> SeverityRun {
    let mut state = seed;
    let mut noise = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let mut inputs = Vec::new();
    let mut target = Vec::new();
    for i in 0..rows {
        let speed = 5.0 + 4.0 * (i as f64 * 0.2).sin();
        let mut x = [0.0; 13];
        x[2] = 3.0 * speed + noise();
        x[1] = 2.9 * speed + noise();
        for v in x.iter_mut().skip(3) {
            *v = noise();
        }
        inputs.push(x);
        target.push(speed);
    }
    SeverityRun {
        path: PathBuf::from(format!("synthetic-{seed}")),
        inputs,
        target,
    }
}

#[test]
fn both_networks_learn_a_velocity_that_the_features_carry() {
    let runs = [synthetic(1, 120), synthetic(2, 120)];
    let test = [synthetic(3, 80)];
    for kind in [Kind::Mlp, Kind::Lstm] {
        let settings = Settings {
            kind,
            epochs: 40,
            ..Settings::default()
        };
        let model = train(&runs, &settings, &|_, _, _| {}).unwrap();
        let (p, t) = model.predict(&test);
        let s = scores(&p, &t);
        println!("{kind:?}: {s:?}");
        // Predicting the mean scores R² = 0.
        assert!(s.r2 > 0.5, "{kind:?}: {s:?}");
    }
}

#[test]
fn the_papers_protocol_on_lsds() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/lsds/slip_severity");
    if !dir.is_dir() {
        println!(
            "skipped: {} is absent (LSDS is not part of the repository)",
            dir.display()
        );
        return;
    }
    let load = |f: &str| SeverityRun::load(&dir.join(f)).unwrap();
    let runs = [load("v1.csv"), load("v2.csv")];
    let test = [load("v3.csv")];
    for kind in [Kind::Lstm, Kind::Mlp] {
        let model = train(
            &runs,
            &Settings {
                kind,
                ..Settings::default()
            },
            &|_, _, _| {},
        )
        .unwrap();
        let (p, t) = model.predict(&test);
        let s = scores(&p, &t);
        let mean = t.iter().sum::<f64>() / t.len() as f64;
        let flat = scores(&vec![mean; t.len()], &t);
        println!(
            "{kind:?} on v3: {s:?} (predicting v3's own mean: MAE {:.3})",
            flat.mae
        );
        assert!(s.mae.is_finite());
    }
}

#[test]
fn the_allocation_free_forward_equals_burns_and_allocates_nothing() {
    let runs = [synthetic(4, 60)];
    let settings = Settings {
        epochs: 3,
        ..Settings::default()
    };
    let Trained::Lstm(net, scaling) = train(&runs, &settings, &|_, _, _| {}).unwrap() else {
        panic!("an LSTM was asked for");
    };
    let model = Trained::Lstm(net, scaling);
    let test = [synthetic(5, 40)];
    let (burn, _) = model.predict(&test);
    let Trained::Lstm(net, scaling) = &model else {
        unreachable!()
    };
    let mut fast = LstmForward::of(net, scaling).unwrap();
    let w = windows(&test);
    // The kernel this CPU offers, then the portable one.
    for kernel in [fast.kernel(), gentlegrip_lstm_step::Kernel::Portable] {
        fast.use_kernel(kernel);
        let mut worst = 0.0f64;
        for (window, want) in w.x.iter().zip(&burn) {
            worst = worst.max((fast.predict(window) - want).abs() / want.abs().max(1.0));
        }
        println!("{kernel:?}: largest relative difference from burn's forward: {worst:.1e}");
        assert!(worst < 1e-4, "{kernel:?}: {worst}");
    }
    let (allocs, bytes) = counted(|| {
        for window in &w.x {
            std::hint::black_box(fast.predict(window));
        }
    });
    assert_eq!((allocs, bytes), (0, 0));
}

#[test]
fn bad_settings_and_too_little_data_are_typed_errors() {
    use gentlegrip_slip_severity::SeverityError;
    let runs = [synthetic(6, 30)];
    let bad = Settings {
        epochs: 0,
        ..Settings::default()
    };
    assert!(matches!(
        train(&runs, &bad, &|_, _, _| {}),
        Err(SeverityError::Settings)
    ));
    let short = [synthetic(7, 5)];
    assert!(matches!(
        train(&short, &Settings::default(), &|_, _, _| {}),
        Err(SeverityError::TooFewWindows { windows: 1 })
    ));
}
