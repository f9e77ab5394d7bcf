//! # gentlegrip-cli
//!
//! The `gentlegrip` command-line tool, and the pieces of it that tests and
//! benchmarks share: the list of preset pipelines and the link to every plugin crate.

use std::path::PathBuf;

// Name every plugin crate so the linker keeps their registrations (inventory
// entries of an unreferenced crate are dropped); the registry test checks the list.
use gentlegrip_admittance as _;
use gentlegrip_baseline as _;
use gentlegrip_biotac as _;
use gentlegrip_force_ratio as _;
use gentlegrip_force_search as _;
use gentlegrip_friction_weight as _;
use gentlegrip_gmm_contact as _;
use gentlegrip_kaboli_regulation as _;
use gentlegrip_lstm_slip_material as _;
use gentlegrip_magnetic as _;
use gentlegrip_material_slip_update as _;
use gentlegrip_optoforce as _;
use gentlegrip_pid_force as _;
use gentlegrip_polynomial_calibration as _;
use gentlegrip_sim as _;
use gentlegrip_tangential_increment as _;
use gentlegrip_taxel_force as _;

pub mod commands;
pub mod csv_table;
pub mod errors;
pub mod evals;
pub mod experiments;
pub mod outputs;
pub mod plot;
pub mod training;

/// Most worker threads any command starts (`--threads`): 256. Trials are
/// CPU-bound, so threads beyond the cores only add memory (each running trial
/// holds its trace); a count like 100,000 made the thread pool hang starting.
pub const MAX_THREADS: usize = 256;

/// The folder of preset pipelines shipped with the workspace.
pub fn pipelines_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../pipelines")
}

/// Every preset pipeline file, sorted by name.
pub fn presets() -> std::io::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(pipelines_dir())?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    Ok(v)
}
