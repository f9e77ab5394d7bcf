//! The Wilcoxon signed-rank test against scipy's (fixtures from scripts/wilcoxon_fixtures.py).
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_sim::stats::wilcoxon_signed_rank;

#[derive(serde::Deserialize)]
struct Case {
    x: Vec<f64>,
    y: Vec<f64>,
    method: String,
    statistic: f64,
    p: f64,
}

#[derive(serde::Deserialize)]
struct Fixtures {
    cases: Vec<Case>,
}

#[test]
fn matches_scipy() {
    let f: Fixtures = serde_json::from_str(include_str!("fixtures/wilcoxon.json")).unwrap();
    assert_eq!(f.cases.len(), 6);
    for c in &f.cases {
        let w = wilcoxon_signed_rank(&c.x, &c.y).unwrap();
        assert_eq!(w.exact, c.method == "exact", "{}", c.method);
        assert!(
            (w.statistic - c.statistic).abs() < 1e-9,
            "W {} vs {}",
            w.statistic,
            c.statistic
        );
        assert!(
            (w.p_value - c.p).abs() < 1e-6 * c.p.max(1e-3),
            "p {} vs {} ({})",
            w.p_value,
            c.p,
            c.method
        );
    }
}

#[test]
fn degenerate_inputs() {
    assert!(
        wilcoxon_signed_rank(&[1.0, 2.0], &[1.0, 2.0]).is_none(),
        "no non-zero difference"
    );
    assert!(
        wilcoxon_signed_rank(&[1.0], &[1.0, 2.0]).is_none(),
        "lengths differ"
    );
}
