//! The last phases of a step: record the ground truth and publish what the
//! simulated sensor and hand see.

use super::step_state::StepState;
use super::{Truth, World};
use nalgebra::Vector2;

impl World {
    /// Record the step as the new ground truth. After every physics phase, which
    /// read the last step's truth until now.
    pub(super) fn record_truth(&mut self, s: &StepState) {
        self.truth = Truth {
            now: s.now,
            fingers: self.n,
            grip_force_n: s.f,
            indentation_m: s.d,
            permanent_indentation_m: s.perm,
            finger_pos_m: s.p,
            axial_offset_m: s.u,
            friction_n: s.friction,
            capacity_n: s.capacity,
            slip_velocity_m_per_s: s.slip_v,
            stuck: s.stuck,
            mass_kg: s.mass_kg,
            external_force_n: s.f_ext,
            rotation_rad: s.theta,
            com_offset_m: self.com_offset_m,
            tilt_rad: s.tilt,
            twisting: s.twisting,
            object_height_m: s.height,
            arm_height_m: self.truth.arm_height_m + s.arm_speed * s.dt,
            in_contact: s.touching,
            broken: s.broken,
            dropped: s.dropped,
        };
    }

    /// Publish each pad's contact for the simulated sensor: forces, the share of
    /// the friction each pad carries (in proportion to its capacity), the
    /// Cattaneo–Mindlin shear below capacity, and the slip and twist speeds.
    pub(super) fn publish_contacts(&mut self, s: &StepState) {
        let hertz = self.hertz;
        let effusivity = self.object.thermal_effusivity;
        let twist_rim_speed = self.tilt_speed_rad_per_s;
        let (f, caps, radius) = (&s.f, &s.caps, &s.radius);
        let (capacity, friction, stuck) = (s.capacity, s.friction, s.stuck);
        self.ports.contacts.publish_with(s.now, |state| {
            state.stamp = s.now;
            for (i, c) in state.fingers.iter_mut().enumerate() {
                // Each pad carries the friction in proportion to its capacity.
                let share = if capacity > 0.0 {
                    caps[i] / capacity
                } else {
                    0.0
                };
                let q = friction * share;
                let t = caps[i];
                let load_ratio = if f[i] <= 0.0 {
                    0.0
                } else if stuck && t > 0.0 {
                    (q.abs() / t).min(1.0)
                } else {
                    1.0
                };
                let q_eff = if stuck { q } else { t * q.signum() };
                let shear = hertz.mindlin_displacement_m(q_eff, t, radius[i]);
                c.in_contact = f[i] > 0.0;
                c.normal_force_n = f[i];
                // The object pulls each pad down by its share of the friction.
                c.shear_force_n = Vector2::new(0.0, -q);
                c.contact_radius_m = radius[i];
                c.location_m = Vector2::zeros();
                let rim = twist_rim_speed * radius[i];
                c.slip_velocity_m_per_s = if f[i] > 0.0 {
                    Vector2::new(rim, s.slip_v)
                } else {
                    Vector2::zeros()
                };
                c.indentation_m = s.d[i];
                c.shear_displacement_m = Vector2::new(0.0, -shear);
                c.load_ratio = load_ratio;
                c.thermal_effusivity = effusivity;
            }
        });
    }

    /// Publish the hand's state: finger positions in its unit, the wrist, the
    /// grasp's rotation and whether the force limit acted since the last command.
    pub(super) fn publish_gripper(&mut self, s: &StepState) {
        self.limited_since_command |= s.limited;
        let limited_since = self.limited_since_command;
        let hand = &self.hand;
        let wrist = self.wrist_rad;
        let theta = s.theta;
        self.ports.gripper.publish_with(s.now, |g| {
            g.stamp = s.now;
            for (i, pos) in g.positions.iter_mut().enumerate() {
                *pos = hand.position_to_unit(s.p[i]);
            }
            // None of the simulated hands reports its own force.
            g.forces_n.fill(f64::NAN);
            g.wrist_angle_rad = wrist;
            g.grasp_rotation_rad = theta;
            g.force_limited = limited_since;
        });
    }
}
