//! Every triangle of a scene in world space, in f64: each entity's world matrix applied to
//! its mesh's primitives, with what the ray casts need to know of the material.

use glam::DVec3;
use kiln_scene::material::AlphaMode;
use kiln_scene::scene::Scene;

/// One world-space triangle; counter-clockwise (seen from the front) like the meshes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    pub vertices: [DVec3; 3],
    /// Whether the rasterizer draws its back face too.
    pub double_sided: bool,
}

impl Triangle {
    pub fn new(a: DVec3, b: DVec3, c: DVec3) -> Triangle {
        Triangle {
            vertices: [a, b, c],
            double_sided: false,
        }
    }

    /// The unnormalized geometric normal, on the front side: (b - a) × (c - a).
    pub fn normal(&self) -> DVec3 {
        let [a, b, c] = self.vertices;
        (b - a).cross(c - a)
    }
}

/// Which of a scene's surfaces block rays.
///
/// - Opaque surfaces do.
/// - Masked surfaces do when their constant alpha (the material's base-color alpha) reaches
///   the cutoff, and not at all below it, where the rasterizer discards every fragment.
///   The alpha of the base-color texture and vertex colors is not evaluated: a masked
///   surface with a textured cutout counts as solid.
/// - Blended surfaces never do: they write no depth, so neither the depth prepass that
///   GTAO reads nor a shadow map sees them.
pub fn blocks_rays(alpha_mode: AlphaMode, base_alpha: f32) -> bool {
    match alpha_mode {
        AlphaMode::Opaque => true,
        AlphaMode::Mask { cutoff } => base_alpha >= cutoff,
        AlphaMode::Blend => false,
    }
}

/// The triangles of every mesh instance of `scene` whose material [`blocks_rays`], in world
/// space. The scene's world matrices must be current (loaders leave them so). The winding
/// is the one the rasterizer is given: a mirroring world matrix turns it clockwise for
/// both, since the raster pipelines do not flip their front face for it either.
/// Degenerate triangles (zero area in f64) are left out: no ray can hit them.
pub fn scene_triangles(scene: &Scene) -> Vec<Triangle> {
    let mut out = Vec::new();
    for entity in &scene.entities {
        let Some(mesh) = entity.mesh else { continue };
        let world = entity.world.as_dmat4();
        for primitive in &scene.meshes[mesh].primitives {
            let material = &scene.materials[primitive.material];
            if !blocks_rays(material.alpha_mode, material.base_color_factor.w) {
                continue;
            }
            let positions: Vec<DVec3> = primitive
                .positions
                .iter()
                .map(|p| world.transform_point3(p.as_dvec3()))
                .collect();
            for tri in primitive.indices.chunks_exact(3) {
                let [a, b, c] = [0, 1, 2].map(|k| positions[tri[k] as usize]);
                let triangle = Triangle {
                    vertices: [a, b, c],
                    double_sided: material.double_sided,
                };
                if triangle.normal() != DVec3::ZERO {
                    out.push(triangle);
                }
            }
        }
    }
    out
}
