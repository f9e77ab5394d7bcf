use crate::pipeline::builder::{BuildError, PipelineBuilder, StageRole, safe_rate, validate_parts};
use crate::pipeline::tick::Pipeline;
use crate::registry::{self, ParamSpec, ParamValue, PluginKind};
use crate::resources::Resources;
use crate::stage::{
    ContactEstimator, ForceTarget, GripController, GripperActuator, SlipDetector, TactileSensor,
};
use crate::supervisor::SupervisorConfig;
use crate::toml_file::{
    KeySegment as Seg, line_col, parse_document, path_text, serde_path, span_at,
};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;
use toml::de::DeValue;

fn default_rate() -> f64 {
    50.0
}

/// A pipeline as written in a TOML file.
///
/// ```toml
/// name = "my-grasp"
/// control_rate_hz = 50.0          # Hz
/// [sensor]
/// type = "sim_force_sensor"       # any registered TactileSensor
/// [[estimators]]                  # zero or more, run in order
/// type = "..."
/// [detector]                      # optional
/// type = "..."
/// [target]
/// type = "constant_force"
/// [controller]
/// type = "force_to_position"
/// [actuator]
/// type = "sim_parallel_jaw"
/// [supervisor]                    # optional; defaults of SupervisorConfig
/// max_force_n = 10.0
/// ```
///
/// Each stage table is a typetag-tagged plugin: `type` picks the registered
/// type, the other keys are its parameters.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipelineConfig {
    /// Name for messages and records.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Control rate in hertz (default 50 Hz).
    #[serde(default = "default_rate")]
    pub control_rate_hz: f64,
    /// The tactile sensor.
    pub sensor: Box<dyn TactileSensor>,
    /// Estimators, in order.
    #[serde(default)]
    pub estimators: Vec<Box<dyn ContactEstimator>>,
    /// The slip detector, if any.
    #[serde(default)]
    pub detector: Option<Box<dyn SlipDetector>>,
    /// The force target.
    pub target: Box<dyn ForceTarget>,
    /// The controller.
    pub controller: Box<dyn GripController>,
    /// The gripper.
    pub actuator: Box<dyn GripperActuator>,
    /// Supervisor limits.
    #[serde(default)]
    pub supervisor: SupervisorConfig,
    #[serde(skip)]
    source: Option<Source>,
}

#[derive(Clone)]
struct Source {
    origin: String,
    text: String,
}

/// What is wrong with a pipeline file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigErrorKind {
    /// The file could not be read.
    #[error("cannot read file: {0}")]
    Io(#[from] std::io::Error),
    /// The text is not valid TOML.
    #[error("invalid TOML: {0}")]
    Syntax(String),
    /// A stage names a type nobody registered.
    #[error("unknown {role} type `{found}`; known {role} types: {}", known.join(", "))]
    UnknownType {
        /// The role of the stage.
        role: PluginKind,
        /// The name written in the file.
        found: String,
        /// The registered names for that role.
        known: Vec<&'static str>,
    },
    /// A value or field is missing, misspelt or of the wrong type.
    #[error("{0}")]
    Invalid(String),
    /// A parameter is outside its allowed range.
    #[error("{value} is out of range: allowed {range}")]
    OutOfRange {
        /// The value written.
        value: f64,
        /// The allowed range with its unit.
        range: String,
    },
    /// The stages do not fit together, or one failed to start.
    #[error("{0}")]
    Build(#[from] BuildError),
}

/// An error in a pipeline file: where (file, line, column, key) and what.
#[derive(Debug, thiserror::Error)]
pub struct ConfigError {
    /// The file (or other origin) of the text.
    pub origin: String,
    /// 1-based line, 0 if unknown.
    pub line: usize,
    /// 1-based column, 0 if unknown.
    pub column: usize,
    /// Dotted key path (`detector.threshold`, `estimators[1].type`), empty if none.
    pub key: String,
    /// What is wrong (boxed: keeps `Result<_, ConfigError>` small).
    #[source]
    pub kind: Box<ConfigErrorKind>,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        crate::toml_file::write_location(f, &self.origin, self.line, self.column, &self.key)?;
        write!(f, ": {}", self.kind)
    }
}

/// Every key of a stage table must be a described parameter of a matching scalar type,
/// so a typo or a wrong type is reported at its own line (serde would only name the table).
fn check_keys(
    table: &toml::Spanned<DeValue<'_>>,
    type_name: &str,
    params: &[ParamSpec],
    path: &[Seg],
) -> Result<(), Box<(usize, Vec<Seg>, ConfigErrorKind)>> {
    let Some(entries) = table.get_ref().as_table() else {
        return Ok(());
    };
    for (key, value) in entries.iter() {
        let key = key.get_ref().as_ref();
        if key == "type" {
            continue;
        }
        let mut here = path.to_vec();
        here.push(Seg::Key(key.to_string()));
        let Some(p) = params.iter().find(|p| p.name == key) else {
            let known: Vec<&str> = params.iter().map(|p| p.name).collect();
            let known = if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            };
            return Err(Box::new((
                value.span().start,
                here,
                ConfigErrorKind::Invalid(format!(
                    "`{type_name}` has no parameter `{key}`; its parameters: {known}"
                )),
            )));
        };
        let v = value.get_ref();
        let fits = match p.default {
            ParamValue::Float(_) => v.is_float() || v.is_integer(),
            ParamValue::Int(_) => v.is_integer(),
            ParamValue::Bool(_) => v.is_bool(),
            ParamValue::Str(_) => v.is_str(),
        };
        if !fits {
            let expected = match p.default {
                ParamValue::Float(_) => "a number",
                ParamValue::Int(_) => "an integer",
                ParamValue::Bool(_) => "true or false",
                ParamValue::Str(_) => "a string",
            };
            let unit = if p.unit.is_empty() || p.unit == "1" {
                String::new()
            } else {
                format!(" in {}", p.unit)
            };
            return Err(Box::new((
                value.span().start,
                here,
                ConfigErrorKind::Invalid(format!(
                    "expected {expected}{unit} ({}), found a {}",
                    p.doc,
                    v.type_str()
                )),
            )));
        }
    }
    Ok(())
}

/// The role of the stage a path points into, if it does.
fn role_of(path: &[Seg]) -> Option<PluginKind> {
    match path.first() {
        Some(Seg::Key(k)) => PluginKind::ALL.into_iter().find(|r| r.config_key() == k),
        _ => None,
    }
}

impl PipelineConfig {
    /// Read and check a pipeline file (at most
    /// [`crate::read_capped::CONFIG_FILE_MAX_BYTES`]). Every error names the file,
    /// line:column and key.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ConfigError> {
        let path = path.as_ref();
        let origin = path.display().to_string();
        let text = crate::read_capped::read_text(path, crate::read_capped::CONFIG_FILE_MAX_BYTES)
            .map_err(|e| ConfigError {
            origin: origin.clone(),
            line: 0,
            column: 0,
            key: String::new(),
            kind: Box::new(ConfigErrorKind::Io(e)),
        })?;
        crate::toml_file::with_base_dir(path.parent(), || Self::from_toml(&text, &origin))
    }

    /// Parse and check pipeline text; `origin` names it in messages (a path, `"<inline>"`).
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ConfigError> {
        let err = |offset: Option<usize>, path: &[Seg], kind: ConfigErrorKind| {
            let (line, column) = offset.map_or((0, 0), |o| line_col(text, o));
            ConfigError {
                origin: origin.to_string(),
                line,
                column,
                key: path_text(path),
                kind: Box::new(kind),
            }
        };
        let root = parse_document(text).map_err(|e| {
            err(
                e.span().map(|s| s.start),
                &[],
                ConfigErrorKind::Syntax(e.message().to_string()),
            )
        })?;
        if !root.get_ref().is_table() {
            return Err(err(
                Some(0),
                &[],
                ConfigErrorKind::Syntax("expected a table".into()),
            ));
        }

        // Unknown types first: the message lists the registered names for the role.
        for role in PluginKind::ALL {
            let key = role.config_key();
            let Some(section) = root.get_ref().get(key) else {
                continue;
            };
            let tables: Vec<(Vec<Seg>, &toml::Spanned<DeValue<'_>>)> = match section.get_ref() {
                DeValue::Array(items) => items
                    .iter()
                    .enumerate()
                    .map(|(i, t)| (vec![Seg::Key(key.into()), Seg::Index(i)], t))
                    .collect(),
                _ => vec![(vec![Seg::Key(key.into())], section)],
            };
            for (mut path, table) in tables {
                let Some(ty) = table.get_ref().get("type") else {
                    continue;
                };
                path.push(Seg::Key("type".into()));
                let Some(name) = ty.get_ref().as_str() else {
                    return Err(err(
                        Some(ty.span().start),
                        &path,
                        ConfigErrorKind::Invalid("`type` must be a string".into()),
                    ));
                };
                let Some(desc) = registry::find(role, name) else {
                    return Err(err(
                        Some(ty.span().start),
                        &path,
                        ConfigErrorKind::UnknownType {
                            role,
                            found: name.to_string(),
                            known: registry::type_names(role),
                        },
                    ));
                };
                path.pop();
                check_keys(table, desc.type_name, desc.params, &path).map_err(|b| {
                    let (span, path, kind) = *b;
                    err(Some(span), &path, kind)
                })?;
            }
        }

        if let Some(sup) = root.get_ref().get("supervisor") {
            check_keys(
                sup,
                "supervisor",
                SupervisorConfig::PARAMS,
                &[Seg::Key("supervisor".into())],
            )
            .map_err(|b| {
                let (span, path, kind) = *b;
                err(Some(span), &path, kind)
            })?;
        }

        let de = toml::Deserializer::parse(text).map_err(|e| {
            err(
                e.span().map(|s| s.start),
                &[],
                ConfigErrorKind::Syntax(e.message().to_string()),
            )
        })?;
        let mut config: PipelineConfig = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = serde_path(e.path());
            let inner = e.into_inner();
            let offset = inner
                .span()
                .map(|s| s.start)
                .unwrap_or_else(|| span_at(&root, &path).start);
            let mut message = inner.message().to_string();
            if let Some(role) = role_of(&path)
                && message.contains("missing field `type`")
            {
                message = format!(
                    "missing field `type`; known {role} types: {}",
                    registry::type_names(role).join(", ")
                );
            }
            err(Some(offset), &path, ConfigErrorKind::Invalid(message))
        })?;

        // Ranges come from the registry's descriptors, so files and docs agree.
        let table: toml::Table = toml::from_str(text)
            .map_err(|e| err(None, &[], ConfigErrorKind::Syntax(e.message().to_string())))?;
        let check = |path: Vec<Seg>, values: &toml::Table, params: &[ParamSpec]| {
            match registry::out_of_range(params, values) {
                Some((p, value)) => {
                    let mut path = path.clone();
                    path.push(Seg::Key(p.name.into()));
                    Err(err(
                        Some(span_at(&root, &path).start),
                        &path,
                        ConfigErrorKind::OutOfRange {
                            value,
                            range: p.range_text(),
                        },
                    ))
                }
                None => Ok(()),
            }
        };
        if let Some(toml::Value::Table(t)) = table.get("supervisor") {
            check(
                vec![Seg::Key("supervisor".into())],
                t,
                SupervisorConfig::PARAMS,
            )?;
        }
        for role in PluginKind::ALL {
            let key = role.config_key();
            let sections: Vec<(Vec<Seg>, &toml::Table)> = match table.get(key) {
                Some(toml::Value::Table(t)) => vec![(vec![Seg::Key(key.into())], t)],
                Some(toml::Value::Array(a)) => a
                    .iter()
                    .enumerate()
                    .filter_map(|(i, v)| {
                        v.as_table()
                            .map(|t| (vec![Seg::Key(key.into()), Seg::Index(i)], t))
                    })
                    .collect(),
                _ => Vec::new(),
            };
            for (path, t) in sections {
                let Some(desc) = t
                    .get("type")
                    .and_then(|v| v.as_str())
                    .and_then(|n| registry::find(role, n))
                else {
                    continue;
                };
                check(path, t, desc.params)?;
            }
        }
        if let Some(v) = table.get("control_rate_hz") {
            let rate = v
                .as_float()
                .or(v.as_integer().map(|i| i as f64))
                .unwrap_or(f64::NAN);
            let spec =
                ParamSpec::float("control_rate_hz", "Hz", 50.0, 0.1, 10_000.0, "control rate");
            if !spec.allows(rate) {
                let path = [Seg::Key("control_rate_hz".into())];
                return Err(err(
                    Some(span_at(&root, &path).start),
                    &path,
                    ConfigErrorKind::OutOfRange {
                        value: rate,
                        range: spec.range_text(),
                    },
                ));
            }
        }

        config.source = Some(Source {
            origin: origin.to_string(),
            text: text.to_string(),
        });
        // Compatibility is checked now, so `gentlegrip check` reports it without starting anything.
        validate_parts(
            config.control_rate_hz,
            config.sensor.as_ref(),
            &config.estimators,
            config.detector.as_deref(),
            config.target.as_ref(),
            config.controller.as_ref(),
            config.actuator.as_ref(),
        )
        .and_then(|(_, gripper)| safe_rate(config.control_rate_hz, &config.supervisor, &gripper))
        .map_err(|e| locate(config.source.as_ref(), e))?;
        Ok(config)
    }

    /// A builder holding this file's stages.
    pub fn into_builder(self) -> PipelineBuilder {
        let PipelineConfig {
            name,
            control_rate_hz,
            sensor,
            estimators,
            detector,
            target,
            controller,
            actuator,
            supervisor,
            ..
        } = self;
        PipelineBuilder {
            name,
            control_rate_hz,
            sensor,
            estimators,
            detector,
            target,
            controller,
            actuator,
            supervisor,
        }
    }

    /// A build or start error of this file's stages as a located error pointing at
    /// the stage's table (for hosts that start stages one by one, as `check` does).
    pub fn locate(&self, e: BuildError) -> ConfigError {
        locate(self.source.as_ref(), e)
    }

    /// Build and start the pipeline, with errors located in the file.
    pub fn build(mut self, resources: &mut Resources) -> Result<Pipeline, ConfigError> {
        let source = self.source.take();
        self.into_builder()
            .build(resources)
            .map_err(|e| locate(source.as_ref(), e))
    }
}

/// Turn a build error into a located config error, pointing at the stage's table.
fn locate(source: Option<&Source>, e: BuildError) -> ConfigError {
    let (origin, text) = match source {
        Some(s) => (s.origin.clone(), s.text.as_str()),
        None => ("<pipeline>".to_string(), ""),
    };
    let mut path = Vec::new();
    match e.role() {
        Some(StageRole::Estimator(i)) => {
            path.push(Seg::Key("estimators".into()));
            path.push(Seg::Index(i));
        }
        Some(role) => path.push(Seg::Key(role.config_key().into())),
        None => path.push(Seg::Key("control_rate_hz".into())),
    }
    let (line, column) = match parse_document(text) {
        Ok(root) => line_col(text, span_at(&root, &path).start),
        Err(_) => (0, 0),
    };
    ConfigError {
        origin,
        line,
        column,
        key: path_text(&path),
        kind: Box::new(ConfigErrorKind::Build(e)),
    }
}
