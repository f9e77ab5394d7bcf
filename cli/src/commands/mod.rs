//! One module per subcommand.

pub mod check;
pub mod plugins;
pub mod run;
