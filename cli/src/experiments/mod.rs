//! Paper experiments: each reproduces one paper's evaluation in the simulator and
//! prints the paper's numbers beside ours.

use anyhow::{Context, Result};
use gentlegrip_sim::{Catalog, ObjectSpec};
use std::path::{Path, PathBuf};

pub mod biotac_detector_grid;
pub mod deformable_com;
pub mod gentle_grasping;
pub mod multi_finger;

/// What to run: the options every experiment takes.
#[derive(Debug, Clone)]
pub struct Options {
    /// Trials per object and method.
    pub trials: u64,
    /// Seed of the experiment (each trial's seed derives from it).
    pub seed: u64,
    /// Only these objects (the whole catalog when empty).
    pub objects: Vec<String>,
    /// Folder for the CSV files, report.json and the figures (none: no files).
    pub out: Option<PathBuf>,
    /// Show a progress bar.
    pub progress: bool,
}

impl Options {
    /// The objects to run from `catalog`: the named ones in the given order, or all;
    /// an unknown name fails naming it. The trials must be within
    /// 1..=[`gentlegrip_sim::batch::MAX_TRIALS`].
    pub fn objects_of(&self, catalog: &Catalog) -> Result<Vec<ObjectSpec>> {
        gentlegrip_sim::batch::check_trials(self.trials).context("--trials")?;
        if self.objects.is_empty() {
            return Ok(catalog.objects.clone());
        }
        Ok(self
            .objects
            .iter()
            .map(|name| catalog.get(name).cloned())
            .collect::<Result<_, _>>()?)
    }
}

/// An output folder that remembers the files written into it.
pub struct OutDir {
    dir: PathBuf,
    files: Vec<PathBuf>,
}

impl OutDir {
    /// Create `dir` (and its parents).
    pub fn create(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(OutDir {
            dir: dir.to_path_buf(),
            files: Vec::new(),
        })
    }

    /// Write `text` to the file `name` in the folder.
    pub fn write(&mut self, name: &str, text: String) -> Result<()> {
        let path = self.dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        self.files.push(path);
        Ok(())
    }

    /// The files written, in order.
    pub fn into_files(self) -> Vec<PathBuf> {
        self.files
    }
}

/// An experiment this build can run: (name, paper, what it does).
pub const EXPERIMENTS: &[(&str, &str, &str)] = &[
    (
        "gentle-grasping",
        "gentle-grasping-magnetic-sensors (paper 000, §III-C, Figs 8-10)",
        "28 objects × 15 trials × G1/G2/G3 on the parallel jaw lifting at 1 mm/s; s_r, f_g, t_g, Wilcoxon G2 vs G3, Fig 9 plots",
    ),
    (
        "deformable-com",
        "kaboli-deformable-dynamic-com (paper 001, §IV, Figs 5-7)",
        "10 objects × built-in / minimum force / Algorithm 1 × pour / rotate on the 3-finger gripper; drops, slips, deformation; Algorithm 2 on the heavy jar (Fig 6)",
    ),
    (
        "biotac-detector-grid",
        "multi-finger-biotac-force-control (paper 004, §4.1.2, Table 1)",
        "the LSTM slip/material detector trained for l ∈ {16, 32, 48} × f ∈ {50, 33.3, 25} Hz on simulated BioTac episodes",
    ),
    (
        "multi-finger",
        "multi-finger-biotac-force-control (paper 004, §4.3)",
        "8 objects × 10 trials pushed and shaken in the torque hand: the LSTM + GMM + PID framework vs GMM + PID at a fixed f_0",
    ),
];
