//! The first phases of a step: take the pipeline's newest command, then move the
//! fingers under it with the hand's force stop.

use super::World;
use super::step_state::StepState;
use crate::hand::FingerDrive;

impl World {
    /// Take the newest command in the hand's mode: finger setpoints, the wrist angle
    /// and the limits. First in the step, so the fingers move under this tick's command.
    pub(super) fn read_command(&mut self, s: &StepState) {
        let latest = self.ports.commands.latest(s.now);
        // A dropping link hands over no command; a lagging one an older command.
        if self.faults.commands_dropped(s.now) {
            return;
        }
        let (mut ever, mut stamp, mut cmd) =
            (latest.ever_received, latest.item.stamp, &latest.item.value);
        if let Some(old) = self.faults.lagged_command(s.now, ever, stamp, cmd) {
            (ever, stamp, cmd) = (old.ever_received, old.stamp, &old.value);
        }
        if ever && cmd.mode == self.hand.command_mode {
            if self.command_stamp != Some(stamp) {
                // A new command: the limit report starts afresh (it covers the steps
                // since the pipeline last commanded, so no limiting between ticks is missed).
                self.command_stamp = Some(stamp);
                self.limited_since_command = false;
                if cmd.fingers.iter().any(|v| !v.is_finite()) {
                    self.non_finite_commands += 1;
                }
            }
            for (c, v) in self.command.iter_mut().zip(&cmd.fingers) {
                *c = *v;
            }
            if let Some(w) = cmd.wrist_angle_rad {
                self.wrist_command_rad = w;
            }
            // A NaN limit is no instruction: the last one stays.
            if !cmd.force_limit_n.is_nan() {
                self.force_limit_n = cmd.force_limit_n.max(0.0);
            }
            if !cmd.speed_limit_per_s.is_nan() {
                self.speed_limit_m_per_s = self
                    .hand
                    .position_from_command_m(cmd.speed_limit_per_s.max(0.0));
            }
        }
    }

    /// Move the fingers to this step's positions `s.p` against the last step's
    /// contacts (object position and permanent indentation), noting in `s.limited`
    /// whether the force limit held one back. Before the contacts are solved: the
    /// contacts of this step follow from where the fingers end up.
    pub(super) fn drive_fingers(&mut self, s: &mut StepState) {
        if self.faults.stalled(s.now) {
            // A stalled drive: the fingers stay where they are.
            self.finger_speed_m_per_s = [0.0; gentlegrip_core::MAX_FINGERS];
            return;
        }
        // A dropped object is gone: nothing stalls, limits or pushes back on the fingers.
        s.limit_n = if s.held {
            self.force_limit_n
        } else {
            f64::INFINITY
        };
        match self.hand.drive {
            FingerDrive::Position {
                lag_s,
                max_speed_m_per_s,
                stall_force_n,
            } => self.drive_position_fingers(s, lag_s, max_speed_m_per_s, stall_force_n),
            FingerDrive::Torque {
                lever_m,
                finger_mass_kg,
                damping_n_s_per_m,
            } => self.drive_torque_fingers(s, lever_m, finger_mass_kg, damping_n_s_per_m),
        }
    }

    /// Position fingers follow their setpoints as a first-order lag under the speed
    /// limit; a closing finger stops at its motor's stall force (only while the
    /// object is held) and at the force limit, and fingers pressed past it yield.
    fn drive_position_fingers(
        &self,
        s: &mut StepState,
        lag_s: f64,
        max_speed_m_per_s: f64,
        stall_force_n: f64,
    ) {
        let (held, limit) = (s.held, s.limit_n);
        let perm_before = self.truth.permanent_indentation_m;
        let u_before = self.truth.axial_offset_m;
        let dt = s.dt;
        let p = &mut s.p;
        let speed = max_speed_m_per_s.min(self.speed_limit_m_per_s);
        for i in 0..self.n {
            let target = self.hand.position_from_command_m(self.command[i]);
            let v = ((target - p[i]) / lag_s).clamp(-speed, speed);
            let mut candidate = *p;
            candidate[i] = (p[i] + v * dt).clamp(0.0, self.hand.stroke_m);
            if candidate[i] <= p[i] {
                *p = candidate;
                continue;
            }
            // The motor's own stall, felt on this finger alone.
            let own = self.force(i, self.indentation(i, &candidate, u_before), perm_before[i]);
            if held && own > stall_force_n {
                continue;
            }
            // The commanded limit holds for every finger: closing this one
            // pushes the object into the opposite side's fingers too.
            s.limited |= self.stop_at_limit(i, &mut candidate, p[i], &perm_before, u_before, limit);
            *p = candidate;
        }
        if limit.is_finite() {
            let yielded;
            (yielded, s.balanced_u) = self.yield_to_limit(p, &perm_before, limit, speed * dt);
            s.limited |= yielded;
        }
    }

    /// Torque fingers integrate m_f p̈ = τ / L − F − b ṗ in sub-steps, the drive
    /// force capped at the force limit and braked there by the force stop.
    fn drive_torque_fingers(
        &mut self,
        s: &mut StepState,
        lever_m: f64,
        finger_mass_kg: f64,
        damping_n_s_per_m: f64,
    ) {
        let (held, limit) = (s.held, s.limit_n);
        let perm_before = self.truth.permanent_indentation_m;
        let u_before = self.truth.axial_offset_m;
        // Sub-steps keep the explicit integration stable on stiff contacts.
        const SUB: usize = 10;
        let h = s.dt / SUB as f64;
        let p = &mut s.p;
        // The commanded force limit caps the drive force, as a motor current
        // limit does: a back-drivable finger cannot press harder than its drive.
        for _ in 0..SUB {
            for i in 0..self.n {
                let f = if held {
                    self.force(i, self.indentation(i, p, u_before), perm_before[i])
                } else {
                    0.0
                };
                let asked = self.command[i] / lever_m;
                let drive = asked.min(limit);
                s.limited |= asked > limit && f > 0.0;
                let a =
                    (drive - f - damping_n_s_per_m * self.finger_speed_m_per_s[i]) / finger_mass_kg;
                self.finger_speed_m_per_s[i] += a * h;
                let before = p[i];
                p[i] += self.finger_speed_m_per_s[i] * h;
                if p[i] < 0.0 || p[i] > self.hand.stroke_m {
                    p[i] = p[i].clamp(0.0, self.hand.stroke_m);
                    self.finger_speed_m_per_s[i] = 0.0;
                }
                // The drive cap alone lets the fingertip's momentum carry it
                // past the limit on impact, and two fingers opposing one can
                // press it past: the force stop brakes the finger there.
                if p[i] > before && self.stop_at_limit(i, p, before, &perm_before, u_before, limit)
                {
                    self.finger_speed_m_per_s[i] = 0.0;
                    s.limited = true;
                }
            }
        }
    }
}
