//! The scene's geometry on the GPU: vertex and index buffers uploaded once per mesh (shared
//! by every entity that draws it), one instance row per drawing entity (its world and
//! normal matrices, `Instance` in frame.wgsl), and the draw list that ties them together.

use super::bytes::Bytes;
use glam::{Mat4, Vec2, Vec3, Vec4};
use kiln_scene::aabb::Aabb;
use kiln_scene::mesh::Mesh;
use kiln_scene::scene::Scene;
use std::ops::Range;
use wgpu::util::DeviceExt;

/// One instance row: two matrices.
pub const INSTANCE_BYTES: usize = 128;

/// Position, normal, tangent, two UV sets and a color: 72 bytes per vertex.
pub const VERTEX_STRIDE: u64 = 72;

/// One primitive of a mesh, uploaded.
pub struct PrimitiveBuffers {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub material: usize,
    pub bounds: Aabb,
    pub vertex_count: u32,
    /// What the posing pre-pass reads, for a skinned or morphed primitive; why it cannot
    /// be posed on this device, for one whose buffers are too large to bind.
    pub deform: Option<Result<super::skinning::DeformInputs, String>>,
}

/// Upload a mesh's primitives; a primitive without triangles has nothing to draw (`None`).
pub fn upload_mesh(device: &wgpu::Device, mesh: &Mesh) -> Vec<Option<PrimitiveBuffers>> {
    mesh.primitives
        .iter()
        .enumerate()
        .map(|(index, p)| {
            if p.indices.is_empty() {
                return None;
            }
            let mut v = Bytes::default();
            for i in 0..p.positions.len() {
                let uv_a = p.uv0.as_ref().map_or(Vec2::ZERO, |u| u[i]);
                let uv_b = p.uv1.as_ref().map_or(uv_a, |u| u[i]);
                let color = p.colors.as_ref().map_or(Vec4::ONE, |c| c[i]);
                v.f32s(&p.positions[i].to_array())
                    .f32s(&p.normals[i].to_array())
                    .vec4(p.tangents[i])
                    .f32s(&uv_a.to_array())
                    .f32s(&uv_b.to_array())
                    .vec4(color);
            }
            let what = format!("mesh `{}` primitive {index}", mesh.name);
            let deform = super::skinning::deform_inputs(device, p, &what);
            // The pre-pass of a deformed primitive reads its bind pose as storage.
            let usage = match deform {
                Some(Ok(_)) => wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::STORAGE,
                _ => wgpu::BufferUsages::VERTEX,
            };
            let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&mesh.name),
                contents: &v.0,
                usage,
            });
            let mut ib = Bytes::default();
            ib.u32s(&p.indices);
            let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(&mesh.name),
                contents: &ib.0,
                usage: wgpu::BufferUsages::INDEX,
            });
            Some(PrimitiveBuffers {
                vertices,
                indices,
                index_count: p.indices.len() as u32,
                material: p.material,
                bounds: p.bounds,
                vertex_count: p.positions.len() as u32,
                deform,
            })
        })
        .collect()
}

/// One primitive of one entity.
pub struct Draw {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
    pub instance: u32,
    pub material: usize,
    /// The entity drawn, and the primitive's box in its space.
    pub entity: usize,
    pub local_bounds: Aabb,
    /// World-space box, for frustum culling.
    pub bounds_min: Vec3,
    pub bounds_max: Vec3,
}

/// An instance row for a world transform.
pub fn instance_row(world: Mat4) -> Bytes {
    let normal = Mat4::from_mat3(glam::Mat3::from_mat4(world).inverse().transpose());
    let mut b = Bytes::default();
    b.mat4(world).mat4(normal);
    b
}

/// The instance rows and draws of a scene, over meshes already uploaded.
pub struct Instances {
    /// One row per drawing entity; one identity row when none draws, since a binding
    /// cannot be empty.
    pub bytes: Vec<u8>,
    pub draws: Vec<Draw>,
    /// Per entity: its instance row, if it draws.
    pub row_of_entity: Vec<Option<u32>>,
    /// Per entity: its draws, contiguous in `draws`.
    pub draws_of_entity: Vec<Range<usize>>,
}

pub fn lay_out(
    scene: &Scene,
    meshes: &[Vec<Option<PrimitiveBuffers>>],
    material_count: usize,
) -> Instances {
    let mut bytes = Vec::new();
    let mut draws = Vec::new();
    let mut row_of_entity = Vec::with_capacity(scene.entities.len());
    let mut draws_of_entity = Vec::with_capacity(scene.entities.len());
    let mut row = 0u32;
    for (index, e) in scene.entities.iter().enumerate() {
        let first = draws.len();
        let Some(primitives) = e.mesh.and_then(|m| meshes.get(m)) else {
            row_of_entity.push(None);
            draws_of_entity.push(first..first);
            continue;
        };
        bytes.extend_from_slice(&instance_row(e.world).0);
        for p in primitives.iter().flatten() {
            let world = p.bounds.transformed(&e.world);
            draws.push(Draw {
                vertices: p.vertices.clone(),
                indices: p.indices.clone(),
                index_count: p.index_count,
                instance: row,
                material: p.material.min(material_count - 1),
                entity: index,
                local_bounds: p.bounds,
                bounds_min: world.min,
                bounds_max: world.max,
            });
        }
        row_of_entity.push(Some(row));
        draws_of_entity.push(first..draws.len());
        row += 1;
    }
    if bytes.is_empty() {
        bytes.extend_from_slice(&instance_row(Mat4::IDENTITY).0);
    }
    Instances {
        bytes,
        draws,
        row_of_entity,
        draws_of_entity,
    }
}
