#![no_main]
//! Fuzz target `calibration_json`: arbitrary bytes, read as a loader reads a file, give a
//! typed error or a valid value, never a panic.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = gentlegrip_polynomial_calibration::Calibration::from_json(&text, "<fuzz>");
});
