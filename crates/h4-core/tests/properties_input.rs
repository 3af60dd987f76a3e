//! Property tests: no parameter file, target pose or gain set panics the core or yields NaN.
//!
//! Each property generates inputs around the interesting edges (huge, tiny, negative, zero,
//! non-finite, wrong JSON types, unknown keys) and checks the invariants of `input/mod.rs`,
//! which the fuzz targets in `fuzz/` check too.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod input;

use input::KnownBugs;

use h4_core::{
    AdeptCycle, ControllerKind, DVec3, Gains, Params, ParamsError, PlatePose, PlateTrajectory,
    Robot, SimConfig, SimError, Simulation, WorkingMode,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use serde_json::Value;

/// Simulated time of each short run (s): 20 ms of the Adept cycle, 200 plant steps.
const RUN_S: f64 = 0.02;

fn fail(e: String) -> TestCaseError {
    TestCaseError::fail(e)
}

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

// ---------------------------------------------------------------------------------------------
// Parameter files
// ---------------------------------------------------------------------------------------------

/// A JSON document built from raw tokens, so it can hold what serde_json would never write
/// (`NaN`, `1e999`, duplicate keys).
#[derive(Clone, Debug)]
enum Doc {
    Raw(String),
    Obj(Vec<(String, Doc)>),
    Arr(Vec<Doc>),
}

impl Doc {
    fn render(&self, out: &mut String) {
        match self {
            Self::Raw(t) => out.push_str(t),
            Self::Obj(fields) => {
                out.push('{');
                for (i, (k, v)) in fields.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    out.push_str(&Value::String(k.clone()).to_string());
                    out.push(':');
                    v.render(out);
                }
                out.push('}');
            }
            Self::Arr(items) => {
                out.push('[');
                for (i, v) in items.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    v.render(out);
                }
                out.push(']');
            }
        }
    }

    fn text(&self) -> String {
        let mut s = String::new();
        self.render(&mut s);
        s
    }
}

/// One field of the default parameter file: a number, or an array of numbers (the home
/// position, a `DVec3`).
#[derive(Clone, Debug)]
struct Leaf {
    path: Vec<String>,
    defaults: Vec<f64>,
    array: bool,
}

/// The numeric fields of `Params::default()` as serialised. Taken from the struct itself, so
/// a new field is covered without editing this test.
fn leaves() -> Vec<Leaf> {
    fn number(v: &Value) -> f64 {
        v.as_f64()
            .unwrap_or_else(|| panic!("unexpected {v} in the default parameters"))
    }
    fn walk(v: &Value, path: &mut Vec<String>, out: &mut Vec<Leaf>) {
        match v {
            Value::Object(m) => {
                for (k, v) in m {
                    path.push(k.clone());
                    walk(v, path, out);
                    path.pop();
                }
            }
            Value::Array(items) => out.push(Leaf {
                path: path.clone(),
                defaults: items.iter().map(number).collect(),
                array: true,
            }),
            other => out.push(Leaf {
                path: path.clone(),
                defaults: vec![number(other)],
                array: false,
            }),
        }
    }
    let value = serde_json::to_value(Params::default()).unwrap();
    let mut out = Vec::new();
    walk(&value, &mut Vec::new(), &mut out);
    // 28 robot fields, the home position counted as one array leaf (the gains are not robot
    // parameters).
    assert!(out.len() >= 26, "only {} numeric fields found", out.len());
    out
}

/// JSON text of a finite f64 (Rust's shortest round-trip form is valid JSON).
fn number(v: f64) -> String {
    assert!(v.is_finite());
    format!("{v:?}")
}

/// Values at the edges the parser and validation must survive.
const EDGE_VALUES: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e308,
    -1e308,
    f64::MAX,
    f64::MIN,
    1e-300,
    -1e-300,
    f64::MIN_POSITIVE,
    5e-324,
    1e6,
    -1e6,
    1e-9,
    1e154,
];

/// Tokens that are not finite numbers: invalid JSON, strings, other types.
const NOT_A_NUMBER: [&str; 16] = [
    "NaN",
    "-NaN",
    "Infinity",
    "-Infinity",
    "inf",
    "1e999",
    "-1e999",
    "\"NaN\"",
    "\"inf\"",
    "\"0.26\"",
    "null",
    "true",
    "[]",
    "{}",
    "[0.1, 0.2]",
    "{\"value\": 1}",
];

/// A value for a number whose default is `d`: near `d` with weight `tame` (against 9 for the
/// rest), else an edge value, any finite number, an integer, the negated default, or not a
/// number at all.
fn leaf_value(d: f64, tame: u32) -> impl Strategy<Value = Doc> {
    let near = if d == 0.0 {
        (0.0..0.1f64).boxed()
    } else {
        (0.5..2.0f64).prop_map(move |k| k * d).boxed()
    };
    prop_oneof![
        tame => near.prop_map(|v| Doc::Raw(number(v))),
        1 => Just(Doc::Raw(number(-d))),
        3 => prop::sample::select(&EDGE_VALUES[..]).prop_map(|v| Doc::Raw(number(v))),
        2 => (prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO)
            .prop_map(|v| Doc::Raw(number(v))),
        1 => any::<i64>().prop_map(|v| Doc::Raw(v.to_string())),
        2 => prop::sample::select(&NOT_A_NUMBER[..]).prop_map(|t| Doc::Raw(t.to_owned())),
    ]
}

/// A value for a field: a number, or for an array field an array of such numbers, now and
/// then of the wrong length.
fn field_value(leaf: &Leaf, tame: u32) -> BoxedStrategy<Doc> {
    if !leaf.array {
        return leaf_value(leaf.defaults[0], tame).boxed();
    }
    let items = leaf
        .defaults
        .iter()
        .map(|d| leaf_value(*d, tame))
        .collect::<Vec<_>>();
    prop_oneof![
        9 => items.prop_map(Doc::Arr),
        1 => prop::collection::vec(leaf_value(0.0, tame), 0..6).prop_map(Doc::Arr),
    ]
    .boxed()
}

/// A field's default value.
fn default_doc(leaf: &Leaf) -> Doc {
    let numbers = leaf.defaults.iter().map(|v| Doc::Raw(number(*v)));
    if leaf.array {
        Doc::Arr(numbers.collect())
    } else {
        numbers.take(1).next().unwrap_or(Doc::Raw("0".into()))
    }
}

/// Keys no parameter struct has.
fn unknown_key() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("kp".to_owned()),
        Just("arm_length".to_owned()),
        Just(String::new()),
        Just("Geometry".to_owned()),
        "[a-z_]{1,12}",
        any::<String>(),
    ]
}

/// Inserts `value` at `path` in an object tree, making the objects on the way.
fn insert(tree: &mut Vec<(String, Doc)>, path: &[String], value: Doc) {
    let Some((first, rest)) = path.split_first() else {
        return;
    };
    if rest.is_empty() {
        tree.push((first.clone(), value));
        return;
    }
    let slot = match tree.iter().position(|(k, _)| k == first) {
        Some(i) => i,
        None => {
            tree.push((first.clone(), Doc::Obj(Vec::new())));
            tree.len() - 1
        }
    };
    if let Doc::Obj(children) = &mut tree[slot].1 {
        insert(children, rest, value);
    }
}

/// Where a wrong-typed section can go ("home" is inside "geometry").
const SECTIONS: [&[&str]; 6] = [
    &["geometry"],
    &["inertia"],
    &["limits"],
    &["friction"],
    &["gains"],
    &["geometry", "home"],
];

/// A parameter file: a random subset of the fields with random values (near the default
/// with weight `tame`), sometimes with an unknown key or a section of the wrong type.
fn params_doc(tame: u32) -> impl Strategy<Value = String> {
    let leaves = leaves();
    let n = leaves.len();
    let values = leaves
        .iter()
        .map(|l| field_value(l, tame))
        .collect::<Vec<_>>();
    // A subset of every size is as likely as any other: a field or two as often as a full
    // file.
    let subset = prop::sample::subsequence((0..n).collect::<Vec<_>>(), 0..=n);
    (
        subset,
        values,
        prop::bool::weighted(0.9),
        prop::option::weighted(0.1, (unknown_key(), leaf_value(1.0, tame), 0..3usize)),
        prop::option::weighted(
            0.1,
            (
                prop::sample::select(&SECTIONS[..]),
                prop::sample::select(&NOT_A_NUMBER[..]),
            ),
        ),
    )
        .prop_map(
            move |(subset, values, complete_home, unknown, wrong_section)| {
                let mut tree = Vec::new();
                let mut values = values.into_iter().map(Some).collect::<Vec<_>>();
                let in_home = |leaf: &Leaf| leaf.path.get(1).is_some_and(|k| k == "home");
                // The home pose has no field defaults: a file that gives part of it is refused,
                // so most files give all of it.
                let fill_home = complete_home && subset.iter().any(|&j| in_home(&leaves[j]));
                for (i, leaf) in leaves.iter().enumerate() {
                    let value = if subset.contains(&i) {
                        values[i].take()
                    } else if fill_home && in_home(leaf) {
                        Some(default_doc(leaf))
                    } else {
                        None
                    };
                    if let Some(value) = value {
                        insert(&mut tree, &leaf.path, value);
                    }
                }
                if let Some((key, value, depth)) = unknown {
                    // At the top, in a section, or in the home pose.
                    let mut path = ["geometry", "home"][..depth.min(2)]
                        .iter()
                        .map(|s| (*s).to_owned())
                        .collect::<Vec<_>>();
                    path.push(key);
                    insert(&mut tree, &path, value);
                }
                if let Some((section, token)) = wrong_section {
                    let path = section.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
                    remove(&mut tree, &path);
                    insert(&mut tree, &path, Doc::Raw(token.to_owned()));
                }
                Doc::Obj(tree).text()
            },
        )
}

/// Removes the entry at `path`, if there is one.
fn remove(tree: &mut Vec<(String, Doc)>, path: &[String]) {
    match path {
        [] => {}
        [last] => tree.retain(|(k, _)| k != last),
        [first, rest @ ..] => {
            for (k, v) in tree.iter_mut() {
                if let (true, Doc::Obj(children)) = (k == first, v) {
                    remove(children, rest);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(config(512))]

    /// `Params::from_json` never panics; accepted parameters make a robot with a finite home,
    /// and short runs (hold and Adept) are finite or stop with a typed error.
    #[test]
    fn parameter_files_never_panic_and_accepted_ones_run(text in params_doc(6)) {
        input::params_text(&text, RUN_S, KnownBugs::from_env()).map_err(|e| fail(format!("{e}\nfile: {text}")))?;
    }

    /// Arbitrary text is refused or accepted, never a panic.
    #[test]
    fn arbitrary_text_never_panics(text in any::<String>()) {
        input::params_text(&text, RUN_S, KnownBugs::from_env()).map_err(|e| fail(format!("{e}\nfile: {text:?}")))?;
    }
}

proptest! {
    #![proptest_config(config(128))]

    /// Files whose values are mostly near the defaults: most are accepted, so the runs get
    /// exercised on many different robots.
    #[test]
    fn plausible_parameter_files_run_finite(text in params_doc(200)) {
        input::params_text(&text, RUN_S, KnownBugs::from_env()).map_err(|e| fail(format!("{e}\nfile: {text}")))?;
    }
}

/// Default files with one number (one item of an array field) at each edge value, each with
/// a label `pointer = value`.
fn single_edge_files() -> Vec<(String, String)> {
    let default = serde_json::to_value(Params::default()).unwrap();
    let mut files = Vec::new();
    for leaf in leaves() {
        for item in 0..leaf.defaults.len() {
            let mut pointer = format!("/{}", leaf.path.join("/"));
            if leaf.array {
                pointer = format!("{pointer}/{item}");
            }
            for v in EDGE_VALUES {
                let mut file = default.clone();
                *file.pointer_mut(&pointer).unwrap() = serde_json::json!(v);
                files.push((format!("{pointer} = {v:e}"), file.to_string()));
            }
        }
    }
    files
}

/// Every number at every edge value, the rest default: each file is refused, or runs finite.
#[test]
fn each_field_at_each_edge_value_is_refused_or_runs_finite() {
    let mut failures = Vec::new();
    let mut accepted = 0;
    for (label, text) in single_edge_files() {
        match input::params_text(&text, RUN_S, KnownBugs::from_env()) {
            Ok(Some(_)) => accepted += 1,
            Ok(None) => {}
            Err(e) => failures.push(format!("{label}: {e}")),
        }
    }
    assert!(accepted > 0, "no single-field file was accepted");
    assert!(
        failures.is_empty(),
        "{} of the edge files break an invariant:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Regression: gains that broke the invariants before validation bounded them (found by the
/// properties above): with the torque limit on, the records carried `command` = ±∞ for
/// Kv = 5e-324 (Kv⁻¹τd overflowed) and Kd = f64::MAX (Kd·ė overflowed).
#[test]
fn known_bug_gains_are_refused_or_run_finite() {
    let failures = [
        Gains {
            kv_nm_per_rad_s: 5e-324,
            ..Gains::PAPER
        },
        Gains {
            kp_per_s: 0.0,
            kd: f64::MAX,
            kv_nm_per_rad_s: 0.1,
            sample_period_s: 0.0086,
        },
    ]
    .into_iter()
    .filter_map(|gains| {
        let config = SimConfig {
            gains,
            ..SimConfig::default()
        };
        let trajectory = PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap());
        input::run_short(
            &Params::default(),
            config,
            trajectory,
            RUN_S,
            KnownBugs::Check,
        )
        .err()
        .map(|e| format!("{gains:?}: {e}"))
    })
    .collect::<Vec<_>>();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Regression: parameter files that broke the invariants before validation had upper bounds
/// (found by the properties above): huge lengths passed while the home IK overflowed to NaN
/// angles; huge masses with a tiny Kv passed while the command overflowed to ∞.
#[test]
fn known_bug_parameter_files_are_refused_or_run_finite() {
    let files = [
        r#"{"geometry":{"arm_length_m":1e308}}"#,
        r#"{"geometry":{"arm_length_m":1.7976931348623157e308}}"#,
        r#"{"geometry":{"motor_radius_m":1e308}}"#,
        r#"{"geometry":{"joint_offset_m":1e308}}"#,
        r#"{"geometry":{"attachment_offset_m":1e308}}"#,
        r#"{"geometry":{"home":{"position":[1e308,0.0,-0.52],"alpha_rad":0.0}}}"#,
        r#"{"gains":{"kv_nm_per_rad_s":5e-324}}"#,
        r#"{"gains":{"kd":1.7976931348623157e308},"geometry":{"arm_length_m":0.13}}"#,
        r#"{"gains":{"kv_nm_per_rad_s":1e-300},"inertia":{"arm_inertia_kgm2":1.7976931348623157e308,"gravity_m_s2":5.664085713367501e147}}"#,
        r#"{"gains":{"kv_nm_per_rad_s":1.2070818623543068e-293},"inertia":{"rod_pipe_mass_kg":3.668735298887328e268}}"#,
    ];
    let failures = files
        .iter()
        .filter_map(|text| {
            input::params_text(text, RUN_S, KnownBugs::Check)
                .err()
                .map(|e| format!("{text}: {e}"))
        })
        .collect::<Vec<_>>();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------------
// Target poses
// ---------------------------------------------------------------------------------------------

/// A coordinate: mostly inside or near the workspace, sometimes huge, tiny or not finite.
fn coordinate(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => lo..hi,
        2 => (10.0 * lo)..(10.0 * hi),
        3 => prop::sample::select(&EDGE_VALUES[..]),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        2 => prop::num::f64::ANY,
    ]
}

fn pose() -> impl Strategy<Value = PlatePose> {
    (
        coordinate(-0.4, 0.4),
        coordinate(-0.4, 0.4),
        coordinate(-0.9, -0.2),
        coordinate(-3.2, 3.2),
    )
        .prop_map(|(x, y, z, a)| PlatePose::new(DVec3::new(x, y, z), a))
}

proptest! {
    #![proptest_config(config(2048))]

    /// IK of any pose in any working mode: finite angles inside the stops, or a typed error.
    #[test]
    fn ik_of_any_pose_is_finite_or_a_typed_error(pose in pose(), mode in 0u8..16) {
        let robot = Robot::new(Params::default()).unwrap();
        input::ik_pose(&robot, &pose, WorkingMode::from_index(mode), KnownBugs::from_env())
            .map_err(fail)?;
    }
}

/// Non-finite coordinates are `IkError::NonFinite`; a huge but finite α is just an angle.
#[test]
fn ik_of_non_finite_poses_and_huge_angles_is_typed() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut failures = Vec::new();
    for (x, y, z, a) in [
        (f64::NAN, 0.0, -0.5, 0.0),
        (0.0, f64::INFINITY, -0.5, 0.0),
        (0.0, 0.0, f64::NEG_INFINITY, 0.0),
        (0.0, 0.0, -0.52, f64::NAN),
        (f64::NAN, f64::NAN, f64::NAN, f64::NAN),
        (0.0, 0.0, -0.52, 1e300),
        (0.0, 0.0, -0.52, f64::MAX),
        (0.0, 0.0, -0.52, 5e-324),
    ] {
        let pose = PlatePose::new(DVec3::new(x, y, z), a);
        if let Err(e) = input::ik_pose(&robot, &pose, WorkingMode::ELBOW_OUT, KnownBugs::Check) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Regression: poses IK once answered with NaN angles (`h4 ik 1e300 0 -0.5 0`): their squares
/// overflow and IK's discriminant is ∞ − ∞ = NaN, which `NaN < 0` let through.
#[test]
fn known_bug_ik_of_huge_poses_is_a_typed_error() {
    let robot = Robot::new(Params::default()).unwrap();
    let mut failures = Vec::new();
    for (x, y, z, a) in [
        (1e300, 0.0, -0.5, 0.0),
        (0.0, 1e300, -0.5, 0.0),
        (0.0, 0.0, -1e300, 0.0),
        (0.0, 0.0, 1e300, 0.0),
        (1e155, 0.0, -0.5, 0.0),
        (f64::MAX, f64::MAX, f64::MIN, 0.0),
    ] {
        let pose = PlatePose::new(DVec3::new(x, y, z), a);
        if let Err(e) = input::ik_pose(&robot, &pose, WorkingMode::ELBOW_OUT, KnownBugs::Check) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------------
// Gain sets
// ---------------------------------------------------------------------------------------------

/// A gain: mostly within `lo..hi` (the app's range), sometimes outside it or not finite.
fn gain(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => lo..hi,
        1 => Just(lo),
        1 => Just(hi),
        1 => Just(0.0),
        1 => -hi..0.0,
        1 => hi..(100.0 * hi),
        1 => prop::sample::select(&EDGE_VALUES[..]),
        1 => prop::sample::select(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY][..]),
    ]
}

fn gains() -> impl Strategy<Value = Gains> {
    (
        gain(0.0, 10_000.0),
        gain(0.0, 100.0),
        gain(0.1, 1_000.0),
        gain(1e-4, 2e-2),
    )
        .prop_map(|(kp, kd, kv, dt)| Gains {
            kp_per_s: kp,
            kd,
            kv_nm_per_rad_s: kv,
            sample_period_s: dt,
        })
}

fn controller() -> impl Strategy<Value = ControllerKind> {
    prop::sample::select(&ControllerKind::ALL[..])
}

/// What `Simulation::new` must answer for some gains with the default plant step.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    Start,
    ParamsError,
}

/// With the automatic plant step every documented-valid gain set starts.
fn expect_start(gains: &Gains) -> Expect {
    if input::gains_documented_valid(gains) {
        Expect::Start
    } else {
        Expect::ParamsError
    }
}

proptest! {
    #![proptest_config(config(64))]

    /// Bad gains are refused with a typed error before anything runs; good ones run a short
    /// Adept cycle whose records are all finite (a halt with a reason is fine).
    #[test]
    fn gain_sets_are_refused_or_run_finite(
        gains in gains(),
        controller in controller(),
        saturation in any::<bool>(),
        cycle_time_s in 0.3..1.5f64,
    ) {
        let config = SimConfig { controller, gains, saturation, ..SimConfig::default() };
        let trajectory = PlateTrajectory::Adept(AdeptCycle::new(cycle_time_s).unwrap());
        let params = Params::default();
        match (expect_start(&gains), Simulation::new(params.clone(), config, trajectory)) {
            (Expect::ParamsError, Err(SimError::Params(ParamsError::NotFinite { .. }
                | ParamsError::OutOfRange { .. }))) => {}
            (Expect::Start, Ok(_)) => {
                let end = input::run_short(&params, config, trajectory, RUN_S, KnownBugs::from_env())
                    .map_err(fail)?;
                prop_assert!(!matches!(end, input::RunEnd::Refused(_)), "{end:?}");
            }
            (expected, got) => {
                return Err(fail(format!("{gains:?}: expected {expected:?}, got {got:?}")));
            }
        }
    }

    /// The same through `set_config` on a running simulation: a refused config changes
    /// nothing, an accepted one keeps the records finite.
    #[test]
    fn set_config_refuses_bad_gains_and_keeps_running(
        gains in gains(),
        controller in controller(),
        saturation in any::<bool>(),
    ) {
        let trajectory = PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap());
        let mut sim = Simulation::new(Params::default(), SimConfig::default(), trajectory).unwrap();
        sim.advance(0.005, |_| {}).unwrap();
        let before = *sim.config();
        let config = SimConfig { controller, gains, saturation, ..before };
        let result = sim.set_config(config);
        match expect_start(&gains) {
            Expect::ParamsError => {
                prop_assert!(result.is_err(), "{gains:?} accepted");
                prop_assert_eq!(*sim.config(), before);
            }
            Expect::Start => prop_assert!(result.is_ok(), "{gains:?} refused: {result:?}"),
        }
        if KnownBugs::from_env() == KnownBugs::Skip && input::known_bug_gains(&gains).is_some() {
            return Ok(());
        }
        let mut bad = None;
        let run = sim.advance(RUN_S, |r| {
            if bad.is_none() && !input::record_is_finite(r) {
                bad = Some(*r);
            }
        });
        prop_assert!(bad.is_none(), "{gains:?}: non-finite record {bad:?}");
        if let Err(e) = run {
            prop_assert!(matches!(e, SimError::Halted { .. }), "{e:?}");
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Fuzz corpus
// ---------------------------------------------------------------------------------------------

/// Every file the parameter fuzzer kept (`fuzz/corpus/params`, see `fuzz/README.md`), through
/// the same checks as the properties and the fuzz target.
#[test]
fn params_fuzz_corpus_replays_cleanly() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/params");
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
        let text = String::from_utf8_lossy(&bytes);
        match input::params_text(&text, RUN_S, KnownBugs::from_env()) {
            Ok(Some(_)) => accepted += 1,
            Ok(None) => {}
            Err(e) => failures.push(format!("{}: {e}", path.display())),
        }
    }
    assert!(accepted > 0, "no corpus file is an accepted parameter file");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
/// An outcome of a parameter file with the details taken out (numbers, names, quoted text,
/// what follows a parenthesis): the JSON error kind, the validation error kind, or how the
/// runs of an accepted file end.
fn outcome_class(text: &str) -> String {
    fn blur(message: &str) -> String {
        let mut m = message.replace("inf", "#").replace("NaN", "#");
        for cut in [" at line", ", expected", " ("] {
            if let Some(i) = m.find(cut) {
                m.truncate(i);
            }
        }
        let mut out = String::new();
        let mut quote = None;
        let mut chars = m.chars().peekable();
        while let Some(c) = chars.next() {
            match quote {
                Some(q) if c == q => {
                    quote = None;
                    out.push(c);
                }
                Some(_) => {}
                None if c == '"' || c == '`' => {
                    quote = Some(c);
                    out.push(c);
                    out.push('_');
                }
                None if c.is_ascii_digit()
                    || (c == '-'
                        && chars
                            .peek()
                            .is_some_and(|d| d.is_ascii_digit() || *d == '#')) =>
                {
                    while chars
                        .peek()
                        .is_some_and(|d| d.is_ascii_digit() || ".eE+-#".contains(*d))
                    {
                        chars.next();
                    }
                    out.push('#');
                }
                None => out.push(c),
            }
        }
        // The field a validation error names.
        match out.find(" must ") {
            Some(i) if !out[..i].contains(' ') => format!("a field{}", &out[i..]),
            _ => out,
        }
    }
    match Params::from_json(text) {
        Err(e) => blur(&e.to_string()),
        Ok(params) => match input::accepted_params(&params, RUN_S, KnownBugs::Skip) {
            Ok(ends) => {
                let ends = ends.iter().map(|e| match e {
                    input::RunEnd::Completed { .. } => "runs".to_owned(),
                    input::RunEnd::Halted { reason, .. } => format!("halts: {}", blur(reason)),
                    input::RunEnd::Refused(r) => format!("refused: {}", blur(r)),
                    input::RunEnd::KnownBug(b) => format!("known bug: {b}"),
                });
                format!("accepted; {}", ends.collect::<Vec<_>>().join("; "))
            }
            Err(e) => format!("breaks an invariant: {e}"),
        },
    }
}

/// Picks `fuzz/corpus/params`: from the directories in `H4_CORPUS_FROM` (`:`-separated
/// scratch corpora of the fuzzers, see `fuzz/README.md`), the smallest file of at most
/// 1100 bytes for each [`outcome_class`], copied into `H4_CORPUS_TO`.
#[test]
#[ignore = "a tool: picks the kept parameter corpus from fuzzer runs"]
fn pick_params_corpus() {
    let (Ok(from), Ok(to)) = (
        std::env::var("H4_CORPUS_FROM"),
        std::env::var("H4_CORPUS_TO"),
    ) else {
        panic!("set H4_CORPUS_FROM and H4_CORPUS_TO");
    };
    let mut best = std::collections::BTreeMap::<String, (usize, std::path::PathBuf)>::new();
    for dir in from.split(':') {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let bytes = std::fs::read(&path).unwrap();
            if bytes.len() > 1100 {
                continue;
            }
            let class = outcome_class(&String::from_utf8_lossy(&bytes));
            let slot = best.entry(class).or_insert((usize::MAX, path.clone()));
            if bytes.len() < slot.0 {
                *slot = (bytes.len(), path);
            }
        }
    }
    std::fs::create_dir_all(&to).unwrap();
    for (class, (len, path)) in &best {
        println!("{len:5} B  {class}");
        std::fs::copy(
            path,
            std::path::Path::new(&to).join(path.file_name().unwrap()),
        )
        .unwrap();
    }
    println!("{} files", best.len());
}
