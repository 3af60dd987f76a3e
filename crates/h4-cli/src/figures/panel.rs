//! One panel: fitting its axes to the data and the pixels, then drawing frame, grid, ticks,
//! reference lines, series and legend.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use super::axis::{self, Interval};
use super::coord::TickedAxis;
use super::{font, legend, split_title, DrawResult, Panel, Series, Sizes};
use super::{GRID, INK, PALETTE, REFERENCE_LINE};

/// Both axes of a panel in axis units (data × 10^-exponent), with their ticks.
#[derive(Debug, Clone)]
pub(super) struct Axes {
    pub x: Interval,
    pub y: Interval,
    pub x_exponent: i32,
    pub y_exponent: i32,
    pub x_ticks: axis::Ticks,
    pub y_ticks: axis::Ticks,
}

fn finite_points<'p>(panel: &'p Panel<'_>) -> impl Iterator<Item = (f64, f64)> + 'p {
    panel.series.iter().flat_map(|s| {
        s.x.iter()
            .zip(s.y)
            .map(|(x, y)| (*x, *y))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    })
}

/// x is time-like, and drawn edge to edge, when it strictly increases along every series (a
/// recorded signal) and the panel is not a path drawn to scale.
fn is_time_axis(panel: &Panel<'_>) -> bool {
    !panel.equal_aspect
        && panel.series.iter().all(|s| {
            let mut finite = s.x.iter().filter(|x| x.is_finite());
            let mut previous = finite.next();
            finite.all(|x| {
                let increasing = previous.is_some_and(|p| x > p);
                previous = Some(x);
                increasing
            })
        })
}

/// Data extents (finite points and reference lines) and the powers of ten the axes are
/// labelled in.
#[derive(Debug, Clone, Copy)]
struct Extents {
    x: Option<(f64, f64)>,
    y: Option<(f64, f64)>,
    x_exponent: i32,
    y_exponent: i32,
}

impl Extents {
    fn of(panel: &Panel<'_>) -> Extents {
        let x = axis::finite_extent(finite_points(panel).map(|(x, _)| x));
        let hline_ys = panel.hlines.iter().map(|(y, _)| *y);
        let y = axis::finite_extent(finite_points(panel).map(|(_, y)| y).chain(hline_ys));
        let (x_exponent, y_exponent) = if panel.equal_aspect {
            // One scale for both, or equal lengths would not mean equal units.
            let both = [x, y].into_iter().flatten();
            let union = axis::finite_extent(both.flat_map(|(lo, hi)| [lo, hi]));
            let e = axis::exponent_for(union);
            (e, e)
        } else {
            (axis::exponent_for(x), axis::exponent_for(y))
        };
        Extents {
            x,
            y,
            x_exponent,
            y_exponent,
        }
    }
}

impl Axes {
    /// Ranges and ticks for a plotting area of `plot_w` × `plot_h` pixels.
    fn fit(panel: &Panel<'_>, plot_w: u32, plot_h: u32, sizes: Sizes) -> Axes {
        let Extents {
            x: x_extent,
            y: y_extent,
            x_exponent,
            y_exponent,
        } = Extents::of(panel);
        let (sx, sy) = (axis::scale_for(x_exponent), axis::scale_for(y_exponent));
        let scaled = |e: Option<(f64, f64)>, s: f64| e.map(|(lo, hi)| (lo * s, hi * s));
        // Time axes run edge to edge; value axes (and both axes of a path) get a margin.
        let x_pad = if is_time_axis(panel) {
            0.0
        } else {
            axis::VALUE_PAD
        };
        let mut x = Interval::around(scaled(x_extent, sx), x_pad, Interval { lo: 0.0, hi: 1.0 });
        let mut y = Interval::around(
            scaled(y_extent, sy),
            axis::VALUE_PAD,
            Interval { lo: -1.0, hi: 1.0 },
        );
        if panel.equal_aspect {
            let (w, h) = (f64::from(plot_w.max(1)), f64::from(plot_h.max(1)));
            let per_px = (x.span() / w).max(y.span() / h);
            x = x.widened_to(per_px * w);
            y = y.widened_to(per_px * h);
        }
        let tick = f64::from(sizes.tick_px.max(1));
        let x_target = (f64::from(plot_w) / (tick * 6.0)).clamp(3.0, 10.0) as usize;
        let y_target = (f64::from(plot_h) / (tick * 3.5)).clamp(3.0, 8.0) as usize;
        Axes {
            x_ticks: axis::ticks(x, x_target),
            y_ticks: axis::ticks(y, y_target),
            x,
            y,
            x_exponent,
            y_exponent,
        }
    }
}

/// Widths in pixels of the widest y tick label and of the last x tick label.
fn tick_label_widths<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    axes: &Axes,
    sizes: Sizes,
) -> DrawResult<(u32, u32), DB> {
    let style = font(sizes.tick_px);
    let width = |v: f64, decimals| {
        let label = axis::format_tick(v, decimals);
        area.estimate_text_size(&label, &style).map(|(w, _)| w)
    };
    let mut widest_y = 0;
    for v in &axes.y_ticks.values {
        widest_y = widest_y.max(width(*v, axes.y_ticks.decimals)?);
    }
    let last_x = match axes.x_ticks.values.last() {
        Some(v) => width(*v, axes.x_ticks.decimals)?,
        None => 0,
    };
    Ok((widest_y, last_x))
}

/// The finite stretches of a series in axis units; a lone point is a stretch of one.
fn finite_runs(series: &Series<'_>, sx: f64, sy: f64) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![Vec::new()];
    for (x, y) in series.x.iter().zip(series.y) {
        let point = (x * sx, y * sy);
        if point.0.is_finite() && point.1.is_finite() {
            if let Some(run) = runs.last_mut() {
                run.push(point);
            }
        } else if runs.last().is_some_and(|run| !run.is_empty()) {
            runs.push(Vec::new());
        }
    }
    if runs.len() > 1 && runs.last().is_some_and(Vec::is_empty) {
        runs.pop();
    }
    runs
}

/// Draw one panel, title to legend, into `cell`.
pub(super) fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel<'_>,
) -> DrawResult<(), DB> {
    let (cell_w, cell_h) = cell.dim_in_pixel();
    let sizes = Sizes::for_cell(cell_w, cell_h);
    let pad = sizes.pad_px;
    let area = split_title(cell, panel.title, sizes.title_px, sizes.title_px * 2)?;
    let (area_w, area_h) = area.dim_in_pixel();

    // Space under and left of the plot for tick labels and axis titles. The y tick labels'
    // width depends on the ticks, which (with equal aspect) depend on the plot's size: settle
    // it in a few rounds.
    let x_label_area = sizes.tick_px + sizes.text_px + 2 * pad;
    let plot_h = area_h.saturating_sub(x_label_area + 2 * pad).max(1);
    let mut y_label_area = 3 * sizes.tick_px + sizes.text_px + 2 * pad;
    let mut right_pad = pad;
    let mut axes = Axes::fit(panel, 1, plot_h, sizes);
    for _ in 0..3 {
        let plot_w = area_w.saturating_sub(y_label_area + pad + right_pad).max(1);
        axes = Axes::fit(panel, plot_w, plot_h, sizes);
        let (widest_y, last_x) = tick_label_widths(&area, &axes, sizes)?;
        y_label_area = widest_y + sizes.text_px + 2 * pad;
        // The last x tick label is centred on the right edge: keep it inside the cell.
        right_pad = pad.max(last_x / 2 + pad / 2);
    }
    let plot_w = area_w.saturating_sub(y_label_area + pad + right_pad).max(1);

    let x_range = TickedAxis {
        lo: axes.x.lo,
        hi: axes.x.hi,
        ticks: axes.x_ticks.values.clone(),
    };
    let y_range = TickedAxis {
        lo: axes.y.lo,
        hi: axes.y.hi,
        ticks: axes.y_ticks.values.clone(),
    };
    let mut chart = ChartBuilder::on(&area)
        .margin(pad)
        .margin_right(right_pad)
        .x_label_area_size(x_label_area)
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(x_range, y_range)?;

    let x_title = axis::titled_with_exponent(panel.x_label, axes.x_exponent);
    let y_title = axis::titled_with_exponent(panel.y_label, axes.y_exponent);
    let x_format = |v: &f64| axis::format_tick(*v, axes.x_ticks.decimals);
    let y_format = |v: &f64| axis::format_tick(*v, axes.y_ticks.decimals);
    chart
        .configure_mesh()
        .x_desc(x_title)
        .y_desc(y_title)
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(font(sizes.tick_px))
        .axis_desc_style(font(sizes.text_px))
        .bold_line_style(GRID.stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(INK.stroke_width(1))
        .set_all_tick_mark_size((sizes.pad_px / 2).max(3))
        .draw()?;

    // Legend markers: three dashes and two gaps (3:1) fill a reference line's marker exactly.
    let marker_gap = (2 * sizes.text_px / 11).max(1) as i32;
    let marker_px = 11 * marker_gap;
    let mut legend_labels = Vec::new();
    let (dash, gap) = (3 * sizes.line_px + 3, 2 * sizes.line_px + 2);
    let reference_style = REFERENCE_LINE.stroke_width(sizes.line_px);
    for (y, _) in &panel.hlines {
        let y = y * axis::scale_for(axes.y_exponent);
        if y.is_finite() {
            let ends = [(axes.x.lo, y), (axes.x.hi, y)];
            chart.draw_series(DashedLineSeries::new(ends, dash, gap, reference_style))?;
        }
    }

    let (sx, sy) = (
        axis::scale_for(axes.x_exponent),
        axis::scale_for(axes.y_exponent),
    );
    for (i, series) in panel.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = color.stroke_width(sizes.line_px);
        for (j, run) in finite_runs(series, sx, sy).into_iter().enumerate() {
            let anno = if let [point] = run[..] {
                let dot = Circle::new(point, sizes.line_px + 1, color.filled());
                chart.draw_series(std::iter::once(dot))?
            } else {
                chart.draw_series(LineSeries::new(run, style))?
            };
            if j == 0 && !series.label.is_empty() {
                legend_labels.push(series.label);
                anno.label(series.label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + marker_px, y)], style)
                });
            }
        }
    }

    // Reference lines are drawn under the data but listed after it, each label once.
    let mut listed: Vec<&str> = Vec::new();
    for (y, label) in &panel.hlines {
        if label.is_empty() || listed.contains(label) || !y.is_finite() {
            continue;
        }
        listed.push(label);
        legend_labels.push(*label);
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(*label)
            .legend(move |(x, y)| {
                let ends = vec![(x, y), (x + marker_px, y)];
                DashedPathElement::new(ends, 3 * marker_gap, marker_gap, reference_style)
            });
    }

    // A full frame, drawn last so lines touching the edge do not hide it.
    let frame = Rectangle::new(
        [(axes.x.lo, axes.y.lo), (axes.x.hi, axes.y.hi)],
        INK.stroke_width(1),
    );
    chart.plotting_area().draw(&frame)?;

    if !legend_labels.is_empty() {
        let label_style = font(sizes.text_px);
        let mut widest = 0;
        for label in &legend_labels {
            widest = widest.max(area.estimate_text_size(label, &label_style)?.0);
        }
        let legend_w = widest + marker_px as u32 + 4 * pad;
        let legend_h = legend_labels.len() as u32 * (sizes.text_px * 3 / 2) + 2 * pad;
        let corner = legend::emptiest_corner(
            panel,
            &axes,
            (
                f64::from(legend_w) / f64::from(plot_w),
                f64::from(legend_h) / f64::from(plot_h),
            ),
        );
        chart
            .configure_series_labels()
            .position(corner)
            .margin(pad)
            .legend_area_size(marker_px as u32 + pad)
            .label_font(label_style)
            .background_style(WHITE)
            .border_style(RGBColor(180, 180, 180))
            .draw()?;
    }
    Ok(())
}
