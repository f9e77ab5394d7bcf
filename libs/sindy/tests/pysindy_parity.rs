//! Coefficients and derivatives equal pysindy's on the committed fixture
//! (`scripts/sindy_fixtures.py`); the paper's eq 3.4 gives its open-loop poles.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_sindy::{SindyError, SindyModel, Stlsq, finite_difference, paper002};
use serde::Deserialize;

#[derive(Deserialize)]
struct Fixture {
    t: Vec<f64>,
    x: Vec<Vec<f64>>,
    u: Vec<f64>,
    x_dot: Vec<Vec<f64>>,
    features: Vec<String>,
    coefficients: Vec<Vec<f64>>,
    features_without_interactions: Vec<String>,
    coefficients_without_interactions: Vec<Vec<f64>>,
}

fn fixture() -> Fixture {
    serde_json::from_str(include_str!("fixtures/sindy_pysindy.json")).unwrap()
}

/// The largest |ours − pysindy's| over the coefficients, after checking
/// both have the same support.
fn largest_difference(m: &SindyModel, want: &[Vec<f64>]) -> f64 {
    let mut worst = 0.0f64;
    for (i, row) in want.iter().enumerate() {
        for (k, want) in row.iter().enumerate() {
            let got = m.coefficients[(i, k)];
            assert_eq!(
                got == 0.0,
                *want == 0.0,
                "support of ({i}, {k}): {got} vs {want}"
            );
            worst = worst.max((got - want).abs());
        }
    }
    worst
}

#[test]
fn derivatives_terms_and_coefficients_equal_pysindys() {
    let f = fixture();
    let dx = finite_difference(&f.t, &f.x).unwrap();
    let worst_dx = dx
        .iter()
        .zip(&f.x_dot)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max);
    assert!(worst_dx < 1e-10, "{worst_dx}");
    let u: Vec<Vec<f64>> = f.u.iter().map(|&v| vec![v]).collect();
    let m = SindyModel::fit(&f.t, &f.x, &u, &["a", "b", "c"], &["u"], &Stlsq::default()).unwrap();
    assert_eq!(m.terms, f.features);
    let worst = largest_difference(&m, &f.coefficients);
    println!(
        "largest coefficient difference from pysindy: {worst:.1e}\n{}",
        m.equations()
    );
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn without_interactions_the_fit_equals_pysindys_too() {
    // The library paper 002's authors used (include_interaction=False).
    let f = fixture();
    let dx = finite_difference(&f.t, &f.x).unwrap();
    let u: Vec<Vec<f64>> = f.u.iter().map(|&v| vec![v]).collect();
    let m = SindyModel::fit_library(
        &f.x,
        &u,
        &dx,
        &["a", "b", "c"],
        &["u"],
        false,
        &Stlsq::default(),
    )
    .unwrap();
    assert_eq!(m.terms, f.features_without_interactions);
    let worst = largest_difference(&m, &f.coefficients_without_interactions);
    assert!(worst < 1e-8, "{worst}");
    // It reads back from JSON with its library, and a file whose terms are the
    // other library's is refused.
    let text = serde_json::to_string(&m).unwrap();
    assert_eq!(SindyModel::from_json(&text).unwrap(), m);
    let mut wrong: serde_json::Value = serde_json::from_str(&text).unwrap();
    wrong["interactions"] = true.into();
    assert!(SindyModel::from_json(&wrong.to_string()).is_err());
}

#[test]
fn eq_3_4_has_the_theses_open_loop_poles_and_eq_3_3_differs_from_it() {
    let (a, b) = paper002::eq_3_4();
    assert_eq!(b.nrows(), 7);
    let mut poles: Vec<(f64, f64)> = a
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    for want in paper002::OPEN_LOOP_POLES {
        let (k, d) = poles
            .iter()
            .enumerate()
            .map(|(k, p)| (k, (p.0 - want.0).hypot(p.1 - want.1)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!(d < 2e-4, "pole {want:?}: nearest at {d}");
        poles.remove(k);
    }
    // Eq 3.3's linear part is eq 3.4 but for three coefficients.
    let (a3, b3) = paper002::eq_3_3().linear_part();
    assert_eq!(b3, b);
    let diff: Vec<(usize, usize)> = (0..7)
        .flat_map(|i| (0..7).map(move |j| (i, j)))
        .filter(|&(i, j)| (a3[(i, j)] - a[(i, j)]).abs() > 1e-9)
        .collect();
    assert_eq!(diff, vec![(0, 6), (2, 0), (6, 2)]);
    let mut scratch = vec![0.0; 45];
    let mut out = [0.0; 7];
    paper002::eq_3_3().derivative(&[0.0; 7], &[1.0], &mut scratch, &mut out);
    assert_eq!(out, [0.0, 0.0, -0.257, 0.0, 0.0, 0.0, -0.456]);
}

#[test]
fn bad_series_are_typed_errors() {
    assert!(matches!(
        finite_difference(&[0.0, 1.0], &[vec![0.0], vec![1.0]]),
        Err(SindyError::Shape { .. })
    ));
    assert!(matches!(
        finite_difference(&[0.0, 1.0, 1.0], &[vec![0.0], vec![1.0], vec![2.0]]),
        Err(SindyError::Time { sample: 2 })
    ));
    assert!(matches!(
        finite_difference(&[0.0, 1.0, 2.0], &[vec![0.0], vec![f64::NAN], vec![2.0]]),
        Err(SindyError::NonFinite { sample: 1 })
    ));
}
