//! `experiment firm-grasp` on a handful of instances: both approaches grasp
//! the same instances; Naïve commands 3 N and its servo holds it, Class Prior
//! commands its class's eq-5 force and reports the class averages as beliefs.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_class_prior::{ClassPriorParams, class_average_minimum_force_n};
use gentlegrip_class_priors::PriorCatalog;
use gentlegrip_experiments::firm_grasp::{self, Options};
use gentlegrip_experiments::no_progress;

#[test]
fn both_approaches_grasp_the_same_instances_and_command_what_they_should() {
    let opts = Options {
        objects: 6,
        seed: 4,
        catalog: "produce".into(),
        out: None,
        pipelines: None,
    };
    let r = firm_grasp::run(&opts, &no_progress).unwrap();
    assert_eq!(r.rows.len(), 3);
    assert!(r.rows.iter().all(|row| row.grasps == 6));
    let catalog = PriorCatalog::builtin("produce").unwrap();
    let params = ClassPriorParams::default();
    let naive: Vec<_> = r.grasps.iter().filter(|g| g.approach == "Naïve").collect();
    let prior: Vec<_> = r
        .grasps
        .iter()
        .filter(|g| g.approach == "Class Prior")
        .collect();
    for (n, p) in naive.iter().zip(&prior) {
        assert_eq!(n.object, p.object);
        assert_eq!(n.true_min_force_n, p.true_min_force_n);
        assert_eq!(n.end.force_n, 3.0);
        assert!(n.end.elastic_modulus_pa.is_nan());
        // The servo holds 3 N through the hold (f_g = F_min + excess), unless
        // the instance yields first (its force stops at the yield force).
        let f_g = n.true_min_force_n + n.hold_excess_n;
        if !n.bruised() {
            assert!((f_g - 3.0).abs() < 0.3, "{}: f_g {f_g}", n.object);
        } else {
            assert!(f_g < 3.0, "{}: f_g {f_g}", n.object);
        }
        let class = catalog.get(&p.class).unwrap();
        let expected = class_average_minimum_force_n(class, &params)
            .unwrap()
            .max(0.1);
        assert!((p.end.force_n - expected).abs() < 1e-12, "{}", p.object);
        assert_eq!(p.end.elastic_modulus_pa, class.elastic_modulus_pa.mean);
    }
    // Class Prior squeezes no harder than Naïve on any instance here.
    for (n, p) in naive.iter().zip(&prior) {
        assert!(p.end.force_n <= n.end.force_n + 1e-9 || p.end.force_n > 3.0);
    }
    let (naive_row, prior_row) = (&r.rows[0], &r.rows[1]);
    assert!(naive_row.mape_elastic_modulus_pct.is_nan());
    assert!(
        prior_row.mape_elastic_modulus_pct.is_finite() && prior_row.mape_elastic_modulus_pct > 0.0
    );
    assert!(naive_row.mape_force_pct.is_finite());
    // The filter believes something finite about every instance and moves off
    // the class average.
    let ours: Vec<_> = r.grasps.iter().filter(|g| g.approach == "Ours").collect();
    assert_eq!(ours.len(), 6);
    for (o, p) in ours.iter().zip(&prior) {
        assert!(
            o.end.force_n.is_finite() && o.end.force_n > 0.0,
            "{}",
            o.object
        );
        assert!(o.end.elastic_modulus_pa.is_finite() && o.end.mass_kg > 0.0);
        assert_ne!(o.end.elastic_modulus_pa, p.end.elastic_modulus_pa);
    }
    assert_eq!(r.example.len(), 3, "one trace per approach");
    assert!(r.example.iter().all(|(_, t)| t.len() > 100));
}

#[test]
fn a_bad_prior_catalog_is_refused_before_any_grasp() {
    let opts = Options {
        objects: 2,
        seed: 1,
        catalog: "/nonexistent/priors.toml".into(),
        out: None,
        pipelines: None,
    };
    let e = firm_grasp::run(&opts, &no_progress)
        .unwrap_err()
        .to_string();
    assert!(e.contains("priors.toml"), "{e}");
}
