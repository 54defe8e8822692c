//! `blit`: draw one sampled texture into a color attachment, scaling and converting format.

use super::param;
use super::triangle::{ScreenTriangle, Stage, triangle_pipeline};
use crate::bind_groups::layout_and_group;
use crate::pass::{CreateContext, PassImpl};
use crate::resources::Bound;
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
    let linear = param::flag(pass, "linear") && filterable;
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
    let (layout, bind_group) = layout_and_group(
        device,
        "kiln blit",
        wgpu::ShaderStages::FRAGMENT,
        [
            (
                wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: linear },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                wgpu::BindingResource::TextureView(src_view),
            ),
            (
                wgpu::BindingType::Sampler(if linear {
                    wgpu::SamplerBindingType::Filtering
                } else {
                    wgpu::SamplerBindingType::NonFiltering
                }),
                wgpu::BindingResource::Sampler(&sampler),
            ),
        ],
    );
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
    Ok(Box::new(ScreenTriangle {
        pipeline,
        groups: vec![(0, bind_group)],
        target: targets,
        uses_view: false,
    }))
}
