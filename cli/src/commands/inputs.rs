//! Resolving `--catalog`, `--object` and `--scenario` arguments: a file path or a built-in name.

use anyhow::Result;
use gentlegrip_sim::{Catalog, Scenario};
use std::path::Path;

fn is_file_arg(arg: &str) -> bool {
    arg.ends_with(".toml") || Path::new(arg).exists()
}

/// A catalog file, or a built-in catalog by name.
pub fn catalog(arg: &str) -> Result<Catalog> {
    Ok(if is_file_arg(arg) {
        Catalog::load(arg)?
    } else {
        Catalog::builtin(arg)?
    })
}

/// A scenario file, or a built-in scenario by name.
pub fn scenario(arg: &str) -> Result<Scenario> {
    Ok(if is_file_arg(arg) {
        Scenario::load(arg)?
    } else {
        Scenario::builtin(arg)?
    })
}
