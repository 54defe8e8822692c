//! Where to skin (`cargo bench -p kiln-render --bench skinning_ways`): a compute pre-pass
//! once per pose, or the vertex shader in every pass that draws the mesh. The grid of the
//! `skinning` bench (65,536 vertices on two joints) is drawn `PASSES` times a frame, as
//! `forward_plus` draws a skinned mesh (prepass, four shadow cascades, forward), into a
//! 320x180 colour and depth target showing its normal, each way:
//!
//! - `pre-pass, new pose`: one dispatch poses position and normal, then every pass draws the
//!   posed buffer: an animated mesh, posed every frame;
//! - `pre-pass, same pose`: the draws alone, as when the pose has not changed;
//! - `vertex shader`: every pass blends the joint matrices per vertex as it draws.
//!
//! Every frame writes the joint matrices and waits for the GPU. Before timing, the two ways'
//! frames are read back and must agree, so both do the same work. The shaders are this
//! bench's own, the smallest form of each way (position and normal only, no morph targets);
//! the renderer's pre-pass is `shaders/scene/skinning.wgsl`.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Mat4, Quat, Vec3};
use kiln_render::Gpu;
use kiln_render::wgpu;
use wgpu::util::DeviceExt;

const SIZE: (u32, u32) = (320, 180);
/// 256 x 256 vertices.
const SIDE: u32 = 256;
/// The passes of `forward_plus` that draw a mesh: prepass, four cascades, forward.
const PASSES: usize = 6;
const COLOR: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

const SHADER: &str = r#"
struct Vertex { position: vec4<f32>, normal: vec4<f32> };
struct Influence { joints: vec4<u32>, weights: vec4<f32> };

@group(0) @binding(0) var<uniform> view_projection: mat4x4<f32>;
@group(0) @binding(1) var<storage, read> joints: array<mat4x4<f32>>;

fn blend(j: vec4<u32>, w: vec4<f32>) -> mat4x4<f32> {
    return joints[j.x] * w.x + joints[j.y] * w.y + joints[j.z] * w.z + joints[j.w] * w.w;
}

@group(1) @binding(0) var<storage, read> source: array<Vertex>;
@group(1) @binding(1) var<storage, read> influences: array<Influence>;
@group(1) @binding(2) var<storage, read_write> posed: array<Vertex>;

@compute @workgroup_size(64)
fn pose(@builtin(global_invocation_id) id: vec3<u32>) {
    let v = id.x;
    if v >= arrayLength(&source) {
        return;
    }
    let m = blend(influences[v].joints, influences[v].weights);
    let s = source[v];
    posed[v] = Vertex(m * s.position, vec4<f32>(normalize((m * vec4<f32>(s.normal.xyz, 0.0)).xyz), 0.0));
}

struct Out {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
};

@vertex
fn draw_posed(@location(0) position: vec4<f32>, @location(1) normal: vec4<f32>) -> Out {
    return Out(view_projection * position, normal.xyz);
}

@vertex
fn draw_skinned(
    @location(0) position: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) joint: vec4<u32>,
    @location(3) weight: vec4<f32>,
) -> Out {
    let m = blend(joint, weight);
    let n = normalize((m * vec4<f32>(normal.xyz, 0.0)).xyz);
    return Out(view_projection * (m * position), n);
}

@fragment
fn shade(in: Out) -> @location(0) vec4<f32> {
    return vec4<f32>(normalize(in.normal) * 0.5 + 0.5, 1.0);
}
"#;

fn f32_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn u32_bytes(values: &[u32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// The grid's bind-pose vertices (position, normal; 8 floats each), its influences (4 joint
/// indices, 4 weights: the +x half weighted more and more to joint 1) and triangle indices.
fn grid() -> (Vec<[f32; 8]>, Vec<[u32; 8]>, Vec<u32>) {
    let mut vertices = Vec::new();
    let mut influences = Vec::new();
    for z in 0..SIDE {
        for x in 0..SIDE {
            let p = Vec3::new(
                4.0 * x as f32 / (SIDE - 1) as f32 - 2.0,
                0.0,
                4.0 * z as f32 / (SIDE - 1) as f32 - 2.0,
            );
            vertices.push([p.x, p.y, p.z, 1.0, 0.0, 1.0, 0.0, 0.0]);
            let t = (p.x / 2.0).clamp(0.0, 1.0);
            influences.push([0, 1, 0, 0, (1.0 - t).to_bits(), t.to_bits(), 0, 0]);
        }
    }
    let mut indices = Vec::new();
    for z in 0..SIDE - 1 {
        for x in 0..SIDE - 1 {
            let i = z * SIDE + x;
            indices.extend([i, i + SIDE, i + 1, i + 1, i + SIDE, i + SIDE + 1]);
        }
    }
    (vertices, influences, indices)
}

struct Bench {
    gpu: Gpu,
    joints: wgpu::Buffer,
    view_group: wgpu::BindGroup,
    pose_group: wgpu::BindGroup,
    pose: wgpu::ComputePipeline,
    draw_posed: wgpu::RenderPipeline,
    draw_skinned: wgpu::RenderPipeline,
    bind_pose: wgpu::Buffer,
    influences: wgpu::Buffer,
    posed: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    color: wgpu::Texture,
    depth: wgpu::TextureView,
}

#[derive(Clone, Copy, PartialEq)]
enum Way {
    PrePassNewPose,
    PrePassSamePose,
    VertexShader,
}

impl Bench {
    fn new() -> Bench {
        let gpu = Gpu::headless().expect("a GPU adapter");
        let device = &gpu.device;
        let (vertices, influence_data, index_data) = grid();
        let storage = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage,
            })
        };
        let vertex_and_storage = wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE;
        let bind_pose = storage(
            "bind pose",
            &f32_bytes(vertices.as_flattened()),
            vertex_and_storage,
        );
        let influences = storage(
            "influences",
            &u32_bytes(influence_data.as_flattened()),
            vertex_and_storage,
        );
        let posed = storage(
            "posed",
            &f32_bytes(vertices.as_flattened()),
            vertex_and_storage,
        );
        let indices = storage(
            "indices",
            &u32_bytes(&index_data),
            wgpu::BufferUsages::INDEX,
        );
        let joints = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("joints"),
            size: 2 * 64,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let aspect = SIZE.0 as f32 / SIZE.1 as f32;
        let view_projection = glam::camera::rh::proj::directx::perspective(0.9, aspect, 0.1, 50.0)
            * glam::camera::rh::view::look_at_mat4(Vec3::new(0.0, 4.0, 6.0), Vec3::ZERO, Vec3::Y);
        let view = storage(
            "view",
            &f32_bytes(&view_projection.to_cols_array()),
            wgpu::BufferUsages::UNIFORM,
        );
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("skinning ways"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let visible = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::COMPUTE;
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: visible,
            ty,
            count: None,
        };
        let buffer = |ty| wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let read = wgpu::BufferBindingType::Storage { read_only: true };
        let view_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view and joints"),
            entries: &[
                entry(0, buffer(wgpu::BufferBindingType::Uniform)),
                entry(1, buffer(read)),
            ],
        });
        let pose_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("pose"),
            entries: &[
                entry(0, buffer(read)),
                entry(1, buffer(read)),
                wgpu::BindGroupLayoutEntry {
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ..entry(
                        2,
                        buffer(wgpu::BufferBindingType::Storage { read_only: false }),
                    )
                },
            ],
        });
        let group = |layout, buffers: &[&wgpu::Buffer]| {
            let entries: Vec<wgpu::BindGroupEntry> = buffers
                .iter()
                .enumerate()
                .map(|(i, b)| wgpu::BindGroupEntry {
                    binding: i as u32,
                    resource: b.as_entire_binding(),
                })
                .collect();
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: None,
                layout,
                entries: &entries,
            })
        };
        let view_group = group(&view_layout, &[&view, &joints]);
        let pose_group = group(&pose_layout, &[&bind_pose, &influences, &posed]);
        let pose = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("pose"),
            layout: Some(
                &device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                    label: None,
                    bind_group_layouts: &[Some(&view_layout), Some(&pose_layout)],
                    immediate_size: 0,
                }),
            ),
            module: &module,
            entry_point: Some("pose"),
            compilation_options: Default::default(),
            cache: None,
        });
        let draw_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[Some(&view_layout)],
            immediate_size: 0,
        });
        let vertex_attributes = wgpu::vertex_attr_array![0 => Float32x4, 1 => Float32x4];
        let influence_attributes = wgpu::vertex_attr_array![2 => Uint32x4, 3 => Float32x4];
        let layouts = [
            Some(wgpu::VertexBufferLayout {
                array_stride: 32,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &vertex_attributes,
            }),
            Some(wgpu::VertexBufferLayout {
                array_stride: 32,
                step_mode: wgpu::VertexStepMode::Vertex,
                attributes: &influence_attributes,
            }),
        ];
        let pipeline = |entry: &str, buffers: &[Option<wgpu::VertexBufferLayout>]| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(entry),
                layout: Some(&draw_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    buffers,
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("shade"),
                    compilation_options: Default::default(),
                    targets: &[Some(COLOR.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let draw_posed = pipeline("draw_posed", &layouts[..1]);
        let draw_skinned = pipeline("draw_skinned", &layouts);
        let target = |format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: None,
                size: wgpu::Extent3d {
                    width: SIZE.0,
                    height: SIZE.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = target(
            COLOR,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth =
            target(DEPTH, wgpu::TextureUsages::RENDER_ATTACHMENT).create_view(&Default::default());
        Bench {
            index_count: index_data.len() as u32,
            gpu,
            joints,
            view_group,
            pose_group,
            pose,
            draw_posed,
            draw_skinned,
            bind_pose,
            influences,
            posed,
            indices,
            color,
            depth,
        }
    }

    /// One frame the given way with joint 1 turned by `angle`, waited for.
    fn frame(&self, way: Way, angle: f32) {
        let matrices = [
            Mat4::IDENTITY,
            Mat4::from_quat(Quat::from_rotation_z(angle)),
        ];
        let floats: Vec<f32> = matrices.iter().flat_map(|m| m.to_cols_array()).collect();
        self.gpu
            .queue
            .write_buffer(&self.joints, 0, &f32_bytes(&floats));
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        if way == Way::PrePassNewPose {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.pose);
            pass.set_bind_group(0, &self.view_group, &[]);
            pass.set_bind_group(1, &self.pose_group, &[]);
            pass.dispatch_workgroups((SIDE * SIDE).div_ceil(64), 1, 1);
        }
        let color = self.color.create_view(&Default::default());
        for _ in 0..PASSES {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &color,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_bind_group(0, &self.view_group, &[]);
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            if way == Way::VertexShader {
                pass.set_pipeline(&self.draw_skinned);
                pass.set_vertex_buffer(0, self.bind_pose.slice(..));
                pass.set_vertex_buffer(1, self.influences.slice(..));
            } else {
                pass.set_pipeline(&self.draw_posed);
                pass.set_vertex_buffer(0, self.posed.slice(..));
            }
            pass.draw_indexed(0..self.index_count, 0, 0..1);
        }
        self.gpu.queue.submit([encoder.finish()]);
        let _ = self.gpu.device.poll(wgpu::PollType::wait_indefinitely());
    }

    fn read_color(&self) -> Vec<u8> {
        kiln_render::readback::read_texture(&self.gpu, &self.color)
            .expect("the frame reads back")
            .to_rgba8()
            .expect("an 8-bit frame")
    }
}

fn benches(c: &mut Criterion) {
    let bench = Bench::new();
    // Both ways must draw the same frame, the grid bent at joint 1.
    bench.frame(Way::PrePassNewPose, 0.6);
    let pre_pass = bench.read_color();
    bench.frame(Way::VertexShader, 0.6);
    let vertex = bench.read_color();
    let differing = pre_pass
        .chunks(4)
        .zip(vertex.chunks(4))
        .filter(|(a, b)| a.iter().zip(*b).any(|(x, y)| x.abs_diff(*y) > 1))
        .count();
    assert!(
        differing * 1000 < pre_pass.len() / 4,
        "the two ways differ in {differing} pixels"
    );
    assert!(
        pre_pass.chunks(4).filter(|p| p[..3] != [0, 0, 0]).count() > 1000,
        "the grid is in view"
    );
    let mut group = c.benchmark_group(format!("{PASSES} passes drawing 65536 skinned vertices"));
    for (name, way) in [
        ("pre-pass, new pose", Way::PrePassNewPose),
        ("pre-pass, same pose", Way::PrePassSamePose),
        ("vertex shader", Way::VertexShader),
    ] {
        let mut angle = 0.0f32;
        group.bench_function(name, |b| {
            b.iter(|| {
                angle = if angle > 0.0 { -0.5 } else { 0.5 };
                bench.frame(way, angle)
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = skinning_ways;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(skinning_ways);
