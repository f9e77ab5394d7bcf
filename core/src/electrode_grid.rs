//! Electrode layouts as images: paper 004's tactile image (BioTac: 19 electrodes on
//! an 8 × 5 grid, Fig 5). A sensor declares its layout in its spec and the builder
//! checks it against the stages that need one; the image recipe (neighbour-mean
//! fill) is in the libs crate `gentlegrip-electrode-grid`.

/// Where each electrode of a sensor sits on a rows × cols pixel grid.
///
/// A sensor declares its grid in its [`crate::SensorSpec`]; an estimator that
/// needs an image asks for it with [`crate::Requirement::ElectrodeGrid`].
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ElectrodeGrid {
    /// Pixel rows (BioTac: 8, along the finger).
    pub rows: usize,
    /// Pixel columns (BioTac: 5, across the finger).
    pub cols: usize,
    /// (row, column) of every electrode, in electrode order; all distinct.
    pub pixels: Vec<(usize, usize)>,
    /// Distance between neighbouring pixel centres on the skin, metres.
    pub pitch_m: f64,
}

impl ElectrodeGrid {
    /// Pixels in the image.
    pub fn len(&self) -> usize {
        self.rows * self.cols
    }

    /// Whether the grid has no pixels.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Whether every electrode has its own pixel inside the grid.
    pub fn is_valid(&self) -> bool {
        let inside = self
            .pixels
            .iter()
            .all(|&(r, c)| r < self.rows && c < self.cols);
        let distinct = self
            .pixels
            .iter()
            .enumerate()
            .all(|(i, p)| !self.pixels[..i].contains(p));
        inside && distinct && !self.pixels.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_is_valid_when_every_electrode_has_its_own_pixel_inside() {
        let g = ElectrodeGrid {
            rows: 2,
            cols: 3,
            pixels: vec![(0, 0), (0, 2), (1, 1)],
            pitch_m: 0.001,
        };
        assert!(g.is_valid());
        assert_eq!((g.len(), g.is_empty()), (6, false));
        let dup = ElectrodeGrid {
            pixels: vec![(0, 0), (0, 0)],
            ..g.clone()
        };
        assert!(!dup.is_valid());
        let outside = ElectrodeGrid {
            pixels: vec![(2, 0)],
            ..g.clone()
        };
        assert!(!outside.is_valid());
        let none = ElectrodeGrid {
            pixels: vec![],
            ..g
        };
        assert!(!none.is_valid());
    }
}
