//! Paper experiments: each reproduces one paper's evaluation in the simulator and
//! prints the paper's numbers beside ours.

pub mod deformable_com;
pub mod gentle_grasping;

/// An experiment this build can run: (name, paper, what it does).
pub const EXPERIMENTS: &[(&str, &str, &str)] = &[
    (
        "gentle-grasping",
        "gentle-grasping-magnetic-sensors (paper 000, §III-C, Figs 8-10)",
        "28 objects × 15 trials × G1/G2/G3 on the parallel jaw lifting at 1 mm/s; s_r, f_g, t_g, Wilcoxon G2 vs G3, Fig 9 plots",
    ),
    (
        "deformable-com",
        "kaboli-deformable-dynamic-com (paper 001, §IV, Figs 5-7)",
        "10 objects × built-in / minimum force / Algorithm 1 × pour / rotate on the 3-finger gripper; drops, slips, deformation; Algorithm 2 on the heavy jar (Fig 6)",
    ),
];
