//! Scenario links: the settings that define a run, encoded in the URL fragment.
//!
//! Format: `#v=1&mode=adept&ctrl=dynamic&kp=100&kd=2.5&kv=11&dt_ms=1&sat=1&payload_kg=0&tc_s=0.84&speed=0.25&loop=1&x=0&y=0&z=-0.52&alpha_deg=0&wm=0&rot_deg=0`
//! (`wm`: working mode 0..15, bit i set when leg i+1 is elbow-in; `rot_deg`: the plate's turn
//! during the Adept transfer), then `&late=0&model_payload=1&law=quintic&corner=0&payload_inertia=0`
//! (commands one sample late; the dynamic model knows the payload; the cycle's motion law and
//! corner rounding; the payload's own inertia in kg·m²), then the kinematics views `&ws=0&ell=0&asm=0&jac=0` (workspace
//! slice, ellipsoids, assembly modes, Jacobian panel) and, while a lesson is open,
//! `&lesson=L.S` (lesson L, step S, from 0).
//! Every key is optional except `v`; a link with an unknown or repeated key, a bad number or an
//! out-of-range value, or longer than [`MAX_LINK_CHARS`], is rejected as a whole, so a
//! half-read scenario never runs.

use h4_core::{ControllerKind, WorkingMode};

use h4_core::Gains;

use crate::settings::{
    LawChoice, LessonProgress, Mode, Settings, CORNER_OVERLAP_RANGE, CYCLE_TIME_RANGE_S,
    PAYLOAD_INERTIA_RANGE_KGM2, PAYLOAD_RANGE_KG, PLAYBACK_SPEED_RANGE, ROTATION_RANGE_DEG,
    TARGET_BOUNDS,
};

/// Version written into links; older or newer links are refused with a notice.
pub const LINK_VERSION: u32 = 1;

/// The longest link read (characters): every link the app writes is under 400.
pub const MAX_LINK_CHARS: usize = 1000;

/// Longest part of a value quoted back in an error (characters).
const MAX_QUOTED_CHARS: usize = 24;

/// Why a link could not be used.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LinkError {
    /// Over [`MAX_LINK_CHARS`] characters.
    TooLong,
    /// No `v=` key, or a version this build does not read.
    Version(String),
    /// A `key=value` pair that is unknown or malformed.
    Field { key: String, reason: String },
}

impl core::fmt::Display for LinkError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::TooLong => write!(
                f,
                "the link is over {MAX_LINK_CHARS} characters, longer than any this app writes"
            ),
            Self::Version(v) if v.is_empty() => write!(f, "the link has no version (v=…)"),
            Self::Version(v) => write!(
                f,
                "the link is for version {v}, this app reads version {LINK_VERSION}"
            ),
            Self::Field { key, reason } => write!(f, "'{}' {reason}", quoted(key)),
        }
    }
}

/// Encodes the scenario part of the settings (not the camera or plot layout).
pub fn encode(s: &Settings) -> String {
    let t = &s.target;
    let mut link = format!(
        "v={LINK_VERSION}&mode={}&ctrl={}&kp={}&kd={}&kv={}&dt_ms={}&sat={}&payload_kg={}&tc_s={}&speed={}&loop={}&x={}&y={}&z={}&alpha_deg={}&wm={}&rot_deg={}",
        s.mode.name(),
        s.controller.name(),
        s.gains.kp_per_s,
        s.gains.kd,
        s.gains.kv_nm_per_rad_s,
        s.gains.sample_period_s * 1e3,
        u8::from(s.saturation),
        s.payload_kg,
        s.cycle_time_s,
        s.playback_speed,
        u8::from(s.looping),
        t.position.x,
        t.position.y,
        t.position.z,
        t.alpha_rad.to_degrees(),
        s.working_mode.index(),
        s.rotation_deg,
    );
    link.push_str(&format!(
        "&late={}&model_payload={}&law={}&corner={}&payload_inertia={}",
        u8::from(s.computation_delay),
        u8::from(s.model_knows_payload),
        s.motion_law.name(),
        s.corner_overlap,
        s.payload_inertia_kgm2
    ));
    let v = &s.views;
    link.push_str(&format!(
        "&ws={}&ell={}&asm={}&jac={}",
        u8::from(v.workspace),
        u8::from(v.ellipsoids),
        u8::from(v.assembly_modes),
        u8::from(v.jacobian)
    ));
    if let Some(l) = s.lesson {
        link.push_str(&format!("&lesson={}.{}", l.lesson, l.step));
    }
    link
}

/// `L.S`: a lesson and a step within it, both small.
fn lesson(key: &str, value: &str) -> Result<LessonProgress, LinkError> {
    let parsed = value
        .split_once('.')
        .and_then(|(l, s)| Some((l.parse::<u8>().ok()?, s.parse::<u8>().ok()?)));
    match parsed {
        Some((l, s)) => Ok(LessonProgress {
            lesson: usize::from(l),
            step: usize::from(s),
        }),
        None => Err(field(
            key,
            format!("must be lesson.step, got '{}'", quoted(value)),
        )),
    }
}

/// `text` as quoted back to the user: at most [`MAX_QUOTED_CHARS`] characters, then "…".
fn quoted(text: &str) -> String {
    match text.char_indices().nth(MAX_QUOTED_CHARS) {
        Some((end, _)) => format!("{}…", &text[..end]),
        None => text.to_owned(),
    }
}

fn field(key: &str, reason: impl Into<String>) -> LinkError {
    LinkError::Field {
        key: key.to_owned(),
        reason: reason.into(),
    }
}

fn number(key: &str, value: &str) -> Result<f64, LinkError> {
    match value.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(field(key, format!("is not a number: '{}'", quoted(value)))),
    }
}

fn in_range(
    key: &str,
    value: &str,
    range: &core::ops::RangeInclusive<f64>,
) -> Result<f64, LinkError> {
    let v = number(key, value)?;
    if range.contains(&v) {
        Ok(v)
    } else {
        Err(field(
            key,
            format!("must be in [{}, {}], got {v}", range.start(), range.end()),
        ))
    }
}

/// A range in seconds as milliseconds.
fn ms(r: core::ops::RangeInclusive<f64>) -> core::ops::RangeInclusive<f64> {
    r.start() * 1e3..=r.end() * 1e3
}

/// A range in radians as degrees.
fn deg(r: &core::ops::RangeInclusive<f64>) -> core::ops::RangeInclusive<f64> {
    r.start().to_degrees()..=r.end().to_degrees()
}

fn working_mode(key: &str, value: &str) -> Result<WorkingMode, LinkError> {
    match value.parse::<u8>() {
        Ok(n) if n < 16 => Ok(WorkingMode::from_index(n)),
        _ => Err(field(
            key,
            format!("must be a working mode 0..15, got '{}'", quoted(value)),
        )),
    }
}

fn flag(key: &str, value: &str) -> Result<bool, LinkError> {
    match value {
        "1" | "true" => Ok(true),
        "0" | "false" => Ok(false),
        _ => Err(field(
            key,
            format!("must be 0 or 1, got '{}'", quoted(value)),
        )),
    }
}

/// Applies a link (the URL fragment, with or without `#`) on top of `base`.
pub fn decode(link: &str, base: &Settings) -> Result<Settings, LinkError> {
    let link = link.trim().trim_start_matches('#');
    if link.chars().count() > MAX_LINK_CHARS {
        return Err(LinkError::TooLong);
    }
    let mut s = base.clone();
    let mut version = None;
    let pairs: Vec<&str> = link.split('&').filter(|p| !p.is_empty()).collect();
    for (k, pair) in pairs.iter().enumerate() {
        let Some((key, value)) = pair.split_once('=') else {
            return Err(field(pair, "has no value"));
        };
        let repeated = pairs[..k]
            .iter()
            .any(|earlier| earlier.split_once('=').is_some_and(|(e, _)| e == key));
        if repeated {
            return Err(field(key, "is given twice"));
        }
        match key {
            "v" => version = Some(value.to_owned()),
            "mode" => {
                s.mode = Mode::from_name(value)
                    .ok_or_else(|| field(key, format!("is not a mode: '{}'", quoted(value))))?;
            }
            "ctrl" => {
                s.controller = ControllerKind::from_name(value).ok_or_else(|| {
                    field(key, format!("is not a controller: '{}'", quoted(value)))
                })?;
            }
            "kp" => s.gains.kp_per_s = in_range(key, value, &Gains::KP_RANGE_PER_S)?,
            "kd" => s.gains.kd = in_range(key, value, &Gains::KD_RANGE)?,
            "kv" => s.gains.kv_nm_per_rad_s = in_range(key, value, &Gains::KV_RANGE_NM_PER_RAD_S)?,
            "dt_ms" => {
                s.gains.sample_period_s =
                    in_range(key, value, &ms(Gains::SAMPLE_PERIOD_RANGE_S))? * 1e-3
            }
            "sat" => s.saturation = flag(key, value)?,
            "late" => s.computation_delay = flag(key, value)?,
            "law" => {
                s.motion_law = LawChoice::from_name(value).ok_or_else(|| {
                    field(
                        key,
                        format!(
                            "must be quintic, cycloidal or trapezoidal, got '{}'",
                            quoted(value)
                        ),
                    )
                })?;
            }
            "corner" => s.corner_overlap = in_range(key, value, &CORNER_OVERLAP_RANGE)?,
            "model_payload" => s.model_knows_payload = flag(key, value)?,
            "payload_kg" => s.payload_kg = in_range(key, value, &PAYLOAD_RANGE_KG)?,
            "payload_inertia" => {
                s.payload_inertia_kgm2 = in_range(key, value, &PAYLOAD_INERTIA_RANGE_KGM2)?
            }
            "tc_s" => s.cycle_time_s = in_range(key, value, &CYCLE_TIME_RANGE_S)?,
            "rot_deg" => s.rotation_deg = in_range(key, value, &ROTATION_RANGE_DEG)?,
            "speed" => s.playback_speed = in_range(key, value, &PLAYBACK_SPEED_RANGE)?,
            "loop" => s.looping = flag(key, value)?,
            "x" => s.target.position.x = in_range(key, value, &TARGET_BOUNDS.x_m)?,
            "y" => s.target.position.y = in_range(key, value, &TARGET_BOUNDS.y_m)?,
            "z" => s.target.position.z = in_range(key, value, &TARGET_BOUNDS.z_m)?,
            "alpha_deg" => {
                s.target.alpha_rad =
                    in_range(key, value, &deg(&TARGET_BOUNDS.alpha_rad))?.to_radians()
            }
            "wm" => s.working_mode = working_mode(key, value)?,
            "ws" => s.views.workspace = flag(key, value)?,
            "ell" => s.views.ellipsoids = flag(key, value)?,
            "asm" => s.views.assembly_modes = flag(key, value)?,
            "jac" => s.views.jacobian = flag(key, value)?,
            "lesson" => s.lesson = Some(lesson(key, value)?),
            _ => return Err(field(key, "is not a known setting")),
        }
    }
    match version.as_deref() {
        Some(v) if v == LINK_VERSION.to_string() => Ok(s),
        other => Err(LinkError::Version(other.unwrap_or_default().to_owned())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_the_scenario() {
        let mut s = Settings {
            mode: Mode::FollowTarget,
            controller: ControllerKind::Pd,
            cycle_time_s: 0.49,
            saturation: false,
            ..Settings::default()
        };
        s.gains.kp_per_s = 55.5;
        s.target.position.x = 0.05;
        s.target.alpha_rad = 0.3;
        let Ok(back) = decode(&encode(&s), &Settings::default()) else {
            panic!("own link must decode");
        };
        assert_eq!(back.mode, s.mode);
        assert_eq!(back.controller, s.controller);
        assert_eq!(back.gains, s.gains);
        assert_eq!(back.cycle_time_s, s.cycle_time_s);
        assert!((back.target.alpha_rad - 0.3).abs() < 1e-12);
    }

    #[test]
    fn bad_links_are_refused_whole() {
        let d = Settings::default();
        for bad in [
            "v=1&kp=abc",
            "v=1&tc_s=5",
            "v=1&what=1",
            "kp=10",
            "v=7&kp=10",
            "v=1&sat=yes",
            "v=1&kp",
            "v=1&kp=60&kp=60",
            "v=2&v=1&kp=60",
        ] {
            assert!(decode(bad, &d).is_err(), "accepted {bad}");
        }
    }

    #[test]
    fn long_links_and_values_are_not_quoted_back_whole() {
        let d = Settings::default();
        let nines = "9".repeat(100_000);
        assert_eq!(
            decode(&format!("v=1&kp={nines}"), &d),
            Err(LinkError::TooLong)
        );
        let long = "9".repeat(MAX_LINK_CHARS - 20);
        for link in [format!("v=1&kp={long}"), format!("v=1&{long}=1")] {
            let shown = decode(&link, &d).unwrap_err().to_string();
            assert!(shown.chars().count() < 120, "{shown}");
            assert!(
                shown.contains(&format!("{}…", &long[..MAX_QUOTED_CHARS])),
                "{shown}"
            );
        }
        // Short values are quoted whole.
        let shown = decode("v=1&sat=yes", &d).unwrap_err().to_string();
        assert!(shown.ends_with("got 'yes'"), "{shown}");
    }
}
