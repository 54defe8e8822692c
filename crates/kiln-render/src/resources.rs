//! The plan's resources as wgpu objects: one view per texture resource and one buffer range
//! per buffer resource, created once per plan.

use crate::realize::Realization;
use kiln_graph::plan::{Plan, ResourceShape};

pub enum Bound<'a> {
    Texture {
        texture: &'a wgpu::Texture,
        view: &'a wgpu::TextureView,
    },
    Buffer {
        buffer: &'a wgpu::Buffer,
        offset: u64,
        size: u64,
    },
}

pub struct ResourceTable {
    /// Per plan resource: the texture it lives in (physical slot or persistent), and a view.
    views: Vec<Option<(TextureSource, wgpu::TextureView)>>,
}

#[derive(Clone, Copy)]
enum TextureSource {
    Physical(usize),
    Persistent(usize),
}

impl ResourceTable {
    pub fn new(plan: &Plan, realization: &Realization) -> ResourceTable {
        let views = plan
            .resources
            .iter()
            .map(|r| {
                let ResourceShape::Texture {
                    depth_or_layers,
                    dimension,
                    ..
                } = r.desc
                else {
                    return None;
                };
                let source = match r.physical_slot {
                    Some(slot) => TextureSource::Physical(slot as usize),
                    None => TextureSource::Persistent(
                        realization
                            .persistent
                            .iter()
                            .position(|(n, _)| **n == *r.name)?,
                    ),
                };
                let texture = texture_of(realization, source);
                let dimension = match (dimension, depth_or_layers) {
                    (wgpu::TextureDimension::D3, _) => wgpu::TextureViewDimension::D3,
                    (_, 1) => wgpu::TextureViewDimension::D2,
                    _ => wgpu::TextureViewDimension::D2Array,
                };
                let view = texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some(&r.name),
                    dimension: Some(dimension),
                    ..Default::default()
                });
                Some((source, view))
            })
            .collect();
        ResourceTable { views }
    }

    pub fn get<'a>(
        &'a self,
        plan: &Plan,
        realization: &'a Realization,
        name: &str,
    ) -> Option<Bound<'a>> {
        let i = plan.resources.iter().position(|r| &*r.name == name)?;
        let r = &plan.resources[i];
        match (&r.desc, &self.views[i]) {
            (ResourceShape::Texture { .. }, Some((source, view))) => Some(Bound::Texture {
                texture: texture_of(realization, *source),
                view,
            }),
            (ResourceShape::Buffer { size }, _) => match r.arena_offset {
                Some(offset) => {
                    let a = &realization.arena[realization.arena_buffer_of[i]?];
                    Some(Bound::Buffer {
                        buffer: &a.buffer,
                        offset: offset - a.base,
                        size: *size,
                    })
                }
                None => {
                    let (_, buffer) = realization
                        .persistent_buffers
                        .iter()
                        .find(|(n, _)| **n == *r.name)?;
                    Some(Bound::Buffer {
                        buffer,
                        offset: 0,
                        size: *size,
                    })
                }
            },
            _ => None,
        }
    }
}

fn texture_of(realization: &Realization, source: TextureSource) -> &wgpu::Texture {
    match source {
        TextureSource::Physical(i) => &realization.physical[i].texture,
        TextureSource::Persistent(i) => &realization.persistent[i].1.texture,
    }
}
