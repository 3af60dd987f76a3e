//! The drawing backend of the figures: plotters' RGB bitmap, with text laid out and rasterised
//! here from the embedded font, and paths stroked with anti-aliasing (`stroke`).
//!
//! plotters 0.3.7's own `ab_glyph` text drawing places each glyph by its ink box instead of its
//! origin (uneven letter spacing: "m otor") and puts the baseline half a size below the top.
//! Overriding `draw_text` and `estimate_text_size` fixes both while keeping plotters' widths and
//! heights, which it also uses internally (legend boxes) through its registered copy of the font.

use ab_glyph::{point, Font, FontRef, Glyph, PxScale, ScaleFont};
use plotters::prelude::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle};
use plotters_backend::{DrawingBackend, DrawingErrorKind};

/// The font all figure text is set in.
pub(super) const FONT_BYTES: &[u8] = epaint_default_fonts::UBUNTU_LIGHT;

/// A bitmap backend whose text is drawn with `font`.
pub(super) struct GlyphBackend<'b> {
    inner: BitMapBackend<'b>,
    font: FontRef<'static>,
}

impl std::fmt::Debug for GlyphBackend<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GlyphBackend").finish_non_exhaustive()
    }
}

impl<'b> GlyphBackend<'b> {
    /// `None` if the embedded font does not parse (it always does; checked by the tests).
    pub fn new(inner: BitMapBackend<'b>) -> Option<Self> {
        let font = FontRef::try_from_slice(FONT_BYTES).ok()?;
        Some(GlyphBackend { inner, font })
    }
}

/// Glyphs of one line of text, positioned in its layout box (origin at the box's top left).
struct Line {
    glyphs: Vec<Glyph>,
    width_px: i32,
    height_px: i32,
}

fn lay_out(font: &FontRef<'static>, text: &str, size_px: f64) -> Line {
    let scale = PxScale::from(size_px as f32);
    let scaled = font.as_scaled(scale);
    // Box as plotters measures it: summed advances by the size over 1.24.
    let height_px = (size_px / 1.24) as i32;
    // Digits and capitals are centred in the box; descenders hang below it.
    let cap_px = scaled
        .outline_glyph(scaled.scaled_glyph('H'))
        .map_or(0.7 * scale.y, |g| -g.px_bounds().min.y);
    let baseline = 0.5 * (height_px as f32 + cap_px);
    let mut pen = 0.0f32;
    let mut previous = None;
    let mut glyphs = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(prev) = previous {
            pen += scaled.kern(prev, id);
        }
        glyphs.push(id.with_scale_and_position(scale, point(pen, baseline)));
        pen += scaled.h_advance(id);
        previous = Some(id);
    }
    Line {
        glyphs,
        width_px: pen as i32,
        height_px,
    }
}

impl DrawingBackend for GlyphBackend<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha <= 0.0 {
            return Ok(());
        }
        let points: Vec<BackendCoord> = path.into_iter().collect();
        let width_px = f64::from(style.stroke_width());
        super::stroke::polyline(&mut self.inner, &points, width_px, color)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        let line = lay_out(&self.font, text, style.size());
        Ok((line.width_px.max(0) as u32, line.height_px.max(0) as u32))
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let color = style.color();
        if color.alpha <= 0.0 {
            return Ok(());
        }
        let Self { inner, font } = self;
        let line = lay_out(font, text, style.size());
        let anchor = style.anchor();
        let dx = match anchor.h_pos {
            HPos::Left => 0,
            HPos::Center => -line.width_px / 2,
            HPos::Right => -line.width_px,
        };
        let dy = match anchor.v_pos {
            VPos::Top => 0,
            VPos::Center => -line.height_px / 2,
            VPos::Bottom => -line.height_px,
        };
        let transform = style.transform();
        for glyph in line.glyphs {
            let Some(outline) = font.outline_glyph(glyph) else {
                continue; // blank glyphs such as spaces
            };
            let origin = outline.px_bounds().min;
            let (ox, oy) = (origin.x as i32 + dx, origin.y as i32 + dy);
            let mut result = Ok(());
            outline.draw(|x, y, coverage| {
                if result.is_err() || coverage <= 0.0 {
                    return;
                }
                let (tx, ty) = transform.transform(ox + x as i32, oy + y as i32);
                let ink = BackendColor {
                    alpha: color.alpha * f64::from(coverage.min(1.0)),
                    rgb: color.rgb,
                };
                result = inner.draw_pixel((pos.0 + tx, pos.1 + ty), ink);
            });
            result?;
        }
        Ok(())
    }
}
