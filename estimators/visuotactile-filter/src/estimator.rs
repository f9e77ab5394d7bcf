//! The `visuotactile_filter` estimator: its parameters, the per-class
//! priors it starts from, and the tick.

use gentlegrip_class_priors::{LogNormal, PriorCatalog, Theta};
use gentlegrip_core::read_capped::{CONFIG_FILE_MAX_BYTES, WEIGHTS_FILE_MAX_BYTES};
use gentlegrip_core::{
    BuildContext, ClassName, ContactEstimator, ErrorKind, Estimates, EstimatorParams, Lifecycle,
    ParamsError, Provision, Requirement, StageError, StartContext, TactileFrame, TaskPhase,
    TaxelQuantity, TickContext, Time,
};
use gentlegrip_minimum_force::{HeldObject, Pad};
use gentlegrip_particle_filter::ParticleFilter;
use gentlegrip_visuotactile::file::{Header, header_path, parse_header};
use gentlegrip_visuotactile::preprocess::{against_reference, block_luma};
use gentlegrip_visuotactile::{PROPERTIES, PsiForward, PsiState, Scaling, Trained};
use rand::RngExt;
use rand_distr::StandardNormal;
use std::path::Path;
use std::sync::Arc;

gentlegrip_core::params! {
    /// Parameters of [`VisuotactileFilter`] (`visuotactile_filter`), paper 003 eqs 3–4 (choices ours).
    pub struct VisuotactileFilterParams {
        /// ψ's weights (`gentlegrip train firm-grasp`), the `.json` header beside them.
        pub weights: String = String::new() => text(""),
        /// A built-in prior catalog (`produce`), used when `catalog_file` is empty.
        pub catalog: String = "produce".to_string() => text("produce"),
        /// A prior catalog file; overrides `catalog`.
        pub catalog_file: String = String::new() => text(""),
        /// Particles N.
        pub particles: usize = 256 => int("1", 1, 100_000),
        /// β: the share of ψ's score added at each of its steps.
        pub temper: f64 = 0.02 => float("1", 1e-6, 1.0),
        /// Resample when the effective sample size falls below this share of N.
        pub resample_below: f64 = 0.5 => float("1", 0.0, 1.0),
        /// σ of the multiplicative rejuvenation step of every property.
        pub jitter: f64 = 0.02 => float("1", 0.0, 1.0),
        /// The weighted quantile of the particles' least holding forces written as F_min.
        pub force_quantile: f64 = 0.9 => float("1", 0.0, 1.0),
        /// Elastic modulus of the pad.
        pub pad_modulus_pa: f64 = 1.0e6 => float("Pa", 1e3, 1e12),
        /// Poisson ratio of the pad.
        pub pad_poisson_ratio: f64 = 0.48 => float("1", 0.0, 0.4999),
        /// Radius of curvature of the pad.
        pub pad_radius_m: f64 = 0.02 => float("m", 1e-4, 1e6),
        /// Pads sharing the load (eq 1 per jaw).
        pub jaws: usize = 2 => int("1", 1, 8),
    }
}

/// One class's prior as the filter uses it.
#[derive(Debug, Clone)]
struct ClassEntry {
    name: ClassName,
    priors: [LogNormal; PROPERTIES],
    medians: [f64; PROPERTIES],
    /// Where rejuvenation may move each property: the prior's ±4 σ band in
    /// log space (`None`: the prior fixes it).
    bands: [Option<(f64, f64)>; PROPERTIES],
    radius_m: f64,
    poisson_ratio: f64,
}

/// Buffers made at start.
#[derive(Debug, Clone)]
struct Live {
    state: PsiState,
    grey: Vec<f32>,
    references: Vec<Vec<f32>>,
    reference_set: Vec<bool>,
    load_sums: Vec<f64>,
    embedding: Vec<f32>,
    /// Eq 5's least force of each particle, N (∞: cannot be held).
    forces: Vec<f64>,
    /// Loop ticks summed into `load_sums` since ψ's last step.
    ticks: usize,
    /// Time since ψ's last step.
    since_step: Time,
    frame_size: (usize, usize),
}

/// What the filter last concluded.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Belief {
    theta: [f64; PROPERTIES],
    min_force_n: f64,
    min_force_sd_n: f64,
}

/// The estimator (`visuotactile_filter`).
pub struct VisuotactileFilter {
    params: VisuotactileFilterParams,
    psi: Arc<(PsiForward, Scaling)>,
    classes: Vec<ClassEntry>,
    filter: ParticleFilter<PROPERTIES>,
    live: Option<Live>,
    class: Option<usize>,
    last_image: Option<u64>,
    belief: Option<Belief>,
}

const NO_WEIGHTS: &str = "`weights` names no file: train ψ with `gentlegrip train firm-grasp`";

#[typetag::serde(name = "visuotactile_filter")]
impl EstimatorParams for VisuotactileFilterParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        if self.weights.is_empty() {
            return Err(ParamsError::Invalid(NO_WEIGHTS.into()));
        }
        let header_written = header_path(Path::new(&self.weights));
        let header: Arc<Header> = ctx.load(
            &header_written.to_string_lossy(),
            CONFIG_FILE_MAX_BYTES,
            parse_header,
        )?;
        if header.architecture.jaws != self.jaws {
            return Err(ParamsError::Invalid(format!(
                "ψ was trained for {} jaws, the filter has `jaws = {}`",
                header.architecture.jaws, self.jaws
            )));
        }
        let name = ctx.resolve(&self.weights)?.to_string();
        let psi: Arc<(PsiForward, Scaling)> =
            ctx.load(&self.weights, WEIGHTS_FILE_MAX_BYTES, |bytes| {
                let t = Trained::from_bytes(&header, bytes.to_vec(), &name)
                    .map_err(|e| e.to_string())?;
                let f = PsiForward::of(&t.psi, &t.architecture).map_err(|e| e.to_string())?;
                Ok((f, t.scaling))
            })?;
        let catalog = PriorCatalog::for_stage(&self.catalog, &self.catalog_file, ctx)?;
        let classes = catalog
            .classes
            .iter()
            .map(|c| {
                let priors = c.theta_priors();
                Ok(ClassEntry {
                    name: ClassName::new(&c.name).ok_or_else(|| {
                        ParamsError::Invalid(format!("class name `{}` is too long", c.name))
                    })?,
                    medians: priors.map(|d| d.median()),
                    bands: std::array::from_fn(|k| band(&priors[k], k)),
                    priors,
                    radius_m: c.radius_m.mean,
                    poisson_ratio: c.poisson_ratio,
                })
            })
            .collect::<Result<Vec<_>, ParamsError>>()?;
        let filter = ParticleFilter::new(vec![[1.0; PROPERTIES]; self.particles], 0x5EED_F11E)
            .map_err(|e| ParamsError::Invalid(e.to_string()))?;
        Ok(Box::new(VisuotactileFilter {
            params: self.clone(),
            psi,
            classes,
            filter,
            live: None,
            class: None,
            last_image: None,
            belief: None,
        }))
    }
}

impl Lifecycle for VisuotactileFilter {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let (fwd, _) = &*self.psi;
        let a = fwd.architecture();
        let (w, h) = (a.image_width * a.downsample, a.image_height * a.downsample);
        let fits = ctx.sensor.fingers >= a.jaws
            && ctx
                .sensor
                .image
                .is_some_and(|i| i.width == w && i.height == h && i.channels == 3);
        if !fits {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "the sensor's images do not fit ψ (RGB, its input size times its downsampling, one per jaw)",
            ));
        }
        if ctx.control_period.as_nanos() == 0 {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "a control period of zero",
            ));
        }
        let px = a.image_pixels();
        self.live = Some(Live {
            state: fwd.state(),
            grey: vec![0.0; px],
            references: vec![vec![0.0; px]; a.jaws],
            reference_set: vec![false; a.jaws],
            load_sums: vec![0.0; a.jaws],
            embedding: vec![0.0; a.contrast],
            forces: vec![0.0; self.filter.len()],
            ticks: 0,
            since_step: Time::ZERO,
            frame_size: (w, h),
        });
        Ok(())
    }

    fn reset(&mut self) {
        self.class = None;
        self.belief = None;
    }
}

/// A rejuvenation or prior draw stays within ±4 σ of ln θ, as instances do.
const DRAW_Z_LIMIT: f64 = 4.0;

/// τ is moved in log space after this shift, Pa, so a zero τ can move.
const TAU_SHIFT_PA: f64 = 10.0;

fn shift(k: usize) -> f64 {
    if k == 3 { TAU_SHIFT_PA } else { 0.0 }
}

/// The band of ln(θₖ + shift) rejuvenation stays in: the prior's ±4 σ
/// (`None` for a property the prior fixes).
fn band(d: &LogNormal, k: usize) -> Option<(f64, f64)> {
    (d.sigma_ln() > 0.0).then(|| {
        let (lo, hi) = (d.at_z(-DRAW_Z_LIMIT), d.at_z(DRAW_Z_LIMIT));
        ((lo + shift(k)).ln(), (hi + shift(k)).ln())
    })
}

/// θₖ moved by a factor e^(σz) (after the shift), kept in its band.
fn jittered(
    x: f64,
    k: usize,
    band: &Option<(f64, f64)>,
    sigma: f64,
    rng: &mut impl rand::Rng,
) -> f64 {
    let Some((lo, hi)) = *band else {
        return x;
    };
    let z: f64 = rng.sample(StandardNormal);
    let ln = ((x + shift(k)).ln() + sigma * z).clamp(lo, hi);
    (ln.exp() - shift(k)).max(0.0)
}

impl VisuotactileFilter {
    fn lookup(&self, name: ClassName) -> Option<usize> {
        self.classes.iter().position(|c| c.name == name)
    }

    /// A new object: particles from its class prior, ψ from rest, the gel's
    /// next frames as the references.
    fn begin(&mut self, class: usize) {
        let priors = self.classes[class].priors;
        self.filter.reset(|p, rng| {
            for (x, d) in p.iter_mut().zip(&priors) {
                *x = d.sample_within(rng, DRAW_Z_LIMIT);
            }
        });
        if let Some(live) = &mut self.live {
            live.state.reset();
            live.reference_set.fill(false);
            live.load_sums.fill(0.0);
            live.ticks = 0;
            live.since_step = Time::ZERO;
        }
        self.class = Some(class);
        self.last_image = None;
        self.belief = None;
    }
}

fn filter_error(e: gentlegrip_particle_filter::FilterError) -> StageError {
    let message = match e {
        gentlegrip_particle_filter::FilterError::Degenerate => "every particle lost its weight",
        _ => "the particle filter refused an update",
    };
    StageError::new(ErrorKind::InvalidData, message)
}

impl ContactEstimator for VisuotactileFilter {
    fn requirements(&self) -> Vec<Requirement> {
        vec![
            Requirement::Image,
            Requirement::Taxels {
                quantity: Some(TaxelQuantity::ForceN),
                min_per_finger: 1,
            },
        ]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![
            Provision::Friction,
            Provision::Weight,
            Provision::MaterialProperties,
            Provision::MinimumGripForce,
        ]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        if self.live.is_none() {
            return Err(StageError::new(
                ErrorKind::NotStarted,
                "estimator not started",
            ));
        }
        let Some(name) = ctx.task.object_class else {
            return Ok(());
        };
        let Some(class) = self.lookup(name) else {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "the object's class is not in the prior catalog",
            ));
        };
        if self.class != Some(class) {
            self.begin(class);
        }
        // ψ runs from the first tick the class is known, before contact too,
        // as it ran over its training grasps (from the approach on); the
        // filter weighs its scores only while the task grips.
        self.observe(ctx, frame, class)?;
        if let Some(b) = self.belief {
            let e = &mut estimates.belief;
            Theta::from_array(b.theta).write_to(&Theta::from_array([0.0; PROPERTIES]), e, ctx.now);
            e.min_grip_force_n
                .set(b.min_force_n, b.min_force_sd_n, ctx.now);
        }
        Ok(())
    }
}

impl VisuotactileFilter {
    /// Encode new images, sum the loads, and at each ψ step update the filter.
    fn observe(
        &mut self,
        ctx: &TickContext<'_>,
        frame: &TactileFrame,
        class: usize,
    ) -> Result<(), StageError> {
        let Some(live) = self.live.as_mut() else {
            return Ok(());
        };
        let (fwd, scaling) = &*self.psi;
        let a = *fwd.architecture();
        let bad_image = |_| StageError::new(ErrorKind::InvalidData, "image size differs from ψ's");
        if self.last_image != Some(frame.image_sequence) {
            self.last_image = Some(frame.image_sequence);
            for j in 0..a.jaws {
                let (w, h) = live.frame_size;
                block_luma(&a, frame.image_of(j), w, h, &mut live.grey).map_err(bad_image)?;
                if !live.reference_set[j] {
                    live.references[j].copy_from_slice(&live.grey);
                    live.reference_set[j] = true;
                }
                against_reference(&mut live.grey, &live.references[j]).map_err(bad_image)?;
                fwd.encode(j, &live.grey, &mut live.state)
                    .map_err(bad_image)?;
            }
        }
        for (j, sum) in live.load_sums.iter_mut().enumerate() {
            *sum += frame.taxels_of(j).first().map_or(0.0, |f| f.z);
        }
        live.ticks += 1;
        live.since_step += ctx.period;
        // ψ steps once its step has passed (to within half a loop period), on
        // the mean load of the ticks since and the real time span: at 250 Hz
        // every fifth tick, 20 ms; at rates that do not divide 20 ms, the
        // nearest whole number of ticks.
        let step = Time::from_millis(a.step_ms as u64);
        if live.since_step.as_nanos() + ctx.period.as_nanos() / 2 < step.as_nanos() {
            return Ok(());
        }
        let k = live.ticks as f64;
        for (j, sum) in live.load_sums.iter_mut().enumerate() {
            fwd.set_load(j, *sum / k, &mut live.state);
            *sum = 0.0;
        }
        let dt_s = live.since_step.as_secs_f64() as f32;
        live.ticks = 0;
        live.since_step = Time::ZERO;
        if !fwd.step(dt_s, &mut live.state) {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "a non-finite load or image",
            ));
        }
        if !matches!(
            ctx.task.phase,
            TaskPhase::Grasp | TaskPhase::Lift | TaskPhase::Hold
        ) {
            return Ok(());
        }
        fwd.prepare_scores(&mut live.state);
        let gripping = ctx.task.phase == TaskPhase::Grasp;
        let entry = &self.classes[class];
        let medians = entry.medians;
        let bands = entry.bands;
        let sigma = self.params.jitter;
        let (state, embedding) = (&mut live.state, &mut live.embedding);
        self.filter
            .step(
                |theta| {
                    let mut t = *theta;
                    if gripping {
                        t[1..].copy_from_slice(&medians[1..]);
                    }
                    fwd.embed_theta(&scaling.standardise(&t), state, embedding);
                    f64::from(fwd.score(state, embedding))
                },
                self.params.temper,
                self.params.resample_below,
                |p, rng| {
                    for (k, x) in p.iter_mut().enumerate() {
                        *x = jittered(*x, k, &bands[k], sigma, rng);
                    }
                },
            )
            .map_err(filter_error)?;
        let theta = std::array::from_fn(|k| self.filter.mean(|p| p[k]));
        // Eq 5 once per particle for the quantile and the spread.
        let entry = &self.classes[class];
        for (f, p) in live.forces.iter_mut().zip(self.filter.particles()) {
            *f = force_of(&self.params, entry, p);
        }
        let min_force_n = self
            .filter
            .quantile_of(&live.forces, self.params.force_quantile);
        // Spread over the particles that can be held at all; if some cannot,
        // the spread is unbounded.
        let holdable_forces = || {
            live.forces
                .iter()
                .enumerate()
                .filter(|(_, f)| f.is_finite())
                .map(|(i, f)| (self.filter.weight(i), *f))
        };
        let holdable: f64 = holdable_forces().map(|(w, _)| w).sum();
        let denominator = holdable.max(f64::MIN_POSITIVE);
        let mean = holdable_forces().map(|(w, f)| w * f).sum::<f64>() / denominator;
        let var = holdable_forces()
            .map(|(w, f)| w * (f - mean).powi(2))
            .sum::<f64>()
            / denominator;
        self.belief = Some(Belief {
            theta,
            min_force_n,
            min_force_sd_n: if holdable < 1.0 - 1e-12 {
                f64::INFINITY
            } else {
                var.sqrt()
            },
        });
        Ok(())
    }
}

/// The least holding force of `theta` for `class` against `p`'s pad, N (∞ if none holds).
fn force_of(p: &VisuotactileFilterParams, class: &ClassEntry, theta: &[f64; PROPERTIES]) -> f64 {
    let pad = Pad {
        modulus_pa: p.pad_modulus_pa,
        poisson_ratio: p.pad_poisson_ratio,
        radius_m: p.pad_radius_m,
    };
    let object = HeldObject {
        modulus_pa: theta[0],
        poisson_ratio: class.poisson_ratio,
        radius_m: class.radius_m,
        friction: theta[2],
        shear_strength_pa: theta[3],
        mass_kg: theta[1],
    };
    pad.minimum_force_n(&object, u32::try_from(p.jaws).unwrap_or(u32::MAX))
        .unwrap_or(f64::INFINITY)
}

gentlegrip_core::register_plugin!(VisuotactileFilterParams, kind: Estimator, name: "visuotactile_filter",
    paper: "how-firm-should-a-grasp-be (eqs 3–4: a particle filter over θ = (E, m, μ, τ) weighted by the visuotactile model ψ)",
    equation: "wⱼ ← wⱼ exp(β s(h, θⱼ)); F_min = weighted q-quantile of f(θⱼ) (eq 5)",
    summary: "E, m, μ, τ and the least holding force from GelSight images and load cells, by ψ and a particle filter",
    params: VisuotactileFilterParams::PARAMS);
