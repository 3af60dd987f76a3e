//! A malformed or outdated scenario link loads the defaults and says so.

mod support;

use egui_kittest::kittest::Queryable as _;
use h4_sim::{H4App, Settings};

#[test]
fn malformed_link_gives_defaults_and_a_notice() {
    let stored = Settings {
        cycle_time_s: 1.2,
        ..Settings::default()
    };
    let app = H4App::from_link(stored, Some("#v=1&kp=banana&tc_s=0.49"));
    assert_eq!(
        app.settings().cycle_time_s,
        Settings::default().cycle_time_s
    );
    assert_eq!(app.settings().gains, Settings::default().gains);
    assert_eq!(app.notices().len(), 1);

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

/// A link opened during a lesson is what closing the lesson leaves, and a link's lesson step
/// is checked as at start-up (a step beyond the lesson's end is pulled back to its last).
#[test]
fn a_link_during_a_lesson_is_kept_when_it_closes() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    h.get_by_label("Learn").click();
    h.run_steps(3);
    let ctx = h.ctx.clone();
    h.state_mut()
        .open_link(&ctx, "#v=1&mode=follow&tc_s=0.6&lesson=0.99");
    // A lesson shows beside the kinematic view only: the link's lesson wins over its mode.
    assert_eq!(h.state().settings().mode, h4_sim::Mode::Kinematic);
    h.run_steps(3);
    let lesson = h.state().settings().lesson.expect("still in the lesson");
    assert!(lesson.step < 99, "pulled back: {lesson:?}");
    h.get_by_label("Close").click();
    h.run_steps(3);
    assert_eq!(h.state().settings().lesson, None);
    // Not the Adept cycle from before the lesson: the link's own scene, its mode with it.
    assert_eq!(h.state().settings().mode, h4_sim::Mode::FollowTarget);
    assert_eq!(h.state().settings().cycle_time_s, 0.6);
}
