//! Plate trajectories: the Adept cycle, point-to-point moves, and their joint-space references.

mod adept;
mod joint_reference;
mod law;
mod point_to_point;

pub use adept::AdeptCycle;
pub use joint_reference::{JointReference, ReferenceError};
pub use law::MotionLaw;
pub use point_to_point::PointToPoint;

use glam::DVec4;

use crate::pose::PlatePose;

/// Desired plate motion at one instant: X, Ẋ, Ẍ (4-vectors x, y, z, α).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CartesianSample {
    pub pose: PlatePose,
    pub velocity: DVec4,
    pub acceleration: DVec4,
}

impl CartesianSample {
    /// At rest at a pose.
    pub fn at_rest(pose: PlatePose) -> Self {
        Self {
            pose,
            velocity: DVec4::ZERO,
            acceleration: DVec4::ZERO,
        }
    }
}

/// A trajectory parameter that cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum TrajectoryError {
    #[error("cycle time must be longer than the two dwells ({min_s:?} s) and at most {max_s:?} s, got {value_s:?} s")]
    CycleTime {
        value_s: f64,
        min_s: f64,
        max_s: f64,
    },
    #[error("{field} must be finite and in range, got {value:?}")]
    Invalid { field: &'static str, value: f64 },
    #[error("the plate's turn must be under ±{limit_deg:.0}° (α = ±90° is the parallel singularity), got {value_deg:.1}°")]
    Rotation { value_deg: f64, limit_deg: f64 },
}

/// What the plate is asked to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlateTrajectory {
    /// Stay at a pose.
    Hold(PlatePose),
    /// The Adept cycle, repeated when the time runs past one cycle.
    Adept(AdeptCycle),
    /// A rest-to-rest move, then hold at its end.
    Move(PointToPoint),
}

/// t within the cycle [0, T): t itself during the first pass (no remainder to take).
fn time_in_cycle(t_s: f64, cycle_time_s: f64) -> f64 {
    if (0.0..cycle_time_s).contains(&t_s) {
        t_s
    } else {
        t_s.rem_euclid(cycle_time_s)
    }
}

impl PlateTrajectory {
    /// Length of one pass (a cycle, a move; zero for a hold).
    pub fn duration_s(&self) -> f64 {
        match self {
            Self::Hold(_) => 0.0,
            Self::Adept(a) => a.cycle_time_s(),
            Self::Move(m) => m.duration_s(),
        }
    }

    /// Checks what a trajectory's own constructor cannot: an Adept cycle's public fields (a
    /// negative dwell would break [`Self::pose_span_s`]'s claim, for one). A move and a hold are
    /// checked when built.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        match self {
            Self::Adept(a) => a.validate(),
            Self::Hold(_) | Self::Move(_) => Ok(()),
        }
    }

    /// The first part of a pass that holds every pose of the pass (s): all of a move, the
    /// Adept cycle's outgoing half ([`AdeptCycle::outgoing_pass_s`]: the return retraces it;
    /// for a cycle that [`Self::validate`] accepts).
    pub fn pose_span_s(&self) -> f64 {
        match self {
            Self::Hold(_) => 0.0,
            Self::Adept(a) => a.outgoing_pass_s(),
            Self::Move(m) => m.duration_s(),
        }
    }

    /// Desired X, Ẋ, Ẍ at time t. The Adept cycle repeats; a move holds its end pose.
    pub fn sample(&self, t_s: f64) -> CartesianSample {
        match self {
            Self::Hold(p) => CartesianSample::at_rest(*p),
            Self::Adept(a) => a.sample(time_in_cycle(t_s, a.cycle_time_s())),
            Self::Move(m) => m.sample(t_s),
        }
    }

    /// Start pose (t = 0).
    pub fn start(&self) -> PlatePose {
        self.sample(0.0).pose
    }
}
