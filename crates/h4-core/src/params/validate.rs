//! Validation of [`Params`]: every field finite and inside a physical range, a sane arm range,
//! a reachable home.

use core::ops::RangeInclusive;

use super::Params;
use crate::kinematics::{IkError, Robot, WorkingMode};

/// A parameter set that cannot describe a working H4. Each names the field and the value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamsError {
    #[error("{field} must be a finite number, got {value:?}")]
    NotFinite { field: &'static str, value: f64 },
    #[error("{field} must be in [{min:?}, {max:?}], got {value:?}")]
    OutOfRange {
        field: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error("arm range [{min_deg:.1}°, {max_deg:.1}°] is not sane: {reason}")]
    ArmRange {
        min_deg: f64,
        max_deg: f64,
        reason: &'static str,
    },
    #[error("home pose is not reachable")]
    UnreachableHome(#[source] IkError),
    #[error("parameter file is not valid JSON for H4 parameters: {0}")]
    Json(String),
    #[error("parameter file is over {max_bytes} bytes (the defaults take about 1 kB)")]
    TooLong { max_bytes: usize },
}

/// Lengths (m) a lab-sized H4 can have: 1 mm to 10 m.
const LENGTH_M: RangeInclusive<f64> = 1e-3..=10.0;
/// Offsets (m) that may be zero.
const OFFSET_M: RangeInclusive<f64> = 0.0..=10.0;
/// Home position coordinates (m).
const POSITION_M: RangeInclusive<f64> = -10.0..=10.0;
/// Angles (rad): ±180°.
const ANGLE_RAD: RangeInclusive<f64> = -std::f64::consts::PI..=std::f64::consts::PI;
/// Inertias that must be positive (kg·m²).
const INERTIA_KGM2: RangeInclusive<f64> = 1e-8..=100.0;
/// Masses that may be zero (kg).
const MASS_KG: RangeInclusive<f64> = 0.0..=1_000.0;

impl super::Limits {
    /// Torque limits a motor may have (N·m).
    pub const MAX_TORQUE_RANGE_NM: RangeInclusive<f64> = 1e-3..=1e4;
}

/// `value` is finite and inside `range`.
pub(crate) fn check_in(
    field: &'static str,
    value: f64,
    range: &RangeInclusive<f64>,
) -> Result<(), ParamsError> {
    if !value.is_finite() {
        return Err(ParamsError::NotFinite { field, value });
    }
    if !range.contains(&value) {
        return Err(ParamsError::OutOfRange {
            field,
            value,
            min: *range.start(),
            max: *range.end(),
        });
    }
    Ok(())
}

impl Params {
    /// Validates the parameters; see [`ParamsError`].
    pub fn validate(&self) -> Result<(), ParamsError> {
        self.validate_with(&Robot::new_unchecked(self.clone()))
    }

    /// Every field with the range it must lie in.
    fn bounded_fields(&self) -> [(&'static str, f64, RangeInclusive<f64>); 32] {
        let g = &self.geometry;
        let i = &self.inertia;
        let l = &self.limits;
        let f = &self.friction;
        [
            ("geometry.motor_radius_m", g.motor_radius_m, LENGTH_M),
            ("geometry.arm_length_m", g.arm_length_m, LENGTH_M),
            ("geometry.rod_length_m", g.rod_length_m, LENGTH_M),
            ("geometry.rod_spacing_m", g.rod_spacing_m, 0.0..=1.0),
            ("geometry.rod_diameter_m", g.rod_diameter_m, 0.0..=0.2),
            (
                "geometry.lateral_bar_diameter_m",
                g.lateral_bar_diameter_m,
                0.0..=0.5,
            ),
            ("geometry.joint_offset_m", g.joint_offset_m, OFFSET_M),
            (
                "geometry.attachment_offset_m",
                g.attachment_offset_m,
                OFFSET_M,
            ),
            ("geometry.tool_ratio", g.tool_ratio, 0.01..=100.0),
            ("geometry.home.position.x", g.home.position.x, POSITION_M),
            ("geometry.home.position.y", g.home.position.y, POSITION_M),
            ("geometry.home.position.z", g.home.position.z, POSITION_M),
            ("geometry.home.alpha_rad", g.home.alpha_rad, ANGLE_RAD),
            ("inertia.arm_inertia_kgm2", i.arm_inertia_kgm2, INERTIA_KGM2),
            ("inertia.arm_mass_kg", i.arm_mass_kg, MASS_KG),
            ("inertia.rod_pipe_mass_kg", i.rod_pipe_mass_kg, MASS_KG),
            ("inertia.rod_ring_mass_kg", i.rod_ring_mass_kg, MASS_KG),
            (
                "inertia.motor_inertia_kgm2",
                i.motor_inertia_kgm2,
                INERTIA_KGM2,
            ),
            (
                "inertia.central_bar_mass_kg",
                i.central_bar_mass_kg,
                1e-4..=1_000.0,
            ),
            (
                "inertia.central_bar_inertia_kgm2",
                i.central_bar_inertia_kgm2,
                INERTIA_KGM2,
            ),
            (
                "inertia.lateral_bar_mass_kg",
                i.lateral_bar_mass_kg,
                MASS_KG,
            ),
            ("inertia.payload_kg", i.payload_kg, 0.0..=100.0),
            (
                "inertia.payload_inertia_kgm2",
                i.payload_inertia_kgm2,
                0.0..=10.0,
            ),
            ("inertia.gravity_m_s2", i.gravity_m_s2, 0.0..=100.0),
            ("limits.arm_min_rad", l.arm_min_rad, ANGLE_RAD),
            ("limits.arm_max_rad", l.arm_max_rad, ANGLE_RAD),
            (
                "limits.ball_joint_max_tilt_rad",
                l.ball_joint_max_tilt_rad,
                0.0..=std::f64::consts::FRAC_PI_2,
            ),
            (
                "limits.max_torque_nm",
                l.max_torque_nm,
                super::Limits::MAX_TORQUE_RANGE_NM,
            ),
            ("limits.rated_speed_rad_s", l.rated_speed_rad_s, 1e-3..=1e4),
            (
                "friction.viscous_nm_per_rad_s",
                f.viscous_nm_per_rad_s,
                0.0..=100.0,
            ),
            ("friction.coulomb_nm", f.coulomb_nm, 0.0..=100.0),
            (
                "friction.coulomb_smoothing_rad_s",
                f.coulomb_smoothing_rad_s,
                1e-4..=100.0,
            ),
        ]
    }

    pub(crate) fn validate_with(&self, robot: &Robot) -> Result<(), ParamsError> {
        let fields = self.bounded_fields();
        // Non-finite first, so a NaN anywhere is named as such rather than as out of range.
        if let Some((field, value, _)) = fields.iter().find(|(_, v, _)| !v.is_finite()) {
            return Err(ParamsError::NotFinite {
                field,
                value: *value,
            });
        }
        for (field, value, range) in &fields {
            check_in(field, *value, range)?;
        }
        let l = &self.limits;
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
        robot
            .inverse_kinematics(&self.geometry.home, WorkingMode::ELBOW_OUT)
            .map_err(ParamsError::UnreachableHome)?;
        Ok(())
    }

    /// The longest parameter file [`Params::from_json`] reads (bytes).
    pub const MAX_JSON_BYTES: usize = 64 * 1024;

    /// Parses parameters from JSON (missing fields take their defaults) and validates them.
    /// Every group is an object with named fields: serde alone would also read a group from
    /// an array, by position.
    #[cfg(feature = "serde")]
    pub fn from_json(text: &str) -> Result<Self, ParamsError> {
        if text.len() > Self::MAX_JSON_BYTES {
            return Err(ParamsError::TooLong {
                max_bytes: Self::MAX_JSON_BYTES,
            });
        }
        let json = |e: serde_json::Error| ParamsError::Json(e.to_string());
        let given: serde_json::Value = serde_json::from_str(text).map_err(json)?;
        let defaults = serde_json::to_value(Self::default()).map_err(json)?;
        require_named_fields(&given, &defaults, "the file")?;
        let params: Self = serde_json::from_str(text).map_err(json)?;
        params.validate()?;
        Ok(params)
    }

    /// Pretty JSON of the parameters.
    #[cfg(feature = "serde")]
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// `given` is an object wherever `shape` (the defaults) is one, at every depth; `place` names
/// where in the file `given` sits. Fields `shape` lacks are left to serde's unknown-field error.
#[cfg(feature = "serde")]
fn require_named_fields(
    given: &serde_json::Value,
    shape: &serde_json::Value,
    place: &str,
) -> Result<(), ParamsError> {
    let serde_json::Value::Object(fields) = shape else {
        return Ok(());
    };
    let serde_json::Value::Object(given_fields) = given else {
        return Err(ParamsError::Json(format!(
            "{place} must be an object with named fields, like `h4 params` prints"
        )));
    };
    given_fields
        .iter()
        .try_for_each(|(name, value)| match fields.get(name) {
            Some(field_shape) => {
                require_named_fields(value, field_shape, &format!("field `{name}`"))
            }
            None => Ok(()),
        })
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
        let e = Params::from_json(r#"{"limits": {"torque": 3}}"#).unwrap_err();
        assert!(e.to_string().contains("torque"), "{e}");
    }

    #[test]
    fn groups_given_as_arrays_are_refused() {
        for text in [
            "[]",
            "[[0.3, 0.5]]",
            r#"{"geometry": [0.2, 0.26]}"#,
            "7",
            r#""x""#,
        ] {
            let e = Params::from_json(text).unwrap_err();
            assert!(
                e.to_string()
                    .contains("must be an object with named fields"),
                "{text}: {e}"
            );
        }
        let e = Params::from_json(r#"{"geometry": [0.2]}"#).unwrap_err();
        assert!(e.to_string().contains("`geometry`"), "{e}");
        // Arrays where the defaults have one (the home position) still parse.
        let home = Params::default().geometry.home.position;
        let text = format!(
            r#"{{"geometry": {{"home": {{"position": [{}, {}, {}], "alpha_rad": 0}}}}}}"#,
            home.x, home.y, home.z
        );
        assert_eq!(
            Params::from_json(&text).map(|p| p.geometry.home.position),
            Ok(home)
        );
    }

    #[test]
    fn a_file_over_the_limit_is_refused_before_parsing() {
        let mut text = Params::default().to_json();
        assert!(Params::from_json(&text).is_ok());
        text.push_str(&" ".repeat(Params::MAX_JSON_BYTES));
        assert_eq!(
            Params::from_json(&text),
            Err(ParamsError::TooLong {
                max_bytes: Params::MAX_JSON_BYTES
            })
        );
    }

    #[test]
    fn huge_and_tiny_values_are_out_of_range_not_accepted() {
        let e = Params::from_json(r#"{"geometry": {"arm_length_m": 1e308}}"#).unwrap_err();
        assert!(
            matches!(
                e,
                ParamsError::OutOfRange {
                    field: "geometry.arm_length_m",
                    ..
                }
            ),
            "{e}"
        );
        let e = Params::from_json(r#"{"inertia": {"motor_inertia_kgm2": 1e-300}}"#).unwrap_err();
        assert!(e.to_string().contains("motor_inertia"), "{e}");
    }

    #[test]
    fn gains_report_their_range() {
        let gains = crate::Gains {
            sample_period_s: 0.5,
            ..crate::Gains::PAPER
        };
        let e = gains.validate().unwrap_err();
        assert!(e.to_string().contains("must be in [0.0001, 0.02]"), "{e}");
    }

    #[test]
    fn unreachable_home_is_rejected() {
        let mut p = Params::default();
        p.geometry.home.position.z = -2.0;
        assert!(matches!(p.validate(), Err(ParamsError::UnreachableHome(_))));
    }
}
