//! A frame as a flat list of commands. Passes append to it (the executor's own CPU work:
//! culling, choosing pipelines and draws), and `encode` turns it into wgpu calls, one call
//! per command. Keeping the two apart lets the executor's cost be measured without wgpu's
//! (`benches/executor.rs`).

use crate::attachments::RenderTarget;
use std::ops::Range;

pub enum Command<'a> {
    /// Ends any open pass and begins a render pass on `target`.
    BeginRender {
        label: &'a str,
        target: &'a RenderTarget,
        stamps: Stamps,
    },
    /// Ends any open pass and begins a compute pass.
    BeginCompute {
        label: &'a str,
        stamps: Stamps,
    },
    RenderPipeline(&'a wgpu::RenderPipeline),
    ComputePipeline(&'a wgpu::ComputePipeline),
    BindGroup(u32, &'a wgpu::BindGroup),
    VertexBuffer(u32, &'a wgpu::Buffer),
    IndexBuffer(&'a wgpu::Buffer, wgpu::IndexFormat),
    Draw {
        vertices: Range<u32>,
        instances: Range<u32>,
    },
    DrawIndexed {
        indices: Range<u32>,
        instances: Range<u32>,
    },
    Dispatch([u32; 3]),
    /// Ends any open pass; copies mip 0 of the whole texture.
    CopyTexture {
        src: &'a wgpu::Texture,
        dst: &'a wgpu::Texture,
    },
    /// Ends any open pass; copies mip 0 of one layer (or depth slice) of `src` into the
    /// whole of `dst`, a texture of one layer: a capture (`crate::capture`).
    CopyLayer {
        src: &'a wgpu::Texture,
        layer: u32,
        dst: &'a wgpu::Texture,
    },
    /// Ends any open pass.
    CopyBuffer {
        src: &'a wgpu::Buffer,
        src_offset: u64,
        dst: &'a wgpu::Buffer,
        dst_offset: u64,
        size: u64,
    },
}

/// Timestamp query indices written at the start and the end of a wgpu pass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stamps {
    pub begin: Option<u32>,
    pub end: Option<u32>,
}

#[derive(Default)]
pub struct Commands<'a> {
    list: Vec<Command<'a>>,
}

impl<'a> Commands<'a> {
    /// An empty list with room for `n` commands.
    pub fn with_capacity(n: usize) -> Commands<'a> {
        Commands {
            list: Vec::with_capacity(n),
        }
    }

    /// Empty the list, keeping its memory for the next frame.
    pub fn clear(&mut self) {
        self.list.clear();
    }

    pub fn push(&mut self, command: Command<'a>) {
        self.list.push(command);
    }

    /// Begin a render pass on `target`; `stamp` places its timestamps later.
    pub fn begin_render(&mut self, label: &'a str, target: &'a RenderTarget) {
        self.push(Command::BeginRender {
            label,
            target,
            stamps: Stamps::default(),
        });
    }

    pub fn len(&self) -> usize {
        self.list.len()
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    pub fn as_slice(&self) -> &[Command<'a>] {
        &self.list
    }

    /// Time the graph pass whose commands start at `from` with query pair `pair`: the first
    /// wgpu pass it began writes the start, the last one the end, so a pass made of several
    /// wgpu passes (the shadow cascades) is timed whole.
    pub fn stamp(&mut self, from: usize, pair: u32) {
        let mut begins = self.list[from..].iter_mut().filter_map(|c| match c {
            Command::BeginRender { stamps, .. } | Command::BeginCompute { stamps, .. } => {
                Some(stamps)
            }
            _ => None,
        });
        let Some(first) = begins.next() else { return };
        first.begin = Some(pair * 2);
        match begins.last() {
            Some(last) => last.end = Some(pair * 2 + 1),
            None => first.end = Some(pair * 2 + 1),
        }
    }
}

// Only one lives, on the stack, while a frame is encoded; boxing would allocate per pass.
#[allow(clippy::large_enum_variant)]
enum Open {
    None,
    Render(wgpu::RenderPass<'static>),
    Compute(wgpu::ComputePass<'static>),
}

/// End the open pass, if any, by dropping it.
fn end(open: &mut Open) {
    *open = Open::None;
}

/// Timestamp queries per query set: wgpu's most. A pass's two stamps (2k and 2k + 1) always
/// fall in one set.
pub const QUERIES_PER_SET: u32 = wgpu::QUERY_SET_MAX_QUERIES;

/// Record `commands` into `encoder`. `queries` receives the timestamps the commands name,
/// query i in set i / QUERIES_PER_SET.
/// A draw or dispatch outside a pass of its type is a bug in a pass kind: it is skipped in
/// release builds and stops debug builds.
pub fn encode(
    encoder: &mut wgpu::CommandEncoder,
    commands: &[Command<'_>],
    queries: Option<&[wgpu::QuerySet]>,
) {
    let mut open = Open::None;
    for command in commands {
        match command {
            Command::BeginRender {
                label,
                target,
                stamps,
            } => {
                end(&mut open);
                let mut colors: [Option<wgpu::RenderPassColorAttachment<'_>>; 8] =
                    Default::default();
                for (slot, c) in colors.iter_mut().zip(&target.colors) {
                    *slot = Some(wgpu::RenderPassColorAttachment {
                        view: &c.view,
                        depth_slice: None,
                        resolve_target: c.resolve.as_ref(),
                        ops: c.ops,
                    });
                }
                let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: Some(label),
                    color_attachments: &colors[..target.colors.len().min(8)],
                    depth_stencil_attachment: target.depth.as_ref().map(|d| {
                        wgpu::RenderPassDepthStencilAttachment {
                            view: &d.view,
                            depth_ops: d.ops,
                            stencil_ops: None,
                        }
                    }),
                    timestamp_writes: queries.and_then(|q| render_stamps(q, *stamps)),
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                open = Open::Render(pass.forget_lifetime());
            }
            Command::BeginCompute { label, stamps } => {
                end(&mut open);
                let pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some(label),
                    timestamp_writes: queries.and_then(|q| compute_stamps(q, *stamps)),
                });
                open = Open::Compute(pass.forget_lifetime());
            }
            Command::CopyTexture { src, dst } => {
                end(&mut open);
                encoder.copy_texture_to_texture(
                    src.as_image_copy(),
                    dst.as_image_copy(),
                    src.size(),
                );
            }
            Command::CopyLayer { src, layer, dst } => {
                end(&mut open);
                encoder.copy_texture_to_texture(
                    wgpu::TexelCopyTextureInfo {
                        texture: src,
                        mip_level: 0,
                        origin: wgpu::Origin3d {
                            x: 0,
                            y: 0,
                            z: *layer,
                        },
                        aspect: wgpu::TextureAspect::All,
                    },
                    dst.as_image_copy(),
                    dst.size(),
                );
            }
            Command::CopyBuffer {
                src,
                src_offset,
                dst,
                dst_offset,
                size,
            } => {
                end(&mut open);
                encoder.copy_buffer_to_buffer(src, *src_offset, dst, *dst_offset, *size);
            }
            in_pass => match (&mut open, in_pass) {
                (Open::Render(p), Command::RenderPipeline(pipeline)) => p.set_pipeline(pipeline),
                (Open::Render(p), Command::BindGroup(i, g)) => p.set_bind_group(*i, *g, &[]),
                (Open::Render(p), Command::VertexBuffer(slot, b)) => {
                    p.set_vertex_buffer(*slot, b.slice(..))
                }
                (Open::Render(p), Command::IndexBuffer(b, format)) => {
                    p.set_index_buffer(b.slice(..), *format)
                }
                (
                    Open::Render(p),
                    Command::Draw {
                        vertices,
                        instances,
                    },
                ) => p.draw(vertices.clone(), instances.clone()),
                (Open::Render(p), Command::DrawIndexed { indices, instances }) => {
                    p.draw_indexed(indices.clone(), 0, instances.clone())
                }
                (Open::Compute(p), Command::ComputePipeline(pipeline)) => p.set_pipeline(pipeline),
                (Open::Compute(p), Command::BindGroup(i, g)) => p.set_bind_group(*i, *g, &[]),
                (Open::Compute(p), Command::Dispatch([x, y, z])) => {
                    p.dispatch_workgroups(*x, *y, *z)
                }
                _ => debug_assert!(false, "a command outside a pass of its type"),
            },
        }
    }
}

/// The query set a wgpu pass writes its stamps to, and their indices in it.
fn in_set(q: &[wgpu::QuerySet], s: Stamps) -> Option<(&wgpu::QuerySet, Option<u32>, Option<u32>)> {
    let first = s.begin.or(s.end)?;
    let set = q.get((first / QUERIES_PER_SET) as usize)?;
    let local = |i: Option<u32>| i.map(|i| i % QUERIES_PER_SET);
    Some((set, local(s.begin), local(s.end)))
}

fn render_stamps(q: &[wgpu::QuerySet], s: Stamps) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
    in_set(q, s).map(|(query_set, begin, end)| wgpu::RenderPassTimestampWrites {
        query_set,
        beginning_of_pass_write_index: begin,
        end_of_pass_write_index: end,
    })
}

fn compute_stamps(q: &[wgpu::QuerySet], s: Stamps) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
    in_set(q, s).map(|(query_set, begin, end)| wgpu::ComputePassTimestampWrites {
        query_set,
        beginning_of_pass_write_index: begin,
        end_of_pass_write_index: end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn begins(c: &Commands<'_>) -> Vec<Stamps> {
        c.as_slice()
            .iter()
            .filter_map(|c| match c {
                Command::BeginRender { stamps, .. } | Command::BeginCompute { stamps, .. } => {
                    Some(*stamps)
                }
                _ => None,
            })
            .collect()
    }

    #[test]
    fn a_pass_of_several_wgpu_passes_is_timed_from_first_to_last() {
        let target = RenderTarget::default();
        let mut c = Commands::default();
        c.push(Command::BeginCompute {
            label: "a",
            stamps: Stamps::default(),
        });
        c.stamp(0, 0);
        let from = c.len();
        for _ in 0..3 {
            c.push(Command::BeginRender {
                label: "b",
                target: &target,
                stamps: Stamps::default(),
            });
            c.push(Command::Draw {
                vertices: 0..3,
                instances: 0..1,
            });
        }
        c.stamp(from, 1);
        let none = Stamps::default();
        assert_eq!(
            begins(&c),
            [
                Stamps {
                    begin: Some(0),
                    end: Some(1)
                },
                Stamps {
                    begin: Some(2),
                    end: None
                },
                none,
                Stamps {
                    begin: None,
                    end: Some(3)
                },
            ]
        );
        // A pass with no wgpu pass of its own (a copy) is left untimed.
        let from = c.len();
        c.stamp(from, 2);
        assert_eq!(begins(&c).len(), 4);
    }
}
