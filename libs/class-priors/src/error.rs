//! Why a prior catalog could not be read or a class not found.

use gentlegrip_core::toml_file::FileError;

/// Why a prior catalog could not be read, or a class or catalog not found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PriorError {
    /// The file could not be read or parsed, or a value in it is wrong (located).
    #[error(transparent)]
    File(#[from] FileError),
    /// No class of that name in the catalog.
    #[error("no class `{name}` in prior catalog `{catalog}` (known: {known})")]
    UnknownClass {
        /// The name asked for.
        name: String,
        /// The catalog's name.
        catalog: String,
        /// The classes it has.
        known: String,
    },
    /// No built-in catalog of that name.
    #[error("no built-in prior catalog `{name}` (known: {known})")]
    UnknownCatalog {
        /// The name asked for.
        name: String,
        /// The built-in catalogs.
        known: String,
    },
}
