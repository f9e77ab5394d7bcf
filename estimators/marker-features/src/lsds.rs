//! One row of LSDS's slip-detection columns from our features: the loader's
//! [`gentlegrip_datasets::lsds::LsdsRow`], re-exported.

pub use gentlegrip_datasets::lsds::LsdsRow;
