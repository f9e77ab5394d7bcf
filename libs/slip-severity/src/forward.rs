//! The trained LSTM's forward over plain `f32` weights: the same arithmetic as
//! burn's `Lstm` (gates input, forget, cell, output; c ← f·c + i·g,
//! h ← o·tanh c), layer after layer at each time step, then the linear output.
//! Every buffer is sized at construction, so [`LstmForward::predict`]
//! allocates nothing: it can run in a control tick.

use crate::train::{INPUTS, Scaling, SeverityLstm, WINDOW};
use gentlegrip_burn::burn::nn::Linear;

/// One LSTM layer's fused weights: x and h to the four gates (4 × hidden
/// columns, gate order i, f, g, o), with both biases summed.
#[derive(Debug, Clone, PartialEq)]
struct Layer {
    input: usize,
    hidden: usize,
    wx: Vec<f32>,
    wh: Vec<f32>,
    b: Vec<f32>,
    h: Vec<f32>,
    c: Vec<f32>,
    gates: Vec<f32>,
}

fn weights(l: &Linear) -> (usize, usize, Vec<f32>, Vec<f32>) {
    let [input, output] = l.weight.val().dims();
    let w = l
        .weight
        .val()
        .to_data()
        .try_to_vec::<f32>()
        .unwrap_or_default();
    let b = l
        .bias
        .as_ref()
        .and_then(|b| b.val().to_data().try_to_vec::<f32>().ok())
        .unwrap_or_else(|| vec![0.0; output]);
    (input, output, w, b)
}

fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

impl Layer {
    fn of(l: &gentlegrip_burn::burn::nn::Lstm) -> Option<Self> {
        let forget = l.forget_gate.as_ref()?;
        let gates = [&l.input_gate, forget, &l.cell_gate, &l.output_gate];
        let hidden = l.d_hidden;
        let (input, _, _, _) = weights(&gates[0].input_transform);
        let mut wx = vec![0.0; input * 4 * hidden];
        let mut wh = vec![0.0; hidden * 4 * hidden];
        let mut b = vec![0.0; 4 * hidden];
        for (k, g) in gates.iter().enumerate() {
            let (ix, ox, w_x, b_x) = weights(&g.input_transform);
            let (ih, oh, w_h, b_h) = weights(&g.hidden_transform);
            if (ix, ox, ih, oh) != (input, hidden, hidden, hidden) {
                return None;
            }
            for i in 0..input {
                wx[i * 4 * hidden + k * hidden..i * 4 * hidden + (k + 1) * hidden]
                    .copy_from_slice(&w_x[i * hidden..(i + 1) * hidden]);
            }
            for i in 0..hidden {
                wh[i * 4 * hidden + k * hidden..i * 4 * hidden + (k + 1) * hidden]
                    .copy_from_slice(&w_h[i * hidden..(i + 1) * hidden]);
            }
            for j in 0..hidden {
                b[k * hidden + j] = b_x[j] + b_h[j];
            }
        }
        Some(Layer {
            input,
            hidden,
            wx,
            wh,
            b,
            h: vec![0.0; hidden],
            c: vec![0.0; hidden],
            gates: vec![0.0; 4 * hidden],
        })
    }

    fn reset(&mut self) {
        self.h.fill(0.0);
        self.c.fill(0.0);
    }

    /// One time step on input `x`; the new h is in `self.h`.
    fn step(&mut self, x: &[f32]) {
        let n = 4 * self.hidden;
        self.gates.copy_from_slice(&self.b);
        for (i, xi) in x.iter().enumerate().take(self.input) {
            let row = &self.wx[i * n..(i + 1) * n];
            for (g, w) in self.gates.iter_mut().zip(row) {
                *g += xi * w;
            }
        }
        for (i, hi) in self.h.iter().enumerate() {
            let row = &self.wh[i * n..(i + 1) * n];
            for (g, w) in self.gates.iter_mut().zip(row) {
                *g += hi * w;
            }
        }
        let hdim = self.hidden;
        for j in 0..hdim {
            let i = sigmoid(self.gates[j]);
            let f = sigmoid(self.gates[hdim + j]);
            let g = self.gates[2 * hdim + j].tanh();
            let o = sigmoid(self.gates[3 * hdim + j]);
            self.c[j] = f * self.c[j] + i * g;
            self.h[j] = o * self.c[j].tanh();
        }
    }
}

/// The allocation-free forward of a trained [`SeverityLstm`].
#[derive(Debug, Clone, PartialEq)]
pub struct LstmForward {
    layers: Vec<Layer>,
    out_w: Vec<f32>,
    out_b: f32,
    scaling: Scaling,
    x: [f32; INPUTS],
    carry: Vec<f32>,
}

impl LstmForward {
    /// The forward of `net` with its `scaling`; `None` when the network is not
    /// the severity LSTM's shape.
    pub fn of(net: &SeverityLstm, scaling: &Scaling) -> Option<Self> {
        let layers: Vec<Layer> = net.layers.iter().map(Layer::of).collect::<Option<_>>()?;
        let (input, output, out_w, b) = weights(&net.out);
        let widest = layers.iter().map(|l| l.hidden).max()?;
        if output != 1 || input != layers.last()?.hidden || layers[0].input != INPUTS {
            return None;
        }
        Some(LstmForward {
            layers,
            out_w,
            out_b: b[0],
            scaling: scaling.clone(),
            x: [0.0; INPUTS],
            carry: vec![0.0; widest],
        })
    }

    /// The slip velocity (the target's unit) of one window, oldest row first.
    /// Allocation-free.
    pub fn predict(&mut self, window: &[[f64; INPUTS]; WINDOW]) -> f64 {
        self.layers.iter_mut().for_each(Layer::reset);
        let s = &self.scaling;
        for row in window {
            for (k, (o, v)) in self.x.iter_mut().zip(row).enumerate() {
                *o = ((v - s.mean[k]) / s.std[k]) as f32;
            }
            let (first, rest) = self.layers.split_at_mut(1);
            first[0].step(&self.x);
            let mut prev = &first[0].h;
            for layer in rest.iter_mut() {
                let n = prev.len();
                self.carry[..n].copy_from_slice(prev);
                layer.step(&self.carry[..n]);
                prev = &layer.h;
            }
        }
        let h = &self.layers[self.layers.len() - 1].h;
        let y = self.out_b + h.iter().zip(&self.out_w).map(|(a, b)| a * b).sum::<f32>();
        f64::from(y) * s.target_std + s.target_mean
    }
}
