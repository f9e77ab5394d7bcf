//! Zero allocation in the control tick, proven with a counting global allocator.
//!
//! Every preset in pipelines/ runs in the simulator; after a warm-up, at least
//! 10,000 control ticks (and the world steps between them) must allocate and
//! free nothing. Counting is per thread, so tests running in parallel on other
//! threads do not disturb the count.
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use gentlegrip_core::PipelineConfig;
use gentlegrip_sim::{ObjectSpec, Scenario, SimRun};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<u64> = const { Cell::new(0) };
    static BYTES: Cell<u64> = const { Cell::new(0) };
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

fn count(bytes: usize) {
    // `try_with` so allocations during thread teardown never panic.
    let _ = ARMED.try_with(|armed| {
        if armed.get() {
            let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
            let _ = BYTES.try_with(|c| c.set(c.get() + bytes as u64));
        }
    });
}

// SAFETY: forwards to the system allocator; only adds thread-local counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(0);
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations and bytes made by `f` on this thread.
fn counted(f: impl FnOnce()) -> (u64, u64) {
    ALLOCS.with(|c| c.set(0));
    BYTES.with(|c| c.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    (ALLOCS.with(Cell::get), BYTES.with(Cell::get))
}

const WARMUP_TICKS: u64 = 500;
const MEASURED_TICKS: u64 = 10_000;

#[test]
fn the_counter_sees_allocations() {
    // Guards against a counter that cannot fail.
    let (n, bytes) = counted(|| {
        let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
        drop(v);
    });
    assert!(n >= 2 && bytes >= 24, "{n} allocations, {bytes} bytes");
}

#[test]
fn every_preset_ticks_without_allocating() {
    let presets = gentlegrip_cli::presets().expect("pipelines/ is readable");
    assert!(!presets.is_empty(), "no presets found");
    for path in presets {
        let config = PipelineConfig::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let name = config.name.clone();
        // Long enough for warm-up plus the measured ticks at any control rate ≤ 1 kHz.
        let hold_s = (WARMUP_TICKS + MEASURED_TICKS) as f64 / config.control_rate_hz + 1.0;
        let scenario = Scenario::grasp_lift_hold().with_hold_s(hold_s);
        let mut run = SimRun::new(config, ObjectSpec::default_apple(), scenario, 7)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .without_trace();
        let mut ticks = 0;
        while ticks < WARMUP_TICKS {
            ticks += u64::from(run.step());
        }
        let mut measured = 0;
        let (allocs, bytes) = counted(|| {
            while measured < MEASURED_TICKS && !run.finished() {
                measured += u64::from(run.step());
            }
        });
        assert_eq!(measured, MEASURED_TICKS, "{name}: scenario too short");
        assert_eq!(
            (allocs, bytes),
            (0, 0),
            "{name}: {allocs} allocation(s), {bytes} byte(s) in {measured} ticks"
        );
        println!("{name}: 0 allocations in {measured} ticks after {WARMUP_TICKS} warm-up ticks");
    }
}
