//! Preview conversion: any texture of a plan drawn into an `Rgba8Unorm` texture that a UI
//! (egui) can show, with an exposure, a channel choice, a range of values mapped to black
//! and white, and an optional sRGB encoding. Texels are read with `textureLoad` (no
//! sampler), so one pipeline per sample type reads every format: float (filterable or
//! not), depth, unsigned and signed integers, each from a 2D (layer 0) or 3D (slice 0)
//! texture.
//!
//! A texel's value `v` is what the shader reads: sRGB formats decoded to linear, integers
//! as they are, one channel as (r, r, r, 1), two as (r, g, 0, 1), depth as (d, d, d, 1).
//! Each shown channel `c` (r, g and b for `Channel::Rgb`; the one channel, as grey,
//! otherwise) becomes `clamp((c * 2^exposure_ev - low) / (high - low), 0, 1)`, then the
//! sRGB transfer function when `srgb_encode` is set; alpha is written as 1, so the preview
//! is opaque (alpha is seen through `Channel::A`).

/// Which of a texel's channels the preview shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    Rgb,
    R,
    G,
    B,
    A,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreviewSettings {
    /// Every shown value is multiplied by 2^exposure_ev before the range is applied.
    pub exposure_ev: f32,
    pub channel: Channel,
    /// The values shown as 0 and as 1; values outside are clamped.
    pub range: (f32, f32),
    /// Apply the sRGB transfer function to the mapped value, as a display expects of
    /// linear values.
    pub srgb_encode: bool,
}

impl PreviewSettings {
    /// What a texture of `format` is first shown with:
    /// - depth: its value as-is over [0, 1], sRGB-encoded. The range covers both reversed-Z
    ///   depth (cleared to 0, far surfaces near 0) and forward-Z shadow maps (cleared to 1).
    ///   Reversed-Z depth is near / distance, so most of a scene is small (the courtyard's
    ///   surfaces at 160x90: 0.0032 to 0.0136, 1 to 3 of 255 shown linear); the sRGB curve's
    ///   steep start shows them as 11 to 31, readable without a range tied to one near
    ///   plane (`tests/capture.rs` prints these figures).
    /// - sRGB formats: [0, 1], encoded, so the preview shows the stored bytes.
    /// - float formats of three or four channels (scene-linear colour): [0, 1], encoded.
    /// - other float and unorm formats (data: normals, AO, linear depth): [0, 1], linear.
    /// - snorm formats: [-1, 1], linear.
    /// - integer formats of 8 or 16-bit channels: their whole range, linear; of 32-bit
    ///   channels, [0, 65535] (signed: [-32768, 32767]), since the whole range would show
    ///   every count and index below millions as black.
    pub fn default_for(format: wgpu::TextureFormat) -> PreviewSettings {
        let flat = |range, srgb_encode| PreviewSettings {
            exposure_ev: 0.0,
            channel: Channel::Rgb,
            range,
            srgb_encode,
        };
        let bits = format
            .block_copy_size(None)
            .map_or(8, |bytes| bytes * 8 / u32::from(format.components().max(1)));
        match kind_of(format) {
            Some(Kind::Depth) => flat((0.0, 1.0), true),
            Some(Kind::Uint) => {
                let high = if bits >= 32 {
                    65535.0
                } else {
                    ((1u64 << bits) - 1) as f32
                };
                flat((0.0, high), false)
            }
            Some(Kind::Sint) => {
                let half = 1u64 << (bits.min(16) - 1);
                flat((-(half as f32), (half - 1) as f32), false)
            }
            _ if format.is_srgb() => flat((0.0, 1.0), true),
            _ if is_snorm(format) => flat((-1.0, 1.0), false),
            _ if is_float(format) && format.components() >= 3 => flat((0.0, 1.0), true),
            _ => flat((0.0, 1.0), false),
        }
    }
}

fn is_snorm(format: wgpu::TextureFormat) -> bool {
    use wgpu::TextureFormat as F;
    matches!(
        format,
        F::R8Snorm
            | F::Rg8Snorm
            | F::Rgba8Snorm
            | F::R16Snorm
            | F::Rg16Snorm
            | F::Rgba16Snorm
            | F::Bc4RSnorm
            | F::Bc5RgSnorm
            | F::EacR11Snorm
            | F::EacRg11Snorm
    )
}

/// Float formats that are not depth: values beyond [0, 1] are stored as they are.
fn is_float(format: wgpu::TextureFormat) -> bool {
    use wgpu::TextureFormat as F;
    matches!(
        format,
        F::R16Float
            | F::Rg16Float
            | F::Rgba16Float
            | F::R32Float
            | F::Rg32Float
            | F::Rgba32Float
            | F::Rg11b10Ufloat
            | F::Rgb9e5Ufloat
            | F::Bc6hRgbUfloat
            | F::Bc6hRgbFloat
    )
}

/// The sample type a format is read with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Float,
    Depth,
    Uint,
    Sint,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Dim {
    D2,
    D3,
}

/// The aspect a preview reads: the depth of a depth-stencil format, the stencil of a
/// stencil-only one.
fn aspect_of(format: wgpu::TextureFormat) -> wgpu::TextureAspect {
    if format.has_depth_aspect() {
        wgpu::TextureAspect::DepthOnly
    } else if format.has_stencil_aspect() {
        wgpu::TextureAspect::StencilOnly
    } else {
        wgpu::TextureAspect::All
    }
}

fn kind_of(format: wgpu::TextureFormat) -> Option<Kind> {
    Some(match format.sample_type(Some(aspect_of(format)), None)? {
        wgpu::TextureSampleType::Float { .. } => Kind::Float,
        wgpu::TextureSampleType::Depth => Kind::Depth,
        wgpu::TextureSampleType::Uint => Kind::Uint,
        wgpu::TextureSampleType::Sint => Kind::Sint,
    })
}

const SHADER: &str = r#"
struct Settings {
    scale: f32,
    low: f32,
    high: f32,
    channel: u32,
    srgb: u32,
    broadcast: u32,
    target_size: vec2<f32>,
};

@group(0) @binding(0) var source: SOURCE_TYPE;
@group(0) @binding(1) var<uniform> settings: Settings;

// One triangle covering the target.
@vertex fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(uv * vec2<f32>(2.0, -2.0) + vec2<f32>(-1.0, 1.0), 0.0, 1.0);
}

fn load(texel: vec2<i32>) -> vec4<f32> {
    return LOAD;
}

fn srgb(c: vec3<f32>) -> vec3<f32> {
    let low = c * 12.92;
    let high = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(high, low, c <= vec3<f32>(0.0031308));
}

@fragment fn fs(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    // Nearest texel: the target may be larger or smaller than the source.
    let size = vec2<f32>(textureDimensions(source).xy);
    let texel = vec2<i32>(min(floor(position.xy * size / settings.target_size), size - 1.0));
    var v = load(texel);
    if settings.broadcast != 0u {
        v = vec4<f32>(v.r, v.r, v.r, v.a);
    }
    var shown: vec3<f32>;
    switch settings.channel {
        case 1u: { shown = vec3<f32>(v.r); }
        case 2u: { shown = vec3<f32>(v.g); }
        case 3u: { shown = vec3<f32>(v.b); }
        case 4u: { shown = vec3<f32>(v.a); }
        default: { shown = v.rgb; }
    }
    let mapped = clamp(
        (shown * settings.scale - settings.low) / (settings.high - settings.low),
        vec3<f32>(0.0),
        vec3<f32>(1.0),
    );
    return vec4<f32>(select(mapped, srgb(mapped), settings.srgb != 0u), 1.0);
}
"#;

/// The WGSL of the pipeline for one sample type and dimension.
fn shader_source(kind: Kind, dim: Dim) -> String {
    let (ty, load) = match (kind, dim) {
        (Kind::Float, Dim::D2) => ("texture_2d<f32>", "textureLoad(source, texel, 0)"),
        (Kind::Float, Dim::D3) => (
            "texture_3d<f32>",
            "textureLoad(source, vec3<i32>(texel, 0), 0)",
        ),
        (Kind::Depth, _) => (
            "texture_depth_2d",
            "vec4<f32>(vec3<f32>(textureLoad(source, texel, 0)), 1.0)",
        ),
        (Kind::Uint, Dim::D2) => (
            "texture_2d<u32>",
            "vec4<f32>(textureLoad(source, texel, 0))",
        ),
        (Kind::Uint, Dim::D3) => (
            "texture_3d<u32>",
            "vec4<f32>(textureLoad(source, vec3<i32>(texel, 0), 0))",
        ),
        (Kind::Sint, Dim::D2) => (
            "texture_2d<i32>",
            "vec4<f32>(textureLoad(source, texel, 0))",
        ),
        (Kind::Sint, Dim::D3) => (
            "texture_3d<i32>",
            "vec4<f32>(textureLoad(source, vec3<i32>(texel, 0), 0))",
        ),
    };
    SHADER.replace("SOURCE_TYPE", ty).replace("LOAD", load)
}

struct Variant {
    kind: Kind,
    dim: Dim,
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::RenderPipeline,
}

/// The preview's pipelines, one per sample type and dimension, made once per device.
pub struct Preview {
    variants: Vec<Variant>,
}

/// The format every preview target has.
pub const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

fn variant(device: &wgpu::Device, kind: Kind, dim: Dim) -> Variant {
    let sample_type = match kind {
        Kind::Float => wgpu::TextureSampleType::Float { filterable: false },
        Kind::Depth => wgpu::TextureSampleType::Depth,
        Kind::Uint => wgpu::TextureSampleType::Uint,
        Kind::Sint => wgpu::TextureSampleType::Sint,
    };
    let view_dimension = match dim {
        Dim::D2 => wgpu::TextureViewDimension::D2,
        Dim::D3 => wgpu::TextureViewDimension::D3,
    };
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("kiln preview"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type,
                    view_dimension,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            },
        ],
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("kiln preview"),
        source: wgpu::ShaderSource::Wgsl(shader_source(kind, dim).into()),
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("kiln preview"),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("kiln preview"),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: TARGET_FORMAT,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    });
    Variant {
        kind,
        dim,
        layout,
        pipeline,
    }
}

impl Preview {
    pub fn new(device: &wgpu::Device) -> Preview {
        let mut variants = Vec::new();
        for kind in [Kind::Float, Kind::Depth, Kind::Uint, Kind::Sint] {
            variants.push(variant(device, kind, Dim::D2));
            // Depth textures are never 3D.
            if kind != Kind::Depth {
                variants.push(variant(device, kind, Dim::D3));
            }
        }
        Preview { variants }
    }

    /// Draw mip 0 (layer or slice 0) of `source` into `target`, a view of mip 0 of an
    /// `Rgba8Unorm` texture with `RENDER_ATTACHMENT`, with `settings`. Each target pixel
    /// shows the nearest source texel, so a target of the source's size shows every texel
    /// once. `source` needs `TEXTURE_BINDING`; multisampled textures are refused.
    pub fn convert(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        source: &wgpu::Texture,
        settings: &PreviewSettings,
        target: &wgpu::TextureView,
    ) -> Result<(), String> {
        let format = source.format();
        let target_texture = target.texture();
        if target_texture.format() != TARGET_FORMAT {
            return Err(format!(
                "the preview target is {:?}; it must be {TARGET_FORMAT:?}",
                target_texture.format()
            ));
        }
        if source.sample_count() > 1 {
            return Err("a multisampled texture cannot be previewed".into());
        }
        let kind =
            kind_of(format).ok_or_else(|| format!("{format:?} textures cannot be previewed"))?;
        let dim = match source.dimension() {
            wgpu::TextureDimension::D3 => Dim::D3,
            wgpu::TextureDimension::D2 => Dim::D2,
            wgpu::TextureDimension::D1 => return Err("1D textures cannot be previewed".into()),
        };
        let v = self
            .variants
            .iter()
            .find(|v| v.kind == kind && v.dim == dim)
            .ok_or_else(|| format!("{format:?} {dim:?} textures cannot be previewed"))?;
        let view = source.create_view(&wgpu::TextureViewDescriptor {
            label: Some("kiln preview source"),
            dimension: Some(match dim {
                Dim::D2 => wgpu::TextureViewDimension::D2,
                Dim::D3 => wgpu::TextureViewDimension::D3,
            }),
            aspect: aspect_of(format),
            base_mip_level: 0,
            mip_level_count: Some(1),
            base_array_layer: 0,
            array_layer_count: Some(1),
            ..Default::default()
        });
        let broadcast = kind != Kind::Depth && format.components() == 1;
        let words: [u32; 8] = [
            settings.exposure_ev.exp2().to_bits(),
            settings.range.0.to_bits(),
            settings.range.1.to_bits(),
            match settings.channel {
                Channel::Rgb => 0,
                Channel::R => 1,
                Channel::G => 2,
                Channel::B => 3,
                Channel::A => 4,
            },
            u32::from(settings.srgb_encode),
            u32::from(broadcast),
            (target_texture.width() as f32).to_bits(),
            (target_texture.height() as f32).to_bits(),
        ];
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        // A buffer per conversion: several previews recorded for one submit each keep
        // their own settings.
        let uniform = wgpu::util::DeviceExt::create_buffer_init(
            device,
            &wgpu::util::BufferInitDescriptor {
                label: Some("kiln preview settings"),
                contents: &bytes,
                usage: wgpu::BufferUsages::UNIFORM,
            },
        );
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kiln preview"),
            layout: &v.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: uniform.as_entire_binding(),
                },
            ],
        });
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("kiln preview"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&v.pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.draw(0..3, 0..1);
        Ok(())
    }
}
