//! Choosing a controller and pressing Play advances the simulation and fills the plots.

mod support;

use egui_kittest::kittest::Queryable as _;
use h4_core::ControllerKind;
use h4_sim::{H4App, Settings};

#[test]
fn choose_controller_then_play_advances_and_plots() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    assert_eq!(h.state().sim_time_s(), 0.0, "nothing runs before Play");

    h.get_by_label("Controller").click();
    h.run_steps(2);
    h.get_by_label("PD").click();
    h.run_steps(2);
    assert_eq!(h.state().settings().controller, ControllerKind::Pd);

    h.get_by_label("Play").click();
    h.run_steps(40);
    let app = h.state();
    assert!(app.is_playing(), "still playing");
    assert!(app.sim_time_s() > 0.05, "simulated {} s", app.sim_time_s());
    assert!(
        app.plot_points() > 20,
        "plots hold {} points",
        app.plot_points()
    );
    assert_eq!(app.sim_error(), None);

    h.get_by_label("Pause").click();
    h.run_steps(2);
    let paused_at = h.state().sim_time_s();
    h.run_steps(10);
    assert_eq!(h.state().sim_time_s(), paused_at, "pause holds the time");
}
