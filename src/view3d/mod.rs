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

/// Depth buffer bits of egui's own render pass, to set in eframe's native and web options. Where
/// the view draws without MSAA (software rasterisers) it draws straight into that pass and
/// depth-tests there; egui itself neither tests nor writes depth.
pub const EGUI_DEPTH_BITS: u8 = 24;

/// Creates the GPU resources once and stores them in the renderer's callback resources.
/// Returns the MSAA sample count in use.
pub fn install(render_state: &egui_wgpu::RenderState) -> u32 {
    let renderer = Renderer3d::new(
        &render_state.device,
        &render_state.adapter,
        render_state.target_format,
        egui_wgpu::depth_format_from_bits(EGUI_DEPTH_BITS, 0),
    );
    let samples = renderer.sample_count();
    render_state
        .renderer
        .write()
        .callback_resources
        .insert(renderer);
    samples
}

/// A sphere in the scene the user can grab and drag (e.g. the target).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Handle {
    pub center: glam::Vec3,
    pub radius: f32,
}

/// A handle being dragged this frame.
#[derive(Clone, Copy, Debug)]
pub struct HandleDrag {
    /// Index into the handles passed to [`view_ui`].
    pub index: usize,
    /// Ray through the pointer now.
    pub ray: Ray,
    /// First frame of the drag.
    pub started: bool,
    /// Last frame of the drag (pointer released).
    pub stopped: bool,
}

/// What the user did in the view this frame, for the caller to interpret.
#[derive(Clone, Copy, Debug)]
pub struct ViewResponse {
    pub rect: egui::Rect,
    /// Handle under the pointer (or being dragged).
    pub hovered_handle: Option<usize>,
    pub drag: Option<HandleDrag>,
    /// Wheel turned over a handle (points; the view does not zoom then).
    pub handle_scroll: Option<(usize, f32)>,
}

/// Nearest handle hit by the ray (picking is a little generous).
fn pick(ray: &Ray, handles: &[Handle]) -> Option<usize> {
    handles
        .iter()
        .enumerate()
        .filter_map(|(i, h)| ray.hit_sphere(h.center, 1.6 * h.radius).map(|t| (i, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// Shows the scene filling the available space. Left drag on a handle drags it; elsewhere left
/// drag orbits, right or middle drag (or shift + left drag) pans, the wheel zooms (or turns a
/// hovered handle), double click resets the camera.
///
/// `gpu` is false when there is no wgpu renderer (e.g. headless tests): the view then shows a
/// note instead of the scene but still handles input.
pub fn view_ui(
    ui: &mut egui::Ui,
    camera: &mut OrbitCamera,
    scene: &Scene,
    handles: &[Handle],
    gpu: bool,
) -> ViewResponse {
    let (rect, response) =
        ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
    let grab_id = response.id.with("grabbed_handle");
    let mut grabbed: Option<usize> = ui.data(|d| d.get_temp(grab_id)).flatten();

    let pointer_ray = |pos: Option<egui::Pos2>| pos.and_then(|p| camera.ray(rect, p));
    let mut drag = None;
    if response.drag_started_by(egui::PointerButton::Primary) && !ui.input(|i| i.modifiers.shift) {
        let origin = ui.input(|i| i.pointer.press_origin());
        grabbed = pointer_ray(origin).and_then(|ray| pick(&ray, handles));
        if let Some(index) = grabbed {
            if let Some(ray) = pointer_ray(response.interact_pointer_pos()) {
                drag = Some(HandleDrag {
                    index,
                    ray,
                    started: true,
                    stopped: false,
                });
            }
        }
    } else if let Some(index) = grabbed {
        if let Some(ray) = pointer_ray(response.interact_pointer_pos().or(response.hover_pos())) {
            drag = Some(HandleDrag {
                index,
                ray,
                started: false,
                stopped: response.drag_stopped() || !response.dragged(),
            });
        }
    }
    let hovered_handle =
        grabbed.or_else(|| pointer_ray(response.hover_pos()).and_then(|r| pick(&r, handles)));
    if response.drag_stopped() || !response.dragged() {
        grabbed = None;
    }
    ui.data_mut(|d| d.insert_temp(grab_id, grabbed));

    let shift = ui.input(|i| i.modifiers.shift);
    let pan = response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (shift && response.dragged_by(egui::PointerButton::Primary));
    if pan {
        camera.pan(response.drag_delta(), rect);
    } else if response.dragged_by(egui::PointerButton::Primary) && drag.is_none() {
        camera.orbit(response.drag_delta());
    }
    let mut handle_scroll = None;
    if response.hovered() {
        let (scroll, pinch) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
        match hovered_handle {
            Some(index) if scroll != 0.0 => handle_scroll = Some((index, scroll)),
            _ => camera.zoom(pinch * (scroll * 0.0012).exp()),
        }
    }
    if response.double_clicked() && hovered_handle.is_none() {
        camera.reset();
    }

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

    ViewResponse {
        rect,
        hovered_handle,
        drag,
        handle_scroll,
    }
}
