//! GPU side of the 3D view: pipelines and buffers created once and kept in egui-wgpu's callback
//! resources; each frame only the uniforms and the instance/line data are uploaded.
//!
//! Two ways to the screen, chosen once from the adapter:
//! - with MSAA (a GPU), the scene is drawn into its own multisampled colour + depth target during
//!   `prepare`, then copied into egui's render pass during `paint`;
//! - without (a software rasteriser), the scene is drawn straight into egui's render pass during
//!   `paint`, its depth buffer (see [`super::EGUI_DEPTH_BITS`]) cleared by eframe each frame:
//!   no offscreen clear and no full-view copy, which on SwiftShader cost more than the scene.

use bytemuck::{Pod, Zeroable};
use egui_wgpu::wgpu;
use glam::{Mat4, Vec3};

use super::batch::{Batch, LineVertex, SolidInstance};
use super::mesh::{self, Mesh, MeshVertex};

/// Offscreen colour format. sRGB so that lighting is done in linear space and MSAA resolves
/// correctly; WebGL2 renders, multisamples and samples it.
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
const WANTED_SAMPLES: u32 = 4;

/// What the view needs drawn this frame, built on the CPU by the widget.
#[derive(Clone, Debug)]
pub struct FrameInput {
    pub clip_from_base: Mat4,
    pub eye: Vec3,
    pub size_px: [u32; 2],
    /// Linear RGB clear colour.
    pub background: [f32; 3],
    pub batch: Batch,
}

#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct FrameUniform {
    clip_from_base: [[f32; 4]; 4],
    eye: [f32; 4],
    light_dir: [f32; 4],
    /// Linear RGB, drawn behind the scene when it goes straight into egui's pass.
    background: [f32; 4],
}

#[derive(Debug)]
struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
}

impl GpuMesh {
    fn new(device: &wgpu::Device, label: &str, mesh: &Mesh) -> Self {
        use wgpu::util::DeviceExt as _;
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        // Pad to an even count: buffer sizes must be multiples of 4 bytes.
        let mut indices = mesh.indices.clone();
        if indices.len() % 2 == 1 {
            indices.push(0);
        }
        let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(&indices),
            usage: wgpu::BufferUsages::INDEX,
        });
        Self {
            vertices,
            indices: index_buffer,
            index_count: mesh.indices.len() as u32,
        }
    }
}

/// A vertex buffer that grows (never shrinks) to fit what is written to it.
#[derive(Debug)]
struct GrowingBuffer {
    label: &'static str,
    buffer: wgpu::Buffer,
    capacity: u64,
}

impl GrowingBuffer {
    fn new(device: &wgpu::Device, label: &'static str, capacity: u64) -> Self {
        Self {
            label,
            buffer: Self::create(device, label, capacity),
            capacity,
        }
    }

    fn create(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let needed = bytes.len() as u64;
        if needed == 0 {
            return;
        }
        if needed > self.capacity {
            self.capacity = needed.next_power_of_two();
            self.buffer = Self::create(device, self.label, self.capacity);
        }
        queue.write_buffer(&self.buffer, 0, bytes);
    }
}

/// The offscreen render target, recreated when the view changes size.
#[derive(Debug)]
struct Target {
    size_px: [u32; 2],
    /// Multisampled colour, if MSAA is on.
    msaa: Option<wgpu::TextureView>,
    /// Single-sampled colour the blit samples.
    resolved: wgpu::TextureView,
    depth: wgpu::TextureView,
    blit_bind_group: wgpu::BindGroup,
}

/// Where the scene is drawn.
#[derive(Debug)]
#[allow(clippy::large_enum_variant)] // one value per renderer, made once
enum Output {
    /// Into its own (multisampled) target, then copied into egui's pass.
    Offscreen {
        blit_pipeline: wgpu::RenderPipeline,
        blit_layout: wgpu::BindGroupLayout,
        sampler: wgpu::Sampler,
        target: Option<Target>,
    },
    /// Into egui's pass, over a background the view paints itself.
    Direct {
        background_pipeline: wgpu::RenderPipeline,
    },
}

/// Byte ranges of this frame's instance groups inside the instance buffer.
#[derive(Clone, Copy, Debug, Default)]
struct Draws {
    spheres: (u64, u32),
    cylinders: (u64, u32),
    cubes: (u64, u32),
    line_vertices: u32,
}

/// All GPU resources of the 3D view.
#[derive(Debug)]
pub struct Renderer3d {
    solid_pipeline: wgpu::RenderPipeline,
    line_pipeline: wgpu::RenderPipeline,
    output: Output,
    uniform_buffer: wgpu::Buffer,
    uniform_bind_group: wgpu::BindGroup,
    sphere: GpuMesh,
    cylinder: GpuMesh,
    cube: GpuMesh,
    instances: GrowingBuffer,
    lines: GrowingBuffer,
    /// What `prepare` uploaded for this frame.
    draws: Draws,
    sample_count: u32,
}

fn vertex_layouts() -> [wgpu::VertexBufferLayout<'static>; 2] {
    const MESH_ATTRS: [wgpu::VertexAttribute; 2] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3];
    const INSTANCE_ATTRS: [wgpu::VertexAttribute; 8] = wgpu::vertex_attr_array![
        2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Float32x4,
        6 => Float32x4, 7 => Float32x4, 8 => Float32x4, 9 => Float32x4,
    ];
    [
        wgpu::VertexBufferLayout {
            array_stride: size_of::<MeshVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &MESH_ATTRS,
        },
        wgpu::VertexBufferLayout {
            array_stride: size_of::<SolidInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &INSTANCE_ATTRS,
        },
    ]
}

fn supports_msaa(adapter: &wgpu::Adapter, samples: u32) -> bool {
    let color = adapter.get_texture_format_features(COLOR_FORMAT).flags;
    let depth = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
    color.sample_count_supported(samples)
        && color.contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
        && depth.sample_count_supported(samples)
}

/// Software rasterisers (SwiftShader, llvmpipe, lavapipe) run on the CPU, where 4× MSAA
/// multiplies the cost of every frame; they draw without it.
fn is_software(adapter: &wgpu::Adapter) -> bool {
    let info = adapter.get_info();
    let name = info.name.to_lowercase();
    info.device_type == wgpu::DeviceType::Cpu
        || ["swiftshader", "llvmpipe", "lavapipe", "software"]
            .iter()
            .any(|n| name.contains(n))
}

impl Renderer3d {
    /// Builds pipelines and static meshes. `target_format` and `egui_depth` are the colour and
    /// depth formats of egui's render pass (which has one sample).
    pub fn new(
        device: &wgpu::Device,
        adapter: &wgpu::Adapter,
        target_format: wgpu::TextureFormat,
        egui_depth: Option<wgpu::TextureFormat>,
    ) -> Self {
        let sample_count = if !is_software(adapter) && supports_msaa(adapter, WANTED_SAMPLES) {
            WANTED_SAMPLES
        } else {
            1
        };
        // Without MSAA the offscreen target would only add a clear and a copy of the whole view.
        let direct_depth = egui_depth.filter(|_| sample_count == 1);
        let (color_format, depth_format) = match direct_depth {
            Some(depth) => (target_format, depth),
            None => (COLOR_FORMAT, DEPTH_FORMAT),
        };
        // Lighting is done in linear space; a non-sRGB target (egui's preference) stores gamma.
        let constants: &[(&str, f64)] = if color_format.is_srgb() {
            &[]
        } else {
            &[("ENCODE_GAMMA", 1.0)]
        };
        let compilation_options = wgpu::PipelineCompilationOptions {
            constants,
            ..Default::default()
        };
        let scene_shader = device.create_shader_module(wgpu::include_wgsl!("scene.wgsl"));

        let uniform_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view3d_uniform_layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<FrameUniform>() as u64),
                },
                count: None,
            }],
        });
        let uniform_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view3d_uniforms"),
            size: size_of::<FrameUniform>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let uniform_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view3d_uniform_bind_group"),
            layout: &uniform_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform_buffer.as_entire_binding(),
            }],
        });
        let scene_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("view3d_scene_layout"),
            bind_group_layouts: &[Some(&uniform_layout)],
            immediate_size: 0,
        });

        let depth_stencil = Some(wgpu::DepthStencilState {
            format: depth_format,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Less),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        });
        let multisample = wgpu::MultisampleState {
            count: sample_count,
            mask: !0,
            alpha_to_coverage_enabled: false,
        };
        let [mesh_layout, instance_layout] = vertex_layouts();
        let solid_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("view3d_solids"),
            layout: Some(&scene_layout),
            vertex: wgpu::VertexState {
                module: &scene_shader,
                entry_point: Some("vs_solid"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[Some(mesh_layout), Some(instance_layout)],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: depth_stencil.clone(),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &scene_shader,
                entry_point: Some("fs_solid"),
                compilation_options: compilation_options.clone(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: color_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });

        const LINE_ATTRS: [wgpu::VertexAttribute; 2] =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let line_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("view3d_lines"),
            layout: Some(&scene_layout),
            vertex: wgpu::VertexState {
                module: &scene_shader,
                entry_point: Some("vs_line"),
                compilation_options: wgpu::PipelineCompilationOptions::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: size_of::<LineVertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &LINE_ATTRS,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::LineList,
                ..Default::default()
            },
            depth_stencil: depth_stencil.clone().map(|d| wgpu::DepthStencilState {
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                ..d
            }),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &scene_shader,
                entry_point: Some("fs_line"),
                compilation_options: compilation_options.clone(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: color_format,
                    blend: Some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });

        let output = match direct_depth {
            Some(depth) => Output::Direct {
                background_pipeline: device.create_render_pipeline(
                    &wgpu::RenderPipelineDescriptor {
                        label: Some("view3d_background"),
                        layout: Some(&scene_layout),
                        vertex: wgpu::VertexState {
                            module: &scene_shader,
                            entry_point: Some("vs_background"),
                            compilation_options: wgpu::PipelineCompilationOptions::default(),
                            buffers: &[],
                        },
                        primitive: wgpu::PrimitiveState::default(),
                        depth_stencil: Some(depth_ignored(depth)),
                        multisample: wgpu::MultisampleState::default(),
                        fragment: Some(wgpu::FragmentState {
                            module: &scene_shader,
                            entry_point: Some("fs_background"),
                            compilation_options,
                            targets: &[Some(wgpu::ColorTargetState {
                                format: target_format,
                                blend: None,
                                write_mask: wgpu::ColorWrites::ALL,
                            })],
                        }),
                        multiview_mask: None,
                        cache: None,
                    },
                ),
            },
            None => offscreen_output(device, target_format, egui_depth),
        };

        let instance_size = size_of::<SolidInstance>() as u64;
        let line_size = size_of::<LineVertex>() as u64;
        Self {
            solid_pipeline,
            line_pipeline,
            output,
            uniform_buffer,
            uniform_bind_group,
            sphere: GpuMesh::new(device, "view3d_sphere", &mesh::unit_sphere(12, 24)),
            cylinder: GpuMesh::new(device, "view3d_cylinder", &mesh::unit_cylinder(24)),
            cube: GpuMesh::new(device, "view3d_cube", &mesh::unit_cube()),
            instances: GrowingBuffer::new(device, "view3d_instances", 256 * instance_size),
            lines: GrowingBuffer::new(device, "view3d_lines", 4096 * line_size),
            draws: Draws::default(),
            sample_count,
        }
    }

    /// MSAA sample count in use (4 where supported, else 1).
    pub fn sample_count(&self) -> u32 {
        self.sample_count
    }

    /// Uploads this frame's data and, drawing offscreen, renders the scene into the target.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        input: &FrameInput,
    ) {
        let light_dir = Vec3::new(0.45, -0.35, 0.82).normalize();
        let [r, g, b] = input.background;
        let uniform = FrameUniform {
            clip_from_base: input.clip_from_base.to_cols_array_2d(),
            eye: input.eye.extend(1.0).to_array(),
            light_dir: light_dir.extend(0.0).to_array(),
            background: [r, g, b, 1.0],
        };
        queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&uniform));

        let batch = &input.batch;
        let stride = size_of::<SolidInstance>() as u64;
        let mut all =
            Vec::with_capacity(batch.spheres.len() + batch.cylinders.len() + batch.cubes.len());
        let mut group = |items: &[SolidInstance]| {
            let start = all.len() as u64 * stride;
            all.extend_from_slice(items);
            (start, items.len() as u32)
        };
        self.draws = Draws {
            spheres: group(&batch.spheres),
            cylinders: group(&batch.cylinders),
            cubes: group(&batch.cubes),
            line_vertices: batch.lines.len() as u32,
        };
        self.instances
            .write(device, queue, bytemuck::cast_slice(&all));
        self.lines
            .write(device, queue, bytemuck::cast_slice(&batch.lines));

        let Output::Offscreen {
            blit_layout,
            sampler,
            target,
            ..
        } = &mut self.output
        else {
            return;
        };
        let max_side = device.limits().max_texture_dimension_2d;
        let size_px = input.size_px.map(|s| s.clamp(1, max_side));
        if target.as_ref().is_none_or(|t| t.size_px != size_px) {
            *target = Some(Target::new(
                device,
                blit_layout,
                sampler,
                size_px,
                self.sample_count,
            ));
        }
        let Some(target) = target.as_ref() else {
            return;
        };
        let (view, resolve_target) = match &target.msaa {
            Some(msaa) => (msaa, Some(&target.resolved)),
            None => (&target.resolved, None),
        };
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("view3d_scene_pass"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: f64::from(r),
                            g: f64::from(g),
                            b: f64::from(b),
                            a: 1.0,
                        }),
                        store: if resolve_target.is_some() {
                            wgpu::StoreOp::Discard
                        } else {
                            wgpu::StoreOp::Store
                        },
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            })
            .forget_lifetime();
        self.draw_scene(&mut pass);
    }

    /// Solids, then lines (the pass's viewport is the view).
    fn draw_scene(&self, pass: &mut wgpu::RenderPass<'static>) {
        let draws = self.draws;
        let stride = size_of::<SolidInstance>() as u64;
        pass.set_bind_group(0, &self.uniform_bind_group, &[]);
        pass.set_pipeline(&self.solid_pipeline);
        for (mesh, (offset, count)) in [
            (&self.sphere, draws.spheres),
            (&self.cylinder, draws.cylinders),
            (&self.cube, draws.cubes),
        ] {
            if count == 0 {
                continue;
            }
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(
                1,
                self.instances
                    .buffer
                    .slice(offset..offset + u64::from(count) * stride),
            );
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint16);
            // Instances start at 0 within the bound slice: WebGL2 has no base instance.
            pass.draw_indexed(0..mesh.index_count, 0, 0..count);
        }

        if draws.line_vertices > 0 {
            pass.set_pipeline(&self.line_pipeline);
            let bytes = u64::from(draws.line_vertices) * size_of::<LineVertex>() as u64;
            pass.set_vertex_buffer(0, self.lines.buffer.slice(..bytes));
            pass.draw(0..draws.line_vertices, 0..1);
        }
    }

    /// Puts the view into egui's pass (its viewport is the widget's rect): the offscreen image,
    /// or the background and the scene themselves.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'static>) {
        match &self.output {
            Output::Offscreen {
                blit_pipeline,
                target: Some(target),
                ..
            } => {
                pass.set_pipeline(blit_pipeline);
                pass.set_bind_group(0, &target.blit_bind_group, &[]);
                pass.draw(0..3, 0..1);
            }
            Output::Offscreen { target: None, .. } => {}
            Output::Direct {
                background_pipeline,
            } => {
                pass.set_bind_group(0, &self.uniform_bind_group, &[]);
                pass.set_pipeline(background_pipeline);
                pass.draw(0..3, 0..1);
                self.draw_scene(pass);
            }
        }
    }
}

/// Depth state of a pipeline drawn in egui's pass that must neither test nor write depth.
fn depth_ignored(format: wgpu::TextureFormat) -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format,
        depth_write_enabled: Some(false),
        depth_compare: Some(wgpu::CompareFunction::Always),
        stencil: wgpu::StencilState::default(),
        bias: wgpu::DepthBiasState::default(),
    }
}

/// The offscreen output: the pipeline copying the image into egui's pass, and what it binds.
fn offscreen_output(
    device: &wgpu::Device,
    target_format: wgpu::TextureFormat,
    egui_depth: Option<wgpu::TextureFormat>,
) -> Output {
    let blit_shader = device.create_shader_module(wgpu::include_wgsl!("blit.wgsl"));
    let blit_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("view3d_blit_layout"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    });
    let blit_pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("view3d_blit_pipeline_layout"),
        bind_group_layouts: &[Some(&blit_layout)],
        immediate_size: 0,
    });
    let blit_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("view3d_blit"),
        layout: Some(&blit_pipeline_layout),
        vertex: wgpu::VertexState {
            module: &blit_shader,
            entry_point: Some("vs_blit"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        // Must match egui's own pass: one sample, and its depth buffer if it has one.
        depth_stencil: egui_depth.map(depth_ignored),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &blit_shader,
            entry_point: Some(if target_format.is_srgb() {
                "fs_blit_linear"
            } else {
                "fs_blit_gamma"
            }),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: target_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("view3d_blit_sampler"),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    Output::Offscreen {
        blit_pipeline,
        blit_layout,
        sampler,
        target: None,
    }
}

impl Target {
    fn new(
        device: &wgpu::Device,
        blit_layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
        size_px: [u32; 2],
        sample_count: u32,
    ) -> Self {
        let size = wgpu::Extent3d {
            width: size_px[0],
            height: size_px[1],
            depth_or_array_layers: 1,
        };
        let texture = |label: &str, format, samples, usage| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage,
                    view_formats: &[],
                })
                .create_view(&wgpu::TextureViewDescriptor::default())
        };
        let attachment = wgpu::TextureUsages::RENDER_ATTACHMENT;
        let resolved = texture(
            "view3d_color",
            COLOR_FORMAT,
            1,
            attachment | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let msaa = (sample_count > 1)
            .then(|| texture("view3d_color_msaa", COLOR_FORMAT, sample_count, attachment));
        let depth = texture("view3d_depth", DEPTH_FORMAT, sample_count, attachment);
        let blit_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view3d_blit_bind_group"),
            layout: blit_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&resolved),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
            ],
        });
        Self {
            size_px,
            msaa,
            resolved,
            depth,
            blit_bind_group,
        }
    }
}
