//! A scene on the GPU: geometry uploaded once per mesh, material bind groups, the
//! environment's image-based lighting, and the buffers behind the frame bind group
//! (instance transforms, local lights) that every scene pass shares. The view itself
//! belongs to each executor (`crate::view_slot`), so several views can render one
//! uploaded scene. `edit` keeps it in step with an edited document without uploading the
//! geometry again.

pub mod byte_diff;
pub mod bytes;
pub mod edit;
pub mod ibl;
pub mod ibl_cache;
pub mod ibl_gpu;
pub mod instances;
pub mod lights;
pub mod materials;
pub mod pose;
pub mod pose_generation;
pub mod prefilter_timer;
pub mod skinning;
pub mod textures;

use bytes::Bytes;
use glam::{Mat4, Vec3};
pub use instances::{Draw, VERTEX_STRIDE};
use instances::{Instances, PrimitiveBuffers};
use kiln_scene::environment::{Environment, EnvironmentMap};
use kiln_scene::scene::Scene;
use lights::LightTable;
pub use lights::{Sun, exposure_for};
pub use materials::GpuMaterial;
use materials::MaterialTextures;
use wgpu::util::DeviceExt;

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
    /// The texels it was made from, to tell an intensity edit from a new map.
    source: std::sync::Arc<ibl_cache::PreparedEnvironment>,
}

impl GpuEnvironment {
    /// The GPU time its specular chain's prefilter took
    /// (`ibl_cache::PreparedEnvironment::prefilter_gpu_ms`).
    pub fn prefilter_gpu_ms(&self, gpu: &crate::Gpu) -> Option<f64> {
        self.source.prefilter_gpu_ms(gpu)
    }
}

pub struct GpuScene {
    pub draws: Vec<Draw>,
    pub materials: Vec<GpuMaterial>,
    pub frame_layout: wgpu::BindGroupLayout,
    pub material_layout: wgpu::BindGroupLayout,
    instances: wgpu::Buffer,
    lights: wgpu::Buffer,
    /// Changes whenever `instances` or `lights` is re-created, so views rebuild the frame
    /// bind groups that point at them.
    pub buffers_id: u64,
    /// Changes whenever the environment map, the IBL uniform or the sky settings change, so
    /// passes rebuild what they made from them.
    pub environment_id: u64,
    /// The equirectangular environment map, when the scene has one.
    pub environment: Option<GpuEnvironment>,
    /// Samples the environment and its irradiance: linear, with mips, wrapping around u.
    pub environment_sampler: wgpu::Sampler,
    /// A black 1x1 texture, bound where the scene has no environment map.
    pub black: wgpu::TextureView,
    /// The `Ibl` uniform of scene/lighting.wgsl: whether a map is bound, its intensity, rotation
    /// and highest specular level.
    pub ibl: wgpu::Buffer,
    /// Analytic sky settings: turbidity, ground albedo and intensity.
    pub sky: kiln_scene::environment::Sky,
    /// The scene's world-space box, for fitting shadow cascades around its casters.
    pub bounds_min: Vec3,
    pub bounds_max: Vec3,
    pub light_count: u32,
    pub sun: Option<Sun>,
    /// The scene's height fog, for the view group of generic passes.
    pub fog: Option<kiln_scene::volumes::Fog>,
    /// The scene's cloud layer, for the view group of generic passes.
    pub clouds: Option<kiln_scene::volumes::CloudLayer>,
    /// The metered exposure: scene-linear radiance times this gives the pre-exposed values
    /// written to HDR targets. A frame's view may choose another.
    pub exposure: f32,
    pub ambient: Vec3,
    /// The scene's own camera, or one that frames the scene when it has none.
    pub camera: SceneCamera,
    /// What edits need: the uploaded meshes, the textures materials point at, and the
    /// bytes now in the instance and light buffers.
    meshes: Vec<Vec<Option<PrimitiveBuffers>>>,
    textures: MaterialTextures,
    instance_bytes: Vec<u8>,
    row_of_entity: Vec<Option<u32>>,
    draws_of_entity: Vec<std::ops::Range<usize>>,
    light_table: LightTable,
    features: kiln_graph::SceneFeatures,
    /// The scene had no materials: `materials` holds one stand-in.
    default_material: bool,
    /// The posing pre-pass, for a scene with the `Skinning` feature.
    skinning: Option<skinning::Skinning>,
    /// Whether the posed vertex buffers hold the document's pose.
    pose: pose_generation::PoseGeneration,
    /// Why a scene with the `Skinning` feature cannot be posed on this device at all.
    posing_refused: Option<String>,
}

/// A camera as the scene gives it: where it is, and its projection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneCamera {
    pub world_from_view: Mat4,
    pub projection: kiln_scene::camera::Projection,
}

/// A fresh id for `GpuScene::buffers_id` and `environment_id`: unique across scenes, so a
/// view moved to another scene rebuilds too.
pub fn next_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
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

fn frame_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let buffer = |binding, ty| {
        layout_entry(
            binding,
            wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
        )
    };
    let storage = wgpu::BufferBindingType::Storage { read_only: true };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("scene frame"),
        entries: &[
            buffer(0, wgpu::BufferBindingType::Uniform),
            buffer(1, storage),
            buffer(2, storage),
        ],
    })
}

fn material_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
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
            texture_entry(7),
            texture_entry(8),
            texture_entry(9),
            texture_entry(10),
            layout_entry(
                6,
                wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            ),
        ],
    })
}

/// A storage buffer holding `bytes`, writable in place by edits.
fn storage_buffer(device: &wgpu::Device, label: &str, bytes: &[u8]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    })
}

/// The box around everything the scene draws; an empty box at the origin when it draws
/// nothing.
fn drawn_bounds(scene: &Scene) -> kiln_scene::aabb::Aabb {
    scene.world_bounds().unwrap_or(kiln_scene::aabb::Aabb {
        min: Vec3::ZERO,
        max: Vec3::ZERO,
    })
}

/// The scene's camera, or one looking at the scene's bounding box from the front and
/// above when it has none.
fn scene_camera(scene: &Scene) -> SceneCamera {
    match scene.cameras.first() {
        Some(c) => SceneCamera {
            world_from_view: c.world_from_view,
            projection: c.projection,
        },
        None => {
            let b = scene.world_bounds().unwrap_or(kiln_scene::aabb::Aabb {
                min: Vec3::splat(-1.0),
                max: Vec3::splat(1.0),
            });
            let radius = b.size().length().max(1e-3);
            let eye = b.center() + Vec3::new(0.0, 0.35, 1.0).normalize() * radius * 1.2;
            let view = glam::camera::rh::view::look_at_mat4(eye, b.center(), Vec3::Y);
            // The near plane stays well inside the eye's distance, so a model a few
            // millimetres across (MetalRoughSpheresNoTextures) is not clipped away.
            let near = (radius * 0.1).min(0.05);
            SceneCamera {
                world_from_view: view.inverse(),
                projection: kiln_scene::camera::Projection::perspective(50f32.to_radians(), near),
            }
        }
    }
}

fn upload_environment(gpu: &crate::Gpu, map: &EnvironmentMap) -> GpuEnvironment {
    let prepared =
        ibl_cache::prepare(gpu, map).expect("the built-in prefilter shader is tested to compose");
    GpuEnvironment {
        view: prepared.specular.clone(),
        intensity: map.intensity,
        rotation: map.rotation,
        irradiance: prepared.irradiance.clone(),
        mip_levels: prepared.levels,
        source: prepared,
    }
}

/// The `Ibl` uniform of scene/lighting.wgsl.
fn ibl_bytes(environment: Option<&GpuEnvironment>) -> Bytes {
    let mut b = Bytes::default();
    match environment {
        Some(e) => b.f32s(&[
            1.0,
            e.intensity,
            e.rotation,
            e.mip_levels.saturating_sub(1) as f32,
        ]),
        None => b.f32s(&[0.0; 4]),
    };
    b
}

fn sky_of(scene: &Scene) -> kiln_scene::environment::Sky {
    match &scene.environment {
        Some(Environment::Sky(s)) => *s,
        _ => Default::default(),
    }
}

impl GpuScene {
    pub fn new(gpu: &crate::Gpu, scene: &Scene) -> GpuScene {
        let (device, queue) = (&gpu.device, &gpu.queue);
        let frame_layout = frame_layout(device);
        let material_layout = material_layout(device);

        let textures = MaterialTextures {
            views: scene
                .textures
                .iter()
                .map(|t| textures::upload(device, queue, t))
                .collect(),
            white: textures::solid(
                device,
                queue,
                "white",
                wgpu::TextureFormat::Rgba8Unorm,
                &[255, 255, 255, 255],
            ),
            flat_normal: textures::solid(
                device,
                queue,
                "flat normal",
                wgpu::TextureFormat::Rgba8Unorm,
                &[128, 128, 255, 255],
            ),
        };
        let default_material = kiln_scene::material::Material::scene_default();
        let material_list: Vec<&kiln_scene::material::Material> = if scene.materials.is_empty() {
            vec![&default_material]
        } else {
            scene.materials.iter().collect()
        };
        let materials: Vec<GpuMaterial> = material_list
            .into_iter()
            .map(|m| GpuMaterial::new(device, &material_layout, m, &textures))
            .collect();

        let meshes: Vec<_> = scene
            .meshes
            .iter()
            .map(|m| instances::upload_mesh(device, m))
            .collect();
        let Instances {
            bytes: instance_bytes,
            mut draws,
            row_of_entity,
            draws_of_entity,
        } = instances::lay_out(scene, &meshes, materials.len());
        let features = scene.features();
        let skinning = if features.has(kiln_graph::SceneFeature::Skinning) {
            skinning::Skinning::new(gpu, scene, &meshes, &mut draws, &draws_of_entity)
        } else {
            None
        };
        let posing_refused = features
            .has(kiln_graph::SceneFeature::Skinning)
            .then(|| skinning::refusal(device))
            .flatten();
        let instances = storage_buffer(device, "instances", &instance_bytes);

        let light_table = lights::light_table(&scene.lights);
        let lights = storage_buffer(device, "lights", &light_table.bytes);
        let exposure = lights::metered_exposure(&light_table);
        let ambient = lights::ambient(light_table.sun, scene.environment.as_ref(), exposure);

        let environment = match &scene.environment {
            Some(Environment::Map(m)) => Some(upload_environment(gpu, m)),
            _ => None,
        };
        let ibl = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("ibl"),
            contents: &ibl_bytes(environment.as_ref()).0,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bounds = drawn_bounds(scene);
        GpuScene {
            draws,
            materials,
            frame_layout,
            material_layout,
            instances,
            lights,
            buffers_id: next_id(),
            environment_id: next_id(),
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
            sky: sky_of(scene),
            bounds_min: bounds.min,
            bounds_max: bounds.max,
            light_count: light_table.count,
            sun: light_table.sun,
            fog: scene.fog,
            clouds: scene.clouds,
            exposure,
            ambient,
            camera: scene_camera(scene),
            meshes,
            textures,
            instance_bytes,
            row_of_entity,
            draws_of_entity,
            light_table,
            features,
            default_material: scene.materials.is_empty(),
            skinning,
            pose: Default::default(),
            posing_refused,
        }
    }

    /// The light list, as the view group of generic passes binds it.
    pub fn lights_buffer(&self) -> &wgpu::Buffer {
        &self.lights
    }

    /// The posed vertex buffers of `entity`'s skinned or morphed primitives: (primitive
    /// index in its mesh, buffer of 72-byte vertices in the mesh's space). Empty when the
    /// entity is not deformed. They hold the pose of the last frame recorded (`pose_now`
    /// brings them up to date outside a frame).
    pub fn posed_vertices(&self, entity: usize) -> Vec<(usize, &wgpu::Buffer)> {
        self.skinning
            .as_ref()
            .map_or_else(Vec::new, |s| s.posed_buffers(entity))
    }

    /// Whether the scene has meshes the posing dispatch deforms (the `Skinning` feature,
    /// on a device that can pose them).
    pub fn poses_meshes(&self) -> bool {
        self.skinning.is_some()
    }

    /// The pose generation a frame must dispatch to bring the posed vertex buffers up to
    /// the document's pose; `None` when they hold it already, or the scene poses nothing.
    pub fn stale_pose(&self) -> Option<u64> {
        self.skinning.as_ref().and(self.pose.stale())
    }

    /// Record the posing dispatches (one compute pass labelled `label`) into a frame. The
    /// caller marks the generation it recorded with `mark_posed` once the frame is on its
    /// way to the queue.
    pub fn record_pose<'a>(&'a self, label: &'a str, out: &mut crate::commands::Commands<'a>) {
        if let Some(s) = &self.skinning {
            s.record(label, out);
        }
    }

    /// A frame recorded for submission poses `generation` (from `stale_pose`): the views
    /// that record after it find the pose current.
    pub fn mark_posed(&self, generation: u64) {
        self.pose.posed(generation);
    }

    /// The document's pose generation, and the one the posed buffers hold (or the last
    /// recorded frame will have written): equal when the pose is current.
    pub fn pose_generations(&self) -> (u64, u64) {
        (self.pose.wanted(), self.pose.current())
    }

    /// Pose now, in a submission of its own, if the pose is stale: for reading the posed
    /// vertices back outside a frame (`posed_vertices`). Frames pose through their graph's
    /// `skinning` pass.
    pub fn pose_now(&self, gpu: &crate::Gpu) {
        let Some(generation) = self.stale_pose() else {
            return;
        };
        let mut commands = crate::commands::Commands::default();
        self.record_pose("skinning", &mut commands);
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("skinning"),
            });
        crate::commands::encode(&mut encoder, commands.as_slice(), None);
        gpu.queue.submit([encoder.finish()]);
        self.mark_posed(generation);
    }

    /// Why some skinned or morphed primitives are drawn unposed (their buffers are larger
    /// than the device can bind), one line each; empty when all are posed.
    pub fn unposed(&self) -> Vec<String> {
        if let Some(why) = &self.posing_refused {
            return vec![why.clone()];
        }
        self.meshes
            .iter()
            .flatten()
            .flatten()
            .filter_map(|p| match &p.deform {
                Some(Err(why)) => Some(why.clone()),
                _ => None,
            })
            .collect()
    }

    /// The scene features it was uploaded or last edited with.
    pub fn features(&self) -> kiln_graph::SceneFeatures {
        self.features
    }

    /// The frame bind group (group 0 of the scene passes) for a view's uniform buffer,
    /// sharing the scene's instance and light buffers.
    pub fn frame_group(&self, device: &wgpu::Device, view: &wgpu::Buffer) -> wgpu::BindGroup {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene frame"),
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

    /// The `View` uniform of frame.wgsl for the camera of a frame.
    pub fn view_uniform(&self, state: &crate::view::ViewState) -> Bytes {
        let clip = state.jittered_clip_from_world;
        let size = state.view.viewport;
        let mut b = Bytes::default();
        b.mat4(clip).mat4(clip.inverse()).f32s(&[
            state.position.x,
            state.position.y,
            state.position.z,
            1.0,
        ]);
        b.f32s(&[
            size.x as f32,
            size.y as f32,
            state.view.exposure,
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
        b.mat4(state.matrices.view_from_world);
        b
    }
}

/// The `View` uniform for a view through another transform (a shadow cascade): only the
/// matrices are read there.
pub fn transform_uniform(clip_from_world: Mat4) -> Bytes {
    let mut b = Bytes::default();
    b.mat4(clip_from_world)
        .mat4(clip_from_world.inverse())
        .f32s(&[0.0; 4 * 5])
        .mat4(Mat4::IDENTITY);
    b
}
