//! Closed-loop tracking of the plate's rotation α: the Adept cycle turning the plate by 45° on
//! the way out and back on the way back (`AdeptCycle::with_rotation`), paper gains, ΔT = 1 ms.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{
    AdeptCycle, ControllerKind, Params, PlateTrajectory, SimConfig, Simulation, StepRecord,
};

const TURN_RAD: f64 = std::f64::consts::FRAC_PI_4;
const CYCLE_S: f64 = 0.84;

/// Every plant step of one turning cycle.
fn run(controller: ControllerKind) -> Vec<StepRecord> {
    let config = SimConfig {
        controller,
        ..SimConfig::default()
    };
    let cycle = AdeptCycle::with_rotation(CYCLE_S, TURN_RAD).unwrap();
    let mut sim =
        Simulation::new(Params::default(), config, PlateTrajectory::Adept(cycle)).unwrap();
    let mut records = Vec::new();
    sim.advance(CYCLE_S, |r| records.push(*r)).unwrap();
    records
}

/// The plate's α (from FK of the plant's motor angles) at the step nearest `t_s`.
fn alpha_at(records: &[StepRecord], t_s: f64) -> f64 {
    let r = records
        .iter()
        .min_by(|a, b| (a.t_s - t_s).abs().total_cmp(&(b.t_s - t_s).abs()))
        .unwrap();
    r.pose.alpha_rad
}

fn worst(records: &[StepRecord], f: impl Fn(&StepRecord) -> f64) -> f64 {
    records.iter().map(f).fold(0.0, f64::max)
}

fn worst_joint_error(records: &[StepRecord]) -> f64 {
    worst(records, |r| r.joint_error().abs().max_element())
}

fn worst_alpha_error(records: &[StepRecord]) -> f64 {
    worst(records, |r| (r.pose_d.alpha_rad - r.pose.alpha_rad).abs())
}

/// Dynamic control turns the real plate by the commanded 45° and back, and tracks it: the
/// plant's α reaches the turn at E and returns to 0 at S, and the motor and α errors stay
/// under 1 mrad (0.61 and 0.52 mrad measured; 0.59 mrad on motors without the turn). Catches
/// a turn that does not reach the plant (α dropped by the trajectory: α error 785 mrad), a turn
/// of the wrong size or sign, and a joint reference whose rates miss α̇ (34 mrad on the
/// motors). Feed-forward terms as small as the central bar's inertia (~0.06 N·m here) are
/// below what tracking shows; `lumped_plant_agrees_with_the_simplified_model` checks those.
#[test]
fn dynamic_control_tracks_a_turning_plate() {
    let records = run(ControllerKind::Dynamic);
    assert_eq!(records.len(), 840, "one record per 1 ms (automatic) step");
    let move_s = AdeptCycle::new(CYCLE_S).unwrap().move_time_s();
    // Mid dwell at E, and at the end of the dwell back at S.
    let at_place = alpha_at(&records, 0.02 + move_s + 0.01);
    let back_home = alpha_at(&records, CYCLE_S);
    eprintln!(
        "dynamic: α at E {:.3}°, back at S {:.2e} rad; worst motor error {:.3} mrad, α error {:.3} mrad",
        at_place.to_degrees(),
        back_home,
        1e3 * worst_joint_error(&records),
        1e3 * worst_alpha_error(&records)
    );
    assert!((at_place - TURN_RAD).abs() < 1e-3, "α at E {at_place} rad");
    assert!(back_home.abs() < 1e-3, "α back at S {back_home} rad");
    let (lo, hi) = records.iter().fold((0.0_f64, 0.0_f64), |(lo, hi), r| {
        (lo.min(r.pose.alpha_rad), hi.max(r.pose.alpha_rad))
    });
    assert!(
        lo > -1e-3 && (hi - TURN_RAD).abs() < 1e-3,
        "α in [{lo}, {hi}]"
    );
    assert!(worst_joint_error(&records) < 1e-3);
    assert!(worst_alpha_error(&records) < 1e-3);
}

/// PD lags the turn: tens of mrad on the motors (51 measured) and on α (61), against under
/// 1 mrad with dynamic control; PD + feed-forward sits in between (4.8 and 17 mrad).
#[test]
fn pd_lags_the_turn_more_than_dynamic_control() {
    let dynamic = run(ControllerKind::Dynamic);
    let ff = run(ControllerKind::PdFeedForward);
    let pd = run(ControllerKind::Pd);
    let (d, f, p) = (
        worst_joint_error(&dynamic),
        worst_joint_error(&ff),
        worst_joint_error(&pd),
    );
    let (da, fa, pa) = (
        worst_alpha_error(&dynamic),
        worst_alpha_error(&ff),
        worst_alpha_error(&pd),
    );
    eprintln!(
        "motor errors (mrad): PD {:.2}, PD+FF {:.2}, dynamic {:.3}",
        1e3 * p,
        1e3 * f,
        1e3 * d
    );
    eprintln!(
        "α errors (mrad): PD {:.2}, PD+FF {:.2}, dynamic {:.3}",
        1e3 * pa,
        1e3 * fa,
        1e3 * da
    );
    assert!(p > 0.01, "PD {p}");
    assert!(p > 3.0 * f && f > 3.0 * d, "PD {p}, PD+FF {f}, dynamic {d}");
    assert!(
        pa > 10.0 * da && fa > 3.0 * da,
        "α: PD {pa}, PD+FF {fa}, dynamic {da}"
    );
}
