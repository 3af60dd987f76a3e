//! The kinematics panel: working modes per leg, the Jacobian, the workspace map.

mod support;

use egui_kittest::kittest::Queryable as _;
use h4_core::Branch;
use h4_sim::{H4App, Mode, Settings};

fn kinematic() -> Settings {
    Settings {
        mode: Mode::Kinematic,
        ..Settings::default()
    }
}

/// Flipping leg 3 to elbow-in redraws it in the other root of eq. (2) (beyond the stops, said
/// so) and explains that a real robot would pass a serial singularity; "All out" brings it back.
#[test]
fn switching_a_leg_to_elbow_in_redraws_it_and_explains() {
    let mut h = support::harness(H4App::headless(kinematic()));
    h.run_steps(2);
    let before = h.state().drawn_theta().unwrap();
    h.get_by_label("Leg 3: out").click();
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.settings().working_mode.0[2], Branch::ElbowIn);
    let after = app.drawn_theta().unwrap();
    assert!(
        (after.z - before.z).abs() > 1.0,
        "θ3 {} → {}",
        before.z,
        after.z
    );
    assert!((after.x - before.x).abs() < 1e-9, "leg 1 unchanged");
    assert!(app
        .notices()
        .iter()
        .any(|n| n.text.contains("serial singularity")));
    h.get_by_label_contains("Drawn anyway, to show the mode");
    h.get_by_label("Leg 3: in");
    h.get_by_label("All out").click();
    h.run_steps(3);
    assert_eq!(
        h.state().settings().working_mode,
        h4_core::WorkingMode::ELBOW_OUT
    );
    assert!((h.state().drawn_theta().unwrap().z - before.z).abs() < 1e-9);
}

/// The Jacobian section shows J at home, with the spec's entries (0.1418 … 2.025).
#[test]
fn the_jacobian_panel_shows_the_spec_entries_at_home() {
    let mut settings = kinematic();
    settings.views.jacobian = true;
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(3);
    h.get_by_label_contains("A·dX/dt = B·dθ/dt");
    // Row ẋ of J at home: −0.142 −0.142 0.142 0.142 (h4-model.md, Velocity model).
    assert!(h.query_all_by_label_contains("-0.142").count() >= 2);
    assert!(h.query_all_by_label_contains("2.025").count() >= 1);
}

/// Runs frames until the workspace map reports its reachable share (at most 400).
fn run_until_the_map_is_done(h: &mut egui_kittest::Harness<'_, H4App>) {
    let mut frames = 0;
    while h
        .query_by_label_contains("% of this ±0.5 m square is reachable")
        .is_none()
    {
        h.run_steps(1);
        frames += 1;
        assert!(frames < 400, "the map never finished");
    }
}

/// The workspace map fills over a few frames and then reports the reachable share.
#[test]
fn the_workspace_map_fills_and_reports() {
    let mut settings = kinematic();
    settings.views.workspace = true;
    let mut h = support::harness(H4App::headless(settings));
    run_until_the_map_is_done(&mut h);
    h.get_by_label_contains("% of this ±0.5 m square is reachable");
    h.get_by_label_contains("the plate can turn from α = -74");
}

/// A click on the workspace map puts the target there: a quarter of the map right of and above
/// its centre is x = y = +250 mm (x right, y up), from a target 100 mm off centre; z and α stay.
#[test]
fn a_click_on_the_workspace_map_moves_the_target() {
    let mut settings = kinematic();
    settings.views.workspace = true;
    settings.target.position.x = 0.1;
    let mut h = support::harness(H4App::headless(settings));
    run_until_the_map_is_done(&mut h);
    let map = h
        .get_by_label("Workspace map: click to move the target")
        .rect();
    let at = map.center() + 0.25 * egui::vec2(map.width(), -map.height());
    h.hover_at(at);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos: at,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::default(),
        });
    }
    h.run_steps(3);
    let target = h.state().settings().target;
    let wanted = glam::DVec2::new(0.25, 0.25);
    assert!(
        (target.position.truncate() - wanted).length() < 5e-3,
        "{:?}",
        target.position
    );
    assert_eq!(target.position.z, Settings::default().target.position.z);
}

/// At home the motor angles close on four plate poses; picking the second draws it solid.
#[test]
fn the_assembly_mode_picker_lists_four_poses_at_home_and_picks_one() {
    let mut settings = kinematic();
    settings.views.assembly_modes = true;
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(3);
    assert_eq!(h.state().assembly_mode_count(), Some(4));
    h.get_by_label_contains("4 plate poses close these motor angles");
    assert_eq!(
        h.state().assembly_pick(),
        0,
        "the robot's own pose (lowest) first"
    );
    h.get_by_label_contains("1: z -520 mm, α 0° — the robot's");
    h.get_by_label_contains("2: z -384 mm, α 180° — across the parallel singularity")
        .click();
    h.run_steps(2);
    assert_eq!(h.state().assembly_pick(), 1);
    // Moving the robot solves again and goes back to its own pose.
    h.get_by_label("x (mm)").click();
    h.run_steps(2);
    h.get_by_label("x (mm)").type_text("40");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
    assert_eq!(h.state().assembly_pick(), 0);
}

/// Lesson 3's task ("switch leg 3 to elbow-in") is checked live: not done at the start, then
/// "Correct!" once the student flips the leg.
#[test]
fn a_lesson_task_turns_correct_when_the_student_does_it() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    h.get_by_label("Learn").click();
    h.run_steps(3);
    assert_eq!(
        h.state().settings().mode,
        Mode::Kinematic,
        "the lesson set the scene up"
    );
    h.get_by_label_contains("step 1 of");
    // On to lesson 3, step 2 (lessons of 2 and 3 steps before it): the working-modes task.
    for _ in 0..6 {
        match h.query_by_label("Next >") {
            Some(next) => next.click(),
            None => h.get_by_label("Next lesson >").click(),
        }
        h.run_steps(3);
    }
    h.get_by_label_contains("Working modes · step 2 of");
    h.get_by_label_contains("Task: Switch leg 3 to elbow in.");
    assert!(h.query_by_label_contains("Correct!").is_none());
    h.get_by_label("Leg 3: out").click();
    h.run_steps(3);
    h.get_by_label_contains("Correct!");
}

/// Closing a lesson gives back the scene from before it opened: a class that was in the Adept
/// cycle is back in it, with its camera and target, after a few steps of a lesson.
#[test]
fn closing_a_lesson_gives_back_the_scene_before_it() {
    let mut h = support::harness(H4App::headless(Settings::default()));
    h.run_steps(2);
    let before = h.state().settings().clone();
    h.get_by_label("Learn").click();
    h.run_steps(3);
    h.get_by_label("Next >").click();
    h.run_steps(3);
    assert_eq!(h.state().settings().mode, Mode::Kinematic);
    assert_ne!(
        h.state().settings().camera,
        before.camera,
        "the lesson's camera"
    );
    h.get_by_label("Close").click();
    h.run_steps(3);
    let after = h.state().settings();
    assert_eq!(after.lesson, None);
    assert_eq!(after.mode, Mode::Adept);
    assert_eq!(after.camera, before.camera);
    assert_eq!(after.target, before.target);
}

/// A lesson lives beside the kinematic view: choosing a dynamic mode closes it (giving back the
/// scene from before it, and saying so), and a link that names a lesson and a dynamic mode
/// opens the lesson, in the kinematic mode, with the step's camera.
#[test]
fn a_lesson_is_never_open_out_of_sight() {
    // A scene unlike the first step's (the default camera and target are that step's).
    let mut start = Settings::default();
    start.camera.distance_m = 2.4;
    start.target.position.x = 0.05;
    let mut h = support::harness(H4App::headless(start));
    h.run_steps(2);
    let before = h.state().settings().clone();
    h.get_by_label("Learn").click();
    h.run_steps(3);
    h.get_by_label_contains("step 1 of");
    h.get_by_label("Mode").click();
    h.run_steps(2);
    h.get_by_label("Dynamic: Adept cycle").click();
    h.run_steps(3);
    assert_eq!(h.state().settings().mode, Mode::Adept);
    assert_eq!(h.state().settings().lesson, None);
    assert_eq!(h.state().settings().camera, before.camera);
    assert_eq!(h.state().settings().target, before.target);
    h.get_by_label_contains("Lesson closed");

    let linked = H4App::from_link(Settings::default(), Some("#v=1&mode=adept&lesson=0.1"));
    let mut h = support::harness(linked);
    h.run_steps(3);
    assert_eq!(h.state().settings().mode, Mode::Kinematic);
    assert_ne!(
        h.state().settings().camera,
        Settings::default().camera,
        "the step's camera"
    );
    h.get_by_label_contains("step 2 of");
    // A link that names no lesson closes the open one.
    let ctx = h.ctx.clone();
    h.state_mut().open_link(&ctx, "#v=1&mode=adept");
    h.run_steps(3);
    assert_eq!(h.state().settings().lesson, None);
    assert_eq!(h.state().settings().mode, Mode::Adept);

    // A paper preset's key (it runs the Adept cycle) during a lesson closes the lesson too.
    h.get_by_label("Learn").click();
    h.run_steps(3);
    h.get_by_label_contains("step 1 of");
    h.key_press(egui::Key::Num1);
    h.run_steps(3);
    assert!(h.state().settings().mode.is_dynamic());
    assert_eq!(h.state().settings().lesson, None);
    h.get_by_label_contains("Lesson closed");
}
