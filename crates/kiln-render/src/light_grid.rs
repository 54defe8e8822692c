//! A tiled light grid read back from the GPU: the layout `shaders/common/light_grid.wgsl`
//! gives, decoded, and the overflow that `kiln render` reports every frame.
//!
//! A light grid is the buffer a compute pass with a `max_lights_per_tile` parameter writes
//! (`tiled_lights.wgsl`, the `light_cull` pass of `forward_plus`).

use crate::readback::{ReadbackError, read_buffer};
use crate::{Executor, Gpu};
use kiln_graph::plan::{Plan, PlannedPass, ResourceShape};

/// Pixels per tile side, `TILE` in light_grid.wgsl.
pub const TILE: u32 = 16;
const LISTED_SLOT: usize = 0;
const TOUCHING_SLOT: usize = 1;
const FIRST_INDEX_SLOT: usize = 2;

#[derive(Clone, Debug, PartialEq)]
pub struct LightGrid {
    pub tiles_x: u32,
    pub tiles_y: u32,
    words_per_tile: usize,
    words: Vec<u32>,
}

/// Tiles whose lights did not all fit, in one frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Overflow {
    pub tiles: usize,
    /// Light-tile pairs left out of the lists.
    pub dropped: u64,
    /// The most lights touching any one tile.
    pub worst: u32,
}

impl LightGrid {
    /// The grid of a `width` x `height` target from the buffer's bytes.
    pub fn from_bytes(bytes: &[u8], width: u32, height: u32) -> Result<LightGrid, String> {
        let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
        let tiles = (tiles_x * tiles_y) as usize;
        let words: Vec<u32> = bytes
            .chunks_exact(4)
            .map(|b| u32::from_le_bytes(b.try_into().expect("4 bytes")))
            .collect();
        if tiles == 0 || words.len() < tiles * 2 {
            return Err(format!(
                "a light grid for {width}x{height} needs at least {} bytes, has {}",
                tiles * 8,
                bytes.len()
            ));
        }
        Ok(LightGrid {
            tiles_x,
            tiles_y,
            words_per_tile: words.len() / tiles,
            words,
        })
    }

    pub fn tile_count(&self) -> usize {
        (self.tiles_x * self.tiles_y) as usize
    }

    fn slot(&self, tile: usize, slot: usize) -> u32 {
        let word = self.words[tile * self.words_per_tile + slot / 2];
        (word >> (16 * (slot % 2))) & 0xffff
    }

    /// The tile holding pixel (x, y).
    pub fn tile_at(&self, x: u32, y: u32) -> usize {
        ((y / TILE) * self.tiles_x + x / TILE) as usize
    }

    /// The light indices the tile lists, in increasing order.
    pub fn listed(&self, tile: usize) -> Vec<u32> {
        let n = self.slot(tile, LISTED_SLOT) as usize;
        (0..n)
            .map(|k| self.slot(tile, FIRST_INDEX_SLOT + k))
            .collect()
    }

    /// How many lights touch the tile; more than `listed` means it overflowed.
    pub fn touching(&self, tile: usize) -> u32 {
        self.slot(tile, TOUCHING_SLOT)
    }

    pub fn overflow(&self) -> Overflow {
        let mut o = Overflow::default();
        for tile in 0..self.tile_count() {
            let (listed, touching) = (self.slot(tile, LISTED_SLOT), self.touching(tile));
            o.worst = o.worst.max(touching);
            if touching > listed {
                o.tiles += 1;
                o.dropped += u64::from(touching - listed);
            }
        }
        o
    }
}

/// The light-culling passes of a plan, with the grid buffer each writes.
pub fn light_grid_writers(plan: &Plan) -> Vec<(&PlannedPass, String)> {
    plan.passes
        .iter()
        .filter(|p| p.kind == "compute" && p.params.iter().any(|(k, _)| k == "max_lights_per_tile"))
        .filter_map(|p| {
            let grid = p.accesses.iter().find(|a| {
                a.access.writes()
                    && plan.resources.iter().any(|r| {
                        r.name == a.resource && matches!(r.desc, ResourceShape::Buffer { .. })
                    })
            })?;
            Some((p, grid.resource.to_string()))
        })
        .collect()
}

/// Read the grid `name` of an executor's last frame; the plan must keep it for reading.
pub fn read_light_grid(gpu: &Gpu, exec: &Executor, name: &str) -> Result<LightGrid, String> {
    let (buffer, offset, size) = exec
        .buffer(name)
        .ok_or(format!("the plan has no buffer `{name}`"))?;
    let bytes = read_buffer(gpu, buffer, offset, size).map_err(|e: ReadbackError| e.to_string())?;
    LightGrid::from_bytes(&bytes, exec.plan.width, exec.plan.height)
}

impl LightGrid {
    /// The grid as an RGBA8 image of the `width` x `height` frame: each pixel is its tile's
    /// count of listed lights, from black (none) through blue, green and yellow to red at
    /// `full` lights; an overflowed tile is white.
    pub fn heat_map(&self, width: u32, height: u32, full: u32) -> Vec<u8> {
        let mut rgba = Vec::with_capacity((width * height * 4) as usize);
        for y in 0..height {
            for x in 0..width {
                let tile = self.tile_at(x, y);
                let listed = self.slot(tile, LISTED_SLOT);
                let colour = if self.touching(tile) > listed {
                    [255, 255, 255]
                } else {
                    heat(listed as f32 / full.max(1) as f32)
                };
                rgba.extend_from_slice(&[colour[0], colour[1], colour[2], 255]);
            }
        }
        rgba
    }
}

/// A colour ramp over [0, 1]: black, blue, green, yellow, red.
fn heat(t: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 5] = [
        [0.0, 0.0, 0.0],
        [0.0, 0.2, 1.0],
        [0.0, 0.9, 0.2],
        [1.0, 0.9, 0.0],
        [1.0, 0.0, 0.0],
    ];
    let x = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let mix = |c: usize| ((STOPS[i][c] * (1.0 - f) + STOPS[i + 1][c] * f) * 255.0).round() as u8;
    [mix(0), mix(1), mix(2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 x 1 tile grid of 4 words per tile: listed, touching, then indices.
    fn grid(tiles: [(u16, u16, &[u16]); 2]) -> LightGrid {
        let mut bytes = Vec::new();
        for (listed, touching, indices) in tiles {
            let mut slots = vec![listed, touching];
            slots.extend_from_slice(indices);
            slots.resize(8, 0);
            for s in slots {
                bytes.extend_from_slice(&s.to_le_bytes());
            }
        }
        LightGrid::from_bytes(&bytes, 32, 16).unwrap()
    }

    #[test]
    fn slots_decode_low_half_first() {
        let g = grid([(3, 3, &[1, 4, 9]), (2, 7, &[0, 2])]);
        assert_eq!(g.listed(0), vec![1, 4, 9]);
        assert_eq!(g.listed(1), vec![0, 2]);
        assert_eq!(g.touching(1), 7);
        assert_eq!(g.tile_at(17, 3), 1);
        assert_eq!(
            g.overflow(),
            Overflow {
                tiles: 1,
                dropped: 5,
                worst: 7
            }
        );
    }

    #[test]
    fn the_heat_map_shows_counts_and_overflow() {
        let g = grid([(0, 0, &[]), (2, 7, &[0, 2])]);
        let image = g.heat_map(32, 16, 4);
        assert_eq!(&image[..4], &[0, 0, 0, 255]);
        assert_eq!(&image[16 * 4..16 * 4 + 4], &[255, 255, 255, 255]);
        assert_eq!(heat(0.5), [0, 230, 51]);
    }

    #[test]
    fn a_buffer_too_small_for_the_frame_is_refused() {
        assert!(LightGrid::from_bytes(&[0; 8], 32, 16).is_err());
    }
}
