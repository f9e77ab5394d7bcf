//! Criterion benchmarks of gentlegrip; see `tick.rs`. Run with `cargo bench -p gentlegrip-benches`.
