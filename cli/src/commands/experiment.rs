//! `gentlegrip experiment …`: one subcommand per experiment of the library's
//! list ([`gentlegrip_experiments::all`]), its flags generated from the
//! experiment's options (`learning_rate` is `--learning-rate`), plus `list` and
//! `--threads`.

use clap::parser::ValueSource;
use clap::{Arg, ArgMatches, Command};
use gentlegrip_experiments::{Experiment, ExperimentError, OptionValues, all};

/// The flag that sets the option `name` (`autoencoder_epochs` → `--autoencoder-epochs`).
pub fn flag(name: &str) -> String {
    format!("--{}", name.replace('_', "-"))
}

/// The `experiment` command with a subcommand per experiment and `list`.
pub fn command() -> Command {
    let mut cmd = Command::new("experiment")
        .about("Reproduce a paper's evaluation (the paper issues add experiments here)")
        .subcommand_required(true)
        .arg_required_else_help(true)
        .subcommand(Command::new("list").about("List the experiments this build can run"));
    for e in all() {
        cmd = cmd.subcommand(subcommand(*e));
    }
    cmd
}

fn subcommand(e: &dyn Experiment) -> Command {
    let mut cmd = Command::new(e.name()).about(e.description());
    for spec in e.options() {
        let mut arg = Arg::new(spec.name)
            .long(spec.name.replace('_', "-"))
            .value_name(spec.name.to_uppercase())
            .help(spec.doc);
        let default = gentlegrip_experiments::OptionValue::of_default(spec.default).text();
        if !default.is_empty() {
            arg = arg.default_value(default);
        }
        cmd = cmd.arg(arg);
    }
    cmd.arg(
        Arg::new("threads")
            .long("threads")
            .value_name("THREADS")
            .value_parser(clap::value_parser!(usize))
            .help("Worker threads (default: all cores; at most 256)."),
    )
}

/// The options given on the command line of `e` (`matches`), the rest at the
/// experiment's defaults.
pub fn values(e: &dyn Experiment, matches: &ArgMatches) -> Result<OptionValues, ExperimentError> {
    let mut values = e.defaults();
    for spec in e.options() {
        if matches.value_source(spec.name) != Some(ValueSource::CommandLine) {
            continue;
        }
        if let Some(text) = matches.get_one::<String>(spec.name) {
            values.set_text(spec.name, text)?;
        }
    }
    Ok(values)
}

/// The experiments, one line each: name and description.
pub fn list_text() -> String {
    all()
        .iter()
        .map(|e| format!("{:<22} {}\n", e.name(), e.description()))
        .collect()
}

/// A library error for printing: an invalid option named by its flag
/// (`--trials 100000000 is outside 1..=10000`), any other error as it is.
pub fn cli_error(e: ExperimentError) -> anyhow::Error {
    match e {
        ExperimentError::InvalidOption { option, why } => {
            anyhow::anyhow!("{} {why}", flag(&option))
        }
        e => anyhow::Error::new(e),
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;

    #[test]
    fn every_experiment_gets_its_flags_and_reads_them_back() {
        command().debug_assert();
        for e in all() {
            assert!(
                e.options().iter().all(|s| s.name != "threads"),
                "{}",
                e.name()
            );
        }
        let m = command()
            .try_get_matches_from([
                "experiment",
                "biotac-detector-grid",
                "--autoencoder-epochs",
                "2",
                "--learning-rate",
                "0.01",
            ])
            .unwrap();
        let (name, sub) = m.subcommand().unwrap();
        let e = gentlegrip_experiments::find(name).unwrap();
        let v = values(e, sub).unwrap();
        assert_eq!(v.usize("autoencoder_epochs").unwrap(), 2);
        assert_eq!(v.f64("learning_rate").unwrap(), 0.01);
        assert_eq!(v.usize("head_epochs").unwrap(), 20, "the default");
        assert_eq!(flag("autoencoder_epochs"), "--autoencoder-epochs");
        let e = cli_error(ExperimentError::invalid("head_epochs", "-1 is below 0"));
        assert_eq!(e.to_string(), "--head-epochs -1 is below 0");
    }
}
