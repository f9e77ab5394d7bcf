//! # gentlegrip-lstm-slip-material
//!
//! The online detection module of *multi-finger-biotac-force-control* (paper 004,
//! §3.1, Fig 4, eqs 1–4): an LSTM encoder–decoder learns a latent h of a tactile
//! sequence t_seq (l samples × 23 BioTac features: Pdc, Pac, Tdc, Tac, E1…E19, taken
//! every `stride` samples, i.e. at f = 100 Hz / stride) by reconstruction (eq 2,
//! no labels); two heads of three fully connected layers classify h into the
//! contact event (non-contact / contact / slip, eq 3) and the material (paper /
//! foam / plastic / metal, eq 4).
//!
//! Two plugins share one trained file (`gentlegrip train biotac-detector` writes
//! `<name>.bpk` and `<name>.json`):
//! - `lstm_slip` (slip detector): per finger the contact event of its latest
//!   window — `NoContact`, `Stable` or `Slipping` — with P(slip) as the metric and
//!   the winning probability as the confidence;
//! - `lstm_material` (estimator): the material probabilities, averaged over the
//!   fingers in contact, into the object belief (`material_paper` …).
//!
//! Both run the network in the tick without allocating ([`forward::Inference`],
//! equal to burn's forward on fixtures), on AVX2 + FMA where the CPU has them
//! ([`forward::Kernel`], chosen at run time); see the benchmark `lstm_window`
//! (one 23 → 32 window: 10 µs).
//!
//! Parameters, with units and defaults: [`LstmParams`] (both plugins take the
//! trained file). The sizes live in the file's architecture ([`model::Architecture`]):
//! the window l and the stride (Table 1: l ∈ {16, 32, 48}, f ∈ {50, 33.3, 25} Hz
//! from 100 Hz) and, ours since the paper gives none, the latent |h| = 32 and the
//! head widths 32, 16.
//!
//! The file is read and parsed once per process, when the first stage naming it
//! is built (through the build context's shared cache), into plain weight arrays
//! ([`forward::Weights`]) that every stage built from it shares read-only; each
//! stage keeps only its own history and buffers ([`runtime::Runtime`]).

pub mod files;
pub mod forward;
pub mod model;
pub mod runtime;
pub mod train;

use forward::Weights;
use gentlegrip_core::read_capped::{CONFIG_FILE_MAX_BYTES, WEIGHTS_FILE_MAX_BYTES};
use gentlegrip_core::{
    BuildContext, ContactEstimator, DetectorParams, Estimates, EstimatorParams, Lifecycle,
    ParamsError, Provision, Requirement, SlipDetector, SlipEstimate, SlipState, StageError,
    StartContext, TactileFrame, TickContext,
};
use gentlegrip_materials::Material;
use model::MATERIALS;
use runtime::Runtime;
use std::path::Path;
use std::sync::Arc;

gentlegrip_core::params! {
    /// Parameters of both [`LstmSlip`] (`lstm_slip`) and [`LstmMaterial`]
    /// (`lstm_material`), paper 004 §3.1.
    pub struct LstmParams {
        /// The trained detector (`.bpk`, its architecture `.json` beside it),
        /// relative to the pipeline file. Required.
        pub weights: String = String::new() => text(""),
    }
}

/// What an empty `weights` says, at build time.
const NO_WEIGHTS: &str = "no trained detector loaded (set `weights` to the trained .bpk)";

impl LstmParams {
    /// The weights `weights` names, with the architecture beside them: read and
    /// parsed once per process through `ctx`'s shared cache, so every stage built
    /// from the same file shares one copy.
    pub fn load(&self, ctx: &BuildContext<'_>) -> Result<Arc<Weights>, ParamsError> {
        if self.weights.is_empty() {
            return Err(ParamsError::Invalid(NO_WEIGHTS.into()));
        }
        let arch_written = files::architecture_path(Path::new(&self.weights));
        let arch_written = arch_written.to_string_lossy();
        let arch = ctx.load(
            &arch_written,
            CONFIG_FILE_MAX_BYTES,
            files::parse_architecture,
        )?;
        let name = ctx.resolve(&self.weights)?.to_string();
        let weights = ctx.load(&self.weights, WEIGHTS_FILE_MAX_BYTES, |bytes| {
            files::parse_weights(&arch, bytes, &name)
                .map_err(|e| without_file(e.to_string(), &name))
        })?;
        // The cache keys each file by its own modification time: an architecture
        // rewritten alone must not pair with weights parsed for the old one.
        if weights.architecture() != &*arch {
            return Err(ParamsError::InvalidFile {
                path: ctx.resolve(&arch_written)?.to_string(),
                why: format!(
                    "changed since `{name}` was loaded; write both files again or restart"
                ),
            });
        }
        Ok(weights)
    }
}

/// `message` without its leading `file: `, which the [`ParamsError`] adds itself.
fn without_file(message: String, file: &str) -> String {
    match message
        .strip_prefix(file)
        .and_then(|m| m.strip_prefix(": "))
    {
        Some(rest) => rest.to_string(),
        None => message,
    }
}

/// Size a runner for the sensor it starts with: pressures, temperatures and
/// electrodes per finger are the network's input features.
fn start_runtime(runtime: &mut Runtime, ctx: &StartContext<'_>) -> Result<(), StageError> {
    let channels = ctx.sensor.pressures_per_finger
        + ctx.sensor.temperatures_per_finger
        + ctx.sensor.electrodes_per_finger;
    runtime.start(ctx.sensor.fingers, channels)
}

/// The contact-event detector (`lstm_slip`): shared weights and its own history.
#[derive(Debug, Clone)]
pub struct LstmSlip {
    runtime: Runtime,
}

impl LstmSlip {
    /// A detector running `weights` (what `build` makes).
    pub fn new(weights: Arc<Weights>) -> Self {
        LstmSlip {
            runtime: Runtime::new(weights),
        }
    }
}

#[typetag::serde(name = "lstm_slip")]
impl DetectorParams for LstmParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn SlipDetector>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(LstmSlip::new(self.load(ctx)?)))
    }
}

impl Lifecycle for LstmSlip {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        start_runtime(&mut self.runtime, ctx)
    }
    fn reset(&mut self) {
        self.runtime.reset();
    }
}

impl SlipDetector for LstmSlip {
    fn requirements(&self) -> Vec<Requirement> {
        vec![Requirement::Electrodes(1)]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        frame: &TactileFrame,
        _estimates: &Estimates,
        slip: &mut [SlipEstimate],
    ) -> Result<(), StageError> {
        let runtime = &mut self.runtime;
        if ctx.frame_fresh {
            runtime.push(frame);
        }
        for (i, s) in slip.iter_mut().enumerate() {
            *s = match runtime.classify(i) {
                None => SlipEstimate::default(),
                Some(c) => {
                    let [none, contact, slipping] = c.events;
                    let (state, p) = if slipping >= contact && slipping >= none {
                        (SlipState::Slipping, slipping)
                    } else if contact >= none {
                        (SlipState::Stable, contact)
                    } else {
                        (SlipState::NoContact, none)
                    };
                    SlipEstimate {
                        state,
                        metric: f64::from(slipping),
                        severity: f64::from(slipping),
                        confidence: f64::from(p),
                    }
                }
            };
        }
        Ok(())
    }
}

/// The material estimator (`lstm_material`): shared weights and its own history.
#[derive(Debug, Clone)]
pub struct LstmMaterial {
    runtime: Runtime,
}

impl LstmMaterial {
    /// An estimator running `weights` (what `build` makes).
    pub fn new(weights: Arc<Weights>) -> Self {
        LstmMaterial {
            runtime: Runtime::new(weights),
        }
    }
}

#[typetag::serde(name = "lstm_material")]
impl EstimatorParams for LstmParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        Ok(Box::new(LstmMaterial::new(self.load(ctx)?)))
    }
}

impl Lifecycle for LstmMaterial {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        start_runtime(&mut self.runtime, ctx)
    }
    fn reset(&mut self) {
        self.runtime.reset();
    }
}

impl ContactEstimator for LstmMaterial {
    fn requirements(&self) -> Vec<Requirement> {
        vec![
            Requirement::Electrodes(1),
            Requirement::Estimate(Provision::ContactForce),
        ]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![Provision::ObjectClass]
    }

    fn process(
        &mut self,
        ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        let runtime = &mut self.runtime;
        if ctx.frame_fresh {
            runtime.push(frame);
        }
        let mut sum = [0.0f64; MATERIALS.len()];
        let mut n = 0.0;
        for i in 0..estimates.contacts.len() {
            if !(estimates.contacts[i].valid && estimates.contacts[i].in_contact) {
                continue;
            }
            if let Some(c) = runtime.classify(i) {
                for (s, p) in sum.iter_mut().zip(c.materials) {
                    *s += f64::from(p);
                }
                n += 1.0;
            }
        }
        let probs = &mut estimates.belief.class_probabilities;
        if n > 0.0 && probs.len() == MATERIALS.len() {
            for (p, s) in probs.iter_mut().zip(sum) {
                *p = s / n;
            }
        }
        Ok(())
    }

    fn class_labels(&self) -> Vec<String> {
        Material::ALL.iter().map(|m| m.label()).collect()
    }
}

gentlegrip_core::register_plugin!(LstmParams, kind: Detector, name: "lstm_slip",
    paper: "multi-finger-biotac-force-control (§3.1, Fig 4, eqs 1-3; Table 1: l, f)",
    equation: "h = E(t_seq) (LSTM encoder, trained by eq 2); c^s = argmax softmax(FC(ReLU(FC(ReLU(FC(h))))))",
    summary: "contact event (non-contact / contact / slip) from a BioTac sequence by an LSTM encoder",
    params: LstmParams::PARAMS);

gentlegrip_core::register_plugin!(LstmParams, kind: Estimator, name: "lstm_material",
    paper: "multi-finger-biotac-force-control (§3.1, Fig 4, eq 4)",
    equation: "c^m = softmax(FC(ReLU(FC(ReLU(FC(h)))))), mean over fingers in contact",
    summary: "object material (paper / foam / plastic / metal) from a BioTac sequence",
    params: LstmParams::PARAMS);

#[cfg(test)]
mod tests {
    use super::*;
    use gentlegrip_core::{Assets, FileBase};
    use model::{Architecture, DetectorNet};

    /// A folder with a small trained-file pair `det.bpk` / `det.json`.
    fn trained_files(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("gg-lstm-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let arch = Architecture::new(23, 4, 2);
        let net = DetectorNet::new(&arch, &gentlegrip_burn::device());
        files::save(&arch, net, &dir.join("det.bpk")).unwrap();
        dir
    }

    #[test]
    fn stages_built_from_one_file_share_one_loaded_model() {
        let dir = trained_files("shared");
        let base = FileBase::Dir(dir.clone());
        let assets = Assets::new();
        let ctx = BuildContext {
            assets: &assets,
            ..BuildContext::new(&base)
        };
        let params = LstmParams {
            weights: "det.bpk".into(),
        };
        let a = params.load(&ctx).unwrap();
        let b = params.clone().load(&ctx).unwrap();
        assert!(Arc::ptr_eq(&a, &b), "two builds share the weights");
        let slip = DetectorParams::build(&params, &ctx).unwrap();
        let material = EstimatorParams::build(&params, &ctx).unwrap();
        assert_eq!(material.class_labels()[3], "material_metal");
        drop((slip, material));
        assert_eq!(
            assets.len(),
            2,
            "the weights and the architecture, each read once"
        );
        assert_eq!(Arc::strong_count(&a), 3, "held by a, b and the cache");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_or_unset_weights_file_is_a_params_error_naming_it() {
        let dir = trained_files("missing");
        let base = FileBase::Dir(dir.clone());
        let assets = Assets::new();
        let ctx = BuildContext {
            assets: &assets,
            ..BuildContext::new(&base)
        };
        // The architecture beside it exists; the weights do not.
        std::fs::copy(dir.join("det.json"), dir.join("gone.json")).unwrap();
        let gone = LstmParams {
            weights: "gone.bpk".into(),
        };
        let e = DetectorParams::build(&gone, &ctx).err().unwrap();
        let path = dir.join("gone.bpk").display().to_string();
        assert!(
            matches!(&e, ParamsError::Read { path: p, .. } if *p == path),
            "{e}"
        );
        assert!(e.to_string().contains(&path), "{e}");
        // Neither file: the architecture, read first, is named.
        let none = LstmParams {
            weights: "none.bpk".into(),
        };
        let e = EstimatorParams::build(&none, &ctx)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("none.json"), "{e}");
        let e = DetectorParams::build(&LstmParams::default(), &ctx)
            .err()
            .unwrap();
        assert!(e.to_string().contains("no trained detector loaded"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_corrupt_weights_file_names_it_once() {
        let dir = trained_files("corrupt");
        std::fs::write(dir.join("det.bpk"), b"not a record").unwrap();
        let base = FileBase::Dir(dir.clone());
        let assets = Assets::new();
        let ctx = BuildContext {
            assets: &assets,
            ..BuildContext::new(&base)
        };
        let params = LstmParams {
            weights: "det.bpk".into(),
        };
        let e = params.load(&ctx).unwrap_err().to_string();
        let path = dir.join("det.bpk").display().to_string();
        assert!(e.contains("not a readable weight file"), "{e}");
        assert_eq!(e.matches(&path).count(), 1, "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
