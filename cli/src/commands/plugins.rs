//! `gentlegrip plugins`: the registry as a table or JSON.

use gentlegrip_core::registry::{self, PluginDescriptor};
use std::fmt::Write;

/// The registry as a human-readable table, grouped by kind.
pub fn table() -> String {
    let mut out = String::new();
    let all = registry::plugins();
    let mut kind = None;
    for d in &all {
        if kind != Some(d.kind) {
            kind = Some(d.kind);
            let _ = writeln!(out, "\n{}s", d.kind);
        }
        describe(&mut out, d);
    }
    let _ = writeln!(out, "\n{} plugin(s) registered", all.len());
    out
}

fn describe(out: &mut String, d: &PluginDescriptor) {
    let _ = writeln!(out, "  {:<24} {}", d.type_name, d.summary);
    let _ = writeln!(out, "  {:<24} paper: {}; {}", "", d.paper, d.equation);
    let _ = writeln!(out, "  {:<24} crate: {}", "", d.crate_name);
    for p in d.params {
        let range = if p.min.is_finite() || p.max.is_finite() {
            p.range_text()
        } else if p.unit.is_empty() || p.unit == "1" {
            String::new()
        } else {
            p.unit.to_string()
        };
        let _ = writeln!(
            out,
            "  {:<24}   {:<24} default {:<10} {:<24} {}",
            "",
            p.name,
            p.default.to_string(),
            range,
            p.doc
        );
    }
}

/// The registry as JSON (an array of descriptors).
pub fn json() -> Result<String, serde_json::Error> {
    serde_json::to_string_pretty(&registry::plugins())
}
