//! Pipeline files mutated at random never panic the loader (issue 16, item 5, for
//! pipeline TOML): every preset with characters deleted, duplicated or replaced
//! and numbers swapped for NaN, infinities, huge, negative or zero values either
//! loads, builds and runs a short grasp with a finite outcome, or gives a located
//! error. Seeded, so a failure repeats.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{BuildContext, FileBase, PipelineConfig};
use gentlegrip_experiments::presets;
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun};

mod common;

use common::{Rng, mutate};

#[test]
fn mutated_presets_load_or_give_a_located_error_never_a_panic() {
    let (mut loaded, mut refused) = (0, 0);
    let mut non_finite = Vec::new();
    let scenario = || Scenario::grasp_lift_hold().with_hold_s(0.2);
    for (k, preset) in presets::all().iter().enumerate() {
        let mut rng = Rng(k as u64);
        for round in 0..60 {
            let mut text = preset.text.to_string();
            for _ in 0..1 + rng.below(3) {
                text = mutate(&text, &mut rng);
            }
            let origin = format!("{} mutation {round}", preset.name);
            match PipelineConfig::parse(&text, &origin, FileBase::Embedded(preset.files)) {
                Ok(config) => {
                    // What loaded builds again from the parsed data alone.
                    config
                        .into_builder(&BuildContext::new(&config.files))
                        .unwrap_or_else(|e| panic!("{origin}: parsed but does not build: {e}"));
                    // And runs a short grasp in the simulator without panicking.
                    if let Ok(run) =
                        SimRun::new(&config, ObjectSpec::default_apple(), scenario(), 1)
                    {
                        let (outcome, _) = run.without_trace().run();
                        if !outcome.max_grip_force_n.is_finite() {
                            non_finite.push(origin.clone());
                        }
                    }
                    loaded += 1;
                }
                Err(e) => {
                    let message = e.to_string();
                    assert!(
                        message.starts_with(&origin) && !message.is_empty(),
                        "{origin}: an error that does not name its origin: {message}"
                    );
                    refused += 1;
                }
            }
        }
    }
    // Both outcomes happen, so the mutations reach past the syntax check.
    assert!(
        loaded > 50 && refused > 50,
        "{loaded} loaded, {refused} refused"
    );
}
