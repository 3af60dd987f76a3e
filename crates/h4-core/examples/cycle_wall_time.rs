//! Wall time of the default dynamic-control Adept cycle (0.84 s), run 400 times: the plant steps
//! alone (as the app runs them) and a whole run with its start-of-run reach check (as the CLI
//! and a gain map's cell run it). Prints the minimum and the median of each, in ms per cycle;
//! less noisy than criterion's mean on a shared machine (BENCHMARKS.md).
#![allow(clippy::unwrap_used, clippy::print_stdout)]
use h4_core::{run_cycle, AdeptCycle, Params, PlateTrajectory, SimConfig, Simulation};
use std::time::Instant;

const RUNS: usize = 400;

fn main() {
    let cycle = AdeptCycle::new(0.84).unwrap();
    let (mut steps, mut whole) = (Vec::with_capacity(RUNS), Vec::with_capacity(RUNS));
    for _ in 0..RUNS {
        let trajectory = PlateTrajectory::Adept(cycle);
        let mut sim = Simulation::new(Params::default(), SimConfig::default(), trajectory).unwrap();
        let start = Instant::now();
        sim.advance(0.84, |r| {
            std::hint::black_box(r);
        })
        .unwrap();
        steps.push(start.elapsed().as_secs_f64() * 1e3);
        let start = Instant::now();
        run_cycle(Params::default(), SimConfig::default(), cycle, |r| {
            std::hint::black_box(r);
        })
        .unwrap();
        whole.push(start.elapsed().as_secs_f64() * 1e3);
    }
    let summary = |mut ms: Vec<f64>| {
        ms.sort_by(f64::total_cmp);
        format!("min {:.3} median {:.3} ms", ms[0], ms[ms.len() / 2])
    };
    println!("steps alone: {}", summary(steps));
    println!("whole run:   {}", summary(whole));
}
