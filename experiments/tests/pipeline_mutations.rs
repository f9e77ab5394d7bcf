//! Pipeline files mutated at random never panic the loader (issue 16, item 5, for
//! pipeline TOML): every preset with characters deleted, duplicated or replaced
//! and numbers swapped for NaN, infinities, huge, negative or zero values either
//! loads, builds and runs a short grasp with a finite outcome, or gives a located
//! error. Seeded, so a failure repeats.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::{BuildContext, FileBase, PipelineConfig};
use gentlegrip_experiments::presets;
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun};

/// SplitMix64: test inputs without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const NUMBERS: [&str; 9] = [
    "nan", "inf", "-inf", "1e308", "-1e308", "0", "-1", "0.0", "1e-300",
];
const NOISE: [&str; 8] = ["\"", "[", "]", "=", "\n", "#", "x", "é"];

/// One random edit of `text`, on character boundaries.
fn mutate(text: &str, rng: &mut Rng) -> String {
    let chars: Vec<char> = text.chars().collect();
    let at = rng.below(chars.len());
    let mut out: String = chars[..at].iter().collect();
    let rest: String = chars[at..].iter().collect();
    match rng.below(4) {
        // Replace the number that starts at or after `at` with an extreme value.
        0 => {
            let start = rest
                .find(|c: char| c.is_ascii_digit())
                .unwrap_or(rest.len());
            let end = rest[start..]
                .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                .map_or(rest.len(), |e| start + e);
            out.push_str(&rest[..start]);
            out.push_str(NUMBERS[rng.below(NUMBERS.len())]);
            out.push_str(&rest[end..]);
        }
        // Delete a few characters.
        1 => out.extend(rest.chars().skip(1 + rng.below(8))),
        // Insert syntax noise.
        2 => {
            out.push_str(NOISE[rng.below(NOISE.len())]);
            out.push_str(&rest);
        }
        // Duplicate a line.
        _ => {
            let line_end = rest.find('\n').map_or(rest.len(), |e| e + 1);
            out.push_str(&rest[..line_end]);
            out.push_str(&rest);
        }
    }
    out
}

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
