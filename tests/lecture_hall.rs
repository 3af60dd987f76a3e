//! What a lecturer and a class rely on: Reset and Restore defaults do what they say, the
//! metrics panel names what it measures in every mode, the keys work, and the help and Fig. 13
//! open.

mod support;

use egui::{Key, Modifiers};
use egui_kittest::kittest::Queryable as _;
use h4_core::{ControllerKind, Gains};
use h4_sim::{H4App, Mode, Settings};

/// ΔT far too long for this Kp: the sampled loop goes unstable.
fn unstable() -> Settings {
    Settings {
        gains: Gains {
            kp_per_s: 1500.0,
            sample_period_s: 0.02,
            ..Gains::PAPER
        },
        playback_speed: 1.0,
        ..Settings::default()
    }
}

#[test]
fn unstable_gains_are_flagged_then_reset_keeps_them_and_restore_brings_the_papers() {
    let mut h = support::harness(H4App::headless(unstable()));
    h.run_steps(2);
    // Flagged before anything runs, naming the cause.
    h.get_by_label_contains("Unstable: the run will chatter");
    h.get_by_label("Play").click();
    h.run_steps(120);
    assert!(h.state().sim_error().is_some(), "the run halts");
    // The message over the view and the metrics panel name the likely cause.
    assert!(h.get_all_by_label_contains("Likely cause").count() >= 1);
    h.get_by_label_contains("Run halted at t =");

    h.get_by_label("Reset").click();
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.sim_time_s(), 0.0, "Reset goes back to the start");
    assert!(app.sim_error().is_none(), "and clears the halt");
    assert_eq!(
        app.settings().gains,
        unstable().gains,
        "Reset keeps the gains"
    );

    h.get_by_label("Restore defaults").click();
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.settings().gains, Gains::PAPER);
    assert_eq!(app.settings().controller, ControllerKind::Dynamic);
    assert!(app.settings().saturation);
    assert_eq!(app.sim_time_s(), 0.0);
    assert!(
        h.query_by_label_contains("Unstable: the run").is_none(),
        "the warning goes with the gains"
    );
    h.get_by_label_contains("Defaults restored");
    h.get_by_label("Play").click();
    h.run_steps(60);
    assert!(h.state().sim_error().is_none(), "the paper's gains run");
    assert!(h.state().sim_time_s() > 0.1);
}

/// Kd = 4 is stable with the command on time and unstable one sample late (the simulation
/// agrees: h4-core's tests/loop_stability.rs); the warning follows the checkbox.
#[test]
fn a_late_command_is_in_the_stability_warning() {
    let settings = Settings {
        gains: Gains {
            kd: 4.0,
            ..Gains::PAPER
        },
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(2);
    assert!(h.query_by_label_contains("Unstable: the run").is_none());
    h.get_by_label("Command one sample late").click();
    h.run_steps(2);
    assert!(h.state().settings().computation_delay);
    h.get_by_label_contains("with the command one sample late");
    h.get_by_label_contains("Lower Kd below about 3.2");
    h.get_by_label_contains("With the command on time, these gains are stable.");
    h.get_by_label("Command one sample late").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("Unstable: the run").is_none());
}

/// The app at real-time speed without looping, on its first frame.
fn one_cycle_app() -> egui_kittest::Harness<'static, H4App> {
    let settings = Settings {
        looping: false,
        playback_speed: 1.0,
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(1);
    h
}

/// Presses Play and runs frames until playback stops (at most 400).
fn play_until_stopped(h: &mut egui_kittest::Harness<'static, H4App>) {
    h.get_by_label("Play").click();
    h.run_steps(2);
    assert!(h.state().is_playing());
    let mut frames = 0;
    while h.state().is_playing() && frames < 400 {
        h.run_steps(5);
        frames += 5;
    }
}

#[test]
fn without_looping_a_finished_cycle_is_reported_as_complete() {
    let mut h = one_cycle_app();
    h.get_by_label_contains("No cycle run yet");
    play_until_stopped(&mut h);
    let app = h.state();
    assert!(!app.is_playing(), "playback stops at the cycle's end");
    let t = app.sim_time_s();
    assert!((t - 0.84).abs() < 2e-3, "stopped at t = {t} s, not at Tc");
    h.get_by_label_contains("Last complete cycle (#1)");
    assert!(h.query_by_label_contains("No cycle run yet").is_none());
    assert!(
        h.query_by_label_contains("Cycle in progress").is_none(),
        "nothing is in progress after the cycle"
    );
}

#[test]
fn in_follow_target_mode_the_metrics_cover_the_current_move() {
    let settings = Settings {
        mode: Mode::FollowTarget,
        playback_speed: 1.0,
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(2);
    h.get_by_label_contains("No move yet");
    h.get_by_label("x (mm)").click();
    h.run_steps(2);
    h.get_by_label("x (mm)").type_text("60");
    h.key_press(Key::Enter);
    h.run_steps(30);
    assert!(h.state().sim_time_s() > 0.05);
    h.get_by_label_contains("This move:");
    h.get_by_label_contains("since t = 0.00 s");
    assert!(h.query_by_label_contains("Cycle in progress").is_none());
    assert!(h.query_by_label_contains("Last complete cycle").is_none());
}

#[test]
fn keys_play_step_reset_present_and_zoom() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    h.key_press(Key::Space);
    h.run_steps(5);
    assert!(h.state().is_playing(), "Space plays");
    assert!(h.state().sim_time_s() > 0.0);
    h.key_press(Key::R);
    h.run_steps(2);
    assert_eq!(h.state().sim_time_s(), 0.0, "R resets");
    assert!(!h.state().is_playing(), "and pauses, as at the start");
    h.key_press(Key::Space);
    h.run_steps(3);
    h.key_press(Key::Space);
    h.run_steps(2);
    assert!(!h.state().is_playing(), "Space pauses");
    h.key_press(Key::R);
    h.run_steps(2);
    h.key_press(Key::S);
    h.run_steps(2);
    let t = h.state().sim_time_s();
    assert!((t - 0.01).abs() < 1e-9, "S steps 10 ms, got {t} s");

    h.key_press(Key::F);
    h.run_steps(3);
    assert!(h.state().settings().presentation, "F presents");
    assert!(
        (h.ctx.zoom_factor() - 1.3).abs() < 1e-4,
        "zoom {}",
        h.ctx.zoom_factor()
    );
    h.key_press(Key::Escape);
    h.run_steps(3);
    assert!(!h.state().settings().presentation, "Esc leaves");
    assert!((h.ctx.zoom_factor() - 1.0).abs() < 1e-4);

    h.key_press_modifiers(Modifiers::COMMAND, Key::Plus);
    h.run_steps(3);
    let zoom = h.state().settings().text_zoom;
    assert!(
        (zoom - 1.1).abs() < 1e-4,
        "Ctrl + makes text larger: {zoom}"
    );
    assert!((h.ctx.zoom_factor() - 1.1).abs() < 1e-4);
    h.key_press_modifiers(Modifiers::COMMAND, Key::Num0);
    h.run_steps(3);
    assert!(
        (h.state().settings().text_zoom - 1.0).abs() < 1e-6,
        "Ctrl 0 resets"
    );
}

#[test]
fn a_paper_run_key_says_what_it_changed() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    assert!(h.state().settings().saturation);
    h.key_press(Key::Num1);
    h.run_steps(2);
    let app = h.state();
    assert_eq!(
        app.settings().controller,
        ControllerKind::Pd,
        "1 is Fig. 9, PD"
    );
    assert!(!app.settings().saturation);
    let said = app
        .notices()
        .iter()
        .any(|n| n.text.contains("Torque saturation turned off"));
    assert!(said, "notices: {:?}", app.notices());
}

#[test]
fn help_opens_on_the_h4_and_fig_13_draws_the_four_runs() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    h.get_by_label("Help").click();
    h.run_steps(4);
    h.get_by_label("The H4 robot");
    h.get_by_label("Keys").click();
    h.run_steps(2);
    h.get_by_label_contains("Presentation mode on or off");
    h.get_by_label("Fig. 13").click();
    h.run_steps(8);
    for title in ["Fig. 9", "Fig. 10", "Fig. 11", "Fig. 12"] {
        h.get_by_label_contains(&format!("{title}: "));
    }
}

#[test]
fn the_runs_table_keeps_one_row_per_setting_and_loads_one_back() {
    let settings = Settings {
        playback_speed: 1.0,
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(1);
    h.get_by_label("Play").click();
    // Two cycles at Kd = 2.5 (one row), then Kd = 1.0 (a second row).
    support::run_until_simulated(&mut h, 1.75);
    h.get_by_label("Kd (no unit)").click();
    h.run_steps(2);
    h.get_by_label("Kd (no unit)").type_text("1");
    h.key_press(Key::Enter);
    h.run_steps(2);
    let t_changed = h.state().sim_time_s();
    support::run_until_simulated(&mut h, t_changed + 1.0);
    h.get_by_label("Runs…").click();
    h.run_steps(6);
    h.get_by_label("#1");
    h.get_by_label("#2");
    assert!(h.query_by_label("#3").is_none(), "one row per setting");
    // Load the first back: its Kd, from the start.
    h.get_all_by_label("Load")
        .next()
        .expect("a Load button")
        .click();
    h.run_steps(4);
    let app = h.state();
    assert!(
        (app.settings().gains.kd - 2.5).abs() < 1e-12,
        "Kd {}",
        app.settings().gains.kd
    );
    // Restarted (it was past 8 s) and playing: a few frames in, under one cycle.
    assert!(
        app.sim_time_s() < 0.84,
        "from the start: t = {}",
        app.sim_time_s()
    );
    assert!(app.is_playing());
}

/// The windows open below the top bar: Play, Pause and the clock stay in sight with every
/// window open.
#[test]
fn windows_leave_the_top_bar_in_sight() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(1);
    for button in ["Runs…", "Gain map…", "Fig. 13"] {
        h.get_by_label(button).click();
        h.run_steps(4);
    }
    h.get_by_label("Help").click();
    h.run_steps(4);
    let bar_bottom = h.get_by_label("Play").rect().bottom();
    for title in [
        "Runs",
        "Gain map",
        "Fig. 13: motor torques of the paper's four runs",
        "Help",
    ] {
        // "Help" is also the top bar's button: the window's title is the lower one.
        let top = h
            .query_all_by_label(title)
            .map(|node| node.rect().top())
            .fold(f32::MIN, f32::max);
        assert!(
            top > bar_bottom,
            "the {title} window's title at y = {top}, the top bar ends at {bar_bottom}"
        );
    }
}

/// Beside the plots (1280 × 800: no side panel), every row of a cycle's metrics fits the cell
/// above the status bar; none is left below the fold of its scroll area.
#[test]
fn every_metrics_row_fits_its_cell_beside_the_plots() {
    let mut h = one_cycle_app();
    play_until_stopped(&mut h);
    h.get_by_label_contains("Last complete cycle (#1)");
    let status_bar_top = h.get_by_label("Replay").rect().top();
    let last_row = h.get_by_label("over rated speed").rect().bottom();
    assert!(
        last_row <= status_bar_top,
        "the last row ends at y = {last_row}, the status bar starts at {status_bar_top}"
    );
}
