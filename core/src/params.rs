//! Declaring a plugin's parameters once.
//!
//! A plugin's parameters are plain data apart from its runtime state: a struct that
//! serde reads from the pipeline file, that is `Clone` and `Debug`, and whose
//! [`ParamSpec`]s (unit, default, range, one-line doc) the
//! registry lists. [`params!`](crate::params!) writes all of that from one
//! declaration per field, so a default is written once:
//!
//! ```
//! gentlegrip_core::params! {
//!     /// Parameters of a made-up ramp.
//!     pub struct RampParams {
//!         /// Force at the start of the ramp.
//!         pub start_n: f64 = 0.5 => float("N", 0.0, 20.0),
//!         /// Ramp duration.
//!         pub duration_s: f64 = 2.0 => float("s", 1e-3, 60.0),
//!         /// Ticks averaged.
//!         pub taps: usize = 4 => int("1", 1, 64),
//!         /// Open when done.
//!         pub open_after: bool = false => flag,
//!         /// A file it reads, relative to the pipeline file.
//!         pub file: String = String::from("ramp.json") => text("ramp.json"),
//!     }
//! }
//! let p = RampParams::default();
//! assert_eq!(p.duration_s, 2.0);
//! assert_eq!(RampParams::PARAMS[1].unit, "s");
//! assert!(RampParams { taps: 0, ..p }.check_ranges().is_err());
//! ```
//!
//! Each field is `doc line(s), name: type = default => kind`, where kind is
//! `float(unit, min, max)`, `int(unit, min, max)`, `flag` or `text(default as
//! written in a file)` (strings, paths and named choices; the registry test checks
//! that the written default and the field's default serialize alike). The macro
//! derives `Debug, Clone, PartialEq, Serialize, Deserialize` with
//! `#[serde(default, deny_unknown_fields)]`, implements `Default`, appends the unit,
//! default and range to each field's doc, and adds `PARAMS` and
//! [`check_ranges`](ParamOutOfRange) to the struct.

use crate::registry::ParamSpec;
use std::fmt;

/// A numeric parameter outside its declared range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub struct ParamOutOfRange {
    /// The parameter's declaration.
    pub param: &'static ParamSpec,
    /// The value set.
    pub value: f64,
}

impl fmt::Display for ParamOutOfRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter `{}` = {} is out of range: allowed {}",
            self.param.name,
            self.value,
            self.param.range_text()
        )
    }
}

/// The first of `values` outside its declaration's range (`None`: all inside).
/// Non-numeric declarations pass. Used by the code [`params!`](crate::params!) writes.
pub fn first_out_of_range(
    specs: &'static [ParamSpec],
    values: &[Option<f64>],
) -> Result<(), ParamOutOfRange> {
    for (param, value) in specs.iter().zip(values) {
        if let Some(value) = *value
            && !param.allows(value)
        {
            return Err(ParamOutOfRange { param, value });
        }
    }
    Ok(())
}

/// The first sentence of a doc comment, without its full stop: the one-line doc
/// of a [`ParamSpec`] (what `gentlegrip plugins` and error messages show). A
/// sentence ends at a `.` followed by white space or the end.
pub const fn first_sentence(doc: &'static str) -> &'static str {
    let doc = doc.trim_ascii();
    let bytes = doc.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'.' && (i + 1 == bytes.len() || bytes[i + 1].is_ascii_whitespace()) {
            let (head, _) = doc.split_at(i);
            return head;
        }
        i += 1;
    }
    doc
}

/// Declare a plugin's parameters once: the struct, its `Default`, its
/// [`ParamSpec`](crate::ParamSpec) list `PARAMS` and `check_ranges`. See the
/// [module docs](mod@crate::params) for the syntax.
#[macro_export]
macro_rules! params {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $(
                $(#[doc = $doc:literal])+
                $fvis:vis $field:ident : $ty:ty = $default:expr => $kind:ident $( ( $($arg:expr),* $(,)? ) )?
            ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, ::serde::Serialize, ::serde::Deserialize)]
        #[serde(default, deny_unknown_fields)]
        $vis struct $name {
            $(
                $(#[doc = $doc])+
                #[doc = ""]
                #[doc = $crate::__param_doc!($kind $( ( $($arg),* ) )?, $default)]
                $fvis $field: $ty,
            )*
        }

        impl ::core::default::Default for $name {
            fn default() -> Self {
                $name { $( $field: $default, )* }
            }
        }

        impl $name {
            /// Every parameter with its unit, default, range and one-line doc, in
            /// declaration order (what the registry lists and the file loader checks).
            pub const PARAMS: &'static [$crate::registry::ParamSpec] = &[
                $( $crate::__param_spec!(
                    $kind $( ( $($arg),* ) )?,
                    stringify!($field),
                    $default,
                    $crate::params::first_sentence(concat!($($doc),+))
                ), )*
            ];

            /// The first numeric parameter outside its declared range, if any.
            pub fn check_ranges(&self) -> ::core::result::Result<(), $crate::params::ParamOutOfRange> {
                $crate::params::first_out_of_range(
                    Self::PARAMS,
                    &[ $( $crate::__param_number!($kind, self.$field) ),* ],
                )
            }
        }
    };
}

/// Implementation detail of [`params!`]: one [`ParamSpec`](crate::ParamSpec).
#[doc(hidden)]
#[macro_export]
macro_rules! __param_spec {
    (float($unit:expr, $min:expr, $max:expr), $name:expr, $default:expr, $doc:expr) => {
        $crate::registry::ParamSpec::float($name, $unit, $default, $min, $max, $doc)
    };
    (int($unit:expr, $min:expr, $max:expr), $name:expr, $default:expr, $doc:expr) => {
        $crate::registry::ParamSpec::int($name, $unit, $default as i64, $min, $max, $doc)
    };
    (flag, $name:expr, $default:expr, $doc:expr) => {
        $crate::registry::ParamSpec::flag($name, $default, $doc)
    };
    (text($written:expr), $name:expr, $default:expr, $doc:expr) => {
        $crate::registry::ParamSpec::text($name, $written, $doc)
    };
}

/// Implementation detail of [`params!`]: the generated doc line of a field.
#[doc(hidden)]
#[macro_export]
macro_rules! __param_doc {
    (float($unit:expr, $min:expr, $max:expr), $default:expr) => {
        concat!(
            "Unit: ",
            $unit,
            ". Default: `",
            stringify!($default),
            "`. Range: [`",
            stringify!($min),
            "`, `",
            stringify!($max),
            "`]."
        )
    };
    (int($unit:expr, $min:expr, $max:expr), $default:expr) => {
        concat!(
            "Unit: ",
            $unit,
            ". Default: `",
            stringify!($default),
            "`. Range: [`",
            stringify!($min),
            "`, `",
            stringify!($max),
            "`]."
        )
    };
    (flag, $default:expr) => {
        concat!("Default: `", stringify!($default), "`.")
    };
    (text($written:expr), $default:expr) => {
        concat!("Default: `\"", $written, "\"`.")
    };
}

/// Implementation detail of [`params!`]: a field's value as a number, for ranges.
#[doc(hidden)]
#[macro_export]
macro_rules! __param_number {
    (float, $value:expr) => {
        Some($value as f64)
    };
    (int, $value:expr) => {
        Some($value as f64)
    };
    ($other:ident, $value:expr) => {
        None
    };
}

#[cfg(test)]
mod tests {
    crate::params! {
        /// Test parameters.
        pub struct Demo {
            /// A gain
            /// over two lines. Then more.
            pub gain: f64 = 2.0 => float("1", 0.0, 10.0),
            /// A count.
            pub count: u32 = 3 => int("1", 1, 5),
            /// A switch.
            pub on: bool = true => flag,
            /// A name.
            pub label: String = String::from("x") => text("x"),
        }
    }

    #[test]
    fn one_declaration_gives_default_specs_and_ranges() {
        let d = Demo::default();
        assert_eq!(
            (d.gain, d.count, d.on, d.label.as_str()),
            (2.0, 3, true, "x")
        );
        let names: Vec<_> = Demo::PARAMS.iter().map(|p| p.name).collect();
        assert_eq!(names, ["gain", "count", "on", "label"]);
        assert_eq!(Demo::PARAMS[0].doc, "A gain over two lines");
        assert!(d.check_ranges().is_ok());
        let e = Demo {
            count: 9,
            ..d.clone()
        }
        .check_ranges()
        .unwrap_err();
        assert_eq!((e.param.name, e.value), ("count", 9.0));
        assert!(
            Demo {
                gain: f64::NAN,
                ..d
            }
            .check_ranges()
            .is_err()
        );
    }

    #[test]
    fn the_one_line_doc_is_the_first_sentence() {
        use super::first_sentence;
        assert_eq!(
            first_sentence(" Gain, 1.5 at most. More here."),
            "Gain, 1.5 at most"
        );
        assert_eq!(first_sentence(" No full stop"), "No full stop");
        assert_eq!(first_sentence(" Ends here."), "Ends here");
    }

    #[test]
    fn unknown_keys_are_refused_and_missing_ones_default() {
        let d: Demo = toml::from_str("gain = 4.0").unwrap();
        assert_eq!((d.gain, d.count), (4.0, 3));
        assert!(toml::from_str::<Demo>("gian = 4.0").is_err());
    }
}
