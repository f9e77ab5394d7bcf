//! The preset pipelines, built into the library: each preset's TOML text and the
//! files it names (a calibration, a detector's weights), so the experiments run
//! from any folder and after `cargo install`.
//!
//! Until the pipeline loader can take a file's bytes from memory, a preset that
//! names files is run from a copy of the presets in the system's temporary
//! folder ([`folder`]): written once per content (the folder's name carries a
//! hash of every preset and file), and checked byte for byte before each use.

use crate::error::{ExperimentError, Result};
use gentlegrip_core::PipelineConfig;
use gentlegrip_sim::batch::PipelineSource;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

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

static ALL: [Preset; 12] = [
    preset!("baseline-constant-force"),
    preset!("baseline-magnetic", CALIBRATION),
    preset!("baseline-robotiq-optoforce"),
    preset!("biotac-gmm-pid"),
    preset!("biotac-lstm-pid", DETECTOR),
    preset!("gentle-g1", CALIBRATION),
    preset!("gentle-g2", CALIBRATION),
    preset!("gentle-g3", CALIBRATION),
    preset!("kaboli-alg1"),
    preset!("kaboli-alg2"),
    preset!("kaboli-builtin"),
    preset!("kaboli-minimum-force"),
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

/// 64-bit FNV-1a over every preset's name, text and files: names the copy's folder.
fn content_hash() -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for b in bytes.iter().chain([0xff].iter()) {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for p in &ALL {
        eat(p.name.as_bytes());
        eat(p.text.as_bytes());
        for (name, bytes) in p.files {
            eat(name.as_bytes());
            eat(bytes);
        }
    }
    h
}

/// Write `bytes` to `path` unless it already holds them; through a file of this
/// process renamed into place, so a reader never sees half a file.
fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<()> {
    if std::fs::read(path).is_ok_and(|b| b == bytes) {
        return Ok(());
    }
    let cannot = |e| ExperimentError::io(path, format!("cannot write {}", path.display()), e);
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(cannot)?;
    }
    let partial = path.with_extension(format!("partial-{}", std::process::id()));
    std::fs::write(&partial, bytes).map_err(cannot)?;
    std::fs::rename(&partial, path).map_err(cannot)
}

/// Write every preset and the files it names under `root/pipelines`, each as
/// its text names it; returns `root/pipelines`.
fn write_all(root: &Path) -> Result<PathBuf> {
    let dir = root.join("pipelines");
    for p in &ALL {
        write_if_changed(&dir.join(format!("{}.toml", p.name)), p.text.as_bytes())?;
        for (name, bytes) in p.files {
            write_if_changed(&dir.join(name), bytes)?;
        }
    }
    Ok(dir)
}

/// A folder holding every preset as `<name>.toml`, with the files they name where
/// they name them: a copy in the system's temporary folder, written on first use.
/// Tests and benchmarks that need preset files on disk use it; the experiments
/// use it for presets that name files.
pub fn folder() -> Result<PathBuf> {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    if let Some(dir) = DIR.get() {
        // Checked again on every use: a cleaned temporary folder is written anew.
        return write_all(dir.parent().unwrap_or(dir));
    }
    let root = std::env::temp_dir().join(format!(
        "gentlegrip-{}-presets-{:016x}",
        env!("CARGO_PKG_VERSION"),
        content_hash()
    ));
    let dir = write_all(&root)?;
    Ok(DIR.get_or_init(|| dir).clone())
}

/// Every preset's file in [`folder`], sorted by name.
pub fn paths() -> Result<Vec<PathBuf>> {
    let dir = folder()?;
    Ok(ALL
        .iter()
        .map(|p| dir.join(format!("{}.toml", p.name)))
        .collect())
}

/// The pipeline `name`: from `dir/<name>.toml` when an override folder is
/// given, else the built-in preset. Checked once, so a bad pipeline fails before
/// any trial runs.
pub fn source(name: &str, dir: Option<&Path>) -> Result<Arc<PipelineSource>> {
    if let Some(dir) = dir {
        return Ok(Arc::new(PipelineSource::load(
            &dir.join(format!("{name}.toml")),
        )?));
    }
    let preset = get(name)?;
    let origin = format!("built-in preset `{name}`");
    let base_dir = if preset.files.is_empty() {
        None
    } else {
        Some(folder()?)
    };
    gentlegrip_core::toml_file::with_base_dir(base_dir.as_deref(), || {
        PipelineConfig::from_toml(preset.text, &origin)
    })?;
    Ok(Arc::new(PipelineSource {
        origin,
        text: preset.text.to_string(),
        base_dir,
    }))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;

    #[test]
    fn every_preset_loads_built_in_and_from_the_copy() {
        let dir = folder().unwrap();
        for p in all() {
            source(p.name, None).unwrap();
            source(p.name, Some(&dir)).unwrap();
        }
        let e = get("gentle-g4").unwrap_err().to_string();
        assert!(e.contains("gentle-g4") && e.contains("gentle-g3"), "{e}");
    }

    #[test]
    fn a_changed_copy_is_written_anew() {
        // A folder of this test's own: the shared copy may be in use by other tests.
        let root =
            std::env::temp_dir().join(format!("gentlegrip-presets-test-{}", std::process::id()));
        let dir = write_all(&root).unwrap();
        let file = dir.join("calibration/magnetic-sim.json");
        std::fs::write(&file, "{}").unwrap();
        write_all(&root).unwrap();
        assert_eq!(std::fs::read(&file).unwrap(), CALIBRATION[0].1);
        assert!(root.join("models/biotac-detector.bpk").is_file());
        std::fs::remove_dir_all(&root).unwrap();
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
