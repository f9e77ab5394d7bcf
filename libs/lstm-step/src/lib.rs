//! # gentlegrip-lstm-step
//!
//! The recurrent step that papers 002 (slip severity) and 004 (slip and
//! material detection) run inside the control tick, without burn and without
//! allocating: weights copied once out of a trained burn `Lstm` and `Linear`
//! into plain row-major arrays, the four gates fused into one product, and
//! the step on the widest instruction set the CPU offers ([`Kernel`], chosen
//! at run time: a library cannot assume the `target-cpu` its users build
//! with, and a portable x86-64 build only has 4-wide SSE2).
//!
//! Numerics: the products are the same sums as burn's in another order, and
//! the activations use a branch-free exponential within 3 ulp of libm's
//! ([`kernels`]), so results equal burn's to float rounding (each user's
//! parity test states its tolerance).

pub mod kernels;

use gentlegrip_burn::burn::nn::{GateController, Linear, Lstm};

/// y = x W + b for a burn `Linear` (W stored [in][out], row-major).
#[derive(Debug, Clone, PartialEq)]
pub struct Dense {
    input: usize,
    output: usize,
    w: Vec<f32>,
    b: Vec<f32>,
}

impl Dense {
    /// Copy a burn `Linear`'s weight and bias (zeros without one). Allocates.
    /// [`Self::is_consistent`] says whether the copy has the sizes it claims.
    pub fn of(l: &Linear) -> Self {
        let [input, output] = l.weight.val().dims();
        let b = l
            .bias
            .as_ref()
            .and_then(|b| b.val().to_data().try_to_vec::<f32>().ok())
            .unwrap_or_else(|| vec![0.0; output]);
        Dense {
            input,
            output,
            w: l.weight
                .val()
                .to_data()
                .try_to_vec::<f32>()
                .unwrap_or_default(),
            b,
        }
    }

    /// y = x W + b from W row-major [input][output] and b; `None` when the
    /// sizes disagree or a value is not finite.
    pub fn new(input: usize, output: usize, w: Vec<f32>, b: Vec<f32>) -> Option<Self> {
        let d = Dense {
            input,
            output,
            w,
            b,
        };
        (d.is_consistent() && d.w.iter().chain(&d.b).all(|v| v.is_finite())).then_some(d)
    }

    /// Whether the weights and bias have the sizes `input` and `output` say.
    pub fn is_consistent(&self) -> bool {
        self.w.len() == self.input * self.output && self.b.len() == self.output
    }

    /// Inputs.
    pub fn input(&self) -> usize {
        self.input
    }

    /// Outputs.
    pub fn output(&self) -> usize {
        self.output
    }

    /// W, row-major [input][output].
    pub fn weights(&self) -> &[f32] {
        &self.w
    }

    /// b, one value per output.
    pub fn bias(&self) -> &[f32] {
        &self.b
    }

    /// y ← x W + b (`y` has [`Self::output`] values). Real-time safe.
    pub fn apply(&self, x: &[f32], y: &mut [f32]) {
        y.copy_from_slice(&self.b);
        self.accumulate(x, y);
    }

    /// y ← y + x W. Real-time safe.
    pub fn accumulate(&self, x: &[f32], y: &mut [f32]) {
        kernels::accumulate::<false>(x, &self.w, y);
    }
}

/// An LSTM's four gates fused into one [in][4H] and one [H][4H] matrix
/// (gate order i, f, g, o), with both transforms' biases summed.
#[derive(Debug, Clone, PartialEq)]
pub struct FusedLstm {
    hidden: usize,
    wx: Dense,
    wh: Dense,
}

/// One layer's recurrent state and gate buffer.
#[derive(Debug, Clone, PartialEq)]
pub struct LstmState {
    h: Vec<f32>,
    c: Vec<f32>,
    gates: Vec<f32>,
}

impl LstmState {
    /// Zero state for `hidden` units. Allocates.
    pub fn new(hidden: usize) -> Self {
        LstmState {
            h: vec![0.0; hidden],
            c: vec![0.0; hidden],
            gates: vec![0.0; 4 * hidden],
        }
    }

    /// Back to zero (a new window). Real-time safe.
    pub fn reset(&mut self) {
        self.h.fill(0.0);
        self.c.fill(0.0);
    }

    /// The hidden state h.
    pub fn h(&self) -> &[f32] {
        &self.h
    }
}

impl FusedLstm {
    /// Copy a burn `Lstm`'s gates. Allocates. `None` without a forget gate
    /// (coupled gates are not supported).
    pub fn of(l: &Lstm) -> Option<Self> {
        let forget = l.forget_gate.as_ref()?;
        let gates = [&l.input_gate, forget, &l.cell_gate, &l.output_gate];
        let hidden = l.d_hidden;
        let fuse = |pick: &dyn Fn(&GateController) -> &Linear| -> Option<Dense> {
            let parts: Vec<Dense> = gates.iter().map(|g| Dense::of(pick(g))).collect();
            let input = parts[0].input;
            // Every gate reads the same inputs into `hidden` outputs, with its
            // weights and bias the sizes they claim: checked before slicing.
            if parts
                .iter()
                .any(|p| p.input != input || p.output != hidden || !p.is_consistent())
            {
                return None;
            }
            let mut w = vec![0.0; input * 4 * hidden];
            let mut b = vec![0.0; 4 * hidden];
            for (k, p) in parts.iter().enumerate() {
                for i in 0..input {
                    w[i * 4 * hidden + k * hidden..i * 4 * hidden + (k + 1) * hidden]
                        .copy_from_slice(&p.w[i * hidden..(i + 1) * hidden]);
                }
                b[k * hidden..(k + 1) * hidden].copy_from_slice(&p.b);
            }
            Some(Dense {
                input,
                output: 4 * hidden,
                w,
                b,
            })
        };
        let wx = fuse(&|g| &g.input_transform)?;
        let mut wh = fuse(&|g| &g.hidden_transform)?;
        if wh.input != hidden {
            return None;
        }
        // One bias: both transforms' biases add up in every gate.
        for (bh, bx) in wh.b.iter_mut().zip(&wx.b) {
            *bh += bx;
        }
        let wx = Dense {
            b: vec![0.0; 4 * hidden],
            ..wx
        };
        Some(FusedLstm { hidden, wx, wh })
    }

    /// Hidden units.
    pub fn hidden(&self) -> usize {
        self.hidden
    }

    /// Inputs per step.
    pub fn input(&self) -> usize {
        self.wx.input
    }

    /// A state sized for this layer. Allocates.
    pub fn state(&self) -> LstmState {
        LstmState::new(self.hidden)
    }

    /// One step on input `x` (at least [`Self::input`] values) from `state`
    /// on `kernel`; the new h is in `state`. Real-time safe.
    pub fn step(&self, kernel: Kernel, x: &[f32], state: &mut LstmState) {
        let x = &x[..self.wx.input.min(x.len())];
        match kernel {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: a `Kernel::Avx2Fma` is only used after `Kernel::detect`
            // found AVX2 and FMA on this CPU (`Kernel::or_portable`).
            Kernel::Avx2Fma if Kernel::detect() == Kernel::Avx2Fma => unsafe {
                step_avx2_fma(self, x, state)
            },
            _ => step::<{ cfg!(target_feature = "fma") }>(self, x, state),
        }
    }
}

/// One step: gate pre-activations from h and x, then the cell update.
#[inline(always)]
fn step<const FMA: bool>(lstm: &FusedLstm, x: &[f32], state: &mut LstmState) {
    state.gates.copy_from_slice(&lstm.wh.b);
    kernels::accumulate::<FMA>(&state.h, &lstm.wh.w, &mut state.gates);
    kernels::accumulate::<FMA>(x, &lstm.wx.w, &mut state.gates);
    kernels::cell::<FMA>(&state.gates, &mut state.c, &mut state.h);
}

/// [`step`] compiled for AVX2 with fused multiply–add.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn step_avx2_fma(lstm: &FusedLstm, x: &[f32], state: &mut LstmState) {
    step::<true>(lstm, x, state);
}

/// The instruction set the step runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Kernel {
    /// Whatever the crate was compiled for (SSE2 on a default x86-64 build).
    Portable,
    /// x86-64 AVX2 with fused multiply–add, 8 lanes.
    Avx2Fma,
}

impl Kernel {
    /// The fastest kernel this CPU supports (checked at run time).
    pub fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return Kernel::Avx2Fma;
        }
        Kernel::Portable
    }

    /// Whether this CPU can run the kernel.
    pub fn supported(self) -> bool {
        match self {
            Kernel::Portable => true,
            Kernel::Avx2Fma => Kernel::detect() == Kernel::Avx2Fma,
        }
    }
}
