//! The displacement field's local strain, marker by marker: each marker's
//! divergence and curl from the affine fit over it and its grid neighbours, and
//! their means of magnitudes over the frame. Paper 002's thesis computes
//! divergence and curl "per marker, then net", and LSDS stores both as
//! non-negative numbers; a mean of local magnitudes is our reading of that. A
//! single affine fit over the whole grid (what [`crate::AffineField`] gives)
//! sees no curl in a field that is symmetric about the grid's centre, such as a
//! centred contact sheared along one axis, where the two halves turn opposite
//! ways; the local means see both halves.

use crate::field::AffineField;

/// Most neighbours a marker keeps (a square grid gives 8 within 1.5 pitches).
pub const MAX_NEIGHBOURS: usize = 8;

/// Each reference marker's grid neighbours: the markers within
/// `reach` × the nearest-neighbour spacing. Built from the reference (once, or
/// again without allocating within its capacity); the per-frame means allocate
/// nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MarkerNeighbours {
    reference: Vec<[f64; 2]>,
    neighbours: Vec<[usize; MAX_NEIGHBOURS]>,
    counts: Vec<usize>,
}

/// Means over markers of the local divergence's and curl's magnitudes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LocalStrain {
    /// Mean |∂d_x/∂x + ∂d_y/∂y| over the markers with a local fit, 1.
    pub divergence: f64,
    /// Mean |∂d_y/∂x − ∂d_x/∂y| over the markers with a local fit, 1.
    pub curl: f64,
    /// Markers whose neighbourhood gave a fit.
    pub markers: usize,
}

impl MarkerNeighbours {
    /// Neighbourhoods of the `reference` positions (pixels): for each marker,
    /// the nearest up to [`MAX_NEIGHBOURS`] others within `reach` times the
    /// smallest marker spacing (1.5 takes a square grid's 8 neighbours).
    /// Allocates.
    pub fn new(reference: &[[f64; 2]], reach: f64) -> Self {
        let mut n = Self::with_capacity(reference.len());
        n.rebuild(reference, reach);
        n
    }

    /// Room for `markers` markers and no neighbourhoods yet. Allocates.
    pub fn with_capacity(markers: usize) -> Self {
        MarkerNeighbours {
            reference: Vec::with_capacity(markers),
            neighbours: Vec::with_capacity(markers),
            counts: Vec::with_capacity(markers),
        }
    }

    /// Replace the neighbourhoods with those of `reference` (see [`Self::new`]).
    /// Allocation-free when `reference` fits the capacity.
    pub fn rebuild(&mut self, reference: &[[f64; 2]], reach: f64) {
        let d2 = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2);
        let mut spacing2 = f64::INFINITY;
        for (i, &a) in reference.iter().enumerate() {
            for &b in &reference[i + 1..] {
                spacing2 = spacing2.min(d2(a, b));
            }
        }
        let limit2 = spacing2 * reach * reach;
        self.reference.clear();
        self.reference.extend_from_slice(reference);
        self.neighbours.clear();
        self.counts.clear();
        for (i, &a) in reference.iter().enumerate() {
            // The nearest within reach, kept sorted by distance in a fixed array.
            let mut near = [(f64::INFINITY, 0usize); MAX_NEIGHBOURS];
            let mut n = 0;
            for (j, &b) in reference.iter().enumerate() {
                let e = d2(a, b);
                if j == i || e > limit2 || (n == MAX_NEIGHBOURS && e >= near[n - 1].0) {
                    continue;
                }
                let mut k = n.min(MAX_NEIGHBOURS - 1);
                near[k] = (e, j);
                while k > 0 && near[k - 1].0 > near[k].0 {
                    near.swap(k - 1, k);
                    k -= 1;
                }
                n = (n + 1).min(MAX_NEIGHBOURS);
            }
            self.neighbours.push(near.map(|(_, j)| j));
            self.counts.push(n);
        }
    }

    /// Markers covered.
    pub fn len(&self) -> usize {
        self.reference.len()
    }

    /// Whether no marker is covered.
    pub fn is_empty(&self) -> bool {
        self.reference.is_empty()
    }

    /// Marker `i`'s neighbours.
    pub fn of(&self, i: usize) -> &[usize] {
        &self.neighbours[i][..self.counts[i]]
    }

    /// The local strain of the displacement field `displacement(i)` (pixels),
    /// leaving out markers for which `use_marker(i)` is false (both as centres
    /// and as neighbours). A marker needs three usable points, itself included,
    /// not on one line. Allocation-free.
    pub fn local_strain(
        &self,
        displacement: impl Fn(usize) -> [f64; 2],
        use_marker: impl Fn(usize) -> bool,
    ) -> LocalStrain {
        let mut points = [[0.0; 2]; MAX_NEIGHBOURS + 1];
        let mut disp = [[0.0; 2]; MAX_NEIGHBOURS + 1];
        let (mut div, mut curl, mut markers) = (0.0, 0.0, 0usize);
        for i in (0..self.len()).filter(|&i| use_marker(i)) {
            let mut n = 0;
            for j in std::iter::once(i).chain(self.of(i).iter().copied()) {
                if use_marker(j) {
                    points[n] = self.reference[j];
                    disp[n] = displacement(j);
                    n += 1;
                }
            }
            if let Some(fit) = AffineField::fit(&points[..n], |k| disp[k], |_| true) {
                div += fit.divergence().abs();
                curl += fit.curl().abs();
                markers += 1;
            }
        }
        if markers > 0 {
            div /= markers as f64;
            curl /= markers as f64;
        }
        LocalStrain {
            divergence: div,
            curl,
            markers,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthetic::marker_grid;

    #[test]
    fn a_square_grid_has_eight_inner_neighbours_and_three_at_a_corner() {
        let g = marker_grid(320, 240, 7, 9, 34.0);
        let n = MarkerNeighbours::new(&g, 1.5);
        assert_eq!(n.of(0).len(), 3, "corner");
        assert_eq!(n.of(10).len(), 8, "inner");
        assert_eq!(n.of(1).len(), 5, "edge");
    }

    #[test]
    fn local_strain_equals_the_affine_one_on_affine_fields() {
        let g = marker_grid(320, 240, 7, 9, 34.0);
        let n = MarkerNeighbours::new(&g, 1.5);
        let (e, w) = (0.02, -0.01);
        let d: Vec<[f64; 2]> = g
            .iter()
            .map(|p| {
                let (x, y) = (p[0] - 100.0, p[1] - 50.0);
                [e * x - w * y, e * y + w * x]
            })
            .collect();
        let s = n.local_strain(|i| d[i], |_| true);
        assert_eq!(s.markers, 63);
        assert!((s.divergence - 2.0 * e).abs() < 1e-12, "{s:?}");
        assert!((s.curl - 2.0 * w.abs()).abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn a_symmetric_shear_has_local_curl_that_the_global_fit_misses() {
        // d_y peaks on the centre column and falls off to both sides: the two
        // halves turn opposite ways.
        let g = marker_grid(320, 240, 7, 9, 34.0);
        let n = MarkerNeighbours::new(&g, 1.5);
        let d: Vec<[f64; 2]> = g
            .iter()
            .map(|p| [0.0, 5.0 * (-((p[0] - 159.5) / 60.0).powi(2)).exp()])
            .collect();
        let global = AffineField::fit(&g, |i| d[i], |_| true).unwrap();
        let local = n.local_strain(|i| d[i], |_| true);
        assert!(global.curl().abs() < 1e-9, "{global:?}");
        assert!(local.curl > 0.01, "{local:?}");
        // Markers left out are left out everywhere.
        let none = n.local_strain(|i| d[i], |_| false);
        assert_eq!(none.markers, 0);
        assert_eq!(none.curl, 0.0);
    }
}
