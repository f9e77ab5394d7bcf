//! The preset pipelines, built into the library: each preset's TOML text and the
//! files it names (a calibration, a detector's weights), so the experiments run
//! from any folder and after `cargo install`.
//!
//! A built-in preset resolves the files it names from memory
//! ([`gentlegrip_core::FileBase::Embedded`]); a folder given instead overrides it.

use crate::error::{ExperimentError, Result};
use gentlegrip_core::{FileBase, PipelineConfig};
use gentlegrip_sim::batch::PipelineSource;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One preset pipeline.
#[derive(Debug, Clone, Copy)]
pub struct Preset {
    /// Its name, the file's stem (`gentle-g3`).
    pub name: &'static str,
    /// The pipeline file's text.
    pub text: &'static str,
    /// The files the text names, as written there (relative to the preset's
    /// folder), with their bytes.
    pub files: &'static [(&'static str, &'static [u8])],
}

const CALIBRATION: &[(&str, &[u8])] = &[(
    "calibration/magnetic-sim.json",
    include_bytes!("../../pipelines/calibration/magnetic-sim.json"),
)];

/// The detector's weights and the architecture file that `files::load` reads beside them.
const DETECTOR: &[(&str, &[u8])] = &[
    (
        "../models/biotac-detector.bpk",
        include_bytes!("../../models/biotac-detector.bpk"),
    ),
    (
        "../models/biotac-detector.json",
        include_bytes!("../../models/biotac-detector.json"),
    ),
];

/// Paper 002's models: the severity LSTM (weights and header) and the slip forest.
const GELSIGHT_MODELS: &[(&str, &[u8])] = &[
    (
        "../models/lsds-severity.bpk",
        include_bytes!("../../models/lsds-severity.bpk"),
    ),
    (
        "../models/lsds-severity.json",
        include_bytes!("../../models/lsds-severity.json"),
    ),
    (
        "../models/lsds-slip-forest-rates.json",
        include_bytes!("../../models/lsds-slip-forest-rates.json"),
    ),
];

/// Paper 003's visuotactile model ψ: weights and header.
const FIRM_GRASP_MODELS: &[(&str, &[u8])] = &[
    (
        "../models/firm-grasp-psi.bpk",
        include_bytes!("../../models/firm-grasp-psi.bpk"),
    ),
    (
        "../models/firm-grasp-psi.json",
        include_bytes!("../../models/firm-grasp-psi.json"),
    ),
];

const VIT_MODEL: &[(&str, &[u8])] = &[
    (
        "../models/vit-material.bpk",
        include_bytes!("../../models/vit-material.bpk"),
    ),
    (
        "../models/vit-material.json",
        include_bytes!("../../models/vit-material.json"),
    ),
];

macro_rules! preset {
    ($name:literal) => {
        preset!($name, &[])
    };
    ($name:literal, $files:expr) => {
        Preset {
            name: $name,
            text: include_str!(concat!("../../pipelines/", $name, ".toml")),
            files: $files,
        }
    };
}

static ALL: [Preset; 19] = [
    preset!("baseline-constant-force"),
    preset!("baseline-magnetic", CALIBRATION),
    preset!("baseline-robotiq-optoforce"),
    preset!("biotac-gmm-pid"),
    preset!("biotac-lstm-pid", DETECTOR),
    preset!("firm-grasp-class-prior"),
    preset!("firm-grasp-naive"),
    preset!("firm-grasp-visuotactile", FIRM_GRASP_MODELS),
    preset!("gelsight-slip-lqr", GELSIGHT_MODELS),
    preset!("gentle-g1", CALIBRATION),
    preset!("gentle-g2", CALIBRATION),
    preset!("gentle-g3", CALIBRATION),
    preset!("hybrid-g3-class-prior"),
    preset!("hybrid-g3-visuotactile", FIRM_GRASP_MODELS),
    preset!("kaboli-alg1"),
    preset!("kaboli-alg2"),
    preset!("kaboli-builtin"),
    preset!("kaboli-minimum-force"),
    preset!("vit-confidence-gelsight", VIT_MODEL),
];

/// Every preset, sorted by name.
pub fn all() -> &'static [Preset] {
    &ALL
}

/// The preset called `name`.
pub fn get(name: &str) -> Result<&'static Preset> {
    ALL.iter()
        .find(|p| p.name == name)
        .ok_or_else(|| ExperimentError::UnknownPreset {
            name: name.to_string(),
            known: ALL.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
        })
}

impl Preset {
    /// The preset parsed and checked, the files it names served from memory.
    pub fn config(&self) -> Result<PipelineConfig> {
        Ok(PipelineConfig::parse(
            self.text,
            &self.origin(),
            FileBase::Embedded(self.files),
        )?)
    }

    /// How messages name it.
    pub fn origin(&self) -> String {
        format!("built-in preset `{}`", self.name)
    }
}

/// The pipeline `name`: from `dir/<name>.toml` when an override folder is
/// given, else the built-in preset. Checked once, so a bad pipeline fails before
/// any trial runs.
pub fn source(name: &str, dir: Option<&Path>) -> Result<Arc<PipelineSource>> {
    source_with(name, dir, &[])
}

/// One change to a pipeline file before it is parsed: a dotted key
/// (`control_rate_hz`, `detector.noise_window_s`) and the value it takes. An
/// ablation is a list of them.
pub type Override = (&'static str, toml::Value);

/// [`source`] with `overrides` applied to the file's text first; the origin names
/// them. A key whose table is missing is an error, so an override cannot
/// silently miss its stage.
pub fn source_with(
    name: &str,
    dir: Option<&Path>,
    overrides: &[Override],
) -> Result<Arc<PipelineSource>> {
    if overrides.is_empty() {
        if let Some(dir) = dir {
            return Ok(Arc::new(PipelineSource::load(
                &dir.join(format!("{name}.toml")),
            )?));
        }
        let preset = get(name)?;
        return Ok(Arc::new(PipelineSource {
            origin: preset.origin(),
            config: preset.config()?,
        }));
    }
    let (text, origin, base) = match dir {
        Some(dir) => {
            let path = dir.join(format!("{name}.toml"));
            let text = std::fs::read_to_string(&path)
                .map_err(|e| ExperimentError::io(&path, "read the pipeline file", e))?;
            (
                text,
                path.display().to_string(),
                FileBase::Dir(dir.to_path_buf()),
            )
        }
        None => {
            let preset = get(name)?;
            (
                preset.text.to_string(),
                preset.origin(),
                FileBase::Embedded(preset.files),
            )
        }
    };
    let changed = apply_overrides(&text, &origin, overrides)?;
    let shown: Vec<String> = overrides
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect();
    let origin = format!("{origin} with {}", shown.join(", "));
    Ok(Arc::new(PipelineSource {
        config: PipelineConfig::parse(&changed, &origin, base)?,
        origin,
    }))
}

/// `text` (a pipeline file) with every override set; the result is TOML again.
fn apply_overrides(text: &str, origin: &str, overrides: &[Override]) -> Result<String> {
    let mut root: toml::Table =
        toml::from_str(text).map_err(|e| ExperimentError::data(origin, e.to_string()))?;
    for (key, value) in overrides {
        let mut path: Vec<&str> = key.split('.').collect();
        let last = path.pop().unwrap_or_default();
        let mut table = &mut root;
        for segment in path {
            table = table
                .get_mut(segment)
                .and_then(toml::Value::as_table_mut)
                .ok_or_else(|| {
                    ExperimentError::data(origin, format!("no table `{segment}` for `{key}`"))
                })?;
        }
        table.insert(last.to_string(), value.clone());
    }
    toml::to_string(&root).map_err(|e| ExperimentError::encode(origin, e))
}

/// The folder of the preset files in the source tree, for tests and benchmarks
/// that need them on disk (a program uses [`all`] or [`get`]: they work after
/// `cargo install`, this does not).
pub fn source_tree_folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../pipelines")
}

/// Every preset's file in [`source_tree_folder`], sorted by name.
pub fn source_tree_paths() -> Vec<PathBuf> {
    let dir = source_tree_folder();
    ALL.iter()
        .map(|p| dir.join(format!("{}.toml", p.name)))
        .collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;

    #[test]
    fn overrides_change_the_named_key_and_refuse_a_missing_table() {
        let o: [Override; 2] = [
            ("control_rate_hz", toml::Value::Float(100.0)),
            ("target.mean_replaces_target", toml::Value::Boolean(false)),
        ];
        let s = source_with("gentle-g2", None, &o).unwrap();
        assert!(s.origin.contains("control_rate_hz = 100"), "{}", s.origin);
        assert_eq!(s.config.control_rate_hz, 100.0);
        let missing: [Override; 1] = [("nothing.here", toml::Value::Boolean(true))];
        let e = source_with("gentle-g2", None, &missing).unwrap_err();
        assert!(e.to_string().contains("no table `nothing`"), "{e}");
        // An override the stage does not know is refused by the pipeline's own check.
        let unknown: [Override; 1] = [("target.no_such_key", toml::Value::Boolean(true))];
        assert!(source_with("gentle-g2", None, &unknown).is_err());
    }

    #[test]
    fn every_preset_loads_built_in_and_from_the_source_tree() {
        let dir = source_tree_folder();
        for p in all() {
            let built_in = source(p.name, None).unwrap();
            let on_disk = source(p.name, Some(&dir)).unwrap();
            assert_eq!(
                toml::to_string(&built_in.config).unwrap(),
                toml::to_string(&on_disk.config).unwrap(),
                "{}",
                p.name
            );
        }
        let e = get("gentle-g4").unwrap_err().to_string();
        assert!(e.contains("gentle-g4") && e.contains("gentle-g3"), "{e}");
    }

    #[test]
    fn the_built_in_files_are_the_source_trees() {
        let dir = source_tree_folder();
        for p in all() {
            assert_eq!(
                std::fs::read_to_string(dir.join(format!("{}.toml", p.name))).unwrap(),
                p.text
            );
            for (name, bytes) in p.files {
                assert_eq!(&std::fs::read(dir.join(name)).unwrap(), bytes, "{name}");
            }
        }
    }

    #[test]
    fn the_list_is_every_file_of_the_pipelines_folder() {
        // Built in from `pipelines/`: a preset added there must be added to `ALL`.
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../pipelines");
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        on_disk.sort();
        let built_in: Vec<&str> = all().iter().map(|p| p.name).collect();
        assert_eq!(on_disk, built_in);
    }
}
