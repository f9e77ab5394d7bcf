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

/// A mean ± sd pair as text with `digits` decimals, or "–" when the mean is not a
/// number (no trial gave a value): the one way every table prints one.
pub fn pm(v: (f64, f64), digits: usize) -> String {
    if v.0.is_finite() {
        format!("{:.*}±{:.*}", digits, v.0, digits, v.1)
    } else {
        "–".to_string()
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

/// The experiments this build can run, one line each (name and description), read
/// from `experiment`'s own subcommands in `cli` (the parsed command line), so the
/// list is the one table of what runs and cannot leave one out.
pub fn list_text(cli: &clap::Command) -> String {
    let mut s = String::new();
    let Some(experiment) = cli.find_subcommand("experiment") else {
        return s;
    };
    for sub in experiment.get_subcommands() {
        let name = sub.get_name();
        if name == "list" || name == "help" {
            continue;
        }
        let about = sub.get_about().map(|a| a.to_string()).unwrap_or_default();
        s.push_str(&format!("{name:<22} {about}\n"));
    }
    s
}
