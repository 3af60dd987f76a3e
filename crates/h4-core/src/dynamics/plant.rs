//! The high-fidelity plant (our stand-in for the paper's ADAMS model).
//!
//! Generalised coordinates θ; every body's velocity is linear in θ̇, so Kane's equations give
//! M(θ)θ̈ + q(θ, θ̇) = τ + Q_g(θ) − τ_friction. Each rod is a uniform pipe between B_i and C_i
//! (kinetic energy m/6·(|v_B|² + v_B·v_C + |v_C|²), spin ignored) with a joint ring at each end;
//! the arms carry their gravity with the centre of mass at L/2.

use glam::{DMat4, DVec3, DVec4};

use super::{joint_map, joint_map_transpose, MotionKinematics, PlateMass};
use crate::kinematics::{Configuration, LEG_JOINT};
use crate::linalg::{self, PositiveDefiniteInverse};
use crate::params::Params;

/// How the rods' mass is represented.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RodMassModel {
    /// Pipe mass spread uniformly along the rod, rings at the ends (the plant default).
    #[default]
    Distributed,
    /// Each rod's mass split half and half between its ends (the paper's simplification).
    Lumped,
}

/// Switches of the plant model.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct PlantOptions {
    pub rod_mass: RodMassModel,
    /// Gravity on the arms and on the masses at the elbows (left out by eq. 4).
    pub arm_gravity: bool,
    /// Motor friction from [`crate::Friction`].
    pub friction: bool,
}

impl Default for PlantOptions {
    fn default() -> Self {
        Self {
            rod_mass: RodMassModel::Distributed,
            arm_gravity: true,
            friction: true,
        }
    }
}

impl PlantOptions {
    /// The plant reduced to the paper's simplified model: lumped rods, no arm gravity, no
    /// friction.
    pub const SIMPLIFIED: Self = Self {
        rod_mass: RodMassModel::Lumped,
        arm_gravity: false,
        friction: false,
    };
}

/// Why the plant could not be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum PlantError {
    #[error("the mass matrix is not positive definite (the robot is at a singularity)")]
    SingularMassMatrix,
}

/// Kinetic and potential energy (J); potential measured from z = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    pub kinetic_j: f64,
    pub potential_j: f64,
}

impl Energy {
    pub fn total_j(&self) -> f64 {
        self.kinetic_j + self.potential_j
    }
}

/// Mass distribution of the plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant {
    /// i_arm + i_mot per motor.
    rotor_inertia: f64,
    arm_mass: f64,
    /// Per leg: Kane mass coefficients of the rod pair, elbow–elbow, elbow–plate, plate–plate.
    m_bb: f64,
    m_bc: f64,
    m_cc: f64,
    /// Per leg: rod weight carried at each end (rings plus half the pipes).
    end_weight: f64,
    lateral_mass: f64,
    plate_mass: f64,
    plate_inertia: f64,
    gravity: f64,
    viscous: f64,
    coulomb: f64,
    coulomb_smoothing: f64,
    options: PlantOptions,
}

impl Plant {
    pub fn new(params: &Params, options: PlantOptions) -> Self {
        let i = &params.inertia;
        let pipe = 2.0 * i.rod_pipe_mass_kg;
        let ring = 2.0 * i.rod_ring_mass_kg;
        let (m_bb, m_bc, m_cc) = match options.rod_mass {
            RodMassModel::Distributed => (ring + pipe / 3.0, pipe / 6.0, ring + pipe / 3.0),
            RodMassModel::Lumped => (ring + pipe / 2.0, 0.0, ring + pipe / 2.0),
        };
        let friction = &params.friction;
        Self {
            rotor_inertia: i.arm_inertia_kgm2 + i.motor_inertia_kgm2,
            arm_mass: i.arm_mass_kg,
            m_bb,
            m_bc,
            m_cc,
            end_weight: ring + pipe / 2.0,
            lateral_mass: i.lateral_bar_mass_kg,
            plate_mass: i.plate_mass_kg(),
            plate_inertia: i.plate_inertia_kgm2(),
            gravity: i.gravity_m_s2,
            viscous: if options.friction {
                friction.viscous_nm_per_rad_s
            } else {
                0.0
            },
            coulomb: if options.friction {
                friction.coulomb_nm
            } else {
                0.0
            },
            coulomb_smoothing: friction.coulomb_smoothing_rad_s,
            options,
        }
    }

    pub fn options(&self) -> PlantOptions {
        self.options
    }

    /// Mass on each joint D_k from the plate side of its legs and its lateral bar.
    fn joint_masses(&self) -> [f64; 2] {
        let mut m = [self.lateral_mass; 2];
        for k in LEG_JOINT {
            m[k] += self.m_cc;
        }
        m
    }

    /// M(θ) and q(θ, θ̇) − Q_g(θ): M·θ̈ + q − Q_g = τ − τ_friction.
    pub fn mass_matrix_and_bias(&self, motion: &MotionKinematics<'_>) -> (DMat4, DVec4) {
        (
            self.mass_matrix(motion.configuration, &motion.jacobian),
            self.bias(motion),
        )
    }

    /// M(θ), from the configuration and its J alone.
    #[inline(always)]
    fn mass_matrix(&self, cfg: &Configuration, j: &DMat4) -> DMat4 {
        let masses = self.joint_masses();
        let plate = PlateMass::new(
            &cfg.joint_offsets,
            masses,
            self.plate_mass,
            self.plate_inertia,
        );
        // M = JᵀPJ + m_bc(JᵀW + WᵀJ) + D. JᵀPJ is the plate side. For distributed rods, the
        // cross terms Σ_i m_bc(q_i e_iᵀ + e_i q_iᵀ) with q_i = (T_kJ)ᵀ∂B_i/∂θ_i = JᵀW_i, W's
        // column i being T_kᵀ∂B_i/∂θ_i. D, diagonal: the rotors and the rods' elbow mass. With
        // V = ½PJ + m_bc·W, M = JᵀV + (JᵀV)ᵀ + D: one product, and M exactly symmetric.
        let tangents = &cfg.elbow_tangents;
        let v = DMat4::from_cols_array_2d(&std::array::from_fn(|i| {
            let w = joint_map_transpose(cfg.joint_offsets[LEG_JOINT[i]], tangents[i]);
            (0.5 * plate.times(j.col(i)) + self.m_bc * w).to_array()
        }));
        // Jᵀ·V column by column: glam's matrix product is not always inlined here.
        let jt = j.transpose();
        let half = DMat4::from_cols(jt * v.x_axis, jt * v.y_axis, jt * v.z_axis, jt * v.w_axis);
        half + half.transpose()
            + linalg::diag(DVec4::from_array(
                tangents.map(|t| self.rotor_inertia + self.m_bb * t.length_squared()),
            ))
    }

    /// q(θ, θ̇) − Q_g(θ): the velocity-product and gravity terms.
    #[inline(always)]
    fn bias(&self, motion: &MotionKinematics<'_>) -> DVec4 {
        let cfg = motion.configuration;
        let g = DVec3::new(0.0, 0.0, -self.gravity);
        let masses = self.joint_masses();
        // Bias acceleration of D_k (θ̈ = 0): T_k·J̇θ̇ − α̇²r_k.
        let alpha_dot = motion.twist.w;
        let joint_acc = cfg
            .joint_offsets
            .map(|r| joint_map(r, motion.twist_rate_bias) - alpha_dot * alpha_dot * r);
        // Plate-space force of inertial bias minus gravity, mapped by Jᵀ at the end.
        let mut w = DVec4::new(
            self.plate_mass * (motion.twist_rate_bias.x - g.x),
            self.plate_mass * (motion.twist_rate_bias.y - g.y),
            self.plate_mass * (motion.twist_rate_bias.z - g.z),
            self.plate_inertia * motion.twist_rate_bias.w,
        );
        for k in 0..2 {
            // Lateral bar and plate-side rod mass: inertia; plate-side rod weight: gravity.
            let weight = self.lateral_mass + 2.0 * self.end_weight;
            w += joint_map_transpose(cfg.joint_offsets[k], masses[k] * joint_acc[k] - weight * g);
        }
        let mut joint_bias = DVec4::ZERO;
        let elbow_gravity = if self.options.arm_gravity { 1.0 } else { 0.0 };
        for i in 0..4 {
            let k = LEG_JOINT[i];
            let r = cfg.joint_offsets[k];
            let tangent = cfg.elbow_tangents[i];
            let td = motion.theta_dot[i];
            // Elbow bias acceleration θ̇²·∂²B/∂θ² = −θ̇²(B − A), perpendicular to the tangent.
            let elbow_acc = -td * td * cfg.arms[i];
            if self.m_bc != 0.0 {
                joint_bias[i] += self.m_bc * tangent.dot(joint_acc[k]);
                w += joint_map_transpose(r, self.m_bc * elbow_acc);
            }
            // Gravity on the arm (centre at L/2) and on the rod weight at the elbow.
            let lever = (0.5 * self.arm_mass + self.end_weight) * elbow_gravity;
            joint_bias[i] -= lever * tangent.dot(g);
        }
        joint_bias + motion.transpose_map(w)
    }

    /// Motor friction torque opposing θ̇: viscous plus tanh-smoothed Coulomb.
    pub fn friction_torque(&self, theta_dot: DVec4) -> DVec4 {
        if self.viscous == 0.0 && self.coulomb == 0.0 {
            return DVec4::ZERO;
        }
        let eps = self.coulomb_smoothing.max(f64::MIN_POSITIVE);
        DVec4::from_array(
            theta_dot
                .to_array()
                .map(|w| self.viscous * w + self.coulomb * (w / eps).tanh()),
        )
    }

    /// θ̈ from the motor torques τ and an external plate wrench.
    pub fn forward_dynamics(
        &self,
        motion: &MotionKinematics<'_>,
        torque: DVec4,
        external_wrench: DVec4,
    ) -> Result<DVec4, PlantError> {
        let mass_inverse = self.inverse_mass_matrix(motion.configuration, &motion.jacobian)?;
        Ok(self.acceleration(motion, &mass_inverse, torque, external_wrench))
    }

    /// M(θ)⁻¹, for every θ̈ at this configuration.
    #[inline]
    pub(crate) fn inverse_mass_matrix(
        &self,
        cfg: &Configuration,
        j: &DMat4,
    ) -> Result<PositiveDefiniteInverse, PlantError> {
        PositiveDefiniteInverse::new(&self.mass_matrix(cfg, j))
            .ok_or(PlantError::SingularMassMatrix)
    }

    /// [`Self::forward_dynamics`] with M(θ)⁻¹ of `motion`'s configuration already at hand.
    #[inline(always)]
    pub(crate) fn acceleration(
        &self,
        motion: &MotionKinematics<'_>,
        mass_inverse: &PositiveDefiniteInverse,
        torque: DVec4,
        external_wrench: DVec4,
    ) -> DVec4 {
        let rhs = torque - self.bias(motion) - self.friction_torque(motion.theta_dot)
            + motion.transpose_map(external_wrench);
        mass_inverse.solve(rhs)
    }

    /// Torques that hold or move the robot with θ̈ (inverse dynamics of the plant).
    pub fn inverse_dynamics(&self, motion: &MotionKinematics<'_>, theta_ddot: DVec4) -> DVec4 {
        let (m, bias) = self.mass_matrix_and_bias(motion);
        m * theta_ddot + bias + self.friction_torque(motion.theta_dot)
    }

    /// Kinetic energy ½θ̇ᵀMθ̇ and potential energy of all bodies.
    pub fn energy(&self, motion: &MotionKinematics<'_>) -> Energy {
        let (m, _) = self.mass_matrix_and_bias(motion);
        let kinetic_j = 0.5 * motion.theta_dot.dot(m * motion.theta_dot);
        let cfg = motion.configuration;
        let g = self.gravity;
        let elbow = if self.options.arm_gravity { 1.0 } else { 0.0 };
        let mut potential_j = self.plate_mass * g * cfg.pose.position.z;
        for r in cfg.joint_offsets {
            let z = cfg.pose.position.z + r.z;
            potential_j += (self.lateral_mass + 2.0 * self.end_weight) * g * z;
        }
        for i in 0..4 {
            let b = cfg.elbows[i];
            let a_z = b.z - cfg.arms[i].z;
            potential_j +=
                elbow * g * (self.arm_mass * (a_z + 0.5 * cfg.arms[i].z) + self.end_weight * b.z);
        }
        Energy {
            kinetic_j,
            potential_j,
        }
    }
}
