//! # gentlegrip-minimum-force
//!
//! How firmly a parallel jaw must squeeze to hold an object, from
//! *how-firm-should-a-grasp-be* (paper 003, §III):
//!
//! - **Eq 2, apparent contact area** of a Hertz contact under normal force F:
//!   A(F) = π a², a = (3 F R* / 4 E*)^{1/3}, so A = π (3R*/4E*)^{2/3} F^{2/3}
//!   ([`ContactGeometry::area_m2`]). E* is the effective modulus,
//!   1/E* = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂, and R* the effective radius,
//!   1/R* = 1/R₁ + 1/R₂.
//! - **Eq 1, the hold condition**: friction μF plus adhesion τA(F) carries
//!   the weight. The paper writes one term, μF + τA = mg; with `jaws` pads
//!   sharing the load it is jaws · (μF + τA(F)) = mg ([`HoldProblem`]). We
//!   use two jaws for a parallel gripper, as the simulator does.
//! - **Eq 5, the least such force** f(θ) = min{F : jaws(μF + τA(F)) ≥ mg}
//!   ([`HoldProblem::minimum_force_n`]). With x = F^{1/3} the condition is
//!   the cubic μx³ + kx² − w = 0, k = τπ(3R*/4E*)^{2/3}, w = mg/jaws. For
//!   μ > 0 and k ≥ 0 its left side increases for x > 0, so it has exactly
//!   one positive root, found by Cardano's formula (or its trigonometric
//!   form when the cubic has three real roots) and polished by two Newton
//!   steps against rounding. The limits: τ = 0 gives F = w/μ; μ = 0 gives
//!   F = (w/k)^{3/2}; both zero cannot hold ([`MinimumForceError::CannotHold`]).
//!
//! Units are SI throughout: N, m, Pa, kg.

/// A gripper pad against which objects are held: its elastic modulus (Pa),
/// Poisson ratio and radius of curvature (m; a flat pad: `f64::INFINITY`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pad {
    /// Elastic modulus, Pa.
    pub modulus_pa: f64,
    /// Poisson ratio.
    pub poisson_ratio: f64,
    /// Radius of curvature, m.
    pub radius_m: f64,
}

/// An object as eq 5 sees it: its surface's modulus, Poisson ratio and
/// radius of curvature, friction against the pad, shear strength and mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldObject {
    /// Elastic modulus E, Pa.
    pub modulus_pa: f64,
    /// Poisson ratio ν.
    pub poisson_ratio: f64,
    /// Radius of curvature at the contact, m.
    pub radius_m: f64,
    /// Friction coefficient μ against the pad.
    pub friction: f64,
    /// Interfacial shear strength τ, Pa.
    pub shear_strength_pa: f64,
    /// Mass m, kg.
    pub mass_kg: f64,
}

impl Pad {
    /// Eq 5 for `object` held by `jaws` of these pads: the least force per
    /// jaw, N.
    pub fn minimum_force_n(
        &self,
        object: &HeldObject,
        jaws: u32,
    ) -> Result<f64, MinimumForceError> {
        let geometry =
            self.contact_with(object.modulus_pa, object.poisson_ratio, object.radius_m)?;
        HoldProblem {
            geometry,
            friction: object.friction,
            shear_strength_pa: object.shear_strength_pa,
            load_n: object.mass_kg * GRAVITY_M_PER_S2,
            jaws,
        }
        .minimum_force_n()
    }

    /// The contact of an object (modulus Pa, Poisson ratio, radius m) against this pad.
    pub fn contact_with(
        &self,
        object_modulus_pa: f64,
        object_poisson_ratio: f64,
        object_radius_m: f64,
    ) -> Result<ContactGeometry, MinimumForceError> {
        ContactGeometry::new(
            effective_modulus_pa(
                object_modulus_pa,
                object_poisson_ratio,
                self.modulus_pa,
                self.poisson_ratio,
            )?,
            effective_radius_m(object_radius_m, self.radius_m)?,
        )
    }
}

/// Standard gravity, m/s².
pub const GRAVITY_M_PER_S2: f64 = 9.806_65;

/// Why no minimum force exists, or an input was refused.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MinimumForceError {
    /// A value that must be finite and positive (or non-negative) is not.
    #[error("{what} = {value}: must be finite and {bound}")]
    OutOfRange {
        /// Which value.
        what: &'static str,
        /// The value given.
        value: f64,
        /// `positive` or `≥ 0`.
        bound: &'static str,
    },
    /// Neither friction nor adhesion: no force holds a weight.
    #[error("μ = 0 and τ = 0: no grip force holds the object")]
    CannotHold,
    /// The least force over- or underflows f64 (e.g. μ = 1e-300 against a load).
    #[error("the least grip force is not representable ({value} N): the inputs are too extreme")]
    NotRepresentable {
        /// What the computation gave.
        value: f64,
    },
}

fn positive(what: &'static str, value: f64) -> Result<f64, MinimumForceError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(MinimumForceError::OutOfRange {
            what,
            value,
            bound: "positive",
        })
    }
}

fn non_negative(what: &'static str, value: f64) -> Result<f64, MinimumForceError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(MinimumForceError::OutOfRange {
            what,
            value,
            bound: "≥ 0",
        })
    }
}

/// The effective modulus E* of two elastic bodies, Pa.
pub fn effective_modulus_pa(
    e1_pa: f64,
    nu1: f64,
    e2_pa: f64,
    nu2: f64,
) -> Result<f64, MinimumForceError> {
    let e1 = positive("E₁", e1_pa)?;
    let e2 = positive("E₂", e2_pa)?;
    for (what, nu) in [("ν₁", nu1), ("ν₂", nu2)] {
        if !(nu.is_finite() && (0.0..0.5).contains(&nu)) {
            return Err(MinimumForceError::OutOfRange {
                what,
                value: nu,
                bound: "in [0, 0.5)",
            });
        }
    }
    Ok(1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2))
}

/// The effective radius R* of two curved bodies, m; `f64::INFINITY` stands
/// for a flat face (not both).
pub fn effective_radius_m(r1_m: f64, r2_m: f64) -> Result<f64, MinimumForceError> {
    let ok = |r: f64| r > 0.0 && !r.is_nan();
    if !ok(r1_m) || !ok(r2_m) || (r1_m.is_infinite() && r2_m.is_infinite()) {
        return Err(MinimumForceError::OutOfRange {
            what: "R₁, R₂",
            value: if ok(r1_m) { r2_m } else { r1_m },
            bound: "positive, and not both flat",
        });
    }
    Ok(1.0 / (1.0 / r1_m + 1.0 / r2_m))
}

/// A Hertz contact's geometry: E* and R*.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    effective_modulus_pa: f64,
    effective_radius_m: f64,
}

impl ContactGeometry {
    /// From E* (Pa) and R* (m), both finite and positive.
    pub fn new(
        effective_modulus_pa: f64,
        effective_radius_m: f64,
    ) -> Result<Self, MinimumForceError> {
        Ok(ContactGeometry {
            effective_modulus_pa: positive("E*", effective_modulus_pa)?,
            effective_radius_m: positive("R*", effective_radius_m)?,
        })
    }

    /// π (3R*/4E*)^{2/3}: A(F) = this · F^{2/3}, m²/N^{2/3}.
    pub fn area_coefficient(&self) -> f64 {
        std::f64::consts::PI
            * (3.0 * self.effective_radius_m / (4.0 * self.effective_modulus_pa)).powf(2.0 / 3.0)
    }

    /// Eq 2: the apparent contact area at normal force `force_n` (0 for F ≤ 0), m².
    pub fn area_m2(&self, force_n: f64) -> f64 {
        if force_n > 0.0 {
            self.area_coefficient() * force_n.powf(2.0 / 3.0)
        } else {
            0.0
        }
    }
}

/// Eq 1 for one object on `jaws` pads: friction μ, interfacial shear
/// strength τ (Pa), a vertical load (N; mg for a held mass).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldProblem {
    /// The contact's geometry.
    pub geometry: ContactGeometry,
    /// Friction coefficient μ ≥ 0.
    pub friction: f64,
    /// Interfacial shear strength τ ≥ 0, Pa.
    pub shear_strength_pa: f64,
    /// The load the jaws carry together, N (≥ 0).
    pub load_n: f64,
    /// Pads sharing the load (2 for a parallel jaw).
    pub jaws: u32,
}

impl HoldProblem {
    /// The tangential capacity of all jaws at per-jaw force F, N:
    /// jaws · (μF + τA(F)).
    pub fn capacity_n(&self, force_n: f64) -> f64 {
        f64::from(self.jaws.max(1))
            * (self.friction * force_n.max(0.0)
                + self.shear_strength_pa * self.geometry.area_m2(force_n))
    }

    /// Eq 5: the least per-jaw force that holds the load, N (0 for no load).
    pub fn minimum_force_n(&self) -> Result<f64, MinimumForceError> {
        let mu = non_negative("μ", self.friction)?;
        let tau = non_negative("τ", self.shear_strength_pa)?;
        let load = non_negative("load", self.load_n)?;
        if self.jaws == 0 {
            return Err(MinimumForceError::OutOfRange {
                what: "jaws",
                value: 0.0,
                bound: "positive",
            });
        }
        if load == 0.0 {
            return Ok(0.0);
        }
        let w = load / f64::from(self.jaws);
        let k = tau * self.geometry.area_coefficient();
        if tau > 0.0 && !(k.is_finite() && k > 0.0) {
            // E* and R* so extreme that the area coefficient under- or overflows.
            return Err(MinimumForceError::OutOfRange {
                what: "τπ(3R*/4E*)^{2/3}",
                value: k,
                bound: "positive",
            });
        }
        let force = match (mu > 0.0, k > 0.0) {
            (false, false) => return Err(MinimumForceError::CannotHold),
            (true, false) => w / mu,
            (false, true) => (w / k).powf(1.5),
            (true, true) => positive_root(mu, k, w).powi(3),
        };
        if force.is_finite() && force > 0.0 {
            Ok(force)
        } else {
            Err(MinimumForceError::NotRepresentable { value: force })
        }
    }
}

/// The positive root of μx³ + kx² − w = 0 for μ, k, w > 0: Cardano's
/// formula on the depressed cubic, polished by two Newton steps. Where the
/// formula cancels catastrophically (k³/μ³ ≫ w/μ, the adhesion-dominated
/// end), Newton's method from the upper bound min(∛(w/μ), √(w/k)) takes
/// over: the cubic is increasing and convex for x > 0, so it converges from
/// above without overshooting.
fn positive_root(mu: f64, k: f64, w: f64) -> f64 {
    let f = |x: f64| (mu * x + k) * x * x - w;
    let df = |x: f64| (3.0 * mu * x + 2.0 * k) * x;
    // x³ + b x² − d = 0; x = t − b/3 gives t³ + p t + q = 0.
    let (b, d) = (k / mu, w / mu);
    let p = -b * b / 3.0;
    let q = 2.0 * b * b * b / 27.0 - d;
    let disc = (q / 2.0).powi(2) + (p / 3.0).powi(3);
    let t = if disc >= 0.0 {
        let s = disc.sqrt();
        (-q / 2.0 + s).cbrt() + (-q / 2.0 - s).cbrt()
    } else {
        // Three real roots; the largest is the one positive x.
        let r = 2.0 * (-p / 3.0).sqrt();
        let angle = ((3.0 * q / (2.0 * p)) * (-3.0 / p).sqrt())
            .clamp(-1.0, 1.0)
            .acos()
            / 3.0;
        r * angle.cos()
    };
    let mut x = t - b / 3.0;
    for _ in 0..2 {
        if x > 0.0 && df(x) > 0.0 {
            x -= f(x) / df(x);
        }
    }
    if x > 0.0 && x.is_finite() && f(x).abs() <= 1e-12 * w {
        return x;
    }
    let mut x = (w / mu).cbrt().min((w / k).sqrt());
    for _ in 0..200 {
        let step = f(x) / df(x);
        // From above, every step is positive until rounding stops it (or NaN).
        if step.is_nan() || step <= 0.0 {
            break;
        }
        x -= step;
    }
    x
}
