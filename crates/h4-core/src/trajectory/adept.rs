//! The Adept cycle (paper §5.1, h4-model.md): dwell at S, go to E over a rise–traverse–descend
//! path, dwell at E, come back. Each move is split 0.2 / 0.6 / 0.2 into rest-to-rest segments.
//! Optionally the plate turns during the traverse ([`AdeptCycle::with_rotation`]).

use glam::{DVec3, DVec4};

use super::{CartesianSample, MotionLaw, TrajectoryError};
use crate::pose::PlatePose;

/// Fraction of a move spent rising (and descending).
const LIFT_FRACTION: f64 = 0.2;

/// One Adept pick-and-place cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AdeptCycle {
    /// Pick pose S (−0.15, 0, −0.52, 0).
    pub start: PlatePose,
    /// Place pose E (0.15, 0, −0.52, 0); α_E is the turn of [`Self::with_rotation`].
    pub end: PlatePose,
    /// Lift height h (0.025 m).
    pub height_m: f64,
    /// Dwell at each end (0.02 s).
    pub dwell_s: f64,
    /// Law of each segment (quintic).
    pub law: MotionLaw,
    /// Corner rounding: the traverse starts this fraction of the move before the rise ends and
    /// ends as long after the descent begins (0 = sharp corners, at most 0.2).
    pub corner_overlap: f64,
    cycle_time_s: f64,
}

impl AdeptCycle {
    /// The paper's cycle with a given cycle time Tc (0.84 s and 0.49 s in the paper).
    pub fn new(cycle_time_s: f64) -> Result<Self, TrajectoryError> {
        let mut cycle = Self {
            start: PlatePose::new(DVec3::new(-0.15, 0.0, -0.52), 0.0),
            end: PlatePose::new(DVec3::new(0.15, 0.0, -0.52), 0.0),
            height_m: 0.025,
            dwell_s: 0.02,
            law: MotionLaw::Quintic,
            corner_overlap: 0.0,
            cycle_time_s: 1.0,
        };
        cycle.set_cycle_time(cycle_time_s)?;
        Ok(cycle)
    }

    pub fn cycle_time_s(&self) -> f64 {
        self.cycle_time_s
    }

    /// Longest accepted cycle time (s): a run's length, and so its cost, is bounded by it.
    pub const MAX_CYCLE_TIME_S: f64 = 10.0;

    /// Changes Tc; it must exceed the two dwells and be at most [`Self::MAX_CYCLE_TIME_S`].
    pub fn set_cycle_time(&mut self, cycle_time_s: f64) -> Result<(), TrajectoryError> {
        let min_s = 2.0 * self.dwell_s;
        let in_range = cycle_time_s > min_s && cycle_time_s <= Self::MAX_CYCLE_TIME_S;
        if !in_range {
            return Err(TrajectoryError::CycleTime {
                value_s: cycle_time_s,
                min_s,
                max_s: Self::MAX_CYCLE_TIME_S,
            });
        }
        self.cycle_time_s = cycle_time_s;
        Ok(())
    }

    /// Checks the shape parameters.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        let checks = [
            ("height_m", self.height_m, self.height_m.is_finite()),
            (
                "dwell_s",
                self.dwell_s,
                self.dwell_s >= 0.0 && self.dwell_s.is_finite(),
            ),
            (
                "corner_overlap",
                self.corner_overlap,
                (0.0..=LIFT_FRACTION).contains(&self.corner_overlap),
            ),
        ];
        for (field, value, ok) in checks {
            if !ok {
                return Err(TrajectoryError::Invalid { field, value });
            }
        }
        self.law.validate()?;
        if !self.start.is_finite() || !self.end.is_finite() {
            return Err(TrajectoryError::Invalid {
                field: "start/end pose",
                value: f64::NAN,
            });
        }
        // α moves monotonically between the two ends, so bounding them bounds the whole path.
        for (field, alpha) in [
            ("start.alpha_rad", self.start.alpha_rad),
            ("end.alpha_rad", self.end.alpha_rad),
        ] {
            if alpha.abs() >= Self::ALPHA_LIMIT_RAD {
                return Err(TrajectoryError::Invalid {
                    field,
                    value: alpha,
                });
            }
        }
        self.clone().set_cycle_time(self.cycle_time_s)
    }

    /// Duration of one move (S→E or E→S): (Tc − 2·dwell)/2.
    pub fn move_time_s(&self) -> f64 {
        0.5 * (self.cycle_time_s - 2.0 * self.dwell_s)
    }

    /// The dwell at S and the move to E (s). The return move retraces this path backwards:
    /// every segment's law is symmetric in time (s(1 − τ) = 1 − s(τ)) and the segments sit
    /// symmetrically in a move, so the pose at u of the return is the outgoing one's at 1 − u,
    /// and this first part of a cycle already holds every pose of it.
    pub fn outgoing_pass_s(&self) -> f64 {
        self.dwell_s + self.move_time_s()
    }

    /// Bound on |α| at S and E (exclusive): the plate's parallel singularity, det A = 0, lies
    /// at α = ±90° (h4-model.md, Velocity model; ±90.5° at the centre), and the plate cannot
    /// pass it.
    pub const ALPHA_LIMIT_RAD: f64 = std::f64::consts::FRAC_PI_2;

    /// The paper's cycle ([`Self::new`]) with the plate also turning: α goes from 0 at S to
    /// `rotation_rad` at E and back to 0 on the return move, as a part is reoriented between
    /// pick and place (the tool turns by k·α, h4-model.md, Traveling plate and output pose).
    /// The paper's cycle keeps α = 0 (h4-model.md, The Adept motion); the rotation is an
    /// extension. It follows the traverse's motion law and timing: the plate turns while it is
    /// carried across, starting and stopping at rest with the horizontal motion.
    ///
    /// `rotation_rad` must be finite and |rotation_rad| < [`Self::ALPHA_LIMIT_RAD`] (90°),
    /// else [`TrajectoryError::Rotation`]. Near 90° the motor
    /// torques grow without bound, and the simulator refuses the cycle as out of reach when a
    /// pose comes too close to the singularity (beyond 88.5° for the default robot).
    pub fn with_rotation(cycle_time_s: f64, rotation_rad: f64) -> Result<Self, TrajectoryError> {
        if !rotation_rad.is_finite() || rotation_rad.abs() >= Self::ALPHA_LIMIT_RAD {
            return Err(TrajectoryError::Rotation {
                value_deg: rotation_rad.to_degrees(),
                limit_deg: Self::ALPHA_LIMIT_RAD.to_degrees(),
            });
        }
        let mut cycle = Self::new(cycle_time_s)?;
        cycle.end.alpha_rad = cycle.start.alpha_rad + rotation_rad;
        Ok(cycle)
    }

    /// Turn of the plate from S to E, α_E − α_S (0 for the paper's cycle).
    pub fn rotation_rad(&self) -> f64 {
        self.end.alpha_rad - self.start.alpha_rad
    }

    /// X, Ẋ, Ẍ at t ∈ [0, Tc).
    pub fn sample(&self, t_s: f64) -> CartesianSample {
        let tm = self.move_time_s();
        let d = self.dwell_s;
        if t_s < d {
            CartesianSample::at_rest(self.start)
        } else if t_s < d + tm {
            self.sample_move(self.start, self.end, t_s - d)
        } else if t_s < 2.0 * d + tm {
            CartesianSample::at_rest(self.end)
        } else if t_s < 2.0 * (d + tm) {
            self.sample_move(self.end, self.start, t_s - 2.0 * d - tm)
        } else {
            CartesianSample::at_rest(self.start)
        }
    }

    /// One move from `a` to `b`, t from its start.
    fn sample_move(&self, a: PlatePose, b: PlatePose, t_s: f64) -> CartesianSample {
        let tm = self.move_time_s();
        let u = t_s / tm;
        let lift_t = LIFT_FRACTION * tm;
        // Rise over [0, 0.2], descend over [0.8, 1], in units of the move.
        let (rise, rise_v, rise_a) = segment(&self.law, u, 0.0, LIFT_FRACTION, lift_t);
        let (fall, fall_v, fall_a) = segment(&self.law, u, 1.0 - LIFT_FRACTION, 1.0, lift_t);
        let z = self.height_m * (rise - fall);
        let zv = self.height_m * (rise_v - fall_v);
        let za = self.height_m * (rise_a - fall_a);
        // Traverse (x, y and α) over [0.2 − overlap, 0.8 + overlap].
        let (lo, hi) = (
            LIFT_FRACTION - self.corner_overlap,
            1.0 - LIFT_FRACTION + self.corner_overlap,
        );
        let (s, sv, sa) = segment(&self.law, u, lo, hi, (hi - lo) * tm);
        let delta = b.to_vec4() - a.to_vec4();
        let up = DVec4::new(0.0, 0.0, 1.0, 0.0);
        CartesianSample {
            pose: PlatePose::from_vec4(a.to_vec4() + delta * s + up * z),
            velocity: delta * sv + up * zv,
            acceleration: delta * sa + up * za,
        }
    }
}

/// A rest-to-rest segment over [u0, u1] of a move (u in units of the move), lasting
/// `duration_s`: (s, ds/dt, d²s/dt²).
fn segment(law: &MotionLaw, u: f64, u0: f64, u1: f64, duration_s: f64) -> (f64, f64, f64) {
    if u <= u0 {
        return (0.0, 0.0, 0.0);
    }
    if u >= u1 {
        return (1.0, 0.0, 0.0);
    }
    let (s, v, a) = law.eval((u - u0) / (u1 - u0));
    (s, v / duration_s, a / (duration_s * duration_s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycle_passes_through_the_paper_points() {
        let c = AdeptCycle::new(0.84).unwrap();
        assert!((c.move_time_s() - 0.40).abs() < 1e-15);
        let s = c.sample(0.01);
        assert_eq!(s.pose.position, DVec3::new(-0.15, 0.0, -0.52));
        // Top of the rise: 0.02 + 0.2·0.4 s.
        let top = c.sample(0.02 + 0.08);
        assert!((top.pose.position.z - (-0.495)).abs() < 1e-12);
        assert!((top.pose.position.x + 0.15).abs() < 1e-12);
        // Mid traverse at 0.02 + 0.2 s: centre, at full height, fastest.
        let mid = c.sample(0.22);
        assert!(mid.pose.position.x.abs() < 1e-12);
        assert!((mid.velocity.x - 1.875 * 0.30 / 0.24).abs() < 1e-9);
        let e = c.sample(0.43);
        assert!((e.pose.position.x - 0.15).abs() < 1e-12 && e.velocity.length() == 0.0);
    }

    /// The return move passes through the outgoing one's poses in reverse, for every law,
    /// corner rounding and turn: what [`AdeptCycle::outgoing_pass_s`] claims.
    #[test]
    fn the_return_move_retraces_the_outgoing_one() {
        let laws = [
            MotionLaw::Quintic,
            MotionLaw::Cycloidal,
            MotionLaw::TrapezoidalVelocity {
                accel_fraction: 0.3,
            },
        ];
        for law in laws {
            for (overlap, rotation) in [(0.0, 0.0), (0.1, 0.0), (0.0, 1.2), (0.15, -0.7)] {
                let mut c = AdeptCycle::with_rotation(0.84, rotation).unwrap();
                c.law = law;
                c.corner_overlap = overlap;
                let (pass, tm) = (c.outgoing_pass_s(), c.move_time_s());
                for k in 0..=200 {
                    let tau = tm * k as f64 / 200.0;
                    let back = c.sample(pass + c.dwell_s + tau).pose.to_vec4();
                    let there = c.sample(pass - tau).pose.to_vec4();
                    assert!(
                        (back - there).abs().max_element() < 1e-12,
                        "{law:?}, overlap {overlap}, turn {rotation}, τ = {tau}: {back} vs {there}"
                    );
                }
            }
        }
    }

    #[test]
    fn velocity_and_acceleration_are_the_derivatives_of_the_path() {
        for (overlap, rotation) in [(0.0, 0.0), (0.1, 0.0), (0.0, 1.2), (0.1, -0.7)] {
            let mut c = AdeptCycle::with_rotation(0.49, rotation).unwrap();
            c.corner_overlap = overlap;
            let h = 1e-6;
            for i in 1..400 {
                let t = i as f64 * 0.49 / 400.0 + 1e-4;
                let p = |t| c.sample(t).pose.to_vec4();
                let v = |t| c.sample(t).velocity;
                let fd_v = (p(t + h) - p(t - h)) / (2.0 * h);
                let fd_a = (v(t + h) - v(t - h)) / (2.0 * h);
                let s = c.sample(t);
                assert!((fd_v - s.velocity).abs().max_element() < 1e-6, "v at {t}");
                assert!(
                    (fd_a - s.acceleration).abs().max_element()
                        < 1e-3 * (1.0 + s.acceleration.abs().max_element()),
                    "a at {t}"
                );
            }
        }
    }

    /// α follows the traverse: 0 while rising, half the turn mid-traverse, the whole turn at E,
    /// back to 0 on the return; x, y, z are those of the cycle without rotation.
    #[test]
    fn rotation_turns_the_plate_with_the_traverse() {
        let turn = 0.8;
        let c = AdeptCycle::with_rotation(0.84, turn).unwrap();
        let plain = AdeptCycle::new(0.84).unwrap();
        assert_eq!(plain.rotation_rad(), 0.0);
        assert_eq!(c.rotation_rad(), turn);
        let alpha = |t: f64| c.sample(t).pose.alpha_rad;
        // Dwell at S, top of the rise, mid traverse, dwell at E, mid return, end of the cycle.
        assert_eq!(alpha(0.01), 0.0);
        assert_eq!(alpha(0.10), 0.0);
        assert!((alpha(0.22) - 0.5 * turn).abs() < 1e-12);
        assert!((c.sample(0.22).velocity.w - 1.875 * turn / 0.24).abs() < 1e-9);
        assert_eq!(alpha(0.43), turn);
        assert_eq!(c.sample(0.43).velocity.w, 0.0);
        assert!((alpha(0.64) - 0.5 * turn).abs() < 1e-12);
        assert_eq!(alpha(0.835), 0.0);
        for i in 0..840 {
            let t = i as f64 * 1e-3;
            let (a, b) = (c.sample(t), plain.sample(t));
            assert_eq!(a.pose.position, b.pose.position, "t = {t}");
            assert_eq!(a.velocity.truncate(), b.velocity.truncate());
            assert_eq!(a.acceleration.truncate(), b.acceleration.truncate());
            assert!(a.pose.alpha_rad >= 0.0 && a.pose.alpha_rad <= turn);
        }
    }

    #[test]
    fn a_turn_that_is_not_finite_or_reaches_ninety_degrees_is_rejected() {
        let limit = AdeptCycle::ALPHA_LIMIT_RAD;
        for bad in [
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            limit,
            -limit,
            2.0,
            -4.0,
        ] {
            assert!(
                matches!(
                    AdeptCycle::with_rotation(0.84, bad),
                    Err(TrajectoryError::Rotation { .. })
                ),
                "{bad}"
            );
        }
        for good in [0.0, 1.5, -1.5] {
            let c = AdeptCycle::with_rotation(0.84, good).unwrap();
            assert_eq!(c.validate(), Ok(()));
        }
        // A bad cycle time is still reported as such.
        assert!(matches!(
            AdeptCycle::with_rotation(0.0, 0.5),
            Err(TrajectoryError::CycleTime { .. })
        ));
        // Poses set by hand are held to the same bound by `validate`.
        let mut c = AdeptCycle::new(0.84).unwrap();
        c.end.alpha_rad = 1.6;
        assert!(matches!(
            c.validate(),
            Err(TrajectoryError::Invalid {
                field: "end.alpha_rad",
                ..
            })
        ));
        c.end.alpha_rad = 1.2;
        c.start.alpha_rad = -1.2;
        assert_eq!(c.validate(), Ok(()));
    }

    /// A trapezoidal law's acceleration share outside [1e-3, 0.5], or NaN, is refused by name.
    #[test]
    fn a_trapezoidal_law_needs_a_sensible_acceleration_share() {
        let mut c = AdeptCycle::new(0.84).unwrap();
        for bad in [0.0, 0.6, -0.1, f64::NAN, f64::INFINITY] {
            c.law = MotionLaw::TrapezoidalVelocity {
                accel_fraction: bad,
            };
            assert!(
                matches!(
                    c.validate(),
                    Err(TrajectoryError::Invalid {
                        field: "law.accel_fraction",
                        ..
                    })
                ),
                "{bad}"
            );
        }
        for good in [1e-3, 1.0 / 3.0, 0.5] {
            c.law = MotionLaw::TrapezoidalVelocity {
                accel_fraction: good,
            };
            assert_eq!(c.validate(), Ok(()), "{good}");
        }
    }

    #[test]
    fn too_short_a_cycle_is_rejected() {
        for bad in [0.0, -1.0, 0.04, f64::NAN] {
            assert!(matches!(
                AdeptCycle::new(bad),
                Err(TrajectoryError::CycleTime { .. })
            ));
        }
    }
}
