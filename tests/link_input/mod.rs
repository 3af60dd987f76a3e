//! Invariants of scenario links, shared by the property tests, the corpus replay and the link
//! fuzz target (`fuzz/` includes this file by path). The includer provides `super::api` with
//! `decode`, `encode`, `Settings` and `Mode` (the app's, or the fuzz crate's copy of them).
//!
//! Each check returns `Err(description)` instead of panicking, so proptest can shrink on it
//! and the fuzzer can turn it into a crash.
#![allow(dead_code)]

use super::api::{decode, encode, Settings};

/// The ranges `src/link.rs` accepts, in the units of [`Settings`]: a copy, so the fuzz crate
/// (which does not build the app) has them too; `tests/properties_link.rs` checks it against the
/// app's own constants (`h4_sim::TARGET_BOUNDS`, `h4_core::Gains`, …).
pub mod ranges {
    pub const KP_PER_S: (f64, f64) = (0.0, 10_000.0);
    pub const KD: (f64, f64) = (0.0, 100.0);
    pub const KV_NM_PER_RAD_S: (f64, f64) = (0.1, 1_000.0);
    /// ΔT in seconds (the link carries milliseconds, 0.1..=20).
    pub const SAMPLE_PERIOD_S: (f64, f64) = (0.1e-3, 20e-3);
    pub const PAYLOAD_KG: (f64, f64) = (0.0, 2.0);
    pub const CYCLE_TIME_S: (f64, f64) = (0.3, 1.5);
    pub const PLAYBACK_SPEED: (f64, f64) = (0.01, 1.0);
    pub const X_M: (f64, f64) = (-0.6, 0.6);
    pub const Y_M: (f64, f64) = (-0.6, 0.6);
    pub const Z_M: (f64, f64) = (-1.0, 0.0);
    /// α in radians (the link carries degrees, −180..=180).
    pub const ALPHA_RAD: (f64, f64) = (-std::f64::consts::PI, std::f64::consts::PI);
}

/// Relative slack for the two values the link scales (ms → s, degrees → radians).
const SCALED_SLACK: f64 = 1e-12;

/// The scenario values of settings, named, in the order of [`ranges`], with the slack each
/// may have against its range.
fn scenario(s: &Settings) -> [(&'static str, f64, (f64, f64), f64); 11] {
    use ranges::*;
    let t = &s.target;
    [
        ("kp", s.gains.kp_per_s, KP_PER_S, 0.0),
        ("kd", s.gains.kd, KD, 0.0),
        ("kv", s.gains.kv_nm_per_rad_s, KV_NM_PER_RAD_S, 0.0),
        ("dt", s.gains.sample_period_s, SAMPLE_PERIOD_S, SCALED_SLACK),
        ("payload_kg", s.payload_kg, PAYLOAD_KG, 0.0),
        ("tc_s", s.cycle_time_s, CYCLE_TIME_S, 0.0),
        ("speed", s.playback_speed, PLAYBACK_SPEED, 0.0),
        ("x", t.position.x, X_M, 0.0),
        ("y", t.position.y, Y_M, 0.0),
        ("z", t.position.z, Z_M, 0.0),
        ("alpha", t.alpha_rad, ALPHA_RAD, SCALED_SLACK),
    ]
}

/// Every scenario value is finite and in its documented range.
pub fn in_range(s: &Settings) -> Result<(), String> {
    for (name, v, (lo, hi), slack) in scenario(s) {
        let pad = slack * lo.abs().max(hi.abs());
        if !v.is_finite() || v < lo - pad || v > hi + pad {
            return Err(format!("{name} = {v} is outside [{lo}, {hi}]"));
        }
    }
    Ok(())
}

/// Whether two settings hold the same scenario: equal, except the scaled values within the
/// slack.
pub fn same_scenario(a: &Settings, b: &Settings) -> Result<(), String> {
    if a.mode != b.mode || a.controller != b.controller {
        return Err(format!(
            "mode/controller {:?}/{:?} became {:?}/{:?}",
            a.mode, a.controller, b.mode, b.controller
        ));
    }
    if a.saturation != b.saturation || a.looping != b.looping {
        return Err(format!(
            "sat/loop {}/{} became {}/{}",
            a.saturation, a.looping, b.saturation, b.looping
        ));
    }
    for ((name, x, _, slack), (_, y, _, _)) in scenario(a).into_iter().zip(scenario(b)) {
        let same = if slack == 0.0 {
            x.to_bits() == y.to_bits() || x == y
        } else {
            (x - y).abs() <= slack * x.abs().max(y.abs()).max(1e-300)
        };
        if !same {
            return Err(format!("{name} = {x:?} became {y:?}"));
        }
    }
    Ok(())
}

/// How a link was judged.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Accepted(Box<Settings>),
    Refused,
}

/// Decodes any text on top of the default settings and checks what it gives: a refusal that
/// does not depend on the base settings, or settings with every scenario value in range and
/// finite, the rest of the base untouched, that the app's sanitiser leaves alone, with valid
/// gains for the core, and whose own link decodes back to the same scenario.
pub fn link(text: &str) -> Result<Verdict, String> {
    let base = Settings::default();
    let other = Settings {
        cycle_time_s: 0.49,
        payload_kg: 1.5,
        looping: false,
        plot_window_s: 7.0,
        ..Settings::default()
    };
    let decoded = decode(text, &base);
    if decoded.is_ok() != decode(text, &other).is_ok() {
        return Err(format!(
            "{text:?} is accepted with one base and refused with another"
        ));
    }
    let Ok(s) = decoded else {
        return Ok(Verdict::Refused);
    };
    in_range(&s).map_err(|e| format!("{text:?} accepted with {e}"))?;
    if s.camera != base.camera
        || s.overlay_previous != base.overlay_previous
        || s.plot_window_s.to_bits() != base.plot_window_s.to_bits()
    {
        return Err(format!("{text:?} changed the view settings"));
    }
    if let Err(e) = s.gains.validate() {
        return Err(format!(
            "{text:?} accepted with gains the core refuses: {e}"
        ));
    }
    let sanitized = s.clone().sanitized();
    same_scenario(&s, &sanitized).map_err(|e| format!("{text:?}: the sanitiser changed {e}"))?;
    let again = encode(&s);
    let back = decode(&again, &other)
        .map_err(|e| format!("{text:?} accepted, but its own link {again:?} is refused: {e}"))?;
    same_scenario(&s, &back).map_err(|e| format!("{text:?} → {again:?}: {e}"))?;
    Ok(Verdict::Accepted(Box::new(s)))
}

/// `decode(encode(s))` gives `s`'s scenario back, for settings already in range.
pub fn round_trip(s: &Settings) -> Result<(), String> {
    in_range(s)?;
    let text = encode(s);
    let back = decode(&text, &Settings::default())
        .map_err(|e| format!("own link {text:?} is refused: {e}"))?;
    same_scenario(s, &back).map_err(|e| format!("{text:?}: {e}"))
}
