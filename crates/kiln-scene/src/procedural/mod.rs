//! Meshes made from parameters: a plane, a box, a UV sphere and a noise terrain.

pub mod cube;
pub mod grid;
pub mod noise;
pub mod sphere;
pub mod terrain;

use crate::mesh::VertexData;
use glam::{Vec2, Vec3};

/// The largest grid or sphere resolution accepted, so a typo cannot ask for billions of
/// vertices.
pub const MAX_RESOLUTION: u32 = 4096;

#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// In the xz plane, facing +y, centred on the origin.
    Plane {
        size: Vec2,
        subdivisions: u32,
    },
    /// Centred on the origin.
    Cube {
        size: Vec3,
    },
    /// A UV sphere centred on the origin: `segments` around the y axis, `rings` from pole to
    /// pole.
    Sphere {
        radius: f32,
        segments: u32,
        rings: u32,
    },
    Terrain(terrain::TerrainParams),
}

impl Shape {
    /// A short name for the mesh list: "plane", "cube"...
    pub fn kind_name(&self) -> &'static str {
        match self {
            Shape::Plane { .. } => "plane",
            Shape::Cube { .. } => "cube",
            Shape::Sphere { .. } => "sphere",
            Shape::Terrain(_) => "terrain",
        }
    }

    /// Vertex data with normals and UVs; tangents are left to MikkTSpace.
    pub fn vertex_data(&self) -> VertexData {
        match self {
            Shape::Plane { size, subdivisions } => {
                grid::grid(*size, (*subdivisions, *subdivisions), |_| 0.0)
            }
            Shape::Cube { size } => cube::cube(*size),
            Shape::Sphere {
                radius,
                segments,
                rings,
            } => sphere::uv_sphere(*radius, *segments, *rings),
            Shape::Terrain(params) => terrain::terrain(params),
        }
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use crate::mesh::VertexData;

    /// Every triangle faces away from `inside` (counter-clockwise seen from outside).
    pub fn all_triangles_face_out(d: &VertexData, inside: glam::Vec3) -> bool {
        d.indices.chunks(3).all(|t| {
            let (a, b, c) = (
                d.positions[t[0] as usize],
                d.positions[t[1] as usize],
                d.positions[t[2] as usize],
            );
            let n = (b - a).cross(c - a);
            n.dot((a + b + c) / 3.0 - inside) > 0.0
        })
    }
}
