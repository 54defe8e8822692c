//! Captures: a copy of a chosen texture taken every frame, in the frame's own command
//! stream, right after the last pass of the schedule that writes it. A transient texture
//! shares its memory with others whose lifetimes do not overlap (`Plan::physical_textures`),
//! so after the frame its texture may hold another resource; the copy, made before any
//! later pass can reuse that memory, keeps what the resource held.
//!
//! The copy is of mip 0 of one layer: layer 0 by default, or the layer asked for (an array
//! layer of a 2D array, a depth slice of a 3D texture). The capture's texture is 2D for
//! a 2D or 2D-array source and a 3D texture of one slice for a 3D source, since wgpu copies
//! between textures of one dimension. Depth and stencil formats are copied whole-aspect
//! into a texture of the same format, which wgpu allows because a layer's mip 0 is a whole
//! subresource. Multisampled textures are refused: their copy would be multisampled too.
//!
//! The source needs `COPY_SRC` and its attachments must be stored, which the compiler
//! gives the textures listed in `CompileOptions::capture` without lengthening their
//! lifetimes (`read_back` does lengthen them, which forbids sharing their memory later).

use crate::Gpu;
use crate::commands::{Command, Commands};
use kiln_graph::plan::access::COPY_SRC;
use kiln_graph::plan::{Plan, ResourceShape};

struct Capture {
    resource: String,
    layer: u32,
    /// The texture the resource lives in this plan.
    source: wgpu::Texture,
    /// The capture's own texture.
    texture: wgpu::Texture,
    /// The schedule index of the pass the copy follows.
    after_pass: usize,
}

/// The captures of one executor.
#[derive(Default)]
pub struct Captures {
    list: Vec<Capture>,
}

/// Where and what to copy for a capture of `resource` in `plan`, or why it cannot be.
fn plan_copy(plan: &Plan, resource: &str, layer: u32) -> Result<(usize, wgpu::Extent3d), String> {
    let r = plan
        .resources
        .iter()
        .find(|r| *r.name == *resource)
        .ok_or_else(|| {
            format!("`{resource}` is not in the plan: no kept pass uses it, or the graph has none")
        })?;
    let ResourceShape::Texture {
        width,
        height,
        depth_or_layers,
        samples,
        ..
    } = r.desc
    else {
        return Err(format!(
            "`{resource}` is a buffer; only textures are captured"
        ));
    };
    if r.usages.0 & COPY_SRC == 0 {
        return Err(format!(
            "`{resource}` cannot be copied from in this plan: list it in \
             `CompileOptions::capture` so the compiler gives it COPY_SRC and stores its \
             attachments"
        ));
    }
    if samples > 1 {
        return Err(format!(
            "`{resource}` is multisampled ({samples} samples): its copy would be too, and \
             cannot be previewed; capture the texture it resolves into"
        ));
    }
    if layer >= depth_or_layers {
        return Err(format!(
            "`{resource}` has {depth_or_layers} layers or slices; there is no layer {layer}"
        ));
    }
    let accesses = |p: &kiln_graph::plan::PlannedPass| {
        p.accesses
            .iter()
            .filter(|a| *a.resource == *resource)
            .map(|a| a.access)
            .collect::<Vec<_>>()
    };
    let last_writer = plan
        .passes
        .iter()
        .rposition(|p| accesses(p).iter().any(|a| a.writes()));
    // A resource no pass writes (an import only read) holds the same contents all frame.
    let last_user = plan.passes.iter().rposition(|p| !accesses(p).is_empty());
    let after_pass = last_writer
        .or(last_user)
        .ok_or_else(|| format!("no pass of the plan uses `{resource}`"))?;
    Ok((
        after_pass,
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    ))
}

fn capture_descriptor(source: &wgpu::Texture, size: wgpu::Extent3d) -> wgpu::TextureDescriptor<'_> {
    wgpu::TextureDescriptor {
        label: Some("kiln capture"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: match source.dimension() {
            wgpu::TextureDimension::D3 => wgpu::TextureDimension::D3,
            _ => wgpu::TextureDimension::D2,
        },
        format: source.format(),
        usage: wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::COPY_SRC
            | wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    }
}

/// Whether `old` can take a capture of `desc`: its descriptor is the same.
fn fits(old: &wgpu::Texture, desc: &wgpu::TextureDescriptor<'_>) -> bool {
    old.size() == desc.size && old.format() == desc.format && old.dimension() == desc.dimension
}

/// A capture of `resource` in `plan`, whose texture is `source`; `old` is a capture texture
/// to keep when it fits. A copy wgpu would refuse is found here, by encoding one copy
/// (never submitted) in an error scope, and its reason returned.
fn make(
    gpu: &Gpu,
    plan: &Plan,
    source: Option<&wgpu::Texture>,
    resource: &str,
    layer: u32,
    old: Option<wgpu::Texture>,
) -> Result<Capture, String> {
    let (after_pass, size) = plan_copy(plan, resource, layer)?;
    let source = source
        .ok_or_else(|| format!("`{resource}` has no texture in this executor"))?
        .clone();
    let desc = capture_descriptor(&source, size);
    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
    let texture = match old {
        Some(t) if fits(&t, &desc) => t,
        _ => gpu.device.create_texture(&desc),
    };
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("kiln capture check"),
        });
    crate::commands::encode(
        &mut encoder,
        &[Command::CopyLayer {
            src: &source,
            layer,
            dst: &texture,
        }],
        None,
    );
    drop(encoder.finish());
    if let Some(e) = pollster::block_on(scope.pop()) {
        return Err(format!("`{resource}` cannot be copied: {e}"));
    }
    Ok(Capture {
        resource: resource.to_string(),
        layer,
        source,
        texture,
        after_pass,
    })
}

impl Captures {
    /// Capture `layer` of `resource` (living in `source`) from the next frame on, in place
    /// of any capture of it already registered; refused, that one stays.
    pub fn add(
        &mut self,
        gpu: &Gpu,
        plan: &Plan,
        source: Option<&wgpu::Texture>,
        resource: &str,
        layer: u32,
    ) -> Result<(), String> {
        let existing = self.list.iter().position(|c| c.resource == resource);
        let old = existing.map(|i| self.list[i].texture.clone());
        // A refused capture leaves the one registered before it.
        let capture = make(gpu, plan, source, resource, layer, old)?;
        match existing {
            Some(i) => self.list[i] = capture,
            None => self.list.push(capture),
        }
        Ok(())
    }

    /// Stop capturing `resource`; whether it was captured.
    pub fn remove(&mut self, resource: &str) -> bool {
        let before = self.list.len();
        self.list.retain(|c| c.resource != resource);
        self.list.len() != before
    }

    /// The copy of `resource` the last frame made.
    pub fn texture(&self, resource: &str) -> Option<&wgpu::Texture> {
        self.list
            .iter()
            .find(|c| c.resource == resource)
            .map(|c| &c.texture)
    }

    /// The captured resources, with the layer of each.
    pub fn names(&self) -> impl Iterator<Item = (&str, u32)> {
        self.list.iter().map(|c| (c.resource.as_str(), c.layer))
    }

    /// The copies that follow schedule step `pass`. With no capture this pushes nothing, so
    /// the frame's commands are exactly those of its passes.
    pub fn record_after<'a>(&'a self, pass: usize, out: &mut Commands<'a>) {
        for c in self.list.iter().filter(|c| c.after_pass == pass) {
            out.push(Command::CopyLayer {
                src: &c.source,
                layer: c.layer,
                dst: &c.texture,
            });
        }
    }

    /// These captures for a new plan: each is made again where its resource can still be
    /// captured, keeping its texture where the descriptor is the same; the rest come back
    /// with the reason.
    pub fn carry_over<'t>(
        self,
        gpu: &Gpu,
        plan: &Plan,
        texture_of: impl Fn(&str) -> Option<&'t wgpu::Texture>,
    ) -> (Captures, Vec<(String, String)>) {
        let mut kept = Captures::default();
        let mut dropped = Vec::new();
        for c in self.list {
            let source = texture_of(&c.resource);
            match make(gpu, plan, source, &c.resource, c.layer, Some(c.texture)) {
                Ok(capture) => kept.list.push(capture),
                Err(why) => dropped.push((c.resource, why)),
            }
        }
        (kept, dropped)
    }
}
