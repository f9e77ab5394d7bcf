//! A trained detector on disk: the burn record (`<name>.bpk`) and its architecture
//! with the input normalisation beside it (`<name>.json`).

use crate::forward::Weights;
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

/// Load a trained network on the inference device; its architecture must be
/// within [`Architecture::validate`]'s bounds and its weights finite.
pub fn load(weights: &Path) -> Result<(Architecture, DetectorNet), DetectorFileError> {
    let arch_file = architecture_path(weights);
    let err = |why: String| DetectorFileError::Architecture {
        file: arch_file.display().to_string(),
        why,
    };
    let bytes = gentlegrip_core::read_capped::read_bytes(
        &arch_file,
        gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
    )
    .map_err(|e| err(e.to_string()))?;
    let arch = parse_architecture(&bytes).map_err(err)?;
    let net = gentlegrip_burn::load(DetectorNet::new(&arch, &gentlegrip_burn::device()), weights)?;
    Ok((arch, net))
}

/// An architecture file's bytes as an [`Architecture`], its sizes checked by
/// [`Architecture::validate`] before anything is allocated from them.
pub fn parse_architecture(bytes: &[u8]) -> Result<Architecture, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "not UTF-8 text".to_string())?;
    let arch: Architecture = serde_json::from_str(text).map_err(|e| e.to_string())?;
    arch.validate()?;
    Ok(arch)
}

/// A weights file's bytes (`file` names it in errors) as the inference weights of
/// a network built for `arch`: the record must fit `arch` and hold finite values,
/// and the encoder must have a forget gate. Allocates; burn is used only here.
pub fn parse_weights(
    arch: &Architecture,
    bytes: &[u8],
    file: &str,
) -> Result<Weights, DetectorFileError> {
    let empty = DetectorNet::new(arch, &gentlegrip_burn::device());
    let net = gentlegrip_burn::load_bytes(empty, bytes.to_vec(), file)?;
    Weights::of(arch, &net).ok_or_else(|| DetectorFileError::Architecture {
        file: file.to_string(),
        why: "the encoder has no forget gate".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{MAX_STRIDE, MAX_WINDOW};

    /// Sets one size of an architecture.
    type SetSize = fn(&mut Architecture, usize);

    #[test]
    fn oversized_architectures_are_refused_before_allocating() {
        let dir = std::env::temp_dir().join(format!("gg-lstm-arch-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Each once passed `check` and aborted `run` allocating tens of gigabytes.
        let huge = 100_000_000;
        let cases: [(&str, SetSize); 5] = [
            ("window", |a, v| a.window = v),
            ("stride", |a, v| a.stride = v),
            ("hidden", |a, v| a.hidden = v),
            ("head_hidden[1]", |a, v| a.head_hidden[1] = v),
            ("features", |a, v| a.features = v),
        ];
        for (key, set) in cases {
            let mut arch = Architecture::new(23, 32, 3);
            set(&mut arch, huge);
            let weights = dir.join(format!("{}.bpk", key.replace(['[', ']'], "")));
            let text = serde_json::to_string(&arch).unwrap();
            std::fs::write(architecture_path(&weights), text).unwrap();
            // No weights file: the architecture is refused before it is looked for.
            let e = load(&weights).unwrap_err().to_string();
            assert!(
                e.contains(&format!("`{key}` = {huge}")) && e.contains(".json"),
                "{key}: {e}"
            );
        }
        let mut arch = Architecture::new(23, MAX_WINDOW, MAX_STRIDE);
        assert!(arch.validate().unwrap_err().contains("spans"));
        arch.stride = 1;
        assert_eq!(arch.validate(), Ok(()));
    }
}
