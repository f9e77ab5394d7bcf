//! The physics of grip-and-lift with a two-finger parallel jaw.
//!
//! Quasi-static laterally, dynamic vertically, at a fixed step (1 kHz default):
//! - The object centres between the pads, so both fingers share one indentation
//!   d = max(0, (p₁ + p₂)/2 − (W_open − w)/2) and one Hertz force F(d).
//! - Tangential capacity T = Σᵢ μ Fᵢ + τ Aᵢ (kinetic: μ_k in place of μ).
//! - Stick: the object moves with the arm while the friction it needs,
//!   m (g + a_arm), is within T; on the table with the arm not rising, the table
//!   carries the weight. Gross slip: kinetic friction T_k opposes the relative
//!   motion until the relative velocity crosses zero with T ≥ m (g + a_arm).
//! - An object slid by more than its contact length 2a while airborne is dropped;
//!   one pressed above its break force is broken for good.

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
    /// Indentation per finger, metres.
    pub indentation_m: f64,
    /// Friction force the pads exert on the object, up positive, newtons.
    pub friction_n: f64,
    /// Static tangential capacity Σ μF + τA, newtons.
    pub capacity_n: f64,
    /// Object velocity relative to the pads along lift, m/s (negative: sliding down).
    pub slip_velocity_m_per_s: f64,
    /// Whether the contact sticks.
    pub stuck: bool,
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
            truth: Truth {
                stuck: true,
                ..Truth::default()
            },
        })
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

    fn indentation_at(&self, p: [f64; FINGERS]) -> f64 {
        let reach = 0.5 * (p[0] + p[1]);
        (reach - 0.5 * (self.jaw.open_width_m - self.object.width_m)).max(0.0)
    }

    /// Advance one step with the arm asked to move at `arm_speed_m_per_s` (up positive).
    /// Real-time safe: no allocation.
    pub fn step(&mut self, arm_speed_m_per_s: f64) {
        let dt = self.dt.as_secs_f64();
        let now = self.truth.now + self.dt;
        let g = GRAVITY_M_PER_S2;
        let m = self.object.mass_kg;

        let latest = self.ports.commands.latest(now);
        if latest.ever_received && latest.item.value.mode == CommandMode::PositionM {
            for (c, v) in self.finger_cmd_m.iter_mut().zip(&latest.item.value.fingers) {
                *c = *v;
            }
        }

        // Fingers: first-order lag with a speed limit; stall at the force limit.
        let mut p = self.truth.finger_pos_m;
        for i in 0..FINGERS {
            let v = ((self.finger_cmd_m[i] - p[i]) / self.jaw.lag_s)
                .clamp(-self.jaw.max_speed_m_per_s, self.jaw.max_speed_m_per_s);
            let mut candidate = p;
            candidate[i] = (p[i] + v * dt).clamp(0.0, self.jaw.stroke_m);
            let closing = candidate[i] > p[i];
            if !(closing
                && self.hertz.force_n(self.indentation_at(candidate)) > self.jaw.max_force_n)
            {
                p = candidate;
            }
        }

        let d = if self.truth.dropped {
            0.0
        } else {
            self.indentation_at(p)
        };
        let f = self.hertz.force_n(d);
        let area = self.hertz.area_at_indentation_m2(d);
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
            + (arm_speed_m_per_s - self.arm_speed_m_per_s).clamp(-dv_max, dv_max);
        let arm_accel = (arm_speed - self.arm_speed_m_per_s) / dt;
        self.arm_speed_m_per_s = arm_speed;

        let on_table = self.truth.object_height_m <= 0.0;
        let need = m * (g + arm_accel);
        let mut stuck = self.truth.stuck;
        let mut v_o = self.object_speed_m_per_s;
        let friction;
        if f > 0.0 {
            if stuck && on_table && arm_speed <= 0.0 {
                friction = 0.0;
                v_o = 0.0;
            } else if stuck && need <= capacity {
                friction = need;
                v_o = arm_speed;
            } else {
                stuck = false;
                let rel = v_o - arm_speed;
                // Kinetic friction opposes the object's motion relative to the pads;
                // at breakaway (rel = 0) gravity pulls it down, so friction acts up.
                let fr = if rel <= 0.0 {
                    capacity_kinetic
                } else {
                    -capacity_kinetic
                };
                let mut v_new = v_o + (fr / m - g) * dt;
                if on_table && v_new < 0.0 {
                    v_new = 0.0;
                }
                let crossed = (rel <= 0.0 && v_new - arm_speed >= 0.0)
                    || (rel > 0.0 && v_new - arm_speed <= 0.0);
                if crossed && need <= capacity {
                    stuck = true;
                    v_new = arm_speed;
                    friction = need;
                } else {
                    friction = fr;
                }
                v_o = v_new;
            }
        } else {
            stuck = false;
            friction = 0.0;
            v_o -= g * dt;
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
                if self.airborne_slip_m > 2.0 * self.hertz.radius_m(d) {
                    dropped = true;
                }
            }
        }

        self.truth = Truth {
            now,
            grip_force_n: [f; FINGERS],
            indentation_m: d,
            friction_n: friction,
            capacity_n: capacity,
            slip_velocity_m_per_s: slip_v,
            stuck,
            object_height_m: h,
            arm_height_m: self.truth.arm_height_m + arm_speed * dt,
            finger_pos_m: p,
            in_contact: f > 0.0,
            broken,
            dropped,
        };

        let radius = self.hertz.radius_m(d);
        self.ports.contacts.publish_with(now, |state| {
            state.stamp = now;
            for c in state.fingers.iter_mut() {
                c.in_contact = f > 0.0;
                c.normal_force_n = f;
                // The object pulls each pad down by its share of the friction.
                c.shear_force_n = Vector2::new(0.0, -friction / FINGERS as f64);
                c.contact_radius_m = radius;
                c.location_m = Vector2::zeros();
                c.slip_velocity_m_per_s = Vector2::new(0.0, slip_v);
                c.indentation_m = d;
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
