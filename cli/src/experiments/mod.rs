//! Paper experiments: each reproduces one paper's evaluation in the simulator and
//! prints the paper's numbers beside ours.

pub mod gentle_grasping;

/// An experiment this build can run: (name, paper, what it does).
pub const EXPERIMENTS: &[(&str, &str, &str)] = &[(
    "gentle-grasping",
    "gentle-grasping-magnetic-sensors (paper 000, §III-C, Figs 8-10)",
    "28 objects × 15 trials × G1/G2/G3 on the parallel jaw lifting at 1 mm/s; s_r, f_g, t_g, Wilcoxon G2 vs G3, Fig 9 plots",
)];
