//! # gentlegrip-force-search
//!
//! The desired-force search of *gentle-grasping-magnetic-sensors* (paper 000, §II-D,
//! Algorithm 1), in the paper's three variants:
//!
//! - **G1**: a fixed f_d (1 N), no re-grasping.
//! - **G2** (eq 3): f̂_d(t) = f_0 + Σ s_c δf with a fixed step δf = f_0/5.
//! - **G3** (eq 5): the step δf̂ = e^{α_d} + 1/e^{p_e}, with α_d = |Δf_y/Δf_z| from the
//!   slip detector clamped to [α_s, α_e] = [f_0, 1], p_e = |p_i − p_c| the finger
//!   travel since the grasp began in mm clamped to [0.01, 10], and δf̂ mapped
//!   linearly from its range onto [f_0/5, f_0/2].
//! - G2 and G3 both apply eq 6: if the mean normal force over the last second
//!   exceeds f̂_d, f̂_d takes that mean.
//!
//! f_0 is measured as in Algorithm 1: the largest |f_z| over the released period
//! (the scenario's approach phase, up to 4 s) plus 0.05 N; without a released
//! period, `f0_default_n`. The search runs while lifting and holding; closing
//! uses f_0. The slip flag s_c and α_d come from the pipeline's slip detector
//! (`force_ratio`) for finger 0, the sensorised finger.
//!
//! | parameter | unit | default | paper |
//! |---|---|---|---|
//! | `method` | – | `"g3"` | G1, G2 or G3 |
//! | `g1_force_n` | N | 1.0 | §III-C1 |
//! | `f0_margin_n` | N | 0.05 | f_0 = n_i + 0.05 |
//! | `f0_window_s` | s | 4.0 | 4 s released |
//! | `f0_default_n` | N | 0.1 | (ours: no released period seen) |
//! | `g2_step_fraction` | 1 | 0.2 | δf = f_0/5 |
//! | `g3_step_min_fraction`, `g3_step_max_fraction` | 1 | 0.2, 0.5 | δf̂ → [f_0/5, f_0/2] |
//! | `alpha_max` | 1 | 1.0 | α_e = 1 |
//! | `travel_min_mm`, `travel_max_mm` | mm | 0.01, 10 | p_e ∈ [0.01, 10] |
//! | `mean_window_s` | s | 1.0 | eq 6, one second of f_z |
//!
//! Deviation, stated: the linear form of the mapping onto [f_0/5, f_0/2] is ours;
//! the paper says only that δf̂ is mapped into that range.

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ErrorKind, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ReleasedNoise, Requirement,
    Setpoints, SlipEstimate, StageError, StartContext, TaskPhase, TickContext,
};
use serde::{Deserialize, Serialize};

/// Which of the paper's three methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Fixed force.
    G1,
    /// Fixed step (eq 3).
    G2,
    /// Dynamic step (eq 5).
    G3,
}

/// The force search (`force_search`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForceSearch {
    /// G1, G2 or G3 (default G3).
    pub method: Method,
    /// G1's fixed force, N (default 1 N).
    pub g1_force_n: f64,
    /// Added to the released-state noise to make f_0, N (default 0.05 N).
    pub f0_margin_n: f64,
    /// Length of the released period that measures the noise, s (default 4 s).
    pub f0_window_s: f64,
    /// f_0 when no released period was seen, N (default 0.1 N).
    pub f0_default_n: f64,
    /// G2's step as a fraction of f_0 (default 0.2).
    pub g2_step_fraction: f64,
    /// G3's smallest step as a fraction of f_0 (default 0.2).
    pub g3_step_min_fraction: f64,
    /// G3's largest step as a fraction of f_0 (default 0.5).
    pub g3_step_max_fraction: f64,
    /// α_e, the upper clamp of α_d (default 1).
    pub alpha_max: f64,
    /// Lower clamp of the finger travel p_e, mm (default 0.01).
    pub travel_min_mm: f64,
    /// Upper clamp of the finger travel p_e, mm (default 10).
    pub travel_max_mm: f64,
    /// Window of the mean normal force of eq 6, s (default 1 s).
    pub mean_window_s: f64,
    #[serde(skip)]
    state: State,
}

#[derive(Debug, Clone, PartialEq, Default)]
struct State {
    noise: ReleasedNoise,
    f0_n: Option<f64>,
    f_d_n: f64,
    start_pos_m: Option<f64>,
    window: Vec<f64>,
    next: usize,
    filled: usize,
}

impl Default for ForceSearch {
    fn default() -> Self {
        ForceSearch {
            method: Method::G3,
            g1_force_n: 1.0,
            f0_margin_n: 0.05,
            f0_window_s: 4.0,
            f0_default_n: 0.1,
            g2_step_fraction: 0.2,
            g3_step_min_fraction: 0.2,
            g3_step_max_fraction: 0.5,
            alpha_max: 1.0,
            travel_min_mm: 0.01,
            travel_max_mm: 10.0,
            mean_window_s: 1.0,
            state: State::default(),
        }
    }
}

impl ForceSearch {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::text("method", "g3", "\"g1\", \"g2\" or \"g3\""),
        ParamSpec::float("g1_force_n", "N", 1.0, 0.0, 100.0, "G1's fixed force"),
        ParamSpec::float(
            "f0_margin_n",
            "N",
            0.05,
            0.0,
            10.0,
            "f_0 = released noise + margin",
        ),
        ParamSpec::float(
            "f0_window_s",
            "s",
            4.0,
            0.0,
            60.0,
            "released period measuring the noise",
        ),
        ParamSpec::float(
            "f0_default_n",
            "N",
            0.1,
            0.0,
            10.0,
            "f_0 without a released period",
        ),
        ParamSpec::float(
            "g2_step_fraction",
            "1",
            0.2,
            0.0,
            10.0,
            "G2: δf = fraction × f_0",
        ),
        ParamSpec::float(
            "g3_step_min_fraction",
            "1",
            0.2,
            0.0,
            10.0,
            "G3: smallest δf / f_0",
        ),
        ParamSpec::float(
            "g3_step_max_fraction",
            "1",
            0.5,
            0.0,
            10.0,
            "G3: largest δf / f_0",
        ),
        ParamSpec::float("alpha_max", "1", 1.0, 0.0, 100.0, "α_e: upper clamp of α_d"),
        ParamSpec::float(
            "travel_min_mm",
            "mm",
            0.01,
            0.0,
            1000.0,
            "lower clamp of p_e",
        ),
        ParamSpec::float(
            "travel_max_mm",
            "mm",
            10.0,
            0.0,
            1000.0,
            "upper clamp of p_e",
        ),
        ParamSpec::float(
            "mean_window_s",
            "s",
            1.0,
            0.0,
            60.0,
            "eq 6: window of the mean f_z",
        ),
    ];

    /// The paper's parameters with `method`.
    pub fn new(method: Method) -> Self {
        ForceSearch {
            method,
            ..ForceSearch::default()
        }
    }

    /// The current desired force f̂_d, N.
    pub fn desired_force_n(&self) -> f64 {
        self.state.f_d_n
    }

    /// f_0, once measured, N.
    pub fn f0_n(&self) -> Option<f64> {
        self.state.f0_n
    }

    /// G3's step for slip metric `alpha` and finger travel `travel_mm` (eq 5, clamped and mapped).
    pub fn g3_step_n(&self, f0: f64, alpha: f64, travel_mm: f64) -> f64 {
        let (a_lo, a_hi) = (f0.min(self.alpha_max), self.alpha_max);
        let (p_lo, p_hi) = (
            self.travel_min_mm,
            self.travel_max_mm.max(self.travel_min_mm),
        );
        let raw = |a: f64, p: f64| a.exp() + (-p).exp();
        let a = alpha.clamp(a_lo, a_hi);
        let p = travel_mm.clamp(p_lo, p_hi);
        let (lo, hi) = (raw(a_lo, p_hi), raw(a_hi, p_lo));
        let s = if hi > lo {
            ((raw(a, p) - lo) / (hi - lo)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        f0 * (self.g3_step_min_fraction
            + s * (self.g3_step_max_fraction - self.g3_step_min_fraction))
    }
}

impl Lifecycle for ForceSearch {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let period = ctx.control_period.as_secs_f64();
        if period <= 0.0 {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "control period must be positive",
            ));
        }
        let n = ((self.mean_window_s / period).round() as usize).max(1);
        self.state.window = vec![0.0; n];
        self.state.noise = ReleasedNoise::new(self.f0_window_s);
        Ok(())
    }

    fn reset(&mut self) {
        let window = std::mem::take(&mut self.state.window);
        let mut noise = self.state.noise;
        noise.reset();
        self.state = State {
            window,
            noise,
            ..State::default()
        };
        self.state.window.fill(0.0);
    }
}

#[typetag::serde(name = "force_search")]
impl ForceTarget for ForceSearch {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Estimate(
            gentlegrip_core::Provision::ContactForce,
        )]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        // Moving the state out (and back) lets the update read the parameters; no allocation.
        let mut st = std::mem::take(&mut self.state);
        self.update(&mut st, ctx, estimates, slip, out);
        self.state = st;
        Ok(())
    }
}

impl ForceSearch {
    fn update(
        &self,
        st: &mut State,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) {
        let fz = estimates
            .contacts
            .first()
            .filter(|c| c.valid)
            .map_or(0.0, |c| c.normal_n());
        match ctx.task.phase {
            TaskPhase::Idle => {
                st.noise.observe(fz, ctx.period);
                out.set_all(FingerSetpoint::Open);
                return;
            }
            TaskPhase::Release => {
                out.set_all(FingerSetpoint::Open);
                return;
            }
            TaskPhase::Grasp | TaskPhase::Lift | TaskPhase::Hold => {}
        }
        let f0 = *st.f0_n.get_or_insert(
            st.noise
                .floor(self.f0_margin_n)
                .unwrap_or(self.f0_default_n),
        );
        if st.start_pos_m.is_none() {
            st.start_pos_m = ctx.gripper.positions.first().copied();
            st.f_d_n = match self.method {
                Method::G1 => self.g1_force_n,
                Method::G2 | Method::G3 => f0,
            };
        }
        if self.method != Method::G1 {
            let searching = matches!(ctx.task.phase, TaskPhase::Lift | TaskPhase::Hold);
            let s = slip.first().copied().unwrap_or_default();
            if searching && s.is_slipping() {
                let step = match self.method {
                    Method::G2 => self.g2_step_fraction * f0,
                    _ => {
                        let travel_mm = ctx
                            .gripper
                            .positions
                            .first()
                            .zip(st.start_pos_m)
                            .map_or(0.0, |(now, start)| (now - start).abs() * 1e3);
                        self.g3_step_n(f0, s.metric, travel_mm)
                    }
                };
                st.f_d_n += step;
            }
            // Eq 6: the mean normal force over the last second replaces f̂_d when larger.
            if !st.window.is_empty() {
                st.window[st.next] = fz;
                st.next = (st.next + 1) % st.window.len();
                st.filled = (st.filled + 1).min(st.window.len());
                if searching && st.filled == st.window.len() {
                    let mean = st.window.iter().sum::<f64>() / st.window.len() as f64;
                    if mean > st.f_d_n {
                        st.f_d_n = mean;
                    }
                }
            }
        }
        out.set_all(FingerSetpoint::Force(st.f_d_n));
    }
}

gentlegrip_core::register_plugin!(ForceSearch, kind: Target, name: "force_search",
    paper: "gentle-grasping-magnetic-sensors (§II-D, eqs 3, 5, 6; Algorithm 1; G1/G2/G3 of §III-C)",
    equation: "f_d = f_0 + Σ s_c δf; δf = f_0/5 (G2) or map(e^{α_d} + e^{−p_e}) → [f_0/5, f_0/2] (G3); eq 6",
    summary: "slip-driven search for the smallest holding force",
    params: ForceSearch::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g3_steps_span_the_papers_range() {
        let s = ForceSearch::default();
        let f0 = 0.1;
        let lo = s.g3_step_n(f0, 0.0, 100.0);
        let hi = s.g3_step_n(f0, 5.0, 0.0);
        assert!(
            (lo - f0 / 5.0).abs() < 1e-12 && (hi - f0 / 2.0).abs() < 1e-12,
            "{lo} {hi}"
        );
        assert!(
            s.g3_step_n(f0, 0.8, 1.0) > s.g3_step_n(f0, 0.3, 1.0),
            "grows with α_d"
        );
        assert!(
            s.g3_step_n(f0, 0.5, 0.1) > s.g3_step_n(f0, 0.5, 5.0),
            "stiff objects (small travel) step more"
        );
    }
}
