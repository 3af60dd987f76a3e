//! The egui-wgpu paint callback that hands a frame's data to [`Renderer3d`].

use egui_wgpu::wgpu;

use super::pipeline::{FrameInput, Renderer3d};

/// One frame of the 3D view, queued as a paint callback.
#[derive(Debug)]
pub struct SceneCallback {
    pub input: FrameInput,
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen_descriptor: &egui_wgpu::ScreenDescriptor,
        egui_encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(renderer) = resources.get_mut::<Renderer3d>() {
            renderer.prepare(device, queue, egui_encoder, &self.input);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(renderer) = resources.get::<Renderer3d>() {
            renderer.paint(render_pass);
        }
    }
}
