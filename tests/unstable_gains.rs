//! Unstable gains stop the run with a readable reason instead of showing NaN.

mod support;

use egui_kittest::kittest::Queryable as _;
use h4_core::Gains;
use h4_sim::{H4App, Settings};

#[test]
fn unstable_gains_halt_with_a_reason() {
    // ΔT far too long for this Kp: the sampled loop goes unstable.
    let settings = Settings {
        gains: Gains {
            kp_per_s: 1500.0,
            sample_period_s: 0.02,
            ..Gains::PAPER
        },
        playback_speed: 1.0,
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(1);
    h.get_by_label("Play").click();
    h.run_steps(120);
    let app = h.state();
    let Some(reason) = app.sim_error() else {
        panic!("the run should have stopped (t = {} s)", app.sim_time_s());
    };
    assert!(!app.is_playing(), "a halted run is paused");
    let halt = reason.halt_reason();
    assert!(
        halt.is_some_and(h4_core::HaltReason::is_instability),
        "halted as unstable: {reason:?}"
    );
}
