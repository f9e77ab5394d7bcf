//! # gentlegrip-cli
//!
//! The `gentlegrip` command-line tool: argument parsing and printing. The work
//! is done by the libraries: the experiments, training and evaluations by
//! `gentlegrip-experiments` (which also links every plugin crate and holds the
//! preset pipelines), one grasp and a batch by `gentlegrip-sim`.

// Every plugin crate is linked through the experiments library.
use gentlegrip_experiments as _;

pub mod commands;
pub mod errors;
pub mod progress;

/// Most worker threads any command starts (`--threads`): 256. Trials are
/// CPU-bound, so threads beyond the cores only add memory (each running trial
/// holds its trace); a count like 100,000 made the thread pool hang starting.
/// The library leaves sizing rayon's pool to its caller; this is the binary's bound.
pub const MAX_THREADS: usize = 256;
