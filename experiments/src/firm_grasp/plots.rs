//! The experiment's figures: one instance's force and property traces (as
//! paper 003's Fig. 6b–c) and each approach's distribution of excess force.

use super::Report;
use super::metrics::BeliefSample;
use crate::plot::{BarGroup, Figure, Panel, Series, bars, lines};

const COLORS: [&str; 4] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"];

fn line<'a>(
    name: &'a str,
    color: &'a str,
    trace: &[BeliefSample],
    f: fn(&BeliefSample) -> f64,
) -> Series<'a> {
    Series {
        name,
        color,
        points: trace.iter().map(|s| (s.t_s, f(s))).collect(),
    }
}

fn flat<'a>(name: &'a str, value: f64, trace: &[BeliefSample]) -> Series<'a> {
    Series {
        name,
        color: "#000",
        points: trace
            .first()
            .zip(trace.last())
            .map_or_else(Vec::new, |(a, b)| vec![(a.t_s, value), (b.t_s, value)]),
    }
}

/// Force, E and m over time for the example instance, every approach.
pub fn trace(r: &Report) -> Figure {
    let Some(truth) = r.grasps.iter().find(|g| g.object == r.example_object) else {
        return lines("no example instance", "time (s)", &[]);
    };
    let (mut force, mut modulus, mut mass) = (Vec::new(), Vec::new(), Vec::new());
    for (k, (approach, samples)) in r.example.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        force.push(line(approach, color, samples, |s| s.true_force_n));
        modulus.push(line(approach, color, samples, |s| {
            s.elastic_modulus_pa / 1e6
        }));
        mass.push(line(approach, color, samples, |s| s.mass_kg * 1e3));
    }
    if let Some((_, samples)) = r.example.first() {
        force.push(flat("true F_min", truth.true_min_force_n, samples));
        modulus.push(flat("true E", truth.true_elastic_modulus_pa / 1e6, samples));
        mass.push(flat("true m", truth.true_mass_kg * 1e3, samples));
    }
    lines(
        &format!("{}: grip force and beliefs", r.example_object),
        "time (s)",
        &[
            Panel {
                title: "true grip force per jaw",
                y_label: "N",
                series: force,
            },
            Panel {
                title: "believed elastic modulus E",
                y_label: "MPa",
                series: modulus,
            },
            Panel {
                title: "believed mass m",
                y_label: "g",
                series: mass,
            },
        ],
    )
}

/// Edges of the excess-force histogram, N: f_g − F_min.
const EDGES_N: [f64; 9] = [-1.0, 0.0, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0];

/// Share of grasps per excess-force bin, every approach.
pub fn excess(r: &Report) -> Figure {
    let labels: Vec<String> = (0..=EDGES_N.len())
        .map(|i| match i {
            0 => format!("< {}", EDGES_N[0]),
            i if i == EDGES_N.len() => format!("≥ {}", EDGES_N[i - 1]),
            i => format!("{}–{}", EDGES_N[i - 1], EDGES_N[i]),
        })
        .collect();
    let bin = |x: f64| EDGES_N.iter().take_while(|&&e| x >= e).count();
    let shares: Vec<Vec<f64>> = super::APPROACHES
        .iter()
        .map(|(name, _)| {
            let mine: Vec<f64> = r
                .grasps
                .iter()
                .filter(|g| g.approach == *name)
                .map(|g| g.hold_excess_n)
                .collect();
            let mut counts = vec![0usize; labels.len()];
            for x in mine.iter().filter(|x| x.is_finite()) {
                counts[bin(*x)] += 1;
            }
            counts
                .iter()
                .map(|&c| 100.0 * c as f64 / mine.len().max(1) as f64)
                .collect()
        })
        .collect();
    let groups: Vec<BarGroup<'_>> = labels
        .iter()
        .enumerate()
        .map(|(i, label)| BarGroup {
            label,
            values: shares.iter().map(|s| s[i]).collect(),
        })
        .collect();
    let series: Vec<(&str, &str)> = super::APPROACHES
        .iter()
        .enumerate()
        .map(|(k, (name, _))| (*name, COLORS[k % COLORS.len()]))
        .collect();
    bars(
        "excess grip force over the hold, f_g − F_min (N)",
        "grasps (%)",
        &series,
        &groups,
    )
}
