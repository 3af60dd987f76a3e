//! Validation of [`Params`]: finite, positive where physical, sane arm range, reachable home.

use super::Params;
use crate::kinematics::{IkError, Robot, WorkingMode};

/// A parameter set that cannot describe a working H4. Each names the field and the value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamsError {
    #[error("{field} must be a finite number, got {value}")]
    NotFinite { field: &'static str, value: f64 },
    #[error("{field} must be greater than zero, got {value}")]
    NotPositive { field: &'static str, value: f64 },
    #[error("{field} must not be negative, got {value}")]
    Negative { field: &'static str, value: f64 },
    #[error("arm range [{min_deg:.1}°, {max_deg:.1}°] is not sane: {reason}")]
    ArmRange {
        min_deg: f64,
        max_deg: f64,
        reason: &'static str,
    },
    #[error("home pose is not reachable: {0}")]
    UnreachableHome(IkError),
    #[error("parameter file is not valid JSON for H4 parameters: {0}")]
    Json(String),
}

impl Params {
    /// Validates the parameters; see [`ParamsError`].
    pub fn validate(&self) -> Result<(), ParamsError> {
        self.validate_with(&Robot::new_unchecked(self.clone()))
    }

    pub(crate) fn validate_with(&self, robot: &Robot) -> Result<(), ParamsError> {
        let g = &self.geometry;
        let i = &self.inertia;
        let l = &self.limits;
        let f = &self.friction;
        let k = &self.gains;
        let positive = [
            ("geometry.motor_radius_m", g.motor_radius_m),
            ("geometry.arm_length_m", g.arm_length_m),
            ("geometry.rod_length_m", g.rod_length_m),
            ("geometry.tool_ratio", g.tool_ratio),
            ("inertia.arm_inertia_kgm2", i.arm_inertia_kgm2),
            ("inertia.motor_inertia_kgm2", i.motor_inertia_kgm2),
            ("inertia.central_bar_mass_kg", i.central_bar_mass_kg),
            (
                "inertia.central_bar_inertia_kgm2",
                i.central_bar_inertia_kgm2,
            ),
            ("limits.max_torque_nm", l.max_torque_nm),
            ("limits.rated_speed_rad_s", l.rated_speed_rad_s),
            (
                "friction.coulomb_smoothing_rad_s",
                f.coulomb_smoothing_rad_s,
            ),
            ("gains.kv_nm_per_rad_s", k.kv_nm_per_rad_s),
            ("gains.sample_period_s", k.sample_period_s),
        ];
        let non_negative = [
            ("geometry.rod_spacing_m", g.rod_spacing_m),
            ("geometry.joint_offset_m", g.joint_offset_m),
            ("geometry.attachment_offset_m", g.attachment_offset_m),
            ("inertia.arm_mass_kg", i.arm_mass_kg),
            ("inertia.rod_pipe_mass_kg", i.rod_pipe_mass_kg),
            ("inertia.rod_ring_mass_kg", i.rod_ring_mass_kg),
            ("inertia.lateral_bar_mass_kg", i.lateral_bar_mass_kg),
            ("inertia.payload_kg", i.payload_kg),
            ("inertia.gravity_m_s2", i.gravity_m_s2),
            ("friction.viscous_nm_per_rad_s", f.viscous_nm_per_rad_s),
            ("friction.coulomb_nm", f.coulomb_nm),
            ("gains.kp_per_s", k.kp_per_s),
            ("gains.kd", k.kd),
        ];
        let finite = [
            ("geometry.home.position.x", g.home.position.x),
            ("geometry.home.position.y", g.home.position.y),
            ("geometry.home.position.z", g.home.position.z),
            ("geometry.home.alpha_rad", g.home.alpha_rad),
            ("limits.arm_min_rad", l.arm_min_rad),
            ("limits.arm_max_rad", l.arm_max_rad),
        ];
        for (field, value) in positive.iter().chain(&non_negative).chain(&finite) {
            if !value.is_finite() {
                return Err(ParamsError::NotFinite {
                    field,
                    value: *value,
                });
            }
        }
        if let Some((field, value)) = positive.iter().find(|(_, v)| *v <= 0.0) {
            return Err(ParamsError::NotPositive {
                field,
                value: *value,
            });
        }
        if let Some((field, value)) = non_negative.iter().find(|(_, v)| *v < 0.0) {
            return Err(ParamsError::Negative {
                field,
                value: *value,
            });
        }
        k.validate()?;
        let range = |reason| ParamsError::ArmRange {
            min_deg: l.arm_min_rad.to_degrees(),
            max_deg: l.arm_max_rad.to_degrees(),
            reason,
        };
        if l.arm_min_rad >= l.arm_max_rad {
            return Err(range("the lower stop must be below the upper stop"));
        }
        if l.arm_max_rad - l.arm_min_rad > std::f64::consts::PI * 1.5 {
            return Err(range("a range over 270° lets the arm hit the base"));
        }
        if l.arm_min_rad < -std::f64::consts::PI || l.arm_max_rad > std::f64::consts::PI {
            return Err(range("stops must lie within ±180°"));
        }
        robot
            .inverse_kinematics(&g.home, WorkingMode::ELBOW_OUT)
            .map_err(ParamsError::UnreachableHome)?;
        Ok(())
    }

    /// Parses parameters from JSON (missing fields take their defaults) and validates them.
    #[cfg(feature = "serde")]
    pub fn from_json(text: &str) -> Result<Self, ParamsError> {
        let params: Self =
            serde_json::from_str(text).map_err(|e| ParamsError::Json(e.to_string()))?;
        params.validate()?;
        Ok(params)
    }

    /// Pretty JSON of the parameters.
    #[cfg(feature = "serde")]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

impl super::Gains {
    /// Gains must be finite, Kp, Kd ≥ 0, Kv > 0 and ΔT in (0, 0.1] s.
    pub fn validate(&self) -> Result<(), ParamsError> {
        let fields = [
            ("gains.kp_per_s", self.kp_per_s, false),
            ("gains.kd", self.kd, false),
            ("gains.kv_nm_per_rad_s", self.kv_nm_per_rad_s, true),
            ("gains.sample_period_s", self.sample_period_s, true),
        ];
        for (field, value, strictly) in fields {
            if !value.is_finite() {
                return Err(ParamsError::NotFinite { field, value });
            }
            if strictly && value <= 0.0 {
                return Err(ParamsError::NotPositive { field, value });
            }
            if value < 0.0 {
                return Err(ParamsError::Negative { field, value });
            }
        }
        if self.sample_period_s > 0.1 {
            return Err(ParamsError::NotPositive {
                field: "gains.sample_period_s (at most 0.1 s)",
                value: self.sample_period_s,
            });
        }
        Ok(())
    }
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;

    #[test]
    fn defaults_round_trip_through_json() {
        let p = Params::default();
        let back = Params::from_json(&p.to_json()).unwrap();
        assert_eq!(p, back);
    }

    #[test]
    fn errors_name_the_field_and_value() {
        let mut p = Params::default();
        p.inertia.central_bar_mass_kg = -1.0;
        let e = p.validate().unwrap_err();
        assert!(e.to_string().contains("inertia.central_bar_mass_kg"), "{e}");
        assert!(e.to_string().contains("-1"), "{e}");
        let e = Params::from_json(r#"{"geometry": {"arm_length_m": "long"}}"#).unwrap_err();
        assert!(matches!(e, ParamsError::Json(_)), "{e}");
        let e = Params::from_json(r#"{"gains": {"kp": 3}}"#).unwrap_err();
        assert!(e.to_string().contains("kp"), "{e}");
    }

    #[test]
    fn unreachable_home_is_rejected() {
        let mut p = Params::default();
        p.geometry.home.position.z = -2.0;
        assert!(matches!(p.validate(), Err(ParamsError::UnreachableHome(_))));
    }
}
