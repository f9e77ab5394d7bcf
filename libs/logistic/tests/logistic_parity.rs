//! The fit matches scikit-learn's LogisticRegression on standardised features
//! (fixtures: scripts/logistic_fixtures.py, scikit-learn 1.9.1).
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_logistic::{LogisticModel, LogisticParams};

#[test]
fn fit_matches_scikit_learn() {
    let fixture: serde_json::Value =
        serde_json::from_str(include_str!("fixtures/logistic_sklearn.json")).unwrap();
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 3);
    let floats = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    for (n, case) in cases.iter().enumerate() {
        let rows: Vec<Vec<f64>> = case["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(floats)
            .collect();
        let labels: Vec<bool> = case["labels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_bool().unwrap())
            .collect();
        let params = LogisticParams {
            c: case["c"].as_f64().unwrap(),
            ..LogisticParams::default()
        };
        let m = LogisticModel::fit(&rows, &labels, &params).unwrap();
        for (a, b) in m.weights.iter().zip(floats(&case["weights"])) {
            assert!(
                (a - b).abs() < 1e-6 * (1.0 + b.abs()),
                "case {n}: weight {a} vs {b}"
            );
        }
        let b = case["intercept"].as_f64().unwrap();
        assert!(
            (m.intercept - b).abs() < 1e-6 * (1.0 + b.abs()),
            "case {n}: intercept {} vs {b}",
            m.intercept
        );
        for (row, want) in rows.iter().zip(floats(&case["probabilities"])) {
            assert!(
                (m.probability(row) - want).abs() < 1e-7,
                "case {n}: probability"
            );
        }
    }
}
