//! The marker tracker on RGB frames, with its result as the pipeline's
//! markers: what the simulated sensor and a camera reader share.

use gentlegrip_core::MarkerSample;
use gentlegrip_marker_tracker::{
    GreyFrame, MarkerState, MarkerTracker, TrackError, TrackSummary, TrackerConfig, luma_from_rgb,
};
use nalgebra::Vector2;

/// Tracks the markers of RGB frames of one size and reports them in the pad's
/// frame: metres from the frame's centre, x right, y up (image y is down).
#[derive(Debug, Clone)]
pub struct FrameTracker {
    tracker: MarkerTracker,
    grey: Vec<u8>,
    width: usize,
    height: usize,
    pixel_m: f64,
}

impl FrameTracker {
    /// A tracker for `width × height` RGB frames of `pixel_m` metres per pixel.
    pub fn new(
        width: usize,
        height: usize,
        pixel_m: f64,
        cfg: TrackerConfig,
    ) -> Result<Self, TrackError> {
        Ok(FrameTracker {
            tracker: MarkerTracker::new(width, height, cfg)?,
            grey: vec![0; width * height],
            width,
            height,
            pixel_m,
        })
    }

    /// Take `rgb` (at no contact) as the reference; returns the markers found.
    pub fn set_reference(&mut self, rgb: &[u8]) -> Result<usize, TrackError> {
        luma_from_rgb(rgb, &mut self.grey)?;
        let frame = GreyFrame::new(self.width, self.height, &self.grey)?;
        self.tracker.set_reference(&frame)
    }

    /// Track `rgb` and write each reference marker into `out` (as many as both
    /// have). A frame in which every marker is lost is not an error here: all
    /// markers are written with `tracked == false`. Allocation-free.
    pub fn track(
        &mut self,
        rgb: &[u8],
        out: &mut [MarkerSample],
    ) -> Result<TrackSummary, TrackError> {
        luma_from_rgb(rgb, &mut self.grey)?;
        let frame = GreyFrame::new(self.width, self.height, &self.grey)?;
        let summary = match self.tracker.track(&frame) {
            Ok(s) => s,
            Err(TrackError::AllMarkersLost { markers }) => TrackSummary {
                lost: markers,
                ..TrackSummary::default()
            },
            Err(e) => return Err(e),
        };
        let field = self.tracker.field();
        for (k, m) in out.iter_mut().enumerate().take(field.len()) {
            let (rest, now) = (
                self.to_pad(field.reference()[k]),
                self.to_pad(field.positions()[k]),
            );
            *m = MarkerSample {
                position_m: rest,
                displacement_m: now - rest,
                tracked: field.states()[k] == MarkerState::Tracked,
            };
        }
        Ok(summary)
    }

    /// The underlying tracker (its field in pixels).
    pub fn tracker(&self) -> &MarkerTracker {
        &self.tracker
    }

    /// A pixel position as pad coordinates, metres.
    pub fn to_pad(&self, p: [f64; 2]) -> Vector2<f64> {
        let (cx, cy) = (
            0.5 * (self.width as f64 - 1.0),
            0.5 * (self.height as f64 - 1.0),
        );
        Vector2::new((p[0] - cx) * self.pixel_m, (cy - p[1]) * self.pixel_m)
    }
}
