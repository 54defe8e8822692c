//! Shader modules made once per device and source. Composing a scene shader with naga_oil
//! and handing a module to wgpu costs milliseconds; a re-plan or a second executor on the
//! same device asks for the same modules again, so they are kept here keyed by their
//! composed source.

use crate::pass_key::shader_hash;
use std::hash::{Hash, Hasher};
use std::sync::Mutex;

/// Enough for every shader of a few graphs; an editor that keeps changing one shader
/// drops the oldest versions.
const KEPT: usize = 128;

#[derive(Default)]
pub struct ModuleCache {
    modules: Mutex<Vec<(u64, wgpu::ShaderModule)>>,
}

impl ModuleCache {
    fn get_or(
        &self,
        key: u64,
        make: impl FnOnce() -> Result<wgpu::ShaderModule, String>,
    ) -> Result<wgpu::ShaderModule, String> {
        let mut modules = self.modules.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, m)) = modules.iter().find(|(k, _)| *k == key) {
            return Ok(m.clone());
        }
        let module = make()?;
        if modules.len() == KEPT {
            modules.remove(0);
        }
        modules.push((key, module.clone()));
        Ok(module)
    }

    /// One of the built-in scene shaders (`crate::scene_shaders`), whose source is fixed
    /// in the binary.
    pub fn scene(&self, device: &wgpu::Device, path: &str) -> Result<wgpu::ShaderModule, String> {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        ("scene", path).hash(&mut h);
        self.get_or(h.finish(), || {
            crate::scene_shaders::scene_module(device, path)
        })
    }

    /// A composed shader of a generic pass.
    pub fn composed(
        &self,
        device: &wgpu::Device,
        shader: &kiln_shader::ComposedShader,
        label: &str,
    ) -> wgpu::ShaderModule {
        self.get_or(shader_hash(shader), || {
            Ok(crate::generic::shader_module(device, shader, label))
        })
        .expect("making a module from checked naga IR does not fail here")
    }

    /// How many modules are held.
    pub fn len(&self) -> usize {
        self.modules.lock().unwrap_or_else(|p| p.into_inner()).len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
