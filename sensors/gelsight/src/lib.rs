//! # gentlegrip-gelsight
//!
//! The GelSight Mini optical tactile sensor of papers 002
//! (*slip-aware-handling-gelsight-vit*: GelSight Mini on a Robotiq Hand-E)
//! and 003 (*how-firm-should-a-grasp-be*: GelSight Mini on each jaw). A
//! camera looks through a clear window at a soft gel whose inner face is lit by
//! three coloured lights; a contact's shape shows as colour (the surface
//! normals under the lights), and a grid of dark markers printed on the gel
//! shows how its surface moves sideways.
//!
//! - [`GelRenderer`] renders one 320 × 240 RGB frame per contact, with
//!   the true marker positions and the contact mask as ground truth:
//!   - the gel's height map from the contact (Hertz, [`gel`]);
//!   - Lambertian shading under three coloured lights ([`render`] states the
//!     law and its source);
//!   - markers moved by normal spreading and by the Cattaneo–Mindlin traction
//!     field (stick zone rigid with the object, slip annulus lagging, all of
//!     the contact dragged in gross slip);
//!   - vignetting, blur and camera noise.
//! - [`SimGelSight`] (`sim_gelsight`) is the pipeline sensor: every 1/25 s it
//!   renders each finger's frame from the simulator's contact state, tracks
//!   its markers with `gentlegrip-marker-tracker` (reference: the untouched
//!   gel at start) and fills the [`gentlegrip_core::TactileFrame`]'s images and
//!   markers (pad frame, metres; `tracked == false` for lost or merged ones).
//!
//! - [`camera`]: real frames — the [`camera::GelSightCamera`] trait, a folder
//!   of PNG frames, and a V4L2 camera (feature `v4l2`).
//!
//! Parameters, with units, defaults and sources: [`GelSightModel`].

pub mod camera;
mod frame_tracker;
pub mod gel;
mod model;
pub mod render;
mod sensor;

pub use frame_tracker::FrameTracker;
pub use model::{GelSightModel, MarkerSource};
pub use render::{GelRenderer, RenderError};
pub use sensor::{SimGelSight, tracker_config};

gentlegrip_core::register_plugin!(GelSightModel, kind: Sensor, name: "sim_gelsight",
    paper: "slip-aware-handling-gelsight-vit (§1.3, §2: GelSight Mini, 7 × 9 markers); how-firm-should-a-grasp-be (§6)",
    equation: "Hertz height map h(r) (Johnson eq 3.42); RGB = L·[α + (1 − α)·max(0, n·l_k)/sin e]; markers moved by 3da/(8t) spreading and the Cerruti response to the Cattaneo–Mindlin traction, c = a(1 − Q/T)^{1/3}",
    summary: "simulated GelSight Mini: 320 × 240 RGB frames at 25 fps and tracked markers per finger",
    params: GelSightModel::PARAMS);
