//! # gentlegrip-cfc
//!
//! The closed-form continuous-time cell (Hasani et al., *Nature Machine
//! Intelligence* 2022) that paper 003 (*how-firm-should-a-grasp-be*) runs
//! over its visuotactile sequence, in the form the `ncps` package defines
//! (`ncps.torch.CfCCell`, modes `default` and `no_gate`):
//!
//! 1. z = [x, h] (the input, then the previous hidden state);
//! 2. a backbone of `backbone_layers` dense layers with LeCun's tanh,
//!    1.7159 · tanh(0.666 v) (none: z passes through);
//! 3. two heads f₁ = tanh(W₁z + b₁), f₂ = tanh(W₂z + b₂) and a time gate
//!    σ = sigmoid((W_a z + b_a) · Δt + (W_b z + b_b)), with Δt the real time
//!    since the previous step (ncps uses 1 when none is given);
//! 4. h′ = f₁ (1 − σ) + σ f₂ (`default`) or h′ = f₁ + σ f₂ (`no_gate`).
//!
//! The output is h′ (ncps's `CfC` without `proj_size` or mixed memory).
//! Weights are plain f32 arrays ([`gentlegrip_lstm_step::Dense`]), made once;
//! [`Cfc::step`] allocates nothing. Activations use `gentlegrip-lstm-step`'s
//! vectorisable exponential (within 3e-7 of libm), so results equal ncps's to
//! float rounding: within 1e-5 on `scripts/cfc_fixtures.py`'s fixtures
//! (test). Not built: ncps's `pure` mode, sparsity masks (wirings), mixed
//! memory, and backbone activations other than LeCun's tanh.

use gentlegrip_lstm_step::{Dense, kernels};

/// How the two heads mix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum CfcMode {
    /// h′ = f₁ (1 − σ) + σ f₂.
    Default,
    /// h′ = f₁ + σ f₂.
    NoGate,
}

/// Why weights do not make a cell.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CfcError {
    /// Layers whose sizes do not chain.
    #[error("{0}")]
    Shape(String),
}

/// A CfC cell's weights.
#[derive(Debug, Clone, PartialEq)]
pub struct Cfc {
    input: usize,
    units: usize,
    mode: CfcMode,
    backbone: Vec<Dense>,
    ff1: Dense,
    ff2: Dense,
    time_a: Dense,
    time_b: Dense,
}

/// The hidden state and the buffers one step uses.
#[derive(Debug, Clone, PartialEq)]
pub struct CfcState {
    h: Vec<f32>,
    z: Vec<f32>,
    a: Vec<f32>,
    b: Vec<f32>,
    heads: [Vec<f32>; 4],
}

impl CfcState {
    /// The hidden state h.
    pub fn h(&self) -> &[f32] {
        &self.h
    }

    /// Back to h = 0 (a new sequence). Real-time safe.
    pub fn reset(&mut self) {
        self.h.fill(0.0);
    }
}

/// LeCun's scaled tanh, ncps's default backbone activation.
fn lecun_tanh(v: f32) -> f32 {
    1.7159 * kernels::tanh::<false>(0.666 * v)
}

impl Cfc {
    /// The cell from its layers: `backbone` (from [input + units] on), then
    /// the heads `ff1`, `ff2`, `time_a`, `time_b` (each to `units`).
    #[allow(clippy::too_many_arguments)] // the cell's parts, each named
    pub fn new(
        input: usize,
        units: usize,
        mode: CfcMode,
        backbone: Vec<Dense>,
        ff1: Dense,
        ff2: Dense,
        time_a: Dense,
        time_b: Dense,
    ) -> Result<Self, CfcError> {
        for (name, layer) in backbone.iter().map(|l| ("a backbone layer", l)).chain([
            ("ff1", &ff1),
            ("ff2", &ff2),
            ("time_a", &time_a),
            ("time_b", &time_b),
        ]) {
            if !layer.is_consistent() {
                return Err(CfcError::Shape(format!(
                    "{name}'s weights and bias do not have the sizes it claims"
                )));
            }
        }
        let mut width = input + units;
        for (k, layer) in backbone.iter().enumerate() {
            if layer.input() != width {
                return Err(CfcError::Shape(format!(
                    "backbone layer {k} reads {} values, the one before gives {width}",
                    layer.input()
                )));
            }
            width = layer.output();
        }
        for (name, head) in [
            ("ff1", &ff1),
            ("ff2", &ff2),
            ("time_a", &time_a),
            ("time_b", &time_b),
        ] {
            if head.input() != width || head.output() != units {
                return Err(CfcError::Shape(format!(
                    "{name} maps {} to {}: need {width} to {units}",
                    head.input(),
                    head.output()
                )));
            }
        }
        Ok(Cfc {
            input,
            units,
            mode,
            backbone,
            ff1,
            ff2,
            time_a,
            time_b,
        })
    }

    /// Inputs per step.
    pub fn input(&self) -> usize {
        self.input
    }

    /// Hidden units.
    pub fn units(&self) -> usize {
        self.units
    }

    /// A zero state sized for this cell. Allocates.
    pub fn state(&self) -> CfcState {
        let widest = self
            .backbone
            .iter()
            .map(Dense::output)
            .chain([self.input + self.units])
            .max()
            .unwrap_or(0);
        CfcState {
            h: vec![0.0; self.units],
            z: vec![0.0; self.input + self.units],
            a: vec![0.0; widest],
            b: vec![0.0; widest],
            heads: std::array::from_fn(|_| vec![0.0; self.units]),
        }
    }

    /// One step on input `x` ([`Self::input`] values; extra ignored, missing
    /// read as 0) after `dt` (the real time span, ncps's `ts`); the new h is in
    /// `state`, which must come from this cell's [`Self::state`]. Returns
    /// false, leaving the state as it was, when `x` or `dt` is not finite
    /// (the activations would otherwise hide a NaN). Real-time safe.
    pub fn step(&self, x: &[f32], dt: f32, state: &mut CfcState) -> bool {
        if !dt.is_finite() || x.iter().take(self.input).any(|v| !v.is_finite()) {
            return false;
        }
        let n = self.input;
        state.z[..n].fill(0.0);
        for (z, v) in state.z[..n].iter_mut().zip(x) {
            *z = *v;
        }
        state.z[n..].copy_from_slice(&state.h);
        // The backbone, ping-ponging between two buffers.
        let mut width = state.z.len();
        state.a[..width].copy_from_slice(&state.z);
        for layer in &self.backbone {
            let out = layer.output();
            layer.apply(&state.a[..width], &mut state.b[..out]);
            for v in &mut state.b[..out] {
                *v = lecun_tanh(*v);
            }
            std::mem::swap(&mut state.a, &mut state.b);
            width = out;
        }
        let y = &state.a[..width];
        let [f1, f2, ta, tb] = &mut state.heads;
        self.ff1.apply(y, f1);
        self.ff2.apply(y, f2);
        self.time_a.apply(y, ta);
        self.time_b.apply(y, tb);
        for (k, h) in state.h.iter_mut().enumerate() {
            let (a, b) = (kernels::tanh::<false>(f1[k]), kernels::tanh::<false>(f2[k]));
            let gate = kernels::sigmoid::<false>(ta[k] * dt + tb[k]);
            *h = match self.mode {
                CfcMode::Default => a * (1.0 - gate) + gate * b,
                CfcMode::NoGate => a + gate * b,
            };
        }
        true
    }
}
