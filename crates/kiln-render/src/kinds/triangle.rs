//! A pass that draws one screen-covering triangle (blit, fullscreen, sky): its pipeline,
//! with no vertex buffers and one unblended target per color attachment, and its frame.

use crate::attachments::RenderTarget;
use crate::commands::{Command, Commands};
use crate::pass::{PassImpl, RecordContext};
use kiln_graph::plan::PlannedPass;

/// The pipeline, its bind groups by index, and the planned attachments.
pub struct ScreenTriangle {
    pub pipeline: wgpu::RenderPipeline,
    pub groups: Vec<(u32, wgpu::BindGroup)>,
    pub target: RenderTarget,
    /// A generic shader that reads the view group (`@group(3)`).
    pub uses_view: bool,
}

impl PassImpl for ScreenTriangle {
    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        out.begin_render(&pass.name, &self.target);
        out.push(Command::RenderPipeline(&self.pipeline));
        for (index, group) in &self.groups {
            out.push(Command::BindGroup(*index, group));
        }
        super::generic_bindings::bind_view_group(self.uses_view, frame, out);
        out.push(Command::Draw {
            vertices: 0..3,
            instances: 0..1,
        });
    }
}

pub struct Stage<'a> {
    pub module: &'a wgpu::ShaderModule,
    pub entry: &'a str,
}

pub fn triangle_pipeline(
    device: &wgpu::Device,
    label: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    vertex: Stage<'_>,
    fragment: Stage<'_>,
    color_formats: &[wgpu::TextureFormat],
    depth_stencil: Option<wgpu::DepthStencilState>,
) -> wgpu::RenderPipeline {
    blended_triangle_pipeline(
        device,
        label,
        layouts,
        vertex,
        fragment,
        color_formats,
        depth_stencil,
        None,
    )
}

/// `triangle_pipeline` whose targets blend with `blend`.
#[allow(clippy::too_many_arguments)]
pub fn blended_triangle_pipeline(
    device: &wgpu::Device,
    label: &str,
    layouts: &[Option<&wgpu::BindGroupLayout>],
    vertex: Stage<'_>,
    fragment: Stage<'_>,
    color_formats: &[wgpu::TextureFormat],
    depth_stencil: Option<wgpu::DepthStencilState>,
    blend: Option<wgpu::BlendState>,
) -> wgpu::RenderPipeline {
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: layouts,
        immediate_size: 0,
    });
    let targets: Vec<Option<wgpu::ColorTargetState>> = color_formats
        .iter()
        .map(|f| {
            Some(wgpu::ColorTargetState {
                format: *f,
                blend,
                write_mask: wgpu::ColorWrites::ALL,
            })
        })
        .collect();
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: vertex.module,
            entry_point: Some(vertex.entry),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: fragment.module,
            entry_point: Some(fragment.entry),
            compilation_options: Default::default(),
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}
