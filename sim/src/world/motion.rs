//! The grasp's and the object's motion in a step: rotation, the arm's rise, stick
//! or slip along the pads, free flight, the table, and drops out of the grasp.

use super::step_state::StepState;
use super::{Drive, GRAVITY_M_PER_S2, World};

impl World {
    /// Rotation θ: the arm's rotation plus the wrist, which follows its command at
    /// the wrist's speed. Before the arm moves: the load splits by θ.
    pub(super) fn rotate_grasp(&mut self, s: &mut StepState, drive: &Drive) {
        self.arm_rotation_rad += drive.rotation_rate_rad_per_s * s.dt;
        let w_step = self.hand.wrist_speed_rad_per_s * s.dt;
        self.wrist_rad += (self.wrist_command_rad - self.wrist_rad).clamp(-w_step, w_step);
        s.theta = self.arm_rotation_rad + self.wrist_rad;
        (s.sin_t, s.cos_t) = s.theta.sin_cos();
    }

    /// The arm follows the asked speed with bounded acceleration; the object's load
    /// m (g + a) − F_ext then splits by θ into the friction the pads must supply
    /// along them and the axial load between the sides (while both sides hold it),
    /// which the next step's balance uses.
    pub(super) fn move_arm(&mut self, s: &mut StepState, drive: &Drive) {
        let dt = s.dt;
        let dv_max = self.arm_max_accel_m_per_s2 * dt;
        let arm_speed = self.arm_speed_m_per_s
            + (drive.arm_speed_m_per_s - self.arm_speed_m_per_s).clamp(-dv_max, dv_max);
        let arm_accel = (arm_speed - self.arm_speed_m_per_s) / dt;
        self.arm_speed_m_per_s = arm_speed;
        s.arm_speed = arm_speed;
        s.arm_speed_t = arm_speed * s.cos_t;

        s.f_ext = drive.external_force_n;
        let load = s.mass_kg * (GRAVITY_M_PER_S2 + arm_accel) - s.f_ext;
        self.axial_load_n = if s.both_sides { load * s.sin_t } else { 0.0 };
        s.need = load * s.cos_t;
    }

    /// Stick or slip along the pads, or free flight when no pad touches: the
    /// object's speed `s.v_o`, the friction on it and whether it sticks. After the
    /// arm moved (the friction needed follows from its acceleration).
    pub(super) fn stick_or_slip(&self, s: &mut StepState) {
        s.v_o = self.object_speed_m_per_s;
        if s.touching && !self.truth.in_contact && self.truth.object_height_m > 0.0 {
            // Caught again in the air: its vertical fall speed, seen along the pads.
            s.v_o *= s.cos_t;
        }
        if s.touching {
            self.slide_in_pads(s);
        } else {
            self.fly_free(s);
        }
    }

    /// Held: the table carries a resting object, a stuck one moves with the arm
    /// while the friction it needs is within the capacity, and a sliding one feels
    /// kinetic friction until its relative motion stops within the capacity.
    fn slide_in_pads(&self, s: &mut StepState) {
        let m = s.mass_kg;
        let (need, capacity, arm_speed_t) = (s.need, s.capacity, s.arm_speed_t);
        if s.stuck && s.on_table && arm_speed_t <= 0.0 && need >= 0.0 {
            // The table carries the weight; the pads need supply nothing.
            s.friction = 0.0;
            s.v_o = 0.0;
        } else if s.stuck && need.abs() <= capacity {
            s.friction = need;
            s.v_o = arm_speed_t;
        } else {
            let g_t = GRAVITY_M_PER_S2 * s.cos_t;
            let ext_t = s.f_ext * s.cos_t;
            let rel = s.v_o - arm_speed_t;
            // Kinetic friction opposes the motion relative to the pads; at
            // breakaway (rel = 0) it acts the way the object needed it.
            let up = if rel == 0.0 { need > 0.0 } else { rel < 0.0 };
            let fr = if up {
                s.capacity_kinetic
            } else {
                -s.capacity_kinetic
            };
            let mut v_new = s.v_o + ((fr + ext_t) / m - g_t) * s.dt;
            // The table stops an object sliding into it, whichever way the pads point.
            if s.on_table && s.vertical(v_new) < 0.0 {
                v_new = 0.0;
            }
            let rel_new = v_new - arm_speed_t;
            let crossed = if up { rel_new >= 0.0 } else { rel_new <= 0.0 };
            if crossed && need.abs() <= capacity {
                s.stuck = true;
                v_new = arm_speed_t;
                s.friction = need;
            } else {
                s.stuck = false;
                s.friction = fr;
            }
            s.v_o = v_new;
        }
    }

    /// Free flight happens in the world frame: gravity pulls down whatever the
    /// grasp's rotation, and the height becomes the height above the table.
    fn fly_free(&self, s: &mut StepState) {
        if self.truth.in_contact {
            // At release the object keeps the vertical speed it had in the pads.
            s.v_o = s.vertical(s.v_o);
        }
        s.stuck = false;
        s.friction = 0.0;
        s.v_o += (s.f_ext / s.mass_kg - GRAVITY_M_PER_S2) * s.dt;
    }

    /// The object's new height, stopped by the table. Height is world-vertical:
    /// held, the object rises with the arm plus its slide along the pads (inclined
    /// by θ); free, `s.v_o` is already vertical. After stick or slip set its speed.
    pub(super) fn move_object(&mut self, s: &mut StepState) {
        let vertical_speed = if s.touching { s.vertical(s.v_o) } else { s.v_o };
        s.height = self.truth.object_height_m + vertical_speed * s.dt;
        if s.height <= 0.0 {
            s.height = 0.0;
            // On the table the object cannot move down: it comes to rest.
            if vertical_speed < 0.0 {
                s.v_o = 0.0;
            }
            // Resting on the table with the arm not rising: nothing slides.
            if s.arm_speed_t <= 0.0 {
                s.stuck = true;
            }
        }
        self.object_speed_m_per_s = s.v_o;
    }

    /// The slip over the pads, and drops: an object slid further than its contact
    /// length while airborne, or one falling free past the pads' reach, is out of
    /// the grasp. After the object moved, since the slip is this step's.
    pub(super) fn check_drops(&mut self, s: &mut StepState) {
        let dt = s.dt;
        s.slip_v = if s.touching {
            s.v_o - s.arm_speed_t
        } else {
            0.0
        };
        if s.touching {
            self.slip_distance_m += s.slip_v.abs() * dt;
            self.contact_length_m = 2.0 * s.radius[..self.n].iter().copied().fold(0.0, f64::max);
            if s.stuck || s.height <= 0.0 {
                self.airborne_slip_m = 0.0;
            } else {
                self.airborne_slip_m += s.slip_v.abs() * dt;
                if self.airborne_slip_m > self.contact_length_m {
                    s.dropped = true;
                }
            }
        } else if s.height > 0.0 {
            // Falling free beside the pads: once it has fallen past the pads' reach
            // (the last contact length) it is out of the grasp.
            self.airborne_slip_m += (s.v_o - s.arm_speed).abs() * dt;
            if self.airborne_slip_m > self.contact_length_m {
                s.dropped = true;
            }
        }
    }
}
