//! Summary metrics of a run, accumulated step by step.

use glam::{DVec3, DVec4};

use super::StepRecord;

/// Tracking and effort figures over a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Metrics {
    /// max |θd − θ| per motor (rad).
    pub max_joint_error_rad: [f64; 4],
    /// RMS of θd − θ per motor (rad).
    pub rms_joint_error_rad: [f64; 4],
    /// max |Xd − X| per axis x, y, z (m).
    pub max_plate_error_m: [f64; 3],
    /// max |τ| per motor (N·m).
    pub peak_torque_nm: [f64; 4],
    /// Fraction of steps in which any motor was at its torque limit.
    pub saturated_fraction: f64,
    /// max |θ̇| over the motors (rad/s).
    pub peak_speed_rad_s: f64,
    /// Fraction of steps in which any motor exceeded the rated speed.
    pub over_speed_fraction: f64,
    /// max closure error (m).
    pub max_closure_error_m: f64,
    /// Simulated time covered (s).
    pub simulated_s: f64,
    #[cfg_attr(feature = "serde", serde(skip))]
    sum_sq_error: [f64; 4],
    #[cfg_attr(feature = "serde", serde(skip))]
    steps: u64,
    #[cfg_attr(feature = "serde", serde(skip))]
    saturated_steps: u64,
    #[cfg_attr(feature = "serde", serde(skip))]
    over_speed_steps: u64,
    #[cfg_attr(feature = "serde", serde(skip))]
    start_s: Option<f64>,
}

fn max4(a: [f64; 4], b: DVec4) -> [f64; 4] {
    std::array::from_fn(|i| a[i].max(b[i].abs()))
}

impl Metrics {
    /// Adds one step; `rated_speed_rad_s` flags over-speed.
    pub fn add(&mut self, r: &StepRecord, dt_s: f64, rated_speed_rad_s: f64) {
        let e = r.joint_error();
        self.max_joint_error_rad = max4(self.max_joint_error_rad, e);
        for i in 0..4 {
            self.sum_sq_error[i] += e[i] * e[i];
        }
        let pe: DVec3 = r.plate_error().abs();
        self.max_plate_error_m = std::array::from_fn(|i| self.max_plate_error_m[i].max(pe[i]));
        self.peak_torque_nm = max4(self.peak_torque_nm, r.torque);
        let speed = r.theta_dot.abs().max_element();
        self.peak_speed_rad_s = self.peak_speed_rad_s.max(speed);
        self.max_closure_error_m = self.max_closure_error_m.max(r.closure_error_m);
        self.steps += 1;
        self.saturated_steps += u64::from(r.saturated.iter().any(|s| *s));
        self.over_speed_steps += u64::from(speed > rated_speed_rad_s);
        let start = *self.start_s.get_or_insert(r.t_s - dt_s);
        self.simulated_s = r.t_s - start;
        let n = self.steps as f64;
        self.rms_joint_error_rad = self.sum_sq_error.map(|s| (s / n).sqrt());
        self.saturated_fraction = self.saturated_steps as f64 / n;
        self.over_speed_fraction = self.over_speed_steps as f64 / n;
    }

    /// Steps accumulated.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Largest of the per-motor max joint errors (rad).
    pub fn worst_joint_error_rad(&self) -> f64 {
        self.max_joint_error_rad.into_iter().fold(0.0, f64::max)
    }

    /// Largest RMS motor angle error over the motors (rad).
    pub fn worst_rms_joint_error_rad(&self) -> f64 {
        self.rms_joint_error_rad.into_iter().fold(0.0, f64::max)
    }

    /// Largest plate position error over the axes (m).
    pub fn worst_plate_error_m(&self) -> f64 {
        self.max_plate_error_m.into_iter().fold(0.0, f64::max)
    }

    /// Largest peak torque over the motors (N·m).
    pub fn worst_torque_nm(&self) -> f64 {
        self.peak_torque_nm.into_iter().fold(0.0, f64::max)
    }
}
