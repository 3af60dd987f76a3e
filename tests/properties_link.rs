//! Property tests of scenario links: no text panics the decoder; what it accepts is finite and
//! in range, and survives its own encoding.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod api {
    pub use h4_sim::{decode_link as decode, encode_link as encode, Mode, Settings};
}
mod link_input;

use h4_core::{ControllerKind, DVec3, PlatePose};
use link_input::{ranges, Verdict};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// `cases` cases, or `PROPTEST_CASES` when set (for a long local run). No failure files: a
/// failure prints its shrunk input, which belongs in a named regression test.
fn config(cases: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(cases);
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn check(text: &str) -> Result<Verdict, TestCaseError> {
    link_input::link(text).map_err(TestCaseError::fail)
}

/// The keys of the format, and near misses.
const KEYS: [&str; 15] = [
    "v",
    "mode",
    "ctrl",
    "kp",
    "kd",
    "kv",
    "dt_ms",
    "sat",
    "payload_kg",
    "tc_s",
    "speed",
    "loop",
    "x",
    "y",
    "z",
];

/// Values that are not plain numbers in range.
const ODD_VALUES: [&str; 28] = [
    "",
    "1",
    "0",
    "-0",
    "true",
    "false",
    "yes",
    "nan",
    "NaN",
    "inf",
    "-infinity",
    "1e400",
    "-1e400",
    "1e-400",
    "5e-324",
    "1.7976931348623157e308",
    "0x10",
    "1_000",
    " 1",
    "1 ",
    "+1",
    ".5",
    "5.",
    "1e",
    "%31",
    "1=2",
    "adept",
    "pd-ff",
];

/// A number written some way: plain, exponent, signed, padded, out of range.
fn any_number_text() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| v.to_string()),
        any::<f64>().prop_map(|v| format!("{v:e}")),
        (-2.0e4..2.0e4f64).prop_map(|v| v.to_string()),
        (-2.0..2.0f64).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
    ]
}

fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => prop::sample::select(&KEYS[..]).prop_map(str::to_owned),
        1 => Just("alpha_deg".to_owned()),
        1 => prop::sample::select(&KEYS[..]).prop_map(|k| k.to_uppercase()),
        1 => prop::sample::select(&KEYS[..]).prop_map(|k| format!(" {k}")),
        1 => "[a-z_]{0,10}",
        1 => any::<String>(),
    ]
}

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => any_number_text(),
        3 => prop::sample::select(&ODD_VALUES[..]).prop_map(str::to_owned),
        1 => prop::sample::select(&["kinematic", "follow", "adept", "pd", "dynamic"][..])
            .prop_map(str::to_owned),
        1 => any::<String>(),
    ]
}

/// `key=value` pairs, mostly after `v=1`, with stray separators and a `#` now and then.
fn pair_soup() -> impl Strategy<Value = String> {
    let pair = prop_oneof![
        8 => (key(), value()).prop_map(|(k, v)| format!("{k}={v}")),
        1 => key(),
        1 => Just(String::new()),
    ];
    (
        prop::bool::weighted(0.8),
        prop::bool::weighted(0.3),
        prop::collection::vec(pair, 0..8),
        prop::sample::select(&["&", "&", "&", "&&", ";", "#"][..]),
    )
        .prop_map(|(versioned, hash, pairs, sep)| {
            let mut parts = Vec::new();
            if versioned {
                parts.push("v=1".to_owned());
            }
            parts.extend(pairs);
            let body = parts.join(sep);
            if hash {
                format!("#{body}")
            } else {
                body
            }
        })
}

/// A value in `[lo, hi]`, the bounds themselves often.
fn in_range(range: (f64, f64)) -> impl Strategy<Value = f64> {
    let (lo, hi) = range;
    prop_oneof![
        6 => lo..=hi,
        1 => Just(lo),
        1 => Just(hi),
    ]
}

/// A number in range written as the decoder must accept it.
fn number_text(range: (f64, f64)) -> impl Strategy<Value = String> {
    (in_range(range), 0..4u8).prop_map(|(v, style)| match style {
        0 => v.to_string(),
        1 => format!("{v:e}"),
        2 if v >= 0.0 => format!("+{v}"),
        _ => format!("{v:E}"),
    })
}

fn flag() -> impl Strategy<Value = &'static str> {
    prop::sample::select(&["0", "1", "true", "false"][..])
}

/// A link that only uses known keys with valid values, in any order, each key at most once
/// (in the link's units: ΔT in ms, α in degrees).
fn valid_link() -> impl Strategy<Value = String> {
    let ms = (
        ranges::SAMPLE_PERIOD_S.0 * 1e3,
        ranges::SAMPLE_PERIOD_S.1 * 1e3,
    );
    let pairs = vec![
        prop::sample::select(&["kinematic", "follow", "adept"][..])
            .prop_map(|m| format!("mode={m}"))
            .boxed(),
        prop::sample::select(&ControllerKind::ALL[..])
            .prop_map(|k| format!("ctrl={}", k.name()))
            .boxed(),
        number_text(ranges::KP_PER_S)
            .prop_map(|v| format!("kp={v}"))
            .boxed(),
        number_text(ranges::KD)
            .prop_map(|v| format!("kd={v}"))
            .boxed(),
        number_text(ranges::KV_NM_PER_RAD_S)
            .prop_map(|v| format!("kv={v}"))
            .boxed(),
        number_text(ms).prop_map(|v| format!("dt_ms={v}")).boxed(),
        flag().prop_map(|v| format!("sat={v}")).boxed(),
        number_text(ranges::PAYLOAD_KG)
            .prop_map(|v| format!("payload_kg={v}"))
            .boxed(),
        number_text(ranges::CYCLE_TIME_S)
            .prop_map(|v| format!("tc_s={v}"))
            .boxed(),
        number_text(ranges::PLAYBACK_SPEED)
            .prop_map(|v| format!("speed={v}"))
            .boxed(),
        flag().prop_map(|v| format!("loop={v}")).boxed(),
        number_text(ranges::X_M)
            .prop_map(|v| format!("x={v}"))
            .boxed(),
        number_text(ranges::Y_M)
            .prop_map(|v| format!("y={v}"))
            .boxed(),
        number_text(ranges::Z_M)
            .prop_map(|v| format!("z={v}"))
            .boxed(),
        number_text((-180.0, 180.0))
            .prop_map(|v| format!("alpha_deg={v}"))
            .boxed(),
    ];
    let n = pairs.len();
    (
        pairs,
        prop::sample::subsequence((0..n).collect::<Vec<_>>(), 0..=n).prop_shuffle(),
        0..=n,
        prop::bool::ANY,
    )
        .prop_map(|(pairs, chosen, version_at, hash)| {
            let mut parts = chosen
                .into_iter()
                .map(|i| pairs[i].clone())
                .collect::<Vec<_>>();
            parts.insert(version_at.min(parts.len()), "v=1".to_owned());
            let body = parts.join("&");
            if hash {
                format!("#{body}")
            } else {
                body
            }
        })
}

/// Settings with every scenario value in range (the bounds often), the rest default.
fn settings_in_range() -> impl Strategy<Value = api::Settings> {
    (
        (
            prop::sample::select(&api::Mode::ALL[..]),
            prop::sample::select(&ControllerKind::ALL[..]),
            in_range(ranges::KP_PER_S),
            in_range(ranges::KD),
            in_range(ranges::KV_NM_PER_RAD_S),
            in_range(ranges::SAMPLE_PERIOD_S),
            any::<bool>(),
        ),
        (
            in_range(ranges::PAYLOAD_KG),
            in_range(ranges::CYCLE_TIME_S),
            in_range(ranges::PLAYBACK_SPEED),
            any::<bool>(),
            in_range(ranges::X_M),
            in_range(ranges::Y_M),
            in_range(ranges::Z_M),
            in_range(ranges::ALPHA_RAD),
        ),
    )
        .prop_map(
            |(
                (mode, controller, kp, kd, kv, dt, saturation),
                (payload, tc, speed, looping, x, y, z, alpha),
            )| {
                let mut s = api::Settings {
                    mode,
                    controller,
                    saturation,
                    payload_kg: payload,
                    cycle_time_s: tc,
                    playback_speed: speed,
                    looping,
                    target: PlatePose::new(DVec3::new(x, y, z), alpha),
                    ..api::Settings::default()
                };
                s.gains.kp_per_s = kp;
                s.gains.kd = kd;
                s.gains.kv_nm_per_rad_s = kv;
                s.gains.sample_period_s = dt;
                s
            },
        )
}

proptest! {
    #![proptest_config(config(1024))]

    /// Any unicode text: refused, or accepted with the invariants of `link_input::link`.
    #[test]
    fn any_text_never_panics(text in any::<String>()) {
        check(&text)?;
    }

    /// Any bytes, as the browser might hand them over after a lossy decoding.
    #[test]
    fn any_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..64)) {
        check(&String::from_utf8_lossy(&bytes))?;
    }

    /// `key=value` soups of known and unknown keys with odd values.
    #[test]
    fn key_value_soups_never_panic(text in pair_soup()) {
        check(&text)?;
    }

    /// Links of known keys with in-range values, however written, are accepted.
    #[test]
    fn valid_links_are_accepted(text in valid_link()) {
        let verdict = check(&text)?;
        prop_assert!(matches!(verdict, Verdict::Accepted(_)), "{text:?} refused");
    }

    /// `decode(encode(s))` gives back the scenario of any in-range settings.
    #[test]
    fn in_range_settings_round_trip(s in settings_in_range()) {
        link_input::round_trip(&s).map_err(TestCaseError::fail)?;
    }
}

/// Inputs picked by hand at the edges of the format.
#[test]
fn hand_picked_links() {
    let accepted = [
        "v=1",
        "#v=1",
        "  #v=1  ",
        "v=1&&&",
        "v=1&kp=-0",
        "v=1&kp=+1e2",
        "v=1&dt_ms=0.1",
        "v=1&dt_ms=20",
        "v=1&alpha_deg=-180",
        "v=1&alpha_deg=180",
        "kp=1&v=1",
    ];
    for text in accepted {
        let verdict = check(text).unwrap_or_else(|e| panic!("{e}"));
        assert!(matches!(verdict, Verdict::Accepted(_)), "{text:?} refused");
    }
    let refused = [
        "",
        "#",
        "v",
        "v=",
        "v=01",
        "v=1.0",
        "v=1&v=2",
        "v=1&v=1",
        "v=1&kp=1&kp=2",
        "v=1&kp=1e400",
        "v=1&kp=NaN",
        "v=1&kp=inf",
        "v=1&kp=10000.000001",
        "v=1&dt_ms=0.09999999999999999",
        "v=1&alpha_deg=180.00000000000003",
        "v=1&z=0x1",
        "v=1&sat=2",
        "v=1&mode=Adept",
        "v=1&kp =1",
        "v=1;kp=1",
        "v=1&\u{0}=1",
        "v=1&ü=ß",
    ];
    for text in refused {
        let verdict = check(text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(verdict, Verdict::Refused, "{text:?} accepted");
    }
}

/// Every file the link fuzzer kept (`fuzz/corpus/link`, see `fuzz/README.md`), through the
/// same checks as the properties and the fuzz target.
#[test]
fn link_fuzz_corpus_replays_cleanly() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/link");
    let mut files = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .collect::<Vec<_>>();
    files.sort();
    assert!(
        files.len() >= 10,
        "only {} corpus files in {}",
        files.len(),
        dir.display()
    );
    let mut accepted = 0;
    let mut failures = Vec::new();
    for path in &files {
        let bytes = std::fs::read(path).unwrap();
        match link_input::link(&String::from_utf8_lossy(&bytes)) {
            Ok(Verdict::Accepted(_)) => accepted += 1,
            Ok(Verdict::Refused) => {}
            Err(e) => failures.push(format!("{}: {e}", path.display())),
        }
    }
    assert!(accepted > 0, "no corpus file is an accepted link");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The copy of the ranges in `link_input` (shared with the fuzz crate) is the app's own.
#[test]
fn the_copied_ranges_are_the_apps() {
    use h4_core::Gains;
    let pair = |r: &core::ops::RangeInclusive<f64>| (*r.start(), *r.end());
    let b = &h4_sim::TARGET_BOUNDS;
    assert_eq!(ranges::X_M, pair(&b.x_m));
    assert_eq!(ranges::Y_M, pair(&b.y_m));
    assert_eq!(ranges::Z_M, pair(&b.z_m));
    assert_eq!(ranges::ALPHA_RAD, pair(&b.alpha_rad));
    assert_eq!(ranges::KP_PER_S, pair(&Gains::KP_RANGE_PER_S));
    assert_eq!(ranges::KD, pair(&Gains::KD_RANGE));
    assert_eq!(ranges::KV_NM_PER_RAD_S, pair(&Gains::KV_RANGE_NM_PER_RAD_S));
    assert_eq!(ranges::SAMPLE_PERIOD_S, pair(&Gains::SAMPLE_PERIOD_RANGE_S));
    assert_eq!(ranges::PAYLOAD_KG, pair(&h4_sim::PAYLOAD_RANGE_KG));
    assert_eq!(ranges::CYCLE_TIME_S, pair(&h4_sim::CYCLE_TIME_RANGE_S));
    assert_eq!(ranges::PLAYBACK_SPEED, pair(&h4_sim::PLAYBACK_SPEED_RANGE));
}
