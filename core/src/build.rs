//! From parameters to stages: the build step of every plugin.
//!
//! A pipeline file is parsed into plain parameter values (one per stage, see
//! [`params!`](crate::params!)); each plugin's parameter type implements the role's
//! params trait ([`SensorParams`], [`EstimatorParams`], [`DetectorParams`],
//! [`TargetParams`], [`ControllerParams`], [`ActuatorParams`]), whose `build` turns
//! the parameters plus what the host offers at build time (a [`BuildContext`]: where
//! relative file names resolve, the shared [`Assets`] cache) into the runtime stage.
//!
//! So a [`crate::PipelineConfig`] is `Clone` data that never does I/O while it is
//! read; a batch builds each trial's pipeline from one parsed config, and a file a
//! plugin loads (a calibration, network weights) is read and parsed once per process
//! and shared read-only by every stage built from it.

use crate::error::StageError;
use crate::params::ParamOutOfRange;
use crate::spec::{GripperSpec, SensorSpec};
use crate::stage::{
    ContactEstimator, ForceTarget, GripController, GripperActuator, SlipDetector, TactileSensor,
};
use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

/// Files compiled into a program, by the name a pipeline file uses for them
/// (relative to the pipeline file: `calibration/magnetic-sim.json`).
pub type EmbeddedFiles = &'static [(&'static str, &'static [u8])];

/// Where the relative file names of a pipeline resolve.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum FileBase {
    /// Relative to the process's working directory (a pipeline given as text).
    #[default]
    WorkingDir,
    /// Relative to a folder: the folder of the pipeline file.
    Dir(PathBuf),
    /// Files compiled into the program (a built-in preset), looked up by name.
    Embedded(EmbeddedFiles),
}

/// Why parameters could not become a stage.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ParamsError {
    /// A numeric parameter is outside its declared range.
    #[error(transparent)]
    OutOfRange(#[from] ParamOutOfRange),
    /// A file the parameters name could not be read.
    #[error("cannot read `{path}`: {source}")]
    Read {
        /// The file as resolved.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file the parameters name was read but is not what the plugin expects.
    #[error("`{path}`: {why}")]
    InvalidFile {
        /// The file as resolved.
        path: String,
        /// What is wrong with it.
        why: String,
    },
    /// The parameters are inconsistent with each other.
    #[error("{0}")]
    Invalid(String),
    /// The stage refused to be built.
    #[error(transparent)]
    Stage(#[from] StageError),
}

/// A file named by parameters, resolved against a [`FileBase`].
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum FileRef {
    /// A path on disk.
    Path(PathBuf),
    /// A file compiled into the program, by name.
    Embedded(&'static str),
}

impl fmt::Display for FileRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileRef::Path(p) => write!(f, "{}", p.display()),
            FileRef::Embedded(name) => write!(f, "{name} (built in)"),
        }
    }
}

/// Loaded files shared by every stage that names them: each (file, type) is read
/// and parsed once and handed out as an `Arc`. Safe to share across threads.
#[derive(Default)]
pub struct Assets {
    loaded: Mutex<HashMap<AssetKey, Arc<dyn Any + Send + Sync>>>,
}

/// A loaded file's key: the file, its modification time on disk, the parsed type.
type AssetKey = (FileRef, Option<std::time::SystemTime>, TypeId);

impl fmt::Debug for Assets {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.loaded.lock().map_or(0, |m| m.len());
        write!(f, "Assets({n} loaded)")
    }
}

impl Assets {
    /// An empty cache (tests; most hosts use [`Assets::shared`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// The process's cache: what one pipeline loaded, every later one reuses.
    pub fn shared() -> &'static Assets {
        static SHARED: OnceLock<Assets> = OnceLock::new();
        SHARED.get_or_init(Assets::default)
    }

    /// Files held.
    pub fn len(&self) -> usize {
        self.loaded.lock().map_or(0, |m| m.len())
    }

    /// Whether nothing is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `T` made from `file` by `make`, from the cache or made now. A file on disk
    /// is keyed with its modification time, so a rewritten file is read again.
    pub fn get_or_load<T: Any + Send + Sync>(
        &self,
        file: &FileRef,
        make: impl FnOnce() -> Result<T, ParamsError>,
    ) -> Result<Arc<T>, ParamsError> {
        let modified = match file {
            FileRef::Path(p) => std::fs::metadata(p).and_then(|m| m.modified()).ok(),
            FileRef::Embedded(_) => None,
        };
        let key = (file.clone(), modified, TypeId::of::<T>());
        if let Some(hit) = self.loaded.lock().ok().and_then(|m| m.get(&key).cloned())
            && let Ok(value) = hit.downcast::<T>()
        {
            return Ok(value);
        }
        let value = Arc::new(make()?);
        if let Ok(mut m) = self.loaded.lock() {
            m.insert(key, value.clone());
        }
        Ok(value)
    }
}

/// What the host offers a plugin's build step.
#[derive(Debug, Clone, Copy)]
pub struct BuildContext<'a> {
    /// Where relative file names resolve.
    pub files: &'a FileBase,
    /// The loaded-file cache.
    pub assets: &'a Assets,
    /// The pipeline's sensor, once built (`None` while building the sensor and the actuator).
    pub sensor: Option<&'a SensorSpec>,
    /// The pipeline's gripper, once built (`None` while building the sensor and the actuator).
    pub gripper: Option<&'a GripperSpec>,
}

impl<'a> BuildContext<'a> {
    /// A context resolving against `files`, with the process's shared cache and no specs yet.
    pub fn new(files: &'a FileBase) -> Self {
        BuildContext {
            files,
            assets: Assets::shared(),
            sensor: None,
            gripper: None,
        }
    }

    /// `written` (a file name as the parameters give it) resolved against [`Self::files`]:
    /// absolute paths stay as they are; an embedded base looks the name up among its files.
    pub fn resolve(&self, written: &str) -> Result<FileRef, ParamsError> {
        let p = Path::new(written);
        match self.files {
            _ if p.is_absolute() => Ok(FileRef::Path(p.to_path_buf())),
            FileBase::WorkingDir => Ok(FileRef::Path(p.to_path_buf())),
            FileBase::Dir(dir) => Ok(FileRef::Path(dir.join(p))),
            FileBase::Embedded(files) => {
                let wanted = written.trim_start_matches("./");
                files
                    .iter()
                    .find(|(name, _)| *name == wanted)
                    .map(|(name, _)| FileRef::Embedded(name))
                    .ok_or_else(|| {
                        ParamsError::Invalid(format!(
                            "`{written}` is not among the built-in files ({}); give a path to a file on disk",
                            files.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
                        ))
                    })
            }
        }
    }

    /// The file `written` names, parsed by `parse` as a `T` and shared through
    /// [`Self::assets`]; at most `max_bytes` are read from disk.
    pub fn load<T: Any + Send + Sync>(
        &self,
        written: &str,
        max_bytes: u64,
        parse: impl FnOnce(&[u8]) -> Result<T, String>,
    ) -> Result<Arc<T>, ParamsError> {
        let file = self.resolve(written)?;
        self.assets.get_or_load(&file, || {
            let invalid = |why| ParamsError::InvalidFile {
                path: file.to_string(),
                why,
            };
            match (&file, self.files) {
                (FileRef::Embedded(name), FileBase::Embedded(files)) => {
                    let bytes = files
                        .iter()
                        .find(|(n, _)| n == name)
                        .map_or(&[][..], |(_, b)| *b);
                    parse(bytes).map_err(invalid)
                }
                (FileRef::Path(p), _) => {
                    let bytes = crate::read_capped::read_bytes(p, max_bytes).map_err(|source| {
                        ParamsError::Read {
                            path: p.display().to_string(),
                            source,
                        }
                    })?;
                    parse(&bytes).map_err(invalid)
                }
                (FileRef::Embedded(_), _) => Err(invalid("not a built-in file here".into())),
            }
        })
    }
}

/// Implements `Clone` for a boxed params trait object through a blanket helper
/// trait, so every `Clone` params type is cloneable behind the trait.
macro_rules! params_trait {
    ($(#[$doc:meta])* $trait:ident, $clone:ident, $stage:ident, $kind:literal) => {
        $(#[$doc])*
        #[typetag::serde(tag = "type")]
        pub trait $trait: $clone + fmt::Debug + Send + Sync {
            #[doc = concat!("Turn the parameters into a ", $kind, ". Not real-time safe: may read files (through the context's cache) and allocate.")]
            fn build(&self, ctx: &BuildContext<'_>) -> Result<Box<dyn $stage>, ParamsError>;
        }

        #[doc = concat!("Clones a boxed [`", stringify!($trait), "`] and lets a host reach its concrete type (to change a parameter in code); implemented for every `Clone` one.")]
        pub trait $clone {
            /// A boxed copy.
            fn clone_box(&self) -> Box<dyn $trait>;
            /// The concrete parameters, for `downcast_ref`.
            fn as_any(&self) -> &dyn Any;
            /// The concrete parameters, for `downcast_mut`.
            fn as_any_mut(&mut self) -> &mut dyn Any;
        }

        impl<T: $trait + Clone + 'static> $clone for T {
            fn clone_box(&self) -> Box<dyn $trait> {
                Box::new(self.clone())
            }
            fn as_any(&self) -> &dyn Any {
                self
            }
            fn as_any_mut(&mut self) -> &mut dyn Any {
                self
            }
        }

        impl Clone for Box<dyn $trait> {
            fn clone(&self) -> Self {
                self.clone_box()
            }
        }
    };
}

params_trait!(
    /// The parameters of a [`TactileSensor`], named by `type` in a pipeline file's `[sensor]`.
    SensorParams,
    CloneSensorParams,
    TactileSensor,
    "sensor"
);
params_trait!(
    /// The parameters of a [`ContactEstimator`], named by `type` in `[[estimators]]`.
    EstimatorParams,
    CloneEstimatorParams,
    ContactEstimator,
    "contact estimator"
);
params_trait!(
    /// The parameters of a [`SlipDetector`], named by `type` in `[detector]`.
    DetectorParams,
    CloneDetectorParams,
    SlipDetector,
    "slip detector"
);
params_trait!(
    /// The parameters of a [`ForceTarget`], named by `type` in `[target]`.
    TargetParams,
    CloneTargetParams,
    ForceTarget,
    "force target"
);
params_trait!(
    /// The parameters of a [`GripController`], named by `type` in `[controller]`.
    ControllerParams,
    CloneControllerParams,
    GripController,
    "controller"
);
params_trait!(
    /// The parameters of a [`GripperActuator`], named by `type` in `[actuator]`.
    ActuatorParams,
    CloneActuatorParams,
    GripperActuator,
    "gripper actuator"
);

#[cfg(test)]
mod tests {
    use super::*;

    static FILES: EmbeddedFiles = &[("cal/a.json", b"41")];

    fn parse_number(bytes: &[u8]) -> Result<u32, String> {
        std::str::from_utf8(bytes)
            .map_err(|e| e.to_string())?
            .trim()
            .parse()
            .map_err(|e: std::num::ParseIntError| e.to_string())
    }

    #[test]
    fn embedded_files_resolve_by_name_and_load_once() {
        let base = FileBase::Embedded(FILES);
        let assets = Assets::new();
        let ctx = BuildContext {
            assets: &assets,
            ..BuildContext::new(&base)
        };
        let a = ctx.load("cal/a.json", 100, parse_number).unwrap();
        let b = ctx
            .load::<u32>("./cal/a.json", 100, |_| Err("parsed twice".into()))
            .unwrap();
        assert_eq!((*a, Arc::ptr_eq(&a, &b)), (41, true));
        let e = ctx.resolve("cal/b.json").unwrap_err().to_string();
        assert!(e.contains("cal/a.json"), "{e}");
    }

    #[test]
    fn files_on_disk_resolve_against_the_base_folder_and_reload_when_rewritten() {
        let dir = std::env::temp_dir().join(format!("gg-assets-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("n.txt"), "7").unwrap();
        let base = FileBase::Dir(dir.clone());
        let assets = Assets::new();
        let ctx = BuildContext {
            assets: &assets,
            ..BuildContext::new(&base)
        };
        assert_eq!(*ctx.load("n.txt", 100, parse_number).unwrap(), 7);
        assert_eq!(
            *ctx.load::<u32>("n.txt", 100, |_| Err("cached".into()))
                .unwrap(),
            7
        );
        let e = ctx.load("missing.txt", 100, parse_number).unwrap_err();
        assert!(matches!(e, ParamsError::Read { .. }), "{e}");
        let e = ctx.load("n.txt", 100, |_| Ok(1.5_f64)).map(|v| *v);
        assert_eq!(e.unwrap(), 1.5, "another type is another entry");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
