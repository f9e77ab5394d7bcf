//! What both plugins share: the loaded network, and per finger a ring of the last
//! `window × stride` samples of its 23 features, filled from the sensor's frames.

use crate::forward::{Classes, Inference, Weights};
use gentlegrip_core::{ErrorKind, MAX_FINGERS, StageError, TactileFrame};
use std::sync::Arc;

/// Write finger `i`'s input features of `frame` into `out`, in the order the
/// detector is trained on: pressures, temperatures, then electrodes (BioTac:
/// Pdc, Pac, Tdc, Tac, E1…E19). Values beyond `out`'s length are dropped.
/// Real-time safe.
pub fn features_of(frame: &TactileFrame, i: usize, out: &mut [f32]) {
    let values = frame
        .pressures_of(i)
        .iter()
        .chain(frame.temperatures_of(i))
        .chain(frame.electrodes_of(i));
    for (s, v) in out.iter_mut().zip(values) {
        *s = *v as f32;
    }
}

/// A runner of shared detector weights with its own sample history: what each
/// plugin stage holds.
#[derive(Debug, Clone)]
pub struct Runtime {
    inference: Inference,
    /// Ring per finger: `len` samples of `features` values, oldest at `next`.
    rings: Vec<Vec<f32>>,
    len: usize,
    next: usize,
    filled: usize,
    /// Per finger, the classes of the current window once computed: a control
    /// tick faster than the sensor would otherwise rerun the encoder on the same
    /// samples. Cleared by every push.
    latest: [Option<Classes>; MAX_FINGERS],
}

impl Runtime {
    /// A runner of `weights` (shared, read-only) with an empty history; sized by
    /// [`Self::start`]. Allocates.
    pub fn new(weights: Arc<Weights>) -> Self {
        let arch = weights.architecture();
        let len = arch.window * arch.stride;
        Runtime {
            inference: Inference::with_weights(weights),
            rings: Vec::new(),
            len,
            next: 0,
            filled: 0,
            latest: [None; MAX_FINGERS],
        }
    }

    /// The weights this runner shares.
    pub fn weights(&self) -> &Arc<Weights> {
        self.inference.weights()
    }

    /// Size the rings for `fingers` fingers of a sensor with `channels` features
    /// per finger; the network must expect exactly that many. Fingers beyond
    /// [`MAX_FINGERS`] (which the pipeline builder refuses) are not classified.
    pub fn start(&mut self, fingers: usize, channels: usize) -> Result<(), StageError> {
        if channels != self.inference.architecture().features {
            return Err(StageError::new(
                ErrorKind::OutOfRange,
                "the sensor's channels per finger differ from the detector's input features",
            ));
        }
        self.rings = vec![vec![0.0; self.len * channels]; fingers.min(MAX_FINGERS)];
        self.reset();
        Ok(())
    }

    /// Forget the history.
    pub fn reset(&mut self) {
        self.next = 0;
        self.filled = 0;
        self.latest = [None; MAX_FINGERS];
    }

    /// Append this frame's sample of every finger: pressures, temperatures, then
    /// electrodes (BioTac: Pdc, Pac, Tdc, Tac, E1…E19). Real-time safe.
    pub fn push(&mut self, frame: &TactileFrame) {
        let f = self.inference.architecture().features;
        for (i, ring) in self.rings.iter_mut().enumerate() {
            if i >= frame.fingers() {
                break;
            }
            features_of(frame, i, &mut ring[self.next * f..(self.next + 1) * f]);
        }
        self.next = (self.next + 1) % self.len.max(1);
        self.filled = (self.filled + 1).min(self.len);
        self.latest = [None; MAX_FINGERS];
    }

    /// Whether a whole window has been seen.
    pub fn ready(&self) -> bool {
        self.filled == self.len && !self.rings.is_empty()
    }

    /// Classify finger `i`'s latest window (every `stride`-th sample, ending with the
    /// newest). `None` before a whole window has been seen. Runs the network once
    /// per finger and pushed sample. Real-time safe.
    pub fn classify(&mut self, i: usize) -> Option<Classes> {
        if !self.ready() || i >= self.rings.len() {
            return None;
        }
        if let Some(c) = self.latest[i] {
            return Some(c);
        }
        let arch = self.inference.architecture();
        let (f, stride, window, len, next) =
            (arch.features, arch.stride, arch.window, self.len, self.next);
        let ring = &self.rings[i];
        let classes = self.inference.classify(|t, out| {
            // Step t of the window is sample (len − window·stride + t·stride + stride − 1)
            // after the oldest, so the last step is the newest sample.
            let back = (window - 1 - t) * stride;
            let k = (next + len - 1 - back) % len;
            out.copy_from_slice(&ring[k * f..(k + 1) * f]);
        });
        self.latest[i] = Some(classes);
        Some(classes)
    }
}
