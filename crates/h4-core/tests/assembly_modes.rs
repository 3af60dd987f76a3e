//! `Robot::assembly_modes`: every plate pose that closes the legs for given motor angles.
//! Checked against the specification's geometry (common::SpecGeometry), against the pose IK
//! started from, against an independent multi-start Newton search, and against the closed form
//! of the symmetric home configuration.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{sample_pose, Rng, SpecGeometry};
use h4_core::{
    AssemblyError, AssemblyModes, AssemblySide, DVec3, DVec4, Params, PlatePose, Robot,
    WorkingMode, MAX_ASSEMBLY_MODES,
};

fn robot() -> Robot {
    Robot::new(Params::default()).unwrap()
}

/// α difference modulo 2π, in (−π, π].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

fn distance(a: &PlatePose, b: &PlatePose) -> f64 {
    (a.position - b.position)
        .length()
        .max(angle_diff(a.alpha_rad, b.alpha_rad).abs())
}

/// Index of the solution nearest to `pose`, and its distance (m, or rad for α).
fn nearest(modes: &AssemblyModes, pose: &PlatePose) -> (usize, f64) {
    modes
        .iter()
        .enumerate()
        .map(|(i, q)| (i, distance(&q.pose, pose)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

/// Motor angles of random configurations: reachable poses in the default working mode, and
/// arbitrary angles (which need not close at all).
fn test_angles(robot: &Robot, rng: &mut Rng, poses: usize, arbitrary: usize) -> Vec<DVec4> {
    let mut out: Vec<DVec4> = (0..poses).map(|_| sample_pose(robot, rng).1).collect();
    out.extend((0..arbitrary).map(|_| {
        DVec4::from_array(std::array::from_fn(|_| {
            rng.uniform(-50f64.to_radians(), 110f64.to_radians())
        }))
    }));
    out
}

/// Motor angles of reachable poses near the top edge of the workspace, far off-centre, where
/// the two solutions above the motor plane are gone.
fn edge_angles(robot: &Robot, rng: &mut Rng, count: usize) -> Vec<DVec4> {
    let mut out = Vec::new();
    while out.len() < count {
        let side = |rng: &mut Rng| {
            let v = rng.uniform(0.18, 0.3);
            if rng.next_f64() < 0.5 {
                -v
            } else {
                v
            }
        };
        let pose = PlatePose::new(
            DVec3::new(side(rng), side(rng), rng.uniform(-0.38, -0.3)),
            rng.uniform(-1.0, 1.0),
        );
        if let Ok(theta) = robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT) {
            out.push(theta);
        }
    }
    out
}

/// Structural checks on one answer: closure of the specified geometry, no repeats, sorted by
/// z, an even count (R's zeros come in pairs on a turn), consistent sides.
fn check_answer(spec: &SpecGeometry, theta: DVec4, modes: &AssemblyModes) {
    assert!(!modes.is_empty() && modes.len() <= MAX_ASSEMBLY_MODES);
    assert_eq!(modes.len() % 2, 0, "θ = {theta}: odd count {modes:?}");
    for (i, q) in modes.iter().enumerate() {
        let worst = spec
            .closure_errors(theta, &q.pose)
            .into_iter()
            .fold(0.0f64, |w, e| w.max(e.abs()));
        assert!(
            worst < 1e-10,
            "θ = {theta}: solution {i} closes to {worst:e} m"
        );
        assert!(
            (q.closure_error_m - worst).abs() < 1e-12,
            "reported closure"
        );
        assert!(q.pose.alpha_rad.abs() <= std::f64::consts::PI);
        for other in &modes.as_slice()[i + 1..] {
            assert!(
                distance(&q.pose, &other.pose) > 1e-6,
                "θ = {theta}: duplicate {q:?} and {other:?}"
            );
            assert!(
                q.pose.position.z <= other.pose.position.z,
                "not sorted by z"
            );
        }
        assert_eq!(q.is_working(), modes.working_index() == Some(i));
    }
}

#[test]
fn every_solution_closes_the_specified_geometry_without_repeats() {
    let robot = robot();
    let spec = SpecGeometry::new(robot.params());
    let mut rng = Rng::new(101);
    let mut errors = 0;
    let mut counts = [0usize; MAX_ASSEMBLY_MODES + 1];
    for theta in test_angles(&robot, &mut rng, 300, 300) {
        match robot.assembly_modes(theta) {
            Ok(modes) => {
                check_answer(&spec, theta, &modes);
                counts[modes.len()] += 1;
            }
            Err(AssemblyError::NoClosure) => errors += 1,
            Err(e) => panic!("θ = {theta}: {e}"),
        }
    }
    // The arbitrary angles give every count the closure allows in practice, and some that do
    // not close: otherwise this test would not exercise what it claims to.
    assert!(
        counts[2] > 10 && counts[4] > 300 && errors > 10,
        "{counts:?}, {errors} errors"
    );
}

#[test]
fn the_pose_ik_started_from_is_among_the_solutions() {
    let robot = robot();
    let mut rng = Rng::new(202);
    // The default working mode, well-conditioned poses: the pose is the one reached from home.
    for _ in 0..400 {
        let (pose, theta) = sample_pose(&robot, &mut rng);
        let modes = robot.assembly_modes(theta).unwrap();
        let (i, err) = nearest(&modes, &pose);
        assert!(
            err < 1e-9,
            "{pose:?}: nearest solution {err:e} away: {modes:?}"
        );
        assert_eq!(modes.working_index(), Some(i), "{pose:?}: {modes:?}");
        assert_eq!(modes.as_slice()[i].side, AssemblySide::Home);
    }
    // Large α (up to ±120°, across the parallel singularity near ±91°) and the whole
    // reachable box, elbow-out.
    let mut tried = 0;
    while tried < 400 {
        let pose = PlatePose::new(
            DVec3::new(
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.3, 0.3),
                rng.uniform(-0.75, -0.3),
            ),
            rng.uniform(-120f64.to_radians(), 120f64.to_radians()),
        );
        let Ok(theta) = robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT) else {
            continue;
        };
        tried += 1;
        let modes = robot.assembly_modes(theta).unwrap();
        let (_, err) = nearest(&modes, &pose);
        assert!(
            err < 1e-8,
            "{pose:?}: nearest solution {err:e} away: {modes:?}"
        );
    }
    // The other fifteen working modes (arm stops ignored: θ need not be reachable).
    for index in 1..16u8 {
        let mode = WorkingMode::from_index(index);
        let mut tried = 0;
        while tried < 20 {
            let (pose, _) = sample_pose(&robot, &mut rng);
            let angles: Result<Vec<f64>, _> = (0..4)
                .map(|leg| robot.leg_angle(leg, &pose, mode.0[leg]))
                .collect();
            let Ok(angles) = angles else { continue };
            tried += 1;
            let theta = DVec4::from_slice(&angles);
            let modes = robot.assembly_modes(theta).unwrap();
            let (_, err) = nearest(&modes, &pose);
            assert!(
                err < 1e-9,
                "mode {index}, {pose:?}: nearest solution {err:e} away: {modes:?}"
            );
        }
    }
}

/// Independent Newton–Raphson on eq. (1) with the specification's geometry: f_i = |C_i − B_i|² −
/// M², ∂f_i/∂(x, y, z) = 2(C_i − B_i), ∂f_i/∂α = 2(C_i − B_i)·∂C_i/∂α, 4×4 Gaussian elimination
/// with partial pivoting, steps capped at 0.1 (m or rad). None unless it closes to 1e-12 m.
fn spec_newton(spec: &SpecGeometry, theta: DVec4, start: PlatePose) -> Option<PlatePose> {
    let m = spec.rod_length();
    let mut x = start;
    for _ in 0..50 {
        let errors = spec.closure_errors(theta, &x);
        if errors.iter().all(|e| e.abs() < 1e-12) {
            return Some(x);
        }
        let h = 1e-7;
        let turned = PlatePose::new(x.position, x.alpha_rad + h);
        let mut jac = [[0.0; 5]; 4];
        for (i, row) in jac.iter_mut().enumerate() {
            let s = spec.attachment(i, &x) - spec.elbow(i, theta[i]);
            // ∂C_i/∂α by a central difference of the spec's attachment point.
            let back = PlatePose::new(x.position, x.alpha_rad - h);
            let dc = (spec.attachment(i, &turned) - spec.attachment(i, &back)) / (2.0 * h);
            *row = [
                2.0 * s.x,
                2.0 * s.y,
                2.0 * s.z,
                2.0 * s.dot(dc),
                -(s.length_squared() - m * m),
            ];
        }
        let step = solve4(jac)?;
        let len = step.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let scale = if len > 0.1 { 0.1 / len } else { 1.0 };
        x = PlatePose::new(
            x.position + scale * DVec3::new(step[0], step[1], step[2]),
            x.alpha_rad + scale * step[3],
        );
        if !x.is_finite() || x.position.length() > 10.0 {
            return None;
        }
    }
    None
}

/// Solves a 4×4 system given as an augmented matrix.
fn solve4(mut a: [[f64; 5]; 4]) -> Option<[f64; 4]> {
    for col in 0..4 {
        let pivot = (col..4).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[pivot][col].abs() < 1e-14 {
            return None;
        }
        a.swap(col, pivot);
        let top = a[col];
        for row in a.iter_mut().skip(col + 1) {
            let f = row[col] / top[col];
            for (v, t) in row.iter_mut().zip(top).skip(col) {
                *v -= f * t;
            }
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let tail: f64 = (row + 1..4).map(|k| a[row][k] * x[k]).sum();
        x[row] = (a[row][4] - tail) / a[row][row];
    }
    Some(x)
}

/// Over 150 motor angles from reachable poses, 20 from poses at the top edge of the workspace
/// and 150 arbitrary ones, Newton started from 1 344
/// points spread over x, y ∈ [−0.36, 0.36] m (4 × 4), z ∈ [−0.95, 0.45] m (7) and α over the
/// whole turn (12) finds no solution that `assembly_modes` lacks; and it reaches nearly all of
/// those it lists (all 970 when written), so the search is strong enough for its silence to mean
/// something.
#[test]
fn multi_start_newton_finds_no_solution_the_solver_missed() {
    let robot = robot();
    let spec = SpecGeometry::new(robot.params());
    let mut rng = Rng::new(303);
    let grid = |n: usize, lo: f64, hi: f64| -> Vec<f64> {
        (0..n)
            .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
            .collect()
    };
    let (xs, zs) = (grid(4, -0.36, 0.36), grid(7, -0.95, 0.45));
    let alphas: Vec<f64> = (0..12)
        .map(|i| (-180.0 + 30.0 * i as f64).to_radians())
        .collect();
    let (mut listed, mut confirmed, mut newton_solutions, mut pairs) = (0, 0, 0, 0);
    let mut angles = test_angles(&robot, &mut rng, 150, 150);
    angles.extend(edge_angles(&robot, &mut rng, 20));
    for theta in angles {
        let answer = robot.assembly_modes(theta);
        let mut seen = [false; MAX_ASSEMBLY_MODES];
        for &x in &xs {
            for &y in &xs {
                for &z in &zs {
                    for &alpha in &alphas {
                        let start = PlatePose::new(DVec3::new(x, y, z), alpha);
                        let Some(found) = spec_newton(&spec, theta, start) else {
                            continue;
                        };
                        newton_solutions += 1;
                        let Ok(modes) = &answer else {
                            panic!("θ = {theta}: Newton closed at {found:?}, the solver said {answer:?}");
                        };
                        let (i, err) = nearest(modes, &found);
                        assert!(
                            err < 1e-8,
                            "θ = {theta}: Newton found {found:?}, {err:e} from every listed solution: {modes:?}"
                        );
                        seen[i] = true;
                    }
                }
            }
        }
        if let Ok(modes) = &answer {
            pairs += usize::from(modes.len() == 2);
            listed += modes.len();
            confirmed += seen.iter().filter(|s| **s).count();
        }
    }
    assert!(newton_solutions > 10_000, "{newton_solutions}");
    // Two-solution answers (edge poses, arbitrary angles) are confirmed too, not only fours.
    assert!(pairs > 20, "{pairs}");
    assert!(
        confirmed as f64 >= 0.95 * listed as f64,
        "the multi-start reached only {confirmed} of the {listed} listed solutions"
    );
}

/// At home the four arms are alike and both lateral bars close on circles in the plane y = 0
/// (legs 1 and 2 are mirror images across it), centred at x = ±ρ/√2, z₀ = −L sin θ with radius
/// r = √(M² − (ρ/√2 − w)²), ρ = R + L cos θ. Level joints 2d apart on them need
/// D1x − D2x = ±2d, so cos φ = (±d − ρ/√2)/r and z = z₀ ± r sin φ: four poses at x = y = 0,
/// two with α = 0 and two with α = 180°. h4-model.md: the working pose, its twin across the
/// parallel singularity (α beyond ±90°), two above the motor plane.
#[test]
fn home_angles_give_the_four_solutions_of_the_spec() {
    let robot = robot();
    let g = &robot.params().geometry;
    let home = g.home;
    let theta = robot
        .inverse_kinematics(&home, WorkingMode::ELBOW_OUT)
        .unwrap();
    let t = theta.x;
    let (l, m, d, w) = (
        g.arm_length_m,
        g.rod_length_m,
        g.joint_offset_m,
        g.attachment_offset_m,
    );
    let rho = g.motor_radius_m + l * t.cos();
    let c = rho / std::f64::consts::SQRT_2;
    let z0 = -l * t.sin();
    let r = (m * m - (c - w).powi(2)).sqrt();
    let mut expected: Vec<PlatePose> = [(d, 0.0), (-d, std::f64::consts::PI)]
        .iter()
        .flat_map(|&(gap, alpha)| {
            let s = (1.0 - ((gap - c) / r).powi(2)).sqrt();
            [-1.0, 1.0].map(|sign| PlatePose::new(DVec3::new(0.0, 0.0, z0 + sign * r * s), alpha))
        })
        .collect();
    expected.sort_by(|a, b| a.position.z.total_cmp(&b.position.z));

    let modes = robot.assembly_modes(theta).unwrap();
    assert_eq!(modes.len(), 4, "{modes:?}");
    for (q, want) in modes.iter().zip(&expected) {
        assert!(distance(&q.pose, want) < 1e-9, "{q:?} vs {want:?}");
    }
    let s = modes.as_slice();
    // The working pose is home, lowest of the four.
    assert_eq!(modes.working_index(), Some(0));
    assert!(distance(&s[0].pose, &home) < 1e-12);
    // Its twin: α = 180°, det A of the other sign, below the motor plane, and not near home in
    // z (136 mm higher): h4-model.md's "same x, y, z near the working one" holds only close to
    // the singularity.
    assert!(angle_diff(s[1].pose.alpha_rad, std::f64::consts::PI).abs() < 1e-12);
    assert_eq!(s[1].side, AssemblySide::AcrossParallelSingularity);
    assert!(s[1].det_a * s[0].det_a < 0.0);
    assert!((s[1].pose.position.z - -0.384).abs() < 1e-3);
    // Two above the motor plane.
    assert!(s[2].pose.position.z > 0.0 && s[3].pose.position.z > 0.0);
    assert!(s.iter().all(|q| !q.near_parallel_singularity));
}

/// Towards the parallel singularity the working pose and its twin close in on each other:
/// the solver must keep them apart down to ~1e-7 rad.
#[test]
fn near_the_parallel_singularity_the_twins_are_told_apart() {
    let robot = robot();
    let centre = DVec3::new(0.0, 0.0, -0.5);
    let det = |alpha: f64| {
        let pose = PlatePose::new(centre, alpha);
        let t = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        robot.configuration(t, &pose).a.determinant()
    };
    let (mut lo, mut hi) = (80f64.to_radians(), 100f64.to_radians());
    assert!(det(lo) * det(hi) < 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if det(mid) * det(lo) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let singular = lo;
    assert!((singular.to_degrees() - 91.3).abs() < 0.1, "{singular}");
    for eps_deg in [2.0, 0.5, 0.1, 1e-2, 1e-3, 1e-4, 1e-5] {
        let eps = f64::to_radians(eps_deg);
        let pose = PlatePose::new(centre, singular - eps);
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        let modes = robot.assembly_modes(theta).unwrap();
        assert_eq!(modes.len(), 4, "ε = {eps_deg}°: {modes:?}");
        let (i, err) = nearest(&modes, &pose);
        // The closure pins the pose less tightly as A becomes singular (1e-14 rad / ε seen).
        assert!(err < 2e-13 / eps, "ε = {eps_deg}°: {err:e}");
        let me = modes.as_slice()[i];
        let twin = modes
            .iter()
            .filter(|q| q.det_a * me.det_a < 0.0)
            .min_by(|a, b| distance(&a.pose, &pose).total_cmp(&distance(&b.pose, &pose)))
            .unwrap();
        // The twin lies beyond the singularity by about as much as the pose lies before it.
        let beyond = twin.pose.alpha_rad - singular;
        assert!(
            beyond > 0.5 * eps && beyond < 2.0 * eps,
            "ε = {eps_deg}°: twin {:.7}°",
            twin.pose.alpha_rad.to_degrees()
        );
        if eps_deg >= 2.0 {
            assert!(!twin.near_parallel_singularity);
        }
        if eps_deg <= 0.1 {
            assert!(twin.near_parallel_singularity && me.near_parallel_singularity);
        }
    }
}

#[test]
fn bad_input_is_a_typed_error_never_a_panic() {
    let robot = robot();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            robot.assembly_modes(DVec4::new(0.3, bad, 0.3, 0.3)),
            Err(AssemblyError::NonFinite)
        );
    }
    // Legs 1 and 2 pull lateral bar 1 apart, legs 3 and 4 hold bar 2 far below it.
    let theta = DVec4::from_array([58.0, -53.0, 30.0, -1.0].map(f64::to_radians));
    assert_eq!(robot.assembly_modes(theta), Err(AssemblyError::NoClosure));

    // Rods too short to meet between spread-out arms.
    let mut params = Params::default();
    params.geometry.rod_length_m = 0.25;
    params.geometry.home.position.z = -0.25;
    let short = Robot::new(params).unwrap();
    match short.assembly_modes(DVec4::ZERO) {
        Err(AssemblyError::BarOutOfReach { bar, legs, short_m }) => {
            assert_eq!((bar, legs), (1, [1, 2]));
            // |P2 − P1|/2 − M with P = B ∓ w·y: (0.46 sin 45° − 0.07) − 0.25.
            let want = 0.46 * std::f64::consts::FRAC_1_SQRT_2 - 0.07 - 0.25;
            assert!((short_m - want).abs() < 1e-12, "{short_m}");
        }
        other => panic!("{other:?}"),
    }

    // A central bar of no length leaves α free.
    let mut params = Params::default();
    params.geometry.joint_offset_m = 0.0;
    let point_bar = Robot::new(params).unwrap();
    assert!(matches!(
        point_bar.assembly_modes(DVec4::splat(0.6)),
        Err(AssemblyError::Degenerate { .. })
    ));

    // Huge, tiny and wrapped angles: an answer that closes, or a typed error.
    let spec = SpecGeometry::new(robot.params());
    for a in [1e300, -1e300, f64::MAX, 1e-300, 1e10, 7.0, -7.0] {
        for theta in [DVec4::splat(a), DVec4::new(a, 0.6, -a, 0.2)] {
            match robot.assembly_modes(theta) {
                Ok(modes) => check_answer(&spec, theta, &modes),
                Err(AssemblyError::NoClosure) => {}
                Err(e) => panic!("θ = {theta}: {e}"),
            }
        }
    }
}
