//! Live charts: motor angle errors, plate errors, motor torques against the limit and motor
//! speeds against the rated speed. They scroll while playing; pause to pan and zoom.

use egui::Color32;
use egui_plot::{GridInput, GridMark, HLine, Line, Plot, PlotPoints};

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
    // Four charts side by side always fit the panel (a minimum width would push the fourth
    // under the next panel on a 1024 px screen).
    let width = ((ui.available_width() - 3.0 * ui.spacing().item_spacing.x) / 4.0).max(40.0);
    // Measured before the row: inside a horizontal layout the available height is one row.
    // Two small text rows (title, legend) sit above each chart; the charts take the rest.
    let row = ui
        .text_style_height(&egui::TextStyle::Small)
        .max(ui.spacing().interact_size.y * 0.7)
        + ui.spacing().item_spacing.y;
    let height = (ui.available_height() - 2.0 * row - 2.0).max(80.0);
    ui.horizontal_top(|ui| {
        for chart in charts {
            ui.vertical(|ui| {
                ui.set_width(width);
                // One line each (truncated, full text on hover): a wrapped title would make the
                // contents taller than the height computed above, and the panel would grow.
                ui.add(
                    egui::Label::new(
                        egui::RichText::new(format!("{} ({})", chart.title, chart.unit)).small(),
                    )
                    .truncate(),
                );
                let hidden_id = ui.make_persistent_id((chart.id, "hidden"));
                let mut hidden: [bool; 4] = ui.data(|d| d.get_temp(hidden_id)).unwrap_or_default();
                legend_ui(ui, &chart, &mut hidden);
                ui.data_mut(|d| d.insert_temp(hidden_id, hidden));
                chart_ui(
                    ui,
                    &chart,
                    &hidden,
                    from,
                    to,
                    view.follow,
                    egui::vec2(width, height),
                );
            });
        }
    });
}

/// The series names in their colours, above the chart (a legend inside it would hide the newest
/// samples at the right edge). Clicking a name hides or shows its series.
fn legend_ui(ui: &mut egui::Ui, c: &Chart<'_>, hidden: &mut [bool; 4]) {
    ui.horizontal(|ui| {
        ui.set_max_width(ui.available_width());
        ui.spacing_mut().item_spacing.x = 10.0;
        for ((name, color), off) in c.names.iter().zip(c.colors).zip(hidden.iter_mut()) {
            let color = if *off {
                color.gamma_multiply(0.3)
            } else {
                *color
            };
            let mut text = egui::RichText::new(format!("— {name}"))
                .small()
                .color(color);
            if *off {
                text = text.strikethrough();
            }
            let response = ui
                .add(egui::Label::new(text).sense(egui::Sense::click()))
                .on_hover_text(if *off {
                    "Show this series"
                } else {
                    "Hide this series"
                });
            if response.clicked() {
                *off = !*off;
            }
        }
    });
}

fn chart_ui(
    ui: &mut egui::Ui,
    c: &Chart<'_>,
    hidden: &[bool; 4],
    from: f64,
    to: f64,
    follow: bool,
    size: egui::Vec2,
) {
    // While following, one column per physical pixel of the chart's width; paused, every point
    // (the user may zoom in, and a paused chart is not redrawn every frame).
    let columns = (size.x * ui.ctx().pixels_per_point()).ceil().max(1.0) as usize;
    let points = |series| chart_points(series, follow, from, to, columns);
    Plot::new(c.id)
        .width(size.x)
        .height(size.y)
        .allow_scroll(false)
        .y_grid_spacer(nice_spacer)
        .x_axis_label("t (s)")
        .show(ui, |plot_ui| {
            if follow {
                plot_ui.set_plot_bounds_x(from..=to);
                plot_ui.set_auto_bounds(egui::Vec2b::new(false, true));
            }
            if let Some(prev) = c.previous {
                for ((series, color), _) in prev
                    .iter()
                    .zip(c.colors)
                    .zip(hidden)
                    .filter(|(_, off)| !**off)
                {
                    plot_ui.line(
                        Line::new("", points(series))
                            .color(color.gamma_multiply(0.35))
                            .width(1.0)
                            .allow_hover(false),
                    );
                }
            }
            for (((series, color), name), _) in c
                .current
                .iter()
                .zip(c.colors)
                .zip(c.names)
                .zip(hidden)
                .filter(|(_, off)| !**off)
            {
                plot_ui.line(Line::new(*name, points(series)).color(*color).width(1.5));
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

fn chart_points(
    series: &Series,
    follow: bool,
    from: f64,
    to: f64,
    columns: usize,
) -> PlotPoints<'_> {
    if follow {
        PlotPoints::Owned(series.decimated(from, to, columns))
    } else {
        PlotPoints::Borrowed(series.since(from))
    }
}

/// Grid lines at 1-2-5 steps with about four to six labelled values over the visible range.
///
/// egui_plot's default spacer steps in powers of ten, so a short chart showing ±0.6 mrad labels
/// only "0" (the 0.1 lines are too close to label).
#[allow(clippy::needless_pass_by_value)] // the signature egui_plot asks for
fn nice_spacer(input: GridInput) -> Vec<GridMark> {
    let (min, max) = input.bounds;
    let span = max - min;
    if !(span.is_finite() && span > 0.0) {
        return Vec::new();
    }
    let target = span / 4.0;
    let magnitude = 10_f64.powf(target.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * magnitude)
        .min_by(|a, b| (a / target).ln().abs().total_cmp(&(b / target).ln().abs()))
        .unwrap_or(magnitude);
    let minor = step / 5.0;
    let first = (min / minor).ceil() as i64;
    let last = (max / minor).floor() as i64;
    (first..=last)
        .map(|k| {
            let value = k as f64 * minor;
            let major = k % 5 == 0;
            GridMark {
                value,
                step_size: if major { step } else { minor },
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_spacer_labels_a_small_range() {
        let marks = nice_spacer(GridInput {
            bounds: (-0.6, 0.6),
            base_step_size: 0.01,
        });
        let major: Vec<f64> = marks
            .iter()
            .filter(|m| (m.step_size - 0.2).abs() < 1e-12)
            .map(|m| m.value)
            .collect();
        assert_eq!(major.len(), 7, "{major:?}");
        assert!(nice_spacer(GridInput {
            bounds: (1.0, 1.0),
            base_step_size: 0.01
        })
        .is_empty());
    }
}
