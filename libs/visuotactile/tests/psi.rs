//! ψ: the plain forward equals burn's, allocates nothing per step, training
//! lowers the loss, files round-trip and refuse another architecture.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_burn::burn::tensor::{Tensor, TensorData};
use gentlegrip_visuotactile::preprocess::{against_reference, block_luma};
use gentlegrip_visuotactile::train::{Sequence, Settings, loss, train};
use gentlegrip_visuotactile::{Architecture, Psi, PsiError, PsiForward, Trained};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// A small network for tests.
fn small() -> Architecture {
    Architecture {
        image_width: 10,
        image_height: 8,
        downsample: 2,
        conv1: 3,
        conv2: 4,
        embedding: 3,
        units: 6,
        backbone: 10,
        contrast: 5,
        theta_hidden: 7,
        ..Architecture::default()
    }
}

/// A deterministic pseudo-random value in [-1, 1].
fn noise(i: usize) -> f32 {
    let x = (i as f32 * 12.9898).sin() * 43_758.547;
    2.0 * (x - x.floor()) - 1.0
}

#[test]
fn the_plain_forward_equals_burns_and_allocates_nothing() {
    let arch = small();
    let device = gentlegrip_burn::device();
    let psi = Psi::new(&arch, &device);
    let fwd = PsiForward::of(&psi, &arch).unwrap();
    let mut state = fwd.state();
    let px = arch.image_pixels();
    let images: Vec<Vec<f32>> = (0..arch.jaws)
        .map(|j| (0..px).map(|i| noise(i + 1000 * j)).collect())
        .collect();
    // burn: embeddings, then six cell steps.
    let mut embedding = Vec::new();
    for img in &images {
        let x = Tensor::<4>::from_data(
            TensorData::new(img.clone(), [1, 1, arch.image_height, arch.image_width]),
            &device,
        );
        embedding.extend(
            psi.encoder_forward(x)
                .to_data()
                .try_to_vec::<f32>()
                .unwrap(),
        );
    }
    let mut h = Tensor::<2>::zeros([1, arch.units], &device);
    let loads = [0.4f64, 1.7];
    for step in 0..6 {
        let mut x = embedding.clone();
        x.extend(loads.iter().map(|l| (*l as f32 + 0.1 * step as f32) / 3.0));
        let x = Tensor::<2>::from_data(TensorData::new(x, [1, arch.cell_inputs()]), &device);
        let dt = Tensor::<2>::from_data(TensorData::new(vec![0.004f32], [1, 1]), &device);
        h = psi.cell_forward(x, h, dt);
    }
    let theta = [0.3f32, -0.5, 1.2, 0.0];
    let burn_score = psi
        .scores(
            h.clone(),
            Tensor::<2>::from_data(TensorData::new(theta.to_vec(), [1, 4]), &device),
        )
        .to_data()
        .try_to_vec::<f32>()
        .unwrap()[0];
    let burn_h = h.to_data().try_to_vec::<f32>().unwrap();
    // Plain, counted.
    let mut e = vec![0.0f32; arch.contrast];
    let (allocs, _) = counted(|| {
        for (j, img) in images.iter().enumerate() {
            fwd.encode(j, img, &mut state).unwrap();
        }
        for step in 0..6 {
            for (j, l) in loads.iter().enumerate() {
                fwd.set_load(j, l + 0.1 * step as f64, &mut state);
            }
            assert!(fwd.step(0.004, &mut state));
        }
        fwd.prepare_scores(&mut state);
        fwd.embed_theta(&theta, &mut state, &mut e);
    });
    assert_eq!(allocs, 0);
    for (a, b) in state.h().iter().zip(&burn_h) {
        assert!((a - b).abs() < 1e-5, "h: {a} vs {b}");
    }
    let score = fwd.score(&state, &e);
    assert!(
        (score - burn_score).abs() < 1e-5,
        "score {score} vs {burn_score}"
    );
    assert!(h_changes_with_the_image(&fwd, &images));
}

/// The embedding depends on the image (the encoder is not a constant).
fn h_changes_with_the_image(fwd: &PsiForward, images: &[Vec<f32>]) -> bool {
    let mut a = fwd.state();
    let mut b = fwd.state();
    fwd.encode(0, &images[0], &mut a).unwrap();
    let other: Vec<f32> = images[0].iter().map(|v| -v).collect();
    fwd.encode(0, &other, &mut b).unwrap();
    a.input() != b.input()
}

/// Sequences whose loads and images carry θ: the load ramps at a rate set by
/// E, the image's brightness is set by m.
fn sequences(n: usize, arch: &Architecture) -> Vec<Sequence> {
    let steps = 20;
    (0..n)
        .map(|i| {
            let e = 1e5 * (1.0 + 9.0 * ((i * 7) % n) as f64 / n as f64);
            let m = 0.02 + 0.3 * ((i * 3) % n) as f64 / n as f64;
            let loads_n = (0..steps)
                .flat_map(|t| {
                    let f = (t as f64 * e / 1e6).min(3.0) as f32;
                    [f, f]
                })
                .collect();
            let image_steps = vec![0, 10];
            let images = (0..image_steps.len() * arch.jaws * arch.image_pixels())
                .map(|k| (m * 5.0) as f32 * (1.0 + 0.1 * noise(k)))
                .collect();
            Sequence {
                dt_s: vec![0.004; steps],
                loads_n,
                image_steps,
                images,
                theta: [e, m, 0.5, 1000.0],
            }
        })
        .collect()
}

#[test]
fn training_lowers_the_loss_and_the_files_round_trip() {
    let arch = small();
    let data = sequences(16, &arch);
    let settings = Settings {
        epochs: 60,
        batch: 8,
        score_every: 5,
        learning_rate: 1e-2,
        ..Settings::default()
    };
    let untrained = train(
        &arch,
        &data,
        &Settings {
            epochs: 1,
            learning_rate: 1e-9,
            ..settings.clone()
        },
        &|_, _, _| {},
    )
    .unwrap();
    let before = loss(&untrained, &data, &settings).unwrap();
    let losses = std::sync::Mutex::new(Vec::new());
    let trained = train(&arch, &data, &settings, &|_, _, l| {
        losses.lock().unwrap().push(l)
    })
    .unwrap();
    let after = loss(&trained, &data, &settings).unwrap();
    assert_eq!(losses.lock().unwrap().len(), 60);
    assert!(after < 0.6 * before, "loss {before} → {after}");

    let dir = std::env::temp_dir().join(format!("gentlegrip-psi-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("psi.bpk");
    trained.save(&path).unwrap();
    let back = Trained::load(&path).unwrap();
    assert_eq!(back.scaling, trained.scaling);
    assert!((loss(&back, &data, &settings).unwrap() - after).abs() < 1e-6);

    // Weights for another architecture, a missing header, a bad header.
    let other = dir.join("other.bpk");
    trained.save(&other).unwrap();
    let mut header = trained.header();
    header.architecture.units += 1;
    std::fs::write(
        other.with_extension("json"),
        serde_json::to_string(&header).unwrap(),
    )
    .unwrap();
    assert!(matches!(Trained::load(&other), Err(PsiError::Weights(_))));
    std::fs::remove_file(other.with_extension("json")).unwrap();
    assert!(matches!(
        Trained::load(&other),
        Err(PsiError::Header { .. })
    ));
    std::fs::write(other.with_extension("json"), "{\"architecture\": 3}").unwrap();
    assert!(matches!(
        Trained::load(&other),
        Err(PsiError::Header { .. })
    ));
}

#[test]
fn bad_training_input_is_a_typed_error() {
    let arch = small();
    let mut data = sequences(4, &arch);
    assert!(matches!(
        train(&arch, &[], &Settings::default(), &|_, _, _| {}),
        Err(PsiError::Data(_))
    ));
    data[1].loads_n.pop();
    assert!(matches!(
        train(&arch, &data, &Settings::default(), &|_, _, _| {}),
        Err(PsiError::Data(_))
    ));
    let data = sequences(4, &arch);
    let zero = Settings {
        epochs: 0,
        ..Settings::default()
    };
    assert!(matches!(
        train(&arch, &data, &zero, &|_, _, _| {}),
        Err(PsiError::Settings(_))
    ));
    let bad = Architecture { units: 0, ..arch };
    assert!(matches!(
        train(&bad, &data, &Settings::default(), &|_, _, _| {}),
        Err(PsiError::Architecture(_))
    ));
}

#[test]
fn frames_become_block_means_against_the_reference() {
    let arch = small();
    let (w, h) = (arch.image_width * 2, arch.image_height * 2);
    // A frame grey 100 everywhere but one bright 2 × 2 block at input (1, 2).
    let mut rgb = vec![100u8; w * h * 3];
    for y in 4..6 {
        for x in 2..4 {
            let i = (y * w + x) * 3;
            rgb[i..i + 3].copy_from_slice(&[228, 228, 228]);
        }
    }
    let mut grey = vec![0.0; arch.image_pixels()];
    block_luma(&arch, &rgb, w, h, &mut grey).unwrap();
    let reference = vec![100.0; arch.image_pixels()];
    against_reference(&mut grey, &reference).unwrap();
    assert!(
        (grey[2 * arch.image_width + 1] - 2.0).abs() < 1e-4,
        "{}",
        grey[2 * arch.image_width + 1]
    );
    assert!(
        grey.iter()
            .enumerate()
            .all(|(i, v)| i == 2 * arch.image_width + 1 || v.abs() < 1e-4)
    );
    assert!(matches!(
        block_luma(&arch, &rgb, w + 1, h, &mut grey),
        Err(PsiError::Size { .. })
    ));
    assert!(matches!(
        block_luma(&arch, &rgb[1..], w, h, &mut grey),
        Err(PsiError::Size { .. })
    ));
    assert!(matches!(
        against_reference(&mut grey, &reference[1..]),
        Err(PsiError::Size { .. })
    ));
}
