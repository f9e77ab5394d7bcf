//! ψ on disk: burn's weights (`x.bpk`) and a JSON header beside them
//! (`x.json`) with the architecture and θ's scaling, both checked on load.

use crate::arch::Architecture;
use crate::error::PsiError;
use crate::model::Psi;
use crate::train::{Scaling, Trained};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What is saved beside the weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// The sizes.
    pub architecture: Architecture,
    /// θ's standardisation.
    pub scaling: Scaling,
}

/// The header beside a weights file (`x.bpk` → `x.json`).
pub fn header_path(weights: &Path) -> PathBuf {
    weights.with_extension("json")
}

/// A header's JSON, checked: sizes that make a network, a valid scaling.
pub fn parse_header(bytes: &[u8]) -> Result<Header, String> {
    let header: Header = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
    if let Some(why) = header.architecture.problem() {
        return Err(format!("architecture: {why}"));
    }
    if !header.scaling.is_valid() {
        return Err("the scaling needs finite means and positive deviations".into());
    }
    Ok(header)
}

impl Trained {
    /// The header of this model.
    pub fn header(&self) -> Header {
        Header {
            architecture: self.architecture,
            scaling: self.scaling.clone(),
        }
    }

    /// Write the weights to `path` and the header beside it.
    pub fn save(&self, path: &Path) -> Result<(), PsiError> {
        gentlegrip_burn::save(self.psi.clone(), path)?;
        let hp = header_path(path);
        let header_error = |why: String| PsiError::Header {
            file: hp.display().to_string(),
            why,
        };
        let json = serde_json::to_string_pretty(&self.header())
            .map_err(|e| header_error(e.to_string()))?;
        std::fs::write(&hp, json).map_err(|e| header_error(e.to_string()))
    }

    /// Read a model [`Trained::save`] wrote: a missing or bad header, or
    /// weights for another architecture, are typed errors.
    pub fn load(path: &Path) -> Result<Self, PsiError> {
        let hp = header_path(path);
        let header_error = |why: String| PsiError::Header {
            file: hp.display().to_string(),
            why,
        };
        let bytes = gentlegrip_core::read_capped::read_bytes(
            &hp,
            gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
        )
        .map_err(|e| header_error(e.to_string()))?;
        let header = parse_header(&bytes).map_err(header_error)?;
        let psi = gentlegrip_burn::load(
            Psi::new(&header.architecture, &gentlegrip_burn::device()),
            path,
        )?;
        Ok(Trained {
            psi,
            architecture: header.architecture,
            scaling: header.scaling,
        })
    }

    /// A model from a header and the weights' bytes (`name` for messages):
    /// what a plugin loads through its build context.
    pub fn from_bytes(header: &Header, weights: Vec<u8>, name: &str) -> Result<Self, PsiError> {
        let psi = gentlegrip_burn::load_bytes(
            Psi::new(&header.architecture, &gentlegrip_burn::device()),
            weights,
            name,
        )?;
        Ok(Trained {
            psi,
            architecture: header.architecture,
            scaling: header.scaling.clone(),
        })
    }
}
