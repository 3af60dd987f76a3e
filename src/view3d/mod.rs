//! The 3D view: an orbit camera over a wgpu-rendered [`Scene`] of shaded solids and lines.

mod batch;
mod callback;
mod camera;
mod mesh;
mod pipeline;
mod scene;

pub use camera::OrbitCamera;
pub use camera::Ray;
pub use scene::LineStrip;
pub use scene::Scene;
pub use scene::Shape;
pub use scene::Solid;

use batch::Batch;
use callback::SceneCallback;
use pipeline::{FrameInput, Renderer3d};

/// Background of the view (sRGB).
const BACKGROUND: egui::Color32 = egui::Color32::from_rgb(38, 42, 48);

/// Creates the GPU resources once and stores them in the renderer's callback resources.
/// Returns the MSAA sample count in use.
pub fn install(render_state: &egui_wgpu::RenderState) -> u32 {
    let renderer = Renderer3d::new(
        &render_state.device,
        &render_state.adapter,
        render_state.target_format,
    );
    let samples = renderer.sample_count();
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(renderer);
    samples
}

/// What the user did with the pointer in the view this frame, for the caller to interpret.
#[derive(Clone, Copy, Debug)]
pub struct ViewResponse {
    pub rect: egui::Rect,
    /// Pointer ray, when the pointer is over the view.
    pub hover_ray: Option<Ray>,
}

/// Shows the scene filling the available space and handles orbit (left drag), pan (right or
/// middle drag, or shift + left drag), zoom (wheel or pinch) and reset (double click).
///
/// `gpu` is false when there is no wgpu renderer (e.g. headless tests): the view then shows a
/// note instead of the scene but still handles input.
pub fn view_ui(
    ui: &mut egui::Ui,
    camera: &mut OrbitCamera,
    scene: &Scene,
    gpu: bool,
) -> ViewResponse {
    let (rect, response) =
        ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());

    let shift = ui.input(|i| i.modifiers.shift);
    let pan = response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (shift && response.dragged_by(egui::PointerButton::Primary));
    if pan {
        camera.pan(response.drag_delta(), rect);
    } else if response.dragged_by(egui::PointerButton::Primary) {
        camera.orbit(response.drag_delta());
    }
    if response.hovered() {
        let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        camera.zoom(pinch * (scroll * 0.0012).exp());
    }
    if response.double_clicked() {
        camera.reset();
    }

    let hover_ray = response.hover_pos().and_then(|pos| camera.ray(rect, pos));

    if gpu {
        let ppp = ui.ctx().pixels_per_point();
        let size_px = [
            (rect.width() * ppp).round().max(1.0) as u32,
            (rect.height() * ppp).round().max(1.0) as u32,
        ];
        let bg = egui::Rgba::from(BACKGROUND);
        let input = FrameInput {
            clip_from_base: camera.clip_from_base(rect.aspect_ratio()),
            eye: camera.eye(),
            size_px,
            background: [bg.r(), bg.g(), bg.b()],
            batch: Batch::from_scene(scene),
        };
        ui.painter().add(egui_wgpu::Callback::new_paint_callback(
            rect,
            SceneCallback { input },
        ));
    } else {
        ui.painter().rect_filled(rect, 0.0, BACKGROUND);
        ui.painter().text(
            rect.center(),
            egui::Align2::CENTER_CENTER,
            "3D view needs the wgpu renderer",
            egui::FontId::proportional(14.0),
            egui::Color32::GRAY,
        );
    }

    ViewResponse { rect, hover_ray }
}
