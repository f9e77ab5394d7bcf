//! Every input file kind, mutated at random and as random bytes, gives a typed
//! error or a valid value, never a panic (issue 16, item 5): object catalogs,
//! class-prior catalogs, scenarios, the magnetic calibration JSON, the
//! committed model files' headers and the LSDS slip classifiers, and the
//! BTS3 / LSDS CSV loaders (on synthetic files of their layout, so the test
//! needs no data). Seeded, so a failure repeats. The pipeline TOML has its
//! own test (`pipeline_mutations.rs`).
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use common::{Rng, mutate, random_text};
use gentlegrip_class_priors::PriorCatalog;
use gentlegrip_sim::{Catalog, Scenario};
use std::path::{Path, PathBuf};

/// Edited copies of each seed text per kind.
const ROUNDS: usize = 200;

/// The repository's root (the experiments crate's parent).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The files in `dir` ending in `ext`, with their text.
fn texts(dir: &str, ext: &str) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(root().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    assert!(!out.is_empty(), "no {ext} files in {dir}");
    out
}

/// One input kind: its seed files and its parser (`Err` with the message).
struct Kind {
    name: &'static str,
    seeds: Vec<(String, String)>,
    parse: fn(&str, &str) -> Result<(), String>,
}

fn kinds() -> Vec<Kind> {
    let lsds_header = format!("c,time,{}", gentlegrip_datasets::lsds::FEATURES.join(","));
    let lsds = format!(
        "{lsds_header}\n1,0.08,{}\n2,0.09,{}\n",
        ["0.5"; 13].join(","),
        ["1.5"; 13].join(",")
    );
    let bts3_header = gentlegrip_datasets::bts3::header().join(",");
    let electrodes = vec!["2030"; 72].join(",");
    let bts3 = format!("{bts3_header}\napple,0,{electrodes}\ncoke,1,{electrodes}\n");
    vec![
        Kind {
            name: "object catalog",
            seeds: texts("sim/catalogs", "toml"),
            parse: |text, origin| {
                let c = Catalog::from_toml(text, origin).map_err(|e| e.to_string())?;
                for o in &c.objects {
                    o.validate(origin)
                        .map_err(|e| format!("parsed an invalid object: {e}"))?;
                }
                Ok(())
            },
        },
        Kind {
            name: "class-prior catalog",
            seeds: texts("libs/class-priors/catalogs", "toml"),
            parse: |text, origin| {
                let c = PriorCatalog::from_toml(text, origin).map_err(|e| e.to_string())?;
                assert!(
                    c.classes.iter().all(|k| k.mass_kg.mean > 0.0),
                    "{origin}: parsed a class without mass"
                );
                Ok(())
            },
        },
        Kind {
            name: "scenario",
            seeds: texts("sim/scenarios", "toml"),
            parse: |text, origin| {
                let s = Scenario::from_toml(text, origin).map_err(|e| e.to_string())?;
                assert!(s.validate().is_ok(), "{origin}: parsed an invalid scenario");
                Ok(())
            },
        },
        Kind {
            name: "magnetic calibration",
            seeds: texts("pipelines/calibration", "json"),
            parse: |text, origin| {
                gentlegrip_polynomial_calibration::Calibration::from_json(text, origin)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Kind {
            name: "ψ weights header",
            seeds: vec![(
                "models/firm-grasp-psi.json".into(),
                std::fs::read_to_string(root().join("models/firm-grasp-psi.json")).unwrap(),
            )],
            parse: |text, _| {
                gentlegrip_visuotactile::file::parse_header(text.as_bytes()).map(|_| ())
            },
        },
        Kind {
            name: "severity LSTM header",
            seeds: vec![(
                "models/lsds-severity.json".into(),
                std::fs::read_to_string(root().join("models/lsds-severity.json")).unwrap(),
            )],
            parse: |text, _| {
                gentlegrip_slip_severity::train::parse_header(text.as_bytes()).map(|_| ())
            },
        },
        Kind {
            name: "slip classifier",
            seeds: vec![(
                "models/lsds-slip-boosting-rates.json".into(),
                std::fs::read_to_string(root().join("models/lsds-slip-boosting-rates.json"))
                    .unwrap(),
            )],
            parse: |text, _| {
                gentlegrip_slip_classifier::SlipClassifier::from_json(text)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Kind {
            name: "LSDS slip-detection CSV",
            seeds: vec![("lsds.csv".into(), lsds.clone())],
            parse: |text, origin| {
                gentlegrip_datasets::lsds::SlipDetectionFile::parse(text, origin)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
        Kind {
            name: "BTS3 CSV",
            seeds: vec![("bts3.csv".into(), bts3)],
            parse: |text, origin| {
                gentlegrip_datasets::bts3::Bts3::parse(text, origin)
                    .map(|_| ())
                    .map_err(|e| e.to_string())
            },
        },
    ]
}

#[test]
fn every_input_kind_gives_a_typed_error_or_a_valid_value() {
    for (k, kind) in kinds().iter().enumerate() {
        let mut rng = Rng(0x16_u64.wrapping_add(k as u64));
        let (mut loaded, mut refused) = (0usize, 0usize);
        for (origin, text) in &kind.seeds {
            (kind.parse)(text, origin)
                .unwrap_or_else(|e| panic!("{}: the seed {origin} does not parse: {e}", kind.name));
            for round in 0..ROUNDS {
                let mut edited = text.clone();
                for _ in 0..1 + rng.below(3) {
                    edited = mutate(&edited, &mut rng);
                }
                let len = 1 + rng.below(512);
                let noise = random_text(&mut rng, len);
                for (what, input) in [("mutation", &edited), ("random bytes", &noise)] {
                    match (kind.parse)(input, &format!("{origin} {what} {round}")) {
                        Ok(()) => loaded += 1,
                        Err(message) => {
                            assert!(!message.is_empty(), "{}: an empty error", kind.name);
                            refused += 1;
                        }
                    }
                }
            }
        }
        assert!(refused > 0, "{}: nothing was refused", kind.name);
        eprintln!("{}: {loaded} loaded, {refused} refused", kind.name);
    }
}

/// One random edit of `bytes`: truncated, bytes flipped, or noise inserted.
fn mutate_bytes(bytes: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut out = bytes.to_vec();
    let at = rng.below(out.len());
    match rng.below(3) {
        0 => out.truncate(at),
        1 => {
            for _ in 0..1 + rng.below(16) {
                let i = rng.below(out.len());
                out[i] ^= (rng.next() & 0xFF) as u8 | 1;
            }
        }
        _ => {
            let noise: Vec<u8> = (0..1 + rng.below(64))
                .map(|_| (rng.next() & 0xFF) as u8)
                .collect();
            out.splice(at..at, noise);
        }
    }
    out
}

#[test]
fn corrupted_weights_files_give_a_typed_error_or_load() {
    let read = |p: &str| std::fs::read(root().join(p)).unwrap();
    let psi_header =
        gentlegrip_visuotactile::file::parse_header(&read("models/firm-grasp-psi.json")).unwrap();
    let psi = read("models/firm-grasp-psi.bpk");
    let lstm_header =
        gentlegrip_slip_severity::train::parse_header(&read("models/lsds-severity.json")).unwrap();
    let lstm = read("models/lsds-severity.bpk");
    // The committed files load as they are.
    assert!(gentlegrip_visuotactile::Trained::from_bytes(&psi_header, psi.clone(), "psi").is_ok());
    assert!(
        gentlegrip_slip_severity::train::Trained::from_bytes(&lstm_header, lstm.clone(), "lstm")
            .is_ok()
    );
    let mut rng = Rng(0xB9C);
    let (mut loaded, mut refused) = (0, 0);
    for round in 0..30 {
        let name = format!("corrupt {round}");
        let a = gentlegrip_visuotactile::Trained::from_bytes(
            &psi_header,
            mutate_bytes(&psi, &mut rng),
            &name,
        );
        let b = gentlegrip_slip_severity::train::Trained::from_bytes(
            &lstm_header,
            mutate_bytes(&lstm, &mut rng),
            &name,
        );
        for ok in [a.is_ok(), b.is_ok()] {
            if ok {
                loaded += 1;
            } else {
                refused += 1;
            }
        }
        if let Err(e) = a {
            assert!(
                e.to_string().contains(&name),
                "the error names the file: {e}"
            );
        }
    }
    assert!(refused > 0, "{loaded} loaded, {refused} refused");
}
