//! Materials on the GPU: the `Material` uniform of material.wgsl and the bind group (group
//! 1 of the scene passes) that holds it with the material's textures and sampler.

use super::bytes::Bytes;
use kiln_scene::material::{AlphaMode, Filter, Material, TextureSlot, UvTransform, Wrap};
use wgpu::util::DeviceExt;

pub struct GpuMaterial {
    pub bind_group: wgpu::BindGroup,
    /// Which draw set the material is in ([`drawn_alpha`]).
    pub alpha: AlphaMode,
    pub double_sided: bool,
    /// The uniform, rewritten in place when the material's factors are edited.
    uniform: wgpu::Buffer,
}

/// What material bind groups point at besides the material: the scene's textures, and the
/// stand-ins for slots without one.
pub struct MaterialTextures {
    pub views: Vec<wgpu::TextureView>,
    pub white: wgpu::TextureView,
    pub flat_normal: wgpu::TextureView,
}

/// How a material is drawn: transmissive materials (`KHR_materials_transmission`) go with
/// the blended ones, whatever their alpha mode, since the light behind them shows through.
pub fn drawn_alpha(m: &Material) -> AlphaMode {
    if m.drawn_blended() {
        AlphaMode::Blend
    } else {
        m.alpha_mode
    }
}

/// The material's texture slots, in the order of material.wgsl's `*_SLOT` constants.
fn slots(m: &Material) -> [Option<TextureSlot>; 9] {
    [
        m.base_color_texture,
        m.metallic_roughness_texture,
        m.normal_texture,
        m.occlusion_texture,
        m.emissive_texture,
        m.specular.texture,
        m.specular.color_texture,
        m.transmission.texture,
        m.transmission.thickness_texture,
    ]
}

/// The `Material` uniform of material.wgsl. The emissive strength is folded into the
/// emissive factor, the index of refraction into the reflectance it gives at normal
/// incidence, the attenuation distance into its inverse (0 for none); each texture slot's
/// UV transform is its 2x2 linear part and offset, computed here so that the identity
/// transform reads the mesh's UVs bit for bit.
pub fn uniform_bytes(m: &Material) -> Vec<u8> {
    let cutoff = match m.alpha_mode {
        AlphaMode::Mask { cutoff } => cutoff,
        _ => -1.0,
    };
    let uv = |s: Option<TextureSlot>| s.map_or(0, |s| s.uv_set);
    // The stand-in flat normal texel, 128/255, is not exactly 0.5: without a normal map the
    // scale is 0, so the shader keeps the geometric normal exactly.
    let normal_scale = if m.normal_texture.is_some() {
        m.normal_scale
    } else {
        0.0
    };
    let emissive = m.emissive_factor * m.emissive_strength;
    let mut b = Bytes::default();
    b.vec4(m.base_color_factor)
        .f32s(&[
            m.metallic_factor,
            m.roughness_factor,
            normal_scale,
            m.occlusion_strength,
        ])
        .f32s(&[emissive.x, emissive.y, emissive.z, cutoff])
        .u32s(&[
            uv(m.base_color_texture),
            uv(m.metallic_roughness_texture),
            uv(m.normal_texture),
            uv(m.occlusion_texture),
        ])
        .u32s(&[
            uv(m.emissive_texture),
            u32::from(m.unlit),
            u32::from(drawn_alpha(m) == AlphaMode::Blend),
            u32::from(m.alpha_mode == AlphaMode::Blend),
        ]);
    let specular = &m.specular;
    let f0 = specular.color_factor * specular.f0_of_ior();
    let t = &m.transmission;
    let inverse_distance = if t.attenuation_distance.is_finite() {
        1.0 / t.attenuation_distance
    } else {
        0.0
    };
    b.f32s(&[f0.x, f0.y, f0.z, specular.factor])
        .f32s(&[t.factor, t.thickness_factor, inverse_distance, 0.0])
        .f32s(&[
            t.attenuation_color.x,
            t.attenuation_color.y,
            t.attenuation_color.z,
            0.0,
        ])
        .u32s(&[
            uv(specular.texture),
            uv(specular.color_texture),
            uv(t.texture),
            uv(t.thickness_texture),
        ]);
    for slot in slots(m) {
        let t = slot.map_or(UvTransform::IDENTITY, |s| s.transform);
        b.f32s(&t.linear().to_cols_array())
            .f32s(&[t.offset.x, t.offset.y, 0.0, 0.0]);
    }
    b.0
}

fn sampler_for(device: &wgpu::Device, s: Option<kiln_scene::material::Sampler>) -> wgpu::Sampler {
    let wrap = |w: Wrap| match w {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
        Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
    };
    let filter = |f: Filter| match f {
        Filter::Nearest => wgpu::FilterMode::Nearest,
        Filter::Linear => wgpu::FilterMode::Linear,
    };
    let (u, v, mag, min, mip) = match s {
        Some(s) => (
            wrap(s.wrap_u),
            wrap(s.wrap_v),
            filter(s.mag_filter),
            filter(s.min_filter),
            s.mipmap_filter.unwrap_or(Filter::Linear),
        ),
        None => (
            wgpu::AddressMode::Repeat,
            wgpu::AddressMode::Repeat,
            wgpu::FilterMode::Linear,
            wgpu::FilterMode::Linear,
            Filter::Linear,
        ),
    };
    device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("material"),
        address_mode_u: u,
        address_mode_v: v,
        mag_filter: mag,
        min_filter: min,
        mipmap_filter: match mip {
            Filter::Nearest => wgpu::MipmapFilterMode::Nearest,
            Filter::Linear => wgpu::MipmapFilterMode::Linear,
        },
        anisotropy_clamp: if mag == wgpu::FilterMode::Linear && min == wgpu::FilterMode::Linear {
            8
        } else {
            1
        },
        ..Default::default()
    })
}

fn bind_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    m: &Material,
    textures: &MaterialTextures,
    uniform: &wgpu::Buffer,
) -> wgpu::BindGroup {
    let view = |s: Option<TextureSlot>, fallback: &wgpu::TextureView| -> wgpu::TextureView {
        s.and_then(|s| textures.views.get(s.texture))
            .unwrap_or(fallback)
            .clone()
    };
    let sampler = sampler_for(
        device,
        m.base_color_texture.or(m.normal_texture).map(|s| s.sampler),
    );
    let entries = [
        (1, view(m.base_color_texture, &textures.white)),
        (2, view(m.metallic_roughness_texture, &textures.white)),
        (3, view(m.normal_texture, &textures.flat_normal)),
        (4, view(m.occlusion_texture, &textures.white)),
        (5, view(m.emissive_texture, &textures.white)),
        (7, view(m.specular.texture, &textures.white)),
        (8, view(m.specular.color_texture, &textures.white)),
        (9, view(m.transmission.texture, &textures.white)),
        (10, view(m.transmission.thickness_texture, &textures.white)),
    ];
    let mut bind: Vec<wgpu::BindGroupEntry> = vec![wgpu::BindGroupEntry {
        binding: 0,
        resource: uniform.as_entire_binding(),
    }];
    bind.extend(entries.iter().map(|(i, v)| wgpu::BindGroupEntry {
        binding: *i,
        resource: wgpu::BindingResource::TextureView(v),
    }));
    bind.push(wgpu::BindGroupEntry {
        binding: 6,
        resource: wgpu::BindingResource::Sampler(&sampler),
    });
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(&m.name),
        layout,
        entries: &bind,
    })
}

impl GpuMaterial {
    pub fn new(
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        m: &Material,
        textures: &MaterialTextures,
    ) -> GpuMaterial {
        let bytes = uniform_bytes(m);
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(&m.name),
            contents: &bytes,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        GpuMaterial {
            bind_group: bind_group(device, layout, m, textures, &uniform),
            alpha: drawn_alpha(m),
            double_sided: m.double_sided,
            uniform,
        }
    }

    /// Follow an edited material: its factors are written in place, and its bind group is
    /// made again over the textures already uploaded (a slot or sampler may have changed).
    pub fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        m: &Material,
        textures: &MaterialTextures,
    ) {
        queue.write_buffer(&self.uniform, 0, &uniform_bytes(m));
        self.bind_group = bind_group(device, layout, m, textures, &self.uniform);
        self.alpha = drawn_alpha(m);
        self.double_sided = m.double_sided;
    }
}
