//! The linearised sampled-loop analysis (`sampled_loop_stability`) against the closed-loop
//! simulation: the full plant (distributed rod masses, arm gravity), the sampled dynamic
//! controller and the continuous driver, for gain sets that span stable, ringing and unstable.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::print_stderr)]
// The allocation check needs `unsafe impl GlobalAlloc`; it forwards to the system allocator.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use h4_core::{
    sampled_loop_stability, AdeptCycle, CommandTiming, ControllerKind, DVec3, DVec4, Gains,
    HaltReason, InstabilityCause, LoopStability, LoopVerdict, Params, PlatePose, PlateTrajectory,
    SimConfig, SimError, Simulation, MARGINAL_RINGING_RATIO,
};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Count only on the thread under test.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds GlobalAlloc's contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: same layout, as the caller guarantees for `alloc`.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        // SAFETY: forwarded with the caller's guarantees.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn gains(kp_per_s: f64, kd: f64, kv_nm_per_rad_s: f64, sample_period_s: f64) -> Gains {
    Gains {
        kp_per_s,
        kd,
        kv_nm_per_rad_s,
        sample_period_s,
    }
}

/// What one simulated run did.
#[derive(Debug, Clone)]
struct Run {
    /// When and why the run stopped as unstable.
    halted: Option<(f64, HaltReason)>,
    /// Fraction of plant steps with some motor at the torque limit.
    saturated_fraction: f64,
    /// Largest |θd − θ| over the run and over its last quarter (rad).
    max_error_rad: f64,
    late_error_rad: f64,
    /// Largest |τ| (N·m).
    peak_torque_nm: f64,
    /// Swings of the held command (sign changes of its second difference between samples)
    /// while the swing stays above 5 % of the largest: how long the loop rings.
    swings: usize,
}

impl Run {
    fn diverged(&self) -> bool {
        self.halted.is_some() || self.late_error_rad > self.max_error_rad * 0.5
    }
}

fn describe(r: &Run) -> String {
    match &r.halted {
        Some((t, reason)) => format!("halted at {t:.3} s ({reason})"),
        None => format!(
            "ran: sat {:.2}, max err {:.1e}, late err {:.1e}, peak τ {:.1}, swings {}",
            r.saturated_fraction, r.max_error_rad, r.late_error_rad, r.peak_torque_nm, r.swings
        ),
    }
}

enum Motion {
    /// From rest at home, a step of the desired pose by (dx, dy, dz, dα): every mode moves.
    /// Runs 0.4 s and at least 80 samples.
    Step,
    /// The same step, run for this long (s).
    LongStep(f64),
    /// The Adept cycle at 0.84 s, the app's default.
    Adept,
}

const STEP: DVec4 = DVec4::new(1e-3, -1e-3, 2e-3, 0.01);

fn simulate(g: Gains, saturation: bool, motion: &Motion) -> Run {
    simulate_timed(g, CommandTiming::OnTime, saturation, motion)
}

/// [`simulate`] with the command on time or one sample late.
fn simulate_timed(g: Gains, timing: CommandTiming, saturation: bool, motion: &Motion) -> Run {
    let params = Params::default();
    let config = SimConfig {
        controller: ControllerKind::Dynamic,
        gains: g,
        saturation,
        computation_delay: timing == CommandTiming::OneSampleLate,
        ..SimConfig::default()
    };
    let home = params.geometry.home;
    let (trajectory, duration_s) = match motion {
        Motion::Step => (
            PlateTrajectory::Hold(home),
            (80.0 * g.sample_period_s).max(0.4),
        ),
        Motion::LongStep(duration_s) => (PlateTrajectory::Hold(home), *duration_s),
        Motion::Adept => (PlateTrajectory::Adept(AdeptCycle::new(0.84).unwrap()), 0.84),
    };
    let mut sim = Simulation::new(params, config, trajectory).unwrap();
    if let Motion::Step | Motion::LongStep(_) = motion {
        let target = PlatePose::new(
            home.position + DVec3::new(STEP.x, STEP.y, STEP.z),
            home.alpha_rad + STEP.w,
        );
        sim.set_trajectory(PlateTrajectory::Hold(target)).unwrap();
    }
    let per_sample = (g.sample_period_s / sim.plant_dt_s()).round() as usize;
    let late_from = 0.75 * duration_s;
    let (mut steps, mut saturated) = (0usize, 0usize);
    let (mut max_error, mut late_error, mut peak_torque) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut commands: Vec<DVec4> = Vec::new();
    let result = sim.advance(duration_s, |r| {
        steps += 1;
        saturated += usize::from(r.saturated.iter().any(|s| *s));
        let e = r.joint_error().abs().max_element();
        max_error = max_error.max(e);
        peak_torque = peak_torque.max(r.torque.abs().max_element());
        if r.t_s >= late_from {
            late_error = late_error.max(e);
        }
        if steps % per_sample == 0 {
            commands.push(r.command);
        }
    });
    let halted = match result {
        Ok(_) => None,
        Err(SimError::Halted { t_s, reason }) => {
            assert!(reason.is_instability(), "{reason}");
            Some((t_s, reason))
        }
        Err(e) => panic!("{e}"),
    };
    Run {
        halted,
        saturated_fraction: saturated as f64 / steps.max(1) as f64,
        max_error_rad: max_error,
        late_error_rad: late_error,
        peak_torque_nm: peak_torque,
        swings: swings(&commands),
    }
}

/// Most sign changes, over the motors, of the command's second difference up to the last
/// sample where it is still above 5 % of its largest (the first samples after the step
/// excluded: the step itself is a jump of the command).
fn swings(commands: &[DVec4]) -> usize {
    let d2: Vec<DVec4> = commands
        .windows(3)
        .skip(2)
        .map(|w| w[2] - 2.0 * w[1] + w[0])
        .collect();
    (0..4)
        .map(|m| {
            let peak = d2.iter().fold(0.0_f64, |p, d| p.max(d[m].abs()));
            let Some(last) = d2.iter().rposition(|d| d[m].abs() >= 0.05 * peak) else {
                return 0;
            };
            d2[..=last]
                .windows(2)
                .filter(|w| w[0][m] * w[1][m] < 0.0)
                .count()
        })
        .max()
        .unwrap_or(0)
}

/// Swings above 5 % for a mode with ringing ratio R: R^n = 0.05 at the marginal band's edge.
fn swings_at_band_edge() -> usize {
    (0.05_f64.ln() / MARGINAL_RINGING_RATIO.ln()).round() as usize
}

struct Case {
    name: &'static str,
    gains: Gains,
    timing: CommandTiming,
    expected: LoopVerdict,
}

fn case(name: &'static str, gains: Gains, expected: LoopVerdict) -> Case {
    Case {
        name,
        gains,
        timing: CommandTiming::OnTime,
        expected,
    }
}

/// A case with the command one sample late (`SimConfig::computation_delay`).
fn late_case(name: &'static str, gains: Gains, expected: LoopVerdict) -> Case {
    Case {
        timing: CommandTiming::OneSampleLate,
        ..case(name, gains, expected)
    }
}

/// Gain sets spanning the three verdicts, none within 2 % of a threshold in R.
fn grid() -> Vec<Case> {
    use LoopVerdict::{Marginal, Stable, Unstable};
    vec![
        case("paper", Gains::PAPER, Stable),
        case("paper, ΔT 10 ms", gains(100.0, 2.5, 11.0, 0.01), Unstable),
        case("Kv 1000", gains(100.0, 2.5, 1000.0, 1e-3), Unstable),
        case("Kv 1000, Kd 0.5", gains(100.0, 0.5, 1000.0, 1e-3), Stable),
        case("Kp 3000, Kd 0", gains(3000.0, 0.0, 11.0, 1e-3), Unstable),
        case("Kp 1000, Kd 0", gains(1000.0, 0.0, 11.0, 1e-3), Stable),
        case("Kp 1900, Kd 0", gains(1900.0, 0.0, 11.0, 1e-3), Marginal),
        case("Kd 5.8", gains(100.0, 5.8, 11.0, 1e-3), Marginal),
        case("Kd 3, ΔT 2 ms", gains(100.0, 3.0, 11.0, 2e-3), Marginal),
        case("Kd 0, ΔT 20 ms", gains(100.0, 0.0, 11.0, 0.02), Stable),
        // One sample late: the delay alone turns some of the stable sets above unstable.
        late_case("paper, late", Gains::PAPER, Stable),
        late_case("Kd 3, late", gains(100.0, 3.0, 11.0, 1e-3), Stable),
        late_case("Kd 4, late", gains(100.0, 4.0, 11.0, 1e-3), Unstable),
        late_case(
            "Kp 1000, Kd 0, late",
            gains(1000.0, 0.0, 11.0, 1e-3),
            Unstable,
        ),
        late_case(
            "Kp 650, Kd 0, late",
            gains(650.0, 0.0, 11.0, 1e-3),
            Marginal,
        ),
        late_case(
            "Kd 2.5, ΔT 2 ms, late",
            gains(100.0, 2.5, 11.0, 2e-3),
            Unstable,
        ),
        case(
            "Kp 1500, ΔT 20 ms",
            gains(1500.0, 2.5, 11.0, 0.02),
            Unstable,
        ),
        case(
            "Kp 400, Kd 0, Kv 1, ΔT 20 ms",
            gains(400.0, 0.0, 1.0, 0.02),
            Unstable,
        ),
    ]
}

fn analyse(g: &Gains) -> LoopStability {
    analyse_timed(g, CommandTiming::OnTime)
}

fn analyse_timed(g: &Gains, timing: CommandTiming) -> LoopStability {
    sampled_loop_stability(g, &Params::default(), timing).unwrap()
}

/// What the simulation must show for each verdict. Small-signal (a few mrad, no torque limit):
/// Stable settles within a few swings, Marginal rings for more swings than the band's edge
/// allows but does not grow, Unstable grows until the run halts. With the torque limit on the
/// Adept cycle: Stable keeps off the limit most of the time, Unstable halts or spends most of
/// the run at the limit.
fn check_agreement(c: &Case, s: &LoopStability, step: &Run, adept: &Run) -> Result<(), String> {
    let edge = swings_at_band_edge();
    let ok = match s.verdict {
        LoopVerdict::Stable => {
            !step.diverged()
                && step.swings < edge
                && adept.halted.is_none()
                && adept.saturated_fraction < 0.25
        }
        LoopVerdict::Marginal => !step.diverged() && step.swings >= edge && adept.halted.is_none(),
        LoopVerdict::Unstable => {
            step.diverged() && (adept.halted.is_some() || adept.saturated_fraction > 0.5)
        }
    };
    if ok {
        Ok(())
    } else {
        Err(format!(
            "{}: predicted {s}, but step: {}; Adept: {}",
            c.name,
            describe(step),
            describe(adept)
        ))
    }
}

#[test]
fn predicted_verdicts_agree_with_the_simulation() {
    let cases = grid();
    for verdict in [
        LoopVerdict::Stable,
        LoopVerdict::Marginal,
        LoopVerdict::Unstable,
    ] {
        assert!(cases.iter().any(|c| c.expected == verdict), "{verdict}");
    }
    let mut failures = Vec::new();
    for c in &cases {
        let s = analyse_timed(&c.gains, c.timing);
        let step = simulate_timed(c.gains, c.timing, false, &Motion::Step);
        let adept = simulate_timed(c.gains, c.timing, true, &Motion::Adept);
        eprintln!(
            "{:30} ρ {:.3}  R {:.3}  {:8} | step, no limit: {} | Adept 0.84 s, limit: {}",
            c.name,
            s.spectral_radius,
            s.ringing_ratio,
            s.verdict.label(),
            describe(&step),
            describe(&adept)
        );
        if let Some(cause) = &s.cause {
            eprintln!("{:30} cause: {cause}", "");
        }
        if s.verdict != c.expected {
            failures.push(format!(
                "{}: expected {}, predicted {s}",
                c.name, c.expected
            ));
        }
        // Away from the thresholds, so that the comparison is not decided by rounding.
        let r = s.ringing_ratio;
        for edge in [MARGINAL_RINGING_RATIO, 1.0] {
            if (r - edge).abs() <= 0.02 * edge {
                failures.push(format!("{}: R = {r} too close to {edge}", c.name));
            }
        }
        if let Err(e) = check_agreement(c, &s, &step, &adept) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The paper's gains are far inside the stable region: nothing rings (R = 0, every eigenvalue
/// real and positive), and doubling Kd or ΔT, or raising Kp tenfold, still leaves them stable.
#[test]
fn paper_gains_are_stable_with_a_margin() {
    let s = analyse(&Gains::PAPER);
    assert_eq!(s.verdict, LoopVerdict::Stable, "{s}");
    assert!(s.cause.is_none());
    assert!(s.ringing_ratio < 0.1, "{s}");
    // The slow mode is the continuous loop's, about e^(−Kp·ΔT/(1 + Kd)).
    let slow = (-100.0 * 1e-3 / 3.5_f64).exp();
    assert!((s.spectral_radius - slow).abs() < 2e-3, "{s}");
    for g in [
        gains(100.0, 5.0, 11.0, 1e-3),
        gains(100.0, 2.5, 11.0, 2e-3),
        gains(1000.0, 2.5, 11.0, 1e-3),
    ] {
        let s = analyse(&g);
        assert_eq!(s.verdict, LoopVerdict::Stable, "{g:?}: {s}");
    }
    // And the simulation settles without touching the torque limit.
    let adept = simulate(Gains::PAPER, true, &Motion::Adept);
    assert!(adept.halted.is_none() && adept.saturated_fraction == 0.0);
}

/// The causes named for typical bad gains, and the change each proposes does stabilise the
/// simulation, which rang or diverged before. "Kd too small" needs a soft servo (an underdamped continuous loop): with the
/// paper's Kv, raising Kd never helps first.
#[test]
fn causes_name_the_change_that_helps() {
    let expect = |g: Gains, check: fn(&InstabilityCause) -> bool| {
        let s = analyse(&g);
        let cause = s.cause.expect("a cause");
        assert!(check(&cause), "{g:?}: {cause}");
        cause
    };
    let ten_ms = expect(gains(100.0, 2.5, 11.0, 0.01), |c| {
        matches!(c, InstabilityCause::KdTooLargeForSample { .. })
    });
    // The stiff servo needs Kd below 1 (θ̇ₖ₊₁ ≈ −Kd·θ̇ₖ).
    let stiff = expect(gains(100.0, 2.5, 1000.0, 1e-3), |c| match c {
        InstabilityCause::KdTooLargeForSample { stable_kd, .. } => *stable_kd < 1.0,
        _ => false,
    });
    let high_kp = expect(gains(3000.0, 0.0, 11.0, 1e-3), |c| {
        matches!(c, InstabilityCause::KpTimesSampleTooLarge { .. })
    });
    let long_period = expect(gains(1500.0, 2.5, 11.0, 0.02), |c| {
        matches!(c, InstabilityCause::SamplePeriodTooLong { .. })
    });
    let soft_servo = expect(gains(1600.0, 0.0, 0.3, 2e-4), |c| {
        matches!(c, InstabilityCause::KdTooSmall { .. })
    });
    for (g, cause) in [
        (gains(100.0, 2.5, 11.0, 0.01), ten_ms),
        (gains(100.0, 2.5, 1000.0, 1e-3), stiff),
        (gains(3000.0, 0.0, 11.0, 1e-3), high_kp),
        (gains(1500.0, 2.5, 11.0, 0.02), long_period),
        (gains(1600.0, 0.0, 0.3, 2e-4), soft_servo),
    ] {
        let text = cause.to_string();
        assert!(text.contains("than") || text.contains("above") || text.contains("below"));
        // Ten per cent past the proposed value, inside the stable side.
        let fixed = match cause {
            InstabilityCause::KpTimesSampleTooLarge {
                stable_kp_per_s, ..
            } => Gains {
                kp_per_s: 0.9 * stable_kp_per_s,
                ..g
            },
            InstabilityCause::KdTooLargeForSample { stable_kd, .. } => Gains {
                kd: 0.9 * stable_kd,
                ..g
            },
            InstabilityCause::KdTooSmall { stable_kd, .. } => Gains {
                kd: 1.1 * stable_kd,
                ..g
            },
            InstabilityCause::SamplePeriodTooLong {
                stable_sample_period_s,
                ..
            } => Gains {
                sample_period_s: 0.9 * stable_sample_period_s,
                ..g
            },
            other => panic!("{other}"),
        };
        let s = analyse(&fixed);
        assert_eq!(s.verdict, LoopVerdict::Stable, "{fixed:?}: {s}");
        // 2 s: the soft servo swings once every 26 ms.
        let before = simulate(g, false, &Motion::LongStep(2.0));
        let after = simulate(fixed, false, &Motion::LongStep(2.0));
        let edge = swings_at_band_edge();
        assert!(
            before.diverged() || before.swings >= edge,
            "{g:?}: {}",
            describe(&before)
        );
        assert!(
            !after.diverged() && after.swings < edge,
            "{fixed:?} ({text}): {}",
            describe(&after)
        );
    }
}

/// How `MARGINAL_RINGING_RATIO` was chosen: sweeps of Kd at several ΔT, of Kp with Kd = 0 and
/// of Kd with a stiff servo, printing for every 0.01 of R between 0.8 and 1.02 what the
/// Adept cycle with the torque limit and a small step do. Run with
/// `cargo test -p h4-core --test loop_stability -- --ignored --nocapture`.
#[test]
#[ignore = "measurement: prints a table"]
fn marginal_band_measurement() {
    let mut rows = Vec::new();
    for dt in [1e-3, 2e-3, 5e-3, 1e-2, 2e-2] {
        rows.extend((0..=600).map(|i| gains(100.0, 0.01 * f64::from(i), 11.0, dt)));
    }
    rows.extend((0..=200).map(|i| gains(1000.0 + 10.0 * f64::from(i), 0.0, 11.0, 1e-3)));
    rows.extend((0..=100).map(|i| gains(100.0, 0.01 * f64::from(i), 1000.0, 1e-3)));
    let mut last: Option<f64> = None;
    for g in rows {
        let s = analyse(&g);
        let r = s.ringing_ratio;
        if !(0.8..=1.02).contains(&r) || last.is_some_and(|l| (r - l).abs() < 0.01) {
            continue;
        }
        last = Some(r);
        let step = simulate(g, false, &Motion::Step);
        let adept = simulate(g, true, &Motion::Adept);
        eprintln!(
            "Kp {:5.0} Kd {:4.2} Kv {:4.0} ΔT {:4.1} ms | ρ {:.3} R {:.3} {:8} | step: {} | \
             Adept: {}",
            g.kp_per_s,
            g.kd,
            g.kv_nm_per_rad_s,
            g.sample_period_s * 1e3,
            s.spectral_radius,
            r,
            s.verdict.label(),
            describe(&step),
            describe(&adept),
        );
    }
}

/// The analysis, cause search included, allocates nothing (it may run every frame in the UI).
#[test]
fn analysis_allocates_nothing() {
    let params = Params::default();
    let sets = [
        Gains::PAPER,
        gains(100.0, 2.5, 11.0, 0.01),
        gains(1500.0, 2.5, 11.0, 0.02),
        gains(1600.0, 0.0, 0.3, 2e-4),
        gains(f64::NAN, 2.5, 11.0, 1e-3),
    ];
    COUNTING.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let mut causes = 0;
    for timing in [CommandTiming::OnTime, CommandTiming::OneSampleLate] {
        for g in &sets {
            if let Ok(s) = sampled_loop_stability(g, &params, timing) {
                causes += usize::from(s.cause.is_some());
            }
        }
    }
    let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
    COUNTING.with(|c| c.set(false));
    assert_eq!(allocations, 0);
    assert_eq!(causes, 6);
}
