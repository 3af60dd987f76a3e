//! The "Gain map" window: pick two gains and their spans, compute the map in the background,
//! read max motor error and peak torque as two heat maps (unstable cells marked, the paper's
//! and the current gains ringed), click a cell to run its gains.

use egui::{Align2, Color32, Pos2, Rect, Sense, Stroke};
use h4_core::Gains;

use crate::command::Command;
use crate::gain_map::{CellResult, GainAxis, GainMap, MapSpec, GRID_SIZES};
use crate::help::Control;

/// What the window shows and edits.
#[derive(Debug)]
pub struct GainMapView<'a> {
    pub map: Option<&'a GainMap>,
    /// The spec being edited (the next map's).
    pub spec: &'a mut MapSpec,
    /// The gains set now (ringed on the map).
    pub current: Gains,
}

/// Colours of the cells that have no value.
const UNSTABLE: Color32 = Color32::from_rgb(120, 30, 40);
const REFUSED: Color32 = Color32::from_gray(70);
const PENDING: Color32 = Color32::from_gray(35);

/// The window, while `open`.
pub fn gain_map_ui(
    ctx: &egui::Context,
    bounds: egui::Rect,
    view: &mut GainMapView<'_>,
    open: &mut bool,
    out: &mut Vec<Command>,
) {
    egui::Window::new("Gain map")
        .open(open)
        .collapsible(false)
        .resizable(true)
        .default_width(760.0)
        .default_pos(bounds.left_top() + egui::vec2(8.0, 8.0))
        .constrain_to(bounds)
        .show(ctx, |ui| {
            spec_ui(ui, view.spec, view.map, out);
            let Some(map) = view.map else {
                ui.weak("Each cell runs one Adept cycle of the current scenario with its two gains. Start to compute the map.");
                return;
            };
            ui.columns(2, |cols| {
                let quantities = [
                    ("max |e| (mrad)", Quantity::MaxError),
                    ("peak torque (N·m)", Quantity::PeakTorque),
                ];
                for (col, (title, quantity)) in cols.iter_mut().zip(quantities) {
                    heat_map_ui(col, map, title, quantity, view.current, out);
                }
            });
            legend_ui(ui);
        });
}

/// Gains, spans, grid size, Start and Cancel, progress.
fn spec_ui(ui: &mut egui::Ui, spec: &mut MapSpec, map: Option<&GainMap>, out: &mut Vec<Command>) {
    let axis_row = |ui: &mut egui::Ui, name: &str, axis: &mut GainAxis, span: &mut (f64, f64)| {
        ui.horizontal(|ui| {
            ui.label(name);
            let before = *axis;
            egui::ComboBox::from_id_salt(("gain_axis", name))
                .selected_text(axis.label())
                .show_ui(ui, |ui| {
                    for a in GainAxis::ALL {
                        ui.selectable_value(axis, a, a.label());
                    }
                });
            if *axis != before {
                *span = axis.default_span();
            }
            let range = axis.range();
            ui.label("from");
            ui.add(
                egui::DragValue::new(&mut span.0)
                    .range(range.clone())
                    .speed(0.1),
            );
            ui.label("to");
            ui.add(egui::DragValue::new(&mut span.1).range(range).speed(0.1));
        });
    };
    axis_row(ui, "across", &mut spec.x, &mut spec.x_span);
    axis_row(ui, "up", &mut spec.y, &mut spec.y_span);
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("cells per side")
            .selected_text(spec.size.to_string())
            .show_ui(ui, |ui| {
                for n in GRID_SIZES {
                    ui.selectable_value(&mut spec.size, n, n.to_string());
                }
            });
        let running = map.is_some_and(|m| !m.is_complete());
        if running {
            if ui.button("Cancel").clicked() {
                out.push(Command::CancelGainMap);
            }
        } else if ui
            .button("Start")
            .on_hover_text(Control::GainMap.tooltip())
            .clicked()
        {
            out.push(Command::StartGainMap);
        }
        if let Some(m) = map {
            let (done, total) = m.progress();
            let state = if m.was_cancelled() {
                "cancelled"
            } else if running {
                "computing"
            } else {
                "done"
            };
            let took = m
                .elapsed_s
                .map_or_else(String::new, |s| format!(" in {s:.1} s"));
            ui.add(
                egui::ProgressBar::new(done as f32 / total.max(1) as f32)
                    .desired_width(330.0)
                    .text(format!(
                        "{done} / {total} cells, {state}{took} ({:.1} s computing)",
                        m.busy_s
                    )),
            )
            .on_hover_text("Wall time from Start, and the time the app spent computing cells within its frames (40 % of the time between frames, 8 to 50 ms a frame)");
        }
    });
    *spec = spec.sanitized();
}

#[derive(Clone, Copy, Debug)]
enum Quantity {
    MaxError,
    PeakTorque,
}

impl Quantity {
    fn of(self, cell: &CellResult) -> Option<f64> {
        match (self, cell) {
            (Self::MaxError, CellResult::Done { max_error_mrad, .. }) => Some(*max_error_mrad),
            (Self::PeakTorque, CellResult::Done { peak_torque_nm, .. }) => Some(*peak_torque_nm),
            _ => None,
        }
    }
}

/// The smallest and largest finite, positive values of `quantity` over the map's stable cells.
fn value_range(map: &GainMap, quantity: Quantity) -> Option<(f64, f64)> {
    let n = map.spec.size;
    let values = (0..n * n)
        .filter_map(|k| map.cell(k % n, k / n))
        .filter(|c| !c.is_unstable())
        .filter_map(|c| quantity.of(c))
        .filter(|v| v.is_finite() && *v > 0.0);
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Dark blue → teal → green → yellow for t in [0, 1].
fn ramp(t: f64) -> Color32 {
    const STOPS: [[f32; 3]; 4] = [
        [30.0, 40.0, 110.0],
        [30.0, 150.0, 160.0],
        [110.0, 200.0, 90.0],
        [250.0, 220.0, 60.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } as f32
        * 3.0;
    let k = (t.floor() as usize).min(2);
    let f = t - k as f32;
    let c: [f32; 3] = core::array::from_fn(|i| STOPS[k][i] + (STOPS[k + 1][i] - STOPS[k][i]) * f);
    Color32::from_rgb(c[0] as u8, c[1] as u8, c[2] as u8)
}

/// Position of a value on a log scale over `range`, in [0, 1].
fn log_position(v: f64, (lo, hi): (f64, f64)) -> f64 {
    if hi > lo {
        (v / lo).ln() / (hi / lo).ln()
    } else {
        0.5
    }
}

/// One heat map: title, the cells, axis labels and the colour scale.
fn heat_map_ui(
    ui: &mut egui::Ui,
    map: &GainMap,
    title: &str,
    quantity: Quantity,
    current: Gains,
    out: &mut Vec<Command>,
) {
    let spec = map.spec;
    let n = spec.size;
    ui.strong(title);
    let side = (ui.available_width() - 40.0).clamp(120.0, 420.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(side + 40.0, side + 30.0), Sense::hover());
    let grid = Rect::from_min_size(rect.min + egui::vec2(40.0, 0.0), egui::vec2(side, side));
    let cell = side / n as f32;
    let range = value_range(map, quantity);
    let painter = ui.painter_at(rect);
    for j in 0..n {
        for i in 0..n {
            let min = Pos2::new(
                grid.min.x + i as f32 * cell,
                grid.max.y - (j + 1) as f32 * cell,
            );
            let r = Rect::from_min_size(min, egui::vec2(cell, cell));
            let result = map.cell(i, j);
            let colour = match (result, range) {
                (Some(c), _) if c.is_unstable() => UNSTABLE,
                (Some(CellResult::Refused(_)), _) => REFUSED,
                (Some(c), Some(range)) => quantity
                    .of(c)
                    .map_or(REFUSED, |v| ramp(log_position(v, range))),
                _ => PENDING,
            };
            painter.rect_filled(r.shrink(0.5), 0.0, colour);
            if matches!(result, Some(CellResult::Halted(_))) {
                painter.line_segment(
                    [r.left_top(), r.right_bottom()],
                    Stroke::new(1.0, Color32::from_gray(200)),
                );
            }
            cell_response(ui, map, (i, j), r, quantity, title, out);
        }
    }
    if current == Gains::PAPER {
        mark(
            &painter,
            grid,
            &spec,
            current,
            Color32::WHITE,
            "paper = now",
        );
    } else {
        mark(&painter, grid, &spec, Gains::PAPER, Color32::WHITE, "paper");
        let gold = Color32::from_rgb(255, 200, 60);
        mark(&painter, grid, &spec, current, gold, "now");
    }
    axes_labels(&painter, grid, &spec);
    if let Some((lo, hi)) = range {
        ui.label(
            egui::RichText::new(format!(
                "colour, {title}: {} (dark) to {} (light), log scale{}; unstable cells left out",
                scale_end(lo),
                scale_end(hi),
                narrow_spread(lo, hi).unwrap_or_default()
            ))
            .small(),
        );
    }
}

/// A colour scale stretched over a narrow range makes small differences look large: say how
/// small (under 10 % from end to end).
fn narrow_spread(lo: f64, hi: f64) -> Option<String> {
    let spread = (hi - lo) / lo.abs();
    (spread.is_finite() && spread < 0.1)
        .then(|| format!(" (ends only {:.1} % apart)", 100.0 * spread))
}

/// The cell's hover text and click (which loads its gains); named for screen readers.
fn cell_response(
    ui: &mut egui::Ui,
    map: &GainMap,
    (i, j): (usize, usize),
    r: Rect,
    quantity: Quantity,
    title: &str,
    out: &mut Vec<Command>,
) {
    let spec = map.spec;
    let gains = spec.gains(map.base_gains(), i, j);
    let (x, y) = (spec.x.get(&gains), spec.y.get(&gains));
    let what = match map.cell(i, j) {
        None => "not computed yet".to_owned(),
        Some(CellResult::Halted(why)) => format!("unstable: {why}"),
        Some(
            c @ CellResult::Done {
                saturated_fraction, ..
            },
        ) if c.is_unstable() => format!(
            "unstable: at the torque limit {:.0} % of the cycle ({title} {:.3})",
            saturated_fraction * 100.0,
            quantity.of(c).unwrap_or(f64::NAN)
        ),
        Some(CellResult::Refused(why)) => format!("refused: {why}"),
        Some(c) => quantity
            .of(c)
            .map_or_else(String::new, |v| format!("{title} {v:.3}")),
    };
    let name = format!(
        "{} {}, {} {}",
        spec.x.label(),
        short(x),
        spec.y.label(),
        short(y)
    );
    let id = ui.scope_id().with(("cell", title, i, j));
    let response = ui.interact(r, id, Sense::click());
    let label = format!("{name}: {what}");
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, &label));
    if response
        .on_hover_text(format!("{label}. Click to run these gains."))
        .clicked()
    {
        out.push(Command::LoadGains(gains));
    }
}

/// A ring at `gains` when they lie in the map's spans.
fn mark(
    painter: &egui::Painter,
    grid: Rect,
    spec: &MapSpec,
    gains: Gains,
    colour: Color32,
    text: &str,
) {
    let (x, y) = (spec.x.get(&gains), spec.y.get(&gains));
    let n = spec.size as f64;
    let position = |v: f64, (a, b): (f64, f64)| {
        // Cell centres sit at the span's values; the grid's edge half a cell beyond.
        let step = (b - a) / (n - 1.0).max(1.0);
        ((v - a) / step + 0.5) / n
    };
    let (px, py) = (position(x, spec.x_span), position(y, spec.y_span));
    if !(0.0..=1.0).contains(&px) || !(0.0..=1.0).contains(&py) {
        return;
    }
    let at = Pos2::new(
        grid.min.x + grid.width() * px as f32,
        grid.max.y - grid.height() * py as f32,
    );
    // A dark halo under the ring keeps it apart from a cell of its own colour.
    painter.circle_stroke(at, 6.0, Stroke::new(4.5, Color32::from_black_alpha(200)));
    painter.circle_stroke(at, 6.0, Stroke::new(2.0, colour));
    // Beside the ring on the side with room, so an edge cell's label is not cut off.
    let (offset, align) = if at.x < grid.center().x {
        (egui::vec2(8.0, -8.0), Align2::LEFT_BOTTOM)
    } else {
        (egui::vec2(-8.0, -8.0), Align2::RIGHT_BOTTOM)
    };
    let (offset, align) = if at.y - grid.min.y < 20.0 {
        (
            egui::vec2(offset.x, 8.0),
            Align2([align.0[0], egui::Align::Min]),
        )
    } else {
        (offset, align)
    };
    // On a dark plate: a light cell under a white or gold label would hide it.
    let galley = painter.layout_no_wrap(text.to_owned(), egui::FontId::proportional(12.0), colour);
    let rect = align.anchor_size(at + offset, galley.size());
    painter.rect_filled(rect.expand(2.0), 2.0, Color32::from_black_alpha(180));
    painter.galley(rect.min, galley, colour);
}

/// An end of a colour scale with three significant digits (no float noise, and the lower end
/// of a log scale never rounded to "0").
fn scale_end(v: f64) -> String {
    if !v.is_finite() {
        return "—".to_owned();
    }
    let decimals = match v.abs() {
        a if a >= 100.0 => 0,
        a if a >= 10.0 => 1,
        a if a >= 1.0 => 2,
        a if a > 0.0 => (2.0 - a.log10().floor()).clamp(3.0, 9.0) as usize,
        _ => 3,
    };
    format!("{v:.decimals$}")
}

/// A number with at most three decimals, trailing zeros dropped ("10", "0.153", "2.5").
pub fn short(v: f64) -> String {
    let text = format!("{v:.3}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    text.replacen('-', "−", 1)
}

/// The gains' names and the spans' ends along the axes.
fn axes_labels(painter: &egui::Painter, grid: Rect, spec: &MapSpec) {
    let font = egui::FontId::proportional(11.0);
    let grey = Color32::from_gray(200);
    let (x0, x1) = spec.x_span;
    let (y0, y1) = spec.y_span;
    let below = grid.max.y + 2.0;
    let left = grid.min.x - 3.0;
    let labels = [
        (Pos2::new(grid.min.x, below), Align2::LEFT_TOP, short(x0)),
        (Pos2::new(grid.max.x, below), Align2::RIGHT_TOP, short(x1)),
        (
            Pos2::new(grid.center().x, below + 13.0),
            Align2::CENTER_TOP,
            spec.x.label().to_owned(),
        ),
        (Pos2::new(left, grid.max.y), Align2::RIGHT_BOTTOM, short(y0)),
        (Pos2::new(left, grid.min.y), Align2::RIGHT_TOP, short(y1)),
        (
            Pos2::new(left, grid.center().y),
            Align2::RIGHT_CENTER,
            spec.y.label().to_owned(),
        ),
    ];
    for (pos, align, text) in labels {
        painter.text(pos, align, text, font.clone(), grey);
    }
}

fn legend_ui(ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        let swatch = |ui: &mut egui::Ui, colour: Color32, text: &str| {
            let (r, _) = ui.allocate_exact_size(egui::vec2(12.0, 12.0), Sense::hover());
            ui.painter().rect_filled(r, 0.0, colour);
            ui.label(egui::RichText::new(text).small());
        };
        swatch(
            ui,
            UNSTABLE,
            "unstable: at the torque limit over a quarter of the cycle, or halted (crossed)",
        );
        swatch(ui, REFUSED, "refused");
        swatch(ui, PENDING, "not computed");
        ui.label(egui::RichText::new("white ring: the paper's gains · yellow ring: the gains set now · click a cell to run its gains").small());
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_colour_scale_end_has_three_significant_digits() {
        assert_eq!(
            [293.66, 14.0, 4.229, 0.153, 0.00153, f64::NAN].map(scale_end),
            ["294", "14.0", "4.23", "0.153", "0.00153", "—"]
        );
    }

    /// The peak torque of a well-damped map spans 4.97–5.00 N·m: the caption says so; a wide
    /// range, an empty one at zero or a non-finite end adds nothing.
    #[test]
    fn a_narrow_colour_scale_says_how_narrow() {
        assert_eq!(
            narrow_spread(4.97, 5.0).as_deref(),
            Some(" (ends only 0.6 % apart)")
        );
        assert_eq!(narrow_spread(0.15, 4.23), None);
        assert_eq!(narrow_spread(0.0, 0.0), None);
        assert_eq!(narrow_spread(1.0, f64::INFINITY), None);
    }

    #[test]
    fn the_colour_ramp_and_log_scale_stay_in_range() {
        assert_eq!(ramp(0.0), Color32::from_rgb(30, 40, 110));
        assert_eq!(ramp(1.0), Color32::from_rgb(250, 220, 60));
        assert_eq!(ramp(f64::NAN), ramp(0.0));
        assert_eq!(ramp(7.0), ramp(1.0));
        assert!((log_position(10.0, (1.0, 100.0)) - 0.5).abs() < 1e-12);
        assert_eq!(log_position(3.0, (3.0, 3.0)), 0.5);
        assert_eq!(
            [short(10.0), short(0.153), short(2.5), short(-0.5)],
            ["10", "0.153", "2.5", "−0.5"]
        );
    }
}
