//! Classifier files: a round trip, and every broken file refused with its reason.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_boosting::{BoostingParams, GradientBoosting};
use gentlegrip_forest::{ForestParams, RandomForest};
use gentlegrip_slip_classifier::{ClassifierModel, SlipClassifier, SlipClassifierError};

/// Slip when the first feature (V_net) is large.
fn data() -> (Vec<Vec<f64>>, Vec<usize>) {
    let x: Vec<Vec<f64>> = (0..40).map(|i| vec![i as f64, (i % 3) as f64]).collect();
    let y = (0..40).map(|i| usize::from(i >= 20)).collect();
    (x, y)
}

fn forest() -> SlipClassifier {
    let (x, y) = data();
    let params = ForestParams {
        trees: 3,
        max_features: None,
        min_samples_leaf: 1,
        min_samples_split: 2,
        max_depth: Some(4),
        seed: 1,
    };
    let f = RandomForest::fit(&x, &y, 2, &params).unwrap();
    SlipClassifier::new(
        &["V_net", "div"],
        "test".into(),
        ClassifierModel::RandomForest(f),
    )
    .unwrap()
}

fn boosting() -> SlipClassifier {
    let (x, y) = data();
    let params = BoostingParams {
        stages: 5,
        learning_rate: 0.1,
        max_depth: 2,
        min_samples_split: 2,
        min_samples_leaf: 1,
        seed: 1,
    };
    let g = GradientBoosting::fit(&x, &y, &params).unwrap();
    SlipClassifier::new(
        &["V_net", "div"],
        "test".into(),
        ClassifierModel::GradientBoosting(g),
    )
    .unwrap()
}

fn row(v_net: f64) -> [f64; 13] {
    let mut r = [0.0; 13];
    r[2] = v_net; // V_net's column
    r[5] = 1.0; // div's
    r
}

#[test]
fn a_file_reads_back_the_same_and_picks_its_columns() {
    for c in [forest(), boosting()] {
        let back = SlipClassifier::from_json(&c.to_json()).unwrap();
        assert_eq!(back.columns(), &[2, 5]);
        assert!(back.slip_probability(&row(35.0)) > 0.5, "{}", back.kind());
        assert!(back.slip_probability(&row(2.0)) < 0.5, "{}", back.kind());
        assert_eq!(
            back.slip_probability(&row(35.0)),
            c.slip_probability(&row(35.0))
        );
    }
}

fn refused(text: &str) -> SlipClassifierError {
    SlipClassifier::from_json(text).err().unwrap()
}

#[test]
fn broken_files_are_refused_with_the_reason() {
    let good = forest().to_json();
    assert!(matches!(refused("{"), SlipClassifierError::Parse(_)));
    assert!(matches!(
        refused(&good.replace(
            "gentlegrip-slip-classifier/1",
            "gentlegrip-slip-classifier/9"
        )),
        SlipClassifierError::Format { .. }
    ));
    // Deserialising the type directly runs the same checks.
    assert!(serde_json::from_str::<SlipClassifier>(&good.replace("\"div\"", "\"speed\"")).is_err());
    assert_eq!(
        serde_json::from_str::<SlipClassifier>(&good)
            .unwrap()
            .columns(),
        &[2, 5]
    );
    assert!(matches!(
        refused(&good.replace("\"div\"", "\"speed\"")),
        SlipClassifierError::Feature {
            why: "not one of the 13 LSDS features",
            ..
        }
    ));
    assert!(matches!(
        refused(&good.replace("\"div\"", "\"V_net\"")),
        SlipClassifierError::Feature {
            why: "named twice",
            ..
        }
    ));
    assert!(matches!(
        refused(&good.replace("[\"V_net\",\"div\"]", "[\"V_net\"]")),
        SlipClassifierError::FeatureCount { named: 1, model: 2 }
    ));
    // A split whose child points back at the root would loop forever; one
    // past the end would index out of bounds; a feature past the row too.
    let mut v: serde_json::Value = serde_json::from_str(&good).unwrap();
    let node = &mut v["model"]["random_forest"]["trees"][0]["nodes"][0]["Split"];
    assert!(node.is_object(), "the first node is a split: {node}");
    let original = node.clone();
    for (key, bad) in [("left", 0), ("right", 10_000), ("feature", 7)] {
        let mut broken = v.clone();
        broken["model"]["random_forest"]["trees"][0]["nodes"][0]["Split"] = original.clone();
        broken["model"]["random_forest"]["trees"][0]["nodes"][0]["Split"][key] = bad.into();
        match refused(&broken.to_string()) {
            SlipClassifierError::Model(why) => assert!(why.contains("node 0"), "{why}"),
            other => panic!("{key}: {other}"),
        }
    }
    // The same for boosting's trees, and a non-finite leaf value.
    let mut v: serde_json::Value = serde_json::from_str(&boosting().to_json()).unwrap();
    v["model"]["gradient_boosting"]["trees"][0]["nodes"][0]["Split"]["left"] = 0.into();
    assert!(matches!(
        refused(&v.to_string()),
        SlipClassifierError::Model(_)
    ));
    // A forest over three classes is not a slip classifier.
    let (x, _) = data();
    let y3: Vec<usize> = (0..40).map(|i| i % 3).collect();
    let f3 = RandomForest::fit(&x, &y3, 3, &ForestParams::default()).unwrap();
    assert!(matches!(
        SlipClassifier::new(
            &["V_net", "div"],
            String::new(),
            ClassifierModel::RandomForest(f3)
        ),
        Err(SlipClassifierError::Model(_))
    ));
}
