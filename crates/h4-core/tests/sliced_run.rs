//! A cycle run a slice at a time (the app's gain map) is the same run as at once.
#![allow(clippy::unwrap_used)]

use h4_core::{run_cycle_outcome, AdeptCycle, CycleRun, Gains, Params, SimConfig, StepRecord};

fn sliced(config: SimConfig, slice: usize) -> (Vec<StepRecord>, h4_core::CycleOutcome) {
    let mut run = CycleRun::new(Params::default(), config, AdeptCycle::new(0.84).unwrap()).unwrap();
    let mut records = vec![*run.simulation().last_record()];
    let outcome = loop {
        if let Some(outcome) = run.advance(slice, |r| records.push(*r)) {
            break outcome;
        }
    };
    assert_eq!(run.steps_left(), 0);
    // Asking again gives the same outcome and runs nothing more.
    assert_eq!(
        run.advance(slice, |_| panic!("no more steps")),
        Some(outcome.clone())
    );
    (records, outcome)
}

fn at_once(config: SimConfig) -> (Vec<StepRecord>, h4_core::CycleOutcome) {
    let mut records = Vec::new();
    let outcome = run_cycle_outcome(
        Params::default(),
        config,
        AdeptCycle::new(0.84).unwrap(),
        |r| records.push(*r),
    )
    .unwrap();
    (records, outcome)
}

#[test]
fn slices_of_any_size_give_the_same_records_and_outcome() {
    let paper = SimConfig::default();
    // Unstable on purpose: the sampled loop diverges and the run halts part-way.
    let unstable = SimConfig {
        gains: Gains {
            kp_per_s: 1500.0,
            sample_period_s: 0.02,
            ..Gains::PAPER
        },
        ..SimConfig::default()
    };
    for config in [paper, unstable] {
        let whole = at_once(config);
        for slice in [1, 7, 1000] {
            assert_eq!(sliced(config, slice), whole, "slices of {slice}");
        }
    }
    assert!(at_once(paper).1.halt.is_none());
    assert!(
        at_once(unstable).1.halt.is_some(),
        "the unstable gains halt"
    );
}
