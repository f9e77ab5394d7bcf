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

    /// How every pixel of this grid's image is computed from the electrodes,
    /// worked out once. Allocates; build it when a stage starts. `None` if the
    /// grid is not [valid](Self::is_valid).
    pub fn image_fill(&self) -> Option<ImageFill> {
        if !self.is_valid() {
            return None;
        }
        let mut electrode_at = vec![None; self.len()];
        for (k, &(r, c)) in self.pixels.iter().enumerate() {
            electrode_at[r * self.cols + c] = Some(k);
        }
        let mut sources = Vec::with_capacity(self.len());
        let mut neighbours = Vec::new();
        for r in 0..self.rows {
            for c in 0..self.cols {
                if let Some(k) = electrode_at[r * self.cols + c] {
                    sources.push(PixelSource::Electrode(k));
                    continue;
                }
                let start = neighbours.len();
                for (dr, dc) in NEIGHBOURS {
                    let (Some(rr), Some(cc)) = (r.checked_add_signed(dr), c.checked_add_signed(dc))
                    else {
                        continue;
                    };
                    if rr < self.rows
                        && cc < self.cols
                        && let Some(k) = electrode_at[rr * self.cols + cc]
                    {
                        neighbours.push(k);
                    }
                }
                sources.push(if neighbours.len() > start {
                    PixelSource::Mean(start..neighbours.len())
                } else {
                    PixelSource::AllElectrodes
                });
            }
        }
        Some(ImageFill {
            electrodes: self.pixels.len(),
            sources,
            neighbours,
        })
    }

    /// Fill `image` (row-major, [`Self::len`] pixels) from one finger's electrode
    /// values, as [`ImageFill::fill`] does. Allocates (it works the plan out on
    /// every call): a stage that fills every tick keeps an [`ImageFill`] instead.
    pub fn fill_image(&self, electrodes: &[f64], image: &mut [f64]) {
        if let Some(plan) = self.image_fill() {
            plan.fill(electrodes, image);
        }
    }
}

/// Where one pixel's value comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
enum PixelSource {
    /// The pixel is electrode k.
    Electrode(usize),
    /// The mean of the electrodes listed in this range of `ImageFill::neighbours`.
    Mean(std::ops::Range<usize>),
    /// No electrode among its neighbours: the mean of all electrodes.
    AllElectrodes,
}

/// A grid's image recipe ([`ElectrodeGrid::image_fill`]): an electrode's pixel
/// takes its value; every other pixel the mean of its non-empty 8-neighbours
/// (paper 004 §3.2), or, with none, the mean of all electrodes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImageFill {
    electrodes: usize,
    sources: Vec<PixelSource>,
    neighbours: Vec<usize>,
}

impl ImageFill {
    /// Pixels the image has.
    pub fn pixels(&self) -> usize {
        self.sources.len()
    }

    /// Fill `image` ([`Self::pixels`] values, row-major) from one finger's
    /// electrode values. Real-time safe: no allocation. Does nothing if the
    /// lengths do not match the grid.
    pub fn fill(&self, electrodes: &[f64], image: &mut [f64]) {
        if electrodes.len() != self.electrodes || image.len() != self.sources.len() {
            return;
        }
        let mean_all = electrodes.iter().sum::<f64>() / electrodes.len() as f64;
        for (px, source) in image.iter_mut().zip(&self.sources) {
            *px = match source {
                PixelSource::Electrode(k) => electrodes[*k],
                PixelSource::Mean(range) => {
                    let ks = &self.neighbours[range.clone()];
                    ks.iter().map(|&k| electrodes[k]).sum::<f64>() / ks.len() as f64
                }
                PixelSource::AllElectrodes => mean_all,
            };
        }
    }
}

/// The 8-neighbourhood, (row, column) offsets.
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
        assert!(dup.image_fill().is_none());
        let mut img = [7.0; 4];
        dup.fill_image(&[1.0], &mut img);
        assert_eq!(img, [7.0; 4], "an invalid grid leaves the image alone");
        let ok = ElectrodeGrid {
            pixels: vec![(0, 0)],
            ..dup.clone()
        };
        ok.image_fill()
            .unwrap_or_else(|| panic!("valid"))
            .fill(&[1.0, 2.0], &mut img);
        assert_eq!(img, [7.0; 4], "wrong length leaves the image alone");
        ok.fill_image(&[5.0], &mut img);
        assert_eq!(img, [5.0; 4], "every pixel neighbours the one electrode");
    }
}
