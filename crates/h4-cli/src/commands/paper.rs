//! `h4 paper`: the paper's four runs (Figs. 9–12), their torques (Fig. 13) and a metrics table.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Context;
use h4_core::{PaperScenario, Params, StepRecord, PAPER_SCENARIOS};

use super::run::{simulate, write_csv, Summary};
use crate::figures::{write_png, Figure, Panel, Series};
use crate::output::print_out;

/// Time series of one run, in plotting units (s, mrad, mm, N·m).
struct Traces {
    t: Vec<f64>,
    err_mrad: [Vec<f64>; 4],
    plate_err_mm: [Vec<f64>; 3],
    x_mm: Vec<f64>,
    z_mm: Vec<f64>,
    x_d_mm: Vec<f64>,
    z_d_mm: Vec<f64>,
    torque: [Vec<f64>; 4],
}

impl Traces {
    fn new(records: &[StepRecord]) -> Self {
        let col = |f: &dyn Fn(&StepRecord) -> f64| records.iter().map(f).collect::<Vec<f64>>();
        Self {
            t: col(&|r| r.t_s),
            err_mrad: std::array::from_fn(|i| col(&|r| r.joint_error()[i] * 1e3)),
            plate_err_mm: std::array::from_fn(|i| col(&|r| r.plate_error()[i] * 1e3)),
            x_mm: col(&|r| r.pose.position.x * 1e3),
            z_mm: col(&|r| r.pose.position.z * 1e3),
            x_d_mm: col(&|r| r.pose_d.position.x * 1e3),
            z_d_mm: col(&|r| r.pose_d.position.z * 1e3),
            torque: std::array::from_fn(|i| col(&|r| r.torque[i])),
        }
    }
}

pub fn paper(params: &Params, out: &Path) -> anyhow::Result<()> {
    if out.exists() && !out.is_dir() {
        anyhow::bail!("--out {} is not a folder", out.display());
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut runs = Vec::new();
    for s in &PAPER_SCENARIOS {
        let (records, summary) = simulate(params.clone(), s.config(), s.cycle_time_s, 1)
            .with_context(|| format!("{} failed", s.label()))?;
        let traces = Traces::new(&records);
        tracking_figure(s, &traces, &out.join(format!("{}.png", s.file_stem)))?;
        write_csv(&out.join(format!("{}.csv", s.file_stem)), &records)?;
        runs.push((s, traces, summary));
    }
    let limit = params.limits.max_torque_nm;
    torque_figure(&runs, limit, &out.join("fig13_torques.png"))?;
    let table = metrics_table(&runs);
    let table_path = out.join("metrics.md");
    std::fs::write(&table_path, &table)
        .with_context(|| format!("cannot write {}", table_path.display()))?;
    print_out(&table)
}

/// "Fig. 10: PD + velocity feed-forward".
fn figure_title(s: &PaperScenario) -> String {
    format!("{}: {}", s.label(), s.title)
}

fn tracking_figure(s: &PaperScenario, tr: &Traces, path: &Path) -> anyhow::Result<()> {
    let title = figure_title(s);
    let series = |label, y| Series { label, x: &tr.t, y };
    let panel = |title, y_label, series| Panel {
        title,
        x_label: "t [s]",
        y_label,
        series,
        ..Panel::default()
    };
    let fig = Figure {
        title: &title,
        columns: 2,
        panels: vec![
            panel(
                "(a) motor angle errors",
                "θd − θ [mrad]",
                vec![series("θ1", &tr.err_mrad[0]), series("θ2", &tr.err_mrad[1])],
            ),
            panel(
                "(b) plate error x",
                "xd − x [mm]",
                vec![series("x", &tr.plate_err_mm[0])],
            ),
            panel(
                "(c) plate error z",
                "zd − z [mm]",
                vec![series("z", &tr.plate_err_mm[2])],
            ),
            Panel {
                title: "(d) plate trajectory, desired and actual",
                x_label: "x [mm]",
                y_label: "z [mm]",
                series: vec![
                    Series {
                        label: "desired",
                        x: &tr.x_d_mm,
                        y: &tr.z_d_mm,
                    },
                    Series {
                        label: "actual",
                        x: &tr.x_mm,
                        y: &tr.z_mm,
                    },
                ],
                ..Panel::default()
            },
        ],
    };
    write_png(&fig, path, 1400, 1000).with_context(|| format!("cannot draw {}", path.display()))
}

fn torque_figure(
    runs: &[(&PaperScenario, Traces, Summary)],
    limit_nm: f64,
    path: &Path,
) -> anyhow::Result<()> {
    let labels = ["τ1", "τ2", "τ3", "τ4"];
    let titles: Vec<String> = runs.iter().map(|(s, _, _)| figure_title(s)).collect();
    let limit_label = format!("motor limit ±{limit_nm} N·m");
    let panels = runs
        .iter()
        .zip(&titles)
        .map(|((_, tr, _), title)| Panel {
            title,
            x_label: "t [s]",
            y_label: "τ [N·m]",
            series: (0..4)
                .map(|i| Series {
                    label: labels[i],
                    x: &tr.t,
                    y: &tr.torque[i],
                })
                .collect(),
            hlines: vec![(limit_nm, limit_label.as_str()), (-limit_nm, "")],
            equal_aspect: false,
        })
        .collect();
    let fig = Figure {
        title: "Fig. 13: motor torques",
        columns: 2,
        panels,
    };
    write_png(&fig, path, 1400, 1000).with_context(|| format!("cannot draw {}", path.display()))
}

fn metrics_table(runs: &[(&PaperScenario, Traces, Summary)]) -> String {
    let mut t = String::from(
        "| scenario | Tc [s] | max joint error [mrad] (θ1..θ4) | rms joint error [mrad] | max plate error x / y / z [mm] | peak torque [N·m] | peak speed [rad/s] | wall [ms] |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (s, _, sum) in runs {
        let m = &sum.metrics;
        let list = |v: [f64; 4], k: f64, d: usize| {
            v.iter()
                .map(|x| format!("{:.d$}", x * k))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let _ = writeln!(
            t,
            "| {} | {} | {} | {} | {:.3} / {:.3} / {:.3} | {} | {:.2} | {:.1} |",
            figure_title(s),
            s.cycle_time_s,
            list(m.max_joint_error_rad, 1e3, 3),
            list(m.rms_joint_error_rad, 1e3, 3),
            m.max_plate_error_m[0] * 1e3,
            m.max_plate_error_m[1] * 1e3,
            m.max_plate_error_m[2] * 1e3,
            list(m.peak_torque_nm, 1.0, 2),
            m.peak_speed_rad_s,
            sum.wall_s * 1e3,
        );
    }
    t
}
