//! Live charts: motor angle errors, plate errors, motor torques against the limit and motor
//! speeds against the rated speed. They scroll while playing; pause to pan and zoom.

use egui::Color32;
use egui_plot::{GridInput, GridMark, HLine, Line, Plot, PlotPoints};

use crate::help::Control;
use crate::history::{readable_path_scale, History, Series, PATH_MAGNIFIED_ERROR_MAX_MM};
use crate::run_library::{RunSignals, SignalGroup};
use crate::settings::{PlotKind, Settings, PATH_ERROR_SCALES};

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
    /// The plots to draw, in order.
    pub shown: &'a [PlotKind],
    /// Line widths are multiplied by this (thicker when presenting).
    pub line_scale: f32,
    /// The x–z path plot draws the actual path with its error magnified this many times.
    pub path_error_scale: u16,
    /// The replay cursor (s): marked on every chart, which centre their window on it.
    pub cursor_s: Option<f64>,
    /// Runs from the library drawn over the time charts, each in its colour.
    pub overlays: &'a [PlotOverlay<'a>],
}

/// A library run drawn over the time charts: its cycle repeated from t = 0.
#[derive(Clone, Copy, Debug)]
pub struct PlotOverlay<'a> {
    pub signals: &'a RunSignals,
    pub colour: Color32,
}

impl PlotsView<'_> {
    /// The time window shown (s): ending at the newest sample, or centred on the cursor.
    fn window(&self) -> (f64, f64) {
        let latest = self.history.latest_t_s().unwrap_or(0.0);
        let end = match self.cursor_s {
            Some(c) => (c + 0.5 * self.window_s).min(latest),
            None => latest,
        };
        let from = (end - self.window_s).max(0.0);
        (from, from + self.window_s)
    }
}

const CURSOR: Color32 = Color32::from_rgb(235, 235, 240);

/// Colours of the desired and actual path, as in the 3D view.
pub const DESIRED_PATH: Color32 = Color32::from_rgb(230, 200, 70);
pub const ACTUAL_PATH: Color32 = Color32::from_rgb(80, 220, 230);

struct Chart<'a> {
    id: &'static str,
    title: &'a str,
    /// The title where a cell has room for one line only (title and legend share it).
    short_title: &'static str,
    unit: &'static str,
    current: &'a [Series],
    previous: Option<&'a [Series]>,
    names: &'static [&'static str],
    colors: &'a [Color32],
    /// Symmetric limit drawn dashed (not in the legend).
    limit: Option<f64>,
    /// The library runs' signals of this chart, and the runs.
    group: Option<SignalGroup>,
    overlays: &'a [PlotOverlay<'a>],
}

/// The time chart of `kind` (none for the x–z path, which is not over time).
fn time_chart<'a>(kind: PlotKind, view: &PlotsView<'a>) -> Option<Chart<'a>> {
    let h = view.history;
    let p = view.previous;
    Some(match kind {
        PlotKind::JointError => Chart {
            id: "plot_joint_error",
            title: "Motor angle error θd − θ",
            short_title: "θd − θ",
            unit: "mrad",
            current: &h.joint_error_mrad,
            previous: p.map(|p| &p.joint_error_mrad[..]),
            names: &["e1", "e2", "e3", "e4"],
            colors: &MOTOR_COLORS,
            limit: None,
            group: Some(SignalGroup::JointError),
            overlays: view.overlays,
        },
        PlotKind::PlateError => Chart {
            id: "plot_plate_error",
            title: "Plate error Xd − X",
            short_title: "Xd − X",
            unit: "mm",
            current: &h.plate_error_mm,
            previous: p.map(|p| &p.plate_error_mm[..]),
            names: &["x", "y", "z"],
            colors: &AXIS_COLORS,
            limit: None,
            group: Some(SignalGroup::PlateError),
            overlays: view.overlays,
        },
        PlotKind::Torque => Chart {
            id: "plot_torque",
            title: "Motor torque, dashed ±max",
            short_title: "τ",
            unit: "N·m",
            current: &h.torque_nm,
            previous: p.map(|p| &p.torque_nm[..]),
            names: &["τ1", "τ2", "τ3", "τ4"],
            colors: &MOTOR_COLORS,
            limit: Some(view.max_torque_nm),
            group: Some(SignalGroup::Torque),
            overlays: view.overlays,
        },
        PlotKind::Speed => Chart {
            id: "plot_speed",
            title: "Motor speed, dashed ±rated",
            short_title: "ω",
            unit: "rad/s",
            current: &h.speed_rad_s,
            previous: p.map(|p| &p.speed_rad_s[..]),
            names: &["ω1", "ω2", "ω3", "ω4"],
            colors: &MOTOR_COLORS,
            limit: Some(view.rated_speed_rad_s),
            group: Some(SignalGroup::Speed),
            overlays: view.overlays,
        },
        PlotKind::PathXz => return None,
    })
}

/// Draws the shown plots in a grid that fits the area, and `extra` (the metrics) in the cell
/// after them. Returns each plot's rectangle, and the x–z error magnification if the user
/// picked another.
pub fn plots_ui(
    ui: &mut egui::Ui,
    view: PlotsView<'_>,
    extra: Option<impl FnOnce(&mut egui::Ui)>,
) -> (Vec<(PlotKind, egui::Rect)>, Option<u16>) {
    let (from, to) = view.window();
    let spacing = ui.spacing().item_spacing;
    let cells = view.shown.len() + usize::from(extra.is_some());
    let (columns, rows) = crate::layout::plot_grid(cells, ui.available_size());
    let width =
        ((ui.available_width() - (columns - 1) as f32 * spacing.x) / columns as f32).max(40.0);
    // A title and a legend row sit above each chart; the charts take the rest.
    // The legend's clickable names are as tall as any interactive widget.
    let text_row = ui
        .text_style_height(&egui::TextStyle::Small)
        .max(ui.spacing().interact_size.y)
        + spacing.y;
    let cell = (ui.available_height() - (rows - 1) as f32 * spacing.y) / rows as f32;
    // A short cell puts title and legend on one line (a narrow one in their compact forms).
    let header_layout = HeaderLayout {
        one_line: cell < ONE_LINE_BELOW,
        narrow: width < FULL_LEGEND_MIN_WIDTH,
    };
    let one_line = header_layout.one_line;
    // Titles at body size (readable from a distance), the legend small.
    let title_row = ui.text_style_height(&egui::TextStyle::Body) + spacing.y;
    let header = if one_line {
        text_row
    } else {
        title_row + text_row
    };
    // Never taller than the cell: contents taller than the panel would spill over the 3D view.
    let height = (cell - header - 2.0).max(30.0);
    let mut rects = Vec::with_capacity(view.shown.len());
    let mut picked_scale = None;
    let mut extra = extra;
    let mut cells = view.shown.iter().map(Some).chain(core::iter::once(None));
    for _ in 0..rows {
        ui.horizontal_top(|ui| {
            for cell in cells.by_ref().take(columns) {
                fixed_cell(ui, egui::vec2(width, height + header), |ui| {
                    let size = egui::vec2(width, height);
                    let Some(&kind) = cell else {
                        if let Some(extra) = extra.take() {
                            // Scrolls where the cell is shorter than the metrics.
                            egui::ScrollArea::vertical()
                                .id_salt("beside_plots")
                                .show(ui, extra);
                        }
                        return;
                    };
                    let rect = match time_chart(kind, &view) {
                        Some(chart) => {
                            let lines = (view.follow, view.line_scale, view.cursor_s);
                            time_chart_ui(ui, &chart, lines, from..=to, (size, header_layout))
                        }
                        None => {
                            let (rect, scale) =
                                path_chart_ui(ui, &view, (from, to), (size, header_layout));
                            picked_scale = picked_scale.or(scale);
                            rect
                        }
                    };
                    rects.push((kind, rect));
                });
            }
        });
    }
    (rects, picked_scale)
}

/// Lays out `contents` top-down in a cell of exactly `size`, clipped to it: whatever a cell
/// holds, the cells beside it stay where the grid put them.
fn fixed_cell(ui: &mut egui::Ui, size: egui::Vec2, contents: impl FnOnce(&mut egui::Ui)) {
    let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
    let mut cell = ui.new_child(
        egui::UiBuilder::new()
            .max_rect(rect)
            .layout(egui::Layout::top_down(egui::Align::Min)),
    );
    cell.shrink_clip_rect(rect);
    contents(&mut cell);
}

/// How a chart's title and legend are laid out above it.
#[derive(Clone, Copy, Debug)]
struct HeaderLayout {
    /// The short title and the legend on one line (a short cell).
    one_line: bool,
    /// A narrow cell: the short title, and legend names without their "— " line sample.
    narrow: bool,
}

/// Cells narrower than this (points) show the short title and a compact legend.
const FULL_LEGEND_MIN_WIDTH: f32 = 230.0;

/// Cells shorter than this (points) put title and legend on one line. (At 165, 1280×800 put
/// them on one line, its charts grew from 77 to 95 points, and the app's frame took 4.4 ms
/// instead of 3.8 playing at speed 1, one measurement each: BENCHMARKS.md.)
const ONE_LINE_BELOW: f32 = 150.0;

/// Title, legend and chart of one time series plot over `window` (s); `follow` scrolls it
/// with the run, `line_scale` thickens the lines, `cursor` marks an instant. Returns the chart's
/// rectangle.
fn time_chart_ui(
    ui: &mut egui::Ui,
    chart: &Chart<'_>,
    (follow, line_scale, cursor): (bool, f32, Option<f64>),
    window: core::ops::RangeInclusive<f64>,
    (size, header): (egui::Vec2, HeaderLayout),
) -> egui::Rect {
    let (from, to) = (*window.start(), *window.end());
    let title = format!("{} ({})", chart.title, chart.unit);
    let short = format!("{} ({})", chart.short_title, chart.unit);
    let hidden_id = ui.make_persistent_id((chart.id, "hidden"));
    let mut hidden: [bool; 4] = ui.data(|d| d.get_temp(hidden_id)).unwrap_or_default();
    if header.one_line {
        ui.horizontal(|ui| {
            ui.label(egui::RichText::new(short).small().strong())
                .on_hover_text(title);
            legend_ui(ui, chart, &mut hidden, (from, header.narrow));
        });
    } else {
        header_title_ui(ui, header, &title, &short);
        legend_ui(ui, chart, &mut hidden, (from, header.narrow));
    }
    ui.data_mut(|d| d.insert_temp(hidden_id, hidden));
    chart_ui(
        ui,
        chart,
        &hidden,
        (from, to),
        (follow, line_scale, cursor),
        size,
    )
}

/// The four motor torques of a whole run against the limit: a panel of Fig. 13.
pub fn torque_run_ui(
    ui: &mut egui::Ui,
    id: &'static str,
    title: &str,
    history: &History,
    max_torque_nm: f64,
    line_scale: f32,
    size: egui::Vec2,
) {
    let chart = Chart {
        id,
        title,
        short_title: "τ",
        unit: "N·m",
        current: &history.torque_nm,
        previous: None,
        names: &["τ1", "τ2", "τ3", "τ4"],
        colors: &MOTOR_COLORS,
        limit: Some(max_torque_nm),
        group: None,
        overlays: &[],
    };
    let end = history.latest_t_s().unwrap_or(1.0);
    let lines = (false, line_scale, None);
    let header = HeaderLayout {
        one_line: false,
        narrow: size.x < FULL_LEGEND_MIN_WIDTH,
    };
    time_chart_ui(ui, &chart, lines, 0.0..=end, (size, header));
}

/// One line (truncated, full text on hover): a wrapped title would make the contents taller
/// than the height computed for them, and the panel would grow.
fn title_ui(ui: &mut egui::Ui, title: &str) -> egui::Response {
    ui.add(egui::Label::new(egui::RichText::new(title).strong()).truncate())
}

/// A chart's title above its legend: the short one in a narrow cell, the full one on hover.
fn header_title_ui(ui: &mut egui::Ui, header: HeaderLayout, full: &str, short: &str) {
    if header.narrow {
        title_ui(ui, short).on_hover_text(full);
    } else {
        title_ui(ui, full);
    }
}

/// The paper's panel (d): desired and actual plate path in the x–z plane over the window, the
/// actual one's error magnified so a lag of a few tenths of a millimetre shows.
fn path_chart_ui(
    ui: &mut egui::Ui,
    view: &PlotsView<'_>,
    (from, to): (f64, f64),
    (size, header): (egui::Vec2, HeaderLayout),
) -> (egui::Rect, Option<u16>) {
    let one_line = header.one_line;
    let requested = view.path_error_scale;
    let mut picked = requested;
    // The overlaid runs are drawn at the same magnification, so their errors count too.
    let max_error_mm = view
        .overlays
        .iter()
        .map(|o| o.signals.max_path_error_mm())
        .fold(view.history.path.max_error_mm(from, to), f64::max);
    let scale = readable_path_scale(requested, max_error_mm);
    let title = "Plate path in x–z (mm)";
    if !one_line {
        header_title_ui(ui, header, title, "x–z (mm)");
    }
    ui.horizontal(|ui| {
        ui.spacing_mut().item_spacing.x = 6.0;
        if one_line {
            ui.label(egui::RichText::new("x–z (mm)").small().strong())
                .on_hover_text(title);
        }
        let (desired, actual) = if header.narrow {
            ("desired", "actual ×")
        } else {
            ("— desired", "— actual, error ×")
        };
        ui.label(egui::RichText::new(desired).small().color(DESIRED_PATH));
        ui.label(egui::RichText::new(actual).small().color(ACTUAL_PATH))
            .on_hover_text(
                "Drawn at desired − k·(desired − actual): the tracking error magnified k times",
            );
        egui::ComboBox::from_id_salt("path_error_scale")
            .selected_text(egui::RichText::new(requested.to_string()).small())
            .width(44.0)
            .show_ui(ui, |ui| {
                for k in PATH_ERROR_SCALES {
                    ui.selectable_value(&mut picked, k, k.to_string());
                }
            })
            .response
            .on_hover_text(Control::PathErrorScale.tooltip());
        if scale != requested {
            ui.label(
                egui::RichText::new(format!("too large: drawn ×{scale}"))
                    .small()
                    .color(ACTUAL_PATH),
            )
            .on_hover_text(format!(
                "The error is too large to draw ×{requested}: the magnified path would \
                     stray over {PATH_MAGNIFIED_ERROR_MAX_MM:.0} mm from the desired one"
            ));
        }
    });
    let max_points = (size.x * ui.ctx().pixels_per_point()).ceil().max(16.0) as usize * 2;
    let (desired, actual) = view
        .history
        .path
        .between(from, to, f64::from(scale), max_points);
    let marker = view
        .cursor_s
        .and_then(|t| view.history.path.at(t, f64::from(scale)));
    let width = 1.5 * view.line_scale;
    let rect = Plot::new("plot_path_xz")
        .width(size.x)
        .height(size.y)
        .allow_scroll(false)
        .data_aspect(1.0)
        // Short labels ("−100") in a narrow cell: closer than a time axis's, so ±100 shows.
        .custom_x_axes(vec![egui_plot::AxisHints::new_x()
            .label("x (mm)")
            .formatter(tick_label)
            .label_spacing(PATH_X_LABEL_SPACING)])
        .x_grid_spacer(path_spacer_x)
        .y_grid_spacer(nice_spacer)
        .y_axis_formatter(tick_label)
        .y_axis_label("z (mm)")
        .show(ui, |plot_ui| {
            plot_ui.line(
                Line::new("desired", PlotPoints::Owned(desired))
                    .color(DESIRED_PATH)
                    .width(width),
            );
            plot_ui.line(
                Line::new("actual", PlotPoints::Owned(actual))
                    .color(ACTUAL_PATH)
                    .width(width),
            );
            for overlay in view.overlays {
                let path = overlay.signals.path_xz(f64::from(scale));
                plot_ui.line(
                    Line::new(
                        "",
                        PlotPoints::Owned(path.into_iter().map(Into::into).collect()),
                    )
                    .color(overlay.colour)
                    .width(width * 0.7)
                    .allow_hover(false),
                );
            }
            if let Some((d, a)) = marker {
                for (p, colour) in [(d, DESIRED_PATH), (a, ACTUAL_PATH)] {
                    plot_ui.points(
                        egui_plot::Points::new("", vec![[p.x, p.y]])
                            .color(colour)
                            .radius(4.0 * view.line_scale),
                    );
                }
            }
        })
        .response
        .rect;
    (rect, (picked != requested).then_some(picked))
}

/// The library runs overlaid on the plots, in their colours.
pub fn overlay_legend_ui(ui: &mut egui::Ui, titles: &[(String, Color32)]) {
    if titles.is_empty() {
        return;
    }
    ui.label(egui::RichText::new("Overlaid:").small())
        .on_hover_text(
        "Runs from the Runs table, drawn over the time charts (their cycle repeated from t = 0)",
    );
    for (title, colour) in titles {
        ui.label(
            egui::RichText::new(format!("— {title}"))
                .small()
                .color(*colour),
        );
    }
}

/// Which of the plots row's windows were asked for.
#[derive(Clone, Copy, Debug, Default)]
pub struct OptionsClicks {
    pub runs: bool,
    pub gain_map: bool,
}

/// The row above the plots: overlay, time window, which plots (or, presenting, the one plot),
/// the runs table and the gain map.
pub fn plot_options_ui(ui: &mut egui::Ui, s: &mut Settings) -> OptionsClicks {
    let mut clicks = OptionsClicks::default();
    ui.checkbox(&mut s.overlay_previous, "Overlay previous run")
        .on_hover_text(Control::OverlayPrevious.tooltip());
    ui.add(
        egui::Slider::new(&mut s.plot_window_s, 0.2..=20.0)
            .logarithmic(true)
            .text("window (s)"),
    )
    .on_hover_text(Control::PlotWindow.tooltip());
    if s.presentation {
        egui::ComboBox::from_id_salt("presented_plot")
            .selected_text(s.presented_plot.label())
            .show_ui(ui, |ui| {
                for kind in PlotKind::ALL {
                    ui.selectable_value(&mut s.presented_plot, kind, kind.label());
                }
            })
            .response
            .on_hover_text(Control::PresentedPlot.tooltip());
    } else {
        if ui
            .button("Runs…")
            .on_hover_text(Control::Runs.tooltip())
            .clicked()
        {
            clicks.runs = true;
        }
        if ui
            .button("Gain map…")
            .on_hover_text(Control::GainMap.tooltip())
            .clicked()
        {
            clicks.gain_map = true;
        }
        ui.menu_button("Plots…", |ui| {
            for kind in PlotKind::ALL {
                ui.checkbox(&mut s.shown_plots[kind.index()], kind.label());
            }
        })
        .response
        .on_hover_text(Control::PlotSelection.tooltip());
    }
    clicks
}

/// A motion law's normalised profile over one segment, τ ∈ [0, 1]: position s, velocity
/// ds/dτ, acceleration d²s/dτ² (h4-core's `MotionLaw::eval`) and jerk (their difference
/// quotient), each scaled to its own peak so the four share one axis; the peaks are in the
/// legend.
pub fn law_profile_ui(ui: &mut egui::Ui, law: h4_core::MotionLaw) {
    const N: usize = 200;
    let taus = (0..=N).map(|k| k as f64 / N as f64);
    let values: Vec<[f64; 3]> = taus
        .clone()
        .map(|t| {
            let (s, v, a) = law.eval(t);
            [s, v, a]
        })
        .collect();
    let jerk: Vec<f64> = values
        .windows(2)
        .map(|w| (w[1][2] - w[0][2]) * N as f64)
        .collect();
    let series: [(&str, Vec<f64>, Color32); 4] = [
        (
            "position s",
            values.iter().map(|v| v[0]).collect(),
            MOTOR_COLORS[0],
        ),
        (
            "velocity ds/dτ",
            values.iter().map(|v| v[1]).collect(),
            MOTOR_COLORS[1],
        ),
        (
            "acceleration d²s/dτ²",
            values.iter().map(|v| v[2]).collect(),
            MOTOR_COLORS[2],
        ),
        ("jerk d³s/dτ³", jerk, MOTOR_COLORS[3]),
    ];
    let peaks = series
        .each_ref()
        .map(|(_, ys, _)| ys.iter().map(|y| y.abs()).fold(0.0, f64::max));
    ui.horizontal_wrapped(|ui| {
        for ((name, _, colour), p) in series.iter().zip(peaks) {
            ui.label(egui::RichText::new(format!("— {name} (peak {p:.1})")).color(*colour));
        }
    });
    Plot::new("law_profile")
        .height(110.0)
        .allow_scroll(false)
        .allow_drag(false)
        .allow_zoom(false)
        .include_y(-1.0)
        .include_y(1.0)
        .x_axis_label("τ = time / segment duration")
        .y_axis_label("÷ its peak")
        .show(ui, |plot_ui| {
            for ((name, ys, colour), p) in series.iter().zip(peaks) {
                let p = p.max(f64::MIN_POSITIVE);
                let points: PlotPoints<'_> = taus
                    .clone()
                    .zip(ys.iter())
                    .map(|(t, y)| [t, y / p])
                    .collect();
                plot_ui.line(Line::new(*name, points).color(*colour).width(1.5));
            }
        });
}

/// The series names in their colours, above the chart (a legend inside it would hide the newest
/// samples at the right edge). Clicking a name hides or shows its series.
/// A narrow cell's legend gives the names alone, without their "— " line sample.
fn legend_ui(
    ui: &mut egui::Ui,
    c: &Chart<'_>,
    hidden: &mut [bool; 4],
    (from, narrow): (f64, bool),
) {
    ui.horizontal(|ui| {
        ui.set_max_width(ui.available_width());
        ui.spacing_mut().item_spacing.x = 6.0;
        for ((name, color), off) in c.names.iter().zip(c.colors).zip(hidden.iter_mut()) {
            let color = if *off {
                color.gamma_multiply(0.3)
            } else {
                *color
            };
            let sample = if narrow { "" } else { "— " };
            let mut text = egui::RichText::new(format!("{sample}{name}"))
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
        coinciding_ui(ui, c, hidden, from);
    });
}

/// Which shown curves draw as one (the later hides the earlier), e.g. "e1 = e3".
fn coinciding_ui(ui: &mut egui::Ui, c: &Chart<'_>, hidden: &[bool; 4], from: f64) {
    let shown = |i: usize| !hidden.get(i).copied().unwrap_or(false);
    let n = c.current.len().min(c.names.len());
    let pairs: Vec<String> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .filter(|&(i, j)| shown(i) && shown(j))
        .filter(|&(i, j)| c.current[i].coincides_with(&c.current[j], from))
        .map(|(i, j)| format!("{} = {}", c.names[i], c.names[j]))
        .collect();
    if pairs.is_empty() {
        return;
    }
    let pairs = pairs.join(", ");
    let explained = format!("{pairs}: these curves coincide (the cycle moves these legs alike), the later one hides the earlier. Click a name to hide one.");
    let full = egui::WidgetText::from(egui::RichText::new(&pairs).small()).into_galley(
        ui,
        Some(egui::TextWrapMode::Extend),
        f32::INFINITY,
        egui::TextStyle::Small,
    );
    // Where the pairs do not fit beside the names, a sign stands for them.
    let shown = if full.size().x <= ui.available_width() {
        pairs
    } else {
        "(=)".to_owned()
    };
    ui.label(egui::RichText::new(shown).small().weak())
        .on_hover_text(explained);
}

fn chart_ui(
    ui: &mut egui::Ui,
    c: &Chart<'_>,
    hidden: &[bool; 4],
    (from, to): (f64, f64),
    (follow, width, cursor): (bool, f32, Option<f64>),
    size: egui::Vec2,
) -> egui::Rect {
    // While following, one column per physical pixel of the chart's width; paused, every point
    // (the user may zoom in, and a paused chart is not redrawn every frame).
    let columns = (size.x * ui.ctx().pixels_per_point()).ceil().max(1.0) as usize;
    let points = |series| chart_points(series, follow, from, to, columns);
    Plot::new(c.id)
        .width(size.x)
        .height(size.y)
        .allow_scroll(false)
        .y_grid_spacer(nice_spacer)
        .y_axis_formatter(tick_label)
        // The time window even before there is data (not egui_plot's default ±10).
        .include_x(from)
        .include_x(to)
        .x_grid_spacer(nice_spacer_x)
        .x_axis_formatter(tick_label)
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
                            .width(width)
                            .allow_hover(false),
                    );
                }
            }
            if let Some(group) = c.group {
                for overlay in c.overlays {
                    for (index, _) in group.range().zip(hidden).filter(|(_, off)| !**off) {
                        let points = overlay.signals.periodic(index, (from, to), 2 * columns);
                        plot_ui.line(
                            Line::new(
                                "",
                                PlotPoints::Owned(points.into_iter().map(Into::into).collect()),
                            )
                            .color(overlay.colour)
                            .width(width)
                            .allow_hover(false),
                        );
                    }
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
                plot_ui.line(
                    Line::new(*name, points(series))
                        .color(*color)
                        .width(1.5 * width),
                );
            }
            if let Some(t) = cursor {
                plot_ui.add(
                    egui_plot::VLine::new("", t)
                        .color(CURSOR)
                        .width(width)
                        .allow_hover(false),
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
        })
        .response
        .rect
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

/// Grid lines at 1-2-5 steps with about four to six labelled values over the visible range,
/// never closer than egui_plot shows labels: `min_label_steps` of its smallest grid spacing
/// (`base_step_size`, 8 points), so a short chart still labels its lines.
///
/// egui_plot's default spacer steps in powers of ten, so a short chart showing ±0.6 mrad labels
/// only "0" (the 0.1 lines are too close to label).
fn nice_marks(input: &GridInput, min_label_steps: f64) -> Vec<GridMark> {
    let (min, max) = input.bounds;
    let span = max - min;
    if !(span.is_finite() && span > 0.0) {
        return Vec::new();
    }
    let floor = input.base_step_size.abs() * min_label_steps;
    let target = (span / 4.0).max(floor);
    let magnitude = 10_f64.powf(target.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0, 20.0]
        .into_iter()
        .map(|m| m * magnitude)
        .filter(|s| *s >= floor * (1.0 - 1e-9))
        .min_by(|a, b| (a / target).ln().abs().total_cmp(&(b / target).ln().abs()))
        .unwrap_or(10.0 * magnitude);
    let step = with_two_labels(step, floor, (min, max));
    let minor = step / 5.0;
    let first = (min / minor).ceil() as i64;
    let last = (max / minor).floor() as i64;
    if last - first > 10_000 {
        return Vec::new();
    }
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

/// A step that labels only one value in range (a short chart of ±44 mrad: only "0"; of
/// ±0.87 mm, only "0" too) made the largest smaller one from 8, 6, 5, 4, 3, 2.5, 2, 1.5 ·10ⁿ
/// that is still far enough apart and labels two or more ("−40, 0, 40"; "−0.8, 0, 0.8").
fn with_two_labels(step: f64, floor: f64, (min, max): (f64, f64)) -> f64 {
    let labels = |s: f64| (max / s).floor() - (min / s).ceil() + 1.0;
    if labels(step) >= 2.0 {
        return step;
    }
    let magnitude = 10_f64.powf(step.log10().floor());
    [1.0, 0.1]
        .into_iter()
        .flat_map(|scale| [8.0, 6.0, 5.0, 4.0, 3.0, 2.5, 2.0, 1.5].map(|m| m * scale * magnitude))
        .filter(|s| *s < step * (1.0 - 1e-9) && *s >= floor * (1.0 - 1e-9))
        .find(|s| labels(*s) >= 2.0)
        .unwrap_or(step)
}

/// Value axis: labels at least 24 points apart (egui_plot fades them in from 20 to 30), so a
/// ±14 N·m chart 76 points tall still reads −10, 0, 10.
#[allow(clippy::needless_pass_by_value)] // the signature egui_plot asks for
fn nice_spacer(input: GridInput) -> Vec<GridMark> {
    nice_marks(&input, 3.0)
}

/// Time and x axes: labels at least 80 points apart (egui_plot fades them in from 60 to 80).
#[allow(clippy::needless_pass_by_value)] // the signature egui_plot asks for
fn nice_spacer_x(input: GridInput) -> Vec<GridMark> {
    nice_marks(&input, 10.0)
}

/// Where the x–z path's x labels fade in and are at full strength (points apart).
const PATH_X_LABEL_SPACING: core::ops::RangeInclusive<f32> = 40.0..=50.0;

/// The x–z path's x axis: labels at least 50 points apart (see [`PATH_X_LABEL_SPACING`]).
#[allow(clippy::needless_pass_by_value)] // the signature egui_plot asks for
fn path_spacer_x(input: GridInput) -> Vec<GridMark> {
    nice_marks(
        &input,
        f64::from(*PATH_X_LABEL_SPACING.end()) / PLOT_GRID_SPACING_PT,
    )
}

/// egui_plot's smallest grid spacing (points): `GridInput::base_step_size` in data units.
const PLOT_GRID_SPACING_PT: f64 = 8.0;

/// A tick's label with as many decimals as its step needs: a 0.5 step shows "−0.5", where
/// egui_plot's default (decimals from the rounded log of the step) shows "−0" and "−1".
#[allow(clippy::needless_pass_by_value)] // the signature egui_plot asks for
fn tick_label(mark: GridMark, _range: &core::ops::RangeInclusive<f64>) -> String {
    let decimals = if mark.step_size.is_finite() && mark.step_size > 0.0 {
        (-mark.step_size.log10() - 1e-9).ceil().clamp(0.0, 12.0) as usize
    } else {
        0
    };
    let text = format!("{:.decimals$}", mark.value);
    // No "−0.0": a zero has no sign.
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_owned()
    } else {
        text.replacen('-', "−", 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fig. 12's motor-error axis (about ±1.2 mrad) is labelled in halves, not "0, 0, −0, −1".
    #[test]
    fn small_ranges_get_their_decimals() {
        let labels = |bounds| -> Vec<String> {
            let marks = nice_spacer(GridInput {
                bounds,
                base_step_size: 0.01,
            });
            // The labelled (major) marks: those with the largest step.
            let major = marks.iter().map(|m| m.step_size).fold(0.0, f64::max);
            marks
                .into_iter()
                .filter(|m| m.step_size == major)
                .map(|m| tick_label(m, &(bounds.0..=bounds.1)))
                .collect()
        };
        assert_eq!(labels((-1.2, 1.2)), ["−1.0", "−0.5", "0.0", "0.5", "1.0"]);
        assert_eq!(labels((-15.0, 15.0)), ["−10", "0", "10"]);
        assert_eq!(
            tick_label(
                GridMark {
                    value: 0.02,
                    step_size: 0.01
                },
                &(0.0..=1.0)
            ),
            "0.02"
        );
    }

    /// A chart 80 points tall showing ±1.2: labels 0.5 apart would be 17 points apart, too
    /// close for egui_plot to draw; the step grows to 1.
    #[test]
    fn short_charts_keep_labels_far_enough_apart() {
        let marks = nice_spacer(GridInput {
            bounds: (-1.2, 1.2),
            base_step_size: 2.4 / 80.0 * 8.0,
        });
        let major = marks.iter().map(|m| m.step_size).fold(0.0, f64::max);
        assert!((major - 1.0).abs() < 1e-12, "{major}");
        assert!(major / 2.4 * 80.0 >= 24.0);
    }

    #[test]
    fn a_short_chart_labels_more_than_zero() {
        let majors = |bounds: (f64, f64), base_step_size: f64| -> Vec<f64> {
            let marks = nice_spacer(GridInput {
                bounds,
                base_step_size,
            });
            let step = marks.iter().map(|m| m.step_size).fold(0.0, f64::max);
            marks
                .iter()
                .filter(|m| m.step_size == step)
                .map(|m| m.value)
                .collect()
        };
        // ±44 mrad in a chart whose labels must be 31 mrad apart: 50 would label only 0.
        assert_eq!(majors((-44.4, 44.4), 10.33), [-40.0, 0.0, 40.0]);
        // Where 5·10ⁿ labels enough, it stays.
        assert_eq!(majors((-60.0, 60.0), 10.33), [-50.0, 0.0, 50.0]);
        assert_eq!(majors((-4.44, 4.44), 1.033), [-4.0, 0.0, 4.0]);
        // ±0.87 mm in a chart 76 points tall: a 1 mm step labels only 0; 0.8 labels three.
        let got = majors((-0.87, 0.87), 1.74 / 76.0 * 8.0);
        let want = [-0.8, 0.0, 0.8];
        assert_eq!(got.len(), want.len(), "{got:?}");
        assert!(
            got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-12),
            "{got:?}"
        );
    }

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
