//! PNG figures of time series, for `h4 paper`: a grid of panels, each with a frame, numbered
//! ticks, axis titles, a legend, distinct colours and dashed horizontal reference lines.
//!
//! The module takes plain slices and knows nothing of the simulator. Drawing is done by
//! plotters' bitmap backend with a font compiled into the binary (`epaint_default_fonts`), so no
//! system font is looked up and nothing is fetched at run time; the `png` crate encodes the result.

mod axis;
mod coord;
mod legend;
mod panel;
mod stroke;
mod text;

use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use text::GlyphBackend;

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
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot encode {path} as PNG: {source}")]
    Encode {
        path: PathBuf,
        #[source]
        source: png::EncodingError,
    },
}

/// Draw `fig` and write it to `path` as an 8-bit RGB PNG of `width_px` × `height_px`.
pub fn write_png(
    fig: &Figure<'_>,
    path: &Path,
    width_px: u32,
    height_px: u32,
) -> Result<(), FigureError> {
    let rgb = render_rgb(fig, width_px, height_px)?;
    let io_error = |source| FigureError::Io {
        path: path.to_owned(),
        source,
    };
    let encode_error = |source| FigureError::Encode {
        path: path.to_owned(),
        source,
    };
    let mut out = BufWriter::new(File::create(path).map_err(io_error)?);
    let mut encoder = png::Encoder::new(&mut out, width_px, height_px);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(encode_error)?;
    writer.write_image_data(&rgb).map_err(encode_error)?;
    writer.finish().map_err(encode_error)?;
    out.flush().map_err(io_error)
}

/// Draw `fig` into a row-major RGB buffer of `width_px` × `height_px` pixels.
fn render_rgb(fig: &Figure<'_>, width_px: u32, height_px: u32) -> Result<Vec<u8>, FigureError> {
    let side_ok = |side: u32| (MIN_SIDE_PX..=MAX_SIDE_PX).contains(&side);
    if !side_ok(width_px) || !side_ok(height_px) {
        return Err(FigureError::BadSize {
            width_px,
            height_px,
        });
    }
    check_lengths(fig)?;
    register_embedded_font()?;
    let mut rgb = vec![255u8; width_px as usize * height_px as usize * 3];
    {
        let bitmap = BitMapBackend::with_buffer(&mut rgb, (width_px, height_px));
        let root = GlyphBackend::new(bitmap)
            .ok_or(FigureError::Font)?
            .into_drawing_area();
        let drawn = draw_figure(&root, fig).and_then(|()| root.present());
        drawn.map_err(|e| FigureError::Draw(e.to_string()))?;
    }
    Ok(rgb)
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

/// Text is drawn by [`GlyphBackend`], but plotters measures some of it itself (legend boxes)
/// from a process-wide font table: register the same font there once, as the sans-serif family
/// every text style here (and plotters' own defaults) asks for.
fn register_embedded_font() -> Result<(), FigureError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, text::FONT_BYTES).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(FigureError::Font)
    }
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

/// Pixel sizes of one panel's text and lines, scaled with the panel.
#[derive(Debug, Clone, Copy)]
struct Sizes {
    /// Axis titles and legend entries.
    text_px: u32,
    tick_px: u32,
    title_px: u32,
    line_px: u32,
    pad_px: u32,
}

impl Sizes {
    fn for_cell(width_px: u32, height_px: u32) -> Self {
        let text = (f64::from(width_px) / 42.0)
            .min(f64::from(height_px) / 26.0)
            .clamp(10.0, 30.0);
        let line = (f64::from(width_px.min(height_px * 3 / 2)) / 300.0).clamp(1.0, 4.0);
        Sizes {
            text_px: text.round() as u32,
            tick_px: (0.9 * text).round() as u32,
            title_px: (1.1 * text).round() as u32,
            line_px: line.round() as u32,
            pad_px: (0.6 * text).round() as u32,
        }
    }
}

fn font(px: u32) -> TextStyle<'static> {
    (FontFamily::SansSerif, px).into_font().color(&INK)
}

/// Write `text` centred in a band of `band_px` at the top of `area`; returns the rest of it.
fn split_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    px: u32,
    band_px: u32,
) -> DrawResult<DrawingArea<DB, Shift>, DB> {
    if text.is_empty() {
        return Ok(area.clone());
    }
    let (band, rest) = area.split_vertically(band_px);
    let (w, h) = band.dim_in_pixel();
    let style = font(px).pos(Pos::new(HPos::Center, VPos::Center));
    band.draw(&Text::new(text, (w as i32 / 2, h as i32 / 2), style))?;
    Ok(rest)
}

fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure<'_>,
) -> DrawResult<(), DB> {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let columns = fig.columns.max(1).min(fig.panels.len().max(1));
    let rows = fig.panels.len().div_ceil(columns).max(1);
    let cell = Sizes::for_cell(w / columns as u32, h / rows as u32);
    let title_px = (f64::from(cell.title_px) * 1.25).round() as u32;
    let body = split_title(root, fig.title, title_px, title_px * 2)?;
    for (cell, panel) in body.split_evenly((rows, columns)).iter().zip(&fig.panels) {
        panel::draw_panel(cell, panel)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests;
