//! `h4 sweep` and `h4 min-cycle` end to end: sweep rows against single `h4 run`s, the limits
//! of min-cycle's answer checked through the core.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::{Command, Output};

use h4_core::{
    run_cycle_outcome, AdeptCycle, ControllerKind, CycleOutcome, Gains, Params, SimConfig,
};
use serde_json::{Map, Value};

fn h4(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_h4"))
        .args(args)
        .output()
        .expect("run h4")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// A failure prints exactly one line on stderr, containing `needle`, and exits non-zero.
fn assert_one_line_error(o: &Output, needle: &str) {
    assert!(!o.status.success(), "expected failure, got {:?}", o.status);
    let err = stderr(o);
    assert_eq!(err.trim_end().lines().count(), 1, "stderr: {err}");
    assert!(err.contains(needle), "stderr {err:?} lacks {needle:?}");
    assert!(!err.contains("panicked"), "{err}");
}

/// The keys a sweep row adds to `run --summary-json`'s.
const ROW_KEYS: [&str; 4] = ["kp", "kd", "kv", "sample_period_s"];

/// Compares a sweep row with the single `h4 run` of the same settings: every key of its
/// summary (but the wall time) equal, as parsed JSON; or, for a run that halts, the same halt,
/// and the metrics up to it equal to the core's.
fn check_row_against_run(row: &Map<String, Value>, controller: &str, saturation: &str) {
    let num = |k: &str| row[k].as_f64().unwrap().to_string();
    let (kp, kd, kv, period) = (num("kp"), num("kd"), num("kv"), num("sample_period_s"));
    let cycle_time = num("cycle_time_s");
    let run = h4(&[
        "run",
        "--controller",
        controller,
        "--kp",
        &kp,
        "--kd",
        &kd,
        "--kv",
        &kv,
        "--sample-period",
        &period,
        "--cycle-time",
        &cycle_time,
        "--saturation",
        saturation,
        "--summary-json",
        "-",
    ]);
    // Halted or not, `h4 run` writes its summary, which the row repeats.
    let single: Value = serde_json::from_slice(&run.stdout).expect("summary JSON");
    let single = single.as_object().unwrap();
    if run.status.success() {
        assert_eq!(row["halted"], Value::Null, "{row:?}");
        let mut keys: Vec<&String> = single
            .keys()
            .chain(ROW_KEYS.iter().filter_map(|k| {
                // ROW_KEYS are not in the summary: check, then take the row's spelling.
                assert!(!single.contains_key(*k), "{k}");
                row.get_key_value(*k).map(|(k, _)| k)
            }))
            .collect();
        keys.sort();
        let mut row_keys: Vec<&String> = row.keys().collect();
        row_keys.sort();
        assert_eq!(
            row_keys, keys,
            "the row has the summary's keys and the sweep's"
        );
        for (key, value) in single {
            if key == "wall_s" {
                continue; // a timing, different on every run
            }
            assert_eq!(
                &row[key], value,
                "{key} at kp {kp}, kd {kd}, kv {kv}, ΔT {period}"
            );
        }
    } else {
        // `h4 run` fails with the halt, after its summary of the steps before it; the sweep
        // keeps it as a row.
        let err = stderr(&run);
        let halted = row["halted"].as_str().expect("a halt reason");
        assert!(err.contains(&format!(": {halted}")), "{err} vs {halted}");
        let t_s: f64 = err
            .split("t = ")
            .nth(1)
            .and_then(|s| s.split(' ').next())
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(single["halted"], row["halted"]);
        let at = single["halted_at_s"].as_f64().expect("the halt's time");
        assert!(
            (at - t_s).abs() < 1e-3,
            "halted_at_s {at} vs the message's {t_s}"
        );
        for (key, value) in single {
            if key != "wall_s" {
                assert_eq!(
                    &row[key], value,
                    "{key} of the halted run, run against sweep"
                );
            }
        }
        let simulated = row["simulated_s"].as_f64().unwrap();
        assert!(simulated < t_s && simulated > 0.0, "{simulated} vs {t_s}");
        // Its metrics are the core's up to the halt, key by key.
        let controller = match controller {
            "pd" => ControllerKind::Pd,
            "pd-ff" => ControllerKind::PdFeedForward,
            _ => ControllerKind::Dynamic,
        };
        let config = SimConfig {
            controller,
            gains: Gains {
                kp_per_s: kp.parse().unwrap(),
                kd: kd.parse().unwrap(),
                kv_nm_per_rad_s: kv.parse().unwrap(),
                sample_period_s: period.parse().unwrap(),
            },
            saturation: saturation == "on",
            ..SimConfig::default()
        };
        let cycle = AdeptCycle::new(cycle_time.parse().unwrap()).unwrap();
        let outcome = run_cycle_outcome(Params::default(), config, cycle, |_| {}).unwrap();
        assert!(outcome.halt.is_some());
        // Through text, as the row came: serde_json's default float parsing is not always the
        // nearest double (its `float_roundtrip` feature is off), so both sides parse the same.
        let text = serde_json::to_string(&outcome.metrics).unwrap();
        let metrics: Value = serde_json::from_str(&text).unwrap();
        for (key, value) in metrics.as_object().unwrap() {
            assert_eq!(&row[key], value, "{key} of the halted run");
        }
    }
}

#[test]
fn sweep_rows_equal_single_runs_and_keep_halted_ones() {
    let rows = json(&h4(&[
        "sweep",
        "--controller",
        "pd",
        "--kp",
        "100,3000",
        "--kd",
        "0:2.5:2",
        "--cycle-time",
        "0.84",
        "--json",
    ]));
    let rows = rows.as_array().expect("an array");
    // kp outermost, kd inner; kv and ΔT the paper's.
    let order: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r["kp"].as_f64().unwrap(), r["kd"].as_f64().unwrap()))
        .collect();
    assert_eq!(
        order,
        [(100.0, 0.0), (100.0, 2.5), (3000.0, 0.0), (3000.0, 2.5)]
    );
    for r in rows {
        assert_eq!(r["kv"], 11.0);
        assert_eq!(r["sample_period_s"], 0.001);
        assert_eq!(r["saturation"], false);
    }
    // Kp = 3000 without damping: Kp·ΔT = 3 is past the sampled loop's limit.
    let halted: Vec<bool> = rows.iter().map(|r| !r["halted"].is_null()).collect();
    assert_eq!(halted, [false, false, true, false]);
    for r in rows {
        check_row_against_run(r.as_object().unwrap(), "pd", "off");
    }
}

#[test]
fn sweep_passes_kv_the_sample_period_and_saturation_through() {
    let rows = json(&h4(&[
        "sweep",
        "--controller",
        "dynamic",
        "--kp",
        "100",
        "--kd",
        "2.5",
        "--kv",
        "5,11",
        "--sample-period",
        "0.001:0.002:2",
        "--cycle-time",
        "0.49",
        "--saturation",
        "on",
        "--json",
    ]));
    let rows = rows.as_array().unwrap();
    let order: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| {
            (
                r["kv"].as_f64().unwrap(),
                r["sample_period_s"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        order,
        [(5.0, 0.001), (5.0, 0.002), (11.0, 0.001), (11.0, 0.002)]
    );
    // The paper's 0.49 s cycle needs more than 14 N·m: saturation shows.
    assert!(rows[2]["saturated_fraction"].as_f64().unwrap() > 0.0);
    for r in [&rows[1], &rows[2]] {
        check_row_against_run(r.as_object().unwrap(), "dynamic", "on");
    }
}

#[test]
fn sweep_refuses_bad_lists_and_gains_before_running() {
    let sweep = |kp: &str, kd: &str| {
        h4(&[
            "sweep",
            "--controller",
            "pd",
            "--kp",
            kp,
            "--kd",
            kd,
            "--cycle-time",
            "0.84",
            "--json",
        ])
    };
    assert_one_line_error(&sweep("50,,100", "1"), "--kp: empty value in \"50,,100\"");
    assert_one_line_error(&sweep("50,fast", "1"), "--kp: \"fast\" is not a number");
    assert_one_line_error(&sweep("1:2", "1"), "is not a range start:stop:count");
    assert_one_line_error(
        &sweep("1:2:0", "1"),
        "the count in \"1:2:0\" must be a whole number from 1 to 10000",
    );
    assert_one_line_error(
        &sweep("0:100:101", "0:1:100"),
        "the sweep asks for 10100 runs (101 --kp × 100 --kd × 1 --kv × 1 --sample-period); at most 10000 are allowed",
    );
    // Four lists of 10 000 each: refused from their lengths, nothing allocated for 10¹⁶ runs.
    let o = h4(&[
        "sweep",
        "--controller",
        "pd",
        "--kp",
        "1:2:10000",
        "--kd",
        "1:2:10000",
        "--kv",
        "1:2:10000",
        "--sample-period",
        "0.001:0.002:10000",
        "--cycle-time",
        "0.84",
    ]);
    assert_one_line_error(&o, "10000000000000000 runs");
    assert_one_line_error(
        &sweep("100,20000", "1"),
        "--kp value 20000.0 is refused: gains.kp_per_s must be in [0.0, 10000.0], got 20000.0",
    );
    assert_one_line_error(&sweep("100", "nan"), "--kd value NaN is refused");
    assert_one_line_error(&sweep("-5:100:3", "1"), "--kp value -5.0 is refused");
    let o = h4(&[
        "sweep",
        "--controller",
        "pd",
        "--kp",
        "100",
        "--kd",
        "1",
        "--sample-period",
        "0.5",
        "--cycle-time",
        "0.84",
    ]);
    assert_one_line_error(&o, "--sample-period value 0.5 is refused");
    let o = h4(&[
        "sweep",
        "--controller",
        "pd",
        "--kp",
        "100",
        "--kd",
        "1",
        "--cycle-time",
        "20",
    ]);
    assert_one_line_error(&o, "cycle time must be");
}

/// A number as it comes back from JSON text (see `check_row_against_run`).
fn parsed(x: f64) -> Value {
    serde_json::from_str(&serde_json::to_string(&x).unwrap()).unwrap()
}

/// The paper's cycle with the given Tc through the core, as min-cycle runs it: dynamic
/// control, the paper's gains, saturation off.
fn core_run(cycle_time_s: f64) -> CycleOutcome {
    let config = SimConfig {
        controller: ControllerKind::Dynamic,
        gains: Gains::PAPER,
        saturation: false,
        ..SimConfig::default()
    };
    let cycle = AdeptCycle::new(cycle_time_s).unwrap();
    run_cycle_outcome(Params::default(), config, cycle, |_| {}).unwrap()
}

#[test]
fn min_cycle_holds_the_limit_and_3_ms_less_does_not() {
    let v = json(&h4(&["min-cycle", "--controller", "dynamic", "--json"]));
    let t = v["cycle_time_s"].as_f64().unwrap();
    assert_eq!(v["controller"], "dynamic");
    assert_eq!(v["law"], "quintic");
    assert_eq!(v["torque_limit_nm"], 14.0);
    // Between the paper's 0.49 s (over 14 N·m) and 0.84 s, as issue 6 expects.
    assert!(t > 0.49 && t < 0.84, "{t}");
    // A whole number of ms.
    assert!(((t * 1e3).round() - t * 1e3).abs() < 1e-9, "{t}");
    let limits = Params::default().limits;
    let at = core_run(t);
    assert!(at.halt.is_none());
    assert!(at.metrics.worst_torque_nm() <= limits.max_torque_nm);
    assert!(at.metrics.peak_speed_rad_s <= limits.rated_speed_rad_s);
    assert_eq!(v["peak_torque_nm"], parsed(at.metrics.worst_torque_nm()));
    assert_eq!(v["peak_speed_rad_s"], parsed(at.metrics.peak_speed_rad_s));
    let shorter = core_run(t - 3e-3);
    let breaks = shorter.halt.is_some()
        || shorter.metrics.worst_torque_nm() > limits.max_torque_nm
        || shorter.metrics.peak_speed_rad_s > limits.rated_speed_rad_s;
    assert!(breaks, "{:?}", shorter.metrics);
    // The torque binds: the speed stays far below the rated 23.6 rad/s.
    assert_eq!(v["binding"], "torque");
    assert!(shorter.metrics.worst_torque_nm() > limits.max_torque_nm);
    assert_eq!(v["monotone_near_answer"], true);
}

/// The trapezoidal law steps the acceleration: where the steps fall on the 1 ms controller
/// samples changes with Tc, so the peak torque jumps by several N·m from one ms to the next
/// (a 10 ms sawtooth). The answer is the shortest Tc with every Tc above it in the window
/// feasible; the feasible ones below the last failure are listed, not taken.
#[test]
fn min_cycle_says_when_the_limit_is_not_monotone() {
    let v = json(&h4(&[
        "min-cycle",
        "--controller",
        "dynamic",
        "--law",
        "trapezoidal",
        "--json",
    ]));
    let t = v["cycle_time_s"].as_f64().unwrap();
    let ms = (t * 1e3).round() as u32;
    assert_eq!(v["monotone_near_answer"], false, "{v}");
    let isolated = v["isolated_feasible_below_s"].as_array().unwrap();
    assert!(!isolated.is_empty(), "{v}");
    let config = SimConfig {
        controller: ControllerKind::Dynamic,
        saturation: false,
        ..SimConfig::default()
    };
    let feasible = |ms: u32| {
        let mut cycle = AdeptCycle::new(f64::from(ms) * 1e-3).unwrap();
        cycle.law = h4_core::MotionLaw::TrapezoidalVelocity {
            accel_fraction: 1.0 / 3.0,
        };
        let o = run_cycle_outcome(Params::default(), config, cycle, |_| {}).unwrap();
        o.halt.is_none() && o.metrics.worst_torque_nm() <= 14.0
    };
    assert!(!feasible(ms - 1));
    assert!((ms..=ms + 10).all(feasible));
    let first = (isolated[0].as_f64().unwrap() * 1e3).round() as u32;
    assert!(first < ms - 1 && feasible(first));
}

#[test]
fn min_cycle_finds_the_speed_limit_when_torque_is_free() {
    let v = json(&h4(&[
        "min-cycle",
        "--controller",
        "dynamic",
        "--torque-limit",
        "1000",
        "--json",
    ]));
    assert_eq!(v["binding"], "speed");
    let rated = Params::default().limits.rated_speed_rad_s;
    assert!(v["peak_speed_rad_s"].as_f64().unwrap() <= rated);
    assert!(v["shorter"]["peak_speed_rad_s"].as_f64().unwrap() > rated);
}

#[test]
fn min_cycle_refuses_unknown_laws_and_bad_limits() {
    assert_one_line_error(
        &h4(&["min-cycle", "--controller", "dynamic", "--law", "jerk"]),
        "[possible values: quintic, cycloidal, trapezoidal]",
    );
    assert_one_line_error(
        &h4(&[
            "min-cycle",
            "--controller",
            "dynamic",
            "--accel-fraction",
            "0.3",
        ]),
        "--accel-fraction goes with --law trapezoidal only",
    );
    assert_one_line_error(
        &h4(&[
            "min-cycle",
            "--controller",
            "dynamic",
            "--law",
            "trapezoidal",
            "--accel-fraction",
            "0.9",
        ]),
        "--accel-fraction must be in [0.001, 0.5], got 0.9",
    );
    for (limit, shown) in [("nan", "NaN"), ("1e308", "1.000e308")] {
        assert_one_line_error(
            &h4(&[
                "min-cycle",
                "--controller",
                "dynamic",
                "--torque-limit",
                limit,
            ]),
            &format!("--torque-limit must be in [0.001, 10000] N·m, got {shown}"),
        );
    }
    assert_one_line_error(
        &h4(&[
            "min-cycle",
            "--controller",
            "dynamic",
            "--torque-limit",
            "0.5",
        ]),
        "no cycle time up to 10 s stays within the limits",
    );
}

#[test]
fn help_documents_sweep_and_min_cycle() {
    let top = String::from_utf8_lossy(&h4(&["--help"]).stdout).into_owned();
    assert!(top.contains("sweep") && top.contains("min-cycle"), "{top}");
    let sweep = String::from_utf8_lossy(&h4(&["sweep", "--help"]).stdout).into_owned();
    for needle in ["start:stop:count", "kp outermost", "10 000 runs", "halted"] {
        assert!(sweep.contains(needle), "{needle}: {sweep}");
    }
    let min = String::from_utf8_lossy(&h4(&["min-cycle", "--help"]).stdout).into_owned();
    for needle in ["bisection to 1 ms", "binding", "monotone", "--torque-limit"] {
        assert!(min.contains(needle), "{needle}: {min}");
    }
}
