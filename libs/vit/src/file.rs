//! A trained ViT on disk: burn's weights (`x.bpk`) and a JSON header beside
//! them (`x.json`) with the sizes and the class labels, both checked on load.

use crate::arch::VitArchitecture;
use crate::error::VitError;
use crate::model::Vit;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What is saved beside the weights.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// The sizes.
    pub architecture: VitArchitecture,
    /// One label per class, in the logits' order (`hard`, `deformable`).
    pub labels: Vec<String>,
}

/// The header beside a weights file (`x.bpk` → `x.json`).
pub fn header_path(weights: &Path) -> PathBuf {
    weights.with_extension("json")
}

/// A header's JSON, checked: sizes that make a network, one distinct,
/// non-empty label per class.
pub fn parse_header(bytes: &[u8]) -> Result<Header, String> {
    let header: Header = serde_json::from_slice(bytes).map_err(|e| e.to_string())?;
    if let Some(why) = header.architecture.problem() {
        return Err(format!("architecture: {why}"));
    }
    if header.labels.len() != header.architecture.classes {
        return Err(format!(
            "{} labels for {} classes",
            header.labels.len(),
            header.architecture.classes
        ));
    }
    let mut seen = std::collections::HashSet::new();
    if let Some(bad) = header
        .labels
        .iter()
        .find(|l| l.is_empty() || l.len() > 64 || !seen.insert(l.as_str()))
    {
        return Err(format!("label `{bad}` is empty, too long or repeated"));
    }
    Ok(header)
}

/// A weights path whose header would be the file itself (`x.json`).
fn check_weights_path(path: &Path) -> Result<(), VitError> {
    if header_path(path) == path {
        return Err(VitError::File {
            file: path.display().to_string(),
            why: "a weights file may not end in .json: its header goes there".into(),
        });
    }
    Ok(())
}

/// Write `vit`'s weights to `path` and `header` beside it.
pub fn save(vit: &Vit, header: &Header, path: &Path) -> Result<(), VitError> {
    check_weights_path(path)?;
    gentlegrip_burn::save(vit.clone(), path).map_err(|e| VitError::File {
        file: path.display().to_string(),
        why: e.to_string(),
    })?;
    let hp = header_path(path);
    let json = serde_json::to_string_pretty(header).map_err(|e| VitError::File {
        file: hp.display().to_string(),
        why: e.to_string(),
    })?;
    std::fs::write(&hp, json).map_err(|e| VitError::File {
        file: hp.display().to_string(),
        why: e.to_string(),
    })
}

/// Read what [`save`] wrote: a missing or bad header, or weights for
/// another architecture, are typed errors naming the file.
pub fn load(path: &Path) -> Result<(Vit, Header), VitError> {
    check_weights_path(path)?;
    let hp = header_path(path);
    let header_error = |why: String| VitError::File {
        file: hp.display().to_string(),
        why,
    };
    let bytes = gentlegrip_core::read_capped::read_bytes(
        &hp,
        gentlegrip_core::read_capped::CONFIG_FILE_MAX_BYTES,
    )
    .map_err(|e| header_error(e.to_string()))?;
    let header = parse_header(&bytes).map_err(header_error)?;
    let device = gentlegrip_burn::device();
    let vit =
        gentlegrip_burn::load(Vit::new(&header.architecture, &device)?, path).map_err(|e| {
            VitError::File {
                file: path.display().to_string(),
                why: e.to_string(),
            }
        })?;
    Ok((vit, header))
}

/// A ViT from a header and its weights' bytes (`name` for messages): what a
/// plugin loads through its build context.
pub fn from_bytes(header: &Header, weights: Vec<u8>, name: &str) -> Result<Vit, VitError> {
    let device = gentlegrip_burn::device();
    gentlegrip_burn::load_bytes(Vit::new(&header.architecture, &device)?, weights, name).map_err(
        |e| VitError::File {
            file: name.to_string(),
            why: e.to_string(),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiny() -> VitArchitecture {
        VitArchitecture {
            image_size: 16,
            patch_size: 8,
            dim: 8,
            depth: 1,
            heads: 2,
            dim_head: 4,
            mlp_dim: 8,
            ..VitArchitecture::default()
        }
    }

    #[test]
    fn a_saved_model_loads_back_and_bad_files_are_named() {
        let dir = std::env::temp_dir().join(format!("gg-vit-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.bpk");
        let vit = Vit::new(&tiny(), &gentlegrip_burn::device()).unwrap();
        let header = Header {
            architecture: tiny(),
            labels: vec!["hard".into(), "deformable".into()],
        };
        save(&vit, &header, &path).unwrap();
        let (_, back) = load(&path).unwrap();
        assert_eq!(back, header);
        // Truncated weights, a header for another size, a missing file.
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
        let e = load(&path).unwrap_err();
        assert!(e.to_string().contains("m.bpk"), "{e}");
        let other = Header {
            architecture: VitArchitecture { dim: 16, ..tiny() },
            ..header.clone()
        };
        std::fs::write(&path, &bytes).unwrap();
        std::fs::write(header_path(&path), serde_json::to_string(&other).unwrap()).unwrap();
        assert!(load(&path).is_err());
        let e = load(&dir.join("none.bpk")).unwrap_err();
        assert!(e.to_string().contains("none.json"), "{e}");
        // Labels that do not fit the classes.
        let one = Header {
            labels: vec!["hard".into()],
            ..header
        };
        assert!(parse_header(serde_json::to_string(&one).unwrap().as_bytes()).is_err());
        // Weights named like their header.
        assert!(save(&vit, &one, &dir.join("w.json")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
