//! The report as text: the arms' summary, the paired tests, the per-object table.

use super::{ARMS, Report};
use crate::text::num;
use std::fmt::Write as _;

/// The summary per arm, the Wilcoxon tests and the success rate per object.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Issue 19's hybrid: paper 003's prior + filter seeding paper 000's G3, on paper 000's {} objects × {} trials (scenario `gentle-grasping`)",
        r.rows.len(),
        r.trials
    );
    let _ = writeln!(
        s,
        "{:<20} | {:>7} {:>6} {:>6} {:>7} | {:>7} {:>8} {:>7} {:>8} {:>8} {:>6}",
        "arm",
        "success",
        "lifted",
        "broken",
        "dropped",
        "hold F",
        "overload",
        "work",
        "impulse",
        "MAPE F",
        "slips"
    );
    let _ = writeln!(
        s,
        "{:<20} | {:>7} {:>6} {:>6} {:>7} | {:>7} {:>8} {:>7} {:>8} {:>8} {:>6}",
        "", "%", "/obj", "trials", "trials", "N", "N", "mJ", "N s", "%", "ticks"
    );
    for a in &r.summary {
        let _ = writeln!(
            s,
            "{:<20} | {:>7} {:>6} {:>6} {:>7} | {:>7} {:>8} {:>7} {:>8} {:>8} {:>6}",
            a.arm,
            num(a.success_pct, 1),
            a.objects_lifted,
            a.broken_trials,
            a.dropped_trials,
            num(a.hold_force_n, 2),
            num(a.overload_n, 2),
            num(a.work_mj, 2),
            num(a.impulse_n_s, 2),
            num(a.force_mape_pct, 1),
            num(a.slip_ticks, 1),
        );
    }
    let _ = writeln!(
        s,
        "(true forces per jaw from the simulator; hold F and overload over successful trials; MAPE F: the last command against the least force that holds; G3 (magnetic) commands taxel means, a quarter of its jaw force, so it has no MAPE F)"
    );
    for c in &r.comparisons {
        let test = c.wilcoxon.as_ref().map_or_else(
            || "no non-zero difference".to_string(),
            |w| format!("Wilcoxon p = {:.4} (n = {})", w.p_value, w.n),
        );
        let _ = writeln!(
            s,
            "{} vs {}: {} objects lifted more often, {} less often; {test}",
            c.b, c.a, c.better_worse.0, c.better_worse.1
        );
    }
    let _ = write!(
        s,
        "{:>3} {:<15} {:<16} {:>6} |",
        "id", "object", "class", "F_min"
    );
    for a in &ARMS {
        let _ = write!(s, " {:>9}", short(a.name));
    }
    let _ = writeln!(s, "   (success %)");
    for row in &r.rows {
        let _ = write!(
            s,
            "{:>3} {:<15} {:<16} {:>6} |",
            row.id,
            row.object,
            row.class,
            num(row.min_force_n, 2)
        );
        for c in &row.arms {
            let _ = write!(s, " {:>9}", num(100.0 * c.success_rate, 0));
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "{:.1} s wall", r.wall_s);
    for f in &r.files {
        let _ = writeln!(s, "wrote {}", f.display());
    }
    s
}

/// A column header that fits nine characters.
fn short(name: &str) -> &str {
    match name {
        "G3 (magnetic)" => "G3 mag",
        "G3 (load cell)" => "G3 cell",
        "G3 + prior" => "+prior",
        "G3 + prior + filter" => "+filter",
        "filter alone" => "filter",
        other => other,
    }
}
