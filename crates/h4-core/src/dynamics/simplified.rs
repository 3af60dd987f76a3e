//! The paper's simplified dynamic model, eq. (4), used by the dynamic controller.
//!
//! Half of each rod's mass goes to the elbow, half to the plate; rods are massless; the arms'
//! own gravity is left out, as in the paper.

use glam::{DMat4, DVec3, DVec4};

use super::{joint_map, joint_map_transpose, MotionKinematics, PlateMass};
use crate::kinematics::{Configuration, SingularityError};
use crate::linalg;
use crate::params::Params;

/// Constants of eq. (4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimplifiedModel {
    /// I_va + i_mot = i_arm + (m_leg/2)·L² + i_mot per motor (kg·m²).
    pub motor_side_inertia_kgm2: f64,
    /// m_bc + payload (kg).
    pub plate_mass_kg: f64,
    /// i_bc (kg·m²).
    pub plate_inertia_kgm2: f64,
    /// M_bl = m_bl + 2·m_leg/2 per lateral bar (kg).
    pub lateral_mass_kg: f64,
    /// g along −z (m/s²).
    pub gravity_m_s2: f64,
}

impl SimplifiedModel {
    pub fn new(params: &Params) -> Self {
        let i = &params.inertia;
        let l = params.geometry.arm_length_m;
        let half_leg = 0.5 * i.leg_mass_kg();
        Self {
            motor_side_inertia_kgm2: i.arm_inertia_kgm2 + half_leg * l * l + i.motor_inertia_kgm2,
            plate_mass_kg: i.plate_mass_kg(),
            plate_inertia_kgm2: i.plate_inertia_kgm2(),
            lateral_mass_kg: i.lateral_bar_mass_kg + 2.0 * half_leg,
            gravity_m_s2: i.gravity_m_s2,
        }
    }

    fn gravity(&self) -> DVec3 {
        DVec3::new(0.0, 0.0, -self.gravity_m_s2)
    }

    /// The plate-space force of eq. (4): M_bc(Ẍ − g) + Σ_k T_kᵀM_bl(p̈_Dk − g) − F_ext, with
    /// p̈_Dk = T_k·Ẍ − α̇²r_k.
    fn plate_force(
        &self,
        configuration: &Configuration,
        twist: DVec4,
        plate_acceleration: DVec4,
        external_wrench: DVec4,
    ) -> DVec4 {
        let g = self.gravity();
        let mut w = DVec4::new(
            self.plate_mass_kg * (plate_acceleration.x - g.x),
            self.plate_mass_kg * (plate_acceleration.y - g.y),
            self.plate_mass_kg * (plate_acceleration.z - g.z),
            self.plate_inertia_kgm2 * plate_acceleration.w,
        );
        for r in configuration.joint_offsets {
            let joint_acc = joint_map(r, plate_acceleration) - twist.w * twist.w * r;
            w += joint_map_transpose(r, self.lateral_mass_kg * (joint_acc - g));
        }
        w - external_wrench
    }

    /// Inverse dynamics τ(θ, θ̇, θ̈), eq. (4).
    pub fn inverse_dynamics(
        &self,
        motion: &MotionKinematics<'_>,
        theta_ddot: DVec4,
        external_wrench: DVec4,
    ) -> DVec4 {
        let plate_acc = motion.jacobian * theta_ddot + motion.twist_rate_bias;
        let w = self.plate_force(
            motion.configuration,
            motion.twist,
            plate_acc,
            external_wrench,
        );
        self.motor_side_inertia_kgm2 * theta_ddot + motion.transpose_map(w)
    }

    /// Torques that produce a given plate motion (X, Ẋ, Ẍ) and the matching θ̈: used for τd of
    /// eq. (10) straight from the Cartesian trajectory.
    pub fn torque_for_plate_motion(
        &self,
        configuration: &Configuration,
        twist: DVec4,
        plate_acceleration: DVec4,
        theta_ddot: DVec4,
        external_wrench: DVec4,
    ) -> Result<DVec4, SingularityError> {
        let w = self.plate_force(configuration, twist, plate_acceleration, external_wrench);
        let jt = configuration.jacobian()?.transpose();
        Ok(self.motor_side_inertia_kgm2 * theta_ddot + jt * w)
    }

    /// I(θ) = I_va + I_m + JᵀM_bcJ + Σ_k (T_kJ)ᵀM_bl(T_kJ), eq. (5).
    pub fn mass_matrix(&self, motion: &MotionKinematics<'_>) -> DMat4 {
        let mx = PlateMass::new(
            &motion.configuration.joint_offsets,
            [self.lateral_mass_kg; 2],
            self.plate_mass_kg,
            self.plate_inertia_kgm2,
        )
        .matrix();
        let j = motion.jacobian;
        linalg::diag(DVec4::splat(self.motor_side_inertia_kgm2)) + j.transpose() * mx * j
    }

    /// h(θ, θ̇) such that τ = I(θ)θ̈ + h: velocity products and gravity (eq. 4 with θ̈ = 0).
    pub fn bias_torque(&self, motion: &MotionKinematics<'_>) -> DVec4 {
        self.inverse_dynamics(motion, DVec4::ZERO, DVec4::ZERO)
    }
}
