//! One configuration (θ, X) and its velocity model A·Ẋ = B·θ̇ (h4-model.md, Velocity model).

use glam::{DMat4, DVec3, DVec4};

use super::robot::LEG_JOINT;
use super::Robot;
use crate::linalg;
use crate::pose::PlatePose;

/// Below this Hadamard ratio |det A|/Π‖row‖, A is treated as singular.
const PARALLEL_SINGULAR_RATIO: f64 = 1e-9;
/// Below this |B_ii|/(L·M), leg i is treated as serially singular.
const SERIAL_SINGULAR_RATIO: f64 = 1e-9;
/// A desired pose must keep the Hadamard ratio of A above this (cond(A) ≲ 2000 at the centre;
/// 24 at home, 2500 at α = 90°).
const NEAR_PARALLEL_RATIO: f64 = 1e-3;
/// A desired pose must keep every serial margin |B_ii|/(|∂B_i/∂θ_i|·|s_i|) above this.
const NEAR_SERIAL_MARGIN: f64 = 0.02;

/// Why the velocity model cannot be inverted at a configuration.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum SingularityError {
    #[error(
        "too close to the parallel singularity (|det A| ratio {ratio:.1e}; it lies near α = ±90°)"
    )]
    Parallel { ratio: f64 },
    #[error("too close to a serial singularity on leg {leg}: arm and rod are aligned (workspace boundary)")]
    Serial { leg: usize },
}

/// Geometry and velocity model at one (θ, X); build with [`Robot::configuration`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Configuration {
    pub theta: DVec4,
    pub pose: PlatePose,
    /// Elbows B_i.
    pub elbows: [DVec3; 4],
    /// ∂B_i/∂θ_i = y_ai × (B_i − A_i).
    pub elbow_tangents: [DVec3; 4],
    /// Arm vectors B_i − A_i (so ∂²B_i/∂θ_i² = −(B_i − A_i)).
    pub arms: [DVec3; 4],
    /// Rod vectors s_i = C_i − B_i.
    pub rods: [DVec3; 4],
    /// r_k = D_k − O_t.
    pub joint_offsets: [DVec3; 2],
    /// Row i = [s_iᵀ, s_iᵀ(z_b × r_k)].
    pub a: DMat4,
    /// Diagonal of B: B_ii = s_iᵀ ∂B_i/∂θ_i.
    pub b: DVec4,
    /// A⁻¹; meaningful only when `parallel_ratio` is above [`PARALLEL_SINGULAR_RATIO`].
    a_inverse: DMat4,
    parallel_ratio: f64,
    arm_length_m: f64,
    rod_length_m: f64,
}

/// The arm side of a configuration, which depends on θ alone (eq. 1's B_i).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArmPoints {
    pub theta: DVec4,
    /// B_i.
    pub elbows: [DVec3; 4],
    /// ∂B_i/∂θ_i.
    pub tangents: [DVec3; 4],
    /// B_i − A_i.
    pub arms: [DVec3; 4],
}

/// Largest change of a motor angle (rad) for which [`ArmPoints::turned`] applies; its series
/// for sin and cos are then exact to about 1e-20.
const TURN_SERIES_MAX_RAD: f64 = 0.05;

impl ArmPoints {
    /// The arm points of a configuration.
    pub fn of(configuration: &Configuration) -> Self {
        Self {
            theta: configuration.theta,
            elbows: configuration.elbows,
            tangents: configuration.elbow_tangents,
            arms: configuration.arms,
        }
    }

    /// The arm points at θ, turned from these by δ = θ − θ_here: the arm rotates about its
    /// motor axis, so (B − A)(θ + δ) = cos δ·(B − A) + sin δ·∂B/∂θ and ∂B/∂θ turns likewise.
    /// None when some |δ| exceeds [`TURN_SERIES_MAX_RAD`].
    pub fn turned(&self, robot: &Robot, theta: DVec4) -> Option<Self> {
        let delta = theta - self.theta;
        if delta.abs().max_element() > TURN_SERIES_MAX_RAD {
            return None;
        }
        let legs = robot.legs();
        let turns = delta.to_array().map(small_sin_cos);
        let arms: [DVec3; 4] =
            std::array::from_fn(|i| turns[i].1 * self.arms[i] + turns[i].0 * self.tangents[i]);
        Some(Self {
            theta,
            elbows: std::array::from_fn(|i| legs[i].motor_in_base + arms[i]),
            tangents: std::array::from_fn(|i| {
                turns[i].1 * self.tangents[i] - turns[i].0 * self.arms[i]
            }),
            arms,
        })
    }
}

/// Joint offsets r_k(α + δ), turned from r_k(α) about z_b by δ; None when |δ| exceeds
/// [`TURN_SERIES_MAX_RAD`].
fn turned_offsets(offsets: &[DVec3; 2], delta: f64) -> Option<[DVec3; 2]> {
    if delta.abs() > TURN_SERIES_MAX_RAD {
        return None;
    }
    let (s, c) = small_sin_cos(delta);
    Some(offsets.map(|r| DVec3::new(c * r.x - s * r.y, s * r.x + c * r.y, r.z)))
}

/// sin δ and cos δ by their Taylor series to δ⁹ and δ⁸ (|δ| ≤ 0.05: truncation below 3e-20).
fn small_sin_cos(d: f64) -> (f64, f64) {
    let d2 = d * d;
    let s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))));
    let c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    (s, c)
}

impl Robot {
    /// Evaluates positions, A and B at (θ, X). X need not satisfy the closure exactly.
    pub fn configuration(&self, theta: DVec4, pose: &PlatePose) -> Configuration {
        self.configuration_from_arms(
            &self.arm_points(theta),
            pose,
            self.joint_offsets(pose.alpha_rad),
        )
    }

    /// The configuration at (θ, X) near `nearby`: its arms and joint offsets turned by the
    /// small changes of θ and α (no sin or cos), evaluated afresh when a change is large.
    pub(crate) fn configuration_turned_from(
        &self,
        nearby: &Configuration,
        theta: DVec4,
        pose: &PlatePose,
    ) -> Configuration {
        let arms = ArmPoints::of(nearby)
            .turned(self, theta)
            .unwrap_or_else(|| self.arm_points(theta));
        let offsets = turned_offsets(
            &nearby.joint_offsets,
            pose.alpha_rad - nearby.pose.alpha_rad,
        )
        .unwrap_or_else(|| self.joint_offsets(pose.alpha_rad));
        self.configuration_from_arms(&arms, pose, offsets)
    }

    /// Elbows, arm vectors and their θ-derivatives: B_i = A_i + L(cos θ_i x_ai − sin θ_i z_b).
    pub(crate) fn arm_points(&self, theta: DVec4) -> ArmPoints {
        self.arm_points_from(theta, theta.to_array().map(f64::sin_cos))
    }

    /// [`Robot::arm_points`] from θ with its (sin θ_i, cos θ_i) already at hand.
    pub(crate) fn arm_points_from(&self, theta: DVec4, sin_cos: [(f64, f64); 4]) -> ArmPoints {
        let legs = self.legs();
        let arms: [DVec3; 4] = std::array::from_fn(|i| self.arm_vector_from(i, sin_cos[i]));
        ArmPoints {
            theta,
            elbows: std::array::from_fn(|i| legs[i].motor_in_base + arms[i]),
            tangents: std::array::from_fn(|i| legs[i].motor_axis.cross(arms[i])),
            arms,
        }
    }

    /// The configuration at `pose` from arm points already at hand and the joint offsets
    /// r_k(α) of `pose`.
    pub(crate) fn configuration_from_arms(
        &self,
        arms: &ArmPoints,
        pose: &PlatePose,
        joint_offsets: [DVec3; 2],
    ) -> Configuration {
        let g = &self.params().geometry;
        let mut rods = [DVec3::ZERO; 4];
        let mut rows = [DVec4::ZERO; 4];
        let mut b = DVec4::ZERO;
        for i in 0..4 {
            let r = joint_offsets[LEG_JOINT[i]];
            let rod = self.attachment(i, pose, &joint_offsets) - arms.elbows[i];
            // s·(z × r) = s_y r_x − s_x r_y.
            rows[i] = rod.extend(rod.y * r.x - rod.x * r.y);
            b[i] = rod.dot(arms.tangents[i]);
            rods[i] = rod;
        }
        let inverse = linalg::invert_rows(&rows);
        Configuration {
            theta: arms.theta,
            pose: *pose,
            elbows: arms.elbows,
            elbow_tangents: arms.tangents,
            arms: arms.arms,
            rods,
            joint_offsets,
            a: linalg::from_rows(rows),
            b,
            a_inverse: inverse.inverse,
            parallel_ratio: inverse.hadamard_ratio,
            arm_length_m: g.arm_length_m,
            rod_length_m: g.rod_length_m,
        }
    }
}

impl Configuration {
    /// Closure residuals |B_iC_i| − M of eq. (1), in metres.
    pub fn closure_errors_m(&self) -> DVec4 {
        DVec4::from_array(self.rods.map(|s| s.length() - self.rod_length_m))
    }

    /// A⁻¹, or the parallel singularity.
    pub fn a_inverse(&self) -> Result<&DMat4, SingularityError> {
        if self.parallel_ratio > PARALLEL_SINGULAR_RATIO {
            Ok(&self.a_inverse)
        } else {
            Err(SingularityError::Parallel {
                ratio: self.parallel_ratio,
            })
        }
    }

    /// Checks B for a serial singularity.
    pub fn check_serial(&self) -> Result<(), SingularityError> {
        let scale = self.arm_length_m * self.rod_length_m;
        match (0..4).find(|&i| self.b[i].abs() < SERIAL_SINGULAR_RATIO * scale) {
            Some(i) => Err(SingularityError::Serial { leg: i + 1 }),
            None => Ok(()),
        }
    }

    /// |det A| / Π‖row_i(A)‖: 1 for orthogonal rows, 0 at the parallel singularity (0.08 at
    /// home).
    pub fn parallel_ratio(&self) -> f64 {
        self.parallel_ratio
    }

    /// Refuses configurations too close to a singularity to be a sensible target: the motor
    /// speeds and torques needed there grow without bound.
    pub fn check_well_conditioned(&self) -> Result<(), SingularityError> {
        let ratio = self.parallel_ratio;
        if ratio < NEAR_PARALLEL_RATIO {
            return Err(SingularityError::Parallel { ratio });
        }
        match (0..4).find(|&i| self.serial_margin_below(i, NEAR_SERIAL_MARGIN)) {
            Some(i) => Err(SingularityError::Serial { leg: i + 1 }),
            None => Ok(()),
        }
    }

    /// J = A⁻¹B, so Ẋ = J·θ̇.
    pub fn jacobian(&self) -> Result<DMat4, SingularityError> {
        Ok(self.jacobian_from(self.a_inverse()?))
    }

    /// J = A⁻¹B from A⁻¹ already at hand.
    pub(crate) fn jacobian_from(&self, a_inv: &DMat4) -> DMat4 {
        DMat4::from_cols(
            a_inv.x_axis * self.b.x,
            a_inv.y_axis * self.b.y,
            a_inv.z_axis * self.b.z,
            a_inv.w_axis * self.b.w,
        )
    }

    /// Ẋ = A⁻¹B·θ̇.
    pub fn twist(&self, theta_dot: DVec4) -> Result<DVec4, SingularityError> {
        Ok(*self.a_inverse()? * (self.b * theta_dot))
    }

    /// θ̇ = B⁻¹A·Ẋ.
    pub fn joint_rates(&self, twist: DVec4) -> Result<DVec4, SingularityError> {
        self.check_serial()?;
        Ok((self.a * twist) / self.b)
    }

    /// The velocity-product term c of the differentiated closure, A·Ẍ = B·θ̈ + c:
    /// c_i = θ̇_i² s_i·∂²B_i/∂θ_i² + α̇² s_i·r_k − |Ċ_i − Ḃ_i|².
    #[inline]
    pub fn acceleration_bias(&self, theta_dot: DVec4, twist: DVec4) -> DVec4 {
        let alpha_dot = twist.w;
        // Ċ_i = Ḋ_k: C_i sits at a fixed offset from the joint D_k its leg hangs on.
        let joint_velocity = self
            .joint_offsets
            .map(|r| twist.truncate() + alpha_dot * DVec3::new(-r.y, r.x, 0.0));
        let theta_dot = theta_dot.to_array();
        let mut c = [0.0; 4];
        for i in 0..4 {
            let k = LEG_JOINT[i];
            let (s, td) = (self.rods[i], theta_dot[i]);
            let rel = joint_velocity[k] - td * self.elbow_tangents[i];
            c[i] = -td * td * s.dot(self.arms[i])
                + alpha_dot * alpha_dot * s.dot(self.joint_offsets[k])
                - rel.length_squared();
        }
        DVec4::from_array(c)
    }

    /// J̇θ̇ = A⁻¹c: the plate acceleration when θ̈ = 0.
    pub fn twist_rate_bias(
        &self,
        theta_dot: DVec4,
        twist: DVec4,
    ) -> Result<DVec4, SingularityError> {
        Ok(self.twist_rate_bias_from(self.a_inverse()?, theta_dot, twist))
    }

    /// J̇θ̇ = A⁻¹c from A⁻¹ already at hand.
    pub(crate) fn twist_rate_bias_from(
        &self,
        a_inv: &DMat4,
        theta_dot: DVec4,
        twist: DVec4,
    ) -> DVec4 {
        *a_inv * self.acceleration_bias(theta_dot, twist)
    }

    /// θ̈ = B⁻¹(A·Ẍ − c).
    pub fn joint_accelerations(
        &self,
        theta_dot: DVec4,
        twist: DVec4,
        twist_rate: DVec4,
    ) -> Result<DVec4, SingularityError> {
        self.check_serial()?;
        Ok((self.a * twist_rate - self.acceleration_bias(theta_dot, twist)) / self.b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::WorkingMode;

    fn at_home(alpha_deg: f64) -> Configuration {
        let robot = Robot::new(Params::default()).unwrap();
        let pose = PlatePose::new(DVec3::new(0.0, 0.0, -0.52), alpha_deg.to_radians());
        let theta = robot
            .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
            .unwrap();
        robot.configuration(theta, &pose)
    }

    /// h4-model.md: ẋ = 0.1418(−θ̇1 − θ̇2 + θ̇3 + θ̇4), ẏ = 0.1418(θ̇1 − θ̇2 − θ̇3 + θ̇4),
    /// ż = −0.0850 Σθ̇, α̇ = 2.025(θ̇1 − θ̇2 + θ̇3 − θ̇4) at home.
    #[test]
    fn jacobian_at_home_matches_the_spec() {
        let j = at_home(0.0).jacobian().unwrap();
        let expected = [
            [-0.1418, -0.1418, 0.1418, 0.1418],
            [0.1418, -0.1418, -0.1418, 0.1418],
            [-0.0850, -0.0850, -0.0850, -0.0850],
            [2.025, -2.025, 2.025, -2.025],
        ];
        for (r, row) in expected.iter().enumerate() {
            for (c, want) in row.iter().enumerate() {
                let got = linalg::at(&j, r, c);
                assert!(
                    (got - want).abs() < 6e-4 * want.abs().max(1.0),
                    "J[{r}][{c}] = {got}"
                );
            }
        }
    }

    /// Scaling every length of the robot by 2 changes raw cond(A) but not the scaled measure.
    #[test]
    fn scaled_condition_is_the_same_for_a_robot_twice_as_big() {
        let mut params = Params::default();
        let g = &mut params.geometry;
        for length in [
            &mut g.motor_radius_m,
            &mut g.arm_length_m,
            &mut g.rod_length_m,
            &mut g.joint_offset_m,
            &mut g.attachment_offset_m,
        ] {
            *length *= 2.0;
        }
        g.home.position *= 2.0;
        let big = Robot::new(params).unwrap();
        let small = Robot::new(Params::default()).unwrap();
        let pose = PlatePose::new(DVec3::new(0.05, -0.1, -0.5), 0.6);
        let big_pose = PlatePose::new(pose.position * 2.0, pose.alpha_rad);
        let (c_small, c_big) = (
            small.configuration(
                small
                    .inverse_kinematics(&pose, WorkingMode::ELBOW_OUT)
                    .unwrap(),
                &pose,
            ),
            big.configuration(
                big.inverse_kinematics(&big_pose, WorkingMode::ELBOW_OUT)
                    .unwrap(),
                &big_pose,
            ),
        );
        let (raw_small, raw_big) = (
            linalg::condition_number(&c_small.a),
            linalg::condition_number(&c_big.a),
        );
        assert!(
            (raw_big / raw_small - 1.0).abs() > 0.1,
            "{raw_small} {raw_big}"
        );
        let (s, b) = (
            c_small.singularity_measures().cond_a,
            c_big.singularity_measures().cond_a,
        );
        assert!((s - b).abs() < 1e-9 * s, "{s} vs {b}");
    }

    /// Arms turned by the series agree with arms evaluated from sin θ and cos θ.
    #[test]
    fn turned_arms_match_evaluated_arms() {
        let robot = Robot::new(Params::default()).unwrap();
        let here = robot.arm_points(DVec4::new(0.6, 0.2, -0.3, 1.1));
        for delta in [
            DVec4::new(0.049, -0.049, 0.01, -1e-9),
            DVec4::new(0.0, 1e-4, -0.02, 0.03),
        ] {
            let theta = here.theta + delta;
            let turned = here.turned(&robot, theta).unwrap();
            let exact = robot.arm_points(theta);
            for i in 0..4 {
                assert!((turned.arms[i] - exact.arms[i]).length() < 1e-15, "{delta}");
                assert!((turned.tangents[i] - exact.tangents[i]).length() < 1e-15);
                assert!((turned.elbows[i] - exact.elbows[i]).length() < 1e-15);
            }
        }
        assert!(here.turned(&robot, here.theta + DVec4::X * 0.06).is_none());
    }

    /// The spec's cond(A) in metres, and the scaled measure (h4-model.md: "about 1.7 with the
    /// rotation column divided by d" at home).
    #[test]
    fn condition_of_a_grows_towards_ninety_degrees() {
        for (alpha, raw, scaled) in [
            (0.0, 24.0, 1.67),
            (40.0, 31.0, 2.73),
            (-60.0, 47.0, 4.76),
            (80.0, 130.0, 14.5),
        ] {
            let cfg = at_home(alpha);
            let got = linalg::condition_number(&cfg.a);
            assert!(
                (got - raw).abs() < 0.04 * raw,
                "cond(A) at {alpha}° = {got}"
            );
            let m = cfg.singularity_measures().cond_a;
            assert!(
                (m - scaled).abs() < 0.01 * scaled,
                "scaled cond(A) at {alpha}° = {m}"
            );
        }
    }
}
