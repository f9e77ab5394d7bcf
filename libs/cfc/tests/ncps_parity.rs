//! The CfC step equals ncps's CfC on the committed fixtures
//! (`scripts/cfc_fixtures.py`), allocates nothing, and refuses layers that do
//! not chain.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_alloc_count::{CountingAllocator, counted};
use gentlegrip_cfc::{Cfc, CfcError, CfcMode};
use gentlegrip_lstm_step::Dense;
use serde::Deserialize;
use std::collections::BTreeMap;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

#[derive(Deserialize)]
#[serde(untagged)]
enum Tensor {
    Matrix(Vec<Vec<f32>>),
    Vector(Vec<f32>),
}

#[derive(Deserialize)]
struct Case {
    name: String,
    inputs: usize,
    units: usize,
    backbone_layers: usize,
    mode: String,
    weights: BTreeMap<String, Tensor>,
    x: Vec<Vec<f32>>,
    timespans: Option<Vec<f32>>,
    outputs: Vec<Vec<f32>>,
}

#[derive(Deserialize)]
struct Fixture {
    cases: Vec<Case>,
}

/// A torch `Linear` (weight [out][in], bias [out]) as a Dense ([in][out]).
fn dense(weights: &BTreeMap<String, Tensor>, prefix: &str) -> Dense {
    let Some(Tensor::Matrix(w)) = weights.get(&format!("{prefix}.weight")) else {
        panic!("{prefix}.weight");
    };
    let Some(Tensor::Vector(b)) = weights.get(&format!("{prefix}.bias")) else {
        panic!("{prefix}.bias");
    };
    let (out, inp) = (w.len(), w[0].len());
    let mut flat = vec![0.0; inp * out];
    for (o, row) in w.iter().enumerate() {
        for (i, v) in row.iter().enumerate() {
            flat[i * out + o] = *v;
        }
    }
    Dense::new(inp, out, flat, b.clone()).unwrap()
}

fn cell(c: &Case) -> Cfc {
    // ncps's Sequential puts each Linear at an even index (activations between).
    let backbone = (0..c.backbone_layers)
        .map(|k| dense(&c.weights, &format!("rnn_cell.backbone.{}", 2 * k)))
        .collect();
    let head = |name: &str| dense(&c.weights, &format!("rnn_cell.{name}"));
    let mode = match c.mode.as_str() {
        "default" => CfcMode::Default,
        "no_gate" => CfcMode::NoGate,
        other => panic!("mode {other}"),
    };
    Cfc::new(
        c.inputs,
        c.units,
        mode,
        backbone,
        head("ff1"),
        head("ff2"),
        head("time_a"),
        head("time_b"),
    )
    .unwrap()
}

fn fixture() -> Fixture {
    serde_json::from_str(include_str!("fixtures/cfc_ncps.json")).unwrap()
}

#[test]
fn every_step_equals_ncps_to_1e_5() {
    for c in fixture().cases {
        let cfc = cell(&c);
        let mut state = cfc.state();
        let mut worst: f32 = 0.0;
        for (t, (x, want)) in c.x.iter().zip(&c.outputs).enumerate() {
            let dt = c.timespans.as_ref().map_or(1.0, |ts| ts[t]);
            assert!(cfc.step(x, dt, &mut state));
            for (got, want) in state.h().iter().zip(want) {
                worst = worst.max((got - want).abs());
            }
        }
        println!("{}: largest difference from ncps {worst:.1e}", c.name);
        assert!(worst < 1e-5, "{}: {worst}", c.name);
    }
}

#[test]
fn a_step_allocates_nothing_and_reset_restarts_the_sequence() {
    let c = &fixture().cases[0];
    let cfc = cell(c);
    let mut state = cfc.state();
    cfc.step(&c.x[0], 0.04, &mut state);
    let first = state.h().to_vec();
    let (allocs, bytes) = counted(|| {
        for x in &c.x {
            cfc.step(x, 0.04, &mut state);
        }
    });
    assert_eq!((allocs, bytes), (0, 0));
    state.reset();
    cfc.step(&c.x[0], 0.04, &mut state);
    assert_eq!(state.h(), &first[..]);
    // A NaN input or time span is refused and leaves the state.
    let mut bad = c.x[1].clone();
    bad[3] = f32::NAN;
    assert!(!cfc.step(&bad, 0.04, &mut state));
    assert!(!cfc.step(&c.x[1], f32::NAN, &mut state));
    assert_eq!(state.h(), &first[..]);
}

#[test]
fn layers_that_do_not_chain_are_refused() {
    let c = &fixture().cases[0];
    let head = |name: &str| dense(&c.weights, &format!("rnn_cell.{name}"));
    // The heads read the backbone's 32 outputs; without a backbone they would
    // need 23 + 16 = 39.
    let e = Cfc::new(
        c.inputs,
        c.units,
        CfcMode::Default,
        Vec::new(),
        head("ff1"),
        head("ff2"),
        head("time_a"),
        head("time_b"),
    );
    assert!(matches!(e, Err(CfcError::Shape(_))), "{e:?}");
    assert!(Dense::new(2, 3, vec![0.0; 5], vec![0.0; 3]).is_none());
    assert!(Dense::new(1, 1, vec![f32::NAN], vec![0.0]).is_none());
}
