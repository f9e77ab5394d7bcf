//! `gentlegrip run`: one grasp of the pipeline in the simulator.

use anyhow::{Context, Result};
use gentlegrip_core::PipelineConfig;
use gentlegrip_sim::hertz::minimum_grip_force_n;
use gentlegrip_sim::{GRAVITY_M_PER_S2, ObjectSpec, Scenario, SimRun, TraceRow, TrialOutcome};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// What `run` produced.
pub struct RunReport {
    /// The scored trial.
    pub outcome: TrialOutcome,
    /// The time series, one row per tick.
    pub trace: Vec<TraceRow>,
    /// The printable summary.
    pub summary: String,
}

/// Run the pipeline at `path` once on `object` through `scenario`, with a progress bar
/// when `progress` is set (it draws only on a terminal).
pub fn run(
    path: &Path,
    object: ObjectSpec,
    scenario: Scenario,
    seed: u64,
    progress: bool,
) -> Result<RunReport> {
    let config = PipelineConfig::load(path)?;
    let pipeline_name = config.name.clone();
    let minimum = {
        let jaw = gentlegrip_sim::JawModel::default();
        let c = gentlegrip_sim::hertz::HertzContact::new(
            object.elastic_modulus_pa,
            object.poisson_ratio,
            object.radius_m,
            jaw.pad_modulus_pa,
            jaw.pad_poisson_ratio,
            jaw.pad_radius_m,
        );
        minimum_grip_force_n(
            &c,
            object.friction_static,
            object.shear_strength_pa,
            2,
            object.weight_n(),
        )
    };
    let mut sim = SimRun::new(config, object.clone(), scenario.clone(), seed)
        .with_context(|| format!("cannot attach {} to the simulator", path.display()))?;
    let total_ms = scenario.duration().as_nanos() / 1_000_000;
    let bar = if progress {
        ProgressBar::new(total_ms)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} simulating {bar:40} {pos}/{len} ms simulated ({eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let started = Instant::now();
    let mut steps = 0_u64;
    while !sim.finished() {
        sim.step();
        steps += 1;
        if steps.is_multiple_of(100) {
            bar.set_position(steps);
        }
    }
    bar.finish_and_clear();
    let (outcome, trace) = sim.run();
    let wall = started.elapsed().as_secs_f64();

    let mut s = String::new();
    let verdict = if outcome.success {
        "SUCCESS: lifted and held, not broken, not dropped"
    } else if outcome.broken {
        "FAILED: the object broke"
    } else if outcome.dropped {
        "FAILED: the object slid out of the grasp"
    } else {
        "FAILED: the object was not lifted"
    };
    let _ = writeln!(
        s,
        "pipeline `{pipeline_name}` on `{}` ({:.3} kg), scenario `{}`, seed {seed}",
        object.name, object.mass_kg, scenario.name
    );
    let _ = writeln!(s, "  outcome          {verdict}");
    let _ = writeln!(
        s,
        "  grip force       max {:.3} N, mean over the final hold {:.3} N per finger",
        outcome.max_grip_force_n, outcome.mean_hold_force_n
    );
    let _ = writeln!(
        s,
        "  minimum to hold  {:.3} N per finger (2 (μF + τA) = m g = {:.3} N), overload {:+.3} N",
        minimum,
        object.mass_kg * GRAVITY_M_PER_S2,
        outcome.mean_hold_force_n - minimum
    );
    let _ = writeln!(
        s,
        "  deformation      max {:.3} mm ({:.2} % of width)",
        outcome.max_indentation_m * 1e3,
        outcome.max_deformation_pct
    );
    let _ = writeln!(
        s,
        "  slip             {:.2} mm in total; final object height {:.2} mm",
        outcome.slip_distance_m * 1e3,
        outcome.final_height_m * 1e3
    );
    let iv = &outcome.interventions;
    let _ = writeln!(
        s,
        "  supervisor       {} intervention(s): force cap {}, slew {}, range {}, stale {}, NaN frame {}, NaN command {}, fault {}",
        iv.total(),
        iv.force_cap,
        iv.slew_limit,
        iv.range_clamp,
        iv.stale_hold,
        iv.non_finite_frame,
        iv.non_finite_command,
        iv.stage_fault
    );
    let _ = writeln!(
        s,
        "  wall time        {:.3} s for {:.1} s simulated ({:.0}× real time, {} ticks)",
        wall,
        outcome.sim_time_s,
        outcome.sim_time_s / wall.max(1e-9),
        outcome.ticks
    );
    Ok(RunReport {
        outcome,
        trace,
        summary: s,
    })
}

/// Write the time series as CSV.
pub fn write_csv(path: &Path, trace: &[TraceRow]) -> Result<()> {
    let mut s = String::from(
        "t_s,true_force_n,measured_force_n,target_force_n,friction_n,finger_pos_m,command_m,object_height_m,arm_height_m,slip_velocity_m_per_s\n",
    );
    for r in trace {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{}",
            r.t_s,
            r.true_force_n,
            r.measured_force_n,
            r.target_force_n,
            r.friction_n,
            r.finger_pos_m,
            r.command_m,
            r.object_height_m,
            r.arm_height_m,
            r.slip_velocity_m_per_s
        );
    }
    std::fs::write(path, s).with_context(|| format!("cannot write {}", path.display()))
}
