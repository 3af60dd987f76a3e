//! The physical limits of a real H4 beyond the closure of eq. (1): the arm stops, the tilt a
//! ball joint allows, and rods running into each other or into the plate (capsule distances).
//!
//! Each parallelogram is two rods of diameter `geometry.rod_diameter_m`, spaced
//! `geometry.rod_spacing_m` along the motor axis y_ai about the model's centre line B_i C_i. A
//! ball joint's stud points along y_ai at both ends (the lateral bars only translate, so the
//! plate-side studs stay parallel to the arm-side ones); turning about the stud is free, so
//! what the joint limits is the rod's tilt out of the plane normal to the stud,
//! asin |ŝ_i·y_ai|, the same at both ends. Interference: rods of different legs must keep
//! their diameter apart, and a rod must keep clear of the lateral bar it does not hang on (a
//! bar of diameter `geometry.lateral_bar_diameter_m` through its two attachments). The
//! central bar sits below the rods' lower ends and is not checked.

use core::ops::ControlFlow;
use std::f64::consts::FRAC_PI_2;

use glam::DVec3;

use super::{Configuration, Robot, LEG_JOINT};

/// A limit of the real robot that a configuration breaks.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum LimitViolation {
    #[error("arm {leg} at {:.1}° is outside its stops [{:.0}°, {:.0}°]", .angle_rad.to_degrees(), .min_rad.to_degrees(), .max_rad.to_degrees())]
    ArmStop {
        leg: usize,
        angle_rad: f64,
        min_rad: f64,
        max_rad: f64,
    },
    #[error("the ball joints of leg {leg} would tilt {:.0}°, beyond their {:.0}°", .tilt_rad.to_degrees(), .max_rad.to_degrees())]
    BallJointTilt {
        leg: usize,
        tilt_rad: f64,
        max_rad: f64,
    },
    #[error("the rods of legs {} and {} would pass through each other ({:.0} mm overlap)", .legs.0, .legs.1, -1e3 * .gap_m)]
    RodsCollide {
        /// Leg numbers 1..=4, the lower first.
        legs: (usize, usize),
        /// Distance between the rods' surfaces (m, negative: overlap).
        gap_m: f64,
    },
    #[error("a rod of leg {leg} would pass through lateral bar {bar} ({:.0} mm overlap)", -1e3 * .gap_m)]
    RodHitsLateralBar {
        leg: usize,
        /// Lateral bar 1 (on D1, legs 1 and 2) or 2 (on D2, legs 3 and 4).
        bar: usize,
        gap_m: f64,
    },
}

impl LimitViolation {
    /// Which kind of limit, in a word or two, for tables and JSON.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::ArmStop { .. } => "arm_stop",
            Self::BallJointTilt { .. } => "ball_joint_tilt",
            Self::RodsCollide { .. } => "rod_rod",
            Self::RodHitsLateralBar { .. } => "rod_plate",
        }
    }
}

/// The squared closest distance between segments [p0, p1] and [q0, q1] (either may be a
/// point): the limit checks compare it with squared clearances, and take its root only for a
/// gap they report.
pub(crate) fn segment_distance_squared(p0: DVec3, p1: DVec3, q0: DVec3, q1: DVec3) -> f64 {
    let (u, v, w) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, b, c, d, e) = (u.dot(u), u.dot(v), v.dot(v), u.dot(w), v.dot(w));
    // Parameters s on the first segment and t on the second of the closest points.
    let (s, t) = if a <= f64::MIN_POSITIVE && c <= f64::MIN_POSITIVE {
        (0.0, 0.0)
    } else if a <= f64::MIN_POSITIVE {
        (0.0, (e / c).clamp(0.0, 1.0))
    } else if c <= f64::MIN_POSITIVE {
        ((-d / a).clamp(0.0, 1.0), 0.0)
    } else {
        // Closest points of the two lines (any s if parallel), then clamp t and redo s.
        let denominator = a * c - b * b;
        let s = if denominator > 1e-14 * a * c {
            ((b * e - c * d) / denominator).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let t = (b * s + e) / c;
        if t < 0.0 {
            ((-d / a).clamp(0.0, 1.0), 0.0)
        } else if t > 1.0 {
            (((b - d) / a).clamp(0.0, 1.0), 1.0)
        } else {
            (s, t)
        }
    };
    (w + u * s - v * t).length_squared()
}

impl Robot {
    /// Every limit the configuration breaks, in a fixed order: arm stops, ball joints, rods
    /// against rods, rods against the plate (at most 22).
    pub fn limit_violations(&self, configuration: &Configuration) -> Vec<LimitViolation> {
        let mut all = Vec::new();
        let _ = self.visit_limit_violations(configuration, |v| {
            all.push(v);
            ControlFlow::<()>::Continue(())
        });
        all
    }

    /// The first limit the configuration breaks, if any.
    pub fn check_limits(&self, configuration: &Configuration) -> Result<(), LimitViolation> {
        match self.visit_limit_violations(configuration, ControlFlow::Break) {
            ControlFlow::Break(v) => Err(v),
            ControlFlow::Continue(()) => Ok(()),
        }
    }

    fn visit_limit_violations<B>(
        &self,
        cfg: &Configuration,
        mut visit: impl FnMut(LimitViolation) -> ControlFlow<B>,
    ) -> ControlFlow<B> {
        let p = self.params();
        let (l, g) = (&p.limits, &p.geometry);
        for leg in 0..4 {
            let angle_rad = cfg.theta[leg];
            if !(l.arm_min_rad..=l.arm_max_rad).contains(&angle_rad) {
                visit(LimitViolation::ArmStop {
                    leg: leg + 1,
                    angle_rad,
                    min_rad: l.arm_min_rad,
                    max_rad: l.arm_max_rad,
                })?;
            }
        }
        // asin(|ŝ·y|) > max only if (s·y)² > sin²(max)·|s|²: the test on squares first, so
        // the arcsine is taken for the rare leg near its limit only (the reach check asks this
        // of hundreds of poses before every run). The factor keeps rounding from skipping one;
        // a limit of 0 (no tilt at all) is always tested exactly.
        let sin_max = l.ball_joint_max_tilt_rad.clamp(0.0, FRAC_PI_2).sin();
        let near_tilt = sin_max * sin_max * (1.0 - 1e-9);
        for leg in 0..4 {
            let rod = cfg.rods[leg];
            let along = rod.dot(self.legs()[leg].motor_axis);
            if l.ball_joint_max_tilt_rad > 0.0 && along * along <= near_tilt * rod.length_squared()
            {
                continue;
            }
            let tilt_rad = self.ball_joint_tilt_rad(cfg, leg);
            if tilt_rad > l.ball_joint_max_tilt_rad {
                visit(LimitViolation::BallJointTilt {
                    leg: leg + 1,
                    tilt_rad,
                    max_rad: l.ball_joint_max_tilt_rad,
                })?;
            }
        }
        let rods = self.rod_segments(cfg);
        // Each rod lies `spacing/2` from its pair's centre line B_i C_i, so two pairs whose
        // centre lines are farther apart than that twice plus the clearance cannot touch.
        let centre = |i: usize| (cfg.elbows[i], cfg.elbows[i] + cfg.rods[i]);
        let pairs_apart = (g.rod_spacing_m + g.rod_diameter_m).powi(2);
        for i in 0..4 {
            for j in (i + 1)..4 {
                let ((a0, a1), (b0, b1)) = (centre(i), centre(j));
                if segment_distance_squared(a0, a1, b0, b1) > pairs_apart {
                    continue;
                }
                let distance_squared = pairwise_min_squared(&rods[i], &rods[j]);
                if distance_squared < g.rod_diameter_m.powi(2) {
                    visit(LimitViolation::RodsCollide {
                        legs: (i + 1, j + 1),
                        gap_m: distance_squared.sqrt() - g.rod_diameter_m,
                    })?;
                }
            }
        }
        let bars = self.lateral_bars(cfg);
        let clearance = 0.5 * (g.rod_diameter_m + g.lateral_bar_diameter_m);
        let pair_clear = (clearance + 0.5 * g.rod_spacing_m).powi(2);
        for (leg, pair) in rods.iter().enumerate() {
            let bar = 1 - LEG_JOINT[leg];
            let (b0, b1) = bars[bar];
            let (c0, c1) = centre(leg);
            if segment_distance_squared(c0, c1, b0, b1) > pair_clear {
                continue;
            }
            let distance_squared = pair
                .iter()
                .map(|&(r0, r1)| segment_distance_squared(r0, r1, b0, b1))
                .fold(f64::INFINITY, f64::min);
            if distance_squared < clearance * clearance {
                visit(LimitViolation::RodHitsLateralBar {
                    leg: leg + 1,
                    bar: bar + 1,
                    gap_m: distance_squared.sqrt() - clearance,
                })?;
            }
        }
        ControlFlow::Continue(())
    }

    /// Tilt of leg `leg`'s ball joints out of the plane normal to their studs: asin |ŝ·y_ai|.
    pub fn ball_joint_tilt_rad(&self, configuration: &Configuration, leg: usize) -> f64 {
        let rod = configuration.rods[leg];
        let length = rod.length();
        if length > 0.0 {
            (rod.dot(self.legs()[leg].motor_axis).abs() / length)
                .min(1.0)
                .asin()
        } else {
            0.0
        }
    }

    /// The two rods of each parallelogram, elbow end first.
    fn rod_segments(&self, cfg: &Configuration) -> [[(DVec3, DVec3); 2]; 4] {
        let half = 0.5 * self.params().geometry.rod_spacing_m;
        std::array::from_fn(|i| {
            let side = half * self.legs()[i].motor_axis;
            let (b, c) = (cfg.elbows[i], cfg.elbows[i] + cfg.rods[i]);
            [(b - side, c - side), (b + side, c + side)]
        })
    }

    /// Lateral bars as segments between their attachments: C1–C2 on D1, C3–C4 on D2.
    fn lateral_bars(&self, cfg: &Configuration) -> [(DVec3, DVec3); 2] {
        let c: [DVec3; 4] = std::array::from_fn(|i| cfg.elbows[i] + cfg.rods[i]);
        [(c[0], c[1]), (c[2], c[3])]
    }
}

/// Smallest squared distance between any rod of one pair and any of another.
fn pairwise_min_squared(a: &[(DVec3, DVec3); 2], b: &[(DVec3, DVec3); 2]) -> f64 {
    let mut best = f64::INFINITY;
    for &(p0, p1) in a {
        for &(q0, q1) in b {
            best = best.min(segment_distance_squared(p0, p1, q0, q1));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a brute-force search over both segments' parameters.
    #[test]
    fn segment_distance_matches_sampling() {
        let mut next = crate::test_noise::uniform_noise(0x9e37_79b9_7f4a_7c15_u64);
        let mut point = || DVec3::new(next(), next(), next());
        for case in 0..300 {
            let (p0, p1, q0) = (point(), point(), point());
            // Every tenth case parallel, every tenth+1 a point.
            let q1 = match case % 10 {
                0 => q0 + (p1 - p0) * 0.7,
                1 => q0,
                _ => point(),
            };
            let got = segment_distance_squared(p0, p1, q0, q1).sqrt();
            let n = 400;
            let mut brute = f64::INFINITY;
            for i in 0..=n {
                let s = i as f64 / n as f64;
                let p = p0 + (p1 - p0) * s;
                // Closest point of the second segment to p, exactly.
                let v = q1 - q0;
                let t = if v.length_squared() > 0.0 {
                    ((p - q0).dot(v) / v.length_squared()).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                brute = brute.min((p - (q0 + v * t)).length());
            }
            assert!(got <= brute + 1e-12, "case {case}: {got} > {brute}");
            assert!(brute - got < 2e-3, "case {case}: {got} vs {brute}");
        }
    }
}
