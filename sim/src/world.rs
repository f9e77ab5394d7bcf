//! The physics of grip-and-lift with a parallel jaw, a 3-finger gripper or a torque hand.
//!
//! Fixed step (1 kHz default). Fingers close along one axis from two sides
//! (see [`crate::HandModel`]):
//! - Laterally quasi-static: the object sits at the position u along the closing
//!   axis where Σ_A F(d_i) − Σ_B F(d_j) + L = 0, with d_A = p − g₀ − u,
//!   d_B = p − g₀ + u, g₀ = (W_open − w)/2, Hertz F(d), and L the axial share of
//!   the load, (m (g + a) − F_ext) sin θ, once both sides hold the object
//!   (paper 001 eq 3: the weight's normal share m g sin θ between opposing fingers).
//!   Above the yield force the excess indentation becomes permanent.
//! - Along the pads, dynamic: tangential capacity T = Σᵢ μ Fᵢ + τ Aᵢ (kinetic: μ_k).
//!   The object sticks while the friction it needs, Q = (m (g + a_arm) − F_ext) cos θ,
//!   is within ±T; on the table with the arm not rising, the table carries it.
//!   Below capacity each pad shears by the Cattaneo–Mindlin displacement.
//!   Gross slip: kinetic friction opposes the relative motion until the relative
//!   velocity crosses zero with |Q| ≤ T.
//! - An object slid by more than its contact length 2a while airborne is dropped;
//!   one pressed above its break force by any finger is broken for good.
//! - Mass may grow (pouring), an external vertical force may push, and the grasp may
//!   be rotated by θ (scenario rotation plus the wrist command).
//! - A centre of mass off the grasp axis by e twists the object with torque Q·e;
//!   beyond the torsional capacity Σ (3π/16) μ F a + (2π/3) τ a³ it twists in the
//!   grasp (torsional slip), and past 45° it has turned out of the grasp (dropped).
//!
//! - Each command carries a force limit and, for position hands, a speed limit,
//!   enforced inside every step (the hand's own force stop, acting between control
//!   ticks): a position finger closes only if no finger's force, with the object
//!   re-balanced, would exceed the limit, and a finger pressed past it (by the other
//!   side or by the load) yields at up to its speed; a torque finger's drive force
//!   τ/L is capped at the limit, like a motor current limit.
//! - Free flight is in the world frame: a released object falls at g whatever the
//!   grasp's rotation, and is dropped once it has fallen past the pads' reach.
//!
//! Simplification: the slide coordinate is along the pads and the table is only
//! met near θ = 0 (rotations happen after lift-off); the object's height is
//! world-vertical.

use crate::error::SimError;
use crate::hand::{FingerDrive, HandModel, Side};
use crate::hertz::{HertzContact, tangential_capacity_n};
use crate::object::ObjectSpec;
use gentlegrip_core::MAX_FINGERS;
use gentlegrip_core::handoff::{Publisher, Subscriber, handoff};
use gentlegrip_core::{ActuatorCommand, ContactState, GripperState, Time};
use nalgebra::Vector2;

/// Standard gravity, m/s².
pub const GRAVITY_M_PER_S2: f64 = 9.81;

/// Ground truth of one physics step. Never visible to a pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Truth {
    /// Simulation time.
    pub now: Time,
    /// Number of fingers in use (entries beyond it are zero).
    pub fingers: usize,
    /// Normal force per finger, newtons.
    pub grip_force_n: [f64; MAX_FINGERS],
    /// Total indentation per finger, metres (elastic plus permanent).
    pub indentation_m: [f64; MAX_FINGERS],
    /// Permanent (plastic) indentation per finger, metres.
    pub permanent_indentation_m: [f64; MAX_FINGERS],
    /// Finger positions, metres from open.
    pub finger_pos_m: [f64; MAX_FINGERS],
    /// Object position along the closing axis, metres (positive: towards side B).
    pub axial_offset_m: f64,
    /// Friction the pads exert on the object along the pads, newtons (up positive).
    pub friction_n: f64,
    /// Static tangential capacity Σ μF + τA, newtons.
    pub capacity_n: f64,
    /// Object velocity relative to the pads along the pads, m/s (negative: sliding down).
    pub slip_velocity_m_per_s: f64,
    /// Whether the contact sticks.
    pub stuck: bool,
    /// Object mass now (it grows while pouring), kilograms.
    pub mass_kg: f64,
    /// External vertical force on the object, up positive, newtons.
    pub external_force_n: f64,
    /// Grasp rotation θ, radians.
    pub rotation_rad: f64,
    /// Centre-of-mass offset from the grasp axis now, metres.
    pub com_offset_m: f64,
    /// Twist of the object in the grasp about the closing axis, radians.
    pub tilt_rad: f64,
    /// Whether the object twists (torsional slip) this step.
    pub twisting: bool,
    /// Object height above its resting place on the table, metres (world-vertical).
    pub object_height_m: f64,
    /// Arm (gripper) height above its start, metres.
    pub arm_height_m: f64,
    /// Whether any pad touches the object.
    pub in_contact: bool,
    /// The object broke (irreversible).
    pub broken: bool,
    /// The object slid out of the grasp.
    pub dropped: bool,
}

impl Truth {
    /// The largest finger force, newtons.
    pub fn max_grip_force_n(&self) -> f64 {
        self.grip_force_n[..self.fingers]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    }
    /// The largest total indentation, metres.
    pub fn max_indentation_m(&self) -> f64 {
        self.indentation_m[..self.fingers]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    }
    /// The largest permanent indentation, metres.
    pub fn max_permanent_indentation_m(&self) -> f64 {
        self.permanent_indentation_m[..self.fingers]
            .iter()
            .copied()
            .fold(0.0, f64::max)
    }
}

/// The world's ends of the links to the pipeline's simulated sensor and hand.
pub struct WorldPorts {
    /// Publishes the contact state every step.
    pub contacts: Publisher<ContactState>,
    /// Publishes the hand state every step.
    pub gripper: Publisher<GripperState>,
    /// Receives the hand commands.
    pub commands: Subscriber<ActuatorCommand>,
}

/// The far ends of a world's links, for driving it without a pipeline
/// (tests, calibration sessions, custom rigs).
pub struct WorldHandles {
    /// Send hand commands (in the hand's command mode).
    pub commands: Publisher<ActuatorCommand>,
    /// The newest contact state.
    pub contacts: Subscriber<ContactState>,
    /// The newest hand state.
    pub gripper: Subscriber<GripperState>,
}

/// Create the links of a world with `fingers` fingers commanded in `model`'s mode.
pub fn links(model: &HandModel) -> (WorldPorts, WorldHandles) {
    let n = model.fingers();
    let (contacts_tx, contacts_rx) = handoff(ContactState::new(n));
    let (state_tx, state_rx) = handoff(GripperState::new(n));
    let (cmd_tx, cmd_rx) = handoff(ActuatorCommand::new(model.command_mode, n));
    (
        WorldPorts {
            contacts: contacts_tx,
            gripper: state_tx,
            commands: cmd_rx,
        },
        WorldHandles {
            commands: cmd_tx,
            contacts: contacts_rx,
            gripper: state_rx,
        },
    )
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
    /// Rotation of the grasp by the arm, rad/s.
    pub rotation_rate_rad_per_s: f64,
    /// Sideways motion of the centre of mass, m/s (contents sloshing).
    pub com_shift_rate_m_per_s: f64,
}

/// One object in a hand on an arm above a table.
pub struct World {
    object: ObjectSpec,
    hand: HandModel,
    hertz: HertzContact,
    dt: Time,
    arm_max_accel_m_per_s2: f64,
    ports: WorldPorts,
    n: usize,
    command: [f64; MAX_FINGERS],
    force_limit_n: f64,
    speed_limit_m_per_s: f64,
    command_stamp: Option<Time>,
    limited_since_command: bool,
    wrist_command_rad: f64,
    finger_speed_m_per_s: [f64; MAX_FINGERS],
    arm_rotation_rad: f64,
    wrist_rad: f64,
    axial_load_n: f64,
    com_offset_m: f64,
    tilt_speed_rad_per_s: f64,
    arm_speed_m_per_s: f64,
    object_speed_m_per_s: f64,
    airborne_slip_m: f64,
    contact_length_m: f64,
    slip_distance_m: f64,
    squeeze_work_j: f64,
    truth: Truth,
}

impl World {
    /// A world with the object resting on the table between open fingers.
    pub fn new(
        object: ObjectSpec,
        hand: HandModel,
        dt: Time,
        ports: WorldPorts,
    ) -> Result<Self, SimError> {
        object.validate("<world>")?;
        let n = hand.fingers();
        if n == 0
            || n > MAX_FINGERS
            || !hand.sides.contains(&Side::A)
            || !hand.sides.contains(&Side::B)
        {
            return Err(SimError::InvalidObject {
                origin: "<world>".into(),
                object: object.name.clone(),
                key: "hand".into(),
                why: format!("a hand needs 2 to {MAX_FINGERS} fingers on both sides"),
            });
        }
        if object.width_m >= hand.open_width_m {
            return Err(SimError::InvalidObject {
                origin: "<world>".into(),
                object: object.name.clone(),
                key: "width_m".into(),
                why: format!(
                    "{} m does not fit between the open pads ({} m)",
                    object.width_m, hand.open_width_m
                ),
            });
        }
        let hertz = HertzContact::new(
            object.elastic_modulus_pa,
            object.poisson_ratio,
            object.radius_m,
            hand.pad_modulus_pa,
            hand.pad_poisson_ratio,
            hand.pad_radius_m,
        );
        let mass_kg = object.mass_kg;
        let com_offset_m = object.com_offset_m;
        Ok(World {
            object,
            hand,
            hertz,
            dt,
            arm_max_accel_m_per_s2: 1.0,
            ports,
            n,
            command: [0.0; MAX_FINGERS],
            force_limit_n: f64::INFINITY,
            speed_limit_m_per_s: f64::INFINITY,
            command_stamp: None,
            limited_since_command: false,
            wrist_command_rad: 0.0,
            finger_speed_m_per_s: [0.0; MAX_FINGERS],
            arm_rotation_rad: 0.0,
            wrist_rad: 0.0,
            axial_load_n: 0.0,
            com_offset_m,
            tilt_speed_rad_per_s: 0.0,
            arm_speed_m_per_s: 0.0,
            object_speed_m_per_s: 0.0,
            airborne_slip_m: 0.0,
            contact_length_m: 0.0,
            slip_distance_m: 0.0,
            squeeze_work_j: 0.0,
            truth: Truth {
                fingers: n,
                stuck: true,
                mass_kg,
                ..Truth::default()
            },
        })
    }

    /// A world with its links created, returning the far ends.
    pub fn standalone(
        object: ObjectSpec,
        hand: HandModel,
        dt: Time,
    ) -> Result<(Self, WorldHandles), SimError> {
        let (ports, handles) = links(&hand);
        Ok((World::new(object, hand, dt, ports)?, handles))
    }

    /// Limit the arm's acceleration, m/s² (default 1 m/s²).
    pub fn set_arm_accel_limit(&mut self, accel_m_per_s2: f64) {
        self.arm_max_accel_m_per_s2 = accel_m_per_s2.max(0.0);
    }

    /// The finger position (metres from open) at which a symmetric two-sided grasp
    /// presses with `force_n` on the undeformed, centred object: the inverse of the
    /// contact law, for tests and rigs.
    pub fn position_for_force_m(&self, force_n: f64) -> f64 {
        self.gap_m() + self.hertz.indentation_m(force_n)
    }

    /// The object simulated.
    pub fn object(&self) -> &ObjectSpec {
        &self.object
    }
    /// The hand simulated.
    pub fn hand(&self) -> &HandModel {
        &self.hand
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
    /// Work done squeezing the object, Σᵢ ∫ Fᵢ ddᵢ over loading, joules.
    pub fn squeeze_work_j(&self) -> f64 {
        self.squeeze_work_j
    }

    fn gap_m(&self) -> f64 {
        0.5 * (self.hand.open_width_m - self.object.width_m)
    }

    /// Total indentation of finger `i` at positions `p` with the object at `u`.
    fn indentation(&self, i: usize, p: &[f64; MAX_FINGERS], u: f64) -> f64 {
        let s = if self.hand.sides[i] == Side::A { -u } else { u };
        (p[i] - self.gap_m() + s).max(0.0)
    }

    fn force(&self, d: f64, perm: f64) -> f64 {
        self.hertz.force_n(d - perm)
    }

    /// The object's axial position: Newton's method on the (decreasing) force balance,
    /// warm-started from the last step and guarded by a bisection bracket.
    // Fingers index several parallel per-finger arrays at once.
    #[allow(clippy::needless_range_loop)]
    fn solve_axial(&self, p: &[f64; MAX_FINGERS], perm: &[f64; MAX_FINGERS], load: f64) -> f64 {
        let residual = |u: f64| {
            let (mut f, mut df) = (load, 0.0);
            for i in 0..self.n {
                let d = self.indentation(i, p, u) - perm[i];
                if d > 0.0 {
                    let (fi, ki) = (self.hertz.force_n(d), self.hertz.stiffness_n_per_m(d));
                    if self.hand.sides[i] == Side::A {
                        f += fi;
                    } else {
                        f -= fi;
                    }
                    df -= ki;
                }
            }
            (f, df)
        };
        let span = self.hand.open_width_m;
        let (mut lo, mut hi) = (-span, span);
        let mut u = self.truth.axial_offset_m.clamp(lo, hi);
        for _ in 0..60 {
            let (f, df) = residual(u);
            if f.abs() < 1e-9 {
                break;
            }
            if f > 0.0 {
                lo = u
            } else {
                hi = u
            }
            let newton = if df < 0.0 { u - f / df } else { f64::NAN };
            u = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo < 1e-12 {
                break;
            }
        }
        u
    }

    /// The largest finger force with the fingers at `p` and the object re-balanced.
    fn max_force_n(&self, p: &[f64; MAX_FINGERS], perm: &[f64; MAX_FINGERS]) -> f64 {
        let u = self.solve_axial(p, perm, self.axial_load_n);
        (0..self.n)
            .map(|i| self.force(self.indentation(i, p, u), perm[i]))
            .fold(0.0, f64::max)
    }

    /// Whether fingers at `p` press past `limit`: finger `i` on its own, or any finger
    /// once the object is re-balanced (checked only near the limit, where it matters).
    fn presses_past(
        &self,
        i: usize,
        p: &[f64; MAX_FINGERS],
        perm: &[f64; MAX_FINGERS],
        u_before: f64,
        limit: f64,
    ) -> bool {
        if self.force(self.indentation(i, p, u_before), perm[i]) > limit {
            return true;
        }
        let near = (0..self.n)
            .any(|j| self.force(self.indentation(j, p, u_before), perm[j]) > 0.5 * limit);
        near && self.max_force_n(p, perm) > limit
    }

    /// The hand's force stop for a finger `i` closing from `from` to `p[i]`: if that
    /// presses past `limit`, move it back to the furthest position that does not
    /// (bisection) and return true.
    fn stop_at_limit(
        &self,
        i: usize,
        p: &mut [f64; MAX_FINGERS],
        from: f64,
        perm: &[f64; MAX_FINGERS],
        u_before: f64,
        limit: f64,
    ) -> bool {
        if !limit.is_finite() || !self.presses_past(i, p, perm, u_before, limit) {
            return false;
        }
        let (mut lo, mut hi) = (from, p[i]);
        for _ in 0..12 {
            p[i] = 0.5 * (lo + hi);
            if self.presses_past(i, p, perm, u_before, limit) {
                hi = p[i];
            } else {
                lo = p[i];
            }
        }
        p[i] = lo;
        true
    }

    /// Position fingers pressed past `limit` (by the other side or by the load)
    /// yield, each by at most `max_step_m` this step: the hand's force stop acting
    /// between control ticks. A few Newton steps on each finger's own contact
    /// stiffness; the object's re-balancing is why one is not enough. Returns
    /// whether any finger yielded, and the object's axial position for the final
    /// `p` when the last balance solved was for it (the step then need not solve again).
    #[allow(clippy::needless_range_loop)]
    fn yield_to_limit(
        &self,
        p: &mut [f64; MAX_FINGERS],
        perm: &[f64; MAX_FINGERS],
        limit: f64,
        max_step_m: f64,
    ) -> (bool, Option<f64>) {
        let start = *p;
        let mut yielded = false;
        for _ in 0..4 {
            let u = self.solve_axial(p, perm, self.axial_load_n);
            let mut moved = false;
            for i in 0..self.n {
                let d = self.indentation(i, p, u);
                let elastic = d - perm[i];
                let f = self.force(d, perm[i]);
                if f <= limit || elastic <= 0.0 {
                    continue;
                }
                let k = self.hertz.stiffness_n_per_m(elastic);
                let back = if k > 0.0 { (f - limit) / k } else { elastic };
                let floor = (start[i] - max_step_m).max(0.0);
                let next = (p[i] - back).max(floor);
                if next < p[i] {
                    p[i] = next;
                    moved = true;
                }
            }
            if !moved {
                return (yielded, Some(u));
            }
            yielded = true;
        }
        (yielded, None)
    }

    /// Advance one step under `drive`. Real-time safe: no allocation.
    // Fingers index several parallel per-finger arrays at once.
    #[allow(clippy::needless_range_loop)]
    pub fn step(&mut self, drive: Drive) {
        let dt = self.dt.as_secs_f64();
        let now = self.truth.now + self.dt;
        let g = GRAVITY_M_PER_S2;
        let m = self.truth.mass_kg + drive.pour_rate_kg_per_s.max(0.0) * dt;
        let n = self.n;

        let latest = self.ports.commands.latest(now);
        if latest.ever_received && latest.item.value.mode == self.hand.command_mode {
            let cmd = &latest.item.value;
            if self.command_stamp != Some(latest.item.stamp) {
                // A new command: the limit report starts afresh (it covers the steps
                // since the pipeline last commanded, so no limiting between ticks is missed).
                self.command_stamp = Some(latest.item.stamp);
                self.limited_since_command = false;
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

        // Fingers.
        let perm_before = self.truth.permanent_indentation_m;
        let u_before = self.truth.axial_offset_m;
        let mut p = self.truth.finger_pos_m;
        // Whether the hand's force limit held a finger back this step (reported to the pipeline).
        let mut limited = false;
        // The object's balance for the final finger positions, if the limit already solved it.
        let mut balanced_u = None;
        // A dropped object is gone: nothing stalls, limits or pushes back on the fingers.
        let held = !self.truth.dropped;
        let limit = if held {
            self.force_limit_n
        } else {
            f64::INFINITY
        };
        match self.hand.drive {
            FingerDrive::Position {
                lag_s,
                max_speed_m_per_s,
                stall_force_n,
            } => {
                let speed = max_speed_m_per_s.min(self.speed_limit_m_per_s);
                for i in 0..n {
                    let target = self.hand.position_from_command_m(self.command[i]);
                    let v = ((target - p[i]) / lag_s).clamp(-speed, speed);
                    let mut candidate = p;
                    candidate[i] = (p[i] + v * dt).clamp(0.0, self.hand.stroke_m);
                    if candidate[i] <= p[i] {
                        p = candidate;
                        continue;
                    }
                    // The motor's own stall, felt on this finger alone.
                    let own = self.force(self.indentation(i, &candidate, u_before), perm_before[i]);
                    if held && own > stall_force_n {
                        continue;
                    }
                    // The commanded limit holds for every finger: closing this one
                    // pushes the object into the opposite side's fingers too.
                    limited |=
                        self.stop_at_limit(i, &mut candidate, p[i], &perm_before, u_before, limit);
                    p = candidate;
                }
                if limit.is_finite() {
                    let yielded;
                    (yielded, balanced_u) =
                        self.yield_to_limit(&mut p, &perm_before, limit, speed * dt);
                    limited |= yielded;
                }
            }
            FingerDrive::Torque {
                lever_m,
                finger_mass_kg,
                damping_n_s_per_m,
            } => {
                // Sub-steps keep the explicit integration stable on stiff contacts.
                const SUB: usize = 10;
                let h = dt / SUB as f64;
                // The commanded force limit caps the drive force, as a motor current
                // limit does: a back-drivable finger cannot press harder than its drive.
                for _ in 0..SUB {
                    for i in 0..n {
                        let f = if held {
                            self.force(self.indentation(i, &p, u_before), perm_before[i])
                        } else {
                            0.0
                        };
                        let asked = self.command[i] / lever_m;
                        let drive = asked.min(limit);
                        limited |= asked > limit && f > 0.0;
                        let a = (drive - f - damping_n_s_per_m * self.finger_speed_m_per_s[i])
                            / finger_mass_kg;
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
                        if p[i] > before
                            && self.stop_at_limit(i, &mut p, before, &perm_before, u_before, limit)
                        {
                            self.finger_speed_m_per_s[i] = 0.0;
                            limited = true;
                        }
                    }
                }
            }
        }

        let mut perm = perm_before;
        let mut d = [0.0; MAX_FINGERS];
        let mut f = [0.0; MAX_FINGERS];
        let u = match (self.truth.dropped, balanced_u) {
            (true, _) => u_before,
            (false, Some(u)) => u,
            (false, None) => self.solve_axial(&p, &perm_before, self.axial_load_n),
        };
        let mut capacity = 0.0;
        let mut capacity_kinetic = 0.0;
        let mut caps = [0.0; MAX_FINGERS];
        let mut radius = [0.0; MAX_FINGERS];
        let mut broken = self.truth.broken;
        let (mu, mu_k, tau) = (
            self.object.friction_static,
            self.object.friction_kinetic,
            self.object.shear_strength_pa,
        );
        for i in 0..n {
            if self.truth.dropped {
                continue;
            }
            d[i] = self.indentation(i, &p, u);
            // Perfectly plastic above the yield force: the excess indentation stays.
            if let Some(fy) = self.object.yield_force_n {
                perm[i] = perm[i].max(d[i] - self.hertz.indentation_m(fy));
            }
            f[i] = self.force(d[i], perm[i]);
            if d[i] > self.truth.indentation_m[i] {
                self.squeeze_work_j += 0.5
                    * (f[i] + self.truth.grip_force_n[i])
                    * (d[i] - self.truth.indentation_m[i]);
            }
            let elastic = (d[i] - perm[i]).max(0.0);
            let area = self.hertz.area_at_indentation_m2(elastic);
            radius[i] = self.hertz.radius_m(elastic);
            caps[i] = tangential_capacity_n(mu, f[i], tau, area);
            capacity += caps[i];
            capacity_kinetic += tangential_capacity_n(mu_k, f[i], tau, area);
            broken |= self.object.break_force_n.is_some_and(|fb| f[i] > fb);
        }
        let touching = f[..n].iter().any(|&x| x > 0.0);
        let both_sides = (0..n).any(|i| f[i] > 0.0 && self.hand.sides[i] == Side::A)
            && (0..n).any(|i| f[i] > 0.0 && self.hand.sides[i] == Side::B);

        // Rotation θ: the arm's rotation plus the wrist, which follows its command.
        self.arm_rotation_rad += drive.rotation_rate_rad_per_s * dt;
        let w_step = self.hand.wrist_speed_rad_per_s * dt;
        self.wrist_rad += (self.wrist_command_rad - self.wrist_rad).clamp(-w_step, w_step);
        let theta = self.arm_rotation_rad + self.wrist_rad;
        let (sin_t, cos_t) = theta.sin_cos();

        // The arm follows the asked speed with bounded acceleration.
        let dv_max = self.arm_max_accel_m_per_s2 * dt;
        let arm_speed = self.arm_speed_m_per_s
            + (drive.arm_speed_m_per_s - self.arm_speed_m_per_s).clamp(-dv_max, dv_max);
        let arm_accel = (arm_speed - self.arm_speed_m_per_s) / dt;
        self.arm_speed_m_per_s = arm_speed;
        let arm_speed_t = arm_speed * cos_t;

        let f_ext = drive.external_force_n;
        let load = m * (g + arm_accel) - f_ext;
        self.axial_load_n = if both_sides { load * sin_t } else { 0.0 };
        let on_table = self.truth.object_height_m <= 0.0;
        // World-vertical speed of an object sliding at `v` along the pads (inclined by
        // θ) while the fingers carry it sideways with the arm.
        let vertical = |v: f64| v * cos_t + arm_speed * sin_t * sin_t;
        // Friction the pads must supply for the object to move with the arm.
        let need = load * cos_t;
        let g_t = g * cos_t;
        let ext_t = f_ext * cos_t;
        let mut stuck = self.truth.stuck;
        let mut v_o = self.object_speed_m_per_s;
        if touching && !self.truth.in_contact && self.truth.object_height_m > 0.0 {
            // Caught again in the air: its vertical fall speed, seen along the pads.
            v_o *= cos_t;
        }
        let friction;
        if touching {
            if stuck && on_table && arm_speed_t <= 0.0 && need >= 0.0 {
                // The table carries the weight; the pads need supply nothing.
                friction = 0.0;
                v_o = 0.0;
            } else if stuck && need.abs() <= capacity {
                friction = need;
                v_o = arm_speed_t;
            } else {
                let rel = v_o - arm_speed_t;
                // Kinetic friction opposes the motion relative to the pads; at
                // breakaway (rel = 0) it acts the way the object needed it.
                let up = if rel == 0.0 { need > 0.0 } else { rel < 0.0 };
                let fr = if up {
                    capacity_kinetic
                } else {
                    -capacity_kinetic
                };
                let mut v_new = v_o + ((fr + ext_t) / m - g_t) * dt;
                // The table stops an object sliding into it, whichever way the pads point.
                if on_table && vertical(v_new) < 0.0 {
                    v_new = 0.0;
                }
                let rel_new = v_new - arm_speed_t;
                let crossed = if up { rel_new >= 0.0 } else { rel_new <= 0.0 };
                if crossed && need.abs() <= capacity {
                    stuck = true;
                    v_new = arm_speed_t;
                    friction = need;
                } else {
                    stuck = false;
                    friction = fr;
                }
                v_o = v_new;
            }
        } else {
            // Free flight happens in the world frame: gravity pulls down whatever the
            // grasp's rotation, and the height becomes the height above the table.
            if self.truth.in_contact {
                // At release the object keeps the vertical speed it had in the pads.
                v_o = vertical(v_o);
            }
            stuck = false;
            friction = 0.0;
            v_o += (f_ext / m - g) * dt;
        }
        // Height is world-vertical: held, the object rises with the arm plus its
        // slide along the pads (inclined by θ); free, `v_o` is already vertical.
        let vertical_speed = if touching { vertical(v_o) } else { v_o };
        let mut h = self.truth.object_height_m + vertical_speed * dt;
        if h <= 0.0 {
            h = 0.0;
            // On the table the object cannot move down: it comes to rest.
            if vertical_speed < 0.0 {
                v_o = 0.0;
            }
            // Resting on the table with the arm not rising: nothing slides.
            if arm_speed_t <= 0.0 {
                stuck = true;
            }
        }
        self.object_speed_m_per_s = v_o;

        let slip_v = if touching { v_o - arm_speed_t } else { 0.0 };
        let mut dropped = self.truth.dropped;
        if touching {
            self.slip_distance_m += slip_v.abs() * dt;
            self.contact_length_m = 2.0 * radius[..n].iter().copied().fold(0.0, f64::max);
            if stuck || h <= 0.0 {
                self.airborne_slip_m = 0.0;
            } else {
                self.airborne_slip_m += slip_v.abs() * dt;
                if self.airborne_slip_m > self.contact_length_m {
                    dropped = true;
                }
            }
        } else if h > 0.0 {
            // Falling free beside the pads: once it has fallen past the pads' reach
            // (the last contact length) it is out of the grasp.
            self.airborne_slip_m += (v_o - arm_speed).abs() * dt;
            if self.airborne_slip_m > self.contact_length_m {
                dropped = true;
            }
        }

        // Torsion: the weight's lever arm about the closing axis against the contacts'
        // torsional capacity Σ (3π/16) μ F a + (2π/3) τ a³ (Hertz contact in full slip).
        self.com_offset_m += drive.com_shift_rate_m_per_s * dt;
        let torque = if touching && !(on_table && friction == 0.0) {
            need * self.com_offset_m
        } else {
            0.0
        };
        let mut torsion_capacity = 0.0;
        let mut torsion_kinetic = 0.0;
        for i in 0..n {
            let a = radius[i];
            let tau_part = 2.0 * std::f64::consts::PI / 3.0 * tau * a * a * a;
            torsion_capacity += 3.0 * std::f64::consts::PI / 16.0 * mu * f[i] * a + tau_part;
            torsion_kinetic += 3.0 * std::f64::consts::PI / 16.0 * mu_k * f[i] * a + tau_part;
        }
        let inertia = 0.5 * m * (0.5 * self.object.width_m).powi(2);
        let mut tilt = self.truth.tilt_rad;
        let twisting = if self.tilt_speed_rad_per_s == 0.0 && torque.abs() <= torsion_capacity {
            false
        } else {
            // Kinetic torsional friction opposes the twist; it stops once the twist would reverse.
            let opposing = if self.tilt_speed_rad_per_s != 0.0 {
                self.tilt_speed_rad_per_s.signum()
            } else {
                torque.signum()
            };
            let w_new =
                self.tilt_speed_rad_per_s + (torque - opposing * torsion_kinetic) / inertia * dt;
            self.tilt_speed_rad_per_s =
                if w_new * opposing <= 0.0 && torque.abs() <= torsion_capacity {
                    0.0
                } else {
                    w_new
                };
            tilt += self.tilt_speed_rad_per_s * dt;
            self.tilt_speed_rad_per_s != 0.0
        };
        if !touching {
            self.tilt_speed_rad_per_s = 0.0;
        }
        // An object twisted beyond 45° has turned out of the grasp.
        if tilt.abs() > std::f64::consts::FRAC_PI_4 {
            dropped = true;
        }
        let twist_rim_speed = self.tilt_speed_rad_per_s;

        self.truth = Truth {
            now,
            fingers: n,
            grip_force_n: f,
            indentation_m: d,
            permanent_indentation_m: perm,
            finger_pos_m: p,
            axial_offset_m: u,
            friction_n: friction,
            capacity_n: capacity,
            slip_velocity_m_per_s: slip_v,
            stuck,
            mass_kg: m,
            external_force_n: f_ext,
            rotation_rad: theta,
            com_offset_m: self.com_offset_m,
            tilt_rad: tilt,
            twisting,
            object_height_m: h,
            arm_height_m: self.truth.arm_height_m + arm_speed * dt,
            in_contact: touching,
            broken,
            dropped,
        };

        let hertz = self.hertz;
        let effusivity = self.object().thermal_effusivity;
        self.ports.contacts.publish_with(now, |state| {
            state.stamp = now;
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
                    Vector2::new(rim, slip_v)
                } else {
                    Vector2::zeros()
                };
                c.indentation_m = d[i];
                c.shear_displacement_m = Vector2::new(0.0, -shear);
                c.load_ratio = load_ratio;
                c.thermal_effusivity = effusivity;
            }
        });
        self.limited_since_command |= limited;
        let limited_since = self.limited_since_command;
        let hand = &self.hand;
        let wrist = self.wrist_rad;
        let theta = self.arm_rotation_rad + self.wrist_rad;
        self.ports.gripper.publish_with(now, |s| {
            s.stamp = now;
            for (i, pos) in s.positions.iter_mut().enumerate() {
                *pos = hand.position_to_unit(p[i]);
            }
            // None of the simulated hands reports its own force.
            s.forces_n.fill(f64::NAN);
            s.wrist_angle_rad = wrist;
            s.grasp_rotation_rad = theta;
            s.force_limited = limited_since;
        });
    }
}
