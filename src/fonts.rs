//! The app's fonts: egui's two default fonts, cut down to the Unicode blocks the app can use.
//!
//! egui's `default_fonts` feature embeds the whole of Ubuntu-Light (362 kB) and Hack (309 kB),
//! about 320 KB of the gzipped `.wasm`. The app turns that feature off and embeds subsets of the
//! same two files instead (`assets/fonts/`, made by `scripts/subset-fonts.py`, which lists the
//! blocks kept: Latin, Greek, punctuation, super- and subscripts, arrows, maths, technical
//! symbols, geometric shapes, combining marks), plus egui's own `egui-icons`, unchanged. The
//! glyphs, their hinting, kerning and metrics are the originals', and the families are built as
//! egui 0.37's `FontDefinitions::default()` builds them, so text looks the same; only characters
//! outside those blocks (Cyrillic, CJK ...), which the app does not write, lose their glyph (a
//! run name typed in Cyrillic shows boxes).
//! Sizes: BENCHMARKS.md ("Download: subset fonts"); licences: `assets/fonts/README.md`.

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily, FontTweak};

/// Ubuntu Light, subset: the proportional font.
const UBUNTU_LIGHT: &[u8] = include_bytes!("../assets/fonts/Ubuntu-Light-subset.ttf");
/// Hack, subset: the monospace font.
const HACK: &[u8] = include_bytes!("../assets/fonts/Hack-Regular-subset.ttf");
/// egui's `egui::special_emojis` icons (the same 3.5 kB file egui bundles).
const EGUI_ICONS: &[u8] = include_bytes!("../assets/fonts/egui-icons.ttf");

/// The app's fonts, in egui 0.37's default order and with its tweaks: monospace is Hack, then
/// Ubuntu-Light (for √ and the like), then the icons; proportional is Ubuntu-Light, then the
/// icons (drawn at 90 %).
pub fn definitions() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    fonts
        .font_data
        .insert("Hack".to_owned(), Arc::new(FontData::from_static(HACK)));
    fonts.font_data.insert(
        "Ubuntu-Light".to_owned(),
        Arc::new(FontData::from_static(UBUNTU_LIGHT)),
    );
    fonts.font_data.insert(
        "egui-icons".to_owned(),
        Arc::new(FontData::from_static(EGUI_ICONS).tweak(FontTweak {
            scale: 0.90,
            ..Default::default()
        })),
    );
    let family = |names: &[&str]| names.iter().map(|n| (*n).to_owned()).collect();
    fonts.families.insert(
        FontFamily::Monospace,
        family(&["Hack", "Ubuntu-Light", "egui-icons"]),
    );
    fonts.families.insert(
        FontFamily::Proportional,
        family(&["Ubuntu-Light", "egui-icons"]),
    );
    fonts
}

/// Installs [`definitions`] in `ctx`; they apply from its next pass. The app calls it on
/// creation ([`crate::H4App::new`]), the interaction tests on their harness's context.
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(definitions());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each family lists fonts that exist, and every file parses.
    #[test]
    fn families_name_installed_fonts_that_parse() {
        let defs = definitions();
        for (family, names) in &defs.families {
            assert!(!names.is_empty(), "{family:?}");
            for name in names {
                assert!(defs.font_data.contains_key(name), "{family:?}: {name}");
            }
        }
        let ctx = egui::Context::default();
        install(&ctx);
        ctx.run_ui(egui::RawInput::default(), |_| {})
            .drop_without_applying_deltas();
        let mono = egui::FontId::monospace(14.0);
        let prop = egui::FontId::proportional(14.0);
        ctx.fonts_mut(|f| {
            assert!(f.has_glyph(&mono, 'x') && f.has_glyph(&prop, 'x'));
            // Monospace: 'i' and 'W' equally wide; proportional: not.
            assert_eq!(f.glyph_width(&mono, 'i'), f.glyph_width(&mono, 'W'));
            assert!(f.glyph_width(&prop, 'i') < f.glyph_width(&prop, 'W'));
        });
    }
}
