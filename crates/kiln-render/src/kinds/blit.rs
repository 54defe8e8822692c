//! `blit`: draw one sampled texture into a color attachment, scaling and converting format.

use super::triangle::{Stage, triangle_pipeline};
use crate::attachments::RenderTarget;
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, PassImpl};
use crate::resources::Bound;
use kiln_graph::compile::validate::ParamValue;
use kiln_graph::desc::Access;
use kiln_graph::plan::PlannedPass;

const SHADER: &str = r#"
@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var src_sampler: sampler;

struct Out { @builtin(position) position: vec4<f32>, @location(0) uv: vec2<f32> };

// One triangle covering the screen; uv (0,0) is the top left.
@vertex fn vs(@builtin(vertex_index) i: u32) -> Out {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return Out(vec4<f32>(uv * vec2<f32>(2.0, -2.0) + vec2<f32>(-1.0, 1.0), 0.0, 1.0), uv);
}

@fragment fn fs(v: Out) -> @location(0) vec4<f32> {
    return textureSampleLevel(src, src_sampler, v.uv, 0.0);
}
"#;

struct Blit {
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
    target: RenderTarget,
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let device = &ctx.gpu.device;
    let src = pass
        .accesses
        .iter()
        .find(|a| matches!(a.access, Access::Sampled(_)))
        .ok_or("a blit samples one texture")?;
    let Some(Bound::Texture {
        view: src_view,
        texture: src_texture,
    }) = ctx.resource(&src.resource)
    else {
        return Err(format!("`{}` is not a texture", src.resource));
    };
    let filterable = src_texture
        .format()
        .guaranteed_format_features(device.features())
        .flags
        .contains(wgpu::TextureFormatFeatureFlags::FILTERABLE);
    let linear = pass
        .params
        .iter()
        .any(|(n, v)| n == "linear" && *v == ParamValue::Bool(true))
        && filterable;
    let filter = if linear {
        wgpu::FilterMode::Linear
    } else {
        wgpu::FilterMode::Nearest
    };
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("kiln blit"),
        mag_filter: filter,
        min_filter: filter,
        ..Default::default()
    });
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("kiln blit"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: linear },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(if linear {
                    wgpu::SamplerBindingType::Filtering
                } else {
                    wgpu::SamplerBindingType::NonFiltering
                }),
                count: None,
            },
        ],
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kiln blit"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(src_view),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Sampler(&sampler),
            },
        ],
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("kiln blit"),
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let targets = ctx.render_target(pass);
    let pipeline = triangle_pipeline(
        device,
        &pass.name,
        &[Some(&layout)],
        Stage {
            module: &module,
            entry: "vs",
        },
        Stage {
            module: &module,
            entry: "fs",
        },
        &targets.color_formats,
        None,
    );
    Ok(Box::new(Blit {
        pipeline,
        bind_group,
        target: targets,
    }))
}

impl PassImpl for Blit {
    fn record<'a>(&'a self, pass: &'a PlannedPass, out: &mut Commands<'a>) {
        out.push(Command::BeginRender {
            label: &pass.name,
            target: &self.target,
            stamps: Default::default(),
        });
        out.push(Command::RenderPipeline(&self.pipeline));
        out.push(Command::BindGroup(0, &self.bind_group));
        out.push(Command::Draw {
            vertices: 0..3,
            instances: 0..1,
        });
    }
}
