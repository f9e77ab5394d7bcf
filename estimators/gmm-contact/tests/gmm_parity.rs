//! The mixture's EM matches scikit-learn's GaussianMixture started from the same point
//! (fixtures: scripts/gmm_fixtures.py, scikit-learn 1.9.1).
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_gmm_contact::gmm::{EmSettings, Mixture};

/// Relative tolerance of the parameters and absolute tolerance of the posteriors.
const TOL: f64 = 1e-6;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOL * (1.0 + b.abs())
}

#[test]
fn em_matches_scikit_learn() {
    let text = include_str!("fixtures/gmm_sklearn.json");
    let fixture: serde_json::Value = serde_json::from_str(text).unwrap();
    let cases = fixture["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 5);
    let floats = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    for (n, case) in cases.iter().enumerate() {
        let x = floats(&case["pixels"]);
        let start = Mixture::<3>::quantile_start(&x, 1e-6).unwrap();
        let m = Mixture::fit(&x, start, &EmSettings::default()).unwrap();
        assert_eq!(
            m.iterations as u64,
            case["iterations"].as_u64().unwrap(),
            "case {n}"
        );
        assert_eq!(m.converged, case["converged"].as_bool().unwrap());
        assert!(close(m.lower_bound, case["lower_bound"].as_f64().unwrap()));
        for (name, ours, theirs) in [
            ("weights", m.weights, floats(&case["weights"])),
            ("means", m.means, floats(&case["means"])),
            ("variances", m.variances, floats(&case["variances"])),
        ] {
            for k in 0..3 {
                assert!(
                    close(ours[k], theirs[k]),
                    "case {n} {name}[{k}]: {} vs {}",
                    ours[k],
                    theirs[k]
                );
            }
        }
        for (xi, post) in x.iter().zip(case["posteriors"].as_array().unwrap()) {
            let p = m.posterior(*xi);
            for (k, theirs) in floats(post).iter().enumerate() {
                assert!(
                    (p[k] - theirs).abs() < TOL,
                    "case {n}: P({k}|{xi}) {} vs {theirs}",
                    p[k]
                );
            }
        }
    }
}
