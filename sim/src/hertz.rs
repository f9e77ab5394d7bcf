//! Sphere-on-flat Hertz contact and the tangential capacity μF + τA.
//!
//! Closed forms (DESIGN.md "The simulated world"; paper 003 eqs 1–2):
//! - 1/E* = (1 − ν_o²)/E_o + (1 − ν_g²)/E_g,  R* = R_o R_g / (R_o + R_g)
//! - F = 4/3 · E* · √R* · d^(3/2),  a = √(R* d),  A = π a²
//! - A(F) = π (3 F R* / (4 E*))^(2/3)
//! - tangential capacity T = μ F + τ A
//! - Cattaneo–Mindlin partial slip: tangential displacement
//!   δ(Q) = δ_max · (1 − (1 − Q/T)^(2/3)) for 0 ≤ Q ≤ T

use std::f64::consts::PI;

/// Effective contact of an object surface against a finger pad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzContact {
    /// Effective modulus E* in pascals.
    pub effective_modulus_pa: f64,
    /// Effective radius R* in metres.
    pub effective_radius_m: f64,
    /// Effective shear modulus G* in pascals, 1/G* = (2 − ν_o)/G_o + (2 − ν_g)/G_g.
    pub effective_shear_modulus_pa: f64,
    /// The pad's part of the approach d, in [0, 1]: its compliance over the
    /// pair's, ((1 − ν_g²)/E_g) · E*. Both surfaces carry the same pressure,
    /// so each is pressed in by its own compliance's share of d (Johnson,
    /// *Contact Mechanics*, 1985, §4.2): 1 against a rigid object, near 0
    /// against one much softer than the pad.
    pub pad_share: f64,
}

impl HertzContact {
    /// From both bodies' moduli (Pa), Poisson ratios and radii of curvature (m).
    /// A flat body has radius `f64::INFINITY`.
    pub fn new(
        e_object_pa: f64,
        nu_object: f64,
        r_object_m: f64,
        e_pad_pa: f64,
        nu_pad: f64,
        r_pad_m: f64,
    ) -> Self {
        let pad_compliance = (1.0 - nu_pad * nu_pad) / e_pad_pa;
        let inv_e = (1.0 - nu_object * nu_object) / e_object_pa + pad_compliance;
        let r = if r_object_m.is_infinite() {
            r_pad_m
        } else if r_pad_m.is_infinite() {
            r_object_m
        } else {
            r_object_m * r_pad_m / (r_object_m + r_pad_m)
        };
        let g_o = e_object_pa / (2.0 * (1.0 + nu_object));
        let g_g = e_pad_pa / (2.0 * (1.0 + nu_pad));
        let inv_g = (2.0 - nu_object) / g_o + (2.0 - nu_pad) / g_g;
        HertzContact {
            effective_modulus_pa: 1.0 / inv_e,
            effective_radius_m: r,
            effective_shear_modulus_pa: 1.0 / inv_g,
            pad_share: (pad_compliance / inv_e).clamp(0.0, 1.0),
        }
    }

    /// Normal force in newtons at indentation `d_m` (zero for d ≤ 0).
    pub fn force_n(&self, d_m: f64) -> f64 {
        if d_m <= 0.0 {
            return 0.0;
        }
        // d^(3/2) as d √d: the world evaluates this thousands of times a
        // simulated second, and √ is several times cheaper than powf.
        4.0 / 3.0 * self.effective_modulus_pa * self.effective_radius_m.sqrt() * d_m * d_m.sqrt()
    }

    /// Indentation in metres that produces `force_n` (inverse of [`Self::force_n`]).
    pub fn indentation_m(&self, force_n: f64) -> f64 {
        if force_n <= 0.0 {
            return 0.0;
        }
        let x = 3.0 * force_n / (4.0 * self.effective_modulus_pa * self.effective_radius_m.sqrt());
        cbrt_nonneg(x * x)
    }

    /// Contact radius a = √(R* d) in metres.
    pub fn radius_m(&self, d_m: f64) -> f64 {
        if d_m <= 0.0 {
            0.0
        } else {
            (self.effective_radius_m * d_m).sqrt()
        }
    }

    /// Contact area π a² in square metres at indentation `d_m`.
    pub fn area_at_indentation_m2(&self, d_m: f64) -> f64 {
        PI * self.effective_radius_m * d_m.max(0.0)
    }

    /// Contact area in square metres at normal force `force_n` (paper 003 eq 2).
    pub fn area_at_force_m2(&self, force_n: f64) -> f64 {
        if force_n <= 0.0 {
            return 0.0;
        }
        let x = 3.0 * force_n * self.effective_radius_m / (4.0 * self.effective_modulus_pa);
        PI * cbrt_nonneg(x * x)
    }

    /// Tangential displacement in metres under tangential load `q_n` against capacity
    /// `capacity_n` at contact radius `a_m`: Cattaneo–Mindlin,
    /// δ = 3 T / (16 G* a) · (1 − (1 − Q/T)^(2/3)), with the capacity T = μF + τA in
    /// place of μF. Saturates at Q = T (gross slip). Sign follows `q_n`.
    pub fn mindlin_displacement_m(&self, q_n: f64, capacity_n: f64, a_m: f64) -> f64 {
        if capacity_n <= 0.0 || a_m <= 0.0 {
            return 0.0;
        }
        let full = 3.0 * capacity_n / (16.0 * self.effective_shear_modulus_pa * a_m);
        full * mindlin_displacement_fraction(q_n.abs() / capacity_n) * q_n.signum()
    }

    /// Contact stiffness dF/dd in N/m at indentation `d_m`.
    pub fn stiffness_n_per_m(&self, d_m: f64) -> f64 {
        2.0 * self.effective_modulus_pa * self.effective_radius_m.sqrt() * d_m.max(0.0).sqrt()
    }
}

/// The cube root of `x` ≥ 0 to within 2 ulp, several times faster than
/// `f64::cbrt` from the standard library's soft implementation: the exponent divided
/// by three in the bits as a first guess (within 4 %), then two Halley steps
/// y ← y (y³ + 2x)/(2y³ + x), each cubing the error. The world takes a few cube
/// roots per step (Mindlin's stick ratio, Hertz inverses). Negative, subnormal and
/// non-finite inputs go to `f64::cbrt`.
pub fn cbrt_nonneg(x: f64) -> f64 {
    if !(x >= f64::MIN_POSITIVE && x.is_finite()) {
        return if x == 0.0 { 0.0 } else { x.cbrt() };
    }
    let mut y = f64::from_bits(x.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    // A last Newton step y ← y − (y³ − x)/(3y²) removes the rounding left by Halley.
    y - (y * y * y - x) / (3.0 * y * y)
}

/// Tangential capacity T = μ F + τ A in newtons (paper 003 eq 1).
pub fn tangential_capacity_n(mu: f64, force_n: f64, shear_strength_pa: f64, area_m2: f64) -> f64 {
    mu * force_n.max(0.0) + shear_strength_pa * area_m2.max(0.0)
}

/// Cattaneo–Mindlin partial-slip shape: the fraction of the full-slip tangential
/// displacement reached at load ratio `q = Q/T`, that is 1 − (1 − q)^(2/3), for q in [0, 1].
pub fn mindlin_displacement_fraction(q: f64) -> f64 {
    let q = q.clamp(0.0, 1.0);
    let rest = 1.0 - q;
    1.0 - cbrt_nonneg(rest * rest)
}

#[cfg(test)]
mod tests {

    #[test]
    fn the_pad_takes_its_compliances_share_of_the_approach() {
        let rigid = HertzContact::new(1e12, 0.3, 0.02, 1e6, 0.48, 0.02);
        assert!((rigid.pad_share - 1.0).abs() < 1e-5);
        let same = HertzContact::new(1e6, 0.48, 0.02, 1e6, 0.48, 0.02);
        assert!((same.pad_share - 0.5).abs() < 1e-12);
        // A sponge of 30 kPa against a 1 MPa pad: the pad takes about 3 %.
        let soft = HertzContact::new(3e4, 0.3, 0.02, 1e6, 0.48, 0.02);
        assert!((0.02..0.04).contains(&soft.pad_share), "{}", soft.pad_share);
    }
    use super::*;
    use approx::assert_relative_eq;

    fn contact() -> HertzContact {
        HertzContact::new(2.0e6, 0.45, 0.03, 1.0e6, 0.48, 0.02)
    }

    #[test]
    fn effective_values_follow_the_formulas() {
        let c = contact();
        let inv = (1.0 - 0.45f64.powi(2)) / 2.0e6 + (1.0 - 0.48f64.powi(2)) / 1.0e6;
        assert_relative_eq!(c.effective_modulus_pa, 1.0 / inv, max_relative = 1e-12);
        assert_relative_eq!(
            c.effective_radius_m,
            0.03 * 0.02 / 0.05,
            max_relative = 1e-12
        );
    }

    #[test]
    fn force_and_area_are_the_closed_forms() {
        let c = contact();
        for d in [1e-5_f64, 1e-4, 1e-3, 3e-3] {
            let f = 4.0 / 3.0 * c.effective_modulus_pa * c.effective_radius_m.sqrt() * d.powf(1.5);
            assert_relative_eq!(c.force_n(d), f, max_relative = 1e-12);
            assert_relative_eq!(c.indentation_m(f), d, max_relative = 1e-9);
            // Paper 003 eq 2 equals π R* d at the same state.
            assert_relative_eq!(
                c.area_at_force_m2(f),
                PI * c.effective_radius_m * d,
                max_relative = 1e-9
            );
            assert_relative_eq!(
                c.area_at_indentation_m2(d),
                PI * c.radius_m(d).powi(2),
                max_relative = 1e-12
            );
        }
        assert_eq!(c.force_n(-1e-3), 0.0);
    }

    #[test]
    fn stiffness_is_the_derivative() {
        let c = contact();
        let d = 1e-3;
        let h = 1e-9;
        let num = (c.force_n(d + h) - c.force_n(d - h)) / (2.0 * h);
        assert_relative_eq!(c.stiffness_n_per_m(d), num, max_relative = 1e-5);
    }

    #[test]
    fn mindlin_shape() {
        assert_eq!(mindlin_displacement_fraction(0.0), 0.0);
        assert_eq!(mindlin_displacement_fraction(1.0), 1.0);
        assert_relative_eq!(
            mindlin_displacement_fraction(0.5),
            1.0 - 0.5f64.powf(2.0 / 3.0)
        );
    }
}

/// The smallest per-finger normal force F with `fingers` · (μ F + τ A(F)) ≥ `load_n`:
/// paper 003's eq 5 in closed form (`gentlegrip-minimum-force`). Newtons;
/// infinite when nothing holds (μ = τ = 0, or values out of range).
pub fn minimum_grip_force_n(
    contact: &HertzContact,
    mu: f64,
    shear_strength_pa: f64,
    fingers: usize,
    load_n: f64,
) -> f64 {
    let Ok(geometry) = gentlegrip_minimum_force::ContactGeometry::new(
        contact.effective_modulus_pa,
        contact.effective_radius_m,
    ) else {
        return f64::INFINITY;
    };
    gentlegrip_minimum_force::HoldProblem {
        geometry,
        friction: mu,
        shear_strength_pa,
        load_n: load_n.max(0.0),
        jaws: u32::try_from(fingers.max(1)).unwrap_or(u32::MAX),
    }
    .minimum_force_n()
    .unwrap_or(f64::INFINITY)
}

#[cfg(test)]
mod minimum_force_tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn without_shear_strength_it_is_the_coulomb_bound() {
        let c = HertzContact::new(2.0e6, 0.45, 0.03, 1.0e6, 0.48, 0.02);
        assert_relative_eq!(
            minimum_grip_force_n(&c, 0.5, 0.0, 2, 1.0),
            1.0,
            max_relative = 1e-9
        );
    }

    #[test]
    fn shear_strength_lowers_it_by_tau_a() {
        let c = HertzContact::new(2.0e6, 0.45, 0.03, 1.0e6, 0.48, 0.02);
        let f = minimum_grip_force_n(&c, 0.5, 2.0e3, 2, 1.0);
        assert!(f < 1.0);
        assert_relative_eq!(
            2.0 * (0.5 * f + 2.0e3 * c.area_at_force_m2(f)),
            1.0,
            max_relative = 1e-9
        );
    }
}

#[cfg(test)]
mod cbrt_tests {
    use super::cbrt_nonneg;

    #[test]
    fn cube_roots_match_the_standard_library_to_two_ulp() {
        let mut x = 1e-300_f64;
        while x < 1e300 {
            for m in [1.0, 1.37, 2.0, 3.3, 7.77] {
                let v = x * m;
                let (a, b) = (cbrt_nonneg(v), v.cbrt());
                assert!((a - b).abs() <= 2.0 * f64::EPSILON * b, "{v}: {a} vs {b}");
            }
            x *= 10.0;
        }
        assert_eq!(cbrt_nonneg(0.0), 0.0);
        assert_eq!(cbrt_nonneg(-8.0), -2.0);
        assert!(cbrt_nonneg(f64::NAN).is_nan());
        assert_eq!(cbrt_nonneg(f64::INFINITY), f64::INFINITY);
    }
}
