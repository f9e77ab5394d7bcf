//! The displacement field's first-order shape: the least-squares affine fit
//! d(x) ≈ d̄ + J (x − x̄) over the markers in use, and from its gradient J the
//! divergence ∂d_x/∂x + ∂d_y/∂y and the curl ∂d_y/∂x − ∂d_x/∂y. Exact when the
//! field is affine (pure dilation, rotation, shear or translation). Axes are the
//! image's (x right, y down), so a rotation that looks clockwise on screen has a
//! positive curl.

/// The affine fit of a displacement field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AffineField {
    /// Mean displacement d̄, pixels.
    pub mean_displacement: [f64; 2],
    /// Gradient J: `gradient[c][k]` = ∂d_c/∂x_k (c, k in {x, y}), pixels per pixel.
    pub gradient: [[f64; 2]; 2],
    /// Markers the fit used.
    pub markers: usize,
}

impl AffineField {
    /// Fit over the `points` (pixels) whose index passes `use_marker`, with
    /// point i's displacement `displacement(i)` (pixels). None with fewer than
    /// three markers or markers on one line (the gradient is then undetermined).
    /// Allocation-free: it reads the field where it lies
    /// (`|i| field.displacement(i)`, or `|i| d[i]` for a slice).
    pub fn fit(
        points: &[[f64; 2]],
        displacement: impl Fn(usize) -> [f64; 2],
        use_marker: impl Fn(usize) -> bool,
    ) -> Option<AffineField> {
        let used = || {
            points
                .iter()
                .enumerate()
                .filter(|(i, _)| use_marker(*i))
                .map(|(i, p)| (p, displacement(i)))
        };
        let (mut n, mut cx, mut cy, mut dx, mut dy) = (0usize, 0.0, 0.0, 0.0, 0.0);
        for (p, d) in used() {
            n += 1;
            cx += p[0];
            cy += p[1];
            dx += d[0];
            dy += d[1];
        }
        if n < 3 {
            return None;
        }
        let nf = n as f64;
        let (cx, cy, dx, dy) = (cx / nf, cy / nf, dx / nf, dy / nf);
        // Normal equations of the centred fit: S g_c = b_c for each component c.
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        let mut b = [[0.0; 2]; 2];
        for (p, d) in used() {
            let (u, v) = (p[0] - cx, p[1] - cy);
            sxx += u * u;
            sxy += u * v;
            syy += v * v;
            for (c, bc) in b.iter_mut().enumerate() {
                let dc = d[c] - [dx, dy][c];
                bc[0] += u * dc;
                bc[1] += v * dc;
            }
        }
        let det = sxx * syy - sxy * sxy;
        if det.abs() <= 1e-12 * (sxx * syy).max(f64::MIN_POSITIVE) {
            return None;
        }
        let solve = |bc: [f64; 2]| {
            [
                (syy * bc[0] - sxy * bc[1]) / det,
                (sxx * bc[1] - sxy * bc[0]) / det,
            ]
        };
        Some(AffineField {
            mean_displacement: [dx, dy],
            gradient: [solve(b[0]), solve(b[1])],
            markers: n,
        })
    }

    /// Divergence ∂d_x/∂x + ∂d_y/∂y: the field's relative area change (positive
    /// when markers spread, as under pressure).
    pub fn divergence(&self) -> f64 {
        self.gradient[0][0] + self.gradient[1][1]
    }

    /// Curl ∂d_y/∂x − ∂d_x/∂y: twice the field's rotation, image axes.
    pub fn curl(&self) -> f64 {
        self.gradient[1][0] - self.gradient[0][1]
    }

    /// The rotation of the deformation x ↦ x + d(x), radians, image axes: the
    /// angle of the rotation nearest to I + J in its antisymmetric part,
    /// atan2(J_yx − J_xy, 2 + J_xx + J_yy). Equals half the curl for small
    /// gradients and stays exact for a rigid rotation of any angle.
    pub fn rotation_rad(&self) -> f64 {
        let j = &self.gradient;
        (j[1][0] - j[0][1]).atan2(2.0 + j[0][0] + j[1][1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Vec<[f64; 2]> {
        (0..7)
            .flat_map(|r| (0..9).map(move |c| [20.0 + 35.0 * c as f64, 15.0 + 35.0 * r as f64]))
            .collect()
    }

    fn fit_of(field: impl Fn([f64; 2]) -> [f64; 2]) -> AffineField {
        let p = grid();
        let d: Vec<[f64; 2]> = p.iter().map(|&x| field(x)).collect();
        AffineField::fit(&p, |i| d[i], |_| true).expect("a full grid")
    }

    #[test]
    fn divergence_and_curl_are_exact_on_affine_fields() {
        let eps = 1e-12;
        // Pure dilation by 2 %: divergence 0.04, no curl.
        let f = fit_of(|x| [0.02 * (x[0] - 160.0), 0.02 * (x[1] - 120.0)]);
        assert!(
            (f.divergence() - 0.04).abs() < eps && f.curl().abs() < eps,
            "{f:?}"
        );
        // Pure rotation by a small angle ω: d = ω (−y, x); curl 2ω, no divergence.
        let w = 0.01;
        let f = fit_of(|x| [-w * (x[1] - 120.0), w * (x[0] - 160.0)]);
        assert!(
            (f.curl() - 2.0 * w).abs() < eps && f.divergence().abs() < eps,
            "{f:?}"
        );
        // Pure shear d = (γ y, γ x): neither divergence nor curl.
        let g = 0.03;
        let f = fit_of(|x| [g * x[1], g * x[0]]);
        assert!(f.curl().abs() < eps && f.divergence().abs() < eps, "{f:?}");
        // A rigid rotation by 0.3 rad: the rotation comes back exactly.
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let f = fit_of(|x| {
            let (u, v) = (x[0] - 160.0, x[1] - 120.0);
            [c * u - s * v - u, s * u + c * v - v]
        });
        assert!((f.rotation_rad() - 0.3).abs() < eps, "{f:?}");
        // Translation: only the mean moves.
        let f = fit_of(|_| [1.5, -2.0]);
        assert!((f.mean_displacement[0] - 1.5).abs() < eps);
        assert!((f.mean_displacement[1] + 2.0).abs() < eps);
        assert!(f.curl().abs() < eps && f.divergence().abs() < eps);
    }

    #[test]
    fn too_few_or_collinear_markers_give_no_fit() {
        let p = [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 0.0]];
        let d = [[0.0; 2]; 4];
        assert!(AffineField::fit(&p, |i| d[i], |i| i < 2).is_none());
        assert!(
            AffineField::fit(&p, |i| d[i], |i| i < 3).is_none(),
            "collinear"
        );
        assert!(AffineField::fit(&p, |i| d[i], |_| true).is_some());
    }
}
