//! The trained network's inference without burn: plain loops over the weights
//! copied out of the burn model, into buffers sized once, so a window can be
//! classified inside the control tick without allocating. Equal to burn's forward
//! to float rounding (tests/forward_parity.rs). The weights ([`Weights`]) are made
//! once and shared read-only; each [`Inference`] adds only its own state.
//!
//! The encoder's step runs on the widest instruction set the CPU offers, chosen
//! at run time ([`Kernel`]): a library cannot assume the `target-cpu` its users
//! build with, and the portable build only has 4-wide SSE2 on x86-64.

use crate::model::{Architecture, DetectorNet, EVENTS, Head, MATERIALS};
use gentlegrip_lstm_step::{Dense, FusedLstm, LstmState};
use std::sync::Arc;

pub use gentlegrip_lstm_step::Kernel;

/// The classifier heads' three layers.
#[derive(Debug, Clone, PartialEq)]
struct Mlp([Dense; 3]);

impl Mlp {
    /// The head's layers, if they chain from `input` values to `output`
    /// classes with weights of the sizes they claim.
    fn of(h: &Head, input: usize, output: usize) -> Option<Self> {
        let layers = [Dense::of(&h.l1), Dense::of(&h.l2), Dense::of(&h.l3)];
        let [l1, l2, l3] = &layers;
        let chained = l1.input() == input
            && l2.input() == l1.output()
            && l3.input() == l2.output()
            && l3.output() == output;
        (chained && layers.iter().all(Dense::is_consistent)).then_some(Mlp(layers))
    }
}

/// A trained network's weights as plain arrays (the encoder's gates fused, both
/// heads) with its architecture: immutable once made, so one copy is shared
/// read-only (`Arc`) by every [`Inference`] that runs it, across threads.
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    arch: Architecture,
    encoder: FusedLstm,
    slip: Mlp,
    material: Mlp,
}

impl Weights {
    /// Copy the weights out of `net` (built for `arch`). Allocates; not for the tick.
    /// `None` if the network has no forget gate (coupled gates are not supported)
    /// or its layers do not chain with the sizes they claim.
    pub fn of(arch: &Architecture, net: &DetectorNet) -> Option<Self> {
        let encoder = FusedLstm::of(&net.encoder)?;
        let hidden = encoder.hidden();
        Some(Weights {
            arch: arch.clone(),
            slip: Mlp::of(&net.slip, hidden, EVENTS.len())?,
            material: Mlp::of(&net.material, hidden, MATERIALS.len())?,
            encoder,
        })
    }

    /// The architecture.
    pub fn architecture(&self) -> &Architecture {
        &self.arch
    }
}

/// Allocation-free inference of the encoder and both heads: shared [`Weights`]
/// plus this runner's own recurrent state and buffers.
#[derive(Debug, Clone, PartialEq)]
pub struct Inference {
    weights: Arc<Weights>,
    kernel: Kernel,
    state: LstmState,
    x: Vec<f32>,
    a1: Vec<f32>,
    a2: Vec<f32>,
}

/// Softmax outputs of one window.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Classes {
    /// P(non-contact), P(contact), P(slip).
    pub events: [f32; EVENTS.len()],
    /// P(paper), P(foam), P(plastic), P(metal).
    pub materials: [f32; MATERIALS.len()],
}

impl Inference {
    /// Copy the weights out of `net` (built for `arch`) into a runner of their own.
    /// Allocates; not for the tick. `None` if the network has no forget gate
    /// (coupled gates are not supported).
    pub fn new(arch: &Architecture, net: &DetectorNet) -> Option<Self> {
        Weights::of(arch, net).map(|w| Inference::with_weights(Arc::new(w)))
    }

    /// A runner of shared `weights`, with its own state and buffers. Allocates;
    /// not for the tick.
    pub fn with_weights(weights: Arc<Weights>) -> Self {
        let arch = &weights.arch;
        // The heads' hidden widths as their weights have them.
        let widest = [&weights.slip, &weights.material]
            .iter()
            .flat_map(|m| [m.0[0].output(), m.0[1].output()])
            .max()
            .unwrap_or(0);
        Inference {
            kernel: Kernel::detect(),
            state: weights.encoder.state(),
            x: vec![0.0; arch.features],
            a1: vec![0.0; widest],
            a2: vec![0.0; widest],
            weights,
        }
    }

    /// The architecture.
    pub fn architecture(&self) -> &Architecture {
        &self.weights.arch
    }

    /// The weights this runner shares.
    pub fn weights(&self) -> &Arc<Weights> {
        &self.weights
    }

    /// The kernel the encoder runs on ([`Kernel::detect`] unless set).
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Run the encoder on `kernel` if this CPU supports it, else stay on the
    /// current one; returns the kernel now in use. The portable kernel is always
    /// available; results differ between kernels only by float rounding.
    pub fn use_kernel(&mut self, kernel: Kernel) -> Kernel {
        if kernel.supported() {
            self.kernel = kernel;
        }
        self.kernel
    }

    /// The encoder's last hidden state (the latent h the heads read) of the
    /// window classified last; zeros before the first.
    pub fn latent(&self) -> &[f32] {
        self.state.h()
    }

    /// Classify one window: `sample(t, out)` writes the raw features of step t
    /// (0 = oldest) into `out`. Normalises, runs the encoder over the window and
    /// both heads on its last hidden state. Real-time safe.
    pub fn classify(&mut self, mut sample: impl FnMut(usize, &mut [f32])) -> Classes {
        let w = &*self.weights;
        self.state.reset();
        for t in 0..w.arch.window {
            sample(t, &mut self.x);
            for ((x, m), s) in self
                .x
                .iter_mut()
                .zip(&w.arch.feature_mean)
                .zip(&w.arch.feature_std)
            {
                *x = (*x - m) / s;
            }
            w.encoder.step(self.kernel, &self.x, &mut self.state);
        }
        let mut out = Classes::default();
        let (h, a1, a2) = (self.state.h(), &mut self.a1, &mut self.a2);
        head(&w.slip, h, a1, a2, &mut out.events);
        head(&w.material, h, a1, a2, &mut out.materials);
        out
    }
}

fn head(m: &Mlp, h: &[f32], a1: &mut [f32], a2: &mut [f32], out: &mut [f32]) {
    let [l1, l2, l3] = &m.0;
    let a1 = &mut a1[..l1.output()];
    let a2 = &mut a2[..l2.output()];
    l1.apply(h, a1);
    a1.iter_mut().for_each(|v| *v = v.max(0.0));
    l2.apply(a1, a2);
    a2.iter_mut().for_each(|v| *v = v.max(0.0));
    l3.apply(a2, out);
    let max = out.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    let mut sum = 0.0;
    for v in out.iter_mut() {
        *v = (*v - max).exp();
        sum += *v;
    }
    out.iter_mut().for_each(|v| *v /= sum);
}
