//! `h4 workspace` and the new `h4 ik` keys end to end.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::{Command, Output};

fn h4(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_h4"))
        .args(args)
        .output()
        .expect("run h4")
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

#[test]
fn workspace_json_has_every_cell_with_its_status() {
    let v = json(&h4(&[
        "workspace",
        "--z",
        "-0.52",
        "--step",
        "0.05",
        "--json",
    ]));
    for key in [
        "plane",
        "level_m",
        "alpha_deg",
        "mode",
        "step_m",
        "x_range_m",
        "v_range_m",
        "columns",
        "rows",
        "reachable_fraction",
        "cells",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 24 * 24);
    let reachable: Vec<_> = cells
        .iter()
        .filter(|c| c["status"] == "reachable")
        .collect();
    assert!(!reachable.is_empty() && reachable.len() < cells.len());
    for c in &reachable {
        let m = c["parallel_margin"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&m));
        assert!(c["serial_margin"].as_f64().unwrap() > 0.0);
    }
    // The centre cell, at (±0.025, ±0.025), is reachable.
    let centre = cells.iter().find(|c| {
        let p = c["position_m"].as_array().unwrap();
        p[0].as_f64().unwrap().abs() < 0.03 && p[1].as_f64().unwrap().abs() < 0.03
    });
    assert_eq!(centre.unwrap()["status"], "reachable");
}

#[test]
fn a_turned_plate_shows_rods_hitting_the_plate_and_a_png_is_written() {
    let png = std::env::temp_dir().join(format!("h4-ws-{}.png", std::process::id()));
    let o = h4(&[
        "workspace",
        "--y",
        "0",
        "--alpha",
        "80",
        "--step",
        "0.05",
        "--json",
        "--png",
        png.to_str().unwrap(),
    ]);
    let v = json(&o);
    assert_eq!(v["plane"], "vertical");
    let cells = v["cells"].as_array().unwrap();
    assert!(cells.iter().any(|c| c["status"] == "rod_plate"));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
    std::fs::remove_file(&png).ok();
}

#[test]
fn bad_workspace_arguments_are_one_line() {
    for args in [
        vec!["workspace", "--step", "0.1"],
        vec!["workspace", "--z", "-0.5", "--y", "0"],
        vec!["workspace", "--z", "-0.5", "--step", "1e-9"],
        vec!["workspace", "--z", "nan"],
        vec!["workspace", "--z", "-0.5", "--mode", "16"],
    ] {
        let o = h4(&args);
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn ik_json_names_broken_limits_and_the_transmission() {
    let ok = json(&h4(&["ik", "0.1", "0", "-0.5", "10", "--json"]));
    assert_eq!(ok["limits"].as_array().unwrap().len(), 0);
    let axes = ok["transmission"]["velocity_axes_m_s"].as_array().unwrap();
    assert_eq!(axes.len(), 3);
    assert!(axes[0].as_f64().unwrap() >= axes[2].as_f64().unwrap());
    assert!(ok["parallel_margin"].as_f64().unwrap() > 0.3);
    let turned = json(&h4(&["ik", "0", "0", "-0.52", "78", "--json"]));
    let limits = turned["limits"].as_array().unwrap();
    assert!(
        limits.iter().any(|l| l["kind"] == "rod_plate"),
        "{limits:?}"
    );
}
