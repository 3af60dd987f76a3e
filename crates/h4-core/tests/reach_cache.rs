//! A reachability check kept in a `ReachCache` is not reused for other limits or another
//! cycle (the start's own joint reference, which leaves the physical limits out, accepts each
//! case below, so only the check can refuse it), and a run that reuses it is the same run.
//! That the check is skipped for its key is a unit test in `simulation/reach.rs`.
#![allow(clippy::unwrap_used)]

use h4_core::{
    run_cycle_outcome, run_cycle_outcome_cached, AdeptCycle, LimitViolation, Params, ReachCache,
    ReferenceError, SimConfig, SimError,
};

fn start(
    params: &Params,
    config: SimConfig,
    cycle: AdeptCycle,
    cache: &mut ReachCache,
) -> Result<h4_core::CycleOutcome, SimError> {
    run_cycle_outcome_cached(params.clone(), config, cycle, cache, |_| {})
}

#[test]
fn a_kept_check_is_not_reused_for_other_limits_or_another_cycle() {
    let params = Params::default();
    let cycle = AdeptCycle::new(0.84).unwrap();
    let mut cache = ReachCache::default();
    start(&params, SimConfig::default(), cycle, &mut cache).unwrap();

    // The Adept path tilts the ball joints by about 13°: a 10° joint puts it out of reach.
    let mut stiff_joints = params.clone();
    stiff_joints.limits.ball_joint_max_tilt_rad = 10f64.to_radians();
    let refused = start(&stiff_joints, SimConfig::default(), cycle, &mut cache);
    assert!(
        matches!(
            refused,
            Err(SimError::Unreachable {
                source: ReferenceError::Limit(LimitViolation::BallJointTilt { .. }),
                ..
            })
        ),
        "{refused:?}"
    );

    // Turning the plate to 89° on the way, a rod hits a lateral bar (the run, if it started,
    // would halt at the parallel singularity).
    let turned = AdeptCycle::with_rotation(0.84, 89f64.to_radians()).unwrap();
    let refused = start(&params, SimConfig::default(), turned, &mut cache);
    assert!(
        matches!(
            refused,
            Err(SimError::Unreachable {
                source: ReferenceError::Limit(LimitViolation::RodHitsLateralBar { .. }),
                ..
            })
        ),
        "{refused:?}"
    );
}

#[test]
fn a_run_that_reuses_the_check_is_the_same_run() {
    let params = Params::default();
    let cycle = AdeptCycle::new(0.84).unwrap();
    let mut cache = ReachCache::default();
    start(&params, SimConfig::default(), cycle, &mut cache).unwrap();
    let mut config = SimConfig::default();
    config.gains.kd = 1.5;
    config.gains.kp_per_s = 120.0;
    let mut heavier = params.clone();
    heavier.inertia.payload_kg = 0.5;
    let reused = start(&heavier, config, cycle, &mut cache).unwrap();
    let fresh = run_cycle_outcome(heavier, config, cycle, |_| {}).unwrap();
    assert_eq!(reused, fresh);
    assert!(reused.halt.is_none());
}
