//! Tuning and comparing runs: the recording replayed on the timeline.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod support;

use egui_kittest::kittest::Queryable as _;
use h4_core::{run_cycle, AdeptCycle, Params, SimConfig};
use h4_sim::{H4App, Settings};

/// Motor angles of the paper's default run at `t_s`, computed by the core on its own.
fn core_theta_at(t_s: f64) -> glam::DVec4 {
    let mut theta = None;
    let cycle = AdeptCycle::new(0.84).unwrap();
    run_cycle(Params::default(), SimConfig::default(), cycle, |r| {
        if (r.t_s - t_s).abs() < 0.5e-3 {
            theta = Some(r.theta);
        }
    })
    .unwrap();
    theta.expect("a record at that instant")
}

/// Presses Play and runs frames (0.25 s of wall time each here) until `t_s` is simulated.
fn play_until(h: &mut egui_kittest::Harness<'static, H4App>, t_s: f64) {
    h.get_by_label("Play").click();
    support::run_until_simulated(h, t_s);
}

#[test]
fn replay_draws_the_recorded_robot_and_live_brings_the_run_back() {
    let settings = Settings {
        playback_speed: 1.0,
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(1);
    h.get_by_label_contains("Timeline: play to record");
    // Less than one cycle.
    play_until(&mut h, 0.6);
    h.get_by_label("Pause").click();
    h.run_steps(1);
    let live = h.state().drawn_theta().unwrap();
    let live_t = h.state().sim_time_s();

    // Replay from the start of the charts' window (2 s: the run's start), at ×0.1.
    h.get_by_label("Replay").click();
    h.run_steps(4);
    let t = h.state().replay_t_s().expect("replaying");
    assert!(
        t > 0.05 && t < 0.2,
        "the cursor plays at ×0.1 from the start: {t}"
    );
    h.get_by_label("Pause replay").click();
    h.run_steps(3);
    let paused_t = h.state().replay_t_s().unwrap();
    h.run_steps(5);
    assert_eq!(h.state().replay_t_s(), Some(paused_t), "paused stays put");
    // The robot drawn is the run's state at the cursor (recorded every 1 ms), which the core
    // computes on its own; not the live state.
    let drawn = h.state().drawn_theta().unwrap();
    let expected = core_theta_at((paused_t * 1e3).round() * 1e-3);
    assert!(
        (drawn - expected).abs().max_element() < 1e-9,
        "{drawn} vs {expected}"
    );
    assert!((drawn - live).abs().max_element() > 1e-3);
    assert_eq!(h.state().sim_time_s(), live_t, "the live run waits");

    h.get_by_label("Live").click();
    h.run_steps(2);
    assert_eq!(h.state().replay_t_s(), None);
    assert_eq!(h.state().drawn_theta(), Some(live));
    // Play goes on from where the live run was.
    h.get_by_label("Play").click();
    h.run_steps(5);
    assert!(h.state().sim_time_s() > live_t);
}

/// A run named and overlaid is still there, named and overlaid, after the app is saved and
/// started again from its storage (a page reload).
#[test]
fn the_runs_library_survives_a_reload() {
    let settings = Settings {
        playback_speed: 1.0,
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    // One complete 0.84 s cycle.
    play_until(&mut h, 0.9);
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert_eq!(h.state().run_titles(), ["#1"]);
    h.get_by_label("Runs…").click();
    h.run_steps(6);
    h.get_by_label("Overlay").click_accesskit();
    h.run_steps(2);
    h.get_by_role(egui::accesskit::Role::TextInput).focus();
    h.run_steps(2);
    h.get_by_role(egui::accesskit::Role::TextInput)
        .type_text("paper gains");
    h.run_steps(2);
    assert_eq!(h.state().run_titles(), ["#1 paper gains"]);
    // The overlay's legend names it above the plots.
    h.get_by_label("— #1 paper gains");

    let mut storage = h4_sim::MemoryStorage::default();
    eframe::App::save(h.state_mut(), &mut storage);
    let reloaded = H4App::from_storage(Some(&storage), None);
    let mut h = support::harness(reloaded);
    h.run_steps(2);
    assert_eq!(h.state().run_titles(), ["#1 paper gains"]);
    h.get_by_label("— #1 paper gains");
    // The same setting played again updates its row, which keeps its name.
    play_until(&mut h, 0.9);
    h.run_steps(1);
    assert_eq!(h.state().run_titles(), ["#1 paper gains"]);
}

/// The gain map computes in the frame's background, marks the unstable corner, and a click on
/// a cell runs its gains.
#[test]
fn the_gain_map_computes_marks_unstable_cells_and_a_click_loads_gains() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(1);
    h.get_by_label("Gain map…").click();
    h.run_steps(4);
    h.get_by_label("Start").click();
    h.run_steps(2);
    let mut frames = 0;
    while h
        .state()
        .gain_map_progress()
        .is_some_and(|(done, all)| done < all)
    {
        h.run_steps(1);
        frames += 1;
        assert!(frames < 5_000, "{:?}", h.state().gain_map_progress());
    }
    assert!(frames > 1, "computed over several frames, not in one");
    assert_eq!(h.state().gain_map_progress(), Some((100, 100)));
    // The default map (Kp 10–400 1/s × Kd 0–10) crosses the stability boundary: high Kd
    // with the 1 ms sample diverges (as `h4 sweep` finds over the same grid).
    let unstable = h.query_all_by_label_contains(": unstable:").count();
    let computed = h.query_all_by_label_contains(": max |e| (mrad)").count();
    assert!(
        unstable > 0 && computed > 0,
        "{unstable} unstable, {computed} computed"
    );
    // Kd = 0 with Kp = 10 (bottom left) runs.
    let corner = "Kp (1/s) 10, Kd 0: max |e| (mrad)";
    h.get_by_label_contains(corner).click_accesskit();
    h.run_steps(3);
    let gains = h.state().settings().gains;
    assert!(
        (gains.kp_per_s - 10.0).abs() < 1e-9 && gains.kd == 0.0,
        "{gains:?}"
    );
    assert!(h.state().is_playing(), "the loaded gains run");
    h.get_by_label_contains("Gains from the map: Kp = 10 1/s, Kd = 0,");
}

/// "Shortest Tc" searches in the frame's background and says which limit binds; "Set Tc" uses
/// the answer. (The CLI's test checks the answer against the limits through the core; the
/// job's unit tests, that it runs a slice at a time: how many frames it takes here depends on
/// the machine's speed.)
#[test]
fn the_shortest_cycle_is_found_in_the_background_and_can_be_set() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(1);
    h.get_by_label("Shortest Tc").click();
    h.run_steps(2);
    let mut frames = 0;
    while h.state().shortest_cycle_s().is_none() {
        h.run_steps(1);
        frames += 1;
        assert!(frames < 5_000, "no answer");
    }
    let t = h.state().shortest_cycle_s().unwrap();
    assert!(t > 0.49 && t < 0.84, "{t}");
    h.get_by_label_contains("the torque binds");
    h.get_by_label(&format!("Set Tc = {t:.3} s")).click();
    h.run_steps(2);
    assert_eq!(h.state().settings().cycle_time_s, t);
}
