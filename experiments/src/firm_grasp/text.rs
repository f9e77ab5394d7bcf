//! The report as text: Table 1, ours beside the paper's.

use super::Report;
use super::metrics::PAPER_TABLE_1;
use crate::text::num as cell;
use std::fmt::Write as _;

/// Table 1 with the paper's figures beside ours.
pub fn text(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Paper 003, Table 1 in the simulator: {} instances drawn from the `{}` class priors, scenario `{}`",
        r.objects,
        r.catalog,
        super::SCENARIO
    );
    let _ = writeln!(
        s,
        "{:<12} {:<6} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>7} {:>8} {:>7} {:>7}",
        "approach",
        "",
        "MAPE F",
        "E",
        "m",
        "(μ,τ)",
        "overload",
        "work",
        "impulse",
        "success",
        "bruised"
    );
    let _ = writeln!(
        s,
        "{:<12} {:<6} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>7} {:>8} {:>7} {:>7}",
        "", "", "%", "%", "%", "%", "N", "mJ", "N s", "%", "%"
    );
    for row in &r.rows {
        let _ = writeln!(
            s,
            "{:<12} {:<6} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>7} {:>8} {:>7} {:>7}",
            row.approach,
            "ours",
            cell(row.mape_force_pct, 1),
            cell(row.mape_elastic_modulus_pct, 1),
            cell(row.mape_mass_pct, 1),
            cell(row.mape_friction_adhesion_pct, 1),
            cell(row.overload_n, 2),
            cell(row.work_mj, 2),
            cell(row.impulse_n_s, 2),
            cell(row.success_pct, 1),
            cell(row.bruised_pct, 1),
        );
        if let Some((_, p)) = PAPER_TABLE_1.iter().find(|(n, _)| *n == row.approach) {
            let _ = writeln!(
                s,
                "{:<12} {:<6} | {:>8} {:>8} {:>8} {:>8} | {:>8} {:>7} {:>8} {:>7}",
                "",
                "paper",
                cell(p[0], 1),
                cell(p[1], 1),
                cell(p[2], 1),
                cell(p[3], 1),
                cell(p[4], 2),
                cell(p[5], 2),
                cell(p[6], 2),
                cell(p[7], 1),
            );
        }
    }
    let _ = writeln!(
        s,
        "(F: the commanded force per jaw at the end of the hold against the true least holding force; E, m, (μ,τ): the belief then against the truth; overload: mean max(0, f_g − F_min) over the hold; work: squeeze work; impulse: ∫ max(0, F − F_min) dt from the lift; bruised: a permanent dent > 0.1 mm, ours only; –: the approach estimates none. Definitions: experiments/src/firm_grasp/metrics.rs)"
    );
    let _ = writeln!(
        s,
        "(Ours: the visuotactile model ψ trained in our simulator by `gentlegrip train firm-grasp`, and the particle filter from the class prior; F is its 90 % quantile of eq 5.)"
    );
    let _ = writeln!(s, "{:.1} s wall", r.wall_s);
    for f in &r.files {
        let _ = writeln!(s, "wrote {}", f.display());
    }
    s
}
