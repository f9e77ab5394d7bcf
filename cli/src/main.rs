//! The `gentlegrip` command-line tool.

use anyhow::{Context, Result, bail};
use clap::{Parser, Subcommand};
use gentlegrip_cli::commands;
use gentlegrip_sim::{ObjectSpec, Scenario};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "gentlegrip",
    version,
    about = "Tactile-sensing robot grasping: pipelines, simulator, experiments"
)]
struct Cli {
    /// More log output (-v info, -vv debug, -vvv trace).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List every registered plugin with its paper, equation and parameters.
    Plugins {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Validate a pipeline file and print it resolved, defaults filled in.
    Check {
        /// The pipeline file (TOML).
        pipeline: PathBuf,
    },
    /// Run one grasp of a pipeline in the simulator and print its outcome.
    Run {
        /// The pipeline file (TOML).
        pipeline: PathBuf,
        /// Seed of the sensor noise.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Length of the final hold phase in seconds.
        #[arg(long, default_value_t = 2.0)]
        hold_s: f64,
        /// Write the time series (one row per tick) to this CSV file.
        #[arg(long)]
        csv: Option<PathBuf>,
    },
    /// Reproduce a paper's evaluation (the paper issues add experiments here).
    #[command(subcommand)]
    Experiment(Experiment),
}

#[derive(Subcommand)]
enum Experiment {
    /// List the experiments this build can run.
    List,
}

fn init_logging(verbose: u8) {
    let level = match verbose {
        0 => "warn",
        1 => "info",
        2 => "debug",
        _ => "trace",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .try_init();
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging(cli.verbose);
    match dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn dispatch(command: Command) -> Result<()> {
    match command {
        Command::Plugins { json } => {
            if json {
                println!("{}", commands::plugins::json()?);
            } else {
                print!("{}", commands::plugins::table());
            }
        }
        Command::Check { pipeline } => {
            let report = commands::check::check(&pipeline)?;
            print!("{report}");
        }
        Command::Run {
            pipeline,
            seed,
            hold_s,
            csv,
        } => {
            if !(hold_s.is_finite() && hold_s > 0.0 && hold_s <= 3600.0) {
                bail!("--hold-s {hold_s} is outside (0, 3600] s");
            }
            tracing::info!(pipeline = %pipeline.display(), seed, "running one grasp in the simulator");
            let scenario = Scenario::grasp_lift_hold().with_hold_s(hold_s);
            let report =
                commands::run::run(&pipeline, ObjectSpec::default_apple(), scenario, seed, true)?;
            print!("{}", report.summary);
            if let Some(path) = csv {
                commands::run::write_csv(&path, &report.trace)
                    .with_context(|| "writing the time series")?;
                println!("  time series      {}", path.display());
            }
        }
        Command::Experiment(Experiment::List) => {
            println!("no experiments are built in yet: each paper's issue adds its own");
        }
    }
    Ok(())
}
