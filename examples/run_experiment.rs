//! One of the papers' experiments run from a program, without the command line:
//! paper 000's gentle grasping, one trial on the orange, with the built-in presets;
//! its report printed as text and read as JSON.
//!
//! Run it with `cargo run -p gentlegrip-examples --example run_experiment`.

use gentlegrip_experiments::{ExperimentError, ExperimentReport, Progress, gentle_grasping};

/// Paper 000's experiment with `trials` trials on `objects`, writing no files,
/// through the typed API: the experiment's own options and report types.
pub fn run_typed(
    trials: u64,
    objects: &[&str],
) -> Result<gentle_grasping::Report, ExperimentError> {
    let options = gentle_grasping::Options {
        trials,
        objects: objects.iter().map(|o| o.to_string()).collect(),
        out: None,
        ..gentle_grasping::default_options()
    };
    gentle_grasping::run(&options, &gentlegrip_experiments::no_progress)
}

/// Any experiment by name with options given as text (`("trials", "1")`), as a
/// front end runs them from the list; progress goes to stderr.
pub fn run_named(
    name: &str,
    options: &[(&str, &str)],
) -> Result<Box<dyn ExperimentReport>, ExperimentError> {
    let experiment = gentlegrip_experiments::find(name).ok_or_else(|| {
        ExperimentError::invalid(
            "experiment",
            format!("`{name}` is not one of this build's experiments"),
        )
    })?;
    let mut values = experiment.defaults();
    for (option, text) in options {
        values.set_text(option, text)?;
    }
    let progress = |p: Progress<'_>| eprint!("\r{} {}/{}   ", p.label, p.done, p.total);
    let report = experiment.run(&values, &progress);
    eprintln!();
    report
}

#[allow(dead_code)]
fn main() -> Result<(), ExperimentError> {
    let report = run_typed(1, &["orange"])?;
    print!("{}", gentle_grasping::text(&report));
    let report = run_named(
        "gentle-grasping",
        &[("trials", "1"), ("objects", "orange"), ("out", "")],
    )?;
    let json = report.to_json()?;
    println!(
        "G3's mean success rate, read from the JSON report: {}",
        json["summary"][2]["mean_success_rate"]
    );
    Ok(())
}
