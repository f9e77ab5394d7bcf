#![no_main]
//! Fuzz target `pipeline_toml`: arbitrary bytes, read as a loader reads a file, give a
//! typed error or a valid value, never a panic.

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = gentlegrip_experiments::presets::all();
    if let Ok(config) = gentlegrip_core::PipelineConfig::parse(
        &text,
        "<fuzz>",
        gentlegrip_core::FileBase::Embedded(&[]),
    ) {
        let _ = config.into_builder(&gentlegrip_core::BuildContext::new(&config.files));
    }
});
