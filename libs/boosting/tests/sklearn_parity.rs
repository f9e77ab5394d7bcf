//! Probabilities equal scikit-learn's GradientBoostingClassifier on the
//! committed fixtures (`scripts/boosting_fixtures.py`), and bad input is a
//! typed error.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_boosting::{BoostingError, BoostingParams, GradientBoosting};
use serde::Deserialize;

#[derive(Deserialize)]
struct Case {
    splitter_seeds: Vec<u32>,
    stages: usize,
    max_depth: usize,
    min_samples_split: usize,
    min_samples_leaf: usize,
    learning_rate: f64,
    rows: Vec<Vec<f64>>,
    labels: Vec<usize>,
    test_rows: Vec<Vec<f64>>,
    test_probabilities: Vec<f64>,
    train_probabilities: Vec<f64>,
}

#[derive(Deserialize)]
struct Fixture {
    sklearn: String,
    cases: Vec<Case>,
}

#[test]
fn probabilities_equal_scikit_learns() {
    let text = include_str!("fixtures/boosting_sklearn.json");
    let fixture: Fixture = serde_json::from_str(text).unwrap();
    let mut failed = Vec::new();
    for (k, c) in fixture.cases.iter().enumerate() {
        let params = BoostingParams {
            stages: c.stages,
            learning_rate: c.learning_rate,
            max_depth: c.max_depth,
            min_samples_split: c.min_samples_split,
            min_samples_leaf: c.min_samples_leaf,
            seed: 0,
        };
        let m = GradientBoosting::fit_with_splitter_seeds(
            &c.rows,
            &c.labels,
            &params,
            &c.splitter_seeds,
        )
        .unwrap();
        let mut worst = 0.0f64;
        for (rows, want) in [
            (&c.test_rows, &c.test_probabilities),
            (&c.rows, &c.train_probabilities),
        ] {
            for (row, p) in rows.iter().zip(want) {
                let d = (m.probability(row) - p).abs();
                worst = worst.max(d);
            }
        }
        println!(
            "case {k}: largest difference from scikit-learn {} = {worst:.2e}",
            fixture.sklearn
        );
        if worst >= 1e-9 {
            failed.push((k, worst));
        }
    }
    assert!(failed.is_empty(), "{failed:?}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let rows = vec![vec![0.0, 1.0], vec![1.0, 0.0], vec![2.0, 1.0]];
    let p = BoostingParams::default();
    assert!(matches!(
        GradientBoosting::fit(&[], &[], &p),
        Err(BoostingError::Empty { .. })
    ));
    assert!(matches!(
        GradientBoosting::fit(&rows, &[0, 1], &p),
        Err(BoostingError::Shape { .. })
    ));
    assert!(matches!(
        GradientBoosting::fit(&rows, &[0, 1, 2], &p),
        Err(BoostingError::Label { row: 2, label: 2 })
    ));
    assert!(matches!(
        GradientBoosting::fit(&rows, &[1, 1, 1], &p),
        Err(BoostingError::OneClass { label: 1 })
    ));
    let nan = vec![vec![0.0, f64::NAN], vec![1.0, 0.0]];
    assert!(matches!(
        GradientBoosting::fit(&nan, &[0, 1], &p),
        Err(BoostingError::NonFinite { row: 0, feature: 1 })
    ));
    let ragged = vec![vec![0.0, 1.0], vec![1.0]];
    assert!(matches!(
        GradientBoosting::fit(&ragged, &[0, 1], &p),
        Err(BoostingError::Shape { row: 1, .. })
    ));
    let bad_rate = BoostingParams {
        learning_rate: 0.0,
        ..p
    };
    assert!(matches!(
        GradientBoosting::fit(&rows, &[0, 1, 0], &bad_rate),
        Err(BoostingError::Setting { .. })
    ));
    // A separable set is learnt.
    let m = GradientBoosting::fit(&rows, &[0, 1, 1], &BoostingParams::default()).unwrap();
    assert_eq!(m.predict(&[0.0, 1.0]), 0);
    assert_eq!(m.predict(&[2.0, 1.0]), 1);
}
