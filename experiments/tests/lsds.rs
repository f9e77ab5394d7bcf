//! `eval lsds` on the real files when ../shared/data/lsds is present (skipped
//! with a message otherwise), and on a small synthetic set always.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_datasets::lsds::FEATURES;
use gentlegrip_experiments::evals::lsds::{Options, Report, run};
use std::path::{Path, PathBuf};

fn accuracy(r: &Report, split: &str, model: &str) -> f64 {
    r.splits
        .iter()
        .find(|s| s.split == split)
        .unwrap()
        .models
        .iter()
        .find(|m| m.model == model)
        .unwrap()
        .accuracy
}

#[test]
fn the_real_files_give_scikit_learns_blocked_figures_and_the_rates_beat_them() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/lsds");
    if !data.join("slip_detection").is_dir() {
        println!(
            "skipped: {} is absent (LSDS is not part of the repository)",
            data.display()
        );
        return;
    }
    let r = run(
        &Options {
            data,
            seed: 0,
            out: None,
        },
        &|_| {},
    )
    .unwrap();
    let blocked_gb = accuracy(&r, "blocked", "gradient boosting");
    let blocked_rf = accuracy(&r, "blocked", "random forest");
    println!("blocked: GB {blocked_gb:.4}, RF {blocked_rf:.4}");
    // Boosting equals scikit-learn's; the forest draws its own bootstraps.
    assert!((blocked_gb - 0.893).abs() < 0.005, "{blocked_gb}");
    assert!((blocked_rf - 0.896).abs() < 0.02, "{blocked_rf}");
    for model in ["random forest (rates)", "gradient boosting (rates)"] {
        assert!(accuracy(&r, "blocked", model) > 0.95, "{model}");
    }
    assert!(accuracy(&r, "random", "gradient boosting") > 0.99);
}

fn write_synthetic(root: &Path) {
    for (folder, slip) in [("Grasp", false), ("NoSlip", false), ("Slip", true)] {
        let dir = root.join("slip_detection").join(folder);
        std::fs::create_dir_all(&dir).unwrap();
        let mut s = format!("c,time,{}\n", FEATURES.join(","));
        for i in 0..200 {
            // Slip rows move fast (V_net ~ 20 px/s); static rows barely at all.
            let v = if slip {
                20.0 + (i % 7) as f64
            } else {
                0.3 + 0.01 * (i % 5) as f64
            };
            let mut row = [0.0; 13];
            row[0] = 0.1 * v;
            row[1] = v;
            row[2] = v;
            row[3] = 200.0 + i as f64;
            row[11] = 0.1 + 0.001 * (i % 11) as f64;
            let fields: Vec<String> = row.iter().map(|x| x.to_string()).collect();
            s.push_str(&format!("{i},0.08,{}\n", fields.join(",")));
        }
        std::fs::write(dir.join("bigmarker.csv"), s).unwrap();
    }
}

#[test]
fn a_synthetic_set_is_separated_and_written_and_a_missing_folder_is_an_error() {
    let root = std::env::temp_dir().join(format!("gentlegrip-lsds-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    write_synthetic(&root);
    let out: PathBuf = root.join("out");
    let r = run(
        &Options {
            data: root.clone(),
            seed: 3,
            out: Some(out.clone()),
        },
        &|_| {},
    )
    .unwrap();
    for split in ["random", "blocked"] {
        assert_eq!(accuracy(&r, split, "random forest"), 1.0, "{split}");
        assert_eq!(
            accuracy(&r, split, "gradient boosting (rates)"),
            1.0,
            "{split}"
        );
    }
    let blocked = r.splits.iter().find(|s| s.split == "blocked").unwrap();
    assert_eq!((blocked.train_rows, blocked.test_rows), (480, 120));
    assert!(out.join("report.json").is_file());
    std::fs::remove_dir_all(root.join("slip_detection/NoSlip")).unwrap();
    let e = run(
        &Options {
            data: root.clone(),
            seed: 3,
            out: None,
        },
        &|_| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("NoSlip"), "{e}");
}

#[test]
fn train_lsds_slip_writes_a_file_the_detectors_read_and_regenerates_the_committed_models() {
    use gentlegrip_experiments::training::lsds_slip::{FeatureSet, Model, Options, train};
    use gentlegrip_slip_classifier::SlipClassifier;
    // Synthetic: always.
    let root = std::env::temp_dir().join(format!("gentlegrip-lsds-slip-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    write_synthetic(&root);
    let out = root.join("forest.json");
    let (c, summary) = train(&Options {
        data: root.clone(),
        model: Model::Forest,
        features: FeatureSet::Rates,
        seed: 0,
        out: out.clone(),
    })
    .unwrap();
    assert_eq!(c.features().len(), 8);
    assert!(summary.contains("training accuracy 100.00 %"), "{summary}");
    let back = SlipClassifier::from_json(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(back, c);
    // Real: the committed files are what the command makes from LSDS.
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/lsds");
    if !data.join("slip_detection").is_dir() {
        println!(
            "skipped the committed-model check: {} is absent (LSDS is not part of the repository)",
            data.display()
        );
        return;
    }
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    for (model, name) in [(Model::Forest, "forest"), (Model::Boosting, "boosting")] {
        for (features, set) in [(FeatureSet::All, "all"), (FeatureSet::Rates, "rates")] {
            let out = root.join(format!("{name}-{set}.json"));
            train(&Options {
                data: data.clone(),
                model,
                features,
                seed: 0,
                out: out.clone(),
            })
            .unwrap();
            let committed = models.join(format!("lsds-slip-{name}-{set}.json"));
            assert!(
                std::fs::read(&out).unwrap() == std::fs::read(&committed).unwrap(),
                "{} differs from a fresh `gentlegrip train lsds-slip --model {name} --features {set}`",
                committed.display()
            );
        }
    }
}
