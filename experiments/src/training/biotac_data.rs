//! Labelled BioTac sequences from the simulator, as paper 004 §4.1.1 collects them
//! by hand: each of the 12 objects of catalog `biotac-materials` (3 per material)
//! is touched and released by the simulated torque hand with BioTac fingertips,
//! and every finger's 23 features (Pdc, Pac, Tdc, Tac, E1…E19 at 100 Hz) are cut
//! into windows labelled with the ground truth at the window's end:
//! non-contact (the finger touches nothing), contact (touching, not sliding) or
//! slip (touching while the object slides faster than 1 mm/s), and the object's
//! material.
//!
//! One episode (all durations and forces ours, jittered per episode by its seed):
//! fingers open (non-contact) → close with a holding force of 1.5–3 N per finger
//! (the thumb twice that) and lift 20 mm (contact) → set the object back down →
//! loosen the grip to 20–60 % of what would hold it and raise the arm at
//! 10–30 mm/s, so the pads slide along the object resting on the table (slip, as
//! the paper's objects were dragged across the fingertips by hand) → open.

use crate::error::{ExperimentError, Result};
use gentlegrip_biotac::{SimBioTac, SimBioTacParams};
use gentlegrip_core::{
    ActuatorCommand, CommandMode, ContactFeed, Lifecycle, ReadStatus, Resources, StartContext,
    TactileFrame, TactileSensor, Time,
};
use gentlegrip_lstm_slip_material::model::MATERIALS;
use gentlegrip_lstm_slip_material::runtime::features_of;
use gentlegrip_lstm_slip_material::train::Dataset;
use gentlegrip_sim::{Catalog, Drive, ObjectSpec, PHYSICS_STEP, TorqueHandModel, World};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Features per finger.
pub const FEATURES: usize = 23;
/// Relative speed above which a touching finger's window is "slip", m/s.
pub const SLIP_SPEED_M_PER_S: f64 = 1e-3;

/// Most episodes per object (option `episodes`): 100, 25 times the default.
pub const MAX_EPISODES: u64 = 100;

/// Most values a dataset may hold: 2^28 f32 (1 GiB). Its size grows with the
/// episodes, the window length and one over `every`; past this the build stops
/// with an error instead of exhausting memory.
pub const MAX_DATASET_VALUES: usize = 1 << 28;

/// How windows are cut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Windowing {
    /// Window length l, samples.
    pub window: usize,
    /// Sensor samples per window step (1 / f).
    pub stride: usize,
    /// A window is cut every this many sensor samples.
    pub every: usize,
}

/// The material index of an object's class.
fn material_of(o: &ObjectSpec) -> Result<usize> {
    MATERIALS.iter().position(|m| *m == o.class).ok_or_else(|| {
        ExperimentError::data(
            format!("object `{}`", o.name),
            format!("has class `{}`, not a material", o.class),
        )
    })
}

/// Run one episode and append its windows.
pub fn episode(object: &ObjectSpec, seed: u64, cut: Windowing, out: &mut Dataset) -> Result<()> {
    let material = material_of(object)?;
    let hand = TorqueHandModel::default();
    let lever = hand.lever_m;
    let (mut world, mut handles) = World::standalone(object.clone(), hand.model(), PHYSICS_STEP)?;
    let mut sensor = SimBioTac::new(SimBioTacParams::default());
    let spec = sensor.spec();
    let gripper = hand.spec();
    let mut resources = Resources::new().with(ContactFeed {
        contacts: handles.contacts,
        noise_seed: seed,
    });
    let mut ctx = StartContext {
        sensor: &spec,
        gripper: &gripper,
        control_period: Time::from_millis(10),
        resources: &mut resources,
    };
    sensor.start(&mut ctx)?;
    let mut frame = TactileFrame::for_spec(&spec);

    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let open_s: f64 = rng.random_range(0.5..1.0);
    let hold_n: f64 = rng.random_range(1.5..3.0);
    // Per finger B/C; the capacity is μ (F_A + F_B + F_C) = 4 μ F with the thumb at 2F.
    let holding_n =
        object.mass_kg * gentlegrip_sim::GRAVITY_M_PER_S2 / (4.0 * object.friction_static);
    let weak_n = rng.random_range(0.2..0.6) * holding_n;
    let drag_m_per_s: f64 = rng.random_range(0.01..0.03);
    let phases = [open_s, 1.0, 1.0, 1.0, 0.5, 1.5, 0.7];
    let total_s: f64 = phases.iter().sum();
    let ends: Vec<f64> = phases
        .iter()
        .scan(0.0, |acc, d| {
            *acc += d;
            Some(*acc)
        })
        .collect();

    let span = (cut.window - 1) * cut.stride + 1;
    let mut histories: Vec<Vec<[f32; FEATURES]>> = vec![Vec::new(); 3];
    let mut samples = 0usize;
    let mut cmd = ActuatorCommand::new(CommandMode::TorqueNm, 3);
    let dt = PHYSICS_STEP.as_secs_f64();
    let steps = (total_s / dt) as usize;
    for step in 0..steps {
        let t = step as f64 * dt;
        let truth = *world.truth();
        let phase = ends.iter().position(|e| t < *e).unwrap_or(phases.len() - 1);
        let (finger_n, arm) = match phase {
            0 => (-0.2, 0.0),            // open: nothing touched
            1 => (hold_n, 0.0),          // close and hold on the table
            2 => (hold_n, 0.02),         // lift 20 mm
            3 => (hold_n, -0.02),        // set it back down
            4 => (weak_n, 0.0),          // loosen on the table
            5 => (weak_n, drag_m_per_s), // drag the pads along the object
            _ => (-1.0, 0.0),            // open
        };
        // The thumb opposes the two fingers: it presses with their sum.
        cmd.fingers
            .copy_from_slice(&[2.0 * finger_n * lever, finger_n * lever, finger_n * lever]);
        handles.commands.publish(truth.now, cmd.clone());
        world.step(Drive {
            arm_speed_m_per_s: arm,
            ..Drive::default()
        });
        let now = world.truth().now;
        if sensor.read(now, &mut frame)? != ReadStatus::Fresh {
            continue;
        }
        samples += 1;
        let truth = *world.truth();
        for (i, h) in histories.iter_mut().enumerate() {
            let mut s = [0.0f32; FEATURES];
            features_of(&frame, i, &mut s);
            h.push(s);
            if h.len() < span || !samples.is_multiple_of(cut.every) {
                continue;
            }
            let touching = truth.grip_force_n[i] > 0.0 && !truth.dropped;
            let event = if !touching {
                0
            } else if truth.slip_velocity_m_per_s.abs() > SLIP_SPEED_M_PER_S {
                2
            } else {
                1
            };
            let start = h.len() - span;
            let mut values = Vec::with_capacity(cut.window * FEATURES);
            for k in 0..cut.window {
                values.extend_from_slice(&h[start + k * cut.stride]);
            }
            out.push(&values, event, material);
        }
    }
    Ok(())
}

/// Every object of `biotac-materials` × `episodes` episodes; seeds derive from `seed`.
pub fn build(episodes: u64, seed: u64, cut: Windowing, progress: &dyn Fn(u64)) -> Result<Dataset> {
    let catalog = Catalog::builtin("biotac-materials")?;
    let mut data = Dataset::new(cut.window, FEATURES);
    let mut done = 0;
    for (k, object) in catalog.objects.iter().enumerate() {
        for e in 0..episodes {
            let s = gentlegrip_sim::batch::trial_seed(seed, (k as u64) << 16 | e);
            episode(object, s, cut, &mut data)?;
            if data.values.len() > MAX_DATASET_VALUES {
                return Err(ExperimentError::data(
                    "the simulated dataset",
                    format!(
                        "outgrew {MAX_DATASET_VALUES} values (1 GiB) after {} windows; use fewer episodes, a shorter window or a larger `every`",
                        data.len()
                    ),
                ));
            }
            done += 1;
            progress(done);
        }
    }
    Ok(data)
}
