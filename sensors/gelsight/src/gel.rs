//! The gel's surface under one contact: how far it is pressed in (the height
//! map the lights see) and how far each surface point moves sideways (what the
//! markers show). Lengths in metres, in the pad's frame (x lateral, y along
//! the lift); `q` is a point relative to the contact's centre.
//!
//! **Normal: Hertz.** A contact of radius a and indentation d presses a
//! sphere of radius R = a²/d into the gel. The surface depression is the
//! object's shape inside the contact, h = d − r²/(2R) (r ≤ a), and the Hertz
//! half-space profile outside it (Johnson, *Contact Mechanics*, 1985, eq
//! 3.42b): h = d/(πa²)·[(2a² − r²)·asin(a/r) + a·√(r² − a²)], continuous at
//! r = a (h = d/2, slope −d/a) and falling as 4da/(3πr) far away.
//!
//! **Normal spreading.** The gel is a nearly incompressible layer of
//! thickness t on a rigid window, so the volume pressed in flows outward under
//! the contact. Volume conservation through the cylinder at r = a gives a
//! mean radial displacement 3da/(8t) at the rim (the Hertz imprint's volume
//! inside a, 3πda²/4, over 2πat); we spread it with the radial shape of
//! Johnson's eq 3.41: u_r = (3d/8t)·(a²/r)·[1 − (1 − r²/a²)^{3/2}] inside,
//! (3d/8t)·a²/r outside. The amplitude is a thin-layer estimate, not a
//! measurement: gel thickness is a parameter.
//!
//! **Tangential: Cattaneo–Mindlin.** Under a tangential load Q below the
//! capacity μP the contact has a stick disc of radius c = a(1 − Q/μP)^{1/3}
//! and a slipping annulus (Johnson §7.2). The traction is the difference of
//! two Hertz-shaped distributions, q = μp₀[√(1 − r²/a²) − (c/a)·√(1 − r²/c²)],
//! and the surface displacement it causes is the half-space's (Cerruti's
//! solution, Johnson eq 2.16): for a point force along x,
//! u_x ∝ (1 − ν)/s + νx²/s³, u_y ∝ νxy/s³. We integrate that kernel over the
//! traction numerically, in polar coordinates about the field point, where
//! the 1/s singularity cancels and each ray's integral of the Hertz shape is
//! closed-form; 64 directions. The result is scaled so the contact's centre
//! moves by the simulator's tangential displacement of the pad surface
//! (`FingerContact::shear_displacement_m`): the stick zone moves rigidly with
//! the object, the annulus lags, the gel outside follows less and less, and
//! in gross slip (c = 0) the whole contact is dragged. The torsional part of a
//! twisting contact is left out.

use nalgebra::Vector2;

/// Directions of the angular quadrature.
const DIRECTIONS: usize = 64;

/// Smallest load ratio the shape is computed at: as Q → 0 the stick disc fills
/// the contact and the normalised shape is a 0/0 limit; the displacement itself
/// is then negligible.
const MIN_LOAD_RATIO: f64 = 3e-3;

/// One contact's geometry as the gel sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GelContact {
    /// Contact radius a, m.
    pub radius_m: f64,
    /// Indentation d, m.
    pub indentation_m: f64,
    /// Tangential displacement of the contact's centre, m (pad frame).
    pub shear_m: Vector2<f64>,
    /// Tangential load over capacity Q/T, in [0, 1].
    pub load_ratio: f64,
}

impl GelContact {
    /// Whether the contact presses the gel at all.
    pub fn touches(&self) -> bool {
        self.radius_m > 0.0 && self.indentation_m > 0.0
    }

    /// Depression of the surface at distance `r_m` from the centre, m.
    pub fn height_m(&self, r_m: f64) -> f64 {
        let (a, d) = (self.radius_m, self.indentation_m);
        if !self.touches() {
            return 0.0;
        }
        if r_m <= a {
            d * (1.0 - r_m * r_m / (2.0 * a * a))
        } else {
            d / (std::f64::consts::PI * a * a)
                * ((2.0 * a * a - r_m * r_m) * (a / r_m).asin() + a * (r_m * r_m - a * a).sqrt())
        }
    }

    /// Slope of the depression divided by the distance, (dh/dr)/r, 1/m: the
    /// gradient of h at offset (x, y) is this times (x, y).
    pub fn slope_over_r(&self, r_m: f64) -> f64 {
        let (a, d) = (self.radius_m, self.indentation_m);
        if !self.touches() {
            return 0.0;
        }
        if r_m <= a {
            -d / (a * a)
        } else {
            let dh_dr = d / (std::f64::consts::PI * a * a)
                * (-2.0 * r_m * (a / r_m).asin() + 2.0 * a * (r_m * r_m - a * a).sqrt() / r_m);
            dh_dr / r_m
        }
    }

    /// Radial (outward) displacement of the surface at distance `r_m`, m, in a
    /// layer `thickness_m` thick.
    pub fn spreading_m(&self, r_m: f64, thickness_m: f64) -> f64 {
        let (a, d) = (self.radius_m, self.indentation_m);
        if !self.touches() || r_m <= 0.0 {
            return 0.0;
        }
        let amplitude = 3.0 * d / (8.0 * thickness_m);
        if r_m <= a {
            let s = 1.0 - r_m * r_m / (a * a);
            amplitude * a * a / r_m * (1.0 - s * s.sqrt())
        } else {
            amplitude * a * a / r_m
        }
    }

    /// Radius of the stick disc, m: a(1 − Q/T)^{1/3}.
    pub fn stick_radius_m(&self) -> f64 {
        self.radius_m * (1.0 - self.load_ratio.clamp(0.0, 1.0)).cbrt()
    }

    /// Tangential displacement of the surface point at `q_m` from the centre, m:
    /// the simulator's centre displacement times the Cattaneo–Mindlin shape.
    pub fn tangential_m(&self, q_m: Vector2<f64>, shape: &TangentialShape) -> Vector2<f64> {
        let size = self.shear_m.norm();
        if !self.touches() || size == 0.0 {
            return Vector2::zeros();
        }
        let along = self.shear_m / size;
        let across = Vector2::new(-along.y, along.x);
        let a = self.radius_m;
        let ratio = self.load_ratio.clamp(MIN_LOAD_RATIO, 1.0);
        let c_over_a = (1.0 - ratio).cbrt();
        // The point in the load's frame, in units of a.
        let p = Vector2::new(q_m.dot(&along), q_m.dot(&across)) / a;
        let [ux, uy] = shape.normalised(p, c_over_a);
        size * (ux * along + uy * across)
    }
}

/// The angular quadrature of the Cerruti integral, built once.
#[derive(Debug, Clone)]
pub struct TangentialShape {
    poisson: f64,
    cos: [f64; DIRECTIONS],
    sin: [f64; DIRECTIONS],
}

impl TangentialShape {
    /// The quadrature for a gel of Poisson ratio `poisson`.
    pub fn new(poisson: f64) -> Self {
        let mut cos = [0.0; DIRECTIONS];
        let mut sin = [0.0; DIRECTIONS];
        for k in 0..DIRECTIONS {
            let phi = (k as f64 + 0.5) * std::f64::consts::TAU / DIRECTIONS as f64;
            cos[k] = phi.cos();
            sin[k] = phi.sin();
        }
        TangentialShape { poisson, cos, sin }
    }

    /// Displacement at `p` (units of a, load along x) of the Cattaneo–Mindlin
    /// traction with stick radius `c_over_a`, over the displacement at the
    /// centre: (along, across).
    pub fn normalised(&self, p: Vector2<f64>, c_over_a: f64) -> [f64; 2] {
        let outer = self.patch(p, 1.0);
        let inner = self.patch(p, c_over_a);
        let centre = self.centre(1.0) - c_over_a * self.centre(c_over_a);
        [
            (outer[0] - c_over_a * inner[0]) / centre,
            (outer[1] - c_over_a * inner[1]) / centre,
        ]
    }

    /// Displacement at the centre of a unit-amplitude Hertz-shaped traction on
    /// a disc of radius `rho`, in the quadrature's units: π(2 − ν)·πρ/4.
    fn centre(&self, rho: f64) -> f64 {
        let nu = self.poisson;
        std::f64::consts::PI * (2.0 - nu) * std::f64::consts::FRAC_PI_4 * rho
    }

    /// Displacement at `p` of the traction √(1 − r²/ρ²) along x on the disc of
    /// radius `rho` (Cerruti kernel without its constant factor).
    fn patch(&self, p: Vector2<f64>, rho: f64) -> [f64; 2] {
        if rho <= 0.0 {
            return [0.0, 0.0];
        }
        let nu = self.poisson;
        let p2 = p.norm_squared();
        let (mut ux, mut uy) = (0.0, 0.0);
        for k in 0..DIRECTIONS {
            let (c, s) = (self.cos[k], self.sin[k]);
            // The ray P + s·e meets the disc where (s + P·e)² < ρ² − b².
            let along = p.x * c + p.y * s;
            let h2 = rho * rho - (p2 - along * along);
            if h2 <= 0.0 {
                continue;
            }
            let h = h2.sqrt();
            let from = along.max(-h);
            if from >= h {
                continue;
            }
            // ∫ √(h² − t²) dt from `from` to h, over ρ (the traction's shape).
            let antiderivative = |t: f64| {
                let t = t.clamp(-h, h);
                0.5 * (t * (h2 - t * t).max(0.0).sqrt() + h2 * (t / h).asin())
            };
            let line = (antiderivative(h) - antiderivative(from)) / rho;
            ux += ((1.0 - nu) + nu * c * c) * line;
            uy += nu * c * s * line;
        }
        let w = std::f64::consts::TAU / DIRECTIONS as f64;
        [ux * w, uy * w]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(load_ratio: f64) -> GelContact {
        GelContact {
            radius_m: 4e-3,
            indentation_m: 0.5e-3,
            shear_m: Vector2::new(0.0, 0.2e-3),
            load_ratio,
        }
    }

    #[test]
    fn the_height_profile_is_continuous_and_falls_off_outside() {
        let c = contact(0.0);
        let a = c.radius_m;
        assert!((c.height_m(0.0) - 0.5e-3).abs() < 1e-15);
        assert!((c.height_m(a) - 0.25e-3).abs() < 1e-12);
        assert!((c.height_m(a * (1.0 + 1e-9)) - 0.25e-3).abs() < 1e-9);
        assert!((c.slope_over_r(a) * a + c.indentation_m / a).abs() < 1e-9);
        // Just outside, the slope approaches −d/a as √(r − a) does.
        let just_out = c.slope_over_r(a * (1.0 + 1e-9)) * a;
        assert!((just_out + c.indentation_m / a).abs() < 1e-4 * c.indentation_m / a);
        // Far field 4da/(3πr).
        let r = 100.0 * a;
        let far = 4.0 * c.indentation_m * a / (3.0 * std::f64::consts::PI * r);
        assert!((c.height_m(r) / far - 1.0).abs() < 1e-3);
        // Slope matches the height's finite difference outside.
        let (r, e) = (2.0 * a, 1e-9);
        let fd = (c.height_m(r + e) - c.height_m(r - e)) / (2.0 * e);
        assert!((c.slope_over_r(r) * r - fd).abs() < 1e-6 * fd.abs());
    }

    #[test]
    fn spreading_is_continuous_at_the_rim_and_conserves_the_imprint_volume() {
        let c = contact(0.0);
        let (a, t) = (c.radius_m, 4e-3);
        let rim = 3.0 * c.indentation_m * a / (8.0 * t);
        assert!((c.spreading_m(a, t) - rim).abs() < 1e-15);
        assert!((c.spreading_m(a * (1.0 + 1e-12), t) - rim).abs() < 1e-12);
        assert!(c.spreading_m(0.0, t) == 0.0);
        assert!(c.spreading_m(0.1 * a, t) < c.spreading_m(0.5 * a, t));
    }

    #[test]
    fn the_stick_zone_moves_rigidly_and_the_annulus_lags() {
        let shape = TangentialShape::new(0.49);
        for ratio in [0.2, 0.6, 0.9] {
            let c_over_a = (1.0f64 - ratio).cbrt();
            for p in [
                Vector2::new(0.0, 0.0),
                Vector2::new(0.5 * c_over_a, 0.3 * c_over_a),
                Vector2::new(-0.7 * c_over_a, 0.0),
            ] {
                let [ux, uy] = shape.normalised(p, c_over_a);
                assert!((ux - 1.0).abs() < 2e-3, "ratio {ratio} at {p:?}: {ux}");
                assert!(uy.abs() < 2e-3, "ratio {ratio} at {p:?}: {uy}");
            }
            // The annulus and the gel outside lag, less and less farther out.
            let rim = shape.normalised(Vector2::new(1.0, 0.0), c_over_a)[0];
            let out = shape.normalised(Vector2::new(2.0, 0.0), c_over_a)[0];
            let far = shape.normalised(Vector2::new(5.0, 0.0), c_over_a)[0];
            assert!(
                rim < 1.0 && out < rim && far < out && far > 0.0,
                "{rim} {out} {far}"
            );
        }
    }

    #[test]
    fn gross_slip_drags_the_whole_contact_with_johnsons_quadratic_profile() {
        // c = 0: the Hertz-shaped traction alone. Johnson eq 3.91a:
        // u_x ∝ 4(2 − ν)a² − (4 − 3ν)x² − (4 − ν)y² inside the contact.
        let nu = 0.3;
        let shape = TangentialShape::new(nu);
        for (x, y) in [(0.5, 0.0), (0.0, 0.5), (0.4, 0.4)] {
            let [ux, _] = shape.normalised(Vector2::new(x, y), 0.0);
            let want = (4.0 * (2.0 - nu) - (4.0 - 3.0 * nu) * x * x - (4.0 - nu) * y * y)
                / (4.0 * (2.0 - nu));
            assert!((ux - want).abs() < 2e-3, "({x}, {y}): {ux} vs {want}");
        }
    }

    #[test]
    fn the_displacement_follows_the_load_direction_and_is_zero_without_contact() {
        let shape = TangentialShape::new(0.49);
        let c = contact(0.5);
        let centre = c.tangential_m(Vector2::zeros(), &shape);
        assert!((centre - c.shear_m).norm() < 1e-3 * c.shear_m.norm());
        let none = GelContact { radius_m: 0.0, ..c };
        assert_eq!(
            none.tangential_m(Vector2::zeros(), &shape),
            Vector2::zeros()
        );
        assert_eq!(none.height_m(0.0), 0.0);
    }
}
