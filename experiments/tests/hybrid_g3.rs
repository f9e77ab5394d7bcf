//! `experiment hybrid-g3` on two objects: every arm runs on the same objects,
//! and the seed reaches G3 as designed — the paper's f_0 from the released
//! noise, the class prior's F_min, or the filter's moving estimate.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_class_prior::{ClassPriorParams, class_average_minimum_force_n};
use gentlegrip_class_priors::PriorCatalog;
use gentlegrip_experiments::hybrid_g3::{self, ARMS, BASELINE_ARM, HYBRID_ARM, PRIOR_ARM};
use gentlegrip_experiments::no_progress;
use gentlegrip_sim::{Catalog, PhaseKind, Scenario, SimRun, TraceRow};

/// The commanded force at `t_s` (the first row at or after it), N.
fn target_at(trace: &[TraceRow], t_s: f64) -> f64 {
    trace
        .iter()
        .find(|r| r.t_s >= t_s)
        .map_or(f64::NAN, |r| r.target_force_n)
}

#[test]
fn every_arm_runs_on_the_same_objects() {
    let opts = hybrid_g3::Options {
        trials: 1,
        objects: vec!["orange".into(), "tofu".into()],
        out: None,
        ..hybrid_g3::default_options()
    };
    let r = hybrid_g3::run(&opts, &no_progress).unwrap();
    assert_eq!(r.summary.len(), ARMS.len());
    assert!(r.summary.iter().all(|a| a.trials == 2));
    assert_eq!(r.comparisons.len(), 4);
    let classes: Vec<&str> = r.rows.iter().map(|row| row.class.as_str()).collect();
    assert_eq!(classes, ["fruit", "food-ingredient"]);
    for row in &r.rows {
        assert!(row.min_force_n > 0.0 && row.min_force_n.is_finite());
        assert_eq!(row.arms.len(), ARMS.len());
    }
    assert!(hybrid_g3::text(&r).contains("G3 + prior + filter"));
}

#[test]
fn the_seed_reaches_g3_as_each_arm_says() {
    let catalog = Catalog::builtin("gentle-grasping").unwrap();
    let orange = catalog.get("orange").unwrap().clone();
    let scenario = Scenario::builtin("gentle-grasping").unwrap();
    let opts = hybrid_g3::default_options();
    let trace = |arm: usize| {
        let source = ARMS[arm].source(&opts).unwrap();
        SimRun::new(&source.config, orange.clone(), scenario.clone(), 3)
            .unwrap()
            .run()
            .1
    };
    let at = |kind| scenario.start_of_last(kind).unwrap().as_secs_f64();
    let (close_s, lift_s) = (at(PhaseKind::Close), at(PhaseKind::Lift));
    // A second into the close, and two into the lift.
    let (closing_s, lifting_s) = (close_s + 1.0, lift_s + 2.0);

    // The paper's f_0: the released noise of a 0.01 N load cell plus 0.05 N.
    let paper = trace(BASELINE_ARM);
    let f0 = target_at(&paper, closing_s);
    assert!((0.05..0.15).contains(&f0), "paper f_0 {f0}");

    // Seeded by the class prior: f_0 is eq 5 with the fruit group's averages.
    let priors = PriorCatalog::builtin("paper000-groups").unwrap();
    let fruit =
        class_average_minimum_force_n(priors.get("fruit").unwrap(), &ClassPriorParams::default())
            .unwrap();
    let prior = trace(PRIOR_ARM);
    assert!(
        (target_at(&prior, closing_s) - fruit).abs() < 1e-9,
        "{} vs {fruit}",
        target_at(&prior, closing_s)
    );
    // A floor: the search never commands less while lifting and holding.
    assert!(
        prior
            .iter()
            .filter(|r| r.t_s >= lifting_s)
            .all(|r| r.target_force_n >= fruit - 1e-9)
    );

    // Seeded by the filter: f_0 follows its estimate while closing, so the
    // command moves before the lift; after the lift starts it never falls
    // below the value it was frozen at.
    let filter = trace(HYBRID_ARM);
    let closing: Vec<f64> = filter
        .iter()
        .filter(|r| (close_s + 0.2..lift_s).contains(&r.t_s))
        .map(|r| r.target_force_n)
        .collect();
    let spread = closing.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - closing.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        spread > 1e-3,
        "the estimate moved by {spread} N while closing"
    );
    let frozen = target_at(&filter, lift_s);
    assert!(
        filter
            .iter()
            .filter(|r| r.t_s >= lift_s)
            .all(|r| r.target_force_n >= frozen - 1e-9)
    );
}
