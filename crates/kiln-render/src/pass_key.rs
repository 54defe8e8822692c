//! What a pass implementation was made from, so a re-plan can keep the implementations
//! whose inputs did not change. Two keys that differ only in parameters let a pass take
//! the new values in place (`PassImpl::params_changed`); any other difference makes it anew.

use crate::generic::GenericShaders;
use crate::pass::CreateContext;
use crate::resources::Bound;
use kiln_graph::plan::PlannedPass;
use std::hash::{Hash, Hasher};

/// The wgpu object a resource of the pass lives in.
#[derive(Clone, Debug, PartialEq)]
enum BoundObject {
    Texture(wgpu::Texture),
    Buffer(wgpu::Buffer, u64, u64),
    Missing,
}

#[derive(Clone, Debug)]
pub struct PassKey {
    /// The pass as planned, without its parameters, transitions and declaration index:
    /// kind, shader, entry, slots, dispatch and accesses (with their load and store
    /// operations).
    shape: PlannedPass,
    params: Vec<(String, kiln_graph::compile::validate::ParamValue)>,
    /// The objects behind every resource the pass names, in access then slot order.
    bound: Vec<BoundObject>,
    /// The composed source of a generic pass's shader.
    shader: Option<u64>,
    /// The depth direction scene passes were built for.
    reversed_z: Option<bool>,
}

/// A hash of a composed shader: of its naga module, which holds every import it used.
pub fn shader_hash(shader: &kiln_shader::ComposedShader) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    format!("{:?}", shader.module).hash(&mut h);
    h.finish()
}

/// `shader_hash` of a shared shader, computed once per `Arc`: the shader library hands
/// out one `Arc` per composed shader until it reloads, so a re-plan does not hash the
/// same module again.
pub fn shared_shader_hash(shader: &std::sync::Arc<kiln_shader::ComposedShader>) -> u64 {
    type Known = Vec<(std::sync::Weak<kiln_shader::ComposedShader>, u64)>;
    static KNOWN: std::sync::Mutex<Known> = std::sync::Mutex::new(Vec::new());
    let mut known = KNOWN.lock().unwrap_or_else(|p| p.into_inner());
    known.retain(|(w, _)| w.strong_count() > 0);
    if let Some((_, h)) = known
        .iter()
        .find(|(w, _)| std::ptr::eq(w.as_ptr(), std::sync::Arc::as_ptr(shader)))
    {
        return *h;
    }
    let h = shader_hash(shader);
    known.push((std::sync::Arc::downgrade(shader), h));
    h
}

impl PassKey {
    pub fn of(ctx: &CreateContext<'_>, pass: &PlannedPass, shaders: &GenericShaders) -> PassKey {
        let names = pass
            .accesses
            .iter()
            .map(|a| &a.resource)
            .chain(pass.slots.iter().map(|(_, r)| r));
        let bound = names
            .map(|n| match ctx.resource(n) {
                Some(Bound::Texture { texture, .. }) => BoundObject::Texture(texture.clone()),
                Some(Bound::Buffer {
                    buffer,
                    offset,
                    size,
                }) => BoundObject::Buffer(buffer.clone(), offset, size),
                None => BoundObject::Missing,
            })
            .collect();
        let mut shape = pass.clone();
        let params = std::mem::take(&mut shape.params);
        // Bookkeeping that moves when other passes change, not an input of this one.
        shape.transitions.clear();
        shape.declared_index = 0;
        let shader = shaders.of(pass).map(|(interface, shader)| {
            let mut h = std::collections::hash_map::DefaultHasher::new();
            // The interface without the parameters' values, which the pass can take in
            // place.
            let mut shape = interface.clone();
            if let Some(params) = &mut shape.params {
                for m in &mut params.members {
                    if matches!(m.source, kiln_shader::params::ParamSource::Graph(_)) {
                        m.source = kiln_shader::params::ParamSource::Zero;
                    }
                }
            }
            format!("{shape:?}").hash(&mut h);
            shared_shader_hash(shader).hash(&mut h);
            if let Some(v) = &shaders.fullscreen_vertex {
                shared_shader_hash(v).hash(&mut h);
            }
            h.finish()
        });
        PassKey {
            shape,
            params,
            bound,
            shader,
            reversed_z: ctx.scene.map(|s| s.camera.projection.reversed_z()),
        }
    }

    /// Made from the same inputs, parameters aside.
    pub fn same_shape(&self, other: &PassKey) -> bool {
        self.shape == other.shape
            && self.bound == other.bound
            && self.shader == other.shader
            && self.reversed_z == other.reversed_z
    }

    pub fn same_params(&self, other: &PassKey) -> bool {
        self.params == other.params
    }
}
