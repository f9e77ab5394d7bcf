//! # gentlegrip-biotac
//!
//! BioTac fingertips as in *multi-finger-biotac-force-control* (paper 004): per
//! finger 19 impedance electrodes (E1…E19), the fluid pressure Pdc and its
//! vibration Pac, and the temperature Tdc and its change Tac, at 100 Hz, all in
//! raw 12-bit counts.
//!
//! [`SimBioTac`] (`sim_biotac`) reads the simulator's contact state through a
//! phenomenological model (every constant an assumption of plausible magnitude):
//! - electrode i drops below its rest value by `electrode_gain_counts_per_n` · F ·
//!   exp(−|xᵢ − c|² / 2σ²), with c the contact centre and σ = max(a, 3 mm) — the skin
//!   compresses the fluid over electrodes near the contact, so their impedance falls;
//! - Pdc rises by `pdc_gain_counts_per_n` · F;
//! - Pac is centred at 2048 and vibrates with amplitude `pac_gain_counts_per_m_per_s`
//!   · |slip velocity| (slip excites skin vibration);
//! - Tdc falls while in contact, with time constant 5 s, by `contact_cooling_counts`
//!   · e / (e + e_skin): the warm core loses heat into the object at a rate set by
//!   the two surfaces' thermal effusivities (two semi-infinite bodies in contact;
//!   e the object's, from the contact state, `skin_effusivity` the silicone's), so
//!   metal (e ≈ 10⁴) cools it almost fully, plastic (≈ 600) half, foam (≈ 40)
//!   hardly; Tac is the change per sample, ×100, about 2048;
//! - Gaussian noise on every channel; values clamped to 0–4095.
//!
//! Electrode positions ([`ELECTRODES_M`]) approximate the BioTac's face layout.
//!
//! **Tactile image (paper 004 §3.2, Fig 5).** The 19 electrodes sit on an 8 × 5
//! pixel grid ([`IMAGE_PIXELS`], rows along the finger from the tip, columns across
//! it), derived from [`ELECTRODES_M`] at a 3 mm pitch; the sensor declares it in its
//! spec ([`tactile_grid`]) and an estimator fills the 21 empty pixels with the mean
//! of their non-empty neighbours ([`gentlegrip_core::ImageFill`]):
//!
//! ```text
//!  .   .  E7   .   .
//! E1   .  E8   .  E13
//! E2   .   .   .  E14
//! E3  E6  E9  E12 E15
//!  .   .  E10  .   .
//! E4   .  E11  .  E16
//!  .  E5   .  E17  .
//!  .  E18  .  E19  .
//! ```

use gentlegrip_core::registry::ParamSpec;
use gentlegrip_core::{
    ContactFeed, ElectrodeGrid, ErrorKind, FeedSampler, Lifecycle, ReadStatus, SensorSpec,
    StageError, StartContext, TactileFrame, TactileSensor, Time,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

/// Electrodes per BioTac.
pub const ELECTRODES: usize = 19;

/// Approximate electrode positions on the fingertip face, (x lateral, y along the
/// finger) in metres from the tip's centre; an assumption of the published layout's shape.
pub const ELECTRODES_M: [(f64, f64); ELECTRODES] = [
    (-0.006, 0.008),
    (-0.006, 0.004),
    (-0.006, 0.000),
    (-0.006, -0.004),
    (-0.004, -0.008),
    (-0.002, 0.002),
    (0.000, 0.010),
    (0.000, 0.006),
    (0.000, 0.002),
    (0.000, -0.002),
    (0.000, -0.006),
    (0.002, 0.002),
    (0.006, 0.008),
    (0.006, 0.004),
    (0.006, 0.000),
    (0.006, -0.004),
    (0.004, -0.008),
    (-0.003, -0.011),
    (0.003, -0.011),
];

/// Rows of the tactile image (along the finger).
pub const IMAGE_ROWS: usize = 8;
/// Columns of the tactile image (across the finger).
pub const IMAGE_COLS: usize = 5;
/// Pixel (row, column) of each electrode E1…E19 on the 8 × 5 tactile image.
pub const IMAGE_PIXELS: [(usize, usize); ELECTRODES] = [
    (1, 0),
    (2, 0),
    (3, 0),
    (5, 0),
    (6, 1),
    (3, 1),
    (0, 2),
    (1, 2),
    (3, 2),
    (4, 2),
    (5, 2),
    (3, 3),
    (1, 4),
    (2, 4),
    (3, 4),
    (5, 4),
    (6, 3),
    (7, 1),
    (7, 3),
];
/// Distance between neighbouring pixel centres, m.
pub const IMAGE_PITCH_M: f64 = 0.003;

/// The BioTac's tactile-image layout.
pub fn tactile_grid() -> ElectrodeGrid {
    ElectrodeGrid {
        rows: IMAGE_ROWS,
        cols: IMAGE_COLS,
        pixels: IMAGE_PIXELS.to_vec(),
        pitch_m: IMAGE_PITCH_M,
    }
}

/// Parameters of the simulated BioTac.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BioTacModel {
    /// Fingers with a BioTac, from finger 0 (default 3).
    pub fingers: usize,
    /// Sample rate, Hz (default 100 Hz, paper 004).
    pub rate_hz: f64,
    /// Electrode rest value, counts (default 3000).
    pub electrode_rest_counts: f64,
    /// Electrode drop per newton at the contact centre, counts/N (default 120).
    pub electrode_gain_counts_per_n: f64,
    /// Pdc at rest, counts (default 1800).
    pub pdc_rest_counts: f64,
    /// Pdc rise per newton, counts/N (default 60).
    pub pdc_gain_counts_per_n: f64,
    /// Pac vibration per m/s of slip, counts/(m/s) (default 20000).
    pub pac_gain_counts_per_m_per_s: f64,
    /// Tdc at rest, counts (default 2500).
    pub tdc_rest_counts: f64,
    /// Tdc drop after long contact with a perfect heat conductor, counts (default 40).
    pub contact_cooling_counts: f64,
    /// Thermal effusivity of the silicone skin, W s^½ m⁻² K⁻¹ (default 600:
    /// k 0.2 W/(m K), ρ 1100 kg/m³, c 1500 J/(kg K)).
    pub skin_effusivity: f64,
    /// Noise on every channel, counts (default 3).
    pub noise_counts: f64,
}

impl Default for BioTacModel {
    fn default() -> Self {
        BioTacModel {
            fingers: 3,
            rate_hz: 100.0,
            electrode_rest_counts: 3000.0,
            electrode_gain_counts_per_n: 120.0,
            pdc_rest_counts: 1800.0,
            pdc_gain_counts_per_n: 60.0,
            pac_gain_counts_per_m_per_s: 20_000.0,
            tdc_rest_counts: 2500.0,
            contact_cooling_counts: 40.0,
            skin_effusivity: 600.0,
            noise_counts: 3.0,
        }
    }
}

impl BioTacModel {
    /// Parameters with units and ranges.
    pub const PARAMS: &'static [ParamSpec] = &[
        ParamSpec::int(
            "fingers",
            "1",
            3,
            1,
            5,
            "fingers with a BioTac, from finger 0",
        ),
        ParamSpec::float("rate_hz", "Hz", 100.0, 1.0, 10_000.0, "sample rate"),
        ParamSpec::float(
            "electrode_rest_counts",
            "counts",
            3000.0,
            0.0,
            4095.0,
            "electrode rest value",
        ),
        ParamSpec::float(
            "electrode_gain_counts_per_n",
            "counts/N",
            120.0,
            0.0,
            4095.0,
            "electrode drop per newton",
        ),
        ParamSpec::float(
            "pdc_rest_counts",
            "counts",
            1800.0,
            0.0,
            4095.0,
            "Pdc at rest",
        ),
        ParamSpec::float(
            "pdc_gain_counts_per_n",
            "counts/N",
            60.0,
            0.0,
            4095.0,
            "Pdc rise per newton",
        ),
        ParamSpec::float(
            "pac_gain_counts_per_m_per_s",
            "counts/(m/s)",
            20_000.0,
            0.0,
            1e7,
            "Pac vibration per slip speed",
        ),
        ParamSpec::float(
            "tdc_rest_counts",
            "counts",
            2500.0,
            0.0,
            4095.0,
            "Tdc at rest",
        ),
        ParamSpec::float(
            "contact_cooling_counts",
            "counts",
            40.0,
            0.0,
            4095.0,
            "Tdc drop after long contact with a perfect heat conductor",
        ),
        ParamSpec::float(
            "skin_effusivity",
            "W s^1/2 m^-2 K^-1",
            600.0,
            1.0,
            1e6,
            "thermal effusivity of the skin",
        ),
        ParamSpec::float(
            "noise_counts",
            "counts",
            3.0,
            0.0,
            500.0,
            "noise per channel",
        ),
    ];
}

/// The simulated BioTac fingertips (`sim_biotac`).
#[derive(Default)]
pub struct SimBioTac {
    model: BioTacModel,
    live: Option<Live>,
}

struct Live {
    sampler: FeedSampler,
    rng: ChaCha8Rng,
    /// Per finger: Tdc now, counts.
    tdc: [f64; 5],
}

impl From<BioTacModel> for SimBioTac {
    fn from(model: BioTacModel) -> Self {
        SimBioTac { model, live: None }
    }
}

impl<'de> Deserialize<'de> for SimBioTac {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        BioTacModel::deserialize(d).map(Self::from)
    }
}

impl Serialize for SimBioTac {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.model.serialize(s)
    }
}

impl Lifecycle for SimBioTac {
    fn start(&mut self, ctx: &mut StartContext<'_>) -> Result<(), StageError> {
        let feed = ContactFeed::take_from(ctx)?;
        self.live = Some(Live {
            sampler: FeedSampler::new(feed.contacts, self.model.rate_hz),
            rng: ChaCha8Rng::seed_from_u64(feed.noise_seed),
            tdc: [self.model.tdc_rest_counts; 5],
        });
        Ok(())
    }
}

#[typetag::serde(name = "sim_biotac")]
impl TactileSensor for SimBioTac {
    fn spec(&self) -> SensorSpec {
        SensorSpec::new("BioTac (simulated)", self.model.fingers, self.model.rate_hz)
            .with_electrodes(ELECTRODES, 2, 2)
            .with_electrode_grid(tactile_grid())
    }

    fn read(&mut self, now: Time, frame: &mut TactileFrame) -> Result<ReadStatus, StageError> {
        let live = self
            .live
            .as_mut()
            .ok_or(StageError::new(ErrorKind::NotStarted, "sensor not started"))?;
        let period_s = live.sampler.period().as_secs_f64();
        let Some(sample) = live.sampler.sample(now) else {
            return Ok(ReadStatus::NoNewData);
        };
        let m = &self.model;
        if sample.state.fingers.len() < m.fingers || m.fingers > live.tdc.len() {
            return Err(StageError::new(
                ErrorKind::InvalidData,
                "world has fewer fingers than BioTacs",
            ));
        }
        frame.stamp = sample.stamp;
        frame.sequence = sample.sequence;
        let rng = &mut live.rng;
        let mut gauss = move || rng.sample::<f64, _>(StandardNormal);
        let clamp = |x: f64| x.clamp(0.0, 4095.0);
        for (i, c) in sample.state.fingers.iter().take(m.fingers).enumerate() {
            let f = c.normal_force_n.max(0.0);
            let sigma = c.contact_radius_m.max(0.003);
            for (e, value) in frame.electrodes_of_mut(i).iter_mut().enumerate() {
                let (x, y) = ELECTRODES_M[e];
                let r2 = (x - c.location_m.x).powi(2) + (y - c.location_m.y).powi(2);
                let drop = m.electrode_gain_counts_per_n * f * (-r2 / (2.0 * sigma * sigma)).exp();
                *value = clamp(m.electrode_rest_counts - drop + m.noise_counts * gauss());
            }
            let slip = c.slip_velocity_m_per_s.norm();
            // Slip excites a random skin vibration whose amplitude grows with the slip speed.
            let vibration = m.pac_gain_counts_per_m_per_s * slip * gauss();
            let pressures = [
                clamp(m.pdc_rest_counts + m.pdc_gain_counts_per_n * f + m.noise_counts * gauss()),
                clamp(2048.0 + vibration + m.noise_counts * gauss()),
            ];
            let target = if c.in_contact {
                let e = c.thermal_effusivity.max(0.0);
                m.tdc_rest_counts - m.contact_cooling_counts * e / (e + m.skin_effusivity).max(1e-9)
            } else {
                m.tdc_rest_counts
            };
            let before = live.tdc[i];
            live.tdc[i] += (target - before) * (1.0 - (-period_s / 5.0).exp());
            let temperatures = [
                clamp(live.tdc[i] + m.noise_counts * gauss()),
                clamp(2048.0 + 100.0 * (live.tdc[i] - before) + m.noise_counts * gauss()),
            ];
            let base = i * 2;
            frame.pressures[base..base + 2].copy_from_slice(&pressures);
            frame.temperatures[base..base + 2].copy_from_slice(&temperatures);
        }
        Ok(ReadStatus::Fresh)
    }
}

gentlegrip_core::register_plugin!(SimBioTac, kind: Sensor, name: "sim_biotac",
    paper: "multi-finger-biotac-force-control (BioTac: 19 electrodes, Pdc, Pac, Tdc, Tac at 100 Hz)",
    equation: "E_i = E0 − k_e F exp(−|x_i − c|²/2σ²); Pdc = P0 + k_p F; Pac ∝ |v_slip|; in contact Tdc → T0 − c_T e/(e + e_skin), τ = 5 s",
    summary: "simulated BioTac fingertips (raw counts)",
    params: BioTacModel::PARAMS);
