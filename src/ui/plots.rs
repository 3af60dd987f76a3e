//! Live charts: motor angle errors, plate errors, motor torques against the limit and motor
//! speeds against the rated speed. They scroll while playing; pause to pan and zoom.

use egui::Color32;
use egui_plot::{HLine, Legend, Line, Plot, PlotPoints};

use crate::history::{History, Series};

const MOTOR_COLORS: [Color32; 4] = [
    Color32::from_rgb(240, 110, 90),
    Color32::from_rgb(90, 180, 240),
    Color32::from_rgb(120, 210, 110),
    Color32::from_rgb(230, 190, 70),
];
const AXIS_COLORS: [Color32; 3] = [
    Color32::from_rgb(230, 80, 80),
    Color32::from_rgb(90, 200, 100),
    Color32::from_rgb(90, 140, 240),
];
const LIMIT: Color32 = Color32::from_rgb(200, 70, 70);

/// What to draw and where the window sits.
#[derive(Clone, Copy, Debug)]
pub struct PlotsView<'a> {
    pub history: &'a History,
    pub previous: Option<&'a History>,
    pub window_s: f64,
    pub follow: bool,
    pub max_torque_nm: f64,
    pub rated_speed_rad_s: f64,
}

struct Chart<'a> {
    id: &'static str,
    title: &'static str,
    unit: &'static str,
    current: &'a [Series],
    previous: Option<&'a [Series]>,
    names: &'static [&'static str],
    colors: &'a [Color32],
    /// Symmetric limit drawn dashed (not in the legend).
    limit: Option<f64>,
}

pub fn plots_ui(ui: &mut egui::Ui, view: PlotsView<'_>) {
    let h = view.history;
    let p = view.previous;
    let charts = [
        Chart {
            id: "plot_joint_error",
            title: "Motor angle error θd − θ",
            unit: "mrad",
            current: &h.joint_error_mrad,
            previous: p.map(|p| &p.joint_error_mrad[..]),
            names: &["e1", "e2", "e3", "e4"],
            colors: &MOTOR_COLORS,
            limit: None,
        },
        Chart {
            id: "plot_plate_error",
            title: "Plate error Xd − X",
            unit: "mm",
            current: &h.plate_error_mm,
            previous: p.map(|p| &p.plate_error_mm[..]),
            names: &["x", "y", "z"],
            colors: &AXIS_COLORS,
            limit: None,
        },
        Chart {
            id: "plot_torque",
            title: "Motor torque, dashed ±max",
            unit: "N·m",
            current: &h.torque_nm,
            previous: p.map(|p| &p.torque_nm[..]),
            names: &["τ1", "τ2", "τ3", "τ4"],
            colors: &MOTOR_COLORS,
            limit: Some(view.max_torque_nm),
        },
        Chart {
            id: "plot_speed",
            title: "Motor speed, dashed ±rated",
            unit: "rad/s",
            current: &h.speed_rad_s,
            previous: p.map(|p| &p.speed_rad_s[..]),
            names: &["ω1", "ω2", "ω3", "ω4"],
            colors: &MOTOR_COLORS,
            limit: Some(view.rated_speed_rad_s),
        },
    ];
    let latest = h.latest_t_s().unwrap_or(0.0);
    let from = (latest - view.window_s).max(0.0);
    let to = from + view.window_s;
    let width = ((ui.available_width() - 3.0 * ui.spacing().item_spacing.x) / 4.0).max(120.0);
    // Measured before the row: inside a horizontal layout the available height is one row.
    let height = (ui.available_height() - 22.0).max(110.0);
    ui.horizontal_top(|ui| {
        for chart in charts {
            ui.vertical(|ui| {
                ui.set_width(width);
                ui.label(egui::RichText::new(format!("{} ({})", chart.title, chart.unit)).small());
                chart_ui(ui, &chart, from, to, view.follow, width, height);
            });
        }
    });
}

fn chart_ui(
    ui: &mut egui::Ui,
    c: &Chart<'_>,
    from: f64,
    to: f64,
    follow: bool,
    width: f32,
    height: f32,
) {
    Plot::new(c.id)
        .width(width)
        .height(height)
        .legend(Legend::default())
        .allow_scroll(false)
        .x_axis_label("t (s)")
        .show(ui, |plot_ui| {
            if follow {
                plot_ui.set_plot_bounds_x(from..=to);
                plot_ui.set_auto_bounds(egui::Vec2b::new(false, true));
            }
            if let Some(prev) = c.previous {
                for (series, color) in prev.iter().zip(c.colors) {
                    plot_ui.line(
                        Line::new("", PlotPoints::Borrowed(series.since(from)))
                            .color(color.gamma_multiply(0.35))
                            .width(1.0)
                            .allow_hover(false),
                    );
                }
            }
            for ((series, color), name) in c.current.iter().zip(c.colors).zip(c.names) {
                plot_ui.line(
                    Line::new(*name, PlotPoints::Borrowed(series.since(from)))
                        .color(*color)
                        .width(1.5),
                );
            }
            if let Some(limit) = c.limit.filter(|l| l.is_finite()) {
                for y in [limit, -limit] {
                    plot_ui.add(
                        HLine::new("", y)
                            .color(LIMIT)
                            .style(egui_plot::LineStyle::dashed_dense())
                            .allow_hover(false),
                    );
                }
            }
        });
}
