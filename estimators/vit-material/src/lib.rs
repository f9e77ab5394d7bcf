//! # gentlegrip-vit-material
//!
//! The object classifier of *slip-aware-handling-gelsight-vit* (paper 002,
//! §4) in the control loop, as the estimator `vit_material`: the trained
//! vision transformer (`gentlegrip train vit-material`; shifted-patch
//! tokens, locality self-attention, 224 × 224 input, patch 32, width 128,
//! depth 6, 16 heads — see `gentlegrip-vit`) reads one finger's GelSight
//! frame and scores the object's classes (`hard`, `deformable`).
//!
//! - **Input.** The sensor's RGB frame of finger `finger`, resized so its
//!   shorter side is 224 px and centre-cropped (§4.2.2; a 320 × 240 GelSight
//!   Mini frame keeps its middle 298.7 → 224 columns), values 0–1.
//! - **Output.** [`gentlegrip_core::ObjectBelief::class_probabilities`]: the
//!   softmax of the logits, in the order of the model's labels (declared at
//!   build time, [`gentlegrip_core::ContactEstimator::class_labels`]); the
//!   top probability is the paper's confidence C, which the
//!   `confidence_force` target reads (§4.4).
//! - **When.** Only on a new frame while the finger is in contact (an
//!   earlier estimator's contact flag): a frame of the gel untouched says
//!   nothing of the object. The probabilities then persist until the next
//!   classified frame or a reset.
//! - **Real time.** The forward allocates nothing and equals burn's
//!   (`VitForward`); it costs about 12 ms a frame on one core at the paper's
//!   size (MLP width 2048; `cargo bench -p gentlegrip-benches --bench vit`),
//!   so at 25 fps it takes a third of a core. `every_nth_frame` thins the work
//!   for a loop that cannot afford it. The result is in the same tick as
//!   its frame: not a tick late.
//!
//! Parameters, with units and defaults: [`VitMaterialParams`].

use gentlegrip_core::read_capped::{CONFIG_FILE_MAX_BYTES, WEIGHTS_FILE_MAX_BYTES};
use gentlegrip_core::{
    BuildContext, ContactEstimator, ErrorKind, Estimates, EstimatorParams, Lifecycle, ParamsError,
    Provision, Requirement, StageError, StartContext, TactileFrame, TickContext,
};
use gentlegrip_vit::file::{Header, from_bytes, header_path, parse_header};
use gentlegrip_vit::image::FrameResizer;
use gentlegrip_vit::{VitForward, softmax};
use std::path::Path;
use std::sync::Arc;

gentlegrip_core::params! {
    /// Parameters of [`VitMaterial`] (`vit_material`).
    pub struct VitMaterialParams {
        /// The trained ViT's weights (`gentlegrip train vit-material`; its
        /// `.json` header beside it), relative to the pipeline file.
        pub weights: String = "models/vit-material.bpk".to_string() => text("models/vit-material.bpk"),
        /// The finger whose frames are classified.
        pub finger: usize = 0 => int("1", 0, 15),
        /// Classify every n-th new frame in contact (1: every frame).
        pub every_nth_frame: usize = 1 => int("1", 1, 1000),
    }
}

/// The estimator: parameters, the forward and its buffers.
#[derive(Debug, Clone)]
pub struct VitMaterial {
    params: VitMaterialParams,
    header: Header,
    forward: VitForward,
    resizer: Option<FrameResizer>,
    input: Vec<f32>,
    logits: Vec<f32>,
    last_sequence: Option<u64>,
    frames_in_contact: usize,
}

#[typetag::serde(name = "vit_material")]
impl EstimatorParams for VitMaterialParams {
    fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn ContactEstimator>, ParamsError> {
        self.check_ranges()?;
        if self.weights.is_empty() {
            return Err(ParamsError::Invalid(
                "`weights` names no file: train one with `gentlegrip train vit-material`".into(),
            ));
        }
        let header_written = header_path(Path::new(&self.weights));
        let header = ctx.load(
            &header_written.to_string_lossy(),
            CONFIG_FILE_MAX_BYTES,
            parse_header,
        )?;
        if header.architecture.channels != 3 {
            return Err(ParamsError::Invalid(format!(
                "the model takes {} channels; GelSight frames are RGB",
                header.architecture.channels
            )));
        }
        let name = ctx.resolve(&self.weights)?.to_string();
        let forward: Arc<VitForward> =
            ctx.load(&self.weights, WEIGHTS_FILE_MAX_BYTES, |bytes| {
                from_bytes(&header, bytes.to_vec(), &name)
                    .map(|vit| VitForward::of(&vit))
                    .map_err(|e| e.to_string())
            })?;
        let classes = header.labels.len();
        let side = header.architecture.image_size;
        Ok(Box::new(VitMaterial {
            params: self.clone(),
            header: (*header).clone(),
            forward: (*forward).clone(),
            resizer: None,
            input: vec![0.0; 3 * side * side],
            logits: vec![0.0; classes],
            last_sequence: None,
            frames_in_contact: 0,
        }))
    }
}

impl Lifecycle for VitMaterial {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let invalid = |why: &'static str| StageError::new(ErrorKind::OutOfRange, why);
        if self.params.finger >= ctx.sensor.fingers {
            return Err(invalid("`finger` is not a finger of the sensor"));
        }
        let Some(image) = ctx.sensor.image.filter(|i| i.channels == 3) else {
            return Err(invalid("the sensor delivers no RGB image"));
        };
        let side = self.header.architecture.image_size;
        self.resizer = Some(
            FrameResizer::new(image.width, image.height, side)
                .map_err(|_| invalid("the sensor's image cannot be resized to the ViT's input"))?,
        );
        self.reset();
        Ok(())
    }

    fn reset(&mut self) {
        self.last_sequence = None;
        self.frames_in_contact = 0;
    }
}

impl VitMaterial {
    /// The class labels, in the probabilities' order.
    pub fn labels(&self) -> &[String] {
        &self.header.labels
    }
}

impl ContactEstimator for VitMaterial {
    fn requirements(&self) -> Vec<Requirement> {
        vec![
            Requirement::Image,
            Requirement::Estimate(Provision::ContactForce),
        ]
    }

    fn provides(&self) -> Vec<Provision> {
        vec![Provision::ObjectClass]
    }

    fn class_labels(&self) -> Vec<String> {
        self.header.labels.clone()
    }

    fn process(
        &mut self,
        _ctx: &TickContext<'_>,
        frame: &TactileFrame,
        estimates: &mut Estimates,
    ) -> Result<(), StageError> {
        let finger = self.params.finger;
        if self.last_sequence == Some(frame.image_sequence) {
            return Ok(());
        }
        self.last_sequence = Some(frame.image_sequence);
        let touching = estimates
            .contacts
            .get(finger)
            .is_some_and(|c| c.valid && c.in_contact);
        if !touching {
            return Ok(());
        }
        self.frames_in_contact += 1;
        if !(self.frames_in_contact - 1).is_multiple_of(self.params.every_nth_frame) {
            return Ok(());
        }
        let Some(resizer) = &self.resizer else {
            return Err(StageError::new(ErrorKind::NotStarted, "not started"));
        };
        let bad = |_: gentlegrip_vit::VitError| {
            StageError::new(
                ErrorKind::InvalidData,
                "the frame does not fit the ViT's input",
            )
        };
        resizer
            .resize(frame.image_of(finger), &mut self.input)
            .map_err(bad)?;
        self.forward
            .forward(&self.input, &mut self.logits)
            .map_err(bad)?;
        if !self.logits.iter().all(|l| l.is_finite()) {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "the ViT's logits are not finite",
            ));
        }
        let probabilities = &mut estimates.belief.class_probabilities;
        if probabilities.len() != self.logits.len() {
            // Another estimator declared the belief's classes first: writing
            // ours there would mislabel them.
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "the object belief's classes are not the ViT's labels",
            ));
        }
        softmax(&self.logits, probabilities);
        Ok(())
    }
}

gentlegrip_core::register_plugin!(VitMaterialParams, kind: Estimator, name: "vit_material",
    paper: "slip-aware-handling-gelsight-vit (§4: ViT with shifted-patch tokens and locality self-attention)",
    equation: "p = softmax(ViT(crop₂₂₄(frame))), C = max p",
    summary: "hard / deformable probabilities of the object from one finger's GelSight frame",
    params: VitMaterialParams::PARAMS);
