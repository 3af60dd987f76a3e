//! The motor driver's velocity servo and the three controllers of the paper (§5.2).

mod gains;
mod stability;

pub use gains::Gains;
pub use stability::{
    axis_loop_stability, sampled_loop_stability, sampled_loop_stability_at, CommandTiming,
    InstabilityCause, LoopStability, LoopVerdict, StabilityError, MARGINAL_RINGING_RATIO,
};

use glam::DVec4;

/// Which velocity command the controller sends the drivers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ControllerKind {
    /// θ̇_com = Kp(θd − θ) + Kd(θ̇d − θ̇), eq. (7).
    Pd,
    /// PD plus θ̇_ff(t) = θ̇d(t + ΔT), eq. (8–9).
    PdFeedForward,
    /// PD + feed-forward + Kv⁻¹τd from the simplified model, eq. (10).
    #[default]
    Dynamic,
}

impl ControllerKind {
    pub const ALL: [Self; 3] = [Self::Pd, Self::PdFeedForward, Self::Dynamic];

    /// Short name, as in the CLI: `pd`, `pd-ff`, `dynamic`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Pd => "pd",
            Self::PdFeedForward => "pd-ff",
            Self::Dynamic => "dynamic",
        }
    }

    /// Human label: "PD", "PD + FF", "Dynamic".
    pub fn label(self) -> &'static str {
        match self {
            Self::Pd => "PD",
            Self::PdFeedForward => "PD + FF",
            Self::Dynamic => "Dynamic",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    fn uses_feed_forward(self) -> bool {
        !matches!(self, Self::Pd)
    }
}

/// What a controller sees at a sample instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerInput {
    pub theta_d: DVec4,
    pub theta_dot_d: DVec4,
    /// θ̇d(t + ΔT), the feed-forward of eq. (9).
    pub theta_dot_d_next: DVec4,
    /// τd from the simplified model on the desired trajectory.
    pub torque_d: DVec4,
    pub theta: DVec4,
    pub theta_dot: DVec4,
}

/// Velocity command θ̇_com of eqs. (7), (8) and (10).
pub fn velocity_command(kind: ControllerKind, gains: &Gains, input: &ControllerInput) -> DVec4 {
    let pd = gains.kp_per_s * (input.theta_d - input.theta)
        + gains.kd * (input.theta_dot_d - input.theta_dot);
    let ff = if kind.uses_feed_forward() {
        input.theta_dot_d_next
    } else {
        DVec4::ZERO
    };
    let dynamic = if kind == ControllerKind::Dynamic {
        input.torque_d / gains.kv_nm_per_rad_s
    } else {
        DVec4::ZERO
    };
    dynamic + ff + pd
}

/// Driver output: τ = Kv(θ̇_com − θ̇), eq. (6), clipped to ±limit when saturation is on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoOutput {
    pub torque: DVec4,
    /// Motors whose torque was clipped.
    pub saturated: [bool; 4],
}

/// The velocity servo in the motor drivers, eq. (6).
pub fn servo_torque(
    kv_nm_per_rad_s: f64,
    command: DVec4,
    theta_dot: DVec4,
    limit_nm: Option<f64>,
) -> ServoOutput {
    let raw = kv_nm_per_rad_s * (command - theta_dot);
    match limit_nm {
        None => ServoOutput {
            torque: raw,
            saturated: [false; 4],
        },
        Some(l) => ServoOutput {
            torque: raw.clamp(DVec4::splat(-l), DVec4::splat(l)),
            saturated: raw.abs().cmpgt(DVec4::splat(l)).into(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn servo_clips_and_flags() {
        let out = servo_torque(
            11.0,
            DVec4::new(2.0, 0.0, 0.0, -2.0),
            DVec4::ZERO,
            Some(14.0),
        );
        assert_eq!(out.torque, DVec4::new(14.0, 0.0, 0.0, -14.0));
        assert_eq!(out.saturated, [true, false, false, true]);
        let free = servo_torque(11.0, DVec4::splat(2.0), DVec4::ZERO, None);
        assert_eq!(free.torque, DVec4::splat(22.0));
    }

    #[test]
    fn commands_add_up_as_in_eq_10() {
        let g = Gains::PAPER;
        let input = ControllerInput {
            theta_d: DVec4::splat(0.01),
            theta_dot_d: DVec4::splat(1.0),
            theta_dot_d_next: DVec4::splat(1.1),
            torque_d: DVec4::splat(2.2),
            theta: DVec4::ZERO,
            theta_dot: DVec4::splat(0.8),
        };
        let pd = velocity_command(ControllerKind::Pd, &g, &input);
        assert!((pd.x - (1.0 + 0.5)).abs() < 1e-12);
        let ff = velocity_command(ControllerKind::PdFeedForward, &g, &input);
        assert!((ff.x - (1.5 + 1.1)).abs() < 1e-12);
        let dy = velocity_command(ControllerKind::Dynamic, &g, &input);
        assert!((dy.x - (2.6 + 0.2)).abs() < 1e-12);
    }
}
