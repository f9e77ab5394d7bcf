//! The plugin registry: one [`PluginDescriptor`] per plugin, collected with `inventory`.
//!
//! A plugin crate registers each of its parameter types with [`crate::register_plugin!`].
//! The linker drops the registrations of a crate nothing references, so every
//! binary and test that needs the full list names each plugin crate
//! (`use some_plugin as _;`); the CLI's registry test asserts the full list.

use serde::Serialize;
use std::fmt;

/// The stage role a plugin fills.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PluginKind {
    /// A [`crate::TactileSensor`].
    Sensor,
    /// A [`crate::ContactEstimator`].
    Estimator,
    /// A [`crate::SlipDetector`].
    Detector,
    /// A [`crate::ForceTarget`].
    Target,
    /// A [`crate::GripController`].
    Controller,
    /// A [`crate::GripperActuator`].
    Actuator,
}

impl PluginKind {
    /// The pipeline-file key of this role (`estimators` is an array of tables).
    pub const fn config_key(self) -> &'static str {
        match self {
            PluginKind::Sensor => "sensor",
            PluginKind::Estimator => "estimators",
            PluginKind::Detector => "detector",
            PluginKind::Target => "target",
            PluginKind::Controller => "controller",
            PluginKind::Actuator => "actuator",
        }
    }
    /// Every kind, in tick order.
    pub const ALL: [PluginKind; 6] = [
        PluginKind::Sensor,
        PluginKind::Estimator,
        PluginKind::Detector,
        PluginKind::Target,
        PluginKind::Controller,
        PluginKind::Actuator,
    ];
}

impl fmt::Display for PluginKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PluginKind::Sensor => "sensor",
            PluginKind::Estimator => "estimator",
            PluginKind::Detector => "slip detector",
            PluginKind::Target => "force target",
            PluginKind::Controller => "controller",
            PluginKind::Actuator => "actuator",
        })
    }
}

/// A parameter's default value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum ParamValue {
    /// A real number.
    Float(f64),
    /// An integer.
    Int(i64),
    /// A flag.
    Bool(bool),
    /// A string (a name, a path, a choice).
    Str(&'static str),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamValue::Float(v) => write!(f, "{v}"),
            ParamValue::Int(v) => write!(f, "{v}"),
            ParamValue::Bool(v) => write!(f, "{v}"),
            ParamValue::Str(v) => write!(f, "\"{v}\""),
        }
    }
}

/// One parameter of a plugin: name as in the pipeline file, unit, default and allowed range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ParamSpec {
    /// Key in the pipeline file.
    pub name: &'static str,
    /// SI unit (or "1" for dimensionless, "" for non-numeric).
    pub unit: &'static str,
    /// Default value.
    pub default: ParamValue,
    /// Smallest allowed value (numbers only; `-inf` if unbounded).
    pub min: f64,
    /// Largest allowed value (numbers only; `inf` if unbounded).
    pub max: f64,
    /// One line on what it does.
    pub doc: &'static str,
}

impl ParamSpec {
    /// A real-valued parameter in `[min, max]`.
    pub const fn float(
        name: &'static str,
        unit: &'static str,
        default: f64,
        min: f64,
        max: f64,
        doc: &'static str,
    ) -> Self {
        ParamSpec {
            name,
            unit,
            default: ParamValue::Float(default),
            min,
            max,
            doc,
        }
    }
    /// An integer parameter in `[min, max]`.
    pub const fn int(
        name: &'static str,
        unit: &'static str,
        default: i64,
        min: i64,
        max: i64,
        doc: &'static str,
    ) -> Self {
        ParamSpec {
            name,
            unit,
            default: ParamValue::Int(default),
            min: min as f64,
            max: max as f64,
            doc,
        }
    }
    /// A flag.
    pub const fn flag(name: &'static str, default: bool, doc: &'static str) -> Self {
        ParamSpec {
            name,
            unit: "",
            default: ParamValue::Bool(default),
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            doc,
        }
    }
    /// A string parameter.
    pub const fn text(name: &'static str, default: &'static str, doc: &'static str) -> Self {
        ParamSpec {
            name,
            unit: "",
            default: ParamValue::Str(default),
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
            doc,
        }
    }
    /// Whether `value` lies in the allowed range.
    pub fn allows(&self, value: f64) -> bool {
        value >= self.min && value <= self.max
    }
    /// The range as text with its unit, for messages.
    pub fn range_text(&self) -> String {
        let unit = if self.unit.is_empty() || self.unit == "1" {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("[{}, {}]{unit}", self.min, self.max)
    }
}

/// Everything the registry knows about one plugin.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PluginDescriptor {
    /// Role in the tick.
    pub kind: PluginKind,
    /// The `type = "..."` name in pipeline files; equals the typetag name.
    pub type_name: &'static str,
    /// The crate that registered it (filled by [`crate::register_plugin!`]).
    pub crate_name: &'static str,
    /// Paper (file name under the papers folder) or "baseline"/"simulator".
    pub paper: &'static str,
    /// Equation, algorithm or section the plugin implements.
    pub equation: &'static str,
    /// One line on what it does.
    pub summary: &'static str,
    /// Parameters with defaults and units.
    pub params: &'static [ParamSpec],
    /// The plugin's default configuration as a TOML table (without the `type` key).
    #[serde(skip)]
    pub default_config: fn() -> Result<String, String>,
}

inventory::collect!(PluginDescriptor);

/// The first numeric parameter in `values` outside its allowed range, with its value.
pub fn out_of_range<'a>(
    params: &'a [ParamSpec],
    values: &toml::Table,
) -> Option<(&'a ParamSpec, f64)> {
    params.iter().find_map(|p| {
        let value = match values.get(p.name) {
            Some(toml::Value::Float(v)) => *v,
            Some(toml::Value::Integer(v)) => *v as f64,
            _ => return None,
        };
        (!p.allows(value)).then_some((p, value))
    })
}

/// Serialize `T::default()` as a TOML table; used as [`PluginDescriptor::default_config`].
pub fn default_config_of<T: Default + Serialize>() -> Result<String, String> {
    toml::to_string(&T::default()).map_err(|e| e.to_string())
}

/// Every registered plugin, sorted by kind then type name.
pub fn plugins() -> Vec<&'static PluginDescriptor> {
    let mut all: Vec<_> = inventory::iter::<PluginDescriptor>.into_iter().collect();
    all.sort_by_key(|d| (d.kind, d.type_name));
    all
}

/// The descriptor of `type_name` in role `kind`, if registered.
pub fn find(kind: PluginKind, type_name: &str) -> Option<&'static PluginDescriptor> {
    inventory::iter::<PluginDescriptor>
        .into_iter()
        .find(|d| d.kind == kind && d.type_name == type_name)
}

/// The registered type names of role `kind`, sorted.
pub fn type_names(kind: PluginKind) -> Vec<&'static str> {
    plugins()
        .into_iter()
        .filter(|d| d.kind == kind)
        .map(|d| d.type_name)
        .collect()
}

/// Check that a descriptor agrees with its type: each described default equals the
/// serialized default, each serialized field is described, and each default is in range.
pub fn check_descriptor(d: &PluginDescriptor) -> Result<(), String> {
    let text = (d.default_config)()?;
    let table: toml::Table = toml::from_str(&text).map_err(|e| e.to_string())?;
    for key in table.keys() {
        if !d.params.iter().any(|p| p.name == key) {
            return Err(format!("{}: field `{key}` has no ParamSpec", d.type_name));
        }
    }
    for p in d.params {
        let Some(v) = table.get(p.name) else {
            return Err(format!(
                "{}: ParamSpec `{}` is not a field",
                d.type_name, p.name
            ));
        };
        let same = match (p.default, v) {
            (ParamValue::Float(a), toml::Value::Float(b)) => a == *b,
            (ParamValue::Float(a), toml::Value::Integer(b)) => a == *b as f64,
            (ParamValue::Int(a), toml::Value::Integer(b)) => a == *b,
            (ParamValue::Bool(a), toml::Value::Boolean(b)) => a == *b,
            (ParamValue::Str(a), toml::Value::String(b)) => a == b,
            _ => false,
        };
        if !same {
            return Err(format!(
                "{}: `{}` documented default {} but the type defaults to {v}",
                d.type_name, p.name, p.default
            ));
        }
        if let ParamValue::Float(x) = p.default
            && !p.allows(x)
        {
            return Err(format!(
                "{}: default of `{}` is outside {}",
                d.type_name,
                p.name,
                p.range_text()
            ));
        }
        if let ParamValue::Int(x) = p.default
            && !p.allows(x as f64)
        {
            return Err(format!(
                "{}: default of `{}` is outside {}",
                d.type_name,
                p.name,
                p.range_text()
            ));
        }
    }
    Ok(())
}

/// Register a plugin: `register_plugin!(ParamsType, kind: Target, name: "...", paper: "...",
/// equation: "...", summary: "...", params: ParamsType::PARAMS)`.
///
/// `ParamsType` is the plugin's parameter type (see [`crate::params!`]), whose
/// `Default` gives the registry's default configuration; `name` must equal the
/// `#[typetag::serde(name = "...")]` of its params-trait impl (the registry test
/// checks it). Expands to an `inventory::submit!` in the calling crate.
#[macro_export]
macro_rules! register_plugin {
    ($ty:ty, kind: $kind:ident, name: $name:expr, paper: $paper:expr, equation: $eq:expr,
     summary: $summary:expr, params: $params:expr $(,)?) => {
        $crate::inventory::submit! {
            $crate::registry::PluginDescriptor {
                kind: $crate::registry::PluginKind::$kind,
                type_name: $name,
                crate_name: env!("CARGO_PKG_NAME"),
                paper: $paper,
                equation: $eq,
                summary: $summary,
                params: $params,
                default_config: $crate::registry::default_config_of::<$ty>,
            }
        }
    };
}
