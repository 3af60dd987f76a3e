//! A map of grid cells coloured by a value in 0..1 (cells without a value grey), with axes,
//! a colour bar and an optional marker, for `h4 workspace`.

use std::path::Path;

use plotters::prelude::*;

use super::{font, rasterise, FigureError, Sizes, INK};

/// Cells over a rectangle, row-major with the second axis outer.
#[derive(Debug, Clone)]
pub struct CellMap<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub columns: usize,
    pub rows: usize,
    /// One per cell: None is drawn grey (not reachable).
    pub values: &'a [Option<f64>],
    /// What the colours mean, under the colour bar.
    pub value_label: &'a str,
}

/// Draws the map at `width_px` × `height_px` and writes it as PNG (and SVG beside it).
pub fn write_map_png(
    map: &CellMap<'_>,
    path: &Path,
    width_px: u32,
    height_px: u32,
) -> Result<(), FigureError> {
    if map.values.len() != map.columns * map.rows {
        return Err(FigureError::Draw(format!(
            "{} values for {}×{} cells",
            map.values.len(),
            map.columns,
            map.rows
        )));
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width_px, height_px)).into_drawing_area();
        let drawn = draw_map(&root, map).and_then(|()| root.present());
        drawn.map_err(|e| FigureError::Draw(e.to_string()))?;
    }
    let png = rasterise(&svg)?
        .encode_png()
        .map_err(|e| FigureError::Rasterise(e.to_string()))?;
    std::fs::write(path, png).map_err(|source| FigureError::Io {
        path: path.to_owned(),
        source,
    })
}

/// Blue (0) through green to yellow (1): a perceptually ordered ramp.
fn ramp(value: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 4] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.33, [49.0, 104.0, 142.0]),
        (0.66, [53.0, 183.0, 121.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let v = value.clamp(0.0, 1.0);
    let k = STOPS.iter().position(|(s, _)| *s >= v).unwrap_or(3).max(1);
    let ((s0, c0), (s1, c1)) = (STOPS[k - 1], STOPS[k]);
    let t = (v - s0) / (s1 - s0);
    let mix = |i: usize| (c0[i] + t * (c1[i] - c0[i])).round() as u8;
    RGBColor(mix(0), mix(1), mix(2))
}

/// One decimal, and no "−0.0" for a tick a rounding error below zero.
fn tick(value: f64) -> String {
    let v = if value.abs() < 1e-9 { 0.0 } else { value };
    format!("{v:.1}")
}

const UNREACHABLE: RGBColor = RGBColor(200, 200, 200);

type MapResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    map: &CellMap<'_>,
) -> MapResult<DB> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let sizes = Sizes::for_cell(w, h);
    let (plot_area, bar_area) = root.split_horizontally(w * 84 / 100);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(map.title, font(sizes.title))
        .margin(sizes.pad)
        .x_label_area_size(sizes.text * 3)
        .y_label_area_size(sizes.text * 4)
        .build_cartesian_2d(map.x_range.0..map.x_range.1, map.y_range.0..map.y_range.1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(map.x_label)
        .y_desc(map.y_label)
        .label_style(font(sizes.tick))
        .axis_desc_style(font(sizes.text))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .draw()?;
    let dx = (map.x_range.1 - map.x_range.0) / map.columns as f64;
    let dy = (map.y_range.1 - map.y_range.0) / map.rows as f64;
    chart.draw_series(map.values.iter().enumerate().map(|(i, v)| {
        let (c, r) = ((i % map.columns) as f64, (i / map.columns) as f64);
        let x0 = map.x_range.0 + c * dx;
        let y0 = map.y_range.0 + r * dy;
        let colour = v.map_or(UNREACHABLE, ramp);
        Rectangle::new([(x0, y0), (x0 + dx, y0 + dy)], colour.filled())
    }))?;
    draw_colour_bar(&bar_area, map.value_label, sizes)
}

fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    label: &str,
    sizes: Sizes,
) -> MapResult<DB> {
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let (left, right) = (w / 10, w * 3 / 10);
    let (top, bottom) = (h / 6, h * 5 / 6);
    let steps = 50;
    for k in 0..steps {
        let y1 = bottom - (bottom - top) * k / steps;
        let y0 = bottom - (bottom - top) * (k + 1) / steps;
        let colour = ramp((f64::from(k) + 0.5) / f64::from(steps));
        area.draw(&Rectangle::new([(left, y0), (right, y1)], colour.filled()))?;
    }
    area.draw(&Rectangle::new(
        [(left, top), (right, bottom)],
        INK.stroke_width(1),
    ))?;
    for (value, text) in [(0.0, "0"), (0.5, "0.5"), (1.0, "1")] {
        let y = bottom - ((bottom - top) as f64 * value) as i32;
        area.draw_text(
            text,
            &font(sizes.tick),
            (right + sizes.pad as i32, y - sizes.tick as i32 / 2),
        )?;
    }
    area.draw_text(
        label,
        &font(sizes.tick),
        (left, top - 2 * sizes.tick as i32),
    )?;
    let unreachable_y = bottom + sizes.tick as i32;
    area.draw(&Rectangle::new(
        [
            (left, unreachable_y),
            (right, unreachable_y + sizes.tick as i32),
        ],
        UNREACHABLE.filled(),
    ))?;
    area.draw_text(
        "no",
        &font(sizes.tick),
        (right + sizes.pad as i32, unreachable_y),
    )?;
    Ok(())
}
