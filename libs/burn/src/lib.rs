//! # gentlegrip-burn
//!
//! The shared burn helper of the neural plugins: burn 0.22 with its `flex` CPU
//! backend (pure Rust, nothing to install), the devices for inference and
//! training, weight files with typed errors, and the pieces of a training loop
//! every model repeats (seeded shuffles, mini-batches).
//!
//! burn is re-exported ([`burn`]) so every plugin crate uses exactly this version.
//! Training can run on a GPU instead ([`Backend::Gpu`], [`training_device_on`]):
//! burn's wgpu backend (Vulkan, Metal or DirectX 12), behind this crate's `wgpu`
//! feature, off by default. Inference stays on the CPU: the control tick runs
//! the allocation-free forwards, not burn.
//!
//! Weight files are burn records (burnpack). [`load`] tells a missing file, an
//! unreadable, truncated or oversized one, one written for another architecture,
//! and one holding a NaN or infinite value apart, each naming the file.

pub use burn;

use burn::module::{Module, ModuleVisitor, Param};
use burn::store::{ModuleRecord, RecordError};
use burn::tensor::{Bytes, Device, Tensor};
use gentlegrip_core::read_capped::{WEIGHTS_FILE_MAX_BYTES, read_bytes};
use std::path::Path;

/// The inference device: the flex CPU backend.
pub fn device() -> Device {
    Device::flex()
}

/// The training device: the flex CPU backend with automatic differentiation.
pub fn training_device() -> Device {
    Device::flex().autodiff()
}

/// Where a training run computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum Backend {
    /// burn's flex CPU backend: nothing to install, every default.
    #[default]
    Cpu,
    /// A GPU through burn's wgpu backend (Vulkan, Metal or DirectX 12): the
    /// adapter wgpu ranks first (a discrete GPU before an integrated one),
    /// or the one `CUBECL_WGPU_DEFAULT_DEVICE` names. Needs the `wgpu` feature.
    Gpu,
}

impl std::str::FromStr for Backend {
    type Err = BackendError;

    fn from_str(s: &str) -> Result<Self, BackendError> {
        match s {
            "cpu" => Ok(Backend::Cpu),
            "gpu" => Ok(Backend::Gpu),
            other => Err(BackendError::Unknown(other.to_string())),
        }
    }
}

impl std::fmt::Display for Backend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
        })
    }
}

/// Why a training backend cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum BackendError {
    /// A name that is not a backend.
    #[error("no backend `{0}` (cpu or gpu)")]
    Unknown(String),
    /// The GPU backend was asked for in a build without it.
    #[error(
        "this build has no GPU backend: build with the `wgpu` feature (cargo … --features wgpu)"
    )]
    NotBuilt,
    /// No GPU adapter could be opened.
    #[error("no GPU could be opened through wgpu ({0})")]
    Unavailable(String),
}

/// The training device on `backend`, with automatic differentiation. The
/// GPU is opened and tried with one small computation here, so a machine
/// without one answers with an error rather than a panic mid-training.
pub fn training_device_on(backend: Backend) -> Result<Device, BackendError> {
    match backend {
        Backend::Cpu => Ok(training_device()),
        Backend::Gpu => gpu_device().map(|d| d.autodiff()),
    }
}

#[cfg(feature = "wgpu")]
fn gpu_device() -> Result<Device, BackendError> {
    use burn::tensor::{DeviceKind, TensorData};
    let device = Device::wgpu(DeviceKind::DefaultDevice);
    // wgpu panics when it finds no adapter; one computation here finds out.
    let probe = std::panic::catch_unwind(|| {
        let t = Tensor::<1>::from_data(TensorData::new(vec![1.0f32, 2.0], [2]), &device);
        t.sum().try_into_scalar::<f32>().unwrap_or(f32::NAN)
    });
    match probe {
        Ok(3.0) => Ok(device),
        Ok(v) => Err(BackendError::Unavailable(format!(
            "a test sum gave {v}, not 3"
        ))),
        Err(panic) => Err(BackendError::Unavailable(
            panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "the wgpu runtime panicked".into()),
        )),
    }
}

#[cfg(not(feature = "wgpu"))]
fn gpu_device() -> Result<Device, BackendError> {
    Err(BackendError::NotBuilt)
}

/// Why a weight file cannot be written or used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WeightsError {
    /// The file does not exist.
    #[error("{file}: no such weight file")]
    Missing {
        /// The file.
        file: String,
    },
    /// The file exists but is not a complete burn record (truncated, corrupt, not a record).
    #[error("{file}: not a readable weight file ({why})")]
    Unreadable {
        /// The file.
        file: String,
        /// burn's reason.
        why: String,
    },
    /// The record's tensors do not fit the model (another architecture or size).
    #[error("{file}: weights for another architecture ({why})")]
    Architecture {
        /// The file.
        file: String,
        /// burn's reason.
        why: String,
    },
    /// A tensor holds a NaN or an infinity (a diverged training run, a corrupt file).
    #[error("{file}: tensor `{tensor}` holds a NaN or infinite value")]
    NonFinite {
        /// The file.
        file: String,
        /// The tensor's path in the module (`encoder.input_gate.input_transform.weight`).
        tensor: String,
    },
    /// The file cannot be written.
    #[error("{file}: cannot write weights ({why})")]
    Write {
        /// The file.
        file: String,
        /// The reason.
        why: String,
    },
}

/// Save `module`'s parameters to `path` (a burn record), creating parent folders.
pub fn save<M: Module>(module: M, path: &Path) -> Result<(), WeightsError> {
    let file = path.display().to_string();
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| WeightsError::Write {
            file: file.clone(),
            why: e.to_string(),
        })?;
    }
    module.save_file(path).map_err(|e| WeightsError::Write {
        file,
        why: record_reason(&e),
    })
}

/// Load the parameters in `path` into `module` (built with the architecture the file
/// must match). The file is read up to [`WEIGHTS_FILE_MAX_BYTES`], and every tensor
/// must be finite: a model with a NaN weight would otherwise run, and fail quietly.
pub fn load<M: Module>(module: M, path: &Path) -> Result<M, WeightsError> {
    let file = path.display().to_string();
    if !path.exists() {
        return Err(WeightsError::Missing { file });
    }
    let bytes = read_bytes(path, WEIGHTS_FILE_MAX_BYTES).map_err(|e| WeightsError::Unreadable {
        file: file.clone(),
        why: e.to_string(),
    })?;
    load_bytes(module, bytes, &file)
}

/// [`load`] from a weight file's bytes already read (`file` names it in errors), for
/// hosts that read files themselves (a cache shared by several models, files
/// compiled into the program).
pub fn load_bytes<M: Module>(module: M, bytes: Vec<u8>, file: &str) -> Result<M, WeightsError> {
    let record = ModuleRecord::from_bytes(Bytes::from_bytes_vec(bytes)).map_err(|e| {
        WeightsError::Unreadable {
            file: file.to_string(),
            why: record_reason(&e),
        }
    })?;
    let module = module
        .try_load_record(record)
        .map_err(|e| WeightsError::Architecture {
            file: file.to_string(),
            why: record_reason(&e),
        })?;
    match first_non_finite(&module) {
        Some(tensor) => Err(WeightsError::NonFinite {
            file: file.to_string(),
            tensor,
        }),
        None => Ok(module),
    }
}

/// The path of the first float parameter of `module` holding a NaN or an infinity.
pub fn first_non_finite<M: Module>(module: &M) -> Option<String> {
    let mut finder = NonFiniteFinder::default();
    module.visit(&mut finder);
    finder.found
}

/// Walks a module's parameters, remembering the path of the first non-finite one.
#[derive(Default)]
struct NonFiniteFinder {
    path: Vec<String>,
    found: Option<String>,
}

impl ModuleVisitor for NonFiniteFinder {
    fn enter_module(&mut self, name: &str, _container_type: &str) {
        self.path.push(name.to_string());
    }

    fn exit_module(&mut self, _name: &str, _container_type: &str) {
        self.path.pop();
    }

    fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
        if self.found.is_some() {
            return;
        }
        // A value that cannot be read back counts as not finite: it cannot be trusted.
        let finite = param
            .val()
            .is_finite()
            .all()
            .try_into_scalar::<bool>()
            .unwrap_or(false);
        if !finite {
            self.found = Some(self.path.join("."));
        }
    }
}

fn record_reason(e: &RecordError) -> String {
    match e {
        RecordError::Io(m) | RecordError::Validation(m) => m.clone(),
    }
}

/// A seeded permutation of `0..n` (SplitMix64-driven Fisher–Yates), so training is
/// reproducible without a random-number crate here.
pub fn shuffled(n: usize, seed: u64) -> Vec<usize> {
    let mut state = seed ^ 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut v: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = (next() % (i as u64 + 1)) as usize;
        v.swap(i, j);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::nn::{Linear, LinearConfig};
    use burn::tensor::TensorData;

    fn dir() -> std::path::PathBuf {
        std::env::temp_dir().join(format!("gentlegrip-burn-{}", std::process::id()))
    }

    #[test]
    fn weights_round_trip_and_bad_files_are_named() {
        let d = device();
        let path = dir().join("linear.bpk");
        let a = LinearConfig::new(4, 3).init(&d);
        let weight = a.weight.val().to_data();
        save(a, &path).unwrap();
        let b = load(LinearConfig::new(4, 3).init(&d), &path).unwrap();
        assert_eq!(b.weight.val().to_data(), weight);

        let missing = dir().join("none.bpk");
        let e = load(LinearConfig::new(4, 3).init(&d), &missing).unwrap_err();
        assert!(matches!(e, WeightsError::Missing { .. }), "{e}");
        assert!(e.to_string().contains("none.bpk"));

        let bytes = std::fs::read(&path).unwrap();
        let truncated = dir().join("truncated.bpk");
        std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
        let e = load(LinearConfig::new(4, 3).init(&d), &truncated).unwrap_err();
        assert!(matches!(e, WeightsError::Unreadable { .. }), "{e}");
        assert!(e.to_string().contains("truncated.bpk"));

        let e = load::<Linear>(LinearConfig::new(5, 3).init(&d), &path).unwrap_err();
        assert!(matches!(e, WeightsError::Architecture { .. }), "{e}");
        assert!(e.to_string().contains("linear.bpk"));
    }

    #[test]
    fn a_weight_file_with_a_nan_is_refused_naming_file_and_tensor() {
        let d = device();
        let path = dir().join("nan.bpk");
        let mut a = LinearConfig::new(2, 2).init(&d);
        let values = TensorData::new(vec![1.0f32, f32::NAN, 0.5, 0.25], [2, 2]);
        a.weight = Param::from_tensor(Tensor::from_data(values, &d));
        save(a, &path).unwrap();
        let e = load(LinearConfig::new(2, 2).init(&d), &path).unwrap_err();
        assert_eq!(
            e,
            WeightsError::NonFinite {
                file: path.display().to_string(),
                tensor: "weight".into()
            }
        );
        assert!(e.to_string().contains("nan.bpk"), "{e}");
    }

    #[test]
    fn backends_parse_print_and_a_missing_gpu_is_an_error() {
        for b in [Backend::Cpu, Backend::Gpu] {
            assert_eq!(b.to_string().parse::<Backend>(), Ok(b));
        }
        assert!(
            "tpu"
                .parse::<Backend>()
                .unwrap_err()
                .to_string()
                .contains("cpu or gpu")
        );
        assert!(training_device_on(Backend::Cpu).is_ok());
        #[cfg(not(feature = "wgpu"))]
        assert_eq!(
            training_device_on(Backend::Gpu).err(),
            Some(BackendError::NotBuilt)
        );
    }

    #[test]
    fn shuffles_are_seeded_permutations() {
        let a = shuffled(50, 1);
        let mut sorted = a.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..50).collect::<Vec<_>>());
        assert_eq!(a, shuffled(50, 1));
        assert_ne!(a, shuffled(50, 2));
    }
}
