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
            pad_friction_n: s.pad_friction,
            load_ratio: s.load_ratio,
            pad_sliding: s.pad_sliding,
            slip_onset: s.touching && self.truth.stuck && !s.stuck,
            table_force_n: s.table_force_n,
            mass_kg: s.mass_kg,
            external_force_n: s.f_ext,
            rotation_rad: s.theta,
            com_offset_m: self.com_offset_m,
            tilt_rad: s.tilt,
            slosh_m: self.slosh.map_or(0.0, |sl| sl.x_m),
            pad_travel_m: s.pad_travel,
            twisting: s.twisting,
            object_height_m: s.height,
            arm_height_m: self.truth.arm_height_m + s.arm_speed * s.dt,
            in_contact: s.touching,
            broken: s.broken,
            dropped: s.dropped,
            fault_active: self.faults.any_active(s.now),
        };
    }

    /// Publish each pad's contact for the simulated sensor: forces, the shear force
    /// its skin passes to the finger, the skin's shear plus the Mindlin micro-slip
    /// of its contact, the centre of pressure carried with the skin, and the slip
    /// and twist speeds.
    pub(super) fn publish_contacts(&mut self, s: &StepState) {
        let hertz = self.hertz;
        let effusivity = self.object.thermal_effusivity;
        let twist_rim_speed = self.tilt_speed_rad_per_s;
        let pads = &self.pads;
        let skin = self.skin;
        let state = &mut self.contacts;
        {
            state.stamp = s.now;
            for (i, c) in state.fingers.iter_mut().enumerate() {
                let (f, load) = (s.f[i], &s.loads[i]);
                let pad = &pads[i];
                // The skin carries the load elastically; the contact's own micro-slip
                // adds Mindlin's displacement at the bristle's load.
                let micro = hertz.mindlin_displacement_m(
                    pad.bristle_n,
                    load.static_capacity_n,
                    s.radius[i],
                );
                c.in_contact = f > 0.0;
                c.normal_force_n = f;
                // What a sensor under the skin feels: the force the skin passes on.
                c.shear_force_n = Vector2::new(0.0, pad.skin_force_n(&skin));
                c.contact_radius_m = s.radius[i];
                // The contact patch rides on the sheared skin.
                c.location_m = Vector2::new(0.0, pad.skin_m);
                let rim = twist_rim_speed * s.radius[i];
                c.slip_velocity_m_per_s = if f > 0.0 {
                    Vector2::new(rim, s.slip_v)
                } else {
                    Vector2::zeros()
                };
                c.indentation_m = s.d[i];
                // The pad is pressed by its share of the elastic approach; a yielded
                // object's permanent dent is the object's own.
                c.pad_indentation_m = (s.d[i] - s.perm[i]).max(0.0) * hertz.pad_share;
                c.shear_displacement_m = Vector2::new(0.0, pad.skin_m + micro);
                c.load_ratio = if f > 0.0 { s.load_ratio[i] } else { 0.0 };
                c.thermal_effusivity = effusivity;
            }
        }
        let state = if self.faults.is_empty() {
            &self.contacts
        } else {
            // The sensor link's faults act on a copy: `contacts` stays the truth.
            self.faulted_contacts.copy_from(&self.contacts);
            if !self.faults.sensor(s.now, &mut self.faulted_contacts) {
                return;
            }
            &self.faulted_contacts
        };
        self.ports
            .contacts
            .publish_with(s.now, |out| out.copy_from(state));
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
