//! The supervisor's invariants as properties over random command sequences,
//! NaN, infinities and huge values included (issue 16, item 6). Seeded, so a
//! failure names the sequence that broke it and repeats.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{
    ActuatorCommand, CommandMode, ContactEstimate, ForceLimit, GripperSpec, GripperState,
    HoldReason, Interventions, Supervisor, SupervisorConfig, Time,
};

/// SplitMix64: enough randomness for test inputs, and no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.next() % items.len() as u64) as usize]
    }
    /// A value in `[lo, hi]`, or now and then one no stage should ever produce.
    fn value(&mut self, lo: f64, hi: f64) -> f64 {
        match self.next() % 20 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e308,
            4 => -1e308,
            _ => lo + (hi - lo) * (1.5 * self.unit() - 0.25),
        }
    }
}

const MODES: [(CommandMode, f64, f64); 4] = [
    (CommandMode::PositionM, 0.0, 0.05),
    (CommandMode::PositionCounts, 0.0, 255.0),
    (CommandMode::ForceN, 0.0, 40.0),
    (CommandMode::TorqueNm, -1.0, 1.0),
];

fn spec(mode: CommandMode, min: f64, max: f64, force_limit: ForceLimit) -> GripperSpec {
    GripperSpec {
        model: "property".into(),
        fingers: 3,
        command_mode: mode,
        command_min: min,
        command_max: max,
        max_command_rate_hz: 1000.0,
        has_wrist: true,
        wrist_limit_rad: 1.5,
        force_limit,
    }
}

#[test]
fn every_command_sent_keeps_the_cap_the_range_and_the_slew_limit() {
    let config = SupervisorConfig::default();
    let mut checked = 0u64;
    for case in 0..600u64 {
        let mut rng = Rng(case);
        let (mode, min, max) = rng.pick(&MODES);
        let force_limit = rng.pick(&[
            ForceLimit::Device { rate_hz: 1000.0 },
            ForceLimit::TickOnly {
                min_control_rate_hz: 10.0,
            },
        ]);
        let spec = spec(mode, min, max, force_limit);
        let period = Time::from_millis(rng.pick(&[1, 10, 20, 100]));
        let dt = period.as_secs_f64();
        let (rate, cap) = match mode {
            CommandMode::PositionM => (config.max_speed_m_per_s, None),
            CommandMode::PositionCounts => (config.max_speed_counts_per_s, None),
            CommandMode::ForceN => (config.max_force_rate_n_per_s, Some(config.max_force_n)),
            CommandMode::TorqueNm => (config.max_torque_rate_nm_per_s, Some(config.max_torque_nm)),
        };
        let step = rate * dt;
        let mut initial = ActuatorCommand::new(mode, 3);
        for f in &mut initial.fingers {
            *f = min + (max - min) * rng.unit();
        }
        if rng.next().is_multiple_of(4) {
            // An unsafe first command: above any cap, or not a number.
            initial.fingers[0] = rng.pick(&[f64::NAN, 1e308, 3.0 * max]);
        }
        let sup_initial = initial.clone();
        let mut sup = Supervisor::new(config.clone(), sup_initial);
        // What the supervisor holds on before any command: within the cap already,
        // and within the gripper's range once it sees the gripper's spec.
        let mut previous = sup.last_safe().clone();
        for v in &mut previous.fingers {
            *v = v.clamp(min, max);
        }
        for &v in &previous.fingers {
            assert!(
                v.is_finite() && cap.is_none_or(|c| v.abs() <= c),
                "case {case}: first hold {v}"
            );
        }
        let mut requested = ActuatorCommand::new(mode, 3);
        let mut out = ActuatorCommand::new(mode, 3);
        let mut contacts = vec![ContactEstimate::default(); 3];
        let mut gripper = GripperState::new(3);
        for tick in 0..60 {
            let at = format!("case {case} ({mode}, {force_limit:?}), tick {tick}");
            for f in &mut requested.fingers {
                *f = rng.value(min, max);
            }
            requested.wrist_angle_rad =
                (!rng.next().is_multiple_of(3)).then(|| rng.value(-2.0, 2.0));
            for (i, c) in contacts.iter_mut().enumerate() {
                c.valid = !rng.next().is_multiple_of(4);
                c.force_n.z = rng.value(0.0, 2.0 * config.max_force_n);
                gripper.forces_n[i] = rng.value(0.0, 2.0 * config.max_force_n);
            }
            let hold = rng.pick(&[
                None,
                None,
                None,
                None,
                Some(HoldReason::StaleSensor),
                Some(HoldReason::NonFiniteFrame),
                Some(HoldReason::StageFault),
            ]);
            let mut counts = Interventions::default();
            sup.apply(
                period,
                hold,
                &requested,
                &contacts,
                &gripper,
                &spec,
                &mut out,
                &mut counts,
            );
            assert_eq!(
                out.force_limit_n, config.max_force_n,
                "{at}: the cap travels"
            );
            if hold.is_some() || !requested.is_finite() {
                assert_eq!(
                    out.fingers, previous.fingers,
                    "{at}: a hold keeps the last safe command"
                );
                assert_eq!(out.wrist_angle_rad, previous.wrist_angle_rad, "{at}");
            }
            for (i, &v) in out.fingers.iter().enumerate() {
                let last = previous.fingers[i];
                assert!(v.is_finite(), "{at}: finger {i} sent {v}");
                assert!(
                    (min..=max).contains(&v),
                    "{at}: finger {i} sent {v} outside [{min}, {max}]"
                );
                if let Some(cap) = cap {
                    assert!(
                        v.abs() <= cap,
                        "{at}: finger {i} sent {v} above the cap {cap}"
                    );
                }
                assert!(
                    (v - last).abs() <= step * (1.0 + 1e-12) + 1e-12,
                    "{at}: finger {i} moved {} in one tick, slew limit {step}",
                    v - last
                );
                let measured = if contacts[i].valid && contacts[i].normal_n().is_finite() {
                    Some(contacts[i].normal_n())
                } else {
                    Some(gripper.forces_n[i]).filter(|f| f.is_finite())
                };
                if cap.is_none()
                    && hold.is_none()
                    && requested.is_finite()
                    && measured.is_some_and(|f| f > config.max_force_n)
                {
                    assert!(
                        v <= last,
                        "{at}: finger {i} closed ({last} → {v}) above the cap"
                    );
                }
            }
            if let Some(w) = out.wrist_angle_rad {
                assert!(
                    w.is_finite() && w.abs() <= spec.wrist_limit_rad,
                    "{at}: wrist {w}"
                );
                if let Some(from) = previous.wrist_angle_rad {
                    let wstep = config.max_wrist_rate_rad_per_s * dt;
                    assert!(
                        (w - from).abs() <= wstep * (1.0 + 1e-12) + 1e-12,
                        "{at}: wrist slew"
                    );
                }
            }
            previous.copy_from(&out);
            checked += 1;
        }
    }
    assert_eq!(checked, 600 * 60);
}
