//! A run is a pure function of its inputs: the same run, replayed, writes the same bytes.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use h4_core::{AdeptCycle, Params, PlateTrajectory, SimConfig, Simulation, StepRecord};

/// The fast cycle with the torque limit on, so that clipping and its flags are exercised.
fn fast_cycle() -> Simulation {
    let trajectory = PlateTrajectory::Adept(AdeptCycle::new(0.49).unwrap());
    Simulation::new(Params::default(), SimConfig::default(), trajectory).unwrap()
}

/// The CSV of `duration_s` more of the run: the header, then one row per plant step.
fn csv(sim: &mut Simulation, duration_s: f64) -> String {
    let mut out = String::from(StepRecord::CSV_HEADER);
    out.push('\n');
    sim.advance(duration_s, |r| {
        out.push_str(&r.csv_row());
        out.push('\n');
    })
    .unwrap();
    out
}

/// Panics at the first line where two outputs differ.
fn assert_same_bytes(a: &str, b: &str, what: &str) {
    if let Some((n, (x, y))) = a
        .lines()
        .zip(b.lines())
        .enumerate()
        .find(|(_, (x, y))| x != y)
    {
        panic!("{what}: line {n} differs:\n{x}\n{y}");
    }
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    assert!(a == b, "{what}");
}

/// Two fresh runs of the same cycle give byte-identical CSV, every field of every step (to the
/// 9 significant digits written, and so the state behind them). Catches hidden shared or global
/// state (a static cache, a counter), iteration over a hash map, reading uninitialised or stale
/// data, or anything that depends on time or threads.
#[test]
fn the_same_run_twice_gives_byte_identical_csv() {
    let first = csv(&mut fast_cycle(), 0.49);
    let second = csv(&mut fast_cycle(), 0.49);
    assert_same_bytes(&first, &second, "second run");

    // The comparison has something to compare: every step written, rows that change, the
    // torque limit reached, and as many fields in each row as in the header.
    let rows: Vec<&str> = first.lines().skip(1).collect();
    let steps = (0.49 / fast_cycle().plant_dt_s()).round() as usize;
    assert_eq!(rows.len(), steps);
    let columns = StepRecord::CSV_HEADER.split(',').count();
    assert_eq!(columns, 38);
    assert!(rows.iter().all(|r| r.split(',').count() == columns));
    assert!(rows.windows(2).all(|w| w[0] != w[1]));
    let sat = StepRecord::CSV_HEADER
        .split(',')
        .position(|c| c == "sat1")
        .unwrap();
    assert!(rows
        .iter()
        .any(|r| r.split(',').skip(sat).take(4).any(|f| f == "1")));
}

/// A clone taken mid-run continues exactly as the original, and a reset run replays the fresh
/// run. Catches state shared between clones, and state that `reset` leaves behind (the held
/// command, τd, the next sample instant, the interpolated reference).
#[test]
fn a_clone_and_a_reset_replay_the_same_bytes() {
    let fresh = csv(&mut fast_cycle(), 0.3);

    let mut sim = fast_cycle();
    let head = csv(&mut sim, 0.15);
    let mut twin = sim.clone();
    let tail = csv(&mut sim, 0.15);
    assert_same_bytes(&tail, &csv(&mut twin, 0.15), "clone");
    // Split at 0.15 s, the run is still the fresh one.
    let joined = format!("{head}{}", tail.split_once('\n').unwrap().1);
    assert_same_bytes(&joined, &fresh, "run split in two");

    sim.reset().unwrap();
    assert_same_bytes(&csv(&mut sim, 0.3), &fresh, "reset run");
}
