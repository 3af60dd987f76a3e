//! The robot's characteristic points, as the kinematics hands them to the renderer.

use glam::DVec3;

/// Points of one configuration of the H4, base frame, metres (paper and `h4-model.md` naming).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotPoints {
    /// Motor points A_i, on the motor axes.
    pub motors: [DVec3; 4],
    /// Elbows B_i, the arm ends.
    pub elbows: [DVec3; 4],
    /// Plate attachment points C_i of the rod pairs.
    pub plate: [DVec3; 4],
    /// Revolute joints D_1, D_2 of the central bar.
    pub joints: [DVec3; 2],
    /// Centre O_t of the central bar.
    pub center: DVec3,
    /// Rotation α of the central bar about z.
    pub alpha_rad: f64,
    /// Tool rotation θ_tool = k·α.
    pub tool_rad: f64,
}

/// Geometry used only to draw the stand-in pose before the core crate provides kinematics.
mod stand_in {
    pub const MOTOR_RADIUS_M: f64 = 0.20;
    pub const MOTOR_AZIMUTHS_DEG: [f64; 4] = [-45.0, 45.0, 135.0, 225.0];
    pub const ARM_M: f64 = 0.26;
    pub const JOINT_OFFSET_M: f64 = 0.07;
    pub const LATERAL_OFFSET_M: f64 = 0.07;
}

impl RobotPoints {
    /// The home pose X = (0, 0, −0.52 m, 0) with every arm at θ = 36.3°, from `h4-model.md`.
    /// A hard-coded stand-in until the core's kinematics is wired in.
    pub fn stand_in_home() -> Self {
        use stand_in::*;
        let theta = 36.3_f64.to_radians();
        let center = DVec3::new(0.0, 0.0, -0.52);
        let alpha_rad = 0.0_f64;
        let u = DVec3::new(alpha_rad.cos(), alpha_rad.sin(), 0.0);
        let d1 = center + JOINT_OFFSET_M * u;
        let d2 = center - JOINT_OFFSET_M * u;
        let w = DVec3::new(0.0, LATERAL_OFFSET_M, 0.0);
        let plate = [d1 - w, d1 + w, d2 + w, d2 - w];
        let mut motors = [DVec3::ZERO; 4];
        let mut elbows = [DVec3::ZERO; 4];
        for (i, az) in MOTOR_AZIMUTHS_DEG.iter().enumerate() {
            let (s, c) = az.to_radians().sin_cos();
            let radial = DVec3::new(c, s, 0.0);
            motors[i] = MOTOR_RADIUS_M * radial;
            elbows[i] = motors[i] + ARM_M * (theta.cos() * radial - theta.sin() * DVec3::Z);
        }
        Self {
            motors,
            elbows,
            plate,
            joints: [d1, d2],
            center,
            alpha_rad,
            tool_rad: alpha_rad,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stand_in_rods_have_the_paper_length() {
        let p = RobotPoints::stand_in_home();
        for i in 0..4 {
            let rod = p.plate[i].distance(p.elbows[i]);
            assert!((rod - 0.48).abs() < 2e-3, "rod {i} is {rod} m");
        }
    }
}
