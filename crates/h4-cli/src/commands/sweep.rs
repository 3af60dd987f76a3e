//! `h4 sweep`: the Adept cycle over a grid of gains, on every core.

use std::io::IsTerminal;

use anyhow::Context;
use h4_core::{
    AdeptCycle, Gains, Params, ParamsError, PlantStep, PlateTrajectory, ReachCache, SimConfig,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;

use super::run::{config_with, simulate_outcome_cached, Summary};
use crate::cli::SweepArgs;
use crate::output::print_out;

/// Most runs one sweep may ask for (every list's length multiplied).
pub const MAX_RUNS: u64 = 10_000;

/// A list option that cannot be used; checked before any run and before anything is
/// allocated by the list's size.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    #[error("{flag}: empty value in {text:?}")]
    Empty { flag: &'static str, text: String },
    #[error("{flag}: {item:?} is not a number")]
    NotANumber { flag: &'static str, item: String },
    #[error("{flag}: {text:?} is not a range start:stop:count")]
    BadRange { flag: &'static str, text: String },
    #[error("{flag}: the count in {text:?} must be a whole number from 1 to {max}")]
    BadCount {
        flag: &'static str,
        text: String,
        max: u64,
    },
    #[error("{flag}: a range of one value needs start = stop, got {text:?}")]
    OneValueRange { flag: &'static str, text: String },
    #[error("{flag}: more than {max} values")]
    TooManyValues { flag: &'static str, max: u64 },
    #[error("the sweep asks for {runs} runs ({shape}); at most {max} are allowed")]
    TooManyRuns { runs: u64, shape: String, max: u64 },
    #[error("{flag} value {value:?} is refused")]
    Gain {
        flag: &'static str,
        value: f64,
        #[source]
        source: ParamsError,
    },
}

/// A LIST: `a,b,c` or `start:stop:count` (count values, start and stop included).
pub fn parse_list(flag: &'static str, text: &str) -> Result<Vec<f64>, SweepError> {
    let number = |item: &str| {
        let item = item.trim();
        if item.is_empty() {
            return Err(SweepError::Empty {
                flag,
                text: text.to_owned(),
            });
        }
        item.parse::<f64>().map_err(|_| SweepError::NotANumber {
            flag,
            item: item.to_owned(),
        })
    };
    if text.contains(':') {
        let parts: Vec<&str> = text.splitn(4, ':').collect();
        let [start, stop, count] = parts[..] else {
            return Err(SweepError::BadRange {
                flag,
                text: text.to_owned(),
            });
        };
        let (start, stop) = (number(start)?, number(stop)?);
        let count = count
            .trim()
            .parse::<u64>()
            .ok()
            .filter(|n| (1..=MAX_RUNS).contains(n))
            .ok_or_else(|| SweepError::BadCount {
                flag,
                text: text.to_owned(),
                max: MAX_RUNS,
            })?;
        if count == 1 {
            // NaN ≠ NaN: a NaN end is refused later, by the gains' check.
            if start != stop && !(start.is_nan() || stop.is_nan()) {
                return Err(SweepError::OneValueRange {
                    flag,
                    text: text.to_owned(),
                });
            }
            return Ok(vec![start]);
        }
        let last = count - 1;
        return Ok((0..count)
            .map(|i| {
                if i == last {
                    stop
                } else {
                    // Weighted, not start + (stop − start)·f: the difference of two huge ends
                    // overflows.
                    let f = i as f64 / last as f64;
                    start * (1.0 - f) + stop * f
                }
            })
            .collect());
    }
    if text.split(',').count() as u64 > MAX_RUNS {
        return Err(SweepError::TooManyValues {
            flag,
            max: MAX_RUNS,
        });
    }
    text.split(',').map(number).collect()
}

/// The grid's size, refused past [`MAX_RUNS`].
pub fn check_run_count(lists: &[(&'static str, &[f64])]) -> Result<u64, SweepError> {
    // Each list is at most MAX_RUNS long, so four of them multiply within u64.
    let runs = lists
        .iter()
        .fold(1u64, |n, (_, l)| n.saturating_mul(l.len() as u64));
    if runs > MAX_RUNS {
        let shape = lists
            .iter()
            .map(|(flag, l)| format!("{} {flag}", l.len()))
            .collect::<Vec<_>>()
            .join(" × ");
        return Err(SweepError::TooManyRuns {
            runs,
            shape,
            max: MAX_RUNS,
        });
    }
    Ok(runs)
}

/// Every value of a list checked as that gain (finite, in its `Gains` range).
fn check_gains(
    flag: &'static str,
    values: &[f64],
    set: impl Fn(&mut Gains, f64),
) -> Result<(), SweepError> {
    for &value in values {
        let mut gains = Gains::PAPER;
        set(&mut gains, value);
        gains.validate().map_err(|source| SweepError::Gain {
            flag,
            value,
            source,
        })?;
    }
    Ok(())
}

/// One run of the sweep: its gains and the summary `h4 run --summary-json` prints for them,
/// with its halt if it stopped early.
#[derive(Debug, Serialize)]
pub struct Row {
    pub kp: f64,
    pub kd: f64,
    pub kv: f64,
    pub sample_period_s: f64,
    #[serde(flatten)]
    pub summary: Summary,
}

pub fn sweep(params: &Params, args: &SweepArgs) -> anyhow::Result<()> {
    let kp = parse_list("--kp", &args.kp)?;
    let kd = parse_list("--kd", &args.kd)?;
    let kv = match &args.kv {
        Some(text) => parse_list("--kv", text)?,
        None => vec![Gains::PAPER.kv_nm_per_rad_s],
    };
    let periods = match &args.sample_period {
        Some(text) => parse_list("--sample-period", text)?,
        None => vec![Gains::PAPER.sample_period_s],
    };
    check_run_count(&[
        ("--kp", &kp),
        ("--kd", &kd),
        ("--kv", &kv),
        ("--sample-period", &periods),
    ])?;
    check_gains("--kp", &kp, |g, v| g.kp_per_s = v)?;
    check_gains("--kd", &kd, |g, v| g.kd = v)?;
    check_gains("--kv", &kv, |g, v| g.kv_nm_per_rad_s = v)?;
    check_gains("--sample-period", &periods, |g, v| g.sample_period_s = v)?;
    let cycle = AdeptCycle::new(args.cycle_time)?;

    // kp outermost, then kd, kv, ΔT innermost.
    let mut grid = Vec::new();
    for &kp_per_s in &kp {
        for &kd in &kd {
            for &kv_nm_per_rad_s in &kv {
                for &sample_period_s in &periods {
                    grid.push(Gains {
                        kp_per_s,
                        kd,
                        kv_nm_per_rad_s,
                        sample_period_s,
                    });
                }
            }
        }
    }
    let configs: Vec<SimConfig> = grid
        .iter()
        .map(|&gains| {
            let config = config_with(args.controller, gains, args.saturation, PlantStep::Auto);
            config
                .validate(params)
                .with_context(|| gains_label(&gains))?;
            Ok(config)
        })
        .collect::<anyhow::Result<_>>()?;

    let bar = progress_bar(configs.len() as u64);
    // Every row runs the same cycle on the same robot in the same working mode: checked once
    // here, every row's run skips the check.
    let mut reach = ReachCache::default();
    if let Some(first) = configs.first() {
        reach.check(params, &PlateTrajectory::Adept(cycle), first.working_mode)?;
    }
    let rows = configs
        .par_iter()
        .map_with(reach, |cache, config| {
            let row = run_row(params, *config, cycle, cache);
            bar.inc(1);
            row
        })
        .collect::<anyhow::Result<Vec<Row>>>();
    bar.finish_and_clear();
    let rows = rows?;
    if args.json {
        print_out(&serde_json::to_string_pretty(&rows)?)
    } else {
        print_out(&table(&rows))
    }
}

fn run_row(
    params: &Params,
    config: SimConfig,
    cycle: AdeptCycle,
    cache: &mut ReachCache,
) -> anyhow::Result<Row> {
    let g = config.gains;
    let (summary, _) = simulate_outcome_cached(params.clone(), config, cycle, cache, |_| {})
        .with_context(|| gains_label(&g))?;
    Ok(Row {
        kp: g.kp_per_s,
        kd: g.kd,
        kv: g.kv_nm_per_rad_s,
        sample_period_s: g.sample_period_s,
        summary,
    })
}

fn gains_label(g: &Gains) -> String {
    format!(
        "the run with kp {}, kd {}, kv {}, ΔT {} s",
        g.kp_per_s, g.kd, g.kv_nm_per_rad_s, g.sample_period_s
    )
}

/// A bar on stderr when it is a terminal; nothing otherwise (a pipe, a log file, a test).
fn progress_bar(runs: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(runs), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("sweep {bar:40} {pos}/{len} runs, {elapsed} (eta {eta})")
    {
        bar.set_style(style);
    }
    bar
}

fn table(rows: &[Row]) -> String {
    let mut out =
        String::from("      kp      kd       kv   ΔT [ms]  max err [mrad]  peak τ [N·m]  halted");
    for r in rows {
        let m = &r.summary.metrics;
        out.push_str(&format!(
            "\n{:>8} {:>7} {:>8} {:>9} {:>15.3} {:>13.2}  {}",
            r.kp,
            r.kd,
            r.kv,
            r.sample_period_s * 1e3,
            m.worst_joint_error_rad() * 1e3,
            m.worst_torque_nm(),
            r.summary.halted.as_deref().unwrap_or("-")
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn lists_of_values_and_ranges() {
        assert_eq!(
            parse_list("--kp", "50, 100,200").unwrap(),
            [50.0, 100.0, 200.0]
        );
        assert_eq!(parse_list("--kp", "7").unwrap(), [7.0]);
        assert_eq!(
            parse_list("--kp", "0:100:5").unwrap(),
            [0.0, 25.0, 50.0, 75.0, 100.0]
        );
        // Descending, and the stop exact despite rounding.
        assert_eq!(parse_list("--kd", "3:1:3").unwrap(), [3.0, 2.0, 1.0]);
        let v = parse_list("--kd", "0.1:0.7:7").unwrap();
        assert_eq!(v.len(), 7);
        assert_eq!(v[6], 0.7);
        assert_eq!(parse_list("--kp", "5:5:1").unwrap(), [5.0]);
    }

    #[test]
    fn bad_lists_are_typed_errors() {
        let err = |text: &str| parse_list("--kp", text).unwrap_err();
        assert!(matches!(err(""), SweepError::Empty { .. }));
        assert!(matches!(err("50,,100"), SweepError::Empty { .. }));
        assert!(matches!(err("50,"), SweepError::Empty { .. }));
        assert_eq!(
            err("50,abc"),
            SweepError::NotANumber {
                flag: "--kp",
                item: "abc".into()
            }
        );
        assert!(matches!(err("1:2"), SweepError::BadRange { .. }));
        assert!(matches!(err("1:2:3:4"), SweepError::BadRange { .. }));
        assert!(matches!(err("1:x:3"), SweepError::NotANumber { .. }));
        for count in ["0", "-1", "2.5", "x", "10001", "99999999999999999999999"] {
            assert!(
                matches!(err(&format!("1:2:{count}")), SweepError::BadCount { .. }),
                "{count}"
            );
        }
        assert!(matches!(err("1:2:1"), SweepError::OneValueRange { .. }));
        let many = vec!["1"; 10_001].join(",");
        assert!(matches!(err(&many), SweepError::TooManyValues { .. }));
        assert_eq!(
            err("1:2:0").to_string(),
            "--kp: the count in \"1:2:0\" must be a whole number from 1 to 10000"
        );
    }

    #[test]
    fn the_run_count_is_bounded() {
        let a = vec![1.0; 100];
        let b = vec![1.0; 101];
        let one = [1.0];
        assert_eq!(
            check_run_count(&[("--kp", &a), ("--kd", &a), ("--kv", &one)]),
            Ok(10_000)
        );
        let e = check_run_count(&[("--kp", &a), ("--kd", &b), ("--kv", &one)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "the sweep asks for 10100 runs (100 --kp × 101 --kd × 1 --kv); at most 10000 are allowed"
        );
        // The largest lists multiply without overflow.
        let big = vec![1.0; 10_000];
        let lists = [("--kp", &big[..]); 4];
        assert!(matches!(
            check_run_count(&lists),
            Err(SweepError::TooManyRuns {
                runs: 10_000_000_000_000_000,
                ..
            })
        ));
    }

    #[test]
    fn gains_out_of_range_or_nan_name_the_value() {
        let e = check_gains("--kp", &[100.0, 20_000.0], |g, v| g.kp_per_s = v).unwrap_err();
        assert!(matches!(e, SweepError::Gain { value, .. } if value == 20_000.0));
        let text = format!("{:#}", anyhow::Error::from(e));
        assert!(
            text.starts_with("--kp value 20000.0 is refused: gains.kp_per_s"),
            "{text}"
        );
        let nan = parse_list("--kd", "1,nan").unwrap();
        let e = check_gains("--kd", &nan, |g, v| g.kd = v).unwrap_err();
        assert!(format!("{:#}", anyhow::Error::from(e)).contains("--kd value NaN"));
    }
}
