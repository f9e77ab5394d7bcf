//! ψ without burn, for the control loop: weights copied once out of a trained
//! [`Psi`], every buffer made once ([`PsiForward::state`]); encoding an image,
//! a cell step and a score allocate nothing. Equal to burn's forward to float
//! rounding (test).

use crate::arch::{Architecture, PROPERTIES};
use crate::error::PsiError;
use crate::model::{LOAD_SCALE_N, Psi};
use crate::train::Sequence;
use gentlegrip_cfc::{Cfc, CfcMode, CfcState};
use gentlegrip_lstm_step::Dense;
use gentlegrip_lstm_step::kernels;

/// A 3 × 3, stride-2, padding-1 convolution: weights [out][in][3][3].
#[derive(Debug, Clone, PartialEq)]
struct Conv {
    cin: usize,
    cout: usize,
    w: Vec<f32>,
    b: Vec<f32>,
}

impl Conv {
    fn of(c: &gentlegrip_burn::burn::nn::conv::Conv2d) -> Result<Self, PsiError> {
        let [cout, cin, kh, kw] = c.weight.val().dims();
        if (kh, kw) != (3, 3) {
            return Err(PsiError::Architecture("convolutions must be 3 × 3".into()));
        }
        let w = c
            .weight
            .val()
            .to_data()
            .try_to_vec::<f32>()
            .unwrap_or_default();
        let b = c
            .bias
            .as_ref()
            .and_then(|b| b.val().to_data().try_to_vec::<f32>().ok())
            .unwrap_or_else(|| vec![0.0; cout]);
        if w.len() != cout * cin * 9 || b.len() != cout {
            return Err(PsiError::Architecture(
                "convolution weights of the wrong size".into(),
            ));
        }
        Ok(Conv { cin, cout, w, b })
    }

    /// `input` [cin][h][w] → ReLU(conv) into `out` [cout][h′][w′].
    fn relu_apply(&self, input: &[f32], (h, w): (usize, usize), out: &mut [f32]) {
        let (oh, ow) = (crate::arch::conv_out(h), crate::arch::conv_out(w));
        for o in 0..self.cout {
            for y in 0..oh {
                for x in 0..ow {
                    let mut acc = self.b[o];
                    for i in 0..self.cin {
                        let k = &self.w[(o * self.cin + i) * 9..(o * self.cin + i + 1) * 9];
                        let plane = &input[i * h * w..(i + 1) * h * w];
                        for ky in 0..3 {
                            let Some(iy) = (2 * y + ky).checked_sub(1).filter(|&v| v < h) else {
                                continue;
                            };
                            for kx in 0..3 {
                                let Some(ix) = (2 * x + kx).checked_sub(1).filter(|&v| v < w)
                                else {
                                    continue;
                                };
                                acc += k[ky * 3 + kx] * plane[iy * w + ix];
                            }
                        }
                    }
                    out[(o * oh + y) * ow + x] = acc.max(0.0);
                }
            }
        }
    }
}

/// ψ's weights as plain arrays.
#[derive(Debug, Clone, PartialEq)]
pub struct PsiForward {
    arch: Architecture,
    conv1: Conv,
    conv2: Conv,
    encoder_out: Dense,
    cell: Cfc,
    regression: Dense,
    contrast_h: Dense,
    theta1: Dense,
    theta2: Dense,
}

/// The buffers of one ψ: the cell's state and input, the encoder's and the
/// heads' scratch.
#[derive(Debug, Clone, PartialEq)]
pub struct PsiState {
    cfc: CfcState,
    x: Vec<f32>,
    conv1: Vec<f32>,
    conv2: Vec<f32>,
    pooled: Vec<f32>,
    g: Vec<f32>,
    theta_hidden: Vec<f32>,
}

impl PsiState {
    /// The cell's hidden state h.
    pub fn h(&self) -> &[f32] {
        self.cfc.h()
    }

    /// The cell's current input (embeddings, then loads).
    pub fn input(&self) -> &[f32] {
        &self.x
    }

    /// A new sequence: h = 0, no embedding, no load. Real-time safe.
    pub fn reset(&mut self) {
        self.cfc.reset();
        self.x.fill(0.0);
    }
}

impl PsiForward {
    /// Copy `psi`'s weights. Allocates.
    pub fn of(psi: &Psi, arch: &Architecture) -> Result<Self, PsiError> {
        if let Some(why) = arch.problem() {
            return Err(PsiError::Architecture(why));
        }
        let c = &psi.cell;
        let cell = Cfc::new(
            arch.cell_inputs(),
            arch.units,
            CfcMode::Default,
            vec![Dense::of(&c.backbone)],
            Dense::of(&c.ff1),
            Dense::of(&c.ff2),
            Dense::of(&c.time_a),
            Dense::of(&c.time_b),
        )
        .map_err(|e| PsiError::Architecture(e.to_string()))?;
        let f = PsiForward {
            arch: *arch,
            conv1: Conv::of(&psi.encoder.conv1)?,
            conv2: Conv::of(&psi.encoder.conv2)?,
            encoder_out: Dense::of(&psi.encoder.out),
            cell,
            regression: Dense::of(&psi.regression),
            contrast_h: Dense::of(&psi.contrast_h),
            theta1: Dense::of(&psi.theta1),
            theta2: Dense::of(&psi.theta2),
        };
        let fits = f.conv1.cin == 1
            && f.conv1.cout == arch.conv1
            && f.conv2.cin == arch.conv1
            && f.conv2.cout == arch.conv2
            && (f.encoder_out.input(), f.encoder_out.output()) == (arch.conv2, arch.embedding)
            && (f.regression.input(), f.regression.output()) == (arch.units, PROPERTIES)
            && (f.contrast_h.input(), f.contrast_h.output()) == (arch.units, arch.contrast)
            && (f.theta1.input(), f.theta1.output()) == (PROPERTIES, arch.theta_hidden)
            && (f.theta2.input(), f.theta2.output()) == (arch.theta_hidden, arch.contrast);
        if !fits {
            return Err(PsiError::Architecture(
                "the network's layers do not have the architecture's sizes".into(),
            ));
        }
        Ok(f)
    }

    /// The sizes.
    pub fn architecture(&self) -> &Architecture {
        &self.arch
    }

    /// Buffers for one sequence. Allocates.
    pub fn state(&self) -> PsiState {
        let [(h1, w1), (h2, w2)] = self.arch.conv_sizes();
        PsiState {
            cfc: self.cell.state(),
            x: vec![0.0; self.arch.cell_inputs()],
            conv1: vec![0.0; self.arch.conv1 * h1 * w1],
            conv2: vec![0.0; self.arch.conv2 * h2 * w2],
            pooled: vec![0.0; self.arch.conv2],
            g: vec![0.0; self.arch.contrast],
            theta_hidden: vec![0.0; self.arch.theta_hidden],
        }
    }

    /// Encode jaw `jaw`'s image (the encoder's input, from
    /// [`crate::preprocess`]) into the cell's input. Real-time safe.
    pub fn encode(&self, jaw: usize, image: &[f32], state: &mut PsiState) -> Result<(), PsiError> {
        let a = &self.arch;
        if jaw >= a.jaws {
            return Err(PsiError::Size {
                what: "jaw index",
                got: jaw,
                want: a.jaws,
            });
        }
        if image.len() != a.image_pixels() {
            return Err(PsiError::Size {
                what: "encoder input",
                got: image.len(),
                want: a.image_pixels(),
            });
        }
        let [s1, s2] = a.conv_sizes();
        self.conv1
            .relu_apply(image, (a.image_height, a.image_width), &mut state.conv1);
        self.conv2.relu_apply(&state.conv1, s1, &mut state.conv2);
        let plane = s2.0 * s2.1;
        for (c, p) in state.pooled.iter_mut().enumerate() {
            *p = state.conv2[c * plane..(c + 1) * plane].iter().sum::<f32>() / plane as f32;
        }
        let out = &mut state.x[jaw * a.embedding..(jaw + 1) * a.embedding];
        self.encoder_out.apply(&state.pooled, out);
        out.iter_mut().for_each(|v| *v = kernels::tanh::<false>(*v));
        Ok(())
    }

    /// Set jaw `jaw`'s load F_load, N, in the cell's input. Real-time safe.
    pub fn set_load(&self, jaw: usize, load_n: f64, state: &mut PsiState) {
        let a = &self.arch;
        if jaw < a.jaws {
            state.x[a.jaws * a.embedding + jaw] = load_n as f32 / LOAD_SCALE_N;
        }
    }

    /// One cell step after `dt_s` seconds on the current input; false (state
    /// unchanged) on a non-finite input or time span. Real-time safe.
    pub fn step(&self, dt_s: f32, state: &mut PsiState) -> bool {
        self.cell.step(&state.x, dt_s, &mut state.cfc)
    }

    /// The regression head: standardised log-properties from h. Real-time safe.
    pub fn regress(&self, state: &PsiState, out: &mut [f32; PROPERTIES]) {
        self.regression.apply(state.cfc.h(), out);
    }

    /// Map h into the contrastive space, once per step before [`Self::score`]. Real-time safe.
    pub fn prepare_scores(&self, state: &mut PsiState) {
        self.contrast_h.apply(state.cfc.h(), &mut state.g);
        let k = (self.arch.contrast as f32).sqrt();
        state.g.iter_mut().for_each(|v| *v /= k);
    }

    /// e(θ) of standardised properties into `out` (`contrast` values); a
    /// particle's embedding changes only when the particle moves. Real-time safe.
    /// `out` must hold `contrast` values (else it is left as it was).
    pub fn embed_theta(&self, theta: &[f32; PROPERTIES], state: &mut PsiState, out: &mut [f32]) {
        if out.len() != self.arch.contrast || state.theta_hidden.len() != self.arch.theta_hidden {
            return;
        }
        self.theta1.apply(theta, &mut state.theta_hidden);
        state.theta_hidden.iter_mut().for_each(|v| *v = v.max(0.0));
        self.theta2.apply(&state.theta_hidden, out);
    }

    /// Run a recorded sequence through ψ from rest, as training does: each
    /// image entering at its step, then that step's loads and cell step.
    /// Allocates nothing beyond `state`.
    pub fn replay(&self, sequence: &Sequence, state: &mut PsiState) -> Result<(), PsiError> {
        let (jaws, px) = (self.arch.jaws, self.arch.image_pixels());
        let steps = sequence.dt_s.len();
        if sequence.loads_n.len() != steps * jaws {
            return Err(PsiError::Size {
                what: "sequence loads",
                got: sequence.loads_n.len(),
                want: steps * jaws,
            });
        }
        if sequence.images.len() != sequence.image_steps.len() * jaws * px {
            return Err(PsiError::Size {
                what: "sequence images",
                got: sequence.images.len(),
                want: sequence.image_steps.len() * jaws * px,
            });
        }
        state.reset();
        let mut frame = 0;
        for (t, dt) in sequence.dt_s.iter().enumerate() {
            if sequence.image_steps.get(frame) == Some(&t) {
                for j in 0..jaws {
                    let at = (frame * jaws + j) * px;
                    self.encode(j, &sequence.images[at..at + px], state)?;
                }
                frame += 1;
            }
            for j in 0..jaws {
                self.set_load(j, f64::from(sequence.loads_n[t * jaws + j]), state);
            }
            self.step(*dt, state);
        }
        Ok(())
    }

    /// s(h, θ) = ⟨g(h), e(θ)⟩ / √k for an embedding from [`Self::embed_theta`],
    /// after [`Self::prepare_scores`]. Real-time safe.
    pub fn score(&self, state: &PsiState, embedding: &[f32]) -> f32 {
        state.g.iter().zip(embedding).map(|(a, b)| a * b).sum()
    }
}
