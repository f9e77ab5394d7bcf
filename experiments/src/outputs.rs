//! Output paths made ready before the work: a folder is created and shown to take
//! a file, a file is opened for writing, so a bad output folder or file fails at
//! once instead of after minutes of simulation or training; and a folder that
//! remembers the files written into it.

use crate::error::{ExperimentError, Result};
use std::path::{Path, PathBuf};

/// Create `dir` (and its parents) and show that a file can be created in it.
pub fn ready_dir(dir: &Path) -> Result<()> {
    let not_writable = |e| {
        ExperimentError::io(
            dir,
            format!("output folder {} is not writable", dir.display()),
            e,
        )
    };
    std::fs::create_dir_all(dir).map_err(not_writable)?;
    let probe = dir.join(format!(".gentlegrip-probe-{}", std::process::id()));
    std::fs::File::create(&probe).map_err(not_writable)?;
    // The probe only showed that writing works; a leftover is harmless.
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Create `file`'s folder and open `file` for writing without truncating it (a
/// file that did not exist is removed again), so the later write will succeed.
pub fn ready_file(file: &Path) -> Result<()> {
    let not_writable = |e| {
        ExperimentError::io(
            file,
            format!("output file {} is not writable", file.display()),
            e,
        )
    };
    if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(not_writable)?;
    }
    let existed = file.exists();
    std::fs::OpenOptions::new()
        .write(true)
        .create(true)
        .truncate(false)
        .open(file)
        .map_err(not_writable)?;
    if !existed {
        let _ = std::fs::remove_file(file);
    }
    Ok(())
}

/// The file an output option names: `out` itself, or `default_name` inside it
/// when `out` is an existing folder or is written with a trailing `/`.
pub fn file_in(out: &Path, default_name: &str) -> PathBuf {
    let written_as_folder = out
        .as_os_str()
        .to_string_lossy()
        .ends_with(std::path::is_separator);
    if written_as_folder || out.is_dir() {
        out.join(default_name)
    } else {
        out.to_path_buf()
    }
}

/// An output folder that remembers the files written into it.
pub struct OutDir {
    dir: PathBuf,
    files: Vec<PathBuf>,
}

impl OutDir {
    /// Create `dir` (and its parents).
    pub fn create(dir: &Path) -> Result<Self> {
        std::fs::create_dir_all(dir)
            .map_err(|e| ExperimentError::io(dir, format!("cannot create {}", dir.display()), e))?;
        Ok(OutDir {
            dir: dir.to_path_buf(),
            files: Vec::new(),
        })
    }

    /// Write `text` to the file `name` in the folder.
    pub fn write(&mut self, name: &str, text: impl AsRef<[u8]>) -> Result<()> {
        let path = self.dir.join(name);
        std::fs::write(&path, text).map_err(|e| {
            ExperimentError::io(&path, format!("cannot write {}", path.display()), e)
        })?;
        self.files.push(path);
        Ok(())
    }

    /// Write `figure` as `stem.svg` and `stem.png` in the folder.
    pub fn write_figure(&mut self, stem: &str, figure: &crate::plot::Figure) -> Result<()> {
        let encode =
            |e: crate::plot::PlotError| ExperimentError::encode(format!("{stem}.svg/.png"), e);
        self.write(&format!("{stem}.svg"), figure.svg().map_err(encode)?)?;
        self.write(&format!("{stem}.png"), figure.png().map_err(encode)?)
    }

    /// Write `value` as pretty JSON to the file `name` in the folder.
    pub fn write_json(&mut self, name: &str, value: &impl serde::Serialize) -> Result<()> {
        let text = serde_json::to_string_pretty(value)
            .map_err(|e| ExperimentError::encode(name.to_string(), e))?;
        self.write(name, text)
    }

    /// Write the CSV table of `rows` to the file `name` in the folder.
    pub fn write_csv<R: serde::Serialize>(
        &mut self,
        name: &str,
        rows: impl IntoIterator<Item = R>,
    ) -> Result<()> {
        let text = crate::csv_rows::to_text(rows)?;
        self.write(name, text)
    }

    /// The files written, in order.
    pub fn into_files(self) -> Vec<PathBuf> {
        self.files
    }
}

/// Write `report` as `dir/report.json` (a new folder, or one of earlier
/// results) and return the files written: for experiments whose only file is
/// their report.
pub fn report_only(dir: &Path, report: &impl serde::Serialize) -> Result<Vec<PathBuf>> {
    let mut out = OutDir::create(dir)?;
    out.write_json("report.json", report)?;
    Ok(out.into_files())
}

/// Write `value` as pretty JSON to `path`.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| ExperimentError::encode(path.display().to_string(), e))?;
    std::fs::write(path, text)
        .map_err(|e| ExperimentError::io(path, format!("cannot write {}", path.display()), e))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("gentlegrip-outputs-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn a_path_under_a_regular_file_is_refused_and_a_new_folder_made() {
        let dir = scratch("ready");
        ready_dir(&dir).unwrap();
        assert!(dir.is_dir());
        let file = dir.join("plain");
        std::fs::write(&file, "x").unwrap();
        let e = ready_dir(&file.join("sub")).unwrap_err().to_string();
        assert!(e.contains("is not writable"), "{e}");
        let e = ready_file(&file.join("x.csv")).unwrap_err().to_string();
        assert!(e.contains("is not writable"), "{e}");
        // A file that will be written is neither created nor truncated by the check.
        ready_file(&dir.join("new.csv")).unwrap();
        assert!(!dir.join("new.csv").exists());
        ready_file(&file).unwrap();
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    }

    #[test]
    fn a_folder_gets_the_default_name_inside() {
        let dir = scratch("file-in");
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(file_in(&dir, "m.bpk"), dir.join("m.bpk"));
        assert_eq!(file_in(Path::new("new/"), "m.bpk"), Path::new("new/m.bpk"));
        assert_eq!(
            file_in(Path::new("new/w.bpk"), "m.bpk"),
            Path::new("new/w.bpk")
        );
    }
}
