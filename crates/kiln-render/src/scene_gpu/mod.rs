//! A scene on the GPU: vertex and index buffers per primitive, material bind groups, and the
//! frame bind group (view, instance transforms, local lights) that every scene pass shares.
//! Created once per scene; `set_view` updates the camera for a viewport.

pub mod bytes;
pub mod ibl;
pub mod textures;

use bytes::Bytes;
use glam::{Mat4, Vec3, Vec4};
use kiln_scene::light::LightKind;
use kiln_scene::material::{AlphaMode, Filter, Wrap};
use kiln_scene::scene::Scene;
use wgpu::util::DeviceExt;

/// Position, normal, tangent, two UV sets and a color: 72 bytes per vertex.
pub const VERTEX_STRIDE: u64 = 72;

pub fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRIBUTES: [wgpu::VertexAttribute; 6] = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Float32x4, 3 => Float32x2, 4 => Float32x2, 5 => Float32x4
    ];
    wgpu::VertexBufferLayout {
        array_stride: VERTEX_STRIDE,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    }
}

/// One primitive of one entity.
pub struct Draw {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub instance: u32,
    pub material: usize,
    /// World-space box, for frustum culling.
    pub bounds_min: Vec3,
    pub bounds_max: Vec3,
}

pub struct GpuMaterial {
    pub bind_group: wgpu::BindGroup,
    pub alpha: AlphaMode,
    pub double_sided: bool,
}

/// The sun as the shading passes see it.
#[derive(Clone, Copy, Debug)]
pub struct Sun {
    /// Unit vector towards the sun.
    pub to_sun: Vec3,
    /// Illuminance (lux) times color.
    pub illuminance: Vec3,
    pub shadows: Option<kiln_scene::light::ShadowSettings>,
}

/// The environment map on the GPU, with what image-based lighting needs from it.
pub struct GpuEnvironment {
    /// Rgba16Float: the map at level 0, then its GGX-prefiltered levels
    /// (`ibl::specular_chain`).
    pub view: wgpu::TextureView,
    pub intensity: f32,
    /// About +Y, radians.
    pub rotation: f32,
    /// E / π per normal, before the intensity (`ibl::irradiance_map`), Rgba16Float.
    pub irradiance: wgpu::TextureView,
    pub mip_levels: u32,
}

pub struct GpuScene {
    pub draws: Vec<Draw>,
    pub materials: Vec<GpuMaterial>,
    pub frame_layout: wgpu::BindGroupLayout,
    pub material_layout: wgpu::BindGroupLayout,
    pub frame: wgpu::BindGroup,
    view_buffer: wgpu::Buffer,
    instances: wgpu::Buffer,
    lights: wgpu::Buffer,
    /// The equirectangular environment map, when the scene has one.
    pub environment: Option<GpuEnvironment>,
    /// Samples the environment and its irradiance: linear, with mips, wrapping around u.
    pub environment_sampler: wgpu::Sampler,
    /// A black 1x1 texture, bound where the scene has no environment map.
    pub black: wgpu::TextureView,
    /// The `Ibl` uniform of forward.wgsl: whether a map is bound, its intensity, rotation
    /// and highest specular level.
    pub ibl: wgpu::Buffer,
    /// Analytic sky settings: turbidity, ground albedo and intensity.
    pub sky: kiln_scene::environment::Sky,
    /// The scene's world-space box, for fitting shadow cascades around its casters.
    pub bounds_min: Vec3,
    pub bounds_max: Vec3,
    pub light_count: u32,
    pub sun: Option<Sun>,
    /// Scene-linear radiance times this gives the pre-exposed values written to HDR targets.
    pub exposure: f32,
    pub ambient: Vec3,
    pub camera_from_world: Mat4,
    pub projection: kiln_scene::camera::Projection,
    pub camera_position: Vec3,
    pub camera_forward: Vec3,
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

fn layout_entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty,
        count: None,
    }
}

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    layout_entry(
        binding,
        wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
    )
}

/// Exposure from the light the scene is lit by, with the incident-light meter equation
/// EV100 = log2(E * S / C) for S = 100 and C = 250: the sun's illuminance, or else the
/// brightest local light's at 2 m. Exposure = 1 / (1.2 * 2^EV100), so a surface of albedo
/// 0.18 lit by that light lands near middle grey.
pub fn exposure_for(sun_lux: Option<f32>, brightest_candela: Option<f32>) -> f32 {
    let lux = sun_lux
        .or(brightest_candela.map(|cd| cd / 4.0))
        .unwrap_or(1000.0)
        .max(1e-3);
    let ev100 = (lux * 100.0 / 250.0).log2();
    1.0 / (1.2 * 2f32.powf(ev100))
}

impl GpuScene {
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) -> GpuScene {
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene frame"),
            entries: &[
                layout_entry(
                    0,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
                layout_entry(
                    1,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
                layout_entry(
                    2,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
            ],
        });
        let material_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene material"),
            entries: &[
                layout_entry(
                    0,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
                texture_entry(1),
                texture_entry(2),
                texture_entry(3),
                texture_entry(4),
                texture_entry(5),
                layout_entry(
                    6,
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                ),
            ],
        });

        // Textures, then materials that point at them.
        let views: Vec<wgpu::TextureView> = scene
            .textures
            .iter()
            .map(|t| textures::upload(device, queue, t))
            .collect();
        let white = textures::solid(
            device,
            queue,
            "white",
            wgpu::TextureFormat::Rgba8Unorm,
            &[255, 255, 255, 255],
        );
        let flat_normal = textures::solid(
            device,
            queue,
            "flat normal",
            wgpu::TextureFormat::Rgba8Unorm,
            &[128, 128, 255, 255],
        );
        let mut materials = Vec::new();
        let default_material = kiln_scene::material::Material::scene_default();
        let material_list: Vec<&kiln_scene::material::Material> = if scene.materials.is_empty() {
            vec![&default_material]
        } else {
            scene.materials.iter().collect()
        };
        for m in material_list {
            let cutoff = match m.alpha_mode {
                AlphaMode::Mask { cutoff } => cutoff,
                _ => -1.0,
            };
            let uv = |s: Option<kiln_scene::material::TextureSlot>| s.map_or(0, |s| s.uv_set);
            // The stand-in flat normal texel, 128/255, is not exactly 0.5: without a normal
            // map the scale is 0, so the shader keeps the geometric normal exactly.
            let normal_scale = if m.normal_texture.is_some() {
                m.normal_scale
            } else {
                0.0
            };
            let mut b = Bytes::default();
            b.vec4(m.base_color_factor)
                .f32s(&[
                    m.metallic_factor,
                    m.roughness_factor,
                    normal_scale,
                    m.occlusion_strength,
                ])
                .f32s(&[
                    m.emissive_factor.x,
                    m.emissive_factor.y,
                    m.emissive_factor.z,
                    cutoff,
                ])
                .u32s(&[
                    uv(m.base_color_texture),
                    uv(m.metallic_roughness_texture),
                    uv(m.normal_texture),
                    uv(m.occlusion_texture),
                ])
                .u32s(&[uv(m.emissive_texture), 0, 0, 0]);
            let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&m.name),
                contents: &b.0,
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let view = |s: Option<kiln_scene::material::TextureSlot>,
                        fallback: &wgpu::TextureView|
             -> wgpu::TextureView {
                s.and_then(|s| views.get(s.texture))
                    .unwrap_or(fallback)
                    .clone()
            };
            let sampler = sampler_for(
                device,
                m.base_color_texture.or(m.normal_texture).map(|s| s.sampler),
            );
            let entries = [
                (1, view(m.base_color_texture, &white)),
                (2, view(m.metallic_roughness_texture, &white)),
                (3, view(m.normal_texture, &flat_normal)),
                (4, view(m.occlusion_texture, &white)),
                (5, view(m.emissive_texture, &white)),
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
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some(&m.name),
                layout: &material_layout,
                entries: &bind,
            });
            materials.push(GpuMaterial {
                bind_group,
                alpha: m.alpha_mode,
                double_sided: m.double_sided,
            });
        }

        // Instances and draws.
        let mut instance_bytes = Bytes::default();
        let mut draws = Vec::new();
        let mut instance = 0u32;
        for e in &scene.entities {
            let Some(mesh) = e.mesh.and_then(|m| scene.meshes.get(m)) else {
                continue;
            };
            let normal = Mat4::from_mat3(glam::Mat3::from_mat4(e.world).inverse().transpose());
            instance_bytes.mat4(e.world).mat4(normal);
            for p in &mesh.primitives {
                if p.indices.is_empty() {
                    continue;
                }
                let mut v = Bytes::default();
                for i in 0..p.positions.len() {
                    let uv_a = p.uv0.as_ref().map_or(glam::Vec2::ZERO, |u| u[i]);
                    let uv_b = p.uv1.as_ref().map_or(uv_a, |u| u[i]);
                    let color = p.colors.as_ref().map_or(Vec4::ONE, |c| c[i]);
                    v.f32s(&p.positions[i].to_array())
                        .f32s(&p.normals[i].to_array())
                        .vec4(p.tangents[i])
                        .f32s(&uv_a.to_array())
                        .f32s(&uv_b.to_array())
                        .vec4(color);
                }
                let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&mesh.name),
                    contents: &v.0,
                    usage: wgpu::BufferUsages::VERTEX,
                });
                let mut ib = Bytes::default();
                ib.u32s(&p.indices);
                let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(&mesh.name),
                    contents: &ib.0,
                    usage: wgpu::BufferUsages::INDEX,
                });
                let world = p.bounds.transformed(&e.world);
                draws.push(Draw {
                    vertices,
                    indices,
                    index_count: p.indices.len() as u32,
                    instance,
                    material: p.material.min(materials.len() - 1),
                    bounds_min: world.min,
                    bounds_max: world.max,
                });
            }
            instance += 1;
        }
        if instance_bytes.0.is_empty() {
            instance_bytes.mat4(Mat4::IDENTITY).mat4(Mat4::IDENTITY);
        }
        let instances = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("instances"),
            contents: &instance_bytes.0,
            usage: wgpu::BufferUsages::STORAGE,
        });

        // Lights: the first directional light is the sun; the rest go to the light list.
        let mut sun = None;
        let mut light_bytes = Bytes::default();
        let mut light_count = 0u32;
        let mut brightest: Option<f32> = None;
        for l in &scene.lights {
            let color = l.color * l.intensity;
            match l.kind {
                LightKind::Directional { shadows } if sun.is_none() => {
                    sun = Some(Sun {
                        to_sun: -l.direction.normalize_or_zero(),
                        illuminance: color,
                        shadows,
                    });
                }
                LightKind::Directional { .. } => {}
                LightKind::Point { range } => {
                    light_bytes
                        .f32s(&[
                            l.position.x,
                            l.position.y,
                            l.position.z,
                            range.unwrap_or(0.0),
                        ])
                        .f32s(&[color.x, color.y, color.z, 0.0])
                        .f32s(&[0.0, 0.0, -1.0, 0.0])
                        .f32s(&[0.0; 4]);
                    light_count += 1;
                    brightest = Some(brightest.unwrap_or(0.0).max(l.intensity));
                }
                LightKind::Spot {
                    range,
                    inner_cone,
                    outer_cone,
                } => {
                    let cos_outer = outer_cone.cos();
                    let inv = 1.0 / (inner_cone.cos() - cos_outer).max(1e-4);
                    light_bytes
                        .f32s(&[
                            l.position.x,
                            l.position.y,
                            l.position.z,
                            range.unwrap_or(0.0),
                        ])
                        .f32s(&[color.x, color.y, color.z, 0.0])
                        .f32s(&[l.direction.x, l.direction.y, l.direction.z, 1.0])
                        .f32s(&[cos_outer, inv, 0.0, 0.0]);
                    light_count += 1;
                    brightest = Some(brightest.unwrap_or(0.0).max(l.intensity));
                }
            }
        }
        if light_bytes.0.is_empty() {
            light_bytes.f32s(&[0.0; 16]);
        }
        let lights = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("lights"),
            contents: &light_bytes.0,
            usage: wgpu::BufferUsages::STORAGE,
        });
        let exposure = exposure_for(sun.map(|s| s.illuminance.max_element()), brightest);
        // The light of an analytic sky on surfaces is approximated by a constant: a clear sky
        // gives about a fifth of the sun's illuminance as diffuse light. With a map, forward
        // shading uses its image-based lighting instead, and this is its mean radiance.
        let ambient = match (sun, &scene.environment) {
            (_, Some(kiln_scene::environment::Environment::Map(m))) => {
                let sum = m
                    .rgb
                    .iter()
                    .fold(Vec3::ZERO, |a, t| a + Vec3::from_array(*t));
                sum / m.rgb.len().max(1) as f32 * m.intensity
            }
            (Some(s), _) => {
                Vec3::new(0.55, 0.7, 1.0) * s.illuminance.max_element() * 0.2 / std::f32::consts::PI
            }
            (None, _) => Vec3::splat(0.03) / exposure,
        };

        let view_buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view"),
            size: 256,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let frame = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene frame"),
            layout: &frame_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: view_buffer.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: instances.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: lights.as_entire_binding(),
                },
            ],
        });
        let (camera_from_world, projection, camera_position, camera_forward) =
            match scene.cameras.first() {
                Some(c) => (c.view_matrix(), c.projection, c.position(), c.forward()),
                None => {
                    // No camera: look at the scene's bounding box from the front and above.
                    let b = scene.world_bounds().unwrap_or(kiln_scene::aabb::Aabb {
                        min: Vec3::splat(-1.0),
                        max: Vec3::splat(1.0),
                    });
                    let radius = b.size().length().max(1e-3);
                    let eye = b.center() + Vec3::new(0.0, 0.35, 1.0).normalize() * radius * 1.2;
                    let view = glam::camera::rh::view::look_at_mat4(eye, b.center(), Vec3::Y);
                    (
                        view,
                        kiln_scene::camera::Projection::perspective(50f32.to_radians(), 0.05),
                        eye,
                        (b.center() - eye).normalize(),
                    )
                }
            };
        let (environment, sky) = match &scene.environment {
            Some(kiln_scene::environment::Environment::Map(m)) => {
                let boxes = ibl::mip_chain(m);
                let levels = ibl::specular_chain(&boxes);
                (
                    Some(GpuEnvironment {
                        view: textures::environment(device, queue, &levels),
                        intensity: m.intensity,
                        rotation: m.rotation,
                        irradiance: textures::environment(
                            device,
                            queue,
                            &[ibl::irradiance_map(&boxes)],
                        ),
                        mip_levels: levels.len() as u32,
                    }),
                    Default::default(),
                )
            }
            Some(kiln_scene::environment::Environment::Sky(s)) => (None, *s),
            None => (None, Default::default()),
        };
        let bounds = scene.world_bounds().unwrap_or(kiln_scene::aabb::Aabb {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        });
        let ibl = {
            let mut b = Bytes::default();
            match &environment {
                Some(e) => b.f32s(&[
                    1.0,
                    e.intensity,
                    e.rotation,
                    e.mip_levels.saturating_sub(1) as f32,
                ]),
                None => b.f32s(&[0.0; 4]),
            };
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("ibl"),
                contents: &b.0,
                usage: wgpu::BufferUsages::UNIFORM,
            })
        };
        GpuScene {
            draws,
            materials,
            frame_layout,
            material_layout,
            frame,
            view_buffer,
            instances,
            lights,
            environment,
            ibl,
            environment_sampler: device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("environment"),
                address_mode_u: wgpu::AddressMode::Repeat,
                mag_filter: wgpu::FilterMode::Linear,
                min_filter: wgpu::FilterMode::Linear,
                mipmap_filter: wgpu::MipmapFilterMode::Linear,
                ..Default::default()
            }),
            black: textures::solid(
                device,
                queue,
                "black",
                wgpu::TextureFormat::Rgba8Unorm,
                &[0, 0, 0, 255],
            ),
            sky,
            bounds_min: bounds.min,
            bounds_max: bounds.max,
            light_count,
            sun,
            exposure,
            ambient,
            camera_from_world,
            projection,
            camera_position,
            camera_forward,
        }
    }

    pub fn clip_from_world(&self, width: u32, height: u32) -> Mat4 {
        self.projection.matrix(width as f32 / height.max(1) as f32) * self.camera_from_world
    }

    /// A frame bind group that views the scene through another transform (a shadow
    /// cascade), sharing the instance and light buffers.
    pub fn frame_for(&self, device: &wgpu::Device, clip_from_world: Mat4) -> wgpu::BindGroup {
        let mut b = Bytes::default();
        b.mat4(clip_from_world)
            .mat4(clip_from_world.inverse())
            .f32s(&[0.0; 4 * 5]);
        let view = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cascade view"),
            contents: &b.0,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cascade frame"),
            layout: &self.frame_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: view.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: self.instances.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: self.lights.as_entire_binding(),
                },
            ],
        })
    }

    /// Write the view uniform for a viewport.
    pub fn set_view(&self, queue: &wgpu::Queue, width: u32, height: u32) {
        let clip = self.clip_from_world(width, height);
        let mut b = Bytes::default();
        b.mat4(clip).mat4(clip.inverse()).f32s(&[
            self.camera_position.x,
            self.camera_position.y,
            self.camera_position.z,
            1.0,
        ]);
        b.f32s(&[
            width as f32,
            height as f32,
            self.exposure,
            self.light_count as f32,
        ]);
        match self.sun {
            Some(s) => b.f32s(&[s.to_sun.x, s.to_sun.y, s.to_sun.z, 1.0]).f32s(&[
                s.illuminance.x,
                s.illuminance.y,
                s.illuminance.z,
                0.0,
            ]),
            None => b.f32s(&[0.0, 1.0, 0.0, 0.0]).f32s(&[0.0; 4]),
        };
        b.f32s(&[self.ambient.x, self.ambient.y, self.ambient.z, 0.0]);
        queue.write_buffer(&self.view_buffer, 0, &b.0);
    }
}
