//! Realization: the plan's physical textures and buffer arena become wgpu objects, created
//! with exactly the usages the plan derived. Realizing again (after a resize or a graph edit)
//! keeps every object whose descriptor is unchanged and creates only the rest.

use crate::texture_bytes::texture_bytes;
use kiln_graph::desc::Origin;
use kiln_graph::plan::{Plan, ResourceShape};

/// What wgpu needs to create one texture, and what decides whether an old one can stay.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TextureKey {
    pub format: wgpu::TextureFormat,
    pub width: u32,
    pub height: u32,
    pub depth_or_layers: u32,
    pub is_3d: bool,
    pub mips: u32,
    pub samples: u32,
    pub usage: wgpu::TextureUsages,
}

impl TextureKey {
    fn descriptor<'a>(&self, label: &'a str) -> wgpu::TextureDescriptor<'a> {
        wgpu::TextureDescriptor {
            label: Some(label),
            size: wgpu::Extent3d {
                width: self.width,
                height: self.height,
                depth_or_array_layers: self.depth_or_layers,
            },
            mip_level_count: self.mips,
            sample_count: self.samples,
            dimension: if self.is_3d {
                wgpu::TextureDimension::D3
            } else {
                wgpu::TextureDimension::D2
            },
            format: self.format,
            usage: self.usage,
            view_formats: &[],
        }
    }
}

pub struct ArenaBuffer {
    pub base: u64,
    pub usage: wgpu::BufferUsages,
    pub buffer: wgpu::Buffer,
}

pub struct RealizedTexture {
    pub key: TextureKey,
    pub texture: wgpu::Texture,
}

/// The wgpu objects of one plan.
pub struct Realization {
    /// One per `plan.physical_textures`, in slot order.
    pub physical: Vec<RealizedTexture>,
    /// Imported and history textures, by resource name. The output is created here too,
    /// with `COPY_SRC` added so it can be read back.
    pub persistent: Vec<(String, RealizedTexture)>,
    /// The transient-buffer arena, split into buffers no pass uses twice
    /// (`buffer_groups`); each holds arena bytes `base..base + size`.
    pub arena: Vec<ArenaBuffer>,
    /// Per plan resource: the arena buffer it is in.
    pub arena_buffer_of: Vec<Option<usize>>,
    /// Imported and history buffers, by resource name.
    pub persistent_buffers: Vec<(String, wgpu::Buffer)>,
    pub stats: RealizeStats,
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RealizeStats {
    pub textures_created: usize,
    pub textures_kept: usize,
    pub buffers_created: usize,
    /// Bytes of the transient textures and the arena, measured from the created objects.
    pub transient_bytes: u64,
    pub persistent_bytes: u64,
}

/// Create (or keep from `previous`) every object the plan needs.
pub fn realize(device: &wgpu::Device, plan: &Plan, previous: Option<Realization>) -> Realization {
    let mut stats = RealizeStats::default();
    let (mut old_physical, mut old_persistent, mut old_arena, mut old_buffers) = match previous {
        Some(p) => (p.physical, p.persistent, p.arena, p.persistent_buffers),
        None => (Vec::new(), Vec::new(), Vec::new(), Vec::new()),
    };
    let take_or_create = |key: TextureKey,
                          label: &str,
                          pool: &mut Vec<RealizedTexture>,
                          stats: &mut RealizeStats| {
        if let Some(i) = pool.iter().position(|t| t.key == key) {
            stats.textures_kept += 1;
            return pool.swap_remove(i);
        }
        stats.textures_created += 1;
        let texture = device.create_texture(&key.descriptor(label));
        RealizedTexture { key, texture }
    };
    // A slot takes back its own texture first; only then do the slots left take any
    // texture of their key. With several textures of one key, taking any of them would
    // swap objects between slots, and every pass bound to a swapped slot would have to be
    // made again.
    let keys: Vec<TextureKey> = plan
        .physical_textures
        .iter()
        .map(|p| {
            let mut usage = p.usages.texture();
            if p.transient_attachment {
                usage |= wgpu::TextureUsages::TRANSIENT_ATTACHMENT;
            }
            TextureKey {
                format: p.format,
                width: p.width,
                height: p.height,
                depth_or_layers: p.depth_or_layers,
                is_3d: p.dimension == wgpu::TextureDimension::D3,
                mips: p.mips,
                samples: p.samples,
                usage,
            }
        })
        .collect();
    let mut old_by_slot: Vec<Option<RealizedTexture>> = std::mem::take(&mut old_physical)
        .into_iter()
        .map(Some)
        .collect();
    let mut own: Vec<Option<RealizedTexture>> = keys
        .iter()
        .enumerate()
        .map(|(slot, key)| {
            old_by_slot
                .get_mut(slot)
                .and_then(|t| t.take_if(|t| t.key == *key))
        })
        .collect();
    old_physical.extend(old_by_slot.into_iter().flatten());
    let physical: Vec<RealizedTexture> = plan
        .physical_textures
        .iter()
        .zip(keys)
        .zip(own.iter_mut())
        .map(|((p, key), own)| {
            let t = match own.take() {
                Some(t) => {
                    stats.textures_kept += 1;
                    t
                }
                None => {
                    let label = format!("kiln physical t{} ({})", p.slot, p.resources.join(", "));
                    take_or_create(key, &label, &mut old_physical, &mut stats)
                }
            };
            stats.transient_bytes += texture_bytes(&t.texture);
            t
        })
        .collect();
    let mut persistent = Vec::new();
    for r in plan
        .resources
        .iter()
        .filter(|r| r.origin != Origin::Transient)
    {
        let ResourceShape::Texture {
            format,
            width,
            height,
            depth_or_layers,
            dimension,
            mips,
            samples,
        } = r.desc
        else {
            continue;
        };
        let mut usage = r.usages.texture();
        if r.origin == Origin::Imported {
            // Imported textures are filled or read outside the graph.
            usage |= wgpu::TextureUsages::COPY_SRC | wgpu::TextureUsages::COPY_DST;
        }
        let key = TextureKey {
            format,
            width,
            height,
            depth_or_layers,
            is_3d: dimension == wgpu::TextureDimension::D3,
            mips,
            samples,
            usage,
        };
        let mut pool: Vec<RealizedTexture> =
            match old_persistent.iter().position(|(n, _)| **n == *r.name) {
                Some(i) => vec![old_persistent.swap_remove(i).1],
                None => Vec::new(),
            };
        let t = take_or_create(key, &r.name, &mut pool, &mut stats);
        stats.persistent_bytes += texture_bytes(&t.texture);
        persistent.push((r.name.to_string(), t));
    }
    let (groups, arena_buffer_of) = crate::buffer_groups::group_buffers(plan);
    let arena: Vec<ArenaBuffer> = groups
        .iter()
        .map(|g| {
            let usage = g.members.iter().fold(wgpu::BufferUsages::empty(), |u, &m| {
                u | plan.resources[m].usages.buffer()
            });
            let kept = old_arena
                .iter()
                .position(|a| a.base == g.base && a.buffer.size() == g.size && a.usage == usage);
            let a = match kept {
                Some(i) => old_arena.swap_remove(i),
                None => {
                    stats.buffers_created += 1;
                    ArenaBuffer {
                        base: g.base,
                        usage,
                        buffer: device.create_buffer(&wgpu::BufferDescriptor {
                            label: Some("kiln transient buffer arena"),
                            size: g.size,
                            usage,
                            mapped_at_creation: false,
                        }),
                    }
                }
            };
            stats.transient_bytes += a.buffer.size();
            a
        })
        .collect();
    let mut persistent_buffers = Vec::new();
    for r in plan
        .resources
        .iter()
        .filter(|r| r.origin != Origin::Transient)
    {
        let ResourceShape::Buffer { size } = r.desc else {
            continue;
        };
        let mut usage = r.usages.buffer();
        if r.origin == Origin::Imported {
            // Imported buffers are filled or read outside the graph.
            usage |= wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
        }
        let kept = old_buffers
            .iter()
            .position(|(n, b)| **n == *r.name && b.size() == size && b.usage() == usage);
        let buffer = match kept {
            Some(i) => old_buffers.swap_remove(i).1,
            None => {
                stats.buffers_created += 1;
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(&r.name),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            }
        };
        stats.persistent_bytes += buffer.size();
        persistent_buffers.push((r.name.to_string(), buffer));
    }
    Realization {
        physical,
        persistent,
        arena,
        arena_buffer_of,
        persistent_buffers,
        stats,
    }
}
