//! `experiment slip-control`, shortened: the model-level tracking reproduces
//! the thesis's contrast, the data runs record states, the fitted model is a
//! file the controller and `from_json` accept, and the simulator runs end.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_experiments::slip_control::{Options, PositionScript, run, scripts};
use gentlegrip_sindy::SindyModel;

#[test]
fn a_short_run_reproduces_the_model_contrast_and_writes_a_usable_model() {
    let out = std::env::temp_dir().join(format!(
        "gentlegrip-slip-control-test-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let r = run(
        &Options {
            friction: 0.7,
            collect_s: 3.0,
            hold_s: 1.0,
            seed: 2,
            out: Some(out.clone()),
        },
        &|_| {},
    )
    .unwrap();
    let by = |name: &str| r.tracking.iter().find(|t| t.name == name).unwrap();
    let alone = by("eq 3.4 model, feedback alone").rms_error;
    let with = by("eq 3.4 model, feedforward + feedback").rms_error;
    assert!(with < 0.01 && alone > 100.0 * with, "{alone} vs {with}");
    assert_eq!(r.data.len(), 3);
    for d in &r.data {
        assert!(d.samples > 20, "{}: {} frames", d.name, d.samples);
        assert!(
            d.input_range[1] > d.input_range[0],
            "{}: u constant",
            d.name
        );
    }
    assert!(!r.coefficients.is_empty());
    let model =
        SindyModel::from_json(&std::fs::read_to_string(out.join("sindy-sim.json")).unwrap())
            .unwrap();
    assert!(!model.interactions && model.states.len() == 7);
    // The paper-model runs ran and engaged; a fitted model from 3 s of data
    // may not admit a design, and then says why.
    let sim: Vec<_> = r
        .tracking
        .iter()
        .filter(|t| t.name.starts_with("simulator"))
        .collect();
    assert_eq!(sim.len(), 4);
    for t in sim {
        match &t.skipped {
            None => assert!(
                t.end.as_ref().unwrap().engaged_at_s.is_finite(),
                "{}",
                t.name
            ),
            Some(why) => assert!(
                t.name.contains("fitted") && (why.contains("LQR") || why.contains("inversion")),
                "{}: {why}",
                t.name
            ),
        }
    }
    for f in ["report.json", "tracking.svg", "sindy-sim.json"] {
        assert!(out.join(f).is_file(), "{f}");
    }
}

#[test]
fn the_scripts_hold_offsets_and_sum_increments_within_the_limit() {
    let [(_, positions), (_, increments), _] = scripts();
    assert_eq!(positions.offset_m(0.1), 0.0);
    assert!((positions.offset_m(1.6) + 0.5e-3).abs() < 1e-12);
    // 0.2 then 0.2 − 0.1 then 0.4 mm.
    assert!((increments.offset_m(0.1) - 0.2e-3).abs() < 1e-12);
    assert!((increments.offset_m(0.5) - 0.1e-3).abs() < 1e-12);
    assert!((increments.offset_m(0.9) - 0.4e-3).abs() < 1e-12);
    let wild = PositionScript {
        offsets_m: vec![1.0],
        step_s: 0.1,
        incremental: true,
        limit_m: 1e-3,
    };
    assert_eq!(wild.offset_m(5.0), 1e-3);
}
