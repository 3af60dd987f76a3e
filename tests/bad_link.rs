//! A malformed or outdated scenario link loads the paper's scenario, keeps the user's layout and
//! preferences, and says so.

mod support;

use egui_kittest::kittest::Queryable as _;
use h4_sim::{H4App, Settings};

#[test]
fn malformed_link_gives_defaults_and_a_notice() {
    let mut stored = Settings {
        cycle_time_s: 1.2,
        text_zoom: 1.5,
        csv_interval_ms: 10.0,
        desired_ghost: true,
        ..Settings::default()
    };
    stored.shown_plots[0] = false;
    let app = H4App::from_link(stored.clone(), Some("#v=1&kp=banana&tc_s=0.49"));
    assert_eq!(
        app.settings().cycle_time_s,
        Settings::default().cycle_time_s
    );
    assert_eq!(app.settings().gains, Settings::default().gains);
    assert_eq!(app.notices().len(), 1);
    // The layout and preferences are the user's, not the defaults.
    assert_eq!(app.settings().text_zoom, 1.5);
    assert_eq!(app.settings().csv_interval_ms, 10.0);
    assert!(app.settings().desired_ghost);
    assert_eq!(app.settings().shown_plots, stored.shown_plots);

    let mut h = support::harness(app);
    h.run_steps(2);
    // The notice is on screen (get_by_* panics when nothing matches).
    h.get_by_label_contains("could not be used");
}

#[test]
fn outdated_link_is_refused_too() {
    let app = H4App::from_link(Settings::default(), Some("#v=0&tc_s=0.49"));
    assert_eq!(
        app.settings().cycle_time_s,
        Settings::default().cycle_time_s
    );
    assert!(app.notices()[0].text.contains("version"));
}

#[test]
fn good_link_sets_the_scenario() {
    let scenario = Settings {
        cycle_time_s: 0.49,
        ..Settings::default()
    };
    let link = format!("#{}", h4_sim::encode_link(&scenario));
    let app = H4App::from_link(Settings::default(), Some(&link));
    assert_eq!(app.settings().cycle_time_s, 0.49);
    assert!(app.notices().is_empty());
}

/// A link opened in a running app loads its scenario; a bad one changes nothing and says so.
#[test]
fn a_link_opened_in_the_running_app_loads_or_changes_nothing() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    let ctx = h.ctx.clone();
    h.state_mut().open_link(&ctx, "#v=1&kp=banana&tc_s=0.49");
    h.run_steps(2);
    assert_eq!(
        h.state().settings(),
        &Settings::default(),
        "nothing changed"
    );
    h.get_by_label_contains("nothing was changed");
    h.state_mut()
        .open_link(&ctx, "#v=1&tc_s=0.49&mode=kinematic");
    h.run_steps(2);
    assert_eq!(h.state().settings().cycle_time_s, 0.49);
    assert_eq!(h.state().settings().mode, h4_sim::Mode::Kinematic);
    h.get_by_label_contains("Link opened");
}

/// A link that names no lesson step is refused, not pulled to one.
#[test]
fn a_link_to_a_lesson_step_that_does_not_exist_is_refused() {
    for link in [
        "#v=1&lesson=255.255",
        "#v=1&lesson=0.99",
        "#v=1&tc_s=0.6&lesson=99.0",
    ] {
        let app = H4App::from_link(Settings::default(), Some(link));
        assert_eq!(app.settings().lesson, None, "{link}");
        assert_eq!(app.settings().cycle_time_s, 0.84, "{link}");
        assert!(app.notices()[0].text.contains("'lesson'"), "{link}");
    }
}

/// A link opened during a lesson is what closing the lesson leaves.
#[test]
fn a_link_during_a_lesson_is_kept_when_it_closes() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    h.get_by_label("Learn").click();
    h.run_steps(3);
    let ctx = h.ctx.clone();
    h.state_mut()
        .open_link(&ctx, "#v=1&mode=follow&tc_s=0.6&lesson=0.1");
    // A lesson shows beside the kinematic view only: the link's lesson wins over its mode.
    assert_eq!(h.state().settings().mode, h4_sim::Mode::Kinematic);
    h.run_steps(3);
    let lesson = h.state().settings().lesson.expect("still in the lesson");
    assert_eq!(lesson.step, 1);
    h.get_by_label("Close").click();
    h.run_steps(3);
    assert_eq!(h.state().settings().lesson, None);
    // Not the Adept cycle from before the lesson: the link's own scene, its mode with it.
    assert_eq!(h.state().settings().mode, h4_sim::Mode::FollowTarget);
    assert_eq!(h.state().settings().cycle_time_s, 0.6);
}
