//! Electrode layouts as images: paper 004's tactile image (BioTac: 19 electrodes on
//! an 8 × 5 grid, Fig 5), shared by the sensors that declare a layout and the
//! estimators that read one.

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

    /// Fill `image` (row-major, [`Self::len`] pixels) from one finger's electrode
    /// values: an electrode's pixel takes its value; every other pixel the mean of
    /// its non-empty 8-neighbours (paper 004 §3.2), or, with none, the mean of all
    /// electrodes. Real-time safe: no allocation. Does nothing if the lengths do
    /// not match the grid.
    pub fn fill_image(&self, electrodes: &[f64], image: &mut [f64]) {
        if electrodes.len() != self.pixels.len() || image.len() != self.len() {
            return;
        }
        image.fill(f64::NAN);
        for (&(r, c), &v) in self.pixels.iter().zip(electrodes) {
            image[r * self.cols + c] = v;
        }
        let mean_all = electrodes.iter().sum::<f64>() / electrodes.len() as f64;
        for r in 0..self.rows {
            for c in 0..self.cols {
                if self.pixels.contains(&(r, c)) {
                    continue;
                }
                let (mut sum, mut n) = (0.0, 0.0);
                for (dr, dc) in NEIGHBOURS {
                    let (rr, cc) = (r as isize + dr, c as isize + dc);
                    if rr < 0 || cc < 0 || rr >= self.rows as isize || cc >= self.cols as isize {
                        continue;
                    }
                    let (rr, cc) = (rr as usize, cc as usize);
                    if let Some(k) = self.pixels.iter().position(|&p| p == (rr, cc)) {
                        sum += electrodes[k];
                        n += 1.0;
                    }
                }
                image[r * self.cols + c] = if n > 0.0 { sum / n } else { mean_all };
            }
        }
    }
}

const NEIGHBOURS: [(isize, isize); 8] = [
    (-1, -1),
    (-1, 0),
    (-1, 1),
    (0, -1),
    (0, 1),
    (1, -1),
    (1, 0),
    (1, 1),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_pixels_take_the_mean_of_their_electrode_neighbours() {
        // 2 × 3 grid, electrodes at the corners of the top row and the bottom middle.
        let g = ElectrodeGrid {
            rows: 2,
            cols: 3,
            pixels: vec![(0, 0), (0, 2), (1, 1)],
            pitch_m: 0.001,
        };
        assert!(g.is_valid());
        let mut img = [0.0; 6];
        g.fill_image(&[1.0, 3.0, 8.0], &mut img);
        assert_eq!(img[0], 1.0);
        assert_eq!(img[2], 3.0);
        assert_eq!(img[4], 8.0);
        assert_eq!(img[1], (1.0 + 3.0 + 8.0) / 3.0, "top middle sees all three");
        assert_eq!(img[3], (1.0 + 8.0) / 2.0, "bottom left");
        assert_eq!(img[5], (3.0 + 8.0) / 2.0, "bottom right");
    }

    #[test]
    fn invalid_grids_and_lengths_are_refused() {
        let dup = ElectrodeGrid {
            rows: 2,
            cols: 2,
            pixels: vec![(0, 0), (0, 0)],
            pitch_m: 0.001,
        };
        assert!(!dup.is_valid());
        let outside = ElectrodeGrid {
            pixels: vec![(2, 0)],
            ..dup.clone()
        };
        assert!(!outside.is_valid());
        let mut img = [7.0; 4];
        dup.fill_image(&[1.0], &mut img);
        assert_eq!(img, [7.0; 4], "wrong length leaves the image alone");
    }
}
