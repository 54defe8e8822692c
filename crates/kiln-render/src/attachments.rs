//! Render-pass attachments from a planned pass: which targets, with the load and store
//! operations the compiler derived. Built once per plan and kept by the pass, so a frame
//! only points at them.

use crate::resources::Bound;
use kiln_graph::compile::usage::{Load, Store};
use kiln_graph::desc::{Access, LoadOp};
use kiln_graph::plan::PlannedPass;

pub struct ColorTarget {
    pub view: wgpu::TextureView,
    pub resolve: Option<wgpu::TextureView>,
    pub ops: wgpu::Operations<wgpu::Color>,
}

pub struct DepthTarget {
    pub view: wgpu::TextureView,
    /// `None` for a read-only depth attachment.
    pub ops: Option<wgpu::Operations<f32>>,
}

#[derive(Default)]
pub struct RenderTarget {
    pub colors: Vec<ColorTarget>,
    pub depth: Option<DepthTarget>,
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

impl RenderTarget {
    /// One cleared and stored depth layer, as a shadow cascade draws into.
    pub fn depth_only(view: wgpu::TextureView, format: wgpu::TextureFormat, clear: f32) -> Self {
        RenderTarget {
            depth: Some(DepthTarget {
                view,
                ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                }),
            }),
            depth_format: Some(format),
            ..RenderTarget::default()
        }
    }
}

/// The attachments of a raster pass; `lookup` finds a resource by name. DontCare loads
/// become clears: wgpu's DontCare is an unsafe promise to overwrite every pixel, which a
/// generic pass cannot make for its shader.
pub fn render_target<'a>(
    pass: &PlannedPass,
    lookup: impl Fn(&str) -> Option<Bound<'a>>,
) -> RenderTarget {
    let mut out = RenderTarget::default();
    let resolve = pass
        .accesses
        .iter()
        .find(|a| a.access == Access::Resolve)
        .and_then(|a| match lookup(&a.resource) {
            Some(Bound::Texture { view, .. }) => Some(view.clone()),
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
                out.colors.push(ColorTarget {
                    view: view.clone(),
                    resolve: if multisampled { resolve.clone() } else { None },
                    ops: wgpu::Operations {
                        load,
                        store: store(a.store),
                    },
                });
                out.color_formats.push(texture.format());
            }
            Access::Depth(op) => {
                let load = match op {
                    LoadOp::Clear(c) => wgpu::LoadOp::Clear(c[0] as f32),
                    LoadOp::Load => wgpu::LoadOp::Load,
                    LoadOp::DontCare => wgpu::LoadOp::Clear(0.0),
                };
                out.depth = Some(DepthTarget {
                    view: view.clone(),
                    ops: Some(wgpu::Operations {
                        load,
                        store: store(a.store),
                    }),
                });
                out.depth_format = Some(texture.format());
            }
            Access::DepthReadOnly => {
                out.depth = Some(DepthTarget {
                    view: view.clone(),
                    ops: None,
                });
                out.depth_format = Some(texture.format());
                out.depth_read_only = true;
            }
            _ => {}
        }
    }
    out
}
