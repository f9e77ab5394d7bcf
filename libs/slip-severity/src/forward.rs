//! The trained LSTM's forward over plain `f32` weights: the same arithmetic as
//! burn's `Lstm` (gates input, forget, cell, output; c ← f·c + i·g,
//! h ← o·tanh c), layer after layer at each time step, then the linear output,
//! on `gentlegrip-lstm-step`'s fused, vectorised step. Every buffer is sized
//! at construction, so [`LstmForward::predict`] allocates nothing: it can run
//! in a control tick.

use crate::train::{INPUTS, Scaling, SeverityLstm, WINDOW};
use gentlegrip_lstm_step::{Dense, FusedLstm, Kernel, LstmState};

/// The allocation-free forward of a trained [`SeverityLstm`].
#[derive(Debug, Clone, PartialEq)]
pub struct LstmForward {
    layers: Vec<(FusedLstm, LstmState)>,
    out: Dense,
    kernel: Kernel,
    scaling: Scaling,
    x: [f32; INPUTS],
    carry: Vec<f32>,
    y: [f32; 1],
}

impl LstmForward {
    /// The forward of `net` with its `scaling`; `None` when the network is not
    /// the severity LSTM's shape.
    pub fn of(net: &SeverityLstm, scaling: &Scaling) -> Option<Self> {
        let layers: Vec<(FusedLstm, LstmState)> = net
            .layers
            .iter()
            .map(|l| {
                FusedLstm::of(l).map(|f| {
                    let state = f.state();
                    (f, state)
                })
            })
            .collect::<Option<_>>()?;
        let out = Dense::of(&net.out);
        let widest = layers.iter().map(|(l, _)| l.hidden()).max()?;
        let chained = layers.windows(2).all(|w| w[1].0.input() == w[0].0.hidden());
        if out.output() != 1
            || !out.is_consistent()
            || out.input() != layers.last()?.0.hidden()
            || layers[0].0.input() != INPUTS
            || !chained
        {
            return None;
        }
        Some(LstmForward {
            layers,
            out,
            kernel: Kernel::detect(),
            scaling: scaling.clone(),
            x: [0.0; INPUTS],
            carry: vec![0.0; widest],
            y: [0.0],
        })
    }

    /// The kernel the steps run on ([`Kernel::detect`] unless set).
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Run on `kernel` if this CPU supports it; returns the kernel now in use.
    pub fn use_kernel(&mut self, kernel: Kernel) -> Kernel {
        if kernel.supported() {
            self.kernel = kernel;
        }
        self.kernel
    }

    /// The slip velocity (the target's unit) of one window, oldest row first.
    /// Allocation-free.
    pub fn predict(&mut self, window: &[[f64; INPUTS]; WINDOW]) -> f64 {
        self.layers.iter_mut().for_each(|(_, s)| s.reset());
        let s = &self.scaling;
        for row in window {
            for (k, (o, v)) in self.x.iter_mut().zip(row).enumerate() {
                *o = ((v - s.mean[k]) / s.std[k]) as f32;
            }
            let (first, rest) = self.layers.split_at_mut(1);
            let (lstm, state) = &mut first[0];
            lstm.step(self.kernel, &self.x, state);
            let mut prev: &LstmState = state;
            for (lstm, state) in rest.iter_mut() {
                let n = prev.h().len();
                self.carry[..n].copy_from_slice(prev.h());
                lstm.step(self.kernel, &self.carry[..n], state);
                prev = state;
            }
        }
        let h = self.layers[self.layers.len() - 1].1.h();
        self.out.apply(h, &mut self.y);
        f64::from(self.y[0]) * s.target_std + s.target_mean
    }
}
