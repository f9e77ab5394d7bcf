#![no_main]
//! Fuzz target `model_headers`: arbitrary bytes, read as a loader reads a file, give a
//! typed error or a valid value, never a panic.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = gentlegrip_visuotactile::file::parse_header(data);
    let _ = gentlegrip_slip_classifier::SlipClassifier::from_json(&text);
});
