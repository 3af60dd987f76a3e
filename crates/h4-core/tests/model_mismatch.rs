//! Honest tuning: a controller that computes for a whole sample, and a dynamic model that does
//! not know the payload, each cost tracking — and the paper's setting (neither) is the default.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{run_cycle, AdeptCycle, Metrics, Params, SimConfig, SimError};

/// One 0.84 s Adept cycle under dynamic control, saturation off, with `payload_kg` on the plate.
fn run(config: SimConfig, payload_kg: f64) -> Result<Metrics, SimError> {
    let mut params = Params::default();
    params.inertia.payload_kg = payload_kg;
    let config = SimConfig {
        saturation: false,
        ..config
    };
    run_cycle(params, config, AdeptCycle::new(0.84).unwrap(), |_| {})
}

/// A command a sample late takes phase from the loop: velocity feedback Kd that the on-time
/// loop carries (its limit is near Kd = 6 at ΔT = 1 ms, `control/stability.rs`) makes the late
/// loop diverge. (On the paper's gains the delay changes little: under dynamic control it shifts
/// the feed-forward θ̇d(t + ΔT) of eq. 9 onto the interval it was meant for, and the worst error
/// goes from 0.55 to 0.40 mrad; PD lags 42.3 mrad either way. Measured, not asserted.)
#[test]
fn a_one_sample_delay_makes_a_stiff_velocity_loop_diverge() {
    let stiff = SimConfig {
        gains: h4_core::Gains {
            kd: KD,
            ..h4_core::Gains::PAPER
        },
        ..SimConfig::default()
    };
    let on_time = run(stiff, 0.0);
    assert!(on_time.is_ok(), "Kd = {KD} on time: {on_time:?}");
    let late = run(
        SimConfig {
            computation_delay: true,
            ..stiff
        },
        0.0,
    );
    let halt = late.as_ref().err().and_then(SimError::halt_reason);
    assert!(
        halt.is_some_and(h4_core::HaltReason::is_instability),
        "Kd = {KD} one sample late: {late:?}"
    );
}

/// Stable on time, unstable a sample late.
const KD: f64 = 4.0;

#[test]
fn a_payload_the_model_does_not_know_costs_dynamic_control_its_edge() {
    let known = run(SimConfig::default(), 1.0).unwrap();
    let unknown = run(
        SimConfig {
            model_payload_kg: Some(0.0),
            ..SimConfig::default()
        },
        1.0,
    )
    .unwrap();
    let told_right = run(
        SimConfig {
            model_payload_kg: Some(1.0),
            ..SimConfig::default()
        },
        1.0,
    )
    .unwrap();
    let (k, u) = (
        known.worst_joint_error_rad(),
        unknown.worst_joint_error_rad(),
    );
    assert!(u > 2.0 * k, "known {k} rad, unknown {u} rad");
    // Telling the model the true payload is the default case, to the bit.
    assert_eq!(told_right, known);
}

#[test]
fn a_model_payload_out_of_range_is_refused_by_name() {
    for kg in [f64::NAN, -1.0, 1e9] {
        let err = run(
            SimConfig {
                model_payload_kg: Some(kg),
                ..SimConfig::default()
            },
            0.0,
        )
        .unwrap_err();
        assert!(err.to_string().contains("model_payload_kg"), "{kg}: {err}");
    }
}

/// One dynamic-control cycle turning the plate by `turn_deg`, 1 kg payload with its own
/// inertia, saturation off: its metrics and the motor torques at every step.
fn turning_torques(
    turn_deg: f64,
    inertia_kgm2: f64,
    config: SimConfig,
) -> (Metrics, Vec<glam::DVec4>) {
    let mut params = Params::default();
    params.inertia.payload_kg = 1.0;
    params.inertia.payload_inertia_kgm2 = inertia_kgm2;
    let cycle = AdeptCycle::with_rotation(0.84, turn_deg.to_radians()).unwrap();
    let config = SimConfig {
        saturation: false,
        ..config
    };
    let mut torques = Vec::new();
    let m = run_cycle(params, config, cycle, |r| torques.push(r.torque)).unwrap();
    (m, torques)
}

fn turning(turn_deg: f64, inertia_kgm2: f64, config: SimConfig) -> Metrics {
    turning_torques(turn_deg, inertia_kgm2, config).0
}

/// The payload's own inertia about the vertical acts only when the plate turns (it multiplies
/// α̈ in eq. 4 and the plant): without a turn the run is the same but for rounding; with a 60°
/// turn a 2.5e-3 kg·m² payload (a 2 kg cylinder 10 cm across would be that) changes the motor
/// torques by over a newton-metre while the plate turns (not always upwards: the peak itself
/// fell, 19.9 → 18.9 N·m, as the turn's torque adds to or cancels the translation's), and the
/// dynamic controller whose model knows it tracks better than one taking the payload for a
/// point mass.
#[test]
fn the_payloads_inertia_matters_when_the_plate_turns() {
    let paper = SimConfig::default();
    let point = turning(0.0, 0.0, paper);
    let no_turn = turning(0.0, 2.5e-3, paper);
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    assert!(
        same(no_turn.worst_torque_nm(), point.worst_torque_nm())
            && same(
                no_turn.worst_joint_error_rad(),
                point.worst_joint_error_rad()
            ),
        "no turn, no effect (but rounding): {no_turn:?} vs {point:?}"
    );
    let (_, light) = turning_torques(60.0, 0.0, paper);
    let (heavy, heavy_torques) = turning_torques(60.0, 2.5e-3, paper);
    let change = light
        .iter()
        .zip(&heavy_torques)
        .map(|(a, b)| (*a - *b).abs().max_element())
        .fold(0.0, f64::max);
    assert!(change > 1.0, "the torques change by {change} N·m at most");
    let ignorant = turning(
        60.0,
        2.5e-3,
        SimConfig {
            model_payload_kg: Some(1.0),
            ..paper
        },
    );
    assert!(
        ignorant.worst_joint_error_rad() > 1.5 * heavy.worst_joint_error_rad(),
        "model without the inertia {} mrad, with it {} mrad",
        ignorant.worst_joint_error_rad() * 1e3,
        heavy.worst_joint_error_rad() * 1e3
    );
}
