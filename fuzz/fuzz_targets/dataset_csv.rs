#![no_main]
//! Fuzz target `dataset_csv`: arbitrary bytes, read as a loader reads a file, give a
//! typed error or a valid value, never a panic.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = gentlegrip_datasets::lsds::SlipDetectionFile::parse(&text, "<fuzz>");
    let _ = gentlegrip_datasets::lsds::SeverityRun::parse(&text, "<fuzz>");
    let _ = gentlegrip_datasets::bts3::Bts3::parse(&text, "<fuzz>");
});
