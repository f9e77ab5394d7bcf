//! Reading TOML files with errors that name the file, line:column and key.
//!
//! Shared by pipeline files ([`crate::PipelineConfig`]) and by every other
//! user-written file (object catalogs, scenarios), so all of them report
//! mistakes the same way.

use serde::de::DeserializeOwned;
use std::fmt;
use std::path::Path;
use toml::de::DeValue;

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum KeySegment {
    /// A table key.
    Key(String),
    /// An array index.
    Index(usize),
}

/// A key path as text: `objects[3].mass_kg`.
pub fn path_text(path: &[KeySegment]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            KeySegment::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            KeySegment::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// 1-based (line, column) of a byte offset in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rfind('\n').map_or(offset, |i| offset - i - 1) + 1;
    (line, column)
}

/// Parse a whole document into a spanned value tree (the root is a table).
pub fn parse_document(text: &str) -> Result<toml::Spanned<DeValue<'_>>, toml::de::Error> {
    let table = toml::de::DeTable::parse(text)?;
    let span = table.span();
    Ok(toml::Spanned::new(span, DeValue::Table(table.into_inner())))
}

/// Byte span of the value at `path`, or of the deepest prefix of it that exists.
pub fn span_at(root: &toml::Spanned<DeValue<'_>>, path: &[KeySegment]) -> std::ops::Range<usize> {
    let mut cur = root;
    for seg in path {
        let next = match seg {
            KeySegment::Key(k) => cur.get_ref().get(k.as_str()),
            KeySegment::Index(i) => cur.get_ref().get(*i),
        };
        match next {
            Some(n) => cur = n,
            None => break,
        }
    }
    cur.span()
}

/// 1-based (line, column) of the value at `path` in `text` ((0, 0) if the text does not parse).
pub fn position_of(text: &str, path: &[KeySegment]) -> (usize, usize) {
    match parse_document(text) {
        Ok(root) => line_col(text, span_at(&root, path).start),
        Err(_) => (0, 0),
    }
}

/// A mistake at a place in a file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub struct FileError {
    /// The file (or other origin).
    pub origin: String,
    /// 1-based line, 0 if unknown.
    pub line: usize,
    /// 1-based column, 0 if unknown.
    pub column: usize,
    /// Dotted key path, empty if none.
    pub key: String,
    /// What is wrong.
    pub message: String,
}

/// Write `origin[:line:column][: key `key`]`, the prefix of every located message.
pub fn write_location(
    f: &mut fmt::Formatter<'_>,
    origin: &str,
    line: usize,
    column: usize,
    key: &str,
) -> fmt::Result {
    write!(f, "{origin}")?;
    if line > 0 {
        write!(f, ":{line}:{column}")?;
    }
    if !key.is_empty() {
        write!(f, ": key `{key}`")?;
    }
    Ok(())
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_location(f, &self.origin, self.line, self.column, &self.key)?;
        write!(f, ": {}", self.message)
    }
}

impl FileError {
    /// An error at `path` in `text`, located by parsing the text again.
    pub fn at(text: &str, origin: &str, path: &[KeySegment], message: impl Into<String>) -> Self {
        let (line, column) = position_of(text, path);
        FileError {
            origin: origin.to_string(),
            line,
            column,
            key: path_text(path),
            message: message.into(),
        }
    }
}

/// The key path of a serde error.
pub(crate) fn serde_path(path: &serde_path_to_error::Path) -> Vec<KeySegment> {
    path.iter()
        .filter_map(|s| match s {
            serde_path_to_error::Segment::Map { key } => Some(KeySegment::Key(key.clone())),
            serde_path_to_error::Segment::Seq { index } => Some(KeySegment::Index(*index)),
            _ => None,
        })
        .collect()
}

/// Deserialize `text` into `T`; syntax and type errors come back located.
pub fn from_str<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, FileError> {
    let located = |offset: Option<usize>, path: &[KeySegment], message: String| {
        let (line, column) = offset.map_or((0, 0), |o| line_col(text, o));
        FileError {
            origin: origin.to_string(),
            line,
            column,
            key: path_text(path),
            message,
        }
    };
    let root = parse_document(text).map_err(|e| {
        located(
            e.span().map(|s| s.start),
            &[],
            format!("invalid TOML: {}", e.message()),
        )
    })?;
    let de = toml::Deserializer::parse(text).map_err(|e| {
        located(
            e.span().map(|s| s.start),
            &[],
            format!("invalid TOML: {}", e.message()),
        )
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = serde_path(e.path());
        let inner = e.into_inner();
        let offset = inner
            .span()
            .map(|s| s.start)
            .unwrap_or_else(|| span_at(&root, &path).start);
        located(Some(offset), &path, inner.message().to_string())
    })
}

/// Read and deserialize a file (at most [`crate::read_capped::CONFIG_FILE_MAX_BYTES`]);
/// the error names the file.
pub fn read<T: DeserializeOwned>(path: impl AsRef<Path>) -> Result<(T, String), FileError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    let value = from_str(&text, &path.display().to_string())?;
    Ok((value, text))
}

/// The text of a configuration file (at most
/// [`crate::read_capped::CONFIG_FILE_MAX_BYTES`]); the error names the file.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    crate::read_capped::read_text(path, crate::read_capped::CONFIG_FILE_MAX_BYTES).map_err(|e| {
        FileError {
            origin: path.display().to_string(),
            line: 0,
            column: 0,
            key: String::new(),
            message: format!("cannot read file: {e}"),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Item {
        name: String,
        mass_kg: f64,
    }
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Doc {
        items: Vec<Item>,
    }

    #[test]
    fn type_errors_are_located() {
        let text =
            "[[items]]\nname = \"a\"\nmass_kg = 1.0\n\n[[items]]\nname = \"b\"\nmass_kg = \"x\"\n";
        let e = from_str::<Doc>(text, "cat.toml").unwrap_err();
        assert_eq!(e.key, "items[1].mass_kg");
        assert_eq!(e.line, 7);
        assert!(e.to_string().starts_with("cat.toml:7:"), "{e}");
    }

    #[test]
    fn positions_of_keys() {
        let text = "a = 1\n[b]\nc = [1, 2]\n";
        let p = [KeySegment::Key("b".into()), KeySegment::Key("c".into())];
        assert_eq!(position_of(text, &p), (3, 5));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
    }
}
