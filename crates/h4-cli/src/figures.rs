//! Figures of time series, for `h4 paper`: a grid of panels, each with a frame, numbered ticks,
//! axis titles, a legend, distinct colours and dashed horizontal reference lines.
//!
//! The module takes plain slices and knows nothing of the simulator. plotters' SVG backend draws
//! each figure with its own chart, mesh and legend code; resvg rasterises that SVG to PNG with a
//! font compiled into the binary (`epaint_default_fonts`), so no system font is looked up and the
//! pixels are the same on every machine.

use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use resvg::{tiny_skia, usvg};

mod map;

pub use map::{write_map_png, CellMap};

/// One line on a panel: `y[i]` against `x[i]`, in data units. Points where either is not finite
/// are skipped and break the line there.
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// Legend text; an empty label leaves the series out of the legend.
    pub label: &'a str,
    pub x: &'a [f64],
    pub y: &'a [f64],
}

/// One plot in the grid. Ranges are automatic: y covers the data and the reference lines with a
/// 5 % margin; x runs edge to edge when it strictly increases along every series (time), and
/// gets the same margin otherwise (a path).
#[derive(Debug, Clone, Default)]
pub struct Panel<'a> {
    /// Drawn above the plot, e.g. "(a) θ1 error".
    pub title: &'a str,
    /// Axis titles with their unit, e.g. `"t [s]"`. A power of ten is appended when the axis needs
    /// one ("(×1e-4)").
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// Coloured in order: blue, orange, green, red, purple, …
    pub series: Vec<Series<'a>>,
    /// Horizontal reference lines `(y, label)`, drawn dashed and always kept inside the y range,
    /// e.g. the ±14 N·m torque limit. A label shared by several lines is listed once.
    pub hlines: Vec<(f64, &'a str)>,
    /// Make one data unit as long on x as on y, e.g. for a path in the X–Z plane.
    pub equal_aspect: bool,
}

/// A titled grid of panels, filled row by row.
#[derive(Debug, Clone, Default)]
pub struct Figure<'a> {
    pub title: &'a str,
    pub panels: Vec<Panel<'a>>,
    /// Panels per row; 0 is taken as 1.
    pub columns: usize,
}

/// Smallest and largest accepted image side.
const MIN_SIDE_PX: u32 = 64;
const MAX_SIDE_PX: u32 = 8192;

#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    #[error(
        "figure size {width_px}×{height_px} px is outside {min}..={max} px a side",
        min = MIN_SIDE_PX,
        max = MAX_SIDE_PX
    )]
    BadSize { width_px: u32, height_px: u32 },
    #[error("series \"{label}\" of panel \"{panel}\" has {x_len} x values but {y_len} y values")]
    LengthMismatch {
        panel: String,
        label: String,
        x_len: usize,
        y_len: usize,
    },
    #[error("the embedded figure font could not be loaded")]
    Font,
    #[error("drawing the figure failed: {0}")]
    Draw(String),
    #[error("rasterising the figure's SVG failed: {0}")]
    Rasterise(String),
    #[error("cannot write {path}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Draw `fig` at `width_px` × `height_px` and write it twice: as SVG beside `path` (`path` with
/// the extension `svg`) and, rasterised from that SVG, as PNG at `path`.
pub fn write_png(
    fig: &Figure<'_>,
    path: &Path,
    width_px: u32,
    height_px: u32,
) -> Result<(), FigureError> {
    let svg = render_svg(fig, width_px, height_px)?;
    let png = rasterise(&svg)?
        .encode_png()
        .map_err(|e| FigureError::Rasterise(e.to_string()))?;
    let write = |path: PathBuf, bytes: &[u8]| {
        std::fs::write(&path, bytes).map_err(|source| FigureError::Io { path, source })
    };
    write(path.with_extension("svg"), svg.as_bytes())?;
    write(path.to_owned(), &png)
}

/// The figure as an SVG document of `width_px` × `height_px`.
fn render_svg(fig: &Figure<'_>, width_px: u32, height_px: u32) -> Result<String, FigureError> {
    let side_ok = |side: u32| (MIN_SIDE_PX..=MAX_SIDE_PX).contains(&side);
    if !side_ok(width_px) || !side_ok(height_px) {
        return Err(FigureError::BadSize {
            width_px,
            height_px,
        });
    }
    check_lengths(fig)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width_px, height_px)).into_drawing_area();
        let drawn = draw_figure(&root, fig).and_then(|()| root.present());
        drawn.map_err(|e| FigureError::Draw(e.to_string()))?;
    }
    Ok(svg)
}

/// The font all figure text is set in; the SVG asks for "sans-serif", which resolves to it.
const FONT_BYTES: &[u8] = epaint_default_fonts::UBUNTU_LIGHT;

/// Render `svg` with only the embedded font available.
fn rasterise(svg: &str) -> Result<tiny_skia::Pixmap, FigureError> {
    let mut options = usvg::Options::default();
    let fonts = options.fontdb_mut();
    fonts.load_font_data(FONT_BYTES.to_vec());
    let family = fonts
        .faces()
        .next()
        .and_then(|face| face.families.first())
        .map(|(name, _)| name.clone())
        .ok_or(FigureError::Font)?;
    fonts.set_sans_serif_family(family.clone());
    options.font_family = family;
    let tree =
        usvg::Tree::from_str(svg, &options).map_err(|e| FigureError::Rasterise(e.to_string()))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| FigureError::Rasterise("empty image".to_owned()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}

fn check_lengths(fig: &Figure<'_>) -> Result<(), FigureError> {
    for panel in &fig.panels {
        for series in &panel.series {
            if series.x.len() != series.y.len() {
                return Err(FigureError::LengthMismatch {
                    panel: panel.title.to_owned(),
                    label: series.label.to_owned(),
                    x_len: series.x.len(),
                    y_len: series.y.len(),
                });
            }
        }
    }
    Ok(())
}

type DrawResult<T, DB> = Result<T, DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Colours of successive series (matplotlib's "tab10", which prints and projects well).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];
const INK: RGBColor = RGBColor(30, 30, 30);
const GRID: RGBColor = RGBColor(225, 225, 225);
const REFERENCE_LINE: RGBColor = RGBColor(70, 70, 70);

/// Sizes of one panel's text (plotters' text size; the SVG font size is 1/1.24 of it) and lines
/// in pixels, scaled with the panel.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    /// Axis titles and legend entries.
    text: u32,
    tick: u32,
    title: u32,
    line: u32,
    pad: u32,
}

impl Sizes {
    fn for_cell(width_px: u32, height_px: u32) -> Self {
        let text = (f64::from(width_px) / 32.0)
            .min(f64::from(height_px) / 20.0)
            .clamp(10.0, 40.0);
        let line = (f64::from(width_px.min(height_px * 3 / 2)) / 300.0).clamp(1.0, 4.0);
        let px = |k: f64| (k * text).round() as u32;
        Sizes {
            text: px(1.0),
            tick: px(0.9),
            title: px(1.15),
            line: line.round() as u32,
            pad: px(0.5),
        }
    }
}

fn font(size: u32) -> TextStyle<'static> {
    (FontFamily::SansSerif, size).into_font().color(&INK)
}

/// The font size in the SVG of text of plotters' `size`.
fn font_px(size: u32) -> u32 {
    (f64::from(size) / 1.24).ceil() as u32
}

/// About how wide `text` of plotters' `size` is set in the figure font, in pixels: digits and
/// most letters are a little over half a font size wide. (plotters' own estimate, without a font
/// backend, counts bytes, which makes "−" and "θ" two or three times too wide.)
fn text_width(text: &str, size: u32) -> u32 {
    (text.chars().count() as f64 * 0.56 * f64::from(font_px(size))).ceil() as u32
}

/// `area` without a band at its top holding `text` (nothing if `text` is empty).
fn titled<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: u32,
) -> DrawResult<DrawingArea<DB, Shift>, DB> {
    if text.is_empty() {
        return Ok(area.clone());
    }
    area.margin(size / 3, 0, 0, 0).titled(text, font(size))
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure<'_>,
) -> DrawResult<(), DB> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let columns = fig.columns.clamp(1, fig.panels.len().max(1));
    let rows = fig.panels.len().div_ceil(columns).max(1);
    let sizes = Sizes::for_cell(w / columns as u32, h / rows as u32);
    let body = titled(root, fig.title, sizes.title * 5 / 4)?;
    for (cell, panel) in body.split_evenly((rows, columns)).iter().zip(&fig.panels) {
        draw_panel(cell, panel, sizes)?;
    }
    Ok(())
}

/// Fraction of the data span added on each side of an auto-ranged value axis.
const VALUE_PAD: f64 = 0.05;

/// One axis of a panel: the range shown and how many tick labels plotters may place on it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Axis {
    /// In axis units: data × 10^-exponent.
    lo: f64,
    hi: f64,
    /// Ticks are labelled in units of 10^exponent; 0 for plain numbers.
    exponent: i32,
    max_ticks: usize,
}

impl Axis {
    fn scale(&self) -> f64 {
        10f64.powi(-self.exponent)
    }

    fn span(&self) -> f64 {
        self.hi - self.lo
    }

    /// The ticks plotters' mesh draws on this axis (it asks for them the same way).
    fn ticks(&self) -> Vec<f64> {
        RangedCoordf64::from(self.lo..self.hi).key_points(self.max_ticks)
    }

    /// Decimals that tell the ticks apart: enough for the step between them.
    fn decimals(&self) -> usize {
        let step = match self.ticks()[..] {
            [a, b, ..] => b - a,
            _ => self.span(),
        };
        (-step.log10() - 1e-6).ceil().clamp(0.0, 12.0) as usize
    }

    fn labels(&self) -> Vec<String> {
        let decimals = self.decimals();
        self.ticks()
            .iter()
            .map(|v| tick_label(*v, decimals))
            .collect()
    }

    fn title(&self, text: &str) -> String {
        match (self.exponent, text.is_empty()) {
            (0, _) => text.to_owned(),
            (e, true) => format!("×1e{e}"),
            (e, false) => format!("{text}  (×1e{e})"),
        }
    }
}

/// A tick label with `decimals` places and a true minus sign; never "−0".
fn tick_label(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    match text.strip_prefix('-') {
        Some(digits) if digits.chars().all(|c| c == '0' || c == '.') => digits.to_owned(),
        Some(digits) => format!("\u{2212}{digits}"),
        None => text,
    }
}

fn finite_points<'p>(series: &'p Series<'_>) -> impl Iterator<Item = (f64, f64)> + 'p {
    let finite = |(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    series
        .x
        .iter()
        .copied()
        .zip(series.y.iter().copied())
        .filter(finite)
}

/// Smallest and largest of the finite `values`.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// The power of ten an axis covering `extent` is labelled in: 0 between 0.01 and 9999.
fn exponent_for(extent: Option<(f64, f64)>) -> i32 {
    let max_abs = extent.map_or(0.0, |(lo, hi)| lo.abs().max(hi.abs()));
    if max_abs == 0.0 || !max_abs.is_finite() {
        return 0;
    }
    // Clamped so that 10^-k stays finite.
    let k = (max_abs.log10().floor() as i32).clamp(-300, 300);
    if (-2..=3).contains(&k) {
        0
    } else {
        k
    }
}

/// `extent` (axis units) with `pad` of its span added on each side; a single value gets a
/// window around it, no value the unit interval.
fn padded(extent: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    match extent {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi - lo > 0.0 && (hi - lo).is_finite() => {
            (lo - pad * (hi - lo), hi + pad * (hi - lo))
        }
        Some((v, _)) => {
            let half = if v == 0.0 { 1.0 } else { 0.1 * v.abs() };
            (v - half, v + half)
        }
    }
}

/// x is time-like, and drawn edge to edge, when it strictly increases along every series and the
/// panel is not drawn to scale.
fn is_time_axis(panel: &Panel<'_>) -> bool {
    !panel.equal_aspect
        && panel.series.iter().all(|s| {
            let xs: Vec<f64> = s.x.iter().copied().filter(|x| x.is_finite()).collect();
            xs.windows(2).all(|w| w[1] > w[0])
        })
}

/// Both axes of `panel` for a plotting area of `plot_w` × `plot_h` pixels.
fn fit_axes(panel: &Panel<'_>, plot_w: u32, plot_h: u32, sizes: Sizes) -> (Axis, Axis) {
    let points = || panel.series.iter().flat_map(finite_points);
    let x_extent = extent(points().map(|(x, _)| x));
    let hlines = panel.hlines.iter().map(|(y, _)| *y);
    let y_extent = extent(points().map(|(_, y)| y).chain(hlines));
    let (x_exp, y_exp) = if panel.equal_aspect {
        // One scale for both, or equal lengths would not mean equal units.
        let both = [x_extent, y_extent].into_iter().flatten();
        let e = exponent_for(extent(both.flat_map(|(lo, hi)| [lo, hi])));
        (e, e)
    } else {
        (exponent_for(x_extent), exponent_for(y_extent))
    };
    let scaled = |e: Option<(f64, f64)>, exp: i32| {
        let k = 10f64.powi(-exp);
        e.map(|(lo, hi)| (lo * k, hi * k))
    };
    let x_pad = if is_time_axis(panel) { 0.0 } else { VALUE_PAD };
    let (mut x_lo, mut x_hi) = padded(scaled(x_extent, x_exp), x_pad);
    let (mut y_lo, mut y_hi) = padded(scaled(y_extent, y_exp), VALUE_PAD);
    let (w, h) = (f64::from(plot_w.max(1)), f64::from(plot_h.max(1)));
    if panel.equal_aspect {
        let per_px = ((x_hi - x_lo) / w).max((y_hi - y_lo) / h);
        let widen = |lo: f64, hi: f64, span: f64| {
            let mid = 0.5 * (lo + hi);
            (mid - 0.5 * span, mid + 0.5 * span)
        };
        (x_lo, x_hi) = widen(x_lo, x_hi, per_px * w);
        (y_lo, y_hi) = widen(y_lo, y_hi, per_px * h);
    }
    let tick = f64::from(sizes.tick.max(1));
    let x = Axis {
        lo: x_lo,
        hi: x_hi,
        exponent: x_exp,
        max_ticks: (w / (tick * 5.0)).clamp(3.0, 10.0) as usize,
    };
    let y = Axis {
        lo: y_lo,
        hi: y_hi,
        exponent: y_exp,
        max_ticks: (h / (tick * 2.5)).clamp(3.0, 8.0) as usize,
    };
    (x, y)
}

/// The finite stretches of a series in axis units.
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
    runs.retain(|run| !run.is_empty());
    runs
}

/// The plot corner (upper right, upper left, lower right, lower left, in that order of
/// preference) where a legend covering `frac` of the plot's width and height hides the fewest
/// points of the data and the reference lines.
fn emptiest_corner(panel: &Panel<'_>, x: &Axis, y: &Axis, frac: (f64, f64)) -> SeriesLabelPosition {
    let (fw, fh) = (frac.0.clamp(0.0, 1.0), frac.1.clamp(0.0, 1.0));
    let unit = |v: f64, a: &Axis| (v * a.scale() - a.lo) / a.span();
    let mut points: Vec<(f64, f64)> = panel
        .series
        .iter()
        .flat_map(finite_points)
        .map(|(px, py)| (unit(px, x), unit(py, y)))
        .collect();
    for (v, _) in &panel.hlines {
        points.extend((0..=100).map(|k| (f64::from(k) / 100.0, unit(*v, y))));
    }
    let corners = [
        (SeriesLabelPosition::UpperRight, 1.0 - fw, 1.0 - fh),
        (SeriesLabelPosition::UpperLeft, 0.0, 1.0 - fh),
        (SeriesLabelPosition::LowerRight, 1.0 - fw, 0.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.0),
    ];
    let hidden = |(u0, v0): (f64, f64)| {
        let inside =
            |(u, v): &&(f64, f64)| (u0..=u0 + fw).contains(u) && (v0..=v0 + fh).contains(v);
        points.iter().filter(inside).count()
    };
    corners
        .into_iter()
        .min_by_key(|(_, u0, v0)| hidden((*u0, *v0)))
        .map_or(SeriesLabelPosition::UpperRight, |(corner, _, _)| corner)
}

/// Draw one panel, title to legend, into `cell`.
fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel<'_>,
    sizes: Sizes,
) -> DrawResult<(), DB> {
    let pad = sizes.pad;
    let area = titled(cell, panel.title, sizes.title)?;
    let (area_w, area_h) = area.dim_in_pixel();
    let (text_h, tick_h) = (font_px(sizes.text), font_px(sizes.tick));

    // Label areas under and left of the plot hold tick marks, tick labels and the axis title.
    // The y labels' width depends on the ticks, which depend on the plot's size: settle it in
    // a few rounds.
    let mark = (pad / 2).max(3);
    let x_label_area = 2 * mark + tick_h + pad + text_h + pad / 2;
    let plot_h = area_h.saturating_sub(x_label_area + 2 * pad).max(1);
    let (mut y_label_area, mut right) = (4 * sizes.tick + text_h + pad, pad);
    let mut axes = fit_axes(panel, 1, plot_h, sizes);
    for _ in 0..3 {
        let plot_w = area_w.saturating_sub(y_label_area + pad + right).max(1);
        axes = fit_axes(panel, plot_w, plot_h, sizes);
        let (x, y) = &axes;
        let widest = y.labels().iter().map(|l| text_width(l, sizes.tick)).max();
        y_label_area = 2 * mark + widest.unwrap_or(0) + pad + text_h + pad / 2;
        // The last x label is centred on the plot's right edge: keep it inside the cell.
        let last = x.labels().last().map_or(0, |l| text_width(l, sizes.tick));
        right = pad.max(last / 2 + pad / 2);
    }
    let plot_w = area_w.saturating_sub(y_label_area + pad + right).max(1);
    let (x, y) = axes;

    let mut chart = ChartBuilder::on(&area)
        .margin(pad)
        .margin_right(right)
        .x_label_area_size(x_label_area)
        .y_label_area_size(y_label_area)
        .build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)?;
    // The plot is as large as the ranges were fitted for (unless the cell is too small for one).
    let drawn = chart.plotting_area().dim_in_pixel();
    debug_assert!(
        drawn == (plot_w, plot_h) || plot_w.min(plot_h) <= 1,
        "{drawn:?}"
    );

    let (x_decimals, y_decimals) = (x.decimals(), y.decimals());
    let x_format = |v: &f64| tick_label(*v, x_decimals);
    let y_format = |v: &f64| tick_label(*v, y_decimals);
    chart
        .configure_mesh()
        .x_labels(x.max_ticks)
        .y_labels(y.max_ticks)
        .x_desc(x.title(panel.x_label))
        .y_desc(y.title(panel.y_label))
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(font(sizes.tick))
        .axis_desc_style(font(sizes.text))
        .bold_line_style(GRID.stroke_width(1))
        .max_light_lines(0)
        .axis_style(INK.stroke_width(1))
        .set_all_tick_mark_size(mark)
        .draw()?;

    // Reference lines first, under the data; dashes scale with the line width.
    let (dash, gap) = (4 * sizes.line + 4, 3 * sizes.line + 2);
    let reference_style = REFERENCE_LINE.stroke_width(sizes.line);
    for (v, _) in &panel.hlines {
        let v = v * y.scale();
        if v.is_finite() {
            let ends = [(x.lo, v), (x.hi, v)];
            chart.draw_series(DashedLineSeries::new(ends, dash, gap, reference_style))?;
        }
    }

    // Legend entries hang on empty series: one per labelled series (even one with no finite
    // point), then one per reference line label.
    let marker = (2 * sizes.text) as i32;
    let mut legend_labels: Vec<&str> = Vec::new();
    for (i, series) in panel.series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let style = color.stroke_width(sizes.line);
        for run in finite_runs(series, x.scale(), y.scale()) {
            if let [point] = run[..] {
                let dot = Circle::new(point, sizes.line + 1, color.filled());
                chart.draw_series(std::iter::once(dot))?;
            } else {
                chart.draw_series(LineSeries::new(run, style))?;
            }
        }
        if !series.label.is_empty() {
            legend_labels.push(series.label);
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
                .label(series.label)
                .legend(move |(lx, ly)| PathElement::new([(lx, ly), (lx + marker, ly)], style));
        }
    }
    let listed = legend_labels.len();
    for (v, label) in &panel.hlines {
        if label.is_empty() || legend_labels[listed..].contains(label) || !v.is_finite() {
            continue;
        }
        legend_labels.push(label);
        chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
            .label(*label)
            .legend(move |(lx, ly)| {
                let ends = [(lx, ly), (lx + marker, ly)];
                DashedPathElement::new(ends, marker / 4, marker / 8, reference_style)
            });
    }

    // A full frame, drawn last so that lines along the edge do not hide it.
    let frame = Rectangle::new([(x.lo, y.lo), (x.hi, y.hi)], INK.stroke_width(1));
    chart.plotting_area().draw(&frame)?;

    if !legend_labels.is_empty() {
        // The legend box as plotters lays it out: lines 1.25 text sizes apart, 5 px from the
        // plot's corner.
        let widest = legend_labels
            .iter()
            .map(|l| text_width(l, sizes.text))
            .max();
        let legend_w = widest.unwrap_or(0) + marker as u32 + 3 * pad + 5;
        let legend_h = legend_labels.len() as u32 * sizes.text * 5 / 4 + 2 * pad + 5;
        let frac = (
            f64::from(legend_w) / f64::from(plot_w),
            f64::from(legend_h) / f64::from(plot_h),
        );
        chart
            .configure_series_labels()
            .position(emptiest_corner(panel, &x, &y, frac))
            .margin(pad)
            .legend_area_size(marker as u32 + pad)
            .label_font(font(sizes.text))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(180, 180, 180))
            .draw()?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
