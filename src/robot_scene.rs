//! Builds the 3D scene of the H4 (and its surroundings) from the robot's points.

use egui::Color32;
use glam::{DVec3, Quat, Vec3};

use crate::view3d::Scene;
use h4_core::RobotPoints;

/// Height of the drawn floor grid (below the tool tip at the home pose).
pub const FLOOR_Z_M: f32 = -0.66;

mod palette {
    use egui::Color32;
    pub const FRAME: Color32 = Color32::from_rgb(92, 98, 108);
    pub const MOTOR: Color32 = Color32::from_rgb(34, 37, 44);
    pub const MOTOR_CAP: Color32 = Color32::from_rgb(150, 155, 165);
    pub const ARM: Color32 = Color32::from_rgb(232, 140, 40);
    pub const ROD: Color32 = Color32::from_rgb(205, 210, 218);
    pub const BALL: Color32 = Color32::from_rgb(210, 175, 80);
    pub const LATERAL: Color32 = Color32::from_rgb(40, 150, 160);
    pub const CENTRAL: Color32 = Color32::from_rgb(60, 110, 210);
    pub const REVOLUTE: Color32 = Color32::from_rgb(200, 60, 60);
    pub const TOOL: Color32 = Color32::from_rgb(225, 225, 230);
    pub const TOOL_MARK: Color32 = Color32::from_rgb(230, 50, 50);
    pub const SHADOW: Color32 = Color32::from_rgb(24, 26, 30);
    pub const GRID: Color32 = Color32::from_rgba_premultiplied(70, 76, 86, 255);
    pub const GRID_MAJOR: Color32 = Color32::from_rgba_premultiplied(100, 108, 120, 255);
}

/// Green far from a singularity, amber nearer, red close (margin 1 best, 0 singular).
pub fn margin_colour(margin: f64) -> Color32 {
    if margin < 0.15 {
        Color32::from_rgb(235, 80, 70)
    } else if margin < 0.35 {
        Color32::from_rgb(230, 180, 60)
    } else {
        Color32::from_rgb(90, 190, 110)
    }
}

fn f(p: DVec3) -> Vec3 {
    p.as_vec3()
}

/// Floor grid (5 cm squares, every 50 cm brighter) and base-frame axes in a floor corner.
pub fn add_floor(scene: &mut Scene) {
    let half = GRID_HALF_M;
    let step = GRID_STEP_M;
    let n = (2.0 * half / step).round() as i32;
    for k in 0..=n {
        let t = -half + k as f32 * step;
        let color = if k % 10 == 0 {
            palette::GRID_MAJOR
        } else {
            palette::GRID
        };
        scene.segment(
            Vec3::new(t, -half, FLOOR_Z_M),
            Vec3::new(t, half, FLOOR_Z_M),
            color,
        );
        scene.segment(
            Vec3::new(-half, t, FLOOR_Z_M),
            Vec3::new(half, t, FLOOR_Z_M),
            color,
        );
    }
}

/// Half the floor grid's side and its spacing (m); every tenth line is brighter.
pub const GRID_HALF_M: f32 = 0.5;
pub const GRID_STEP_M: f32 = 0.05;
/// The base frame's axes: direction, letter, colour (drawn in the view's corner).
pub fn axes() -> [(Vec3, &'static str, Color32); 3] {
    [
        (Vec3::X, "x", Color32::from_rgb(220, 60, 60)),
        (Vec3::Y, "y", Color32::from_rgb(70, 190, 80)),
        (Vec3::Z, "z", Color32::from_rgb(70, 120, 230)),
    ]
}

/// The robot: frame, motors, arms, parallelogram rods, ball joints, traveling plate and tool.
/// `rod_spacing_m`: the distance between the two rods of each parallelogram
/// (`geometry.rod_spacing_m`); the model's single rod runs midway between them.
/// Colours that show how close the robot is to a singularity: each leg's rods by its serial
/// margin, the central bar by the parallel margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityTint {
    pub legs: [Color32; 4],
    pub plate: Color32,
}

impl SingularityTint {
    pub fn of(measures: &h4_core::SingularityMeasures) -> Self {
        Self {
            legs: measures.serial_margin.map(margin_colour),
            plate: margin_colour(measures.parallel_margin()),
        }
    }
}

pub fn add_robot(
    scene: &mut Scene,
    p: &RobotPoints,
    rod_spacing_m: f64,
    tint: Option<&SingularityTint>,
) {
    // Frame the motors hang from.
    scene.cuboid(
        Vec3::new(0.0, 0.0, 0.075),
        Vec3::new(0.25, 0.25, 0.008),
        Quat::from_rotation_z(core::f32::consts::FRAC_PI_4),
        palette::FRAME,
    );
    let half_rod = 0.5 * rod_spacing_m as f32;
    for i in 0..4 {
        let a = f(p.motors[i]);
        let b = f(p.elbows[i]);
        let c = f(p.attachments[i]);
        let y = f(p.motor_axes[i]);
        // Motor body beside the arm, on its axis, and a bracket up to the frame.
        scene.cylinder(a + 0.03 * y, a + 0.12 * y, 0.042, palette::MOTOR);
        scene.cylinder(a + 0.12 * y, a + 0.125 * y, 0.03, palette::MOTOR_CAP);
        scene.cuboid(
            a + 0.075 * y + Vec3::new(0.0, 0.0, 0.045),
            Vec3::new(0.02, 0.035, 0.03),
            Quat::from_rotation_z(y.y.atan2(y.x) - core::f32::consts::FRAC_PI_2),
            palette::FRAME,
        );
        scene.cylinder(a - 0.022 * y, a + 0.03 * y, 0.024, palette::MOTOR_CAP);
        // Arm and elbow bar.
        scene.capsule(a, b, 0.012, palette::ARM);
        scene.cylinder(b - half_rod * y, b + half_rod * y, 0.008, palette::ARM);
        scene.cylinder(c - half_rod * y, c + half_rod * y, 0.007, palette::LATERAL);
        // Parallelogram: two rods with ball joints at both ends.
        for side in [-1.0, 1.0] {
            let off = side * half_rod * y;
            let rod = tint.map_or(palette::ROD, |t| t.legs[i]);
            scene.cylinder(b + off, c + off, 0.0055, rod);
            scene.sphere(b + off, 0.011, palette::BALL);
            scene.sphere(c + off, 0.011, palette::BALL);
        }
    }
    // Lateral bars: C1–C2 through D1 and C3–C4 through D2.
    scene.capsule(
        f(p.attachments[0]),
        f(p.attachments[1]),
        0.011,
        palette::LATERAL,
    );
    scene.capsule(
        f(p.attachments[2]),
        f(p.attachments[3]),
        0.011,
        palette::LATERAL,
    );
    // Revolute joints (vertical axes) and the central bar.
    let up = Vec3::new(0.0, 0.0, 0.022);
    for d in p.joints.map(f) {
        scene.cylinder(d - up, d + up, 0.016, palette::REVOLUTE);
    }
    let o = f(p.plate_centre);
    let bar = f(p.joints[0] - p.joints[1]);
    let alpha = bar.y.atan2(bar.x);
    scene.cuboid(
        o - Vec3::new(0.0, 0.0, 0.014),
        Vec3::new(0.095, 0.02, 0.008),
        Quat::from_rotation_z(alpha),
        tint.map_or(palette::CENTRAL, |t| t.plate),
    );
    // Tool: shaft down from the central bar, a disc, and a pointer showing its rotation.
    let tool = p.tool_angle_rad as f32;
    let tip = o - Vec3::new(0.0, 0.0, 0.085);
    scene.cylinder(o - Vec3::new(0.0, 0.0, 0.02), tip, 0.009, palette::TOOL);
    let disc = o - Vec3::new(0.0, 0.0, 0.05);
    scene.cylinder(disc - Vec3::new(0.0, 0.0, 0.004), disc, 0.03, palette::TOOL);
    let pointer = Vec3::new(tool.cos(), tool.sin(), 0.0);
    scene.cuboid(
        disc + 0.03 * pointer - Vec3::new(0.0, 0.0, 0.002),
        Vec3::new(0.03, 0.006, 0.004),
        Quat::from_rotation_z(tool),
        palette::TOOL_MARK,
    );
    scene.sphere(tip, 0.011, palette::TOOL_MARK);
    // A flat "shadow" on the floor under the tool as a depth cue.
    let shadow = Vec3::new(o.x, o.y, FLOOR_Z_M);
    scene.cylinder(
        shadow,
        shadow + Vec3::new(0.0, 0.0, 0.0015),
        0.05,
        palette::SHADOW,
    );
}

/// Another assembly mode of the same motor angles: rods and plate as thin lines.
pub fn add_ghost(scene: &mut Scene, p: &RobotPoints, color: Color32) {
    for i in 0..4 {
        scene.segment(f(p.elbows[i]), f(p.attachments[i]), color);
    }
    scene.segment(f(p.attachments[0]), f(p.attachments[1]), color);
    scene.segment(f(p.attachments[2]), f(p.attachments[3]), color);
    scene.segment(f(p.joints[0]), f(p.joints[1]), color);
}

/// An ellipsoid as its three principal ellipses, semi-axes `scale`·length along each direction.
pub fn add_ellipsoid(
    scene: &mut Scene,
    centre: DVec3,
    axes: &[h4_core::Semiaxis; 3],
    scale: f64,
    color: Color32,
) {
    const SEGMENTS: usize = 48;
    let axis = |k: usize| axes[k].direction * axes[k].length * scale;
    for (a, b) in [(0, 1), (1, 2), (2, 0)] {
        let (u, v) = (axis(a), axis(b));
        let points = (0..=SEGMENTS).map(|k| {
            let t = std::f64::consts::TAU * k as f64 / SEGMENTS as f64;
            centre + u * t.cos() + v * t.sin()
        });
        add_path(scene, points, color);
    }
}

/// Separate segments in one colour (e.g. the outline of a workspace slice).
pub fn add_segments(scene: &mut Scene, segments: &[(DVec3, DVec3)], color: Color32) {
    for (a, b) in segments {
        scene.segment(f(*a), f(*b), color);
    }
}

/// Size of the target marker and its height handle (m).
pub const TARGET_RADIUS_M: f32 = 0.018;
pub const HEIGHT_HANDLE_OFFSET_M: f32 = 0.07;
pub const HEIGHT_HANDLE_RADIUS_M: f32 = 0.012;

/// The target: a sphere with a direction pointer for α, a height handle above it and a drop
/// line to the floor. Red when unreachable; brighter while hovered or dragged.
pub fn add_target(
    scene: &mut Scene,
    position: DVec3,
    alpha_rad: f64,
    reachable: bool,
    highlight: bool,
) {
    let c = f(position);
    if !c.is_finite() {
        return;
    }
    let base = if reachable {
        Color32::from_rgb(60, 200, 110)
    } else {
        Color32::from_rgb(235, 55, 55)
    };
    let color = if highlight {
        base.gamma_multiply(1.3)
    } else {
        base
    };
    scene.sphere(c, TARGET_RADIUS_M, color);
    let a = alpha_rad as f32;
    let dir = Vec3::new(a.cos(), a.sin(), 0.0);
    scene.cylinder(c, c + 0.05 * dir, 0.004, color);
    let handle = c + Vec3::new(0.0, 0.0, HEIGHT_HANDLE_OFFSET_M);
    scene.cylinder(c, handle, 0.003, color);
    scene.sphere(
        handle,
        HEIGHT_HANDLE_RADIUS_M,
        Color32::from_rgb(240, 200, 60),
    );
    scene.segment(c, Vec3::new(c.x, c.y, FLOOR_Z_M), color.gamma_multiply(0.6));
}

/// A path through base-frame points (e.g. the Adept cycle or the plate's trail).
pub fn add_path(scene: &mut Scene, points: impl IntoIterator<Item = DVec3>, color: Color32) {
    let pts: Vec<Vec3> = points
        .into_iter()
        .map(f)
        .filter(|p| p.is_finite())
        .collect();
    scene.line_strip(pts, color);
}
