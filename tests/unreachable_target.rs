//! A target typed out of reach is reported, and the robot stays at the last reachable pose.

mod support;

use egui_kittest::kittest::Queryable as _;
use h4_sim::{H4App, Mode, Settings};

#[test]
fn typed_unreachable_target_is_reported() {
    let settings = Settings {
        mode: Mode::Kinematic,
        ..Settings::default()
    };
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(2);
    assert_eq!(h.state().target_error(), None, "home is reachable");

    // Click the z field (it turns into a text field with its text selected), type, Enter.
    h.get_by_label("z (mm)").click();
    h.run_steps(2);
    h.get_by_label("z (mm)").type_text("-950");
    h.key_press(egui::Key::Enter);
    h.run_steps(3);

    let app = h.state();
    assert!(
        (app.settings().target.position.z + 0.95).abs() < 1e-9,
        "typed z = {}",
        app.settings().target.position.z
    );
    let Some(reason) = app.target_error() else {
        panic!("z = −0.95 m must be unreachable");
    };
    let reason = h4_core::ErrorChain(reason).to_string();
    assert!(reason.contains("leg"), "reason names the leg: {reason}");
    h.get_by_label_contains("out of reach");
}

/// A pose past α = 90° has motor angles, but the robot would have to pass the parallel
/// singularity to get there, and on the way its rods run into each other (they meet the other
/// lateral bar from α = 74.4° at the centre): the app refuses it naming the collision, and the
/// robot stays where it was.
#[test]
fn a_target_across_the_parallel_singularity_is_refused() {
    let mut settings = Settings {
        mode: Mode::Kinematic,
        ..Settings::default()
    };
    settings.target.alpha_rad = 95_f64.to_radians();
    settings.target.position.z = -0.5;
    let robot = h4_core::Robot::new(h4_core::Params::default()).unwrap();
    let theta = robot
        .inverse_kinematics(&settings.target, h4_core::WorkingMode::ELBOW_OUT)
        .unwrap();
    assert_eq!(
        robot.assembly_side(theta, &settings.target),
        h4_core::AssemblySide::AcrossParallelSingularity
    );
    let mut h = support::harness(H4App::headless(settings));
    h.run_steps(2);
    let app = h.state();
    assert!(
        matches!(
            app.target_error(),
            Some(h4_sim::TargetError::Unreachable(
                h4_core::ReferenceError::Limit(h4_core::LimitViolation::RodsCollide { .. })
            ))
        ),
        "{:?}",
        app.target_error()
    );
    assert!(
        app.drawn_theta()
            .is_some_and(|t| (t - theta).abs().max_element() > 0.1),
        "the robot went there"
    );
    h.get_by_label_contains("would pass through each other");
}

/// A follow-target link whose target is out of reach keeps the robot on screen (held at home)
/// and says why, instead of leaving an empty view.
#[test]
fn a_link_to_an_unreachable_target_keeps_the_robot_drawn() {
    let link = "#v=1&mode=follow&x=0.6&y=0.6&z=-0.2&alpha_deg=85";
    let mut h = support::harness(H4App::from_link(Settings::default(), Some(link)));
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.settings().mode, Mode::FollowTarget);
    assert!(app.target_error().is_some(), "the target is out of reach");
    assert!(app.sim_error().is_none(), "{:?}", app.sim_error());
    let home = h4_core::Params::default().geometry.home;
    let robot = h4_core::Robot::new(h4_core::Params::default()).unwrap();
    let home_theta = robot
        .inverse_kinematics(&home, h4_core::WorkingMode::ELBOW_OUT)
        .unwrap();
    let drawn = app.drawn_theta().expect("the robot is drawn");
    assert!(
        (drawn - home_theta).abs().max_element() < 1e-6,
        "{drawn} vs {home_theta}"
    );
    h.get_by_label_contains("out of reach");
}
