//! The `h4` binary end to end: output, summaries, and one-line errors with non-zero exits.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

fn h4(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_h4"))
        .args(args)
        .output()
        .expect("run h4")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("h4-cli-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// A failure prints exactly one line on stderr and exits non-zero.
fn assert_one_line_error(o: &Output, needle: &str) {
    assert!(!o.status.success(), "expected failure, got {:?}", o.status);
    let err = stderr(o);
    assert_eq!(err.trim_end().lines().count(), 1, "stderr: {err}");
    assert!(err.contains(needle), "stderr {err:?} lacks {needle:?}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn params_prints_defaults_that_load_back() {
    let o = h4(&["params"]);
    assert!(o.status.success());
    let json = stdout(&o);
    let back = h4_core::Params::from_json(&json).expect("parse");
    assert_eq!(back, h4_core::Params::default());
    let path = temp_dir("params").join("p.json");
    std::fs::write(
        &path,
        json.replace("\"payload_kg\": 0.0", "\"payload_kg\": 0.2"),
    )
    .unwrap();
    let o = h4(&["--params", path.to_str().unwrap(), "params"]);
    assert!(stdout(&o).contains("\"payload_kg\": 0.2"), "{}", stdout(&o));
}

#[test]
fn ik_and_fk_agree_at_home() {
    let o = h4(&["ik", "0", "0", "-0.52", "0"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("36.31"), "{}", stdout(&o));
    let o = h4(&["fk", "36.3118", "36.3118", "36.3118", "36.3118"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("-0.5200"), "{}", stdout(&o));
}

/// `h4 fk --all --json`: every assembly mode, sorted by z, the working one marked. At home the
/// spec's four (h4-model.md, "Limits of the reduced model"): the working pose, its twin at
/// α = 180°, two above the motor plane.
#[test]
fn fk_all_lists_every_assembly_mode_sorted_by_z() {
    let o = h4(&[
        "fk", "36.3118", "36.3118", "36.3118", "36.3118", "--all", "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let list = v.as_array().expect("an array");
    assert_eq!(list.len(), 4, "{v}");
    let mut keys: Vec<&str> = list[0]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "alpha_deg",
            "assembly",
            "closure_error_m",
            "limits",
            "position_m",
            "working"
        ]
    );
    let z: Vec<f64> = list
        .iter()
        .map(|s| s["position_m"].as_array().unwrap()[2].as_f64().unwrap())
        .collect();
    assert!(z.windows(2).all(|w| w[0] <= w[1]), "not sorted by z: {z:?}");
    let working: Vec<usize> = (0..4).filter(|&i| list[i]["working"] == true).collect();
    assert_eq!(working, [0], "{v}");
    // The working pose breaks no limit; its twin across the singularity (turned 180°) is listed
    // too, with the rods it would push through each other.
    assert_eq!(list[0]["limits"].as_array().unwrap().len(), 0, "{v}");
    assert_eq!(list[1]["limits"], serde_json::json!(["rod_rod"]), "{v}");
    assert!((z[0] + 0.52).abs() < 1e-5, "{z:?}");
    assert!(z[2] > 0.0 && z[3] > 0.0, "{z:?}");
    let twin = list[1]["alpha_deg"].as_f64().unwrap();
    assert!((twin.abs() - 180.0).abs() < 1e-6, "{twin}");
    assert_eq!(list[1]["assembly"], "across_parallel_singularity");
    for s in list {
        let e = s["closure_error_m"].as_f64().unwrap();
        assert!((0.0..1e-10).contains(&e), "{e}");
    }

    // Off the symmetric home: the pose IK started from is among them, and it is the working one.
    let o = h4(&["ik", "0.1", "-0.05", "-0.45", "30", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let theta: Vec<String> = v["theta_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| format!("{:.12}", t.as_f64().unwrap()))
        .collect();
    let mut args = vec!["fk"];
    args.extend(theta.iter().map(String::as_str));
    args.extend(["--all", "--json"]);
    let o = h4(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let working: Vec<&serde_json::Value> = v
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["working"] == true)
        .collect();
    assert_eq!(working.len(), 1, "{v}");
    let p = working[0]["position_m"].as_array().unwrap();
    for (got, want) in p.iter().zip([0.1, -0.05, -0.45]) {
        assert!((got.as_f64().unwrap() - want).abs() < 1e-9, "{v}");
    }
    assert!((working[0]["alpha_deg"].as_f64().unwrap() - 30.0).abs() < 1e-8);

    // The plain-text table: a header and one row per solution, the working one named.
    let o = h4(&["fk", "36.3118", "36.3118", "36.3118", "36.3118", "--all"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert_eq!(text.lines().count(), 5, "{text}");
    assert!(text.lines().nth(1).unwrap().contains("working"), "{text}");
    assert!(!text.contains("-0.000000"), "{text}");
}

#[test]
fn bad_input_gives_one_clear_line() {
    assert_one_line_error(&h4(&["ik", "0", "0", "-1.2", "0"]), "leg 1 cannot reach");
    assert_one_line_error(&h4(&["run", "--kp", "abc"]), "--kp");
    assert_one_line_error(&h4(&["run", "--cycle-time", "0"]), "cycle time");
    assert_one_line_error(&h4(&["run", "--kv", "-1"]), "kv");
    assert_one_line_error(&h4(&["fk", "0", "0", "0"]), "T4_DEG");
    assert_one_line_error(&h4(&["fk", "nan", "0", "0", "0", "--all"]), "not finite");
    assert_one_line_error(
        &h4(&["fk", "58", "-53", "30", "-1", "--all", "--json"]),
        "no plate pose closes all four legs",
    );
    assert_one_line_error(&h4(&["fk", "36", "36", "36", "36", "--json"]), "--all");
    assert_one_line_error(
        &h4(&["--params", "/nonexistent/p.json", "params"]),
        "cannot read",
    );
    let bad = temp_dir("bad").join("bad.json");
    std::fs::write(&bad, r#"{"inertia": {"central_bar_mass_kg": -0.4}}"#).unwrap();
    assert_one_line_error(
        &h4(&["--params", bad.to_str().unwrap(), "params"]),
        "inertia.central_bar_mass_kg",
    );
    std::fs::write(&bad, "{ not json").unwrap();
    assert_one_line_error(&h4(&["--params", bad.to_str().unwrap(), "run"]), "JSON");
    assert_one_line_error(
        &h4(&["run", "--controller", "pd", "--kp", "3000", "--kd", "0"]),
        "unstable",
    );
}

#[test]
fn run_writes_a_complete_summary_and_csv() {
    let dir = temp_dir("run");
    let csv = dir.join("run.csv");
    let o = h4(&[
        "run",
        "--controller",
        "pd-ff",
        "--csv",
        csv.to_str().unwrap(),
        "--summary-json",
        "-",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("summary JSON");
    for (key, len) in [
        ("max_joint_error_rad", 4),
        ("rms_joint_error_rad", 4),
        ("max_plate_error_m", 3),
        ("peak_torque_nm", 4),
    ] {
        let arr = v[key].as_array().unwrap_or_else(|| panic!("{key} missing"));
        assert_eq!(arr.len(), len, "{key}");
        assert!(arr.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)));
    }
    for key in [
        "saturated_fraction",
        "peak_speed_rad_s",
        "max_closure_error_m",
        "simulated_s",
        "wall_s",
    ] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}");
    }
    assert!((v["simulated_s"].as_f64().unwrap() - 0.84).abs() < 1e-6);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("t_s,theta1_rad"));
    assert_eq!(
        lines.count(),
        841,
        "initial state plus one row per 1 ms step (the automatic step for the paper's gains)"
    );
    assert_eq!(v["plant_step"], "auto");
    assert_eq!(v["plant_dt_s"], 1e-3);
    assert_eq!(v["integrator"], "rkn4");
}

#[test]
fn paper_writes_the_figures_and_the_table() {
    let dir = temp_dir("paper");
    let o = h4(&["paper", "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "fig09_pd.png",
        "fig10_pd_ff.png",
        "fig11_dynamic.png",
        "fig12_dynamic_049.png",
        "fig13_torques.png",
    ] {
        let bytes = std::fs::read(dir.join(f)).unwrap();
        assert!(bytes.starts_with(b"\x89PNG"), "{f}");
        assert!(bytes.len() > 20_000, "{f} looks empty");
        let svg = std::fs::read_to_string(dir.join(f).with_extension("svg")).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("t [s]"), "{f}");
    }
    let table = std::fs::read_to_string(dir.join("metrics.md")).unwrap();
    assert_eq!(table.lines().count(), 6, "{table}");
    assert!(table.contains("Fig. 12"));
}

#[test]
fn hostile_numbers_give_one_typed_line_not_a_crash() {
    // Was: a 3 PB allocation and an abort.
    assert_one_line_error(
        &h4(&["run", "--cycle-time", "1e9"]),
        "at most 10.0 s, got 1000000000.0 s",
    );
    // Was: NaN motor angles with exit 0.
    assert_one_line_error(&h4(&["ik", "1e300", "0", "-0.5", "0"]), "too far");
    // Was: "must be greater than zero".
    assert_one_line_error(
        &h4(&["run", "--sample-period", "0.5"]),
        "gains.sample_period_s must be in [0.0001, 0.02], got 0.5",
    );
    assert_one_line_error(&h4(&["run", "--dt", "1e-9"]), "plant step must be in");
    assert_one_line_error(
        &h4(&["run", "--kv", "1000", "--dt", "1e-4"]),
        "at most 1.10e-5 s is stable",
    );
    // Was: accepted, then a parallel-singularity message said twice.
    let dir = temp_dir("huge");
    let path = dir.join("huge.json");
    std::fs::write(&path, r#"{"geometry": {"arm_length_m": 1e308}}"#).unwrap();
    let o = h4(&["--params", path.to_str().unwrap(), "run"]);
    assert_one_line_error(
        &o,
        "geometry.arm_length_m must be in [0.001, 10.0], got 1e308",
    );
}

#[test]
fn a_closed_stdout_ends_quietly() {
    use std::process::Stdio;
    let mut child = Command::new(env!("CARGO_BIN_EXE_h4"))
        .args(["run", "--csv", "-"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read one line, then hang up: the rest of the CSV meets a closed pipe.
    let mut out = child.stdout.take().unwrap();
    let mut first = [0u8; 16];
    std::io::Read::read_exact(&mut out, &mut first).unwrap();
    drop(out);
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert!(!err.contains("panicked"), "{err}");
    assert!(o.status.success(), "{:?}: {err}", o.status);
}

#[test]
fn csv_dash_streams_to_stdout() {
    let o = h4(&["run", "--csv", "-", "--record-every", "10"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = stdout(&o);
    let mut lines = csv.lines();
    assert!(lines.next().unwrap().starts_with("t_s,theta1_rad"));
    // 0.84 s at 1 ms, every 10th step, plus the initial state.
    assert_eq!(lines.count(), 85, "{csv:.200}");
    assert!(!PathBuf::from("-").exists(), "no file named '-'");
    // The human summary moved to stderr.
    assert!(stderr(&o).contains("max joint error"), "{}", stderr(&o));
}

#[test]
fn ik_says_when_a_pose_is_across_the_parallel_singularity() {
    let o = h4(&["ik", "0", "0", "-0.5", "95", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["assembly"], "across_parallel_singularity", "{v}");
    assert_eq!(v["theta_deg"].as_array().unwrap().len(), 4);
    let o = h4(&["ik", "0.05", "0", "-0.5", "10", "--json"]);
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["assembly"], "home", "{v}");
    assert_eq!(v["mode"], 0);
}

#[test]
fn help_states_the_model_limits() {
    let o = h4(&["--help"]);
    assert!(o.status.success());
    let text = stdout(&o);
    assert!(text.contains("What the model leaves out"), "{text}");
    assert!(text.contains("roll"), "{text}");
    assert!(text.contains("0.41 kg"), "{text}");
}

#[test]
fn run_can_turn_the_plate_during_the_transfer() {
    let o = h4(&["run", "--rotation-deg", "45", "--summary-json", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(
        (v["rotation_deg"].as_f64().unwrap() - 45.0).abs() < 1e-9,
        "{v}"
    );
    // Turning costs torque: more than the flat cycle's 4.98 N·m.
    let peak = v["peak_torque_nm"].as_array().unwrap();
    assert!(peak.iter().any(|t| t.as_f64().unwrap() > 5.5), "{v}");
    assert_one_line_error(
        &h4(&["run", "--rotation-deg", "95"]),
        "plate's turn must be under ±90°",
    );
}

/// `--late` and `--model-payload` reach the run and its summary; a bad payload is refused by
/// name before anything runs.
#[test]
fn run_takes_the_controller_timing_and_the_models_payload() {
    let o = h4(&[
        "run",
        "--late",
        "--model-payload",
        "0.5",
        "--summary-json",
        "-",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("summary JSON");
    assert_eq!(v["computation_delay"], serde_json::json!(true));
    assert_eq!(v["model_payload_kg"].as_f64(), Some(0.5));
    let plain = h4(&["run", "--summary-json", "-"]);
    let p: serde_json::Value = serde_json::from_str(&stdout(&plain)).expect("summary JSON");
    assert_eq!(p["computation_delay"], serde_json::json!(false));
    assert!(
        p["model_payload_kg"].is_null(),
        "the true payload by default"
    );
    assert_ne!(
        v["max_joint_error_rad"], p["max_joint_error_rad"],
        "a late command and a wrong model change the run"
    );
    let bad = h4(&["run", "--model-payload", "-1"]);
    assert!(!bad.status.success());
    assert!(
        stderr(&bad).contains("model_payload_kg"),
        "{}",
        stderr(&bad)
    );
}

/// Hostile files and options found by review: an endless parameter file, parameters given by
/// position, a pose on the parallel singularity, a grid step past the slice, a full disk for
/// the help, no CSV rows at all.
#[test]
fn hostile_files_and_options_are_refused_or_answered_plainly() {
    assert_one_line_error(
        &h4(&["--params", "/dev/zero", "params"]),
        "parameter file is over 65536 bytes",
    );
    let path = temp_dir("by-position").join("p.json");
    std::fs::write(&path, "[[0.3, 0.5]]").unwrap();
    assert_one_line_error(
        &h4(&["--params", path.to_str().unwrap(), "params"]),
        "must be an object with named fields",
    );
    // α where det A = 0 at this point (found by bisection): cond(A) is infinite.
    let o = h4(&["ik", "0", "0", "-0.5", "91.29618747600985"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("cond_a: ∞"), "{text}");
    assert!(
        text.contains("warning: too close to the parallel singularity"),
        "{text}"
    );
    assert!(text.lines().all(|l| l.len() < 200), "{text}");
    let o = h4(&["ik", "0", "0", "-0.5", "91.29618747600985", "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(json["cond_a"].is_null(), "{json}");
    assert_one_line_error(
        &h4(&["workspace", "--z", "-0.5", "--step", "1e308"]),
        "longer than the slice (1.2 m)",
    );
    assert_one_line_error(
        &h4(&["workspace", "--z", "1e308"]),
        "--z must be in [-1, 0] m",
    );
    assert_one_line_error(&h4(&["workspace", "--y", "0", "--alpha", "400"]), "--alpha");
    assert_one_line_error(&h4(&["run", "--record-every", "0"]), "--record-every");
    let full = std::fs::File::options()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_h4"))
        .arg("--help")
        .stdout(full)
        .output()
        .unwrap();
    assert_one_line_error(&o, "cannot write the help");
}
