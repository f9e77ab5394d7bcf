//! Helpers shared by the CLI's end-to-end tests.

use std::process::{Command, Output};

/// Run the `gentlegrip` binary with `args`.
pub fn gentlegrip(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gentlegrip"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The path of the preset pipeline file `name` (in the library's copy of the
/// built-in presets), as text.
pub fn preset(name: &str) -> String {
    gentlegrip_experiments::presets::source_tree_folder()
        .join(name)
        .display()
        .to_string()
}
