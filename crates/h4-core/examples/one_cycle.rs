//! One default dynamic-control Adept cycle (for profiling with valgrind/perf).
#![allow(clippy::unwrap_used)]
use h4_core::{run_cycle_recorded, AdeptCycle, Params, SimConfig};
fn main() {
    let r = run_cycle_recorded(
        Params::default(),
        SimConfig::default(),
        AdeptCycle::new(0.84).unwrap(),
        10,
    )
    .unwrap();
    std::hint::black_box(r);
}
