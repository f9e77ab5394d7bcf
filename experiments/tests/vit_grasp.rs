//! `experiment vit-grasp` on two objects: every arm runs on them, the fixed
//! arms command their fixed forces, and the ViT arm ends on one of the
//! rule's three levels.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_experiments::no_progress;
use gentlegrip_experiments::vit_grasp::{self, ARMS};

#[test]
fn every_arm_runs_and_each_commands_what_it_says() {
    let opts = vit_grasp::Options {
        trials: 1,
        objects: vec!["steel-rod".into(), "ripe-tomato".into()],
        out: None,
        ..vit_grasp::default_options()
    };
    let r = vit_grasp::run(&opts, &no_progress).unwrap();
    // Per arm: all objects, hard, deformable.
    assert_eq!(r.summary.len(), 3 * ARMS.len());
    for s in &r.summary {
        let want = if s.objects == "all" { 2 } else { 1 };
        assert_eq!(s.trials, want, "{} {}", s.arm, s.objects);
    }
    assert_eq!(r.choices.len(), 2);
    let classes: Vec<&str> = r.choices.iter().map(|c| c.class.as_str()).collect();
    assert_eq!(classes, ["hard", "deformable"]);
    for c in &r.choices {
        let (s, l, low) = c.strong_light_low;
        assert_eq!(s + l + low, 1, "{}", c.object);
        assert!(
            [6.0, 2.5, 1.0]
                .iter()
                .any(|f| (c.final_target_n - f).abs() < 1e-9),
            "{}: {}",
            c.object,
            c.final_target_n
        );
        assert_eq!(c.success_pct.len(), ARMS.len());
    }
    let text = vit_grasp::text(&r);
    assert!(text.contains("ViT + confidence rule") && text.contains("steel-rod"));
}

#[test]
fn the_fixed_arms_command_their_force() {
    for arm in &ARMS[1..] {
        let source = arm.source(&vit_grasp::default_options()).unwrap();
        let config = &source.config;
        assert!(
            config.estimators.len() == 1,
            "{}: the classifier is dropped",
            arm.name
        );
        let catalog = gentlegrip_sim::Catalog::builtin(vit_grasp::CATALOG).unwrap();
        let object = catalog.get("pvc-pipe").unwrap().clone();
        let scenario = gentlegrip_sim::Scenario::builtin(vit_grasp::SCENARIO).unwrap();
        let (_, trace) = gentlegrip_sim::SimRun::new(config, object, scenario, 1)
            .unwrap()
            .run();
        let last = trace
            .iter()
            .rev()
            .map(|r| r.target_force_n)
            .find(|f| f.is_finite())
            .unwrap();
        assert_eq!(Some(last), arm.fixed_force_n, "{}", arm.name);
    }
}
