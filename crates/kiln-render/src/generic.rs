//! The shaders of generic passes: each pass's checked interface and its composed module.

use kiln_graph::desc::GraphDesc;
use kiln_graph::{Diagnostics, Sources};
use kiln_shader::{ComposedShader, PassInterface, ShaderLibrary, ShaderStatus};
use std::sync::Arc;

pub const FULLSCREEN_VERTEX: &str = "common/fullscreen.wgsl";

/// A wgpu module from a composed shader's naga IR, so wgpu does not parse the WGSL again.
pub fn shader_module(
    device: &wgpu::Device,
    shader: &ComposedShader,
    label: &str,
) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(shader.module.clone())),
    })
}

#[derive(Default)]
pub struct GenericShaders {
    passes: Vec<(PassInterface, Arc<ComposedShader>)>,
    /// The vertex stage every fullscreen pass shares (`common/fullscreen.wgsl`).
    pub fullscreen_vertex: Option<Arc<ComposedShader>>,
}

impl GenericShaders {
    /// Check every generic pass of the graph against its shader; diagnostics (with spans in
    /// both the WGSL and the graph) go to `diags`.
    pub fn load(
        desc: &GraphDesc,
        library: &mut ShaderLibrary,
        sources: &mut Sources,
        diags: &mut Diagnostics,
    ) -> GenericShaders {
        let interfaces = kiln_shader::check_graph(desc, library, sources, diags);
        let passes = interfaces
            .into_iter()
            .filter_map(|i| match library.load(&i.shader) {
                ShaderStatus::Ready(module) => Some((i, module)),
                _ => None,
            })
            .collect();
        let fullscreen_vertex = match library.load(FULLSCREEN_VERTEX) {
            ShaderStatus::Ready(m) => Some(m),
            _ => None,
        };
        GenericShaders {
            passes,
            fullscreen_vertex,
        }
    }

    pub fn interface(&self, pass: &str) -> Option<(&PassInterface, &Arc<ComposedShader>)> {
        self.passes
            .iter()
            .find(|(i, _)| i.pass == pass)
            .map(|(i, m)| (i, m))
    }
}
