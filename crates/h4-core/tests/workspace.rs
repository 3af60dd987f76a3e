//! Workspace slices and the α range, against direct evaluation.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::SpecGeometry;

use h4_core::{
    DVec3, Params, PlatePose, Robot, SlicePlane, WorkingMode, WorkspaceCell, WorkspaceError,
    WorkspaceSlice,
};

fn robot() -> Robot {
    Robot::new(Params::default()).unwrap()
}

#[test]
fn a_horizontal_slice_through_home_is_reachable_at_the_centre_and_not_far_out() {
    let robot = robot();
    let slice = WorkspaceSlice::new(
        SlicePlane::Horizontal { z_m: -0.52 },
        0.0,
        WorkingMode::ELBOW_OUT,
        (-0.6, 0.6),
        (-0.6, 0.6),
        0.04,
    )
    .unwrap()
    .filled(&robot);
    assert_eq!((slice.columns, slice.rows), (30, 30));
    // Cell (15, 15) is centred on (0.02, 0.02): reachable; the corner is far out of reach.
    assert!(slice.cell(15, 15).unwrap().is_reachable());
    assert_eq!(slice.cell(0, 0), Some(&WorkspaceCell::OutOfReach));
    let fraction = slice.reachable_fraction();
    assert!((0.1..0.9).contains(&fraction), "{fraction}");
    // "Out of reach" agrees with eq. (2) written out from the spec's geometry: some leg's
    // discriminant is negative or its elbow-out angle lies outside the stops.
    let params = Params::default();
    let spec = SpecGeometry::new(&params);
    let (l, m) = (params.geometry.arm_length_m, params.geometry.rod_length_m);
    let limits = &params.limits;
    for (pose, cell) in slice.cells() {
        let beyond_eq2 = (0..4).any(|i| {
            let leg = &robot.legs()[i];
            let c = spec.attachment(i, &pose) - spec.motor(i);
            let (lambda, rho, mu) = (c.dot(leg.radial_axis), c.dot(leg.motor_axis), c.z);
            let w = (l * l - m * m + lambda * lambda + rho * rho + mu * mu) / (2.0 * l);
            let disc = mu * mu + lambda * lambda - w * w;
            let theta = 2.0 * ((-mu - disc.max(0.0).sqrt()) / (lambda + w)).atan();
            disc < 0.0 || theta < limits.arm_min_rad || theta > limits.arm_max_rad
        });
        assert_eq!(
            beyond_eq2,
            *cell == WorkspaceCell::OutOfReach,
            "{pose:?}: {cell:?}"
        );
    }
}

#[test]
fn filling_in_pieces_gives_the_same_slice() {
    let robot = robot();
    let make = || {
        WorkspaceSlice::new(
            SlicePlane::Vertical { y_m: 0.05 },
            0.3,
            WorkingMode::ELBOW_OUT,
            (-0.5, 0.5),
            (-0.9, -0.2),
            0.05,
        )
        .unwrap()
    };
    let whole = make().filled(&robot);
    let mut pieces = make();
    let mut calls = 0;
    while !pieces.fill(&robot, 37) {
        calls += 1;
        assert!(pieces.progress() < 1.0);
    }
    assert_eq!(calls, whole.columns * whole.rows / 37);
    assert_eq!(pieces, whole);
    // A vertical slice holds both reachable cells and cells above the reach.
    assert!(whole.cells().any(|(_, c)| c.is_reachable()));
    assert!(whole
        .cells()
        .any(|(p, c)| p.position.z > -0.25 && !c.is_reachable()));
}

#[test]
fn bad_slices_are_errors_not_huge_grids() {
    let plane = SlicePlane::Horizontal { z_m: -0.5 };
    let mode = WorkingMode::ELBOW_OUT;
    assert!(matches!(
        WorkspaceSlice::new(plane, 0.0, mode, (-1.0, 1.0), (-1.0, 1.0), 1e-6),
        Err(WorkspaceError::TooFine { .. })
    ));
    assert_eq!(
        WorkspaceSlice::new(plane, f64::NAN, mode, (-1.0, 1.0), (-1.0, 1.0), 0.1),
        Err(WorkspaceError::NotFinite)
    );
    assert_eq!(
        WorkspaceSlice::new(plane, 0.0, mode, (1.0, -1.0), (-1.0, 1.0), 0.1),
        Err(WorkspaceError::EmptyGrid)
    );
}

#[test]
fn the_alpha_range_at_the_centre_ends_where_a_rod_meets_the_other_bar() {
    let robot = robot();
    let centre = DVec3::new(0.0, 0.0, -0.52);
    let (lo, hi) = robot
        .alpha_range(centre, 0.0, WorkingMode::ELBOW_OUT)
        .unwrap();
    // Just inside each end passes, just outside fails.
    for (end, outward) in [(lo, -1.0), (hi, 1.0)] {
        let inside = PlatePose::new(centre, end - outward * 1e-3);
        let outside = PlatePose::new(centre, end + outward * 1e-3);
        assert!(robot
            .trackable_configuration(&inside, WorkingMode::ELBOW_OUT)
            .is_ok());
        assert!(robot
            .trackable_configuration(&outside, WorkingMode::ELBOW_OUT)
            .is_err());
    }
    assert!((hi.to_degrees() - 74.4).abs() < 0.5, "{}", hi.to_degrees());
    assert!((lo.to_degrees() + 74.4).abs() < 0.5, "{}", lo.to_degrees());
    // Out of reach: no range.
    assert_eq!(
        robot.alpha_range(DVec3::new(0.9, 0.0, -0.5), 0.0, WorkingMode::ELBOW_OUT),
        None
    );
}
