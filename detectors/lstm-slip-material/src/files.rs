//! A trained detector on disk: the burn record (`<name>.bpk`) and its architecture
//! with the input normalisation beside it (`<name>.json`).

use crate::model::{Architecture, DetectorNet};
use gentlegrip_burn::WeightsError;
use std::path::{Path, PathBuf};

/// Why a trained detector cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DetectorFileError {
    /// The architecture file is missing or unreadable.
    #[error("{file}: cannot read the detector's architecture ({why})")]
    Architecture {
        /// The file.
        file: String,
        /// The reason.
        why: String,
    },
    /// The weights do not load.
    #[error(transparent)]
    Weights(#[from] WeightsError),
}

/// The architecture file that goes with a weights file.
pub fn architecture_path(weights: &Path) -> PathBuf {
    weights.with_extension("json")
}

/// Save a trained network and its architecture.
pub fn save(
    arch: &Architecture,
    net: DetectorNet,
    weights: &Path,
) -> Result<(), DetectorFileError> {
    let arch_file = architecture_path(weights);
    gentlegrip_burn::save(net, weights)?;
    let text = serde_json::to_string_pretty(arch).map_err(|e| DetectorFileError::Architecture {
        file: arch_file.display().to_string(),
        why: e.to_string(),
    })?;
    std::fs::write(&arch_file, text).map_err(|e| DetectorFileError::Architecture {
        file: arch_file.display().to_string(),
        why: e.to_string(),
    })
}

/// Load a trained network on the inference device.
pub fn load(weights: &Path) -> Result<(Architecture, DetectorNet), DetectorFileError> {
    let arch_file = architecture_path(weights);
    let err = |why: String| DetectorFileError::Architecture {
        file: arch_file.display().to_string(),
        why,
    };
    let text = std::fs::read_to_string(&arch_file).map_err(|e| err(e.to_string()))?;
    let arch: Architecture = serde_json::from_str(&text).map_err(|e| err(e.to_string()))?;
    if !arch.is_valid() {
        return Err(err("sizes or normalisation out of range".into()));
    }
    let device = gentlegrip_burn::device();
    let net = gentlegrip_burn::load(DetectorNet::new(&arch, &device), weights)?;
    Ok((arch, net))
}
