//! What the scene pass kinds share: drawing the scene's primitives with per-view frustum
//! culling, and building their pipelines.

use crate::commands::{Command, Commands};
use crate::frustum::Frustum;
use crate::pass::RecordContext;
use crate::scene_gpu::{GpuScene, vertex_layout};
use crate::view::ViewState;
use kiln_scene::material::AlphaMode;

/// Which primitives a pipeline draws.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum DrawSet {
    Opaque,
    Masked,
    Blended,
}

pub fn in_set(alpha: AlphaMode, set: DrawSet) -> bool {
    matches!(
        (alpha, set),
        (AlphaMode::Opaque, DrawSet::Opaque)
            | (AlphaMode::Mask { .. }, DrawSet::Masked)
            | (AlphaMode::Blend, DrawSet::Blended)
    )
}

pub struct PipelineSpec<'a> {
    pub label: &'a str,
    pub module: &'a wgpu::ShaderModule,
    pub fragment_entry: Option<&'a str>,
    pub layouts: &'a [Option<&'a wgpu::BindGroupLayout>],
    pub color_formats: &'a [wgpu::TextureFormat],
    pub blend: Option<wgpu::BlendState>,
    pub depth_format: Option<wgpu::TextureFormat>,
    pub depth_write: bool,
    pub depth_compare: wgpu::CompareFunction,
    pub cull: Option<wgpu::Face>,
    pub depth_bias: wgpu::DepthBiasState,
    pub unclipped_depth: bool,
}

pub fn pipeline(device: &wgpu::Device, spec: &PipelineSpec<'_>) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(spec.label),
        bind_group_layouts: spec.layouts,
        immediate_size: 0,
    });
    let targets: Vec<Option<wgpu::ColorTargetState>> = spec
        .color_formats
        .iter()
        .map(|f| {
            Some(wgpu::ColorTargetState {
                format: *f,
                blend: spec.blend,
                write_mask: wgpu::ColorWrites::ALL,
            })
        })
        .collect();
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: spec.module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(vertex_layout())],
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: spec.cull,
            unclipped_depth: spec.unclipped_depth,
            ..Default::default()
        },
        depth_stencil: spec.depth_format.map(|format| wgpu::DepthStencilState {
            format,
            depth_write_enabled: Some(spec.depth_write),
            depth_compare: Some(spec.depth_compare),
            stencil: Default::default(),
            bias: spec.depth_bias,
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: spec.fragment_entry.map(|entry| wgpu::FragmentState {
            module: spec.module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Pipelines for one draw set, with and without back-face culling (double-sided materials).
pub struct SetPipelines {
    pub set: DrawSet,
    pub culled: wgpu::RenderPipeline,
    pub double_sided: wgpu::RenderPipeline,
}

/// How a depth-only pass (the prepass, a shadow cascade) draws into its depth target.
pub struct DepthOnly<'a> {
    pub label: &'a str,
    pub depth_format: wgpu::TextureFormat,
    pub compare: wgpu::CompareFunction,
    /// Cull back faces of single-sided materials. Off for shadow casters, where both faces
    /// cast.
    pub cull_back: bool,
    pub bias: wgpu::DepthBiasState,
    pub unclipped: bool,
    /// Also write octahedral view-space normals into a color target of this format.
    pub normals: Option<wgpu::TextureFormat>,
}

/// The opaque and masked pipelines of `scene/prepass.wgsl` for a depth-only pass. Masked
/// sets run the fragment stage that discards at the material's cutoff.
pub fn depth_only_sets(
    device: &wgpu::Device,
    scene: &GpuScene,
    module: &wgpu::ShaderModule,
    spec: &DepthOnly<'_>,
) -> Vec<SetPipelines> {
    let layouts = [Some(&scene.frame_layout), Some(&scene.material_layout)];
    let color_formats: Vec<wgpu::TextureFormat> = spec.normals.into_iter().collect();
    let make = |set: DrawSet, cull: Option<wgpu::Face>| {
        let fragment_entry = match (set, spec.normals.is_some()) {
            (DrawSet::Masked, false) => Some("fs_masked"),
            (DrawSet::Masked, true) => Some("fs_masked_normals"),
            (_, true) => Some("fs_normals"),
            (_, false) => None,
        };
        pipeline(
            device,
            &PipelineSpec {
                label: spec.label,
                module,
                fragment_entry,
                layouts: &layouts,
                color_formats: &color_formats,
                blend: None,
                depth_format: Some(spec.depth_format),
                depth_write: true,
                depth_compare: spec.compare,
                cull,
                depth_bias: spec.bias,
                unclipped_depth: spec.unclipped,
            },
        )
    };
    [DrawSet::Opaque, DrawSet::Masked]
        .into_iter()
        .map(|set| {
            let double_sided = make(set, None);
            // Without culling, single- and double-sided materials share one pipeline.
            let culled = if spec.cull_back {
                make(set, Some(wgpu::Face::Back))
            } else {
                double_sided.clone()
            };
            SetPipelines {
                set,
                culled,
                double_sided,
            }
        })
        .collect()
}

/// Draw every primitive of `set` that the frustum of `clip_from_world` can see.
pub fn draw_set<'a>(
    out: &mut Commands<'a>,
    scene: &'a GpuScene,
    pipelines: &'a SetPipelines,
    frustum: &Frustum,
    order: impl IntoIterator<Item = usize>,
) {
    let mut bound: Option<bool> = None;
    for i in order {
        let d = &scene.draws[i];
        let m = &scene.materials[d.material];
        if !in_set(m.alpha, pipelines.set) || !frustum.intersects_box(d.bounds_min, d.bounds_max) {
            continue;
        }
        if bound != Some(m.double_sided) {
            out.push(Command::RenderPipeline(if m.double_sided {
                &pipelines.double_sided
            } else {
                &pipelines.culled
            }));
            bound = Some(m.double_sided);
        }
        out.push(Command::BindGroup(1, &m.bind_group));
        out.push(Command::VertexBuffer(0, &d.vertices));
        out.push(Command::IndexBuffer(&d.indices, wgpu::IndexFormat::Uint32));
        out.push(Command::DrawIndexed {
            indices: 0..d.index_count,
            instances: d.instance..d.instance + 1,
        });
    }
}

/// Whether the scene's camera uses reversed-Z. Pipelines fix their depth test when they are
/// created, so a frame's view must keep this (`check_depth_direction`).
pub fn reversed_z(scene: &GpuScene) -> bool {
    scene.camera.projection.reversed_z()
}

/// A frame's view may move the camera and change its projection, but not flip the depth
/// direction the pipelines were made for.
pub fn check_depth_direction(created_reversed: bool, view: &ViewState) -> Result<(), String> {
    if view.reversed_z == created_reversed {
        Ok(())
    } else {
        Err(format!(
            "the pipelines were made for {} depth and the view uses {}; re-create the executor",
            if created_reversed {
                "reversed"
            } else {
                "forward"
            },
            if view.reversed_z {
                "reversed"
            } else {
                "forward"
            },
        ))
    }
}

/// The camera's frame bind group and the scene, which every scene pass records with.
pub fn scene_and_view<'a>(
    frame: &RecordContext<'a>,
) -> Option<(&'a GpuScene, &'a wgpu::BindGroup)> {
    Some((frame.scene?, frame.view_group?))
}
