//! Rendering one GelSight frame from one contact: the gel's height map shaded
//! by three coloured lights, dark markers where the surface carried them,
//! vignetting, optical blur and camera noise.
//!
//! **Shading law.** Lambertian reflection of three directional lights, one per
//! colour channel, at azimuths 120° apart and a common elevation e, plus
//! ambient light: channel k = L·[α + (1 − α)·max(0, n·l_k)/sin e], so a flat gel
//! shows L in every channel and a slope toward light k brightens channel k.
//! This is the Phong-without-highlights model GelSight simulators use (Gomes,
//! Wilson & Luo, "GelSight Simulation for Sim2Real Learning", ICRA ViTac
//! workshop 2019); a calibrated sensor replaces it with a measured
//! normal-to-colour lookup. The normal n comes from the height map's gradient,
//! the surface pressed toward the camera.
//!
//! **Optics.** Vignetting 1 − v·(ρ/ρ_corner)² from the frame's centre; a
//! 3-tap separable Gaussian blur of width `blur_sigma_px`; Gaussian noise of
//! `noise_std` per channel (drawn once into a table, read from a random offset
//! each frame), then rounding to 8 bits.
//!
//! **Cost.** Pixels where the height map's slope is below 10⁻⁴ keep the flat
//! shading without computing a normal; every buffer is allocated at
//! construction, so a frame allocates nothing.

use crate::gel::{GelContact, TangentialShape};
use crate::model::GelSightModel;
use gentlegrip_core::FingerContact;
use nalgebra::Vector2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Entries of the noise table (more than one 320 × 240 RGB frame's channels; a
/// power of two, so the index wraps with a mask).
const NOISE_TABLE: usize = 1 << 18;
/// Entries of the per-frame radial slope table.
const SLOPE_TABLE: usize = 2048;
/// Slopes below this leave a pixel's shading flat.
const FLAT_SLOPE: f64 = 1e-4;
/// A marker's dark spot is drawn out to this many σ.
const MARKER_REACH_SIGMA: f64 = 4.0;

/// Why a frame could not be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// An output buffer of the wrong length.
    #[error("{what} buffer of {got} where {expected} were expected")]
    WrongSize {
        /// Which buffer.
        what: &'static str,
        /// Length expected.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A contact with a non-finite or negative value.
    #[error("contact state with a non-finite or negative {field}")]
    InvalidContact {
        /// The offending field.
        field: &'static str,
    },
}

/// Renders a GelSight frame per contact; owns every buffer a frame needs.
#[derive(Debug, Clone)]
pub struct GelRenderer {
    model: GelSightModel,
    shape: TangentialShape,
    rest_px: Vec<[f64; 2]>,
    lights: [[f32; 3]; 3],
    vignette: Vec<f32>,
    marker_map: Vec<f32>,
    shade: Vec<f32>,
    blurred: Vec<f32>,
    noise: Vec<f32>,
    slope: Vec<f64>,
    rng: ChaCha8Rng,
}

impl GelRenderer {
    /// A renderer for `model`, its noise seeded with `seed`. Allocates every buffer.
    pub fn new(model: &GelSightModel, seed: u64) -> Self {
        let (w, h) = (model.width_px, model.height_px);
        let e = model.light_elevation_deg.to_radians();
        let lights = [-90.0f64, 30.0, 150.0].map(|az: f64| {
            let az = az.to_radians();
            [
                (e.cos() * az.cos()) as f32,
                (e.cos() * az.sin()) as f32,
                e.sin() as f32,
            ]
        });
        let (cx, cy) = centre(w, h);
        let corner2 = cx * cx + cy * cy;
        let vignette = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f64 - cx, (i / w) as f64 - cy);
                (1.0 - model.vignetting * (x * x + y * y) / corner2) as f32
            })
            .collect();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let noise = (0..NOISE_TABLE)
            .map(|_| rng.sample::<f64, _>(StandardNormal) as f32)
            .collect();
        GelRenderer {
            model: model.clone(),
            shape: TangentialShape::new(model.gel_poisson_ratio),
            rest_px: rest_grid(model),
            lights,
            vignette,
            marker_map: vec![1.0; w * h],
            shade: vec![0.0; 3 * w * h],
            blurred: vec![0.0; 3 * w * h],
            noise,
            slope: vec![0.0; SLOPE_TABLE],
            rng,
        }
    }

    /// The parameters.
    pub fn model(&self) -> &GelSightModel {
        &self.model
    }

    /// Rest positions of the markers, pixels (x right, y down), row by row.
    pub fn rest_markers_px(&self) -> &[[f64; 2]] {
        &self.rest_px
    }

    /// Bytes of one RGB frame.
    pub fn frame_bytes(&self) -> usize {
        3 * self.model.width_px * self.model.height_px
    }

    /// Where each marker is under `contact`, pixels: rest position plus the
    /// gel's normal spreading and Cattaneo–Mindlin tangential displacement.
    /// Allocation-free.
    pub fn true_markers_px(
        &self,
        contact: &FingerContact,
        markers_px: &mut [[f64; 2]],
    ) -> Result<(), RenderError> {
        check_len("marker", self.rest_px.len(), markers_px.len())?;
        let gel = gel_contact(contact)?;
        let pix = self.model.pixel_m();
        let (cx, cy) = centre(self.model.width_px, self.model.height_px);
        for (out, rest) in markers_px.iter_mut().zip(&self.rest_px) {
            let p = Vector2::new((rest[0] - cx) * pix, (cy - rest[1]) * pix);
            let q = p - contact.location_m;
            let r = q.norm();
            let mut d = gel.tangential_m(q, &self.shape);
            if r > 0.0 {
                d += q * (gel.spreading_m(r, self.model.gel_thickness_m) / r);
            }
            *out = [rest[0] + d.x / pix, rest[1] - d.y / pix];
        }
        Ok(())
    }

    /// Which pixels lie inside the contact (r < a), row-major. Allocation-free.
    pub fn contact_mask(
        &self,
        contact: &FingerContact,
        mask: &mut [bool],
    ) -> Result<(), RenderError> {
        let (w, h) = (self.model.width_px, self.model.height_px);
        check_len("mask", w * h, mask.len())?;
        let gel = gel_contact(contact)?;
        let pix = self.model.pixel_m();
        let (cx, cy) = centre(w, h);
        let a2 = gel.radius_m * gel.radius_m;
        for (i, m) in mask.iter_mut().enumerate() {
            let q = Vector2::new(((i % w) as f64 - cx) * pix, (cy - (i / w) as f64) * pix)
                - contact.location_m;
            *m = gel.touches() && q.norm_squared() < a2;
        }
        Ok(())
    }

    /// Render the RGB frame (row-major, 3 bytes per pixel) of `contact` into
    /// `rgb`, and the true marker positions into `markers_px`. Allocation-free.
    pub fn render(
        &mut self,
        contact: &FingerContact,
        rgb: &mut [u8],
        markers_px: &mut [[f64; 2]],
    ) -> Result<(), RenderError> {
        check_len("image", self.frame_bytes(), rgb.len())?;
        self.true_markers_px(contact, markers_px)?;
        let gel = gel_contact(contact)?;
        self.draw_markers(markers_px);
        self.shade(&gel, contact.location_m);
        self.blur();
        let offset = self.rng.random_range(0..NOISE_TABLE);
        let sd = self.model.noise_std as f32;
        for (k, (out, v)) in rgb.iter_mut().zip(&self.blurred).enumerate() {
            let n = self.noise[(offset + k) & (NOISE_TABLE - 1)];
            *out = (v + sd * n).round().clamp(0.0, 255.0) as u8;
        }
        Ok(())
    }

    fn draw_markers(&mut self, markers_px: &[[f64; 2]]) {
        let (w, h) = (self.model.width_px, self.model.height_px);
        self.marker_map.fill(1.0);
        let sigma = self.model.marker_sigma_m / self.model.pixel_m();
        let reach = MARKER_REACH_SIGMA * sigma;
        let two_s2 = 2.0 * sigma * sigma;
        let dark = self.model.marker_darkness;
        for &[mx, my] in markers_px {
            if !(mx > -reach && my > -reach && mx < w as f64 + reach && my < h as f64 + reach) {
                continue;
            }
            let x0 = (mx - reach).floor().max(0.0) as usize;
            let y0 = (my - reach).floor().max(0.0) as usize;
            let x1 = ((mx + reach).ceil() as usize).min(w - 1);
            let y1 = ((my + reach).ceil() as usize).min(h - 1);
            for y in y0..=y1 {
                let dy2 = (y as f64 - my).powi(2);
                for x in x0..=x1 {
                    let r2 = (x as f64 - mx).powi(2) + dy2;
                    self.marker_map[y * w + x] *= (1.0 - dark * (-r2 / two_s2).exp()) as f32;
                }
            }
        }
    }

    fn shade(&mut self, gel: &GelContact, location_m: Vector2<f64>) {
        let m = &self.model;
        let (w, h) = (m.width_px, m.height_px);
        let pix = m.pixel_m();
        let (cx, cy) = centre(w, h);
        // The radial slope table, uniform in r², out to the farthest corner.
        let corners = [
            (0.0, 0.0),
            (w as f64, 0.0),
            (0.0, h as f64),
            (w as f64, h as f64),
        ];
        let r2_max = corners
            .iter()
            .map(|&(x, y)| {
                (Vector2::new((x - cx) * pix, (cy - y) * pix) - location_m).norm_squared()
            })
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let step = r2_max / (SLOPE_TABLE - 1) as f64;
        let mut reach2 = 0.0;
        for (k, s) in self.slope.iter_mut().enumerate() {
            let r2 = k as f64 * step;
            *s = gel.slope_over_r(r2.sqrt());
            if (*s * r2.sqrt()).abs() >= FLAT_SLOPE {
                reach2 = r2 + step;
            }
        }
        let (alpha, sin_e) = (
            m.ambient as f32,
            m.light_elevation_deg.to_radians().sin() as f32,
        );
        let level = m.flat_level as f32;
        let channel = |dot: f32| level * (alpha + (1.0 - alpha) * dot.max(0.0) / sin_e);
        let flat = channel(sin_e);
        for y in 0..h {
            let qy = (cy - y as f64) * pix - location_m.y;
            for x in 0..w {
                let i = y * w + x;
                let light = self.vignette[i] * self.marker_map[i];
                let qx = (x as f64 - cx) * pix - location_m.x;
                let r2 = qx * qx + qy * qy;
                let out = &mut self.shade[3 * i..3 * i + 3];
                if r2 >= reach2 {
                    out.fill(flat * light);
                    continue;
                }
                let t = r2 / step;
                let k = (t as usize).min(SLOPE_TABLE - 2);
                let f = t - k as f64;
                let g = self.slope[k] * (1.0 - f) + self.slope[k + 1] * f;
                // Gradient of the height toward the camera, image axes (y down).
                let (hx, hy) = ((g * qx) as f32, (-g * qy) as f32);
                let inv = 1.0 / (1.0 + hx * hx + hy * hy).sqrt();
                let n = [-hx * inv, -hy * inv, inv];
                for (o, l) in out.iter_mut().zip(&self.lights) {
                    *o = channel(n[0] * l[0] + n[1] * l[1] + n[2] * l[2]) * light;
                }
            }
        }
    }

    fn blur(&mut self) {
        let (w, h) = (self.model.width_px, self.model.height_px);
        let s = self.model.blur_sigma_px;
        if s <= 0.0 {
            self.blurred.copy_from_slice(&self.shade);
            return;
        }
        let side = (-1.0 / (2.0 * s * s)).exp();
        let (ws, wc) = (
            (side / (1.0 + 2.0 * side)) as f32,
            (1.0 / (1.0 + 2.0 * side)) as f32,
        );
        // Rows into `blurred`, then columns back into `shade`, then copy.
        for y in 0..h {
            for x in 0..w {
                let (l, r) = (x.saturating_sub(1), (x + 1).min(w - 1));
                for c in 0..3 {
                    let at = |xx: usize| self.shade[3 * (y * w + xx) + c];
                    self.blurred[3 * (y * w + x) + c] = wc * at(x) + ws * (at(l) + at(r));
                }
            }
        }
        for y in 0..h {
            let (u, d) = (y.saturating_sub(1), (y + 1).min(h - 1));
            for k in 0..3 * w {
                let at = |yy: usize| self.blurred[3 * yy * w + k];
                self.shade[3 * y * w + k] = wc * at(y) + ws * (at(u) + at(d));
            }
        }
        self.blurred.copy_from_slice(&self.shade);
    }
}

/// The frame's centre in pixel coordinates (pixel centres at integers).
fn centre(w: usize, h: usize) -> (f64, f64) {
    (0.5 * (w as f64 - 1.0), 0.5 * (h as f64 - 1.0))
}

/// The rest grid, centred, row by row (image y down).
fn rest_grid(m: &GelSightModel) -> Vec<[f64; 2]> {
    let pitch = m.marker_pitch_m / m.pixel_m();
    let (cx, cy) = centre(m.width_px, m.height_px);
    let x0 = cx - 0.5 * pitch * (m.marker_cols as f64 - 1.0);
    let y0 = cy - 0.5 * pitch * (m.marker_rows as f64 - 1.0);
    (0..m.marker_rows)
        .flat_map(|r| {
            (0..m.marker_cols).map(move |c| [x0 + pitch * c as f64, y0 + pitch * r as f64])
        })
        .collect()
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), RenderError> {
    if expected == got {
        Ok(())
    } else {
        Err(RenderError::WrongSize {
            what,
            expected,
            got,
        })
    }
}

/// The gel's view of a contact, checked.
fn gel_contact(c: &FingerContact) -> Result<GelContact, RenderError> {
    let finite_non_negative = |v: f64| v.is_finite() && v >= 0.0;
    if !finite_non_negative(c.contact_radius_m) {
        return Err(RenderError::InvalidContact {
            field: "contact_radius_m",
        });
    }
    if !finite_non_negative(c.pad_indentation_m) {
        return Err(RenderError::InvalidContact {
            field: "pad_indentation_m",
        });
    }
    if !(c.shear_displacement_m.iter().all(|v| v.is_finite())
        && c.location_m.iter().all(|v| v.is_finite())
        && c.load_ratio.is_finite())
    {
        return Err(RenderError::InvalidContact {
            field: "shear_displacement_m, location_m or load_ratio",
        });
    }
    // The gel shows its own depression, not the object's: a soft object
    // flattens against the gel and leaves a shallow, wide print.
    let touching = c.in_contact && c.contact_radius_m > 0.0 && c.pad_indentation_m > 0.0;
    Ok(GelContact {
        radius_m: if touching { c.contact_radius_m } else { 0.0 },
        indentation_m: if touching { c.pad_indentation_m } else { 0.0 },
        shear_m: c.shear_displacement_m,
        load_ratio: c.load_ratio,
    })
}
