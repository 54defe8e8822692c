//! Shader modules made once per device and source. Composing a scene shader with naga_oil
//! and handing a module to wgpu costs milliseconds; a re-plan or a second executor on the
//! same device asks for the same modules again, so they are kept here keyed by their
//! composed source.

use crate::pass_key::shared_shader_hash;
use std::hash::{Hash, Hasher};
use std::sync::Mutex;

/// Enough for every shader of a few graphs; an editor that keeps changing one shader
/// drops the oldest versions.
const KEPT: usize = 128;

#[derive(Default)]
pub struct ModuleCache {
    modules: Mutex<Vec<(u64, wgpu::ShaderModule)>>,
    /// Compute pipelines by shader, entry point and layout: a graph of thousands of passes
    /// running one shader compiles it once.
    compute: Mutex<Vec<(u64, wgpu::ComputePipeline)>>,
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
        shader: &std::sync::Arc<kiln_shader::ComposedShader>,
        label: &str,
    ) -> wgpu::ShaderModule {
        self.get_or(shared_shader_hash(shader), || {
            Ok(crate::generic::shader_module(device, shader, label))
        })
        .expect("making a module from checked naga IR does not fail here")
    }

    /// The compute pipeline for `shader`'s `entry` over bind groups whose layout entries
    /// hash to `layout_key`, made by `make` the first time.
    pub fn compute_pipeline(
        &self,
        shader: &std::sync::Arc<kiln_shader::ComposedShader>,
        entry: &str,
        layout_key: u64,
        make: impl FnOnce() -> wgpu::ComputePipeline,
    ) -> wgpu::ComputePipeline {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (shared_shader_hash(shader), entry, layout_key).hash(&mut h);
        let key = h.finish();
        let mut pipelines = self.compute.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, p)) = pipelines.iter().find(|(k, _)| *k == key) {
            return p.clone();
        }
        let pipeline = make();
        if pipelines.len() == KEPT {
            pipelines.remove(0);
        }
        pipelines.push((key, pipeline.clone()));
        pipeline
    }

    /// How many modules are held.
    pub fn len(&self) -> usize {
        self.modules.lock().unwrap_or_else(|p| p.into_inner()).len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
