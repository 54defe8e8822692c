//! Render-pass attachments from a planned pass: which targets, with the load and store
//! operations the compiler derived.

use crate::resources::Bound;
use kiln_graph::compile::usage::{Load, Store};
use kiln_graph::desc::{Access, LoadOp};
use kiln_graph::plan::PlannedPass;

pub struct Attachments<'a> {
    pub colors: Vec<Option<wgpu::RenderPassColorAttachment<'a>>>,
    pub depth: Option<wgpu::RenderPassDepthStencilAttachment<'a>>,
    pub color_formats: Vec<wgpu::TextureFormat>,
    pub depth_format: Option<wgpu::TextureFormat>,
    pub depth_read_only: bool,
}

fn store(s: Option<Store>) -> wgpu::StoreOp {
    match s {
        Some(Store::Discard) => wgpu::StoreOp::Discard,
        _ => wgpu::StoreOp::Store,
    }
}

/// `lookup` finds a resource by name. DontCare loads become clears: wgpu's DontCare is an
/// unsafe promise to overwrite every pixel, which a generic pass cannot make for its shader.
pub fn attachments<'a>(
    pass: &PlannedPass,
    lookup: impl Fn(&str) -> Option<Bound<'a>>,
) -> Attachments<'a> {
    let mut out = Attachments {
        colors: Vec::new(),
        depth: None,
        color_formats: Vec::new(),
        depth_format: None,
        depth_read_only: false,
    };
    let resolve = pass
        .accesses
        .iter()
        .find(|a| a.access == Access::Resolve)
        .and_then(|a| match lookup(&a.resource) {
            Some(Bound::Texture { view, .. }) => Some(view),
            _ => None,
        });
    for a in &pass.accesses {
        let Some(Bound::Texture { texture, view }) = lookup(&a.resource) else {
            continue;
        };
        match a.access {
            Access::Color(op) => {
                let load = match (op, a.load) {
                    (LoadOp::Clear(c), _) => wgpu::LoadOp::Clear(wgpu::Color {
                        r: c[0],
                        g: c[1],
                        b: c[2],
                        a: c[3],
                    }),
                    (_, Some(Load::Load)) => wgpu::LoadOp::Load,
                    _ => wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                };
                let multisampled = texture.sample_count() > 1;
                out.colors.push(Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: if multisampled { resolve } else { None },
                    ops: wgpu::Operations {
                        load,
                        store: store(a.store),
                    },
                }));
                out.color_formats.push(texture.format());
            }
            Access::Depth(op) => {
                let load = match op {
                    LoadOp::Clear(c) => wgpu::LoadOp::Clear(c[0] as f32),
                    LoadOp::Load => wgpu::LoadOp::Load,
                    LoadOp::DontCare => wgpu::LoadOp::Clear(0.0),
                };
                out.depth = Some(wgpu::RenderPassDepthStencilAttachment {
                    view,
                    depth_ops: Some(wgpu::Operations {
                        load,
                        store: store(a.store),
                    }),
                    stencil_ops: None,
                });
                out.depth_format = Some(texture.format());
            }
            Access::DepthReadOnly => {
                out.depth = Some(wgpu::RenderPassDepthStencilAttachment {
                    view,
                    depth_ops: None,
                    stencil_ops: None,
                });
                out.depth_format = Some(texture.format());
                out.depth_read_only = true;
            }
            _ => {}
        }
    }
    out
}
