//! How close a configuration is to a serial or parallel singularity.

use glam::DMat4;

use super::Configuration;
use crate::linalg;

/// Singularity measures at one configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SingularityMeasures {
    /// |B_ii| / (L·M) per leg: the sine of the angle between rod and arm motion, 1 when
    /// perpendicular, 0 at a serial singularity (arm and rod aligned: workspace boundary).
    pub serial_margin: [f64; 4],
    /// det A (m⁵: three columns in m, the rotation column in m²); its sign tells the two sides
    /// of the parallel singularity apart. Compare magnitudes only along a path.
    pub det_a: f64,
    /// 2-norm condition number of A with its rotation column divided by the plate's lever d
    /// (`geometry.joint_offset_m`), so every column is in metres: dimensionless and the same in
    /// any unit of length or for a robot scaled up or down (1.67 at home, ∞ at the parallel
    /// singularity). Raw cond(A) would be 24 in metres and 70 in millimetres at home.
    pub cond_a: f64,
    /// The plate is where a real, fully articulated plate has its own constraint singularity
    /// (h4-model.md, "Limits of the reduced model"): on the plane y = 0 with α = 0 (within
    /// [`PLATE_ROLL_BAND_M`] and [`PLATE_ROLL_BAND_RAD`]) the central bar could roll about the
    /// D1–D2 line. This model's translating lateral bars cannot show it.
    pub near_plate_roll: bool,
}

/// How close to y = 0 (m) and α = 0 (rad) the plate-roll note applies.
pub const PLATE_ROLL_BAND_M: f64 = 0.005;
pub const PLATE_ROLL_BAND_RAD: f64 = 0.5 * std::f64::consts::PI / 180.0;

impl SingularityMeasures {
    /// 1 / cond: 1 when the plate moves equally easily in every direction, 0 at the parallel
    /// singularity.
    pub fn parallel_margin(&self) -> f64 {
        if self.cond_a.is_finite() && self.cond_a > 0.0 {
            1.0 / self.cond_a
        } else {
            0.0
        }
    }

    /// Smallest serial margin over the legs.
    pub fn min_serial_margin(&self) -> f64 {
        self.serial_margin.into_iter().fold(f64::INFINITY, f64::min)
    }
}

impl Configuration {
    /// |B_ii| / (|∂B_i/∂θ_i|·|s_i|) per leg.
    pub fn serial_margins(&self) -> [f64; 4] {
        std::array::from_fn(|i| {
            let s = self.elbow_tangents[i].length() * self.rods[i].length();
            if s > 0.0 {
                self.b[i].abs() / s
            } else {
                0.0
            }
        })
    }

    /// Whether `serial_margins()[leg] < threshold`, tested on squares,
    /// B_ii² < threshold²·|∂B_i/∂θ_i|²·|s_i|², without the margin's two square roots and
    /// division (the simulator asks it of every step and every reference). As there, a zero
    /// (or not finite) length makes the margin 0, and a NaN B_ii is not below.
    #[inline]
    pub fn serial_margin_below(&self, leg: usize, threshold: f64) -> bool {
        let scale = self.elbow_tangents[leg].length_squared() * self.rods[leg].length_squared();
        let b = self.b[leg];
        let degenerate = scale.is_nan() || scale <= 0.0;
        threshold > 0.0 && (degenerate || b * b < threshold * threshold * scale)
    }

    /// A with its rotation column divided by d: [s_iᵀ, s_iᵀ(z_b × r_k)/d], all in metres.
    pub fn scaled_a(&self) -> DMat4 {
        let mut a = self.a;
        a.w_axis /= self.joint_offsets[0].length();
        a
    }

    /// Serial margins, det A and the scaled cond(A).
    pub fn singularity_measures(&self) -> SingularityMeasures {
        SingularityMeasures {
            serial_margin: self.serial_margins(),
            det_a: self.a.determinant(),
            cond_a: linalg::condition_number(&self.scaled_a()),
            near_plate_roll: self.pose.position.y.abs() < PLATE_ROLL_BAND_M
                && self.pose.alpha_rad.abs() < PLATE_ROLL_BAND_RAD,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::kinematics::Robot;
    use crate::pose::PlatePose;
    use crate::Params;
    use glam::{DVec3, DVec4};

    /// The test on squares says what the margins say: on configurations of random motor
    /// angles and plate poses (not closed, so every margin from 0 to 1 occurs), for the
    /// thresholds the simulator uses and others, and for a zero-length rod, a NaN B_ii and
    /// thresholds that are not positive.
    #[test]
    fn serial_margin_below_is_the_margin_compared() {
        let robot = Robot::new(Params::default()).unwrap();
        let thresholds = [0.005, 0.02, 0.1, 0.3, 0.7, 0.95];
        let mut below = [0; 6];
        let mut next = crate::test_noise::uniform_noise(0x5851_f42d_4c95_7f2d_u64);
        let configurations = 5000;
        for _ in 0..configurations {
            let theta = DVec4::new(next(), next(), next(), next()) * 6.0;
            let position = DVec3::new(next(), next(), next() - 0.5);
            let configuration = robot.configuration(theta, &PlatePose::new(position, next()));
            let margins = configuration.serial_margins();
            for (t, &threshold) in thresholds.iter().enumerate() {
                for (leg, margin) in margins.into_iter().enumerate() {
                    let is_below = configuration.serial_margin_below(leg, threshold);
                    assert_eq!(is_below, margin < threshold, "{theta} leg {leg}");
                    below[t] += usize::from(is_below);
                }
            }
        }
        // Both outcomes, many times, for every threshold, the simulator's two included.
        assert!(
            below.iter().all(|&n| n > 20 && n < 4 * configurations - 20),
            "{below:?} of {configurations}"
        );
        let mut odd = robot.configuration(DVec4::splat(0.6), &PlatePose::default());
        odd.rods[0] = DVec3::ZERO;
        odd.b[0] = 0.0;
        odd.b[1] = f64::NAN;
        let margins = odd.serial_margins();
        for threshold in [0.02, 0.0, -1.0, f64::NAN] {
            for (leg, &margin) in margins.iter().enumerate().take(2) {
                assert_eq!(
                    odd.serial_margin_below(leg, threshold),
                    margin < threshold,
                    "leg {leg}, threshold {threshold}"
                );
            }
        }
    }
}
