//! Our ViT against vit-pytorch's `vit_for_small_dataset.ViT` on a committed
//! fixture (`scripts/vit_fixtures.py`): the same weights, two images, the
//! shifted-patch tokens and the logits.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_burn::burn::tensor::{Tensor, TensorData};
use gentlegrip_vit::{TorchTensor, Vit, VitArchitecture, VitError, VitForward};
use serde_json::Value;
use std::collections::BTreeMap;

/// Nested lists → (shape, row-major values).
fn flatten(v: &Value) -> (Vec<usize>, Vec<f32>) {
    match v {
        Value::Array(items) => {
            let parts: Vec<(Vec<usize>, Vec<f32>)> = items.iter().map(flatten).collect();
            let mut shape = vec![items.len()];
            shape.extend(parts.first().map_or(Vec::new(), |p| p.0.clone()));
            (shape, parts.into_iter().flat_map(|p| p.1).collect())
        }
        Value::Number(n) => (Vec::new(), vec![n.as_f64().unwrap() as f32]),
        other => panic!("not a number: {other}"),
    }
}

struct Fixture {
    arch: VitArchitecture,
    weights: BTreeMap<String, TorchTensor>,
    images: (Vec<usize>, Vec<f32>),
    tokens: (Vec<usize>, Vec<f32>),
    logits: (Vec<usize>, Vec<f32>),
}

fn fixture() -> Fixture {
    let text = include_str!("fixtures/vit-small.json");
    let v: Value = serde_json::from_str(text).unwrap();
    let c = &v["config"];
    let n = |k: &str| c[k].as_u64().unwrap() as usize;
    let arch = VitArchitecture {
        image_size: n("image_size"),
        patch_size: n("patch_size"),
        channels: n("channels"),
        dim: n("dim"),
        depth: n("depth"),
        heads: n("heads"),
        dim_head: n("dim_head"),
        mlp_dim: n("mlp_dim"),
        classes: n("num_classes"),
        dropout: 0.0,
    };
    let weights = v["weights"]
        .as_object()
        .unwrap()
        .iter()
        .map(|(k, t)| {
            let (shape, values) = flatten(t);
            (k.clone(), TorchTensor { shape, values })
        })
        .collect();
    Fixture {
        arch,
        weights,
        images: flatten(&v["images"]),
        tokens: flatten(&v["tokens"]),
        logits: flatten(&v["logits"]),
    }
}

fn max_difference(ours: Vec<f32>, theirs: &[f32]) -> f32 {
    assert_eq!(ours.len(), theirs.len());
    ours.iter()
        .zip(theirs)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max)
}

#[test]
fn our_forward_equals_vit_pytorchs() {
    let f = fixture();
    let device = gentlegrip_burn::device();
    let vit = Vit::from_torch_state(&f.arch, &f.weights, "vit-small.json", &device).unwrap();
    let shape: [usize; 4] = f.images.0.clone().try_into().unwrap();
    let images = Tensor::<4>::from_data(TensorData::new(f.images.1.clone(), shape), &device);
    let tokens = vit.patch_tokens(images.clone());
    assert_eq!(tokens.dims().to_vec(), f.tokens.0);
    let d = max_difference(tokens.into_data().try_to_vec::<f32>().unwrap(), &f.tokens.1);
    eprintln!("shifted-patch tokens: largest difference {d:e}");
    assert!(d < 1e-5, "shifted-patch tokens differ by {d}");
    let logits = vit.forward(images);
    assert_eq!(logits.dims().to_vec(), f.logits.0);
    let d = max_difference(logits.into_data().try_to_vec::<f32>().unwrap(), &f.logits.1);
    eprintln!("logits: largest difference {d:e}");
    assert!(d < 1e-4, "logits differ by {d}");
    // The allocation-free forward, image by image.
    let mut fwd = VitForward::of(&vit);
    let per_image = f.images.1.len() / shape[0];
    let mut logits = vec![0.0f32; fwd.classes()];
    for (i, image) in f.images.1.chunks(per_image).enumerate() {
        fwd.forward(image, &mut logits).unwrap();
        let theirs = &f.logits.1[i * logits.len()..(i + 1) * logits.len()];
        let d = max_difference(logits.clone(), theirs);
        assert!(d < 1e-4, "image {i}: the plain forward differs by {d}");
    }
}

#[test]
fn foreign_weights_and_wrong_images_are_typed_errors() {
    let f = fixture();
    let device = gentlegrip_burn::device();
    // Another architecture: the first tensor that does not fit is named.
    let wider = VitArchitecture { dim: 24, ..f.arch };
    let e = Vit::from_torch_state(&wider, &f.weights, "vit-small.json", &device).unwrap_err();
    assert!(matches!(e, VitError::Weights { .. }), "{e}");
    assert!(e.to_string().contains("vit-small.json"), "{e}");
    let mut missing = f.weights.clone();
    missing.remove("mlp_head.1.bias");
    let e = Vit::from_torch_state(&f.arch, &missing, "x", &device).unwrap_err();
    assert!(
        e.to_string().contains("mlp_head.1.bias") && e.to_string().contains("missing"),
        "{e}"
    );
    let mut nan = f.weights.clone();
    nan.get_mut("cls_token").unwrap().values[0] = f32::NAN;
    let e = Vit::from_torch_state(&f.arch, &nan, "x", &device).unwrap_err();
    assert!(e.to_string().contains("NaN"), "{e}");
    // Sizes that make no network, and a frame of the wrong size.
    let odd = VitArchitecture {
        patch_size: 5,
        ..f.arch
    };
    assert!(matches!(
        Vit::new(&odd, &device),
        Err(VitError::Architecture(_))
    ));
    let vit = Vit::new(&f.arch, &device).unwrap();
    assert!(vit.check_image(16, 16, 3).is_ok());
    let e = vit.check_image(320, 240, 3).unwrap_err();
    assert!(e.to_string().contains("320 × 240"), "{e}");
}
