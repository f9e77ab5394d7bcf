//! Helpers shared by the CLI's end-to-end tests.

use std::process::{Command, Output};

/// Run the `gentlegrip` binary with `args`.
pub fn gentlegrip(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gentlegrip"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The path of the preset pipeline file `name`, as text.
pub fn preset(name: &str) -> String {
    gentlegrip_cli::pipelines_dir()
        .join(name)
        .display()
        .to_string()
}
