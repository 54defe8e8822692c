//! A heightfield terrain: a grid displaced by fractal gradient noise.

use super::grid::grid;
use super::noise::fractal_noise;
use crate::mesh::VertexData;
use glam::Vec2;

#[derive(Clone, Debug, PartialEq)]
pub struct TerrainParams {
    /// Extent along x and z, in metres.
    pub size: Vec2,
    /// Quads along each side.
    pub resolution: u32,
    /// Heights lie in 0..height metres.
    pub height: f32,
    /// Noise octaves, each twice as fine as the one before.
    pub octaves: u32,
    pub seed: u32,
    /// Noise cycles of the coarsest octave across the terrain.
    pub frequency: f32,
}

/// The terrain height at `xz` (in the terrain's own space, centred on the origin).
pub fn height_at(params: &TerrainParams, xz: Vec2) -> f32 {
    let p = xz / params.size.max(Vec2::splat(f32::MIN_POSITIVE)) * params.frequency;
    (fractal_noise(p, params.octaves, params.seed) * 0.5 + 0.5) * params.height
}

pub fn terrain(params: &TerrainParams) -> VertexData {
    grid(params.size, (params.resolution, params.resolution), |xz| {
        height_at(params, xz)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(seed: u32) -> TerrainParams {
        TerrainParams {
            size: Vec2::new(100.0, 50.0),
            resolution: 32,
            height: 8.0,
            octaves: 5,
            seed,
            frequency: 3.0,
        }
    }

    #[test]
    fn terrain_is_deterministic_and_within_height() {
        let a = terrain(&params(7));
        let b = terrain(&params(7));
        let c = terrain(&params(8));
        assert_eq!(a.positions, b.positions);
        assert_ne!(a.positions, c.positions);
        assert_eq!(a.positions.len(), 33 * 33);
        assert!(a.positions.iter().all(|p| (0.0..=8.0).contains(&p.y)));
        let (lo, hi) = a
            .positions
            .iter()
            .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        assert!(hi - lo > 2.0, "the terrain has relief: {lo}..{hi}");
        assert!(
            a.positions
                .iter()
                .all(|p| p.x.abs() <= 50.0 && p.z.abs() <= 25.0)
        );
        // Vertices sit on the height function.
        let p = a.positions[100];
        assert_eq!(p.y, height_at(&params(7), Vec2::new(p.x, p.z)));
        // Normals point up-ish and are unit length.
        assert!(
            a.normals
                .unwrap()
                .iter()
                .all(|n| n.y > 0.0 && (n.length() - 1.0).abs() < 1e-5)
        );
    }
}
