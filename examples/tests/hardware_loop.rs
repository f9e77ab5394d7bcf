//! The hardware-loop example runs at its rate, regulates the pad force and stops cleanly.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

#[path = "../hardware_loop.rs"]
mod hardware_loop;

#[test]
fn the_loop_regulates_the_force_and_stops() {
    let (ticks, _misses, force) = hardware_loop::run_loop(2.5).unwrap();
    // 100 Hz for 2.5 s: allow for a loaded CI machine (late ticks are skipped, not
    // made up), but the loop must have run most of them and never more.
    assert!((150..=260).contains(&ticks), "{ticks} ticks");
    assert!((force - 1.0).abs() < 0.1, "pad force {force} N, target 1 N");
}
