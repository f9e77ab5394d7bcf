use crate::time::Time;
use nalgebra::Vector2;

/// The physical state of one finger's contact: what a sensor model turns into a reading.
///
/// Produced by the simulator (or a reference instrument) and consumed by sensor
/// models, so sensor crates need not depend on the simulator. Never visible to
/// a pipeline stage: stages see only [`crate::TactileFrame`]s.
/// Pad frame: x lateral, y along the lift direction, z normal into the object.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FingerContact {
    /// Whether the pad touches the object.
    pub in_contact: bool,
    /// Normal force the pad exerts on the object, newtons, ≥ 0.
    pub normal_force_n: f64,
    /// Tangential (shear) force on the pad, newtons, (x lateral, y along lift).
    pub shear_force_n: Vector2<f64>,
    /// Hertz contact radius in metres.
    pub contact_radius_m: f64,
    /// Centre of the contact patch on the pad in metres, from the pad centre.
    pub location_m: Vector2<f64>,
    /// Sliding velocity of the object over the pad, m/s (zero while stuck).
    pub slip_velocity_m_per_s: Vector2<f64>,
    /// Normal indentation in metres: the approach of object and pad, both
    /// surfaces together.
    pub indentation_m: f64,
    /// The pad surface's own depression at the contact's centre, metres: the
    /// pad's share of `indentation_m` (equal to it against a rigid object, a
    /// small part of it against an object much softer than the pad). What a
    /// sensor that images its skin (GelSight) sees.
    pub pad_indentation_m: f64,
    /// Tangential displacement of the pad surface relative to the pad base,
    /// metres (x lateral, y along lift). Below capacity it follows
    /// Cattaneo–Mindlin partial slip, so it grows faster as the load nears
    /// capacity: the incipient-slip signal shear-sensitive sensors see.
    pub shear_displacement_m: Vector2<f64>,
    /// Tangential load over tangential capacity, Q/T in [0, 1] (1 in gross slip).
    pub load_ratio: f64,
    /// Thermal effusivity √(k ρ c) of the touched object, W s^½ m⁻² K⁻¹ (0 when
    /// unknown): how fast it draws heat from a warm fingertip, which thermal
    /// sensors read as the material (metal ≈ 10⁴, plastic ≈ 600, foam ≈ 40).
    pub thermal_effusivity: f64,
}

/// All fingers' physical contact at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ContactState {
    /// When this state held.
    pub stamp: Time,
    /// One entry per finger.
    pub fingers: Vec<FingerContact>,
}

impl ContactState {
    /// A no-contact state for `fingers` fingers. Allocates.
    pub fn new(fingers: usize) -> Self {
        ContactState {
            stamp: Time::ZERO,
            fingers: vec![FingerContact::default(); fingers],
        }
    }

    /// Copy `other` into this state; allocation-free when both have as many
    /// fingers (the derived `clone_from` would allocate a new vector).
    pub fn copy_from(&mut self, other: &ContactState) {
        self.stamp = other.stamp;
        self.fingers.clone_from(&other.fingers);
    }
}
