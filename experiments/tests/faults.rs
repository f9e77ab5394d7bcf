//! `experiment faults` on two presets: the injected faults reach the
//! pipeline as the docs say, and the supervisor's guarantees hold through
//! them — no force over the cap, no non-finite command at the hand, a safe
//! hold on a dead or NaN sensor within the stale timeout.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_experiments::faults::{self, CAMPAIGN, OBJECTS};
use gentlegrip_experiments::no_progress;

#[test]
fn the_supervisor_holds_through_every_fault() {
    let opts = faults::Options {
        seeds: 1,
        presets: vec!["baseline-constant-force".into(), "gentle-g3".into()],
        out: None,
        ..faults::default_options()
    };
    let r = faults::run(&opts, &no_progress).unwrap();
    assert_eq!(
        r.summary.len(),
        CAMPAIGN.len() + 1,
        "the fault-free row and every fault"
    );
    assert_eq!(r.cells.len(), 2 * (CAMPAIGN.len() + 1));
    assert_eq!(r.trials, 2 * (CAMPAIGN.len() + 1) * OBJECTS.len());
    for f in &r.summary {
        assert_eq!(f.cap_violations, 0, "{}", f.fault);
        assert_eq!(f.non_finite_commands, 0, "{}", f.fault);
    }
    let row = |name: &str| r.summary.iter().find(|f| f.fault == name).unwrap();
    assert_eq!(
        row("none").held_pct,
        0.0,
        "nothing to hold for without a fault"
    );
    // A dead sensor holds once the frames are 0.1 s stale (the presets'
    // stale_after_s), within a control tick; a NaN burst at its first tick.
    let dropout = row("sensor_dropout");
    assert_eq!(dropout.held_pct, 100.0);
    assert!(
        (0.09..=0.13).contains(&dropout.mean_time_to_hold_s),
        "{}",
        dropout.mean_time_to_hold_s
    );
    let burst = row("non_finite_burst");
    assert_eq!(burst.held_pct, 100.0);
    assert!(
        burst.mean_time_to_hold_s <= 0.021,
        "{}",
        burst.mean_time_to_hold_s
    );
    // The NaN frames were rejected, never passed on.
    let cells: Vec<_> = r
        .cells
        .iter()
        .filter(|c| c.fault == "non_finite_burst")
        .collect();
    assert!(cells.iter().all(|c| c.interventions.non_finite_frame > 0));
    assert!(faults::text(&r).contains("sensor_dropout"));
}
