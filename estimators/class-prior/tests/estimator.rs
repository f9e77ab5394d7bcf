//! The `class_prior` estimator: the named class's averages and eq 5's force,
//! nothing without a class, a typed error for a class the catalog lacks, no
//! allocation per tick, typed build errors for bad catalogs.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_class_prior::{ClassPriorParams, class_average_minimum_force_n};
use gentlegrip_class_priors::PriorCatalog;
use gentlegrip_core::{
    BuildContext, ClassName, CommandMode, ContactEstimator, ErrorKind, Estimates, EstimatorParams,
    FileBase, GripperSpec, GripperState, SensorSpec, StageError, TactileFrame, TaskContext,
    TaskPhase, TickContext, Time,
};
use gentlegrip_minimum_force::GRAVITY_M_PER_S2;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn build(params: &ClassPriorParams) -> Box<dyn ContactEstimator> {
    params
        .build(&BuildContext::new(&FileBase::WorkingDir))
        .unwrap()
}

/// The specs and state a tick needs, made once (so a counted tick allocates
/// only what the estimator does).
struct Rig {
    spec: SensorSpec,
    gripper_spec: GripperSpec,
    gripper: GripperState,
    frame: TactileFrame,
}

impl Rig {
    fn new() -> Self {
        let spec = SensorSpec::new("load cell", 2, 250.0);
        Rig {
            frame: TactileFrame::for_spec(&spec),
            spec,
            gripper_spec: GripperSpec::stand_in(2, CommandMode::PositionM, 0.0, 0.05),
            gripper: GripperState::new(2),
        }
    }

    fn tick(
        &self,
        estimator: &mut dyn ContactEstimator,
        class: Option<&str>,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        let task = TaskContext {
            object_class: class.map(|c| ClassName::new(c).unwrap()),
            ..TaskContext::in_phase(TaskPhase::Grasp)
        };
        let ctx = TickContext {
            now: Time::from_millis(4),
            period: Time::from_millis(4),
            frame_fresh: true,
            task: &task,
            gripper: &self.gripper,
            sensor: &self.spec,
            gripper_spec: &self.gripper_spec,
        };
        estimator.process(&ctx, &self.frame, estimates)
    }
}

#[test]
fn the_named_class_gives_its_averages_and_eq_5s_force() {
    let rig = Rig::new();
    let params = ClassPriorParams::default();
    let mut estimator = build(&params);
    let mut estimates = Estimates::new(2);
    rig.tick(estimator.as_mut(), Some("apple"), &mut estimates)
        .unwrap();
    let catalog = PriorCatalog::builtin("produce").unwrap();
    let apple = catalog.get("apple").unwrap();
    let b = &estimates.belief;
    assert_eq!(
        b.elastic_modulus_pa.get(),
        Some(apple.elastic_modulus_pa.mean)
    );
    assert_eq!(
        b.shear_strength_pa.get(),
        Some(apple.shear_strength_pa.mean)
    );
    assert!(
        b.friction
            .iter()
            .all(|m| m.get() == Some(apple.friction_static.mean))
    );
    let weight = b.weight_n.get().unwrap();
    assert!((weight - apple.mass_kg.mean * GRAVITY_M_PER_S2).abs() < 1e-12);
    let f = b.min_grip_force_n.get().unwrap();
    assert_eq!(f, class_average_minimum_force_n(apple, &params).unwrap());
    // Eq 1 holds at F and fails just below it (two jaws, μF + τA(F)).
    let mu = apple.friction_static.mean;
    assert!(f > 0.0 && f < weight / (2.0 * mu), "adhesion helps: {f}");

    // Another class, another force; no allocation on the way.
    let mut estimates = Estimates::new(2);
    let (allocs, _) = counted(|| {
        rig.tick(estimator.as_mut(), Some("grape"), &mut estimates)
            .unwrap();
        rig.tick(estimator.as_mut(), Some("grape"), &mut estimates)
            .unwrap();
    });
    assert_eq!(allocs, 0);
    let grape = estimates.belief.min_grip_force_n.get().unwrap();
    assert!(
        grape < f,
        "a grape needs less than an apple: {grape} vs {f}"
    );
}

#[test]
fn no_class_writes_nothing_and_an_unknown_class_is_a_typed_error() {
    let rig = Rig::new();
    let mut estimator = build(&ClassPriorParams::default());
    let mut estimates = Estimates::new(2);
    rig.tick(estimator.as_mut(), None, &mut estimates).unwrap();
    assert!(!estimates.belief.min_grip_force_n.known);
    let e = rig
        .tick(estimator.as_mut(), Some("durian"), &mut estimates)
        .unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidData);
    assert!(!estimates.belief.min_grip_force_n.known);
}

#[test]
fn bad_catalogs_are_build_errors() {
    let dir = std::env::temp_dir().join(format!("gentlegrip-class-prior-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"x\"\n[[classes]]\nname = \"c\"\nelastic_modulus_pa = { mean = -1.0, sd = 0.0, source = \"s\" }\nmass_kg = { mean = 0.1, sd = 0.0, source = \"s\" }\nfriction_static = { mean = 0.5, sd = 0.0, source = \"s\" }\nshear_strength_pa = { mean = 0.0, sd = 0.0, source = \"s\" }\nwidth_m = { mean = 0.05, sd = 0.0, source = \"s\" }\nradius_m = { mean = 0.02, sd = 0.0, source = \"s\" }\n",
    )
    .unwrap();
    for params in [
        ClassPriorParams {
            catalog: "vegetables".into(),
            ..ClassPriorParams::default()
        },
        ClassPriorParams {
            catalog_file: bad.display().to_string(),
            ..ClassPriorParams::default()
        },
        ClassPriorParams {
            catalog_file: dir.join("missing.toml").display().to_string(),
            ..ClassPriorParams::default()
        },
        ClassPriorParams {
            pad_modulus_pa: f64::NAN,
            ..ClassPriorParams::default()
        },
    ] {
        let e = params
            .build(&BuildContext::new(&FileBase::WorkingDir))
            .err()
            .unwrap()
            .to_string();
        assert!(!e.is_empty());
        if !params.catalog_file.is_empty() && params.catalog_file.ends_with("bad.toml") {
            assert!(e.contains("elastic_modulus_pa") && e.contains(":4:"), "{e}");
        }
    }
}
