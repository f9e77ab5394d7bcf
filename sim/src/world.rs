//! The physics of grip-and-lift with a two-finger parallel jaw.
//!
//! Quasi-static laterally, dynamic vertically, at a fixed step (1 kHz default):
//! - The object centres between the pads, so both fingers share one indentation
//!   d = max(0, (p₁ + p₂)/2 − (W_open − w)/2) and one Hertz force F(d); above the
//!   yield force the excess indentation becomes permanent (perfectly plastic).
//! - Tangential capacity T = Σᵢ μ Fᵢ + τ Aᵢ (kinetic: μ_k in place of μ).
//! - Stick: the object moves with the arm while the friction it needs,
//!   Q = m (g + a_arm) − F_ext, is within ±T; on the table with the arm not rising
//!   the table carries the weight. Below capacity each pad's surface shears by the
//!   Cattaneo–Mindlin displacement (the incipient-slip signal).
//! - Gross slip: kinetic friction opposes the relative motion until the relative
//!   velocity crosses zero with |Q| ≤ T.
//! - An object slid by more than its contact length 2a while airborne is dropped;
//!   one pressed above its break force is broken for good.
//! - Mass may grow (pouring) and an external vertical force may push the object.

use crate::error::SimError;
use crate::hertz::{HertzContact, tangential_capacity_n};
use crate::jaw::JawModel;
use crate::object::ObjectSpec;
use gentlegrip_core::handoff::{Publisher, Subscriber};
use gentlegrip_core::{ActuatorCommand, CommandMode, ContactState, GripperState, Time};
use nalgebra::Vector2;

/// Standard gravity, m/s².
pub const GRAVITY_M_PER_S2: f64 = 9.81;

const FINGERS: usize = 2;

/// Ground truth of one physics step. Never visible to a pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Truth {
    /// Simulation time.
    pub now: Time,
    /// Normal force per finger, newtons.
    pub grip_force_n: [f64; FINGERS],
    /// Total indentation per finger, metres (elastic plus permanent).
    pub indentation_m: f64,
    /// Permanent (plastic) indentation per finger, metres.
    pub permanent_indentation_m: f64,
    /// Friction force the pads exert on the object, up positive, newtons.
    pub friction_n: f64,
    /// Static tangential capacity Σ μF + τA, newtons.
    pub capacity_n: f64,
    /// Object velocity relative to the pads along lift, m/s (negative: sliding down).
    pub slip_velocity_m_per_s: f64,
    /// Whether the contact sticks.
    pub stuck: bool,
    /// Object mass now (it grows while pouring), kilograms.
    pub mass_kg: f64,
    /// External vertical force on the object, up positive, newtons.
    pub external_force_n: f64,
    /// Object height above its resting place, metres.
    pub object_height_m: f64,
    /// Arm (gripper) height above its start, metres.
    pub arm_height_m: f64,
    /// Finger positions, metres from open.
    pub finger_pos_m: [f64; FINGERS],
    /// Whether any pad touches the object.
    pub in_contact: bool,
    /// The object broke (irreversible).
    pub broken: bool,
    /// The object slid out of the grasp.
    pub dropped: bool,
}

/// The world's ends of the links to the pipeline's simulated sensor and gripper.
pub struct WorldPorts {
    /// Publishes the contact state every step.
    pub contacts: Publisher<ContactState>,
    /// Publishes the jaw state every step.
    pub gripper: Publisher<GripperState>,
    /// Receives the jaw commands.
    pub commands: Subscriber<ActuatorCommand>,
}

/// The far ends of a world's links, for driving it without a pipeline
/// (tests, calibration sessions, custom rigs).
pub struct WorldHandles {
    /// Send jaw commands (position, metres).
    pub commands: Publisher<ActuatorCommand>,
    /// The newest contact state.
    pub contacts: Subscriber<ContactState>,
    /// The newest jaw state.
    pub gripper: Subscriber<GripperState>,
}

/// What the scenario asks of the world for one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Drive {
    /// Arm vertical speed, m/s (up positive).
    pub arm_speed_m_per_s: f64,
    /// Mass added per second (pouring), kg/s.
    pub pour_rate_kg_per_s: f64,
    /// External vertical force on the object, newtons (up positive).
    pub external_force_n: f64,
}

/// One object in a parallel jaw on an arm above a table.
pub struct World {
    object: ObjectSpec,
    jaw: JawModel,
    hertz: HertzContact,
    dt: Time,
    arm_max_accel_m_per_s2: f64,
    ports: WorldPorts,
    finger_cmd_m: [f64; FINGERS],
    arm_speed_m_per_s: f64,
    object_speed_m_per_s: f64,
    airborne_slip_m: f64,
    slip_distance_m: f64,
    squeeze_work_j: f64,
    truth: Truth,
}

impl World {
    /// A world with the object resting on the table between open fingers.
    pub fn new(
        object: ObjectSpec,
        jaw: JawModel,
        dt: Time,
        ports: WorldPorts,
    ) -> Result<Self, SimError> {
        object.validate("<world>")?;
        if object.width_m >= jaw.open_width_m {
            return Err(SimError::InvalidObject {
                origin: "<world>".into(),
                object: object.name.clone(),
                key: "width_m".into(),
                why: format!(
                    "{} m does not fit between the open pads ({} m)",
                    object.width_m, jaw.open_width_m
                ),
            });
        }
        let hertz = HertzContact::new(
            object.elastic_modulus_pa,
            object.poisson_ratio,
            object.radius_m,
            jaw.pad_modulus_pa,
            jaw.pad_poisson_ratio,
            jaw.pad_radius_m,
        );
        let mass_kg = object.mass_kg;
        Ok(World {
            object,
            jaw,
            hertz,
            dt,
            arm_max_accel_m_per_s2: 1.0,
            ports,
            finger_cmd_m: [0.0; FINGERS],
            arm_speed_m_per_s: 0.0,
            object_speed_m_per_s: 0.0,
            airborne_slip_m: 0.0,
            slip_distance_m: 0.0,
            squeeze_work_j: 0.0,
            truth: Truth {
                stuck: true,
                mass_kg,
                ..Truth::default()
            },
        })
    }

    /// A world with its links created, returning the far ends.
    pub fn standalone(
        object: ObjectSpec,
        jaw: JawModel,
        dt: Time,
    ) -> Result<(Self, WorldHandles), SimError> {
        use gentlegrip_core::handoff::handoff;
        let (contacts_tx, contacts_rx) = handoff(ContactState::new(FINGERS));
        let (state_tx, state_rx) = handoff(GripperState::new(FINGERS));
        let (cmd_tx, cmd_rx) = handoff(ActuatorCommand::new(CommandMode::PositionM, FINGERS));
        let world = World::new(
            object,
            jaw,
            dt,
            WorldPorts {
                contacts: contacts_tx,
                gripper: state_tx,
                commands: cmd_rx,
            },
        )?;
        Ok((
            world,
            WorldHandles {
                commands: cmd_tx,
                contacts: contacts_rx,
                gripper: state_rx,
            },
        ))
    }

    /// Limit the arm's acceleration, m/s² (default 1 m/s²).
    pub fn set_arm_accel_limit(&mut self, accel_m_per_s2: f64) {
        self.arm_max_accel_m_per_s2 = accel_m_per_s2.max(0.0);
    }

    /// The finger position (metres from open) at which both pads press with `force_n`
    /// on the undeformed object: the inverse of the contact law, for tests and rigs.
    pub fn position_for_force_m(&self, force_n: f64) -> f64 {
        0.5 * (self.jaw.open_width_m - self.object.width_m) + self.hertz.indentation_m(force_n)
    }

    /// The object simulated.
    pub fn object(&self) -> &ObjectSpec {
        &self.object
    }
    /// The contact law of object against pad.
    pub fn hertz(&self) -> &HertzContact {
        &self.hertz
    }
    /// Ground truth of the last step.
    pub fn truth(&self) -> &Truth {
        &self.truth
    }
    /// Total gross-slip distance of the object over the pads, metres.
    pub fn slip_distance_m(&self) -> f64 {
        self.slip_distance_m
    }
    /// Work done squeezing the object, Σ ∫ F dd over loading, joules.
    pub fn squeeze_work_j(&self) -> f64 {
        self.squeeze_work_j
    }

    fn indentation_at(&self, p: [f64; FINGERS]) -> f64 {
        let reach = 0.5 * (p[0] + p[1]);
        (reach - 0.5 * (self.jaw.open_width_m - self.object.width_m)).max(0.0)
    }

    /// Normal force at total indentation `d` given permanent indentation `perm`.
    fn force_at(&self, d: f64, perm: f64) -> f64 {
        self.hertz.force_n(d - perm)
    }

    /// Advance one step under `drive`. Real-time safe: no allocation.
    pub fn step(&mut self, drive: Drive) {
        let dt = self.dt.as_secs_f64();
        let now = self.truth.now + self.dt;
        let g = GRAVITY_M_PER_S2;
        let m = self.truth.mass_kg + drive.pour_rate_kg_per_s.max(0.0) * dt;

        let latest = self.ports.commands.latest(now);
        if latest.ever_received && latest.item.value.mode == CommandMode::PositionM {
            for (c, v) in self.finger_cmd_m.iter_mut().zip(&latest.item.value.fingers) {
                *c = *v;
            }
        }

        // Fingers: first-order lag with a speed limit; stall at the force limit.
        let perm_before = self.truth.permanent_indentation_m;
        let mut p = self.truth.finger_pos_m;
        for i in 0..FINGERS {
            let v = ((self.finger_cmd_m[i] - p[i]) / self.jaw.lag_s)
                .clamp(-self.jaw.max_speed_m_per_s, self.jaw.max_speed_m_per_s);
            let mut candidate = p;
            candidate[i] = (p[i] + v * dt).clamp(0.0, self.jaw.stroke_m);
            let closing = candidate[i] > p[i];
            let f = self.force_at(self.indentation_at(candidate), perm_before);
            if !(closing && f > self.jaw.max_force_n) {
                p = candidate;
            }
        }

        let d = if self.truth.dropped {
            0.0
        } else {
            self.indentation_at(p)
        };
        // Perfectly plastic above the yield force: the excess indentation stays.
        let mut perm = perm_before;
        if let Some(fy) = self.object.yield_force_n {
            perm = perm.max(d - self.hertz.indentation_m(fy));
        }
        let f = self.force_at(d, perm);
        if d > self.truth.indentation_m {
            self.squeeze_work_j += FINGERS as f64
                * 0.5
                * (f + self.truth.grip_force_n[0])
                * (d - self.truth.indentation_m);
        }
        let elastic = (d - perm).max(0.0);
        let area = self.hertz.area_at_indentation_m2(elastic);
        let radius = self.hertz.radius_m(elastic);
        let broken = self.truth.broken || self.object.break_force_n.is_some_and(|fb| f > fb);
        let (mu, mu_k, tau) = (
            self.object.friction_static,
            self.object.friction_kinetic,
            self.object.shear_strength_pa,
        );
        let capacity = FINGERS as f64 * tangential_capacity_n(mu, f, tau, area);
        let capacity_kinetic = FINGERS as f64 * tangential_capacity_n(mu_k, f, tau, area);

        // The arm follows the asked speed with bounded acceleration.
        let dv_max = self.arm_max_accel_m_per_s2 * dt;
        let arm_speed = self.arm_speed_m_per_s
            + (drive.arm_speed_m_per_s - self.arm_speed_m_per_s).clamp(-dv_max, dv_max);
        let arm_accel = (arm_speed - self.arm_speed_m_per_s) / dt;
        self.arm_speed_m_per_s = arm_speed;

        let f_ext = drive.external_force_n;
        let on_table = self.truth.object_height_m <= 0.0;
        // Friction the pads must supply for the object to move with the arm.
        let need = m * (g + arm_accel) - f_ext;
        let mut stuck = self.truth.stuck;
        let mut v_o = self.object_speed_m_per_s;
        let friction;
        if f > 0.0 {
            if stuck && on_table && arm_speed <= 0.0 && need >= 0.0 {
                // The table carries the weight; the pads need supply nothing.
                friction = 0.0;
                v_o = 0.0;
            } else if stuck && need.abs() <= capacity {
                friction = need;
                v_o = arm_speed;
            } else {
                let rel = v_o - arm_speed;
                // Kinetic friction opposes the motion relative to the pads; at
                // breakaway (rel = 0) it acts the way the object needed it.
                let up = if rel == 0.0 { need > 0.0 } else { rel < 0.0 };
                let fr = if up {
                    capacity_kinetic
                } else {
                    -capacity_kinetic
                };
                let mut v_new = v_o + ((fr + f_ext) / m - g) * dt;
                if on_table && v_new < 0.0 {
                    v_new = 0.0;
                }
                let rel_new = v_new - arm_speed;
                let crossed = if up { rel_new >= 0.0 } else { rel_new <= 0.0 };
                if crossed && need.abs() <= capacity {
                    stuck = true;
                    v_new = arm_speed;
                    friction = need;
                } else {
                    stuck = false;
                    friction = fr;
                }
                v_o = v_new;
            }
        } else {
            stuck = false;
            friction = 0.0;
            v_o += (f_ext / m - g) * dt;
        }
        let mut h = self.truth.object_height_m + v_o * dt;
        if h <= 0.0 {
            h = 0.0;
            v_o = v_o.max(0.0);
            if f > 0.0 && arm_speed <= 0.0 {
                stuck = true;
            }
        }
        self.object_speed_m_per_s = v_o;

        let slip_v = if f > 0.0 { v_o - arm_speed } else { 0.0 };
        let mut dropped = self.truth.dropped;
        if f > 0.0 {
            self.slip_distance_m += slip_v.abs() * dt;
            if stuck || h <= 0.0 {
                self.airborne_slip_m = 0.0;
            } else {
                self.airborne_slip_m += slip_v.abs() * dt;
                if self.airborne_slip_m > 2.0 * radius {
                    dropped = true;
                }
            }
        }

        self.truth = Truth {
            now,
            grip_force_n: [f; FINGERS],
            indentation_m: d,
            permanent_indentation_m: perm,
            friction_n: friction,
            capacity_n: capacity,
            slip_velocity_m_per_s: slip_v,
            stuck,
            mass_kg: m,
            external_force_n: f_ext,
            object_height_m: h,
            arm_height_m: self.truth.arm_height_m + arm_speed * dt,
            finger_pos_m: p,
            in_contact: f > 0.0,
            broken,
            dropped,
        };

        // Per pad: its share of the friction and its share of the capacity.
        let q = friction / FINGERS as f64;
        let t = capacity / FINGERS as f64;
        let load_ratio = if stuck && t > 0.0 {
            (q.abs() / t).min(1.0)
        } else if f > 0.0 {
            1.0
        } else {
            0.0
        };
        let shear_disp =
            self.hertz
                .mindlin_displacement_m(if stuck { q } else { t * q.signum() }, t, radius);
        self.ports.contacts.publish_with(now, |state| {
            state.stamp = now;
            for c in state.fingers.iter_mut() {
                c.in_contact = f > 0.0;
                c.normal_force_n = f;
                // The object pulls each pad down by its share of the friction.
                c.shear_force_n = Vector2::new(0.0, -q);
                c.contact_radius_m = radius;
                c.location_m = Vector2::zeros();
                c.slip_velocity_m_per_s = Vector2::new(0.0, slip_v);
                c.indentation_m = d;
                c.shear_displacement_m = Vector2::new(0.0, -shear_disp);
                c.load_ratio = load_ratio;
            }
        });
        self.ports.gripper.publish_with(now, |s| {
            s.stamp = now;
            s.positions.copy_from_slice(&p);
            // The EGK-40 reports no force.
            s.forces_n.fill(f64::NAN);
            s.wrist_angle_rad = 0.0;
        });
    }
}
