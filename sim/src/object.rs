//! Object properties the world simulates.

use crate::error::SimError;
use serde::{Deserialize, Serialize};

fn default_poisson() -> f64 {
    0.45
}

/// A typical plastic's √(k ρ c), W s^½ m⁻² K⁻¹ (k 0.2 W/(m K), ρ 1000 kg/m³,
/// c 1800 J/(kg K)): objects that do not say theirs feel like plastic.
pub const DEFAULT_THERMAL_EFFUSIVITY: f64 = 600.0;

fn default_effusivity() -> f64 {
    DEFAULT_THERMAL_EFFUSIVITY
}

/// Default Stribeck speed v_s of an object against a pad, m/s: assumed (no
/// measurement for elastomer pads on these materials; the value of the LuGre
/// paper's example mechanism, Canudas de Wit et al. 1995), and swept in every
/// experiment's friction sensitivity run.
pub const DEFAULT_STRIBECK_SPEED_M_PER_S: f64 = 1.0e-3;

fn default_stribeck() -> f64 {
    DEFAULT_STRIBECK_SPEED_M_PER_S
}

/// The physical range a catalog value must lie in, with its unit.
///
/// The ranges of [`ObjectSpec`]'s fields are its associated constants
/// ([`ObjectSpec::MASS_KG`], …); each covers every object of the built-in
/// catalogs with a wide margin and refuses values no graspable object has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalRange {
    /// Smallest allowed value, in `unit`.
    pub min: f64,
    /// Largest allowed value, in `unit`.
    pub max: f64,
    /// Whether `min` itself is refused.
    pub min_exclusive: bool,
    /// Whether `max` itself is refused.
    pub max_exclusive: bool,
    /// The unit, for messages (empty: dimensionless).
    pub unit: &'static str,
}

impl PhysicalRange {
    /// [min, max] in `unit`.
    pub const fn closed(min: f64, max: f64, unit: &'static str) -> Self {
        PhysicalRange {
            min,
            max,
            min_exclusive: false,
            max_exclusive: false,
            unit,
        }
    }

    /// The same range without its lower end: (min, max].
    pub const fn above_min(self) -> Self {
        PhysicalRange {
            min_exclusive: true,
            ..self
        }
    }

    /// The same range without its upper end: [min, max).
    pub const fn below_max(self) -> Self {
        PhysicalRange {
            max_exclusive: true,
            ..self
        }
    }

    /// Whether `v` lies in the range (NaN never does).
    pub fn allows(&self, v: f64) -> bool {
        let above = if self.min_exclusive {
            v > self.min
        } else {
            v >= self.min
        };
        let below = if self.max_exclusive {
            v < self.max
        } else {
            v <= self.max
        };
        above && below
    }

    /// The range as text: `[1e-6, 100] kg`, `[0, 0.5)`.
    pub fn text(&self) -> String {
        format!(
            "{}{}, {}{}{}{}",
            if self.min_exclusive { "(" } else { "[" },
            self.min,
            self.max,
            if self.max_exclusive { ")" } else { "]" },
            if self.unit.is_empty() { "" } else { " " },
            self.unit
        )
    }

    /// `Ok` if `v` lies in the range, else the message for `key`.
    pub(crate) fn check(&self, key: &'static str, v: f64) -> Result<(), (&'static str, String)> {
        if self.allows(v) {
            Ok(())
        } else {
            Err((key, format!("{} is outside {}", shown(v), self.text())))
        }
    }
}

/// A value as a message shows it: plain in [1e-4, 1e6), else scientific
/// (`1e308`, not 309 digits).
fn shown(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A graspable object, as written in a catalog. Every value is SI and must lie in
/// the physical range its field names (checked by [`ObjectSpec::check`] when a
/// catalog is read and when a world is built).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// Name used on the command line (`--object`); not empty.
    pub name: String,
    /// Mass in kilograms, in [`ObjectSpec::MASS_KG`] = [1e-6, 100] kg.
    pub mass_kg: f64,
    /// Distance between the two grasped faces in metres, in
    /// [`ObjectSpec::WIDTH_M`] = [5e-4, 1] m.
    pub width_m: f64,
    /// Local radius of curvature at the grasp in metres, in
    /// [`ObjectSpec::RADIUS_M`] = [1e-4, 10] m, or `inf` for flat faces.
    pub radius_m: f64,
    /// Elastic modulus E in pascals, in [`ObjectSpec::ELASTIC_MODULUS_PA`] =
    /// [100, 1e12] Pa.
    pub elastic_modulus_pa: f64,
    /// Poisson ratio ν (default 0.45), in [`ObjectSpec::POISSON_RATIO`] = [0, 0.5).
    #[serde(default = "default_poisson")]
    pub poisson_ratio: f64,
    /// Static friction coefficient μ against the finger pad, in
    /// [`ObjectSpec::FRICTION_STATIC`] = (0, 3].
    pub friction_static: f64,
    /// Kinetic friction coefficient μ_k, in (0, μ] (never above the static one).
    pub friction_kinetic: f64,
    /// Stribeck speed v_s, m/s (default [`DEFAULT_STRIBECK_SPEED_M_PER_S`]): the
    /// sliding speed over which friction falls from μ_s to μ_k
    /// (see [`crate::friction`]), in [`ObjectSpec::STRIBECK_SPEED_M_PER_S`] = [1e-6, 1] m/s.
    #[serde(default = "default_stribeck")]
    pub stribeck_speed_m_per_s: f64,
    /// Interfacial shear strength τ in pascals (paper 003 eq 1; default 0), in
    /// [`ObjectSpec::SHEAR_STRENGTH_PA`] = [0, 1e6] Pa.
    #[serde(default)]
    pub shear_strength_pa: f64,
    /// Normal force per finger at which the object breaks, newtons (none:
    /// unbreakable), in [`ObjectSpec::FORCE_LIMIT_N`] = (0, 1e4] N.
    #[serde(default)]
    pub break_force_n: Option<f64>,
    /// Normal force per finger above which the object deforms permanently, newtons
    /// (perfectly plastic; none: elastic), in [`ObjectSpec::FORCE_LIMIT_N`] = (0, 1e4] N.
    #[serde(default)]
    pub yield_force_n: Option<f64>,
    /// Horizontal offset of the centre of mass from the grasp axis, metres (default 0),
    /// in [`ObjectSpec::COM_OFFSET_M`] = [−1, 1] m: the weight then twists the object
    /// about the closing axis.
    #[serde(default)]
    pub com_offset_m: f64,
    /// Extent of the object along the pads (its height when grasped from the
    /// sides), metres (none: `width_m`, a roundish object), in
    /// [`ObjectSpec::HEIGHT_M`] = [5e-4, 10] m. The pads grasp it at mid-height, so
    /// they slide off its end after half of it.
    #[serde(default)]
    pub height_m: Option<f64>,
    /// Mass of free liquid inside, kilograms (part of `mass_kg`; default 0), in
    /// [0, `mass_kg`]: it sloshes ([`crate::slosh`]) when the grasp tilts.
    #[serde(default)]
    pub liquid_mass_kg: f64,
    /// Thermal effusivity √(k ρ c) of the surface, W s^½ m⁻² K⁻¹ (default
    /// [`DEFAULT_THERMAL_EFFUSIVITY`], a plastic), in
    /// [`ObjectSpec::THERMAL_EFFUSIVITY`] = [1, 1e5]: what a warm thermal sensor
    /// such as the BioTac's thermistor feels of the material.
    #[serde(default = "default_effusivity")]
    pub thermal_effusivity: f64,
    /// Class label used by classifiers and experiments (material such as "metal",
    /// hardness, produce class); empty if none.
    #[serde(default)]
    pub class: String,
    /// Where the values come from (paper, measurement, assumption).
    #[serde(default)]
    pub source: String,
}

impl ObjectSpec {
    /// Range of `mass_kg`: 1 mg to 100 kg (the built-in catalogs: 2 g to 350 g).
    pub const MASS_KG: PhysicalRange = PhysicalRange::closed(1e-6, 100.0, "kg");
    /// Range of `width_m`: 0.5 mm to 1 m (the built-in catalogs: 4 mm to 110 mm;
    /// a hand's open width limits it further when a world is built).
    pub const WIDTH_M: PhysicalRange = PhysicalRange::closed(5e-4, 1.0, "m");
    /// Range of a finite `radius_m`: 0.1 mm to 10 m (the built-in catalogs: 9 mm to
    /// 55 mm, and flat faces written `inf`).
    pub const RADIUS_M: PhysicalRange = PhysicalRange::closed(1e-4, 10.0, "m");
    /// Range of `elastic_modulus_pa`: 100 Pa (softer than any gel) to 1 TPa
    /// (diamond); the built-in catalogs: 20 kPa (bread) to 50 GPa (a mug).
    pub const ELASTIC_MODULUS_PA: PhysicalRange = PhysicalRange::closed(1e2, 1e12, "Pa");
    /// Range of `poisson_ratio`: [0, 0.5) (0.5 is incompressible and has no Hertz
    /// solution; the built-in catalogs: 0.2 to 0.45).
    pub const POISSON_RATIO: PhysicalRange = PhysicalRange::closed(0.0, 0.5, "").below_max();
    /// Range of `friction_static`: (0, 3] (the built-in catalogs: 0.2 to 1.16).
    pub const FRICTION_STATIC: PhysicalRange = PhysicalRange::closed(0.0, 3.0, "").above_min();
    /// Range of `stribeck_speed_m_per_s`: 1 µm/s to 1 m/s.
    pub const STRIBECK_SPEED_M_PER_S: PhysicalRange = PhysicalRange::closed(1e-6, 1.0, "m/s");
    /// Range of `shear_strength_pa`: 0 to 1 MPa (the built-in catalogs: 0 to 6.6 kPa).
    pub const SHEAR_STRENGTH_PA: PhysicalRange = PhysicalRange::closed(0.0, 1e6, "Pa");
    /// Range of `break_force_n` and `yield_force_n` when set: (0, 10 kN] (the
    /// built-in catalogs: 0.18 N to 12 N).
    pub const FORCE_LIMIT_N: PhysicalRange = PhysicalRange::closed(0.0, 1e4, "N").above_min();
    /// Range of `height_m` when set: 0.5 mm to 10 m.
    pub const HEIGHT_M: PhysicalRange = PhysicalRange::closed(5e-4, 10.0, "m");
    /// Range of `com_offset_m`: ±1 m (the built-in catalogs: 0).
    pub const COM_OFFSET_M: PhysicalRange = PhysicalRange::closed(-1.0, 1.0, "m");
    /// Range of `thermal_effusivity`, W s^½ m⁻² K⁻¹: 1 (below still air's 5) to
    /// 1e5 (above copper's 37 000); the built-in catalogs: 30 to 24 000.
    pub const THERMAL_EFFUSIVITY: PhysicalRange =
        PhysicalRange::closed(1.0, 1e5, "W s^1/2 m^-2 K^-1");

    /// A 150 g apple-like sphere, the simulator's default object.
    ///
    /// Values are assumptions of order-of-magnitude realism, not measurements:
    /// apple flesh moduli of a few MPa and μ ≈ 0.6 against silicone are typical.
    pub fn default_apple() -> Self {
        ObjectSpec {
            name: "apple".into(),
            mass_kg: 0.15,
            width_m: 0.07,
            radius_m: 0.035,
            elastic_modulus_pa: 3.0e6,
            poisson_ratio: 0.35,
            friction_static: 0.6,
            friction_kinetic: 0.5,
            stribeck_speed_m_per_s: DEFAULT_STRIBECK_SPEED_M_PER_S,
            shear_strength_pa: 0.0,
            break_force_n: None,
            yield_force_n: None,
            com_offset_m: 0.0,
            height_m: None,
            liquid_mass_kg: 0.0,
            // Fruit is mostly water: k 0.5 W/(m K), ρ 1000 kg/m³, c 3600 J/(kg K).
            thermal_effusivity: 1350.0,
            class: String::new(),
            source: "assumption: typical apple size, mass and flesh modulus".into(),
        }
    }

    /// Check every property lies in its physical range; `origin` names where it came from.
    pub fn validate(&self, origin: &str) -> Result<(), SimError> {
        self.check().map_err(|(key, why)| SimError::InvalidObject {
            origin: origin.to_string(),
            object: self.name.clone(),
            key: key.to_string(),
            why,
        })
    }

    /// The offending key and why, if a property is outside its physical range
    /// (NaN and infinities included; only `radius_m` may be `inf`).
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if self.name.trim().is_empty() {
            return Err(("name", "must not be empty".into()));
        }
        Self::MASS_KG.check("mass_kg", self.mass_kg)?;
        Self::WIDTH_M.check("width_m", self.width_m)?;
        if self.radius_m != f64::INFINITY {
            Self::RADIUS_M
                .check("radius_m", self.radius_m)
                .map_err(|(key, why)| (key, format!("{why}, or inf for a flat face")))?;
        }
        Self::ELASTIC_MODULUS_PA.check("elastic_modulus_pa", self.elastic_modulus_pa)?;
        Self::POISSON_RATIO.check("poisson_ratio", self.poisson_ratio)?;
        Self::FRICTION_STATIC.check("friction_static", self.friction_static)?;
        if !(self.friction_kinetic > 0.0 && self.friction_kinetic <= self.friction_static) {
            return Err((
                "friction_kinetic",
                format!(
                    "{} must be in (0, friction_static = {}]",
                    self.friction_kinetic, self.friction_static
                ),
            ));
        }
        Self::STRIBECK_SPEED_M_PER_S
            .check("stribeck_speed_m_per_s", self.stribeck_speed_m_per_s)?;
        Self::SHEAR_STRENGTH_PA.check("shear_strength_pa", self.shear_strength_pa)?;
        for (key, v) in [
            ("break_force_n", self.break_force_n),
            ("yield_force_n", self.yield_force_n),
        ] {
            if let Some(f) = v {
                Self::FORCE_LIMIT_N.check(key, f)?;
            }
        }
        Self::COM_OFFSET_M.check("com_offset_m", self.com_offset_m)?;
        if let Some(h) = self.height_m {
            Self::HEIGHT_M.check("height_m", h)?;
        }
        if !(self.liquid_mass_kg.is_finite() && (0.0..=self.mass_kg).contains(&self.liquid_mass_kg))
        {
            return Err((
                "liquid_mass_kg",
                format!(
                    "{} must be in [0, mass_kg = {}]",
                    self.liquid_mass_kg, self.mass_kg
                ),
            ));
        }
        Self::THERMAL_EFFUSIVITY.check("thermal_effusivity", self.thermal_effusivity)?;
        Ok(())
    }

    /// The object's extent along the pads, metres: `height_m`, else `width_m`.
    pub fn height_along_pads_m(&self) -> f64 {
        self.height_m.unwrap_or(self.width_m)
    }

    /// Weight m g in newtons.
    pub fn weight_n(&self) -> f64 {
        self.mass_kg * crate::GRAVITY_M_PER_S2
    }
}
