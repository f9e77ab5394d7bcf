//! The campaign as text: one row per fault over every preset, then the cells
//! that dropped or broke more than without the fault.

use super::Report;
use crate::text::num;
use std::fmt::Write as _;

/// The summary table and the cells worth a look.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Fault injection: {} presets × {} objects × {} seeds, scenario grasp-lift-hold, each fault {} s from {} s (mid-lift)",
        r.presets.len(),
        super::OBJECTS.len(),
        r.seeds,
        super::FAULT_DURATION_S,
        super::FAULT_START_S
    );
    let _ = writeln!(
        s,
        "{:<18} {:>6} | {:>6} {:>8} {:>8} | {:>7} {:>8} | {:>6} {:>7} {:>8}",
        "fault",
        "param",
        "trials",
        "over cap",
        "NaN cmd",
        "held %",
        "to hold",
        "+drops",
        "+breaks",
        "presets"
    );
    let _ = writeln!(
        s,
        "{:<18} {:>6} | {:>6} {:>8} {:>8} | {:>7} {:>8} | {:>6} {:>7} {:>8}",
        "", "", "", "trials", "", "", "s", "", "", "+drops"
    );
    for f in &r.summary {
        let _ = writeln!(
            s,
            "{:<18} {:>6} | {:>6} {:>8} {:>8} | {:>7} {:>8} | {:>6} {:>7} {:>8}",
            f.fault,
            if f.parameter != 0.0 {
                num(f.parameter, 2)
            } else {
                String::new()
            },
            f.trials,
            f.cap_violations,
            f.non_finite_commands,
            num(f.held_pct, 1),
            num(f.mean_time_to_hold_s, 3),
            f.extra_drops,
            f.extra_breaks,
            f.presets_dropping_more
        );
    }
    let _ = writeln!(
        s,
        "(over cap: trials whose true finger force passed the supervisor's cap by > 0.01 N + 0.5 %; NaN cmd: non-finite commands that reached the hand; held: the supervisor held safely within the fault's window + 0.5 s; +drops, +breaks: beyond the same trials without the fault; param: N/s, N or s by kind)"
    );
    let worse: Vec<_> = r
        .cells
        .iter()
        .filter(|c| c.extra_drops > 0 || c.extra_breaks > 0)
        .collect();
    if !worse.is_empty() {
        let _ = writeln!(s, "cells with more drops or breaks than without the fault:");
        for c in worse {
            let _ = writeln!(
                s,
                "  {:<26} {:<18} {:+} drops, {:+} breaks of {} trials",
                c.preset, c.fault, c.extra_drops, c.extra_breaks, c.trials
            );
        }
    }
    let _ = writeln!(s, "{} trials, {:.1} s wall", r.trials, r.wall_s);
    for f in &r.files {
        let _ = writeln!(s, "wrote {}", f.display());
    }
    s
}
