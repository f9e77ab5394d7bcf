//! Eq 5's closed form against bisection on eq 1, its limits, and bad input.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_minimum_force::{
    ContactGeometry, GRAVITY_M_PER_S2, HoldProblem, MinimumForceError, effective_modulus_pa,
    effective_radius_m,
};

/// The least F with capacity ≥ load, by bisection (the simulator's old way).
fn bisection(p: &HoldProblem) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while p.capacity_n(hi) < p.load_n {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if p.capacity_n(mid) >= p.load_n {
            hi = mid
        } else {
            lo = mid
        }
    }
    hi
}

fn problem(e: f64, r: f64, mu: f64, tau: f64, mass: f64) -> HoldProblem {
    HoldProblem {
        geometry: ContactGeometry::new(e, r).unwrap(),
        friction: mu,
        shear_strength_pa: tau,
        load_n: mass * GRAVITY_M_PER_S2,
        jaws: 2,
    }
}

#[test]
fn the_closed_form_equals_bisection_over_the_papers_ranges() {
    // E* 10 kPa – 10 GPa, R* 1 mm – 1 m, μ 0.05 – 2, τ 0 – 1 MPa, m 1 g – 5 kg:
    // from adhesion-dominated soft contacts to friction-dominated hard ones.
    let mut worst: f64 = 0.0;
    for &e in &[1e4, 1e5, 1e6, 1e8, 1e10] {
        for &r in &[1e-3, 1e-2, 0.1, 1.0] {
            for &mu in &[0.05, 0.3, 1.0, 2.0] {
                for &tau in &[0.0, 10.0, 1e3, 1e5, 1e6] {
                    for &m in &[1e-3, 0.05, 0.5, 5.0] {
                        let p = problem(e, r, mu, tau, m);
                        let closed = p.minimum_force_n().unwrap();
                        let want = bisection(&p);
                        let rel = (closed - want).abs() / want;
                        worst = worst.max(rel);
                        assert!(
                            rel < 1e-9,
                            "E* {e} R* {r} μ {mu} τ {tau} m {m}: {closed} vs {want}"
                        );
                        // It holds, and a hair less does not.
                        assert!(p.capacity_n(closed * (1.0 + 1e-9)) >= p.load_n);
                        assert!(p.capacity_n(closed * (1.0 - 1e-6)) < p.load_n);
                    }
                }
            }
        }
    }
    println!("largest relative difference from bisection: {worst:.1e}");
}

#[test]
fn the_limits_are_friction_alone_and_adhesion_alone() {
    let g = ContactGeometry::new(1e6, 0.02).unwrap();
    let w = 0.2 * GRAVITY_M_PER_S2;
    // τ = 0: 2μF = mg.
    let friction = HoldProblem {
        geometry: g,
        friction: 0.5,
        shear_strength_pa: 0.0,
        load_n: w,
        jaws: 2,
    };
    assert!((friction.minimum_force_n().unwrap() - w / (2.0 * 0.5)).abs() < 1e-12);
    // μ = 0: 2τA(F) = mg, F = (mg / 2τc)^{3/2}.
    let adhesion = HoldProblem {
        friction: 0.0,
        shear_strength_pa: 2e3,
        ..friction
    };
    let want = (w / (2.0 * 2e3 * g.area_coefficient())).powf(1.5);
    assert!((adhesion.minimum_force_n().unwrap() - want).abs() < 1e-9 * want);
    // Tiny τ approaches the friction limit, tiny μ the adhesion one.
    let near_friction = HoldProblem {
        shear_strength_pa: 1e-9,
        ..friction
    };
    assert!((near_friction.minimum_force_n().unwrap() / (w / 1.0) - 1.0).abs() < 1e-6);
    let near_adhesion = HoldProblem {
        friction: 1e-12,
        ..adhesion
    };
    assert!((near_adhesion.minimum_force_n().unwrap() / want - 1.0).abs() < 1e-6);
    // No load needs no force; one jaw needs twice two jaws' friction force.
    assert_eq!(
        HoldProblem {
            load_n: 0.0,
            ..friction
        }
        .minimum_force_n()
        .unwrap(),
        0.0
    );
    let one = HoldProblem {
        jaws: 1,
        ..friction
    };
    assert!(
        (one.minimum_force_n().unwrap() - 2.0 * friction.minimum_force_n().unwrap()).abs() < 1e-12
    );
}

#[test]
fn effective_values_and_the_area_follow_hertz() {
    // Two equal spheres: E* = E/(2(1 − ν²)), R* = R/2.
    let e = effective_modulus_pa(1e6, 0.3, 1e6, 0.3).unwrap();
    assert!((e - 1e6 / (2.0 * (1.0 - 0.09))).abs() < 1e-6);
    assert_eq!(effective_radius_m(0.02, 0.02).unwrap(), 0.01);
    assert_eq!(effective_radius_m(f64::INFINITY, 0.02).unwrap(), 0.02);
    // a = (3FR*/4E*)^{1/3}; A = πa².
    let g = ContactGeometry::new(e, 0.01).unwrap();
    let a = (3.0 * 2.0 * 0.01 / (4.0 * e)).cbrt();
    assert!((g.area_m2(2.0) - std::f64::consts::PI * a * a).abs() < 1e-15);
    assert_eq!(g.area_m2(-1.0), 0.0);
}

#[test]
fn bad_input_is_a_typed_error() {
    let g = ContactGeometry::new(1e6, 0.02).unwrap();
    let p = HoldProblem {
        geometry: g,
        friction: 0.0,
        shear_strength_pa: 0.0,
        load_n: 1.0,
        jaws: 2,
    };
    assert_eq!(p.minimum_force_n(), Err(MinimumForceError::CannotHold));
    for bad in [
        HoldProblem {
            friction: f64::NAN,
            ..p
        },
        HoldProblem {
            friction: -0.1,
            ..p
        },
        HoldProblem {
            shear_strength_pa: f64::INFINITY,
            ..p
        },
        HoldProblem { load_n: -1.0, ..p },
        HoldProblem {
            jaws: 0,
            friction: 0.5,
            ..p
        },
    ] {
        assert!(
            matches!(
                bad.minimum_force_n(),
                Err(MinimumForceError::OutOfRange { .. })
            ),
            "{bad:?}"
        );
    }
    // Finite inputs whose answer overflows.
    let overflow = HoldProblem {
        friction: 1e-300,
        load_n: 1e10,
        ..p
    };
    assert!(matches!(
        overflow.minimum_force_n(),
        Err(MinimumForceError::NotRepresentable { .. })
    ));
    assert!(ContactGeometry::new(0.0, 0.02).is_err());
    assert!(ContactGeometry::new(1e6, f64::NAN).is_err());
    assert!(effective_modulus_pa(1e6, 0.5, 1e6, 0.3).is_err());
    assert!(effective_radius_m(f64::INFINITY, f64::INFINITY).is_err());
    assert!(effective_radius_m(0.0, 0.02).is_err());
}
