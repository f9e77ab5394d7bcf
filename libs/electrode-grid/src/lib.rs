//! # gentlegrip-electrode-grid
//!
//! The tactile image of *multi-finger-biotac-force-control* (paper 004, §3.2,
//! Fig 5): a sensor's electrodes laid out on a rows × cols pixel grid
//! ([`gentlegrip_core::ElectrodeGrid`], declared in the sensor's spec), every
//! electrode's pixel taking its value and every other pixel the mean of its
//! non-empty 8-neighbours, or, with none, the mean of all electrodes.
//!
//! [`ImageFill`] works out where each pixel's value comes from once (when a stage
//! starts, allocating) and then fills an image per tick without allocating. The
//! grid itself stays in core because the builder checks a sensor's grid against
//! what an estimator requires ([`gentlegrip_core::Requirement::ElectrodeGrid`]);
//! the recipe lives here, shared by the estimators and tests that read an image.

use gentlegrip_core::ElectrodeGrid;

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

/// A grid's image recipe: an electrode's pixel takes its value; every other pixel
/// the mean of its non-empty 8-neighbours (paper 004 §3.2), or, with none, the
/// mean of all electrodes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ImageFill {
    electrodes: usize,
    sources: Vec<PixelSource>,
    neighbours: Vec<usize>,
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

impl ImageFill {
    /// How every pixel of `grid`'s image is computed from the electrodes, worked
    /// out once. Allocates; build it when a stage starts. `None` if the grid is not
    /// [valid](ElectrodeGrid::is_valid).
    pub fn new(grid: &ElectrodeGrid) -> Option<Self> {
        if !grid.is_valid() {
            return None;
        }
        let (rows, cols) = (grid.rows, grid.cols);
        let mut electrode_at = vec![None; grid.len()];
        for (k, &(r, c)) in grid.pixels.iter().enumerate() {
            electrode_at[r * cols + c] = Some(k);
        }
        let mut sources = Vec::with_capacity(grid.len());
        let mut neighbours = Vec::new();
        for r in 0..rows {
            for c in 0..cols {
                if let Some(k) = electrode_at[r * cols + c] {
                    sources.push(PixelSource::Electrode(k));
                    continue;
                }
                let start = neighbours.len();
                for (dr, dc) in NEIGHBOURS {
                    let (Some(rr), Some(cc)) = (r.checked_add_signed(dr), c.checked_add_signed(dc))
                    else {
                        continue;
                    };
                    if rr < rows
                        && cc < cols
                        && let Some(k) = electrode_at[rr * cols + cc]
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
            electrodes: grid.pixels.len(),
            sources,
            neighbours,
        })
    }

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

/// Fill `image` (row-major, [`ElectrodeGrid::len`] pixels) from one finger's
/// electrode values on `grid`, as [`ImageFill::fill`] does; an invalid grid leaves
/// the image alone. Allocates (it works the recipe out on every call): a stage that
/// fills every tick keeps an [`ImageFill`] instead.
pub fn fill_image(grid: &ElectrodeGrid, electrodes: &[f64], image: &mut [f64]) {
    if let Some(plan) = ImageFill::new(grid) {
        plan.fill(electrodes, image);
    }
}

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
        let mut img = [0.0; 6];
        fill_image(&g, &[1.0, 3.0, 8.0], &mut img);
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
        assert!(ImageFill::new(&dup).is_none());
        let mut img = [7.0; 4];
        fill_image(&dup, &[1.0], &mut img);
        assert_eq!(img, [7.0; 4], "an invalid grid leaves the image alone");
        let ok = ElectrodeGrid {
            pixels: vec![(0, 0)],
            ..dup.clone()
        };
        let plan = ImageFill::new(&ok).unwrap();
        assert_eq!(plan.pixels(), 4);
        plan.fill(&[1.0, 2.0], &mut img);
        assert_eq!(img, [7.0; 4], "wrong length leaves the image alone");
        plan.fill(&[5.0], &mut img[..3]);
        assert_eq!(img, [7.0; 4], "wrong image size leaves the image alone");
        fill_image(&ok, &[5.0], &mut img);
        assert_eq!(img, [5.0; 4], "every pixel neighbours the one electrode");
    }
}
