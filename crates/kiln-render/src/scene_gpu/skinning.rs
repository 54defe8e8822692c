//! The posing pre-pass on the GPU (`shaders/scene/skinning.wgsl`): each skinned or morphed
//! primitive of each entity gets its own posed vertex buffer, which its draw binds instead of
//! the shared bind-pose one, so every scene pass (prepass, shadows, forward, G-buffer) draws
//! the same posed vertices without a variant of its own. A compute dispatch per primitive
//! rewrites them, recorded into a frame by the graph's `skinning` pass (or by the executor
//! for a graph without one) when the scene was posed or a transform changed since; the
//! draws' boxes follow at once (`Scene::posed_primitive_bounds`). It exists only for scenes
//! with the `Skinning` feature.

use super::bytes::Bytes;
use super::instances::{Draw, PrimitiveBuffers, VERTEX_STRIDE};
use crate::commands::{Command, Commands};
use glam::Vec3;
use kiln_scene::mesh::Primitive;
use kiln_scene::scene::Scene;
use std::ops::Range;
use wgpu::util::DeviceExt;

/// What a deformed primitive's pre-pass reads, uploaded once per mesh primitive.
pub struct DeformInputs {
    /// Per vertex: four joint indices (u32) and four weights.
    influences: wgpu::Buffer,
    /// Per target, per vertex: position, normal and tangent offsets as vec4s.
    offsets: wgpu::Buffer,
    targets: u32,
    flat_normals: bool,
    has_influences: bool,
}

/// A storage buffer of `bytes`, at least `min` long (a binding may not be empty).
fn storage(device: &wgpu::Device, label: &str, mut bytes: Vec<u8>, min: usize) -> wgpu::Buffer {
    bytes.resize(bytes.len().max(min), 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: &bytes,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
    })
}

/// The inputs of a primitive that is skinned or morphed; `None` for one that is not, and
/// an error for one whose buffers the device cannot bind (it is then drawn unposed).
pub fn deform_inputs(
    device: &wgpu::Device,
    p: &Primitive,
    what: &str,
) -> Option<Result<DeformInputs, String>> {
    if p.skin.is_none() && p.morph_targets.is_empty() {
        return None;
    }
    // The largest buffer the pre-pass binds: the vertices (72 bytes each, read and
    // written) or the morph offsets (48 bytes a vertex and target).
    let n = p.vertex_count() as u64;
    let largest = (n * VERTEX_STRIDE).max(n * 48 * p.morph_targets.len() as u64);
    let limits = device.limits();
    let limit = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if largest > limit {
        return Some(Err(format!(
            "{what}: posing it needs a {largest}-byte storage buffer and the device binds at most {limit}; drawn unposed"
        )));
    }
    let mut influences = Bytes::default();
    if let Some(skin) = &p.skin {
        for (j, w) in skin.joints.iter().zip(&skin.weights) {
            influences.u32s(&j.map(u32::from)).vec4(*w);
        }
    }
    let mut offsets = Bytes::default();
    for t in &p.morph_targets {
        let at = |v: &Option<Vec<Vec3>>, i: usize| v.as_ref().map_or(Vec3::ZERO, |v| v[i]);
        for i in 0..p.vertex_count() {
            for o in [at(&t.positions, i), at(&t.normals, i), at(&t.tangents, i)] {
                offsets.vec4(o.extend(0.0));
            }
        }
    }
    Some(Ok(DeformInputs {
        influences: storage(device, "skin influences", influences.0, 32),
        offsets: storage(device, "morph offsets", offsets.0, 48),
        targets: p.morph_targets.len() as u32,
        flat_normals: p.flat_normals,
        has_influences: p.skin.is_some(),
    }))
}

/// The storage buffers the pre-pass binds at once (`shaders/scene/skinning.wgsl`).
const STORAGE_BUFFERS: u32 = 6;

/// Why the device cannot run the pre-pass at all, if it cannot: it binds fewer storage
/// buffers per stage than the shader's six (WebGL-class "downlevel" limits allow four).
pub fn refusal(device: &wgpu::Device) -> Option<String> {
    let n = device.limits().max_storage_buffers_per_shader_stage;
    (n < STORAGE_BUFFERS).then(|| {
        format!(
            "skinned and morphed meshes are drawn unposed: posing binds {STORAGE_BUFFERS} storage buffers and the device allows {n} per stage"
        )
    })
}

/// One primitive of one entity, posed into its own buffer.
struct PrimitiveJob {
    group: wgpu::BindGroup,
    /// Its draw in `GpuScene::draws`, and the primitive in the entity's mesh.
    draw: usize,
    primitive: usize,
    invocations: u32,
    posed: wgpu::Buffer,
}

/// An entity whose mesh is posed: its joint matrices and morph weights, shared by its
/// primitives.
struct EntityJob {
    entity: usize,
    joints: wgpu::Buffer,
    weights: wgpu::Buffer,
    primitives: Vec<PrimitiveJob>,
}

pub struct Skinning {
    pipeline: wgpu::ComputePipeline,
    jobs: Vec<EntityJob>,
}

impl Skinning {
    /// The pre-pass for every deformed entity of `scene`, its draws pointed at the posed
    /// buffers, and the inputs of a first pose (which the next frame dispatches). `None`
    /// when nothing is deformed.
    pub fn new(
        gpu: &crate::Gpu,
        scene: &Scene,
        meshes: &[Vec<Option<PrimitiveBuffers>>],
        draws: &mut [Draw],
        draws_of_entity: &[Range<usize>],
    ) -> Option<Skinning> {
        let device = &gpu.device;
        let deformed: Vec<usize> = (0..scene.entities.len())
            .filter(|&e| scene.is_deformed(e))
            .collect();
        if deformed.is_empty() || refusal(device).is_some() {
            return None;
        }
        let module = gpu
            .modules
            .scene(device, "scene/skinning.wgsl")
            .expect("the built-in skinning shader is tested to compose");
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("skinning"),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let layout = pipeline.get_bind_group_layout(0);
        let mut jobs = Vec::new();
        for entity in deformed {
            let e = &scene.entities[entity];
            let Some(uploaded) = e.mesh.and_then(|m| meshes.get(m)) else {
                continue;
            };
            let joint_count = e
                .skin
                .and_then(|s| scene.skins.get(s))
                .map_or(0, |s| s.joints.len());
            let joints = storage(
                device,
                "joint matrices",
                Vec::new(),
                64 * joint_count.max(1),
            );
            let weights = storage(
                device,
                "morph weights",
                Vec::new(),
                4 * e.morph_weights.len().max(1),
            );
            let mut primitives = Vec::new();
            // The entity's draws follow its mesh's primitives that have triangles, in order.
            let mut draw = draws_of_entity[entity].start;
            for (index, p) in uploaded.iter().enumerate() {
                let Some(p) = p else { continue };
                let this_draw = draw;
                draw += 1;
                let Some(Ok(inputs)) = &p.deform else {
                    continue;
                };
                let vertex_count = p.vertex_count;
                let posed = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("posed vertices"),
                    size: vertex_count as u64 * VERTEX_STRIDE,
                    usage: wgpu::BufferUsages::STORAGE
                        | wgpu::BufferUsages::VERTEX
                        | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                });
                let skinned = inputs.has_influences && e.skin.is_some();
                let mut params = Bytes::default();
                params
                    .u32s(&[
                        vertex_count,
                        inputs.targets,
                        skinned as u32,
                        inputs.flat_normals as u32,
                        joint_count.max(1) as u32,
                    ])
                    .align(16);
                let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("skinning params"),
                    contents: &params.0,
                    usage: wgpu::BufferUsages::UNIFORM,
                });
                let buffers = [
                    &params,
                    &p.vertices,
                    &inputs.influences,
                    &inputs.offsets,
                    &weights,
                    &joints,
                    &posed,
                ];
                let entries: Vec<wgpu::BindGroupEntry> = buffers
                    .iter()
                    .enumerate()
                    .map(|(i, b)| wgpu::BindGroupEntry {
                        binding: i as u32,
                        resource: b.as_entire_binding(),
                    })
                    .collect();
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("skinning"),
                    layout: &layout,
                    entries: &entries,
                });
                draws[this_draw].vertices = posed.clone();
                primitives.push(PrimitiveJob {
                    group,
                    draw: this_draw,
                    primitive: index,
                    invocations: if inputs.flat_normals {
                        vertex_count / 3
                    } else {
                        vertex_count
                    },
                    posed,
                });
            }
            jobs.push(EntityJob {
                entity,
                joints,
                weights,
                primitives,
            });
        }
        let skinning = Skinning { pipeline, jobs };
        skinning.follow(gpu, scene, draws);
        Some(skinning)
    }

    /// Follows `scene`'s pose (its world transforms and morph weights up to date): writes
    /// the joint matrices and weights the next dispatch reads, and moves the draws' boxes.
    /// The posed vertices change only when a frame records the dispatch (`record`).
    pub fn follow(&self, gpu: &crate::Gpu, scene: &Scene, draws: &mut [Draw]) {
        let queue = &gpu.queue;
        for job in &self.jobs {
            let e = &scene.entities[job.entity];
            let matrices = scene.joint_matrices(job.entity);
            if !matrices.is_empty() {
                let mut b = Bytes::default();
                for m in &matrices {
                    b.mat4(*m);
                }
                queue.write_buffer(&job.joints, 0, &b.0);
            }
            if !e.morph_weights.is_empty() {
                let mut b = Bytes::default();
                b.f32s(&e.morph_weights);
                queue.write_buffer(&job.weights, 0, &b.0);
            }
            let mesh = &scene.meshes[e.mesh.expect("a posed entity draws a mesh")];
            for p in &job.primitives {
                let local = scene.posed_primitive_bounds(
                    job.entity,
                    &mesh.primitives[p.primitive],
                    &matrices,
                );
                let d = &mut draws[p.draw];
                d.local_bounds = local;
                let world = local.transformed(&e.world);
                d.bounds_min = world.min;
                d.bounds_max = world.max;
            }
        }
    }

    /// The posing dispatches, one compute pass labelled `label`: every deformed primitive
    /// of every entity, from the joint matrices and weights `follow` last wrote.
    pub fn record<'a>(&'a self, label: &'a str, out: &mut Commands<'a>) {
        out.push(Command::BeginCompute {
            label,
            stamps: Default::default(),
        });
        out.push(Command::ComputePipeline(&self.pipeline));
        for p in self.jobs.iter().flat_map(|j| &j.primitives) {
            out.push(Command::BindGroup(0, &p.group));
            out.push(Command::Dispatch([p.invocations.div_ceil(64), 1, 1]));
        }
    }

    /// The posed vertex buffers of `entity`, one per deformed primitive with triangles, in
    /// mesh order (72 bytes a vertex, `VertexIn` of scene/frame.wgsl), for readback.
    pub fn posed_buffers(&self, entity: usize) -> Vec<(usize, &wgpu::Buffer)> {
        self.jobs
            .iter()
            .filter(|j| j.entity == entity)
            .flat_map(|j| j.primitives.iter().map(|p| (p.primitive, &p.posed)))
            .collect()
    }
}
