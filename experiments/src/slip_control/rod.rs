//! The paper's cuboid metal rod and the scenarios it is handled in.

use gentlegrip_sim::{ObjectSpec, Phase, PhaseKind, Scenario, TrialVariation};

/// A steel bar of 12.7 mm (½ in) square section and 300 mm length, grasped
/// on two flat faces at mid-length. The thesis names a "cuboid metal rod"
/// with a smooth surface and enough length to slide for a while (§3), no
/// sizes: the section and length are assumed. Steel's E = 200 GPa, ν = 0.3
/// and ρ = 7,850 kg/m³ (so 0.38 kg) are handbook values; the friction against
/// the gel, μ_s = `friction` and μ_k = 0.85 μ_s, is assumed and swept.
pub fn metal_rod(friction: f64) -> ObjectSpec {
    let side_m: f64 = 0.0127;
    let length_m: f64 = 0.3;
    ObjectSpec {
        name: "metal-rod".into(),
        mass_kg: 7850.0 * side_m * side_m * length_m,
        width_m: side_m,
        radius_m: f64::INFINITY,
        elastic_modulus_pa: 200e9,
        poisson_ratio: 0.3,
        friction_static: friction,
        friction_kinetic: 0.85 * friction,
        height_m: Some(length_m),
        // Steel: k 50 W/(m K), ρ 7850 kg/m³, c 490 J/(kg K).
        thermal_effusivity: 13_870.0,
        class: "metal".into(),
        source: format!(
            "paper 002's cuboid metal rod, sizes assumed (12.7 mm square, 300 mm); steel's E, ν, ρ \
             from handbooks; μ_s = {friction} against the gel assumed (swept)"
        ),
        ..ObjectSpec::default_apple()
    }
}

fn phase(kind: PhaseKind, duration_s: f64, lift_speed_m_per_s: f64) -> Phase {
    Phase {
        lift_speed_m_per_s,
        ..Phase::new(kind, duration_s)
    }
}

/// The arm still for `duration_s` (the paper's data experiments 1 and 2).
pub fn held_still(duration_s: f64) -> Scenario {
    Scenario {
        name: "rod-held".into(),
        description: "the rod grasped on the table, arm still".into(),
        phases: vec![phase(PhaseKind::Close, duration_s, 0.0)],
        pregrasp_clearance_m: Some(0.002),
        variation: TrialVariation::default(),
        faults: Vec::new(),
    }
}

/// Close for 2 s, then the arm rises at 10 mm/s for `duration_s` (the
/// paper's data experiment 3: vertical arm motion makes the rod slip).
pub fn arm_rising(duration_s: f64) -> Scenario {
    Scenario {
        name: "rod-arm-rising".into(),
        description: "close 2 s, then the arm rises at 10 mm/s".into(),
        phases: vec![
            phase(PhaseKind::Close, 2.0, 0.0),
            phase(PhaseKind::Lift, duration_s, 0.01),
        ],
        pregrasp_clearance_m: Some(0.002),
        variation: TrialVariation::default(),
        faults: Vec::new(),
    }
}

/// The tracking runs: close 3 s, lift 10 mm in 1 s, hold `hold_s`.
pub fn slip_control(hold_s: f64) -> Scenario {
    Scenario {
        name: "rod-slip-control".into(),
        description: "close 3 s, lift 10 mm at 10 mm/s, hold".into(),
        phases: vec![
            phase(PhaseKind::Close, 3.0, 0.0),
            phase(PhaseKind::Lift, 1.0, 0.01),
            phase(PhaseKind::Hold, hold_s, 0.0),
        ],
        pregrasp_clearance_m: Some(0.002),
        variation: TrialVariation::default(),
        faults: Vec::new(),
    }
}
