use crate::build::{
    ActuatorParams, BuildContext, ControllerParams, DetectorParams, EstimatorParams, FileBase,
    ParamsError, SensorParams, TargetParams,
};
use crate::pipeline::builder::{BuildError, PipelineBuilder, StageNames, StageRole};
use crate::pipeline::tick::Pipeline;
use crate::registry::{self, ParamSpec, ParamValue, PluginKind};
use crate::resources::Resources;
use crate::supervisor::SupervisorConfig;
use crate::toml_file::{
    KeySegment as Seg, line_col, parse_document, path_text, serde_path, span_at,
};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;
use std::sync::Arc;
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
/// Each stage table is a typetag-tagged plugin's parameters: `type` picks the
/// registered type, the other keys are its parameters. The config is plain data
/// (`Clone`, no I/O while read); [`PipelineConfig::build`] turns it into a running
/// [`Pipeline`], resolving the files stages name against [`PipelineConfig::files`].
#[derive(Debug, Clone, Serialize, Deserialize)]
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
    pub sensor: Box<dyn SensorParams>,
    /// Estimators, in order.
    #[serde(default)]
    pub estimators: Vec<Box<dyn EstimatorParams>>,
    /// The slip detector, if any.
    #[serde(default)]
    pub detector: Option<Box<dyn DetectorParams>>,
    /// The force target.
    pub target: Box<dyn TargetParams>,
    /// The controller.
    pub controller: Box<dyn ControllerParams>,
    /// The gripper.
    pub actuator: Box<dyn ActuatorParams>,
    /// Supervisor limits.
    #[serde(default)]
    pub supervisor: SupervisorConfig,
    /// Where the files that stages name (calibrations, weights) resolve: the pipeline
    /// file's folder for [`PipelineConfig::load`].
    #[serde(skip)]
    pub files: FileBase,
    #[serde(skip)]
    source: Option<Source>,
}

/// The text a config was read from, for locating later build errors (shared, so
/// cloning a config does not copy it).
#[derive(Debug, Clone)]
struct Source {
    origin: Arc<str>,
    text: Arc<str>,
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

type Located = Box<(usize, Vec<Seg>, ConfigErrorKind)>;

/// Every key of a stage table must be a described parameter of a matching scalar type,
/// so a typo or a wrong type is reported at its own line (serde would only name the table).
fn check_keys(
    table: &toml::Spanned<DeValue<'_>>,
    type_name: &str,
    params: &[ParamSpec],
    path: &[Seg],
) -> Result<(), Located> {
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
    /// [`crate::read_capped::CONFIG_FILE_MAX_BYTES`]); the files its stages name
    /// resolve against the file's folder. Every error names the file, line:column and key.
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
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::parse(&text, &origin, FileBase::Dir(dir))
    }

    /// Parse and check pipeline text; `origin` names it in messages (a path,
    /// `"<inline>"`); files its stages name resolve against the working directory.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ConfigError> {
        Self::parse(text, origin, FileBase::WorkingDir)
    }

    /// Parse and check pipeline text whose stages name files in `files` (a folder, or
    /// the files a built-in preset embeds). The text is parsed once; then stage types
    /// and keys are checked, the stages' parameters deserialised and range-checked,
    /// and the stages built once to check that they fit together.
    pub fn parse(text: &str, origin: &str, files: FileBase) -> Result<Self, ConfigError> {
        let at = Locator { text, origin };
        let root = toml::de::DeTable::parse(text).map_err(|e| {
            at.error(
                e.span().map(|s| s.start),
                &[],
                ConfigErrorKind::Syntax(e.message().to_string()),
            )
        })?;
        let spanned = toml::Spanned::new(root.span(), DeValue::Table(root.get_ref().clone()));
        check_types(&spanned).map_err(|b| at.located(*b))?;
        let mut config = deserialize(root, &spanned, &at)?;
        config.files = files;
        config.source = Some(Source {
            origin: origin.into(),
            text: text.into(),
        });
        // Building checks compatibility now, so `gentlegrip check` reports it without
        // starting anything; files the stages load stay in the shared cache for the run.
        config
            .into_builder(&BuildContext::new(&config.files))?
            .validate()
            .map_err(|e| config.locate(e))?;
        Ok(config)
    }

    /// Every numeric parameter against its registered range (the supervisor's and the
    /// control rate too); the error gives the key path and what is wrong.
    fn check_ranges(&self) -> Result<(), (Vec<Seg>, ConfigErrorKind)> {
        let key = |k: &str| Seg::Key(k.to_string());
        let rate = ParamSpec::float("control_rate_hz", "Hz", 50.0, 0.1, 10_000.0, "control rate");
        if !rate.allows(self.control_rate_hz) {
            return Err((
                vec![key("control_rate_hz")],
                ConfigErrorKind::OutOfRange {
                    value: self.control_rate_hz,
                    range: rate.range_text(),
                },
            ));
        }
        // One table's serialised values against its declared parameters; a table that
        // is not registered or does not serialise to a table has nothing to check.
        let check = |mut path: Vec<Seg>,
                     params: Option<&[ParamSpec]>,
                     value: Result<toml::Value, toml::ser::Error>| {
            let (Some(params), Ok(toml::Value::Table(values))) = (params, value) else {
                return Ok(());
            };
            match registry::out_of_range(params, &values) {
                Some((p, value)) => {
                    path.push(key(p.name));
                    Err((
                        path,
                        ConfigErrorKind::OutOfRange {
                            value,
                            range: p.range_text(),
                        },
                    ))
                }
                None => Ok(()),
            }
        };
        let declared = |kind: PluginKind, name: &str| registry::find(kind, name).map(|d| d.params);
        check(
            vec![key("supervisor")],
            Some(SupervisorConfig::PARAMS),
            toml::Value::try_from(&self.supervisor),
        )?;
        check(
            vec![key("sensor")],
            declared(PluginKind::Sensor, self.sensor.typetag_name()),
            toml::Value::try_from(&self.sensor),
        )?;
        for (i, e) in self.estimators.iter().enumerate() {
            check(
                vec![key("estimators"), Seg::Index(i)],
                declared(PluginKind::Estimator, e.typetag_name()),
                toml::Value::try_from(e),
            )?;
        }
        if let Some(d) = &self.detector {
            check(
                vec![key("detector")],
                declared(PluginKind::Detector, d.typetag_name()),
                toml::Value::try_from(d),
            )?;
        }
        check(
            vec![key("target")],
            declared(PluginKind::Target, self.target.typetag_name()),
            toml::Value::try_from(&self.target),
        )?;
        check(
            vec![key("controller")],
            declared(PluginKind::Controller, self.controller.typetag_name()),
            toml::Value::try_from(&self.controller),
        )?;
        check(
            vec![key("actuator")],
            declared(PluginKind::Actuator, self.actuator.typetag_name()),
            toml::Value::try_from(&self.actuator),
        )?;
        Ok(())
    }

    /// Build every stage from its parameters (nothing starts): a builder holding
    /// this config's stages, named by their `type`. Errors are located in the file.
    /// Parameters are range-checked first, so a config changed in code is held to the
    /// same ranges as a file.
    pub fn into_builder(&self, ctx: &BuildContext<'_>) -> Result<PipelineBuilder, ConfigError> {
        self.check_ranges().map_err(|(path, kind)| {
            let (origin, text) = match &self.source {
                Some(s) => (&*s.origin, &*s.text),
                None => ("<pipeline>", ""),
            };
            let at = Locator { text, origin };
            let offset = parse_document(text)
                .ok()
                .map(|root| span_at(&root, &path).start);
            at.error(offset, &path, kind)
        })?;
        let located = |role: StageRole, name: &str, e: ParamsError| {
            self.locate(BuildError::Params {
                role,
                stage: name.to_string(),
                source: e,
            })
        };
        let names = StageNames {
            sensor: registered_name(PluginKind::Sensor, self.sensor.typetag_name()),
            estimators: self
                .estimators
                .iter()
                .map(|e| registered_name(PluginKind::Estimator, e.typetag_name()))
                .collect(),
            detector: self
                .detector
                .as_ref()
                .map(|d| registered_name(PluginKind::Detector, d.typetag_name())),
            target: registered_name(PluginKind::Target, self.target.typetag_name()),
            controller: registered_name(PluginKind::Controller, self.controller.typetag_name()),
            actuator: registered_name(PluginKind::Actuator, self.actuator.typetag_name()),
        };
        let sensor = self
            .sensor
            .build(ctx)
            .map_err(|e| located(StageRole::Sensor, names.sensor, e))?;
        let actuator = self
            .actuator
            .build(ctx)
            .map_err(|e| located(StageRole::Actuator, names.actuator, e))?;
        let (sensor_spec, gripper_spec) = (sensor.spec(), actuator.spec());
        let ctx = BuildContext {
            sensor: Some(&sensor_spec),
            gripper: Some(&gripper_spec),
            ..*ctx
        };
        let estimators = self
            .estimators
            .iter()
            .enumerate()
            .map(|(i, e)| {
                e.build(&ctx)
                    .map_err(|err| located(StageRole::Estimator(i), names.estimators[i], err))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let detector = match &self.detector {
            Some(d) => Some(
                d.build(&ctx)
                    .map_err(|e| located(StageRole::Detector, names.detector.unwrap_or("?"), e))?,
            ),
            None => None,
        };
        let target = self
            .target
            .build(&ctx)
            .map_err(|e| located(StageRole::Target, names.target, e))?;
        let controller = self
            .controller
            .build(&ctx)
            .map_err(|e| located(StageRole::Controller, names.controller, e))?;
        Ok(PipelineBuilder {
            name: self.name.clone(),
            control_rate_hz: self.control_rate_hz,
            sensor,
            estimators,
            detector,
            target,
            controller,
            actuator,
            supervisor: self.supervisor.clone(),
            names,
        })
    }

    /// A build or start error of this file's stages as a located error pointing at
    /// the stage's table (for hosts that start stages one by one, as `check` does).
    pub fn locate(&self, e: BuildError) -> ConfigError {
        locate(self.source.as_ref(), e)
    }

    /// Build and start the pipeline (files through the process's shared cache), with
    /// errors located in the file. Not real-time safe.
    pub fn build(&self, resources: &mut Resources) -> Result<Pipeline, ConfigError> {
        self.build_with(&BuildContext::new(&self.files), resources)
    }

    /// [`Self::build`] with the host's own build context.
    pub fn build_with(
        &self,
        ctx: &BuildContext<'_>,
        resources: &mut Resources,
    ) -> Result<Pipeline, ConfigError> {
        self.into_builder(ctx)?
            .build(resources)
            .map_err(|e| self.locate(e))
    }
}

/// The registry's `'static` copy of a stage's type name (`"?"` if unregistered,
/// which cannot happen for a config that deserialised).
fn registered_name(kind: PluginKind, name: &str) -> &'static str {
    registry::find(kind, name).map_or("?", |d| d.type_name)
}

/// Where errors in one text point: its origin and the text for line:column.
struct Locator<'a> {
    text: &'a str,
    origin: &'a str,
}

impl Locator<'_> {
    fn error(&self, offset: Option<usize>, path: &[Seg], kind: ConfigErrorKind) -> ConfigError {
        let (line, column) = offset.map_or((0, 0), |o| line_col(self.text, o));
        ConfigError {
            origin: self.origin.to_string(),
            line,
            column,
            key: path_text(path),
            kind: Box::new(kind),
        }
    }
    fn located(&self, (offset, path, kind): (usize, Vec<Seg>, ConfigErrorKind)) -> ConfigError {
        self.error(Some(offset), &path, kind)
    }
}

/// Unknown stage types first (the message lists the registered names for the role),
/// then every key of every stage table and of the supervisor.
fn check_types(root: &toml::Spanned<DeValue<'_>>) -> Result<(), Located> {
    if !root.get_ref().is_table() {
        return Err(Box::new((
            0,
            Vec::new(),
            ConfigErrorKind::Syntax("expected a table".into()),
        )));
    }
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
                return Err(Box::new((
                    ty.span().start,
                    path,
                    ConfigErrorKind::Invalid("`type` must be a string".into()),
                )));
            };
            let Some(desc) = registry::find(role, name) else {
                return Err(Box::new((
                    ty.span().start,
                    path,
                    ConfigErrorKind::UnknownType {
                        role,
                        found: name.to_string(),
                        known: registry::type_names(role),
                    },
                )));
            };
            path.pop();
            check_keys(table, desc.type_name, desc.params, &path)?;
        }
    }
    if let Some(sup) = root.get_ref().get("supervisor") {
        check_keys(
            sup,
            "supervisor",
            SupervisorConfig::PARAMS,
            &[Seg::Key("supervisor".into())],
        )?;
    }
    Ok(())
}

/// The typed config from the parsed document, with serde's errors located.
fn deserialize(
    root: toml::Spanned<toml::de::DeTable<'_>>,
    spanned: &toml::Spanned<DeValue<'_>>,
    at: &Locator<'_>,
) -> Result<PipelineConfig, ConfigError> {
    let de = toml::Deserializer::from(root);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = serde_path(e.path());
        let inner = e.into_inner();
        let offset = inner
            .span()
            .map(|s| s.start)
            .unwrap_or_else(|| span_at(spanned, &path).start);
        let mut message = inner.message().to_string();
        if let Some(role) = role_of(&path)
            && message.contains("missing field `type`")
        {
            message = format!(
                "missing field `type`; known {role} types: {}",
                registry::type_names(role).join(", ")
            );
        }
        at.error(Some(offset), &path, ConfigErrorKind::Invalid(message))
    })
}

/// Turn a build error into a located config error, pointing at the stage's table.
fn locate(source: Option<&Source>, e: BuildError) -> ConfigError {
    let (origin, text) = match source {
        Some(s) => (s.origin.to_string(), &*s.text),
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
