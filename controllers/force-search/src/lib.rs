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
//! - G2 steps only while the measured normal force is below f̂_d (Table 2's
//!   condition f_tac < f_d, checked before each update), so a slip flagged while the
//!   controller has not yet brought the force down to the target is no new step
//!   (`g2_step_only_below_target`, on by default).
//! - G2 and G3 both apply eq 6: if the mean normal force over the last second
//!   exceeds f̂_d, f̂_d takes that mean.
//!
//! f_0 is measured as in Algorithm 1: the largest |f_z| over the released period
//! (the scenario's approach phase, up to 4 s) plus 0.05 N; without a released
//! period, `f0_default_n` ([`gentlegrip_noise_floor::ReleasedNoise`], the floor the
//! `force_ratio` detector measures its α_s with). The search runs while lifting and holding; closing
//! uses f_0. The slip flag s_c and α_d come from the pipeline's slip detector
//! (`force_ratio`) for finger 0, the sensorised finger.
//!
//! **Seeded f_0 (issue 19's hybrid, no paper's).** With `f0_source =
//! "minimum_grip_force"`, G2 and G3 take f_0 from the least holding force an
//! estimator believes ([`gentlegrip_core::ObjectBelief::min_grip_force_n`]:
//! paper 003's class prior or particle filter) instead of the released noise:
//! while closing, f_0 = f̂_d = F̂_min(t) (the filter refines E as the jaws
//! squeeze); at the start of the lift f_0 is frozen, so the steps δf, defined
//! as fractions of f_0, scale with it; while lifting and holding f̂_d never
//! falls below F̂_min(t) (the filter refines m, μ, τ from the lift), so after
//! the lift f̂_d only rises. α_s, the lower clamp of α_d, stays the released
//! noise's f_0. Without a finite belief (no class named, or every estimate so
//! far unholdable) f_0 falls back to the released noise, as the paper.
//!
//! Parameters, with units and defaults: [`ForceSearchParams`].
//!
//! Deviation, stated: the linear form of the mapping onto [f_0/5, f_0/2] is ours;
//! the paper says only that δf̂ is mapped into that range.

use gentlegrip_core::{
    BuildContext, ErrorKind, Estimates, FingerSetpoint, ForceTarget, Lifecycle, ParamsError,
    Requirement, Setpoints, SlipEstimate, StageError, StartContext, TargetParams, TaskPhase,
    TickContext,
};
use gentlegrip_noise_floor::ReleasedNoise;
use serde::{Deserialize, Serialize};

/// Where G2 and G3 take f_0 from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum F0Source {
    /// The largest |f_z| of the released period plus `f0_margin_n` (Algorithm 1).
    ReleasedNoise,
    /// The estimated least holding force, F̂_min (ours: issue 19's hybrid).
    MinimumGripForce,
}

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

gentlegrip_core::params! {
    /// Parameters of [`ForceSearch`] (`force_search`), paper 000 §II-D, Algorithm 1.
    pub struct ForceSearchParams {
        /// `"g1"`, `"g2"` or `"g3"`: the paper's method (§III-C).
        pub method: Method = Method::G3 => text("g3"),
        /// G1's fixed force (§III-C1).
        pub g1_force_n: f64 = 1.0 => float("N", 0.0, 100.0),
        /// Added to the released-state noise to make f_0 (f_0 = n_i + 0.05 N).
        pub f0_margin_n: f64 = 0.05 => float("N", 0.0, 10.0),
        /// Length of the released period that measures the noise (4 s in the paper).
        pub f0_window_s: f64 = 4.0 => float("s", 0.0, 60.0),
        /// f_0 when no released period was seen (ours).
        pub f0_default_n: f64 = 0.1 => float("N", 0.0, 10.0),
        /// `"released_noise"` (the paper's f_0) or `"minimum_grip_force"` (f_0
        /// and the floor of f̂_d from an estimator's F̂_min; see the crate docs).
        pub f0_source: F0Source = F0Source::ReleasedNoise => text("released_noise"),
        /// G2's step as a fraction of f_0 (δf = f_0/5).
        pub g2_step_fraction: f64 = 0.2 => float("1", 0.0, 10.0),
        /// G2 steps f̂_d on a slip only while the measured normal force is below it
        /// (Table 2: f_tac < f_d before each update).
        pub g2_step_only_below_target: bool = true => flag,
        /// G3's smallest step as a fraction of f_0 (δf̂ → [f_0/5, f_0/2]).
        pub g3_step_min_fraction: f64 = 0.2 => float("1", 0.0, 10.0),
        /// G3's largest step as a fraction of f_0.
        pub g3_step_max_fraction: f64 = 0.5 => float("1", 0.0, 10.0),
        /// α_e, the upper clamp of α_d (1 in the paper).
        pub alpha_max: f64 = 1.0 => float("1", 0.0, 100.0),
        /// Lower clamp of the finger travel p_e.
        pub travel_min_mm: f64 = 0.01 => float("mm", 0.0, 1000.0),
        /// Upper clamp of the finger travel p_e.
        pub travel_max_mm: f64 = 10.0 => float("mm", 0.0, 1000.0),
        /// Window of the mean normal force of eq 6 (one second of f_z).
        pub mean_window_s: f64 = 1.0 => float("s", 0.0, 60.0),
        /// Eq 6 in use: the mean f_z over `mean_window_s` replaces f̂_d when larger
        /// (the paper's G2 and G3; off only as an ablation).
        pub mean_replaces_target: bool = true => flag,
    }
}

impl ForceSearchParams {
    /// The paper's parameters with `method`.
    pub fn new(method: Method) -> Self {
        ForceSearchParams {
            method,
            ..ForceSearchParams::default()
        }
    }

    /// G3's step for slip metric `alpha` and finger travel `travel_mm` (eq 5,
    /// clamped and mapped), with α_s = f_0 as in the paper.
    pub fn g3_step_n(&self, f0: f64, alpha: f64, travel_mm: f64) -> f64 {
        self.g3_step_with_floor_n(f0, f0, alpha, travel_mm)
    }

    /// [`Self::g3_step_n`] with the step's scale f_0 and the clamp's floor α_s
    /// apart: a seeded f_0 scales the step, α_s stays the released noise's f_0.
    pub fn g3_step_with_floor_n(&self, f0: f64, alpha_s: f64, alpha: f64, travel_mm: f64) -> f64 {
        let (a_lo, a_hi) = (alpha_s.min(self.alpha_max), self.alpha_max);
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

#[typetag::serde(name = "force_search")]
impl TargetParams for ForceSearchParams {
    fn build(&self, _ctx: &BuildContext<'_>) -> Result<Box<dyn ForceTarget>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(ForceSearch::new(self.clone())))
    }
}

/// The force search (`force_search`): its parameters plus the search's state
/// (released noise, f_0, f̂_d, the grasp's start position, the eq 6 window).
#[derive(Debug, Clone)]
pub struct ForceSearch {
    params: ForceSearchParams,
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

impl ForceSearch {
    /// A search with these parameters (what `build` makes); `start` sizes its window.
    pub fn new(params: ForceSearchParams) -> Self {
        ForceSearch {
            params,
            state: State::default(),
        }
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &ForceSearchParams {
        &self.params
    }

    /// The current desired force f̂_d, N.
    pub fn desired_force_n(&self) -> f64 {
        self.state.f_d_n
    }

    /// f_0, once measured, N.
    pub fn f0_n(&self) -> Option<f64> {
        self.state.f0_n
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
        let n = ((self.params.mean_window_s / period).round() as usize).max(1);
        self.state.window = vec![0.0; n];
        self.state.noise = ReleasedNoise::new(self.params.f0_window_s);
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

impl ForceTarget for ForceSearch {
    fn requirements(&self) -> Vec<Requirement> {
        let mut needs = vec![Requirement::Estimate(
            gentlegrip_core::Provision::ContactForce,
        )];
        if self.params.f0_source == F0Source::MinimumGripForce && self.params.method != Method::G1 {
            needs.push(Requirement::Estimate(
                gentlegrip_core::Provision::MinimumGripForce,
            ));
        }
        needs
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        estimates: &Estimates,
        slip: &[SlipEstimate],
        out: &mut Setpoints,
    ) -> Result<(), StageError> {
        self.state.update(&self.params, ctx, estimates, slip, out);
        Ok(())
    }
}

impl State {
    /// One tick of Algorithm 1 under parameters `p`.
    fn update(
        &mut self,
        p: &ForceSearchParams,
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
                // Released: the fingers stay where the arm put them (open, or a
                // pre-grasp posture next to the object) while n_i is measured.
                self.noise.observe(fz, ctx.period);
                out.set_all(FingerSetpoint::Hold);
                return;
            }
            TaskPhase::Release => {
                out.set_all(FingerSetpoint::Open);
                return;
            }
            TaskPhase::Grasp | TaskPhase::Lift | TaskPhase::Hold => {}
        }
        // The hybrid's seed: F̂_min while the estimator has a finite one (G2
        // and G3 only; an unholdable belief, F̂_min = ∞, seeds nothing and the
        // last finite value stays).
        let seed = (p.f0_source == F0Source::MinimumGripForce && p.method != Method::G1)
            .then(|| estimates.belief.min_grip_force_n.get())
            .flatten()
            .filter(|f| f.is_finite() && *f > 0.0);
        let closing = ctx.task.phase == TaskPhase::Grasp;
        if let (true, Some(f)) = (closing, seed) {
            // While closing f_0 follows the belief; the lift freezes it.
            self.f0_n = Some(f);
            self.f_d_n = f;
        }
        // α_s, the released noise's f_0 (Algorithm 1), whatever seeds f_0.
        let alpha_s = self.noise.floor_or(p.f0_margin_n, p.f0_default_n);
        let f0 = *self.f0_n.get_or_insert(alpha_s);
        if self.start_pos_m.is_none() {
            self.start_pos_m = ctx.gripper.positions.first().copied();
            self.f_d_n = match p.method {
                Method::G1 => p.g1_force_n,
                Method::G2 | Method::G3 => f0,
            };
        }
        if p.method != Method::G1 {
            let searching = matches!(ctx.task.phase, TaskPhase::Lift | TaskPhase::Hold);
            let s = slip.first().copied().unwrap_or_default();
            if let (true, Some(f)) = (searching, seed) {
                // The belief, refined while lifting, is a floor under the search.
                self.f_d_n = self.f_d_n.max(f);
            }
            // Table 2's G2 rule: no new step while the force has not come below f̂_d.
            let below = fz < self.f_d_n;
            let g2_allows = p.method != Method::G2 || !p.g2_step_only_below_target || below;
            if searching && s.is_slipping() && g2_allows {
                let step = match p.method {
                    Method::G2 => p.g2_step_fraction * f0,
                    _ => {
                        let travel_mm = ctx
                            .gripper
                            .positions
                            .first()
                            .zip(self.start_pos_m)
                            .map_or(0.0, |(now, start)| (now - start).abs() * 1e3);
                        p.g3_step_with_floor_n(f0, alpha_s, s.metric, travel_mm)
                    }
                };
                self.f_d_n += step;
            }
            // Eq 6: the mean normal force over the last second replaces f̂_d when larger.
            if p.mean_replaces_target && !self.window.is_empty() {
                self.window[self.next] = fz;
                self.next = (self.next + 1) % self.window.len();
                self.filled = (self.filled + 1).min(self.window.len());
                if searching && self.filled == self.window.len() {
                    let mean = self.window.iter().sum::<f64>() / self.window.len() as f64;
                    if mean > self.f_d_n {
                        self.f_d_n = mean;
                    }
                }
            }
        }
        out.set_all(FingerSetpoint::Force(self.f_d_n));
    }
}

gentlegrip_core::register_plugin!(ForceSearchParams, kind: Target, name: "force_search",
    paper: "gentle-grasping-magnetic-sensors (§II-D, eqs 3, 5, 6; Algorithm 1; G1/G2/G3 of §III-C)",
    equation: "f_d = f_0 + Σ s_c δf; δf = f_0/5 (G2) or map(e^{α_d} + e^{−p_e}) → [f_0/5, f_0/2] (G3); eq 6",
    summary: "slip-driven search for the smallest holding force",
    params: ForceSearchParams::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;
    use gentlegrip_core::registry::{self, PluginKind};

    #[test]
    fn build_checks_the_ranges_and_the_descriptor_matches() {
        let files = gentlegrip_core::FileBase::WorkingDir;
        let ctx = BuildContext::new(&files);
        assert!(ForceSearchParams::new(Method::G2).build(&ctx).is_ok());
        let far = ForceSearchParams {
            mean_window_s: -1.0,
            ..ForceSearchParams::default()
        };
        assert!(matches!(far.build(&ctx), Err(ParamsError::OutOfRange(_))));
        // The written default `"g3"` is what `Method::G3` serializes to.
        let d = registry::find(PluginKind::Target, "force_search").expect("registered");
        assert_eq!(registry::check_descriptor(d), Ok(()));
    }

    /// One lift tick with finger 0 pressing `fz_n` and the detector flagging slip.
    fn slip_tick(search: &mut ForceSearch, fz_n: f64) -> f64 {
        tick(search, TaskPhase::Lift, fz_n, None, true)
    }

    /// One tick in `phase`: finger 0 presses `fz_n`, an estimator believes
    /// F_min = `belief` (if any), the detector flags slip if `slipping`.
    fn tick(
        search: &mut ForceSearch,
        phase: TaskPhase,
        fz_n: f64,
        belief: Option<f64>,
        slipping: bool,
    ) -> f64 {
        use gentlegrip_core::{
            GripperSpec, GripperState, SensorSpec, SlipState, TaskContext, Time,
        };
        let task = TaskContext::in_phase(phase);
        let gripper = GripperState::new(2);
        let sensor = SensorSpec::new("test", 2, 100.0);
        let spec = GripperSpec::stand_in(2, gentlegrip_core::CommandMode::PositionM, 0.0, 0.05);
        let ctx = TickContext {
            now: Time::ZERO,
            period: Time::from_millis(20),
            frame_fresh: true,
            task: &task,
            gripper: &gripper,
            sensor: &sensor,
            gripper_spec: &spec,
        };
        let mut e = Estimates::new(2);
        e.contacts[0].set_force(nalgebra::Vector3::new(0.0, 0.0, fz_n), 0.01);
        if let Some(f) = belief {
            e.belief.min_grip_force_n.set(f, 0.0, Time::ZERO);
        }
        let slip = [SlipEstimate {
            state: if slipping {
                SlipState::Slipping
            } else {
                SlipState::Stable
            },
            metric: 0.5,
            ..SlipEstimate::default()
        }; 2];
        let mut out = Setpoints::new(2);
        search.process(&ctx, &e, &slip, &mut out).unwrap();
        search.desired_force_n()
    }

    #[test]
    fn g2_steps_on_slip_only_while_the_force_is_below_its_target() {
        let start = |only_below: bool| {
            let mut s = ForceSearch::new(ForceSearchParams {
                g2_step_only_below_target: only_below,
                mean_window_s: 0.0,
                ..ForceSearchParams::new(Method::G2)
            });
            // No window: eq 6 stays out of the way of the steps.
            s.state.window = Vec::new();
            s
        };
        // f_0 falls back to f0_default_n = 0.1 N; δf = f_0/5 = 0.02 N.
        let mut g2 = start(true);
        let first = slip_tick(&mut g2, 0.05);
        assert!((first - 0.12).abs() < 1e-12, "below f_d: one step, {first}");
        let held = slip_tick(&mut g2, 0.5);
        assert_eq!(held, first, "at or above f_d: no step");
        let next = slip_tick(&mut g2, 0.05);
        assert!(
            (next - 0.14).abs() < 1e-12,
            "below again: the next step, {next}"
        );
        // Without the rule (the ablation) it steps on every flag.
        let mut free = start(false);
        slip_tick(&mut free, 0.05);
        let stepped = slip_tick(&mut free, 0.5);
        assert!((stepped - 0.14).abs() < 1e-12, "{stepped}");
        // G3 never checks it.
        let mut g3 = ForceSearch::new(ForceSearchParams {
            mean_window_s: 0.0,
            ..ForceSearchParams::new(Method::G3)
        });
        g3.state.window = Vec::new();
        let a = slip_tick(&mut g3, 0.05);
        assert!(slip_tick(&mut g3, 0.5) > a);
    }

    #[test]
    fn a_seeded_f0_follows_the_belief_while_closing_then_scales_the_steps() {
        let seeded = || {
            let mut s = ForceSearch::new(ForceSearchParams {
                f0_source: F0Source::MinimumGripForce,
                mean_window_s: 0.0,
                ..ForceSearchParams::new(Method::G3)
            });
            s.state.window = Vec::new();
            s
        };
        let mut s = seeded();
        assert_eq!(tick(&mut s, TaskPhase::Grasp, 0.0, Some(2.0), false), 2.0);
        // The filter refines its belief while the jaws squeeze: f_0 follows.
        assert_eq!(tick(&mut s, TaskPhase::Grasp, 1.0, Some(2.5), false), 2.5);
        assert_eq!(s.f0_n(), Some(2.5));
        // Lifting: f_0 frozen at 2.5 N; a slip steps by G3's δf ∈ [f_0/5, f_0/2].
        let stepped = tick(&mut s, TaskPhase::Lift, 2.5, Some(2.2), true);
        assert_eq!(s.f0_n(), Some(2.5), "frozen by the lift");
        assert!(
            (2.5 + 0.5 - 1e-12..=2.5 + 1.25 + 1e-12).contains(&stepped),
            "{stepped}"
        );
        // The belief is a floor under the search, not a ceiling.
        assert_eq!(
            tick(&mut s, TaskPhase::Lift, 2.5, Some(1.0), false),
            stepped
        );
        assert_eq!(tick(&mut s, TaskPhase::Hold, 2.5, Some(4.0), false), 4.0);
        // No belief (no class named): the paper's f_0 from the released noise
        // (here none seen: f0_default_n).
        let mut s = seeded();
        assert_eq!(tick(&mut s, TaskPhase::Grasp, 0.0, None, false), 0.1);
        // G1 ignores the seed; the unseeded search ignores the belief.
        let mut g1 = ForceSearch::new(ForceSearchParams {
            f0_source: F0Source::MinimumGripForce,
            ..ForceSearchParams::new(Method::G1)
        });
        assert_eq!(tick(&mut g1, TaskPhase::Grasp, 0.0, Some(3.0), false), 1.0);
        let mut plain = ForceSearch::new(ForceSearchParams::new(Method::G3));
        assert_eq!(
            tick(&mut plain, TaskPhase::Grasp, 0.0, Some(3.0), false),
            0.1
        );
        // Seeding makes F̂_min a requirement the pipeline checks (not for G1).
        assert_eq!(seeded().requirements().len(), 2);
        assert_eq!(plain.requirements().len(), 1);
        assert_eq!(g1.requirements().len(), 1);
        // α_s stays the released noise's f_0: with f_0 = 2.5 N seeded, α_d still
        // sizes the step (α_s = f_0 would clamp α_d to [1, 1]).
        let p = ForceSearchParams::default();
        let step = |alpha: f64| p.g3_step_with_floor_n(2.5, 0.1, alpha, 1.0);
        assert!(step(0.8) > step(0.3), "{} {}", step(0.8), step(0.3));
        assert_eq!(p.g3_step_n(2.5, 0.8, 1.0), p.g3_step_n(2.5, 0.3, 1.0));
    }

    #[test]
    fn eq6_raises_the_target_to_the_mean_force_unless_switched_off() {
        let run = |eq6: bool| {
            let mut s = ForceSearch::new(ForceSearchParams {
                mean_replaces_target: eq6,
                ..ForceSearchParams::new(Method::G2)
            });
            // A two-tick window: the mean of the last two readings.
            s.state.window = vec![0.0; 2];
            // At or above f̂_d, so G2's rule takes no step: only eq 6 can move f̂_d.
            slip_tick(&mut s, 0.5);
            slip_tick(&mut s, 0.5)
        };
        assert!((run(true) - 0.5).abs() < 1e-12, "{}", run(true));
        // Off: f̂_d stays f_0 (the default 0.1 N).
        assert!((run(false) - 0.1).abs() < 1e-12, "{}", run(false));
    }

    #[test]
    fn g3_steps_span_the_papers_range() {
        let s = ForceSearchParams::default();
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
