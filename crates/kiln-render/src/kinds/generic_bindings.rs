//! Bind groups of generic passes, built from the shader's checked interface: group 0 holds
//! the pass's resources by position, group 1 its parameter block, group 2 the shared
//! samplers it uses (docs/shader-bindings.md). Defaulted or absent sampled inputs get a 1x1
//! zero texture (a zeroed depth texture for depth bindings), and the parameter block's
//! `has_` flags say so.

use crate::pass::CreateContext;
use crate::resources::Bound;
use kiln_graph::plan::PlannedPass;
use kiln_shader::PassInterface;
use kiln_shader::reflect::{BindingKind, SampleType, StorageTextureAccess, TextureDimension};
use kiln_shader::samplers::{AddressMode, Filter, named_sampler};
use wgpu::util::DeviceExt;

pub struct GenericBindings {
    /// Per group index; `None` for a group the shader does not use.
    pub layouts: Vec<Option<wgpu::BindGroupLayout>>,
    pub groups: Vec<(u32, wgpu::BindGroup)>,
    /// The parameter block, when the shader has one.
    pub params: Option<ParamsBlock>,
    /// A hash of every layout entry, for sharing pipelines between passes whose layouts
    /// are the same.
    pub layout_key: u64,
}

/// A generic pass's parameter uniform, rewritten in place when only its values change.
pub struct ParamsBlock {
    buffer: wgpu::Buffer,
    /// Shader bindings that got a default texture: their `has_` flags stay 0.
    defaulted: Vec<String>,
}

impl ParamsBlock {
    /// Pack the values of `pass` (as the re-checked interface in `ctx` holds them) into the
    /// uniform. False when the layout changed, so the pass must be made anew.
    pub fn rewrite(&self, ctx: &CreateContext<'_>, pass: &PlannedPass) -> bool {
        let Some(params) = ctx
            .shaders
            .of(pass)
            .and_then(|(interface, _)| interface.params.as_ref())
        else {
            return false;
        };
        let bytes = params.pack(&|name| {
            !self.defaulted.iter().any(|d| d == name)
                && !pass.defaulted.iter().any(|d| &**d == name)
        });
        if bytes.len() as u64 != self.buffer.size() {
            return false;
        }
        ctx.gpu.queue.write_buffer(&self.buffer, 0, &bytes);
        true
    }
}

/// Bind the view group (`@group(3)`) for a generic pass whose shader reads it.
pub fn bind_view_group<'a>(
    uses_view: bool,
    frame: &crate::pass::RecordContext<'a>,
    out: &mut crate::commands::Commands<'a>,
) {
    if uses_view && let Some(view) = frame.generic_view {
        out.push(crate::commands::Command::BindGroup(
            kiln_shader::check::VIEW_GROUP,
            view,
        ));
    }
}

/// What `params_changed` answers for a generic pass: its block takes new values in place;
/// a pass without a block has nothing to change.
pub fn rewrite_params(
    block: &Option<ParamsBlock>,
    ctx: &CreateContext<'_>,
    pass: &PlannedPass,
) -> bool {
    match block {
        Some(b) => b.rewrite(ctx, pass),
        None => ctx
            .shaders
            .of(pass)
            .is_some_and(|(i, _)| i.params.is_none()),
    }
}

pub fn view_dimension(d: TextureDimension) -> wgpu::TextureViewDimension {
    match d {
        TextureDimension::D1 => wgpu::TextureViewDimension::D1,
        TextureDimension::D2 => wgpu::TextureViewDimension::D2,
        TextureDimension::D2Array => wgpu::TextureViewDimension::D2Array,
        TextureDimension::D3 => wgpu::TextureViewDimension::D3,
        TextureDimension::Cube => wgpu::TextureViewDimension::Cube,
        TextureDimension::CubeArray => wgpu::TextureViewDimension::CubeArray,
    }
}

pub fn bindings(
    ctx: &CreateContext<'_>,
    pass: &PlannedPass,
    interface: &PassInterface,
    visibility: wgpu::ShaderStages,
) -> Result<GenericBindings, String> {
    let device = &ctx.gpu.device;
    let queue = &ctx.gpu.queue;
    // Group 0: the pass's resources, by binding; defaulted or absent inputs get 1x1 zeros.
    let mut layout0 = Vec::new();
    let mut views: Vec<wgpu::TextureView> = Vec::new();
    let mut buffers: Vec<(u32, wgpu::Buffer, u64, Option<std::num::NonZeroU64>)> = Vec::new();
    let mut texture_bindings: Vec<u32> = Vec::new();
    let mut defaulted = Vec::new();
    for r in &interface.resources {
        let bound = r
            .resource
            .as_deref()
            .filter(|n| !pass.defaulted.iter().any(|d| &**d == *n))
            .and_then(|n| ctx.resource(n));
        let (ty, view) = match (&r.kind, bound) {
            (
                BindingKind::SampledTexture {
                    sample_type,
                    dimension,
                    multisampled,
                },
                bound,
            ) => {
                let filterable = |t: &wgpu::Texture| {
                    t.format()
                        .guaranteed_format_features(device.features())
                        .flags
                        .contains(wgpu::TextureFormatFeatureFlags::FILTERABLE)
                };
                let (sample, view) = match bound {
                    Some(Bound::Texture { texture, view }) => {
                        let s = match sample_type {
                            SampleType::Float => wgpu::TextureSampleType::Float {
                                filterable: filterable(texture),
                            },
                            SampleType::Depth => wgpu::TextureSampleType::Depth,
                            SampleType::Uint => wgpu::TextureSampleType::Uint,
                            SampleType::Sint => wgpu::TextureSampleType::Sint,
                        };
                        (s, view.clone())
                    }
                    _ => {
                        defaulted.push(r.name.clone());
                        let stand_in = |format, texel: &[u8]| {
                            crate::scene_gpu::textures::solid_as(
                                device,
                                queue,
                                &r.name,
                                format,
                                texel,
                                view_dimension(*dimension),
                            )
                        };
                        match sample_type {
                            SampleType::Depth => (
                                wgpu::TextureSampleType::Depth,
                                crate::scene_gpu::textures::blank_depth(
                                    device,
                                    &r.name,
                                    view_dimension(*dimension),
                                ),
                            ),
                            SampleType::Uint => (
                                wgpu::TextureSampleType::Uint,
                                stand_in(wgpu::TextureFormat::R32Uint, &[0; 4]),
                            ),
                            SampleType::Sint => (
                                wgpu::TextureSampleType::Sint,
                                stand_in(wgpu::TextureFormat::R32Sint, &[0; 4]),
                            ),
                            SampleType::Float => (
                                wgpu::TextureSampleType::Float { filterable: true },
                                stand_in(wgpu::TextureFormat::Rgba8Unorm, &[0; 4]),
                            ),
                        }
                    }
                };
                (
                    wgpu::BindingType::Texture {
                        sample_type: sample,
                        view_dimension: view_dimension(*dimension),
                        multisampled: *multisampled,
                    },
                    Some(view),
                )
            }
            (
                BindingKind::StorageTexture {
                    format,
                    access,
                    dimension,
                    ..
                },
                Some(Bound::Texture { texture, .. }),
            ) => {
                let format = kiln_graph::formats::parse_format(format)
                    .ok_or(format!("unknown storage format `{format}`"))?;
                let access = match access {
                    StorageTextureAccess::Read => wgpu::StorageTextureAccess::ReadOnly,
                    StorageTextureAccess::Write => wgpu::StorageTextureAccess::WriteOnly,
                    StorageTextureAccess::ReadWrite => wgpu::StorageTextureAccess::ReadWrite,
                };
                // A storage binding sees one mip level.
                let view = texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some(&r.name),
                    dimension: Some(view_dimension(*dimension)),
                    mip_level_count: Some(1),
                    ..Default::default()
                });
                (
                    wgpu::BindingType::StorageTexture {
                        access,
                        format,
                        view_dimension: view_dimension(*dimension),
                    },
                    Some(view),
                )
            }
            (
                BindingKind::UniformBuffer { .. } | BindingKind::StorageBuffer { .. },
                Some(Bound::Buffer {
                    buffer,
                    offset,
                    size,
                }),
            ) => {
                let ty = match &r.kind {
                    BindingKind::UniformBuffer { .. } => wgpu::BufferBindingType::Uniform,
                    _ => wgpu::BufferBindingType::Storage {
                        read_only: matches!(
                            &r.kind,
                            BindingKind::StorageBuffer {
                                access: kiln_shader::reflect::BufferAccess::Read,
                                ..
                            }
                        ),
                    },
                };
                buffers.push((
                    r.binding,
                    buffer.clone(),
                    offset,
                    std::num::NonZeroU64::new(size),
                ));
                (
                    wgpu::BindingType::Buffer {
                        ty,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    None,
                )
            }
            (kind, _) => {
                return Err(format!(
                    "binding `{}` ({kind:?}) cannot be bound by a generic pass",
                    r.name
                ));
            }
        };
        layout0.push(wgpu::BindGroupLayoutEntry {
            binding: r.binding,
            visibility,
            ty,
            count: None,
        });
        if let Some(v) = view {
            views.push(v);
            texture_bindings.push(r.binding);
        }
    }
    let mut layout_key = std::collections::hash_map::DefaultHasher::new();
    std::hash::Hash::hash(&layout0, &mut layout_key);
    let layout0 = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("generic pass resources"),
        entries: &layout0,
    });
    let mut entries0: Vec<wgpu::BindGroupEntry> = texture_bindings
        .iter()
        .zip(&views)
        .map(|(b, v)| wgpu::BindGroupEntry {
            binding: *b,
            resource: wgpu::BindingResource::TextureView(v),
        })
        .collect();
    for (binding, buffer, offset, size) in &buffers {
        entries0.push(wgpu::BindGroupEntry {
            binding: *binding,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer,
                offset: *offset,
                size: *size,
            }),
        });
    }
    let group0 = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("generic pass resources"),
        layout: &layout0,
        entries: &entries0,
    });

    // Group 1: the parameter block, rewritten when a re-plan changes only its values.
    let mut layouts: Vec<Option<wgpu::BindGroupLayout>> = vec![Some(layout0), None, None];
    let mut groups = vec![(0, group0)];
    let mut block = None;
    if let Some(params) = &interface.params {
        let bytes = params.pack(&|name| {
            !defaulted.iter().any(|d| d == name) && !pass.defaulted.iter().any(|d| &**d == name)
        });
        let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: &bytes,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("params"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: params.binding,
                visibility,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("params"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: params.binding,
                resource: buffer.as_entire_binding(),
            }],
        });
        std::hash::Hash::hash(&(params.group, params.binding), &mut layout_key);
        layouts[params.group as usize] = Some(layout);
        groups.push((params.group, group));
        block = Some(ParamsBlock { buffer, defaulted });
    }
    // Group 2: the shared samplers the shader uses.
    if !interface.samplers.is_empty() {
        let mut samplers = Vec::new();
        let mut entries = Vec::new();
        for name in &interface.samplers {
            let s = named_sampler(name).ok_or(format!("unknown sampler `{name}`"))?;
            let filter = if s.filter == Filter::Linear {
                wgpu::FilterMode::Linear
            } else {
                wgpu::FilterMode::Nearest
            };
            let address = if s.address == AddressMode::Repeat {
                wgpu::AddressMode::Repeat
            } else {
                wgpu::AddressMode::ClampToEdge
            };
            samplers.push((
                s.binding,
                device.create_sampler(&wgpu::SamplerDescriptor {
                    label: Some(s.name),
                    address_mode_u: address,
                    address_mode_v: address,
                    address_mode_w: address,
                    mag_filter: filter,
                    min_filter: filter,
                    compare: s.comparison.then_some(wgpu::CompareFunction::LessEqual),
                    ..Default::default()
                }),
            ));
            let ty = if s.comparison {
                wgpu::SamplerBindingType::Comparison
            } else if s.filtering() {
                wgpu::SamplerBindingType::Filtering
            } else {
                wgpu::SamplerBindingType::NonFiltering
            };
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: s.binding,
                visibility,
                ty: wgpu::BindingType::Sampler(ty),
                count: None,
            });
        }
        std::hash::Hash::hash(&entries, &mut layout_key);
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("samplers"),
            entries: &entries,
        });
        let bind: Vec<wgpu::BindGroupEntry> = samplers
            .iter()
            .map(|(b, s)| wgpu::BindGroupEntry {
                binding: *b,
                resource: wgpu::BindingResource::Sampler(s),
            })
            .collect();
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("samplers"),
            layout: &layout,
            entries: &bind,
        });
        layouts[kiln_shader::samplers::SAMPLER_GROUP as usize] = Some(layout);
        groups.push((kiln_shader::samplers::SAMPLER_GROUP, group));
    }
    // Group 3: the view, which the executor fills each frame and binds at record time.
    if interface.uses_view {
        std::hash::Hash::hash(&"view", &mut layout_key);
        layouts.resize_with(4, || None);
        layouts[kiln_shader::check::VIEW_GROUP as usize] =
            Some(crate::generic_view::layout(device));
    }
    while layouts.last().is_some_and(|l| l.is_none()) {
        layouts.pop();
    }
    Ok(GenericBindings {
        layouts,
        groups,
        params: block,
        layout_key: std::hash::Hasher::finish(&layout_key),
    })
}
