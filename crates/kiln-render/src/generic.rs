//! The shaders of generic passes: each pass's checked interface and its composed module.

use kiln_graph::desc::GraphDesc;
use kiln_graph::plan::PlannedPass;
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

/// The checked interface of each generic pass, by its index in the composed graph: the
/// executor finds a planned pass's shader through `PlannedPass::declared_index`.
#[derive(Clone, Default)]
pub struct GenericShaders {
    /// Per pass of the graph, in declaration order; `None` for passes that are not generic
    /// or whose shader did not check.
    passes: Vec<Option<(PassInterface, Arc<ComposedShader>)>>,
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
        let mut interfaces: std::collections::HashMap<String, PassInterface> =
            kiln_shader::check_graph(desc, library, sources, diags)
                .into_iter()
                .map(|i| (i.pass.clone(), i))
                .collect();
        let passes = desc
            .passes
            .iter()
            .map(|p| {
                let interface = interfaces.remove(&*p.name.value)?;
                match library.load(&interface.shader) {
                    ShaderStatus::Ready(module) => Some((interface, module)),
                    _ => None,
                }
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

    /// The interface of a planned pass, by its declaration index; `None` when the plan
    /// comes from another graph than these shaders were checked for.
    pub fn of(&self, pass: &PlannedPass) -> Option<(&PassInterface, &Arc<ComposedShader>)> {
        let (i, m) = self.passes.get(pass.declared_index)?.as_ref()?;
        (*i.pass == *pass.name).then_some((i, m))
    }

    /// The interface of the pass named `pass`, for callers without a plan.
    pub fn interface(&self, pass: &str) -> Option<(&PassInterface, &Arc<ComposedShader>)> {
        self.passes
            .iter()
            .flatten()
            .find(|(i, _)| i.pass == pass)
            .map(|(i, m)| (i, m))
    }
}
