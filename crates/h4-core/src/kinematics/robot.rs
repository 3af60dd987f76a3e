//! The H4's fixed geometry: motor frames Σai and plate attachment offsets (h4-model.md, Frames).

use glam::{DVec3, DVec4};

use crate::params::{Params, ParamsError};
use crate::pose::PlatePose;

/// One leg: motor frame Σai and where its rods attach to the traveling plate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leg {
    /// Motor position A_i in Σb.
    pub motor_in_base: DVec3,
    /// x_ai: radial, outward.
    pub radial_axis: DVec3,
    /// y_ai: the motor axis (horizontal, tangential).
    pub motor_axis: DVec3,
    /// Which revolute joint the leg's lateral bar hangs on: 0 for D1, 1 for D2.
    pub joint: usize,
    /// C_i − D_k in Σb (the lateral bars only translate).
    pub attachment_from_joint: DVec3,
}

/// A validated H4 model. Cheap to clone.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    params: Params,
    legs: [Leg; 4],
}

/// Every point needed to draw the robot in one configuration, in Σb (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotPoints {
    /// Motor centres A_i.
    pub motors: [DVec3; 4],
    /// Motor axes y_ai (unit).
    pub motor_axes: [DVec3; 4],
    /// Elbows B_i (arm tips).
    pub elbows: [DVec3; 4],
    /// Rod attachments C_i on the lateral bars.
    pub attachments: [DVec3; 4],
    /// Revolute joints D1, D2 on the central bar.
    pub joints: [DVec3; 2],
    /// Centre O_t of the central bar.
    pub plate_centre: DVec3,
    /// Tool rotation θ_tool = k·α (rad).
    pub tool_angle_rad: f64,
}

/// The joint D_k each leg hangs on: legs 1 and 2 on D1, legs 3 and 4 on D2 (h4-model.md). A
/// constant, so the per-stage dynamics index with it at no cost.
pub(crate) const LEG_JOINT: [usize; 4] = [0, 0, 1, 1];

/// Motor azimuths φi = −45°, +45°, +135°, +225°.
const AZIMUTHS_DEG: [f64; 4] = [-45.0, 45.0, 135.0, 225.0];

impl Robot {
    /// Builds the model after validating the parameters.
    pub fn new(params: Params) -> Result<Self, ParamsError> {
        let robot = Self::new_unchecked(params);
        robot.params.validate_with(&robot)?;
        Ok(robot)
    }

    /// Builds the model without validation (used by validation itself).
    pub(crate) fn new_unchecked(params: Params) -> Self {
        let g = &params.geometry;
        let w = g.attachment_offset_m;
        // C1 = D1 − w·y, C2 = D1 + w·y, C3 = D2 + w·y, C4 = D2 − w·y.
        let offsets = [-w, w, w, -w];
        let legs = std::array::from_fn(|i| {
            let (s, c) = AZIMUTHS_DEG[i].to_radians().sin_cos();
            let radial_axis = DVec3::new(c, s, 0.0);
            Leg {
                motor_in_base: g.motor_radius_m * radial_axis,
                radial_axis,
                motor_axis: DVec3::new(-s, c, 0.0),
                joint: LEG_JOINT[i],
                attachment_from_joint: DVec3::new(0.0, offsets[i], 0.0),
            }
        });
        Self { params, legs }
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn legs(&self) -> &[Leg; 4] {
        &self.legs
    }

    /// D_k − O_t = ±d·u(α).
    pub fn joint_offsets(&self, alpha_rad: f64) -> [DVec3; 2] {
        let (s, c) = alpha_rad.sin_cos();
        let r = self.params.geometry.joint_offset_m * DVec3::new(c, s, 0.0);
        [r, -r]
    }

    /// Revolute joints D1, D2 in Σb.
    pub fn joints(&self, pose: &PlatePose) -> [DVec3; 2] {
        self.joint_offsets(pose.alpha_rad)
            .map(|r| pose.position + r)
    }

    /// Rod attachments C_i in Σb.
    pub fn attachments(&self, pose: &PlatePose) -> [DVec3; 4] {
        let offsets = self.joint_offsets(pose.alpha_rad);
        std::array::from_fn(|i| self.attachment(i, pose, &offsets))
    }

    /// C_i = O_t + r_k + (C_i − D_k) for leg `leg`, from the joint offsets r_k(α) of `pose`.
    pub(crate) fn attachment(&self, leg: usize, pose: &PlatePose, offsets: &[DVec3; 2]) -> DVec3 {
        let l = &self.legs[leg];
        pose.position + offsets[LEG_JOINT[leg]] + l.attachment_from_joint
    }

    /// Elbow B_i in Σb: A_i + L cos θ x_ai − L sin θ z_b (paper, §3.2).
    pub fn elbow(&self, leg: usize, theta_rad: f64) -> DVec3 {
        self.legs[leg].motor_in_base + self.arm_vector(leg, theta_rad)
    }

    /// B_i − A_i = L(cos θ x_ai − sin θ z_b).
    pub(crate) fn arm_vector(&self, leg: usize, theta_rad: f64) -> DVec3 {
        self.arm_vector_from(leg, theta_rad.sin_cos())
    }

    /// [`Robot::arm_vector`] from (sin θ, cos θ).
    pub(crate) fn arm_vector_from(&self, leg: usize, (s, c): (f64, f64)) -> DVec3 {
        self.params.geometry.arm_length_m
            * (c * self.legs[leg].radial_axis - DVec3::new(0.0, 0.0, s))
    }

    pub fn elbows(&self, theta: DVec4) -> [DVec3; 4] {
        std::array::from_fn(|i| self.elbow(i, theta[i]))
    }

    /// All points for drawing.
    pub fn points(&self, theta: DVec4, pose: &PlatePose) -> RobotPoints {
        RobotPoints {
            motors: self.legs.map(|l| l.motor_in_base),
            motor_axes: self.legs.map(|l| l.motor_axis),
            elbows: self.elbows(theta),
            attachments: self.attachments(pose),
            joints: self.joints(pose),
            plate_centre: pose.position,
            tool_angle_rad: self.params.geometry.tool_ratio * pose.alpha_rad,
        }
    }

    /// Point expressed in motor frame Σai: (λ, ρ, μ).
    pub fn in_motor_frame(&self, leg: usize, point_in_base: DVec3) -> DVec3 {
        let leg = &self.legs[leg];
        let v = point_in_base - leg.motor_in_base;
        DVec3::new(v.dot(leg.radial_axis), v.dot(leg.motor_axis), v.z)
    }
}
