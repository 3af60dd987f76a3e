//! Robot, inertia, limit and gain parameters with the defaults of `h4-model.md`.
//!
//! Values marked *paper* come from Choi et al. (2003); the others complete the model and are
//! assumptions the user can edit (see `shared/design/h4-model.md`).

use crate::pose::PlatePose;

/// Everything that defines one simulated H4: geometry, masses, limits and friction. (The
/// controller's gains belong to the run: [`crate::SimConfig`].)
#[derive(Clone, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Params {
    pub geometry: Geometry,
    pub inertia: Inertia,
    pub limits: Limits,
    pub friction: Friction,
}

/// Lengths and the layout of the motors and traveling plate. Metres and radians.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Geometry {
    /// Radius of the motor circle R (assumption: 0.20 m).
    pub motor_radius_m: f64,
    /// Arm length L (paper: 0.26 m).
    pub arm_length_m: f64,
    /// Rod length M (paper: 0.48 m).
    pub rod_length_m: f64,
    /// Spacing of the two rods of a parallelogram along the motor axis (0.06 m). The reduced
    /// model treats each pair as one rod on the pair's centre line; the renderer draws both.
    pub rod_spacing_m: f64,
    /// Diameter of each rod, for interference checks (assumption: 0.011 m, as drawn).
    pub rod_diameter_m: f64,
    /// Diameter of the lateral bars, for interference checks (assumption: 0.022 m).
    pub lateral_bar_diameter_m: f64,
    /// Half length d of the central bar: D1,2 = O_t ± d·u(α) (assumption: 0.07 m).
    pub joint_offset_m: f64,
    /// Offset w of the rod attachments C_i from D_k along y_b (assumption: 0.07 m).
    pub attachment_offset_m: f64,
    /// Tool amplification k: θ_tool = k·α (1 without a gear pair).
    pub tool_ratio: f64,
    /// Home pose of the traveling plate (0, 0, −0.52 m, 0).
    pub home: PlatePose,
}

/// Masses and inertias. kg and kg·m².
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Inertia {
    /// Arm inertia about the motor axis (paper: 2.34e-3 kg·m²).
    pub arm_inertia_kgm2: f64,
    /// Arm mass, centre of mass at L/2 (inferred: uniform bar with that inertia, 0.104 kg).
    pub arm_mass_kg: f64,
    /// Mass of one rod's pipe (paper: 28 g), distributed uniformly along the rod.
    pub rod_pipe_mass_kg: f64,
    /// Mass of one joint ring at each end of a rod (paper: 20 g per rod, 10 g per end).
    pub rod_ring_mass_kg: f64,
    /// Rotor inertia of one motor i_mot (assumption: 5.0e-3 kg·m²; not published).
    pub motor_inertia_kgm2: f64,
    /// Central bar mass m_bc incl. tool and gears. Calibrated to the paper's Fig. 13 torques:
    /// 0.41 kg gives peaks inside ±5 N·m at 0.84 s and above 14 N·m at 0.49 s.
    pub central_bar_mass_kg: f64,
    /// Central bar inertia i_bc about z through O_t (assumption: 4.0e-4 kg·m²).
    pub central_bar_inertia_kgm2: f64,
    /// Mass of each lateral bar m_bl (assumption: 0.08 kg).
    pub lateral_bar_mass_kg: f64,
    /// Payload carried by the tool, added to the central bar (0 kg).
    pub payload_kg: f64,
    /// The payload's own inertia about the vertical through O_t, added to i_bc (0 kg·m²: a
    /// point mass). A 2 kg cylinder 10 cm across: ½·m·r² = 2.5e-3 kg·m².
    pub payload_inertia_kgm2: f64,
    /// Magnitude of gravity along −z_b (9.81 m/s²).
    pub gravity_m_s2: f64,
}

/// Mechanical and motor limits.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Limits {
    /// Lower arm stop (−40°; the paper gives a 130° range).
    pub arm_min_rad: f64,
    /// Upper arm stop (+90°).
    pub arm_max_rad: f64,
    /// Largest tilt of a ball joint out of the plane normal to its stud (assumption: 45°, what common
    /// ball joints allow; the Adept path needs 13°).
    pub ball_joint_max_tilt_rad: f64,
    /// Peak motor torque (paper: 14 N·m, NSK M-SSB014).
    pub max_torque_nm: f64,
    /// Rated motor speed (paper: 3.75 rev/s = 23.56 rad/s).
    pub rated_speed_rad_s: f64,
}

/// Motor friction, off by default.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct Friction {
    /// Viscous coefficient (N·m per rad/s).
    pub viscous_nm_per_rad_s: f64,
    /// Coulomb friction torque (N·m), smoothed over `coulomb_smoothing_rad_s`.
    pub coulomb_nm: f64,
    /// Speed below which Coulomb friction is blended in by tanh (rad/s).
    pub coulomb_smoothing_rad_s: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Self {
            motor_radius_m: 0.20,
            arm_length_m: 0.26,
            rod_length_m: 0.48,
            rod_spacing_m: 0.06,
            rod_diameter_m: 0.011,
            lateral_bar_diameter_m: 0.022,
            joint_offset_m: 0.07,
            attachment_offset_m: 0.07,
            tool_ratio: 1.0,
            home: PlatePose::new(glam::DVec3::new(0.0, 0.0, -0.52), 0.0),
        }
    }
}

impl Default for Inertia {
    fn default() -> Self {
        Self {
            arm_inertia_kgm2: 2.34e-3,
            arm_mass_kg: 0.104,
            rod_pipe_mass_kg: 0.028,
            rod_ring_mass_kg: 0.010,
            motor_inertia_kgm2: 5.0e-3,
            central_bar_mass_kg: 0.41,
            central_bar_inertia_kgm2: 4.0e-4,
            lateral_bar_mass_kg: 0.08,
            payload_kg: 0.0,
            payload_inertia_kgm2: 0.0,
            gravity_m_s2: 9.81,
        }
    }
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            arm_min_rad: (-40.0_f64).to_radians(),
            arm_max_rad: 90.0_f64.to_radians(),
            ball_joint_max_tilt_rad: 45.0_f64.to_radians(),
            max_torque_nm: 14.0,
            rated_speed_rad_s: 3.75 * std::f64::consts::TAU,
        }
    }
}

impl Default for Friction {
    fn default() -> Self {
        Self {
            viscous_nm_per_rad_s: 0.0,
            coulomb_nm: 0.0,
            coulomb_smoothing_rad_s: 0.01,
        }
    }
}

impl Inertia {
    /// Mass of one leg's two rods (pipes and rings): 2 × 48 g by default.
    pub fn leg_mass_kg(&self) -> f64 {
        2.0 * (self.rod_pipe_mass_kg + 2.0 * self.rod_ring_mass_kg)
    }

    /// Central bar mass with the payload.
    pub fn plate_mass_kg(&self) -> f64 {
        self.central_bar_mass_kg + self.payload_kg
    }

    /// Central bar inertia about z with the payload's (i_bc of eq. 4 and the plant).
    pub fn plate_inertia_kgm2(&self) -> f64 {
        self.central_bar_inertia_kgm2 + self.payload_inertia_kgm2
    }
}

mod validate;

pub(crate) use validate::check_in;
pub use validate::ParamsError;
