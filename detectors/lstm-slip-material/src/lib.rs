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
//! | parameter | unit | default | source |
//! |---|---|---|---|
//! | `weights` | – | (required) | the trained `.bpk` (its `.json` beside it) |
//! | window l | samples | 32 (in the file) | Table 1: {16, 32, 48} |
//! | stride | samples | 3 (in the file) | Table 1: f = {50, 33.3, 25} Hz from 100 Hz |
//! | latent \|h\| | – | 32 (in the file) | ours (the paper gives none) |
//! | head widths | – | 32, 16 (in the file) | ours |

pub mod files;
pub mod forward;
mod kernels;
pub mod model;
pub mod runtime;
pub mod train;

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ContactEstimator, Estimates, Lifecycle, Provision, Requirement, SlipDetector, SlipEstimate,
    SlipState, StageError, StartContext, TactileFrame, TickContext,
};
use model::MATERIALS;
use runtime::Runtime;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Params {
    weights: String,
}

/// What both plugins hold: the `weights` parameter and, when it is set, the
/// loaded network with its history. Serialises as the parameter alone.
#[derive(Debug, Clone, Default)]
struct Loaded {
    weights: String,
    runtime: Option<Runtime>,
}

impl<'de> Deserialize<'de> for Loaded {
    /// Loads the file when `weights` is set (an error names it); an empty path
    /// deserialises, and the stage then refuses to start.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let p = Params::deserialize(d)?;
        let runtime = if p.weights.is_empty() {
            None
        } else {
            let path = gentlegrip_core::toml_file::resolve_path(&p.weights);
            Some(Runtime::load(&path).map_err(serde::de::Error::custom)?)
        };
        Ok(Loaded {
            weights: p.weights,
            runtime,
        })
    }
}

impl Serialize for Loaded {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Params {
            weights: self.weights.clone(),
        }
        .serialize(s)
    }
}

impl Loaded {
    fn runtime(&mut self) -> Result<&mut Runtime, StageError> {
        self.runtime.as_mut().ok_or(StageError::new(
            gentlegrip_core::ErrorKind::MissingResource,
            "no trained detector loaded (set `weights`)",
        ))
    }
}

impl Lifecycle for Loaded {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let channels = ctx.sensor.pressures_per_finger
            + ctx.sensor.temperatures_per_finger
            + ctx.sensor.electrodes_per_finger;
        self.runtime()?.start(ctx.sensor.fingers, channels)
    }
    fn reset(&mut self) {
        if let Some(r) = &mut self.runtime {
            r.reset();
        }
    }
}

const WEIGHTS_PARAM: &[ParamSpec] = &[ParamSpec::text(
    "weights",
    "",
    "the trained detector (.bpk; its architecture .json beside it)",
)];

/// The contact-event detector (`lstm_slip`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct LstmSlip(Loaded);

impl LstmSlip {
    /// Parameters.
    pub const PARAMS: &'static [ParamSpec] = WEIGHTS_PARAM;
}

impl Lifecycle for LstmSlip {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.0.start(ctx)
    }
    fn reset(&mut self) {
        self.0.reset();
    }
}

#[typetag::serde(name = "lstm_slip")]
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
        let runtime = self.0.runtime()?;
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

/// The material estimator (`lstm_material`).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct LstmMaterial(Loaded);

impl LstmMaterial {
    /// Parameters.
    pub const PARAMS: &'static [ParamSpec] = WEIGHTS_PARAM;
}

impl Lifecycle for LstmMaterial {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        self.0.start(ctx)
    }
    fn reset(&mut self) {
        self.0.reset();
    }
}

#[typetag::serde(name = "lstm_material")]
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
        let runtime = self.0.runtime()?;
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
        MATERIALS.iter().map(|m| format!("material_{m}")).collect()
    }
}

gentlegrip_core::register_plugin!(LstmSlip, kind: Detector, name: "lstm_slip",
    paper: "multi-finger-biotac-force-control (§3.1, Fig 4, eqs 1-3; Table 1: l, f)",
    equation: "h = E(t_seq) (LSTM encoder, trained by eq 2); c^s = argmax softmax(FC(ReLU(FC(ReLU(FC(h))))))",
    summary: "contact event (non-contact / contact / slip) from a BioTac sequence by an LSTM encoder",
    params: LstmSlip::PARAMS);

gentlegrip_core::register_plugin!(LstmMaterial, kind: Estimator, name: "lstm_material",
    paper: "multi-finger-biotac-force-control (§3.1, Fig 4, eq 4)",
    equation: "c^m = softmax(FC(ReLU(FC(ReLU(FC(h)))))), mean over fingers in contact",
    summary: "object material (paper / foam / plastic / metal) from a BioTac sequence",
    params: LstmMaterial::PARAMS);
