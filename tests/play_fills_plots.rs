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

/// The Adept cycle moves the legs in pairs, so their curves draw as one: the legend says which
/// coincide; turning the plate during the transfer breaks the symmetry, and the note goes.
#[test]
fn the_legend_says_which_curves_coincide() {
    let run = |rotation_deg: f64| {
        let settings = Settings {
            rotation_deg,
            playback_speed: 1.0,
            ..Settings::default()
        };
        let mut h = support::harness(H4App::headless(settings));
        h.run_steps(2);
        h.get_by_label("Play").click();
        support::run_until_simulated(&mut h, 0.5);
        h.query_all_by_label_contains("e1 = ").count()
    };
    assert!(
        run(0.0) >= 1,
        "the paper's cycle: a pair of error curves coincides"
    );
    assert_eq!(run(40.0), 0, "a turning plate: no two legs alike");
}
