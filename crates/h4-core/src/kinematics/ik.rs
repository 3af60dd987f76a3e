//! Inverse kinematics, paper eq. (2), with a working mode per leg.

use glam::{DVec3, DVec4};

use super::configuration::ArmPoints;
use super::Robot;
use crate::pose::PlatePose;

/// Which root of eq. (2) a leg uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Branch {
    /// The "−" root: the elbow points outward (the working mode; 36.3° at home).
    #[default]
    ElbowOut,
    /// The "+" root: the arm folds inward.
    ElbowIn,
}

/// One branch per leg: 2⁴ = 16 working modes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WorkingMode(pub [Branch; 4]);

impl WorkingMode {
    /// All legs elbow-out.
    pub const ELBOW_OUT: Self = Self([Branch::ElbowOut; 4]);

    /// Mode number 0..16: bit i set means leg i+1 is elbow-in.
    pub fn index(&self) -> u8 {
        self.0
            .iter()
            .enumerate()
            .map(|(i, b)| u8::from(*b == Branch::ElbowIn) << i)
            .sum()
    }

    /// The mode with the given number (only the low 4 bits are used).
    pub fn from_index(index: u8) -> Self {
        Self(std::array::from_fn(|i| {
            if index >> i & 1 == 1 {
                Branch::ElbowIn
            } else {
                Branch::ElbowOut
            }
        }))
    }
}

/// Why a pose has no inverse kinematic solution.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum IkError {
    #[error("the pose is not a finite number")]
    NonFinite,
    /// |α| beyond one turn: a pose is given with α in [−360°, 360°].
    #[error("α = {:.1e}° is beyond one turn (±360°)", .alpha_rad.to_degrees())]
    AlphaBeyondOneTurn { alpha_rad: f64 },
    /// Eq. (2) has a negative discriminant: the rod cannot span from the arm circle to C_i.
    #[error("leg {leg} cannot reach: the plate is {} {}", fmt_length(*.excess_m), if *.too_far { "too far" } else { "too close" })]
    Unreachable {
        /// Leg number 1..=4.
        leg: usize,
        /// How far C_i lies outside the reachable shell (m, > 0).
        excess_m: f64,
        /// True when C_i is beyond reach, false when it is too close to the motor.
        too_far: bool,
    },
    /// The solution violates the arm's mechanical stops.
    #[error("leg {leg} would need {:.1}°, outside the arm stops [{:.0}°, {:.0}°]", .angle_rad.to_degrees(), .min_rad.to_degrees(), .max_rad.to_degrees())]
    OutOfRange {
        leg: usize,
        angle_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
}

impl Robot {
    /// Arm angle of one leg for a pose, eq. (2), ignoring the arm stops.
    pub fn leg_angle(&self, leg: usize, pose: &PlatePose, branch: Branch) -> Result<f64, IkError> {
        if !pose.is_finite() {
            return Err(IkError::NonFinite);
        }
        self.leg_half_angle(leg, self.attachments(pose)[leg], branch)
            .map(|half| half.angle())
    }

    /// Eq. (2) for leg `leg` reaching the attachment point C_i (in Σb).
    fn leg_half_angle(
        &self,
        leg: usize,
        attachment: DVec3,
        branch: Branch,
    ) -> Result<HalfAngle, IkError> {
        let p = self.in_motor_frame(leg, attachment);
        let (lambda, rho, mu) = (p.x, p.y, p.z);
        let g = &self.params().geometry;
        let (l, m) = (g.arm_length_m, g.rod_length_m);
        let w = (l * l - m * m + lambda * lambda + rho * rho + mu * mu) / (2.0 * l);
        let discriminant = mu * mu + lambda * lambda - w * w;
        // NaN too: overflow gives it for poses kilometres away.
        if discriminant.is_nan() || discriminant < 0.0 {
            // Distance from C_i to the circle swept by B_i, nearest and farthest.
            let q = lambda.hypot(mu);
            let near = (q - l).hypot(rho);
            let far = (q + l).hypot(rho);
            let (excess_m, too_far) = if near > m || !near.is_finite() {
                (near - m, true)
            } else {
                ((m - far).max(0.0), false)
            };
            return Err(IkError::Unreachable {
                leg: leg + 1,
                excess_m,
                too_far,
            });
        }
        let root = discriminant.sqrt();
        let numerator = match branch {
            Branch::ElbowOut => -mu - root,
            Branch::ElbowIn => -mu + root,
        };
        Ok(HalfAngle {
            numerator,
            denominator: lambda + w,
        })
    }

    /// Motor angles for a pose in a working mode, eq. (2), checked against the arm stops.
    pub fn inverse_kinematics(
        &self,
        pose: &PlatePose,
        mode: WorkingMode,
    ) -> Result<DVec4, IkError> {
        let theta = self.inverse_kinematics_ignoring_stops(pose, mode)?;
        self.check_stops(theta).map(|()| theta)
    }

    /// [`Robot::inverse_kinematics`] with the arm points at the angles found and the joint
    /// offsets r_k(α) of `pose`: what a configuration at `pose` needs, without evaluating sin θ
    /// and cos θ again.
    pub(crate) fn inverse_arm_points(
        &self,
        pose: &PlatePose,
        mode: WorkingMode,
    ) -> Result<(ArmPoints, [DVec3; 2]), IkError> {
        check_pose(pose)?;
        let offsets = self.joint_offsets(pose.alpha_rad);
        let attachments: [DVec3; 4] = std::array::from_fn(|i| self.attachment(i, pose, &offsets));
        let mut theta = [0.0; 4];
        let mut sin_cos = [(0.0, 1.0); 4];
        for leg in 0..4 {
            let half = self.leg_half_angle(leg, attachments[leg], mode.0[leg])?;
            theta[leg] = half.angle();
            sin_cos[leg] = half.sin_cos();
        }
        let theta = DVec4::from_array(theta);
        self.check_stops(theta)?;
        Ok((self.arm_points_from(theta, sin_cos), offsets))
    }

    /// Eq. (2) for all four legs in a working mode, wherever the arms end up: with the default
    /// stops (−40° to 90°) only the all-out mode stays inside them, so this is how the other
    /// 15 modes can be shown at all.
    pub fn inverse_kinematics_ignoring_stops(
        &self,
        pose: &PlatePose,
        mode: WorkingMode,
    ) -> Result<DVec4, IkError> {
        check_pose(pose)?;
        let attachments = self.attachments(pose);
        let mut theta = [0.0; 4];
        for (leg, angle) in theta.iter_mut().enumerate() {
            *angle = self
                .leg_half_angle(leg, attachments[leg], mode.0[leg])?
                .angle();
        }
        Ok(DVec4::from_array(theta))
    }

    /// The first arm outside its stops, as an error.
    fn check_stops(&self, theta: DVec4) -> Result<(), IkError> {
        let limits = &self.params().limits;
        match (0..4).find(|&leg| !(limits.arm_min_rad..=limits.arm_max_rad).contains(&theta[leg])) {
            Some(leg) => Err(IkError::OutOfRange {
                leg: leg + 1,
                angle_rad: theta[leg],
                min_rad: limits.arm_min_rad,
                max_rad: limits.arm_max_rad,
            }),
            None => Ok(()),
        }
    }
}

/// A pose IK can work on: finite, α within one turn.
fn check_pose(pose: &PlatePose) -> Result<(), IkError> {
    if !pose.is_finite() {
        return Err(IkError::NonFinite);
    }
    if pose.alpha_rad.abs() > std::f64::consts::TAU {
        return Err(IkError::AlphaBeyondOneTurn {
            alpha_rad: pose.alpha_rad,
        });
    }
    Ok(())
}

/// A root of eq. (2) as tan(θ/2) = numerator / denominator.
struct HalfAngle {
    numerator: f64,
    denominator: f64,
}

impl HalfAngle {
    /// θ = 2·atan2(numerator, denominator) in (−π, π] (atan2 keeps the half-angle right when
    /// the denominator λ + W ≤ 0).
    fn angle(&self) -> f64 {
        wrap_angle(2.0 * self.numerator.atan2(self.denominator))
    }

    /// (sin θ, cos θ) from the half-angle: (2nd, d² − n²) / (n² + d²).
    fn sin_cos(&self) -> (f64, f64) {
        let (n, d) = (self.numerator, self.denominator);
        let r2 = n * n + d * d;
        if r2 > 0.0 && r2.is_finite() {
            (2.0 * n * d / r2, (d * d - n * n) / r2)
        } else {
            self.angle().sin_cos()
        }
    }
}

/// A length for a message: mm with one decimal up to 10 m, then metres in scientific notation.
fn fmt_length(m: f64) -> String {
    if m.abs() < 10.0 {
        format!("{:.1} mm", m * 1e3)
    } else {
        format!("{m:.1e} m")
    }
}

/// Wraps an angle into (−π, π] (returned as it is when already there: no remainder to take).
pub(crate) fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        return a;
    }
    let w = a.rem_euclid(TAU);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn home_pose_gives_36_3_degrees_on_every_leg() {
        let robot = Robot::new(Params::default()).unwrap();
        let theta = robot
            .inverse_kinematics(&PlatePose::default(), WorkingMode::ELBOW_OUT)
            .unwrap();
        for a in theta.to_array() {
            assert!((a.to_degrees() - 36.3).abs() < 0.05, "{}", a.to_degrees());
        }
    }

    #[test]
    fn alpha_beyond_one_turn_is_refused() {
        let robot = Robot::new(Params::default()).unwrap();
        let pose = PlatePose::new(DVec3::new(0.0, 0.0, -0.5), 1e300);
        let r = robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT);
        assert!(
            matches!(r, Err(IkError::AlphaBeyondOneTurn { .. })),
            "{r:?}"
        );
    }

    #[test]
    fn huge_poses_are_unreachable_not_nan() {
        let robot = Robot::new(Params::default()).unwrap();
        for x in [1e300, -1e200, 1e154, 3e5] {
            let pose = PlatePose::new(DVec3::new(x, 0.0, -0.5), 0.0);
            let r = robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT);
            assert!(
                matches!(r, Err(IkError::Unreachable { too_far: true, .. })),
                "x = {x}: {r:?}"
            );
        }
    }

    #[test]
    fn far_pose_is_unreachable_with_leg_and_margin() {
        let robot = Robot::new(Params::default()).unwrap();
        let pose = PlatePose::new(DVec3::new(0.0, 0.0, -1.2), 0.0);
        match robot.inverse_kinematics(&pose, WorkingMode::ELBOW_OUT) {
            Err(IkError::Unreachable {
                leg,
                excess_m,
                too_far,
            }) => {
                assert_eq!(leg, 1);
                assert!(too_far);
                assert!(excess_m > 0.3 && excess_m < 0.6, "{excess_m}");
            }
            other => panic!("expected unreachable, got {other:?}"),
        }
    }

    #[test]
    fn elbow_in_mode_folds_past_the_stops_at_home() {
        let robot = Robot::new(Params::default()).unwrap();
        let mode = WorkingMode::from_index(0b0001);
        assert_eq!(mode.index(), 1);
        let err = robot.inverse_kinematics(&PlatePose::default(), mode);
        assert!(
            matches!(err, Err(IkError::OutOfRange { leg: 1, .. })),
            "{err:?}"
        );
        let a = robot
            .leg_angle(0, &PlatePose::default(), Branch::ElbowIn)
            .unwrap();
        assert!(a.to_degrees() > 150.0);
    }
}
