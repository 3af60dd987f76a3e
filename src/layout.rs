//! How the window is shared out, from its size in egui points (CSS pixels at 100 % zoom): which
//! side panels fit, how tall the plots are, and how many columns the plots take. Pure, so it is
//! tested for every screen a lecture hall may have.

use egui::Vec2;

/// Narrowest window (points) that keeps the controls panel open by default.
const CONTROLS_MIN_WIDTH: f32 = 760.0;
/// Narrowest window (points) that keeps the kinematics panel (kinematic mode) open. In the
/// dynamic modes the metrics sit in a cell beside the plots unless the user opens their panel.
const KINEMATICS_MIN_WIDTH: f32 = 1000.0;
/// Windows at least this wide (CSS px) get larger text: a projector at 1920×1080 is read from
/// the back of a room.
const LARGE_SCREEN_WIDTH: f32 = 1600.0;
const LARGE_SCREEN_ZOOM: f32 = 1.2;
/// Share of the central area's height the plots get (the 3D view has the rest): more on a
/// short window, where two rows of plots need most of it to stay readable.
const PLOTS_SHARE: f32 = 0.42;
const SHORT_PLOTS_SHARE: f32 = 0.62;
/// Central heights (points) at and below which the short share holds, and from which the
/// usual one does; in between it goes linearly.
const SHORT_HEIGHT: f32 = 480.0;
const TALL_HEIGHT: f32 = 800.0;
/// Share while presenting: one plot, beside a large 3D view.
const PRESENTED_PLOT_SHARE: f32 = 0.36;
/// The plots never get less than this (points), nor leave the 3D view less than this.
const PLOTS_MIN_HEIGHT: f32 = 150.0;
const VIEW_MIN_HEIGHT: f32 = 180.0;
/// A plot's width over its height that reads best (a little wider than tall).
const PLOT_ASPECT: f32 = 1.6;

/// Which side panels are open. `None` leaves it to the window size.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PanelChoice {
    pub controls: Option<bool>,
    pub side: Option<bool>,
}

/// Side panels open for a window of `screen` points: the user's choice, else what fits (none
/// while presenting). `kinematic`: the right-hand panel is the kinematics panel, not the
/// metrics.
pub fn open_panels(
    screen: Vec2,
    choice: PanelChoice,
    presenting: bool,
    kinematic: bool,
) -> (bool, bool) {
    let fits = |min_width: f32| !presenting && screen.x >= min_width;
    (
        choice.controls.unwrap_or_else(|| fits(CONTROLS_MIN_WIDTH)),
        choice
            .side
            .unwrap_or_else(|| kinematic && fits(KINEMATICS_MIN_WIDTH)),
    )
}

/// The zoom the window's size asks for, before the user's text size: 1, or more on a large
/// screen. `css_width`: the window's width in CSS px (points at zoom 1), so the answer does
/// not change with the zoom it sets.
pub fn screen_zoom(css_width: f32) -> f32 {
    if css_width >= LARGE_SCREEN_WIDTH {
        LARGE_SCREEN_ZOOM
    } else {
        1.0
    }
}

/// Height of the plots panel in a central area `central_height` points tall.
pub fn plots_height(central_height: f32, presenting: bool) -> f32 {
    let tall = ((central_height - SHORT_HEIGHT) / (TALL_HEIGHT - SHORT_HEIGHT)).clamp(0.0, 1.0);
    let share = if presenting {
        PRESENTED_PLOT_SHARE
    } else {
        SHORT_PLOTS_SHARE + (PLOTS_SHARE - SHORT_PLOTS_SHARE) * tall
    };
    let wanted = (central_height * share).max(PLOTS_MIN_HEIGHT);
    wanted
        .min(central_height - VIEW_MIN_HEIGHT)
        .max(PLOTS_MIN_HEIGHT.min(central_height * 0.5))
}

/// Columns and rows for `count` plots in an area of `size` points: the grid whose cells come
/// closest to [`PLOT_ASPECT`] while being as large as possible (the cell's smaller side,
/// measured against that aspect, is maximised).
pub fn plot_grid(count: usize, size: Vec2) -> (usize, usize) {
    if count == 0 {
        return (1, 1);
    }
    // The cell's usable size first; among equals, fewer empty cells.
    let score = |columns: usize| {
        let rows = count.div_ceil(columns);
        let cell = Vec2::new(size.x / columns as f32, size.y / rows as f32);
        (cell.x.min(cell.y * PLOT_ASPECT), rows * columns - count)
    };
    let columns = (1..=count)
        .max_by(|a, b| {
            let ((sa, ea), (sb, eb)) = (score(*a), score(*b));
            sa.total_cmp(&sb).then(eb.cmp(&ea))
        })
        .unwrap_or(1);
    (columns, count.div_ceil(columns))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_panels_fold_away_on_small_screens() {
        let auto = PanelChoice::default();
        let open =
            |w, h, presenting, kinematic| open_panels(Vec2::new(w, h), auto, presenting, kinematic);
        // The metrics sit beside the plots; the kinematics panel opens where it fits.
        assert_eq!(open(1280.0, 800.0, false, false), (true, false));
        assert_eq!(open(1280.0, 800.0, false, true), (true, true));
        assert_eq!(open(1024.0, 768.0, false, true), (true, true));
        assert_eq!(open(900.0, 768.0, false, true), (true, false));
        // 1280×800 at 150 % browser zoom.
        assert_eq!(open(853.0, 533.0, false, true), (true, false));
        assert_eq!(open(1920.0, 1080.0, true, false), (false, false));
        let forced = PanelChoice {
            controls: Some(false),
            side: Some(true),
        };
        assert_eq!(
            open_panels(Vec2::new(853.0, 533.0), forced, false, false),
            (false, true)
        );
    }

    #[test]
    fn plots_share_the_height_and_leave_the_view_room() {
        assert!((plots_height(1000.0, false) - 420.0).abs() < 1e-3);
        // 1280×800 at 150 % zoom leaves about 480 points: the plots take more of it.
        assert!((plots_height(480.0, false) - 297.6).abs() < 1e-3);
        // Short: the 3D view keeps its minimum.
        assert!((plots_height(400.0, false) - 220.0).abs() < 1e-3);
        // Shorter: the plots' minimum wins over the view's.
        assert!((plots_height(300.0, false) - 150.0).abs() < 1e-3);
        // Very short: neither minimum can hold; the plots take half.
        assert!((plots_height(200.0, false) - 100.0).abs() < 1e-3);
    }

    #[test]
    fn grid_follows_the_area_shape() {
        // Wide and short: one row.
        assert_eq!(plot_grid(4, Vec2::new(1600.0, 250.0)), (4, 1));
        // 1024×768's central area: two rows.
        assert_eq!(plot_grid(5, Vec2::new(540.0, 300.0)), (3, 2));
        // Tall and narrow: one column.
        assert_eq!(plot_grid(3, Vec2::new(300.0, 900.0)), (1, 3));
        assert_eq!(plot_grid(1, Vec2::new(10.0, 10.0)), (1, 1));
        // Five plots where three or four columns fit as well: the grid with one empty cell.
        assert_eq!(plot_grid(5, Vec2::new(1060.0, 300.0)), (3, 2));
        assert_eq!(plot_grid(0, Vec2::new(10.0, 10.0)), (1, 1));
    }
}
