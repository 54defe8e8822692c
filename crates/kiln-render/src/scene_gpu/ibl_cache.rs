//! Image-based lighting prepared once per environment map and device: the box mips and the
//! irradiance map on the CPU, the GGX-prefiltered specular chain on the GPU
//! (`ibl_gpu.rs`; 4.5 times faster than the CPU chain even on lavapipe, which the CPU
//! version now checks in `tests/ibl_gpu.rs`). All of it depends only on the map's texels
//! (intensity and rotation are applied when shading), so a second scene with the same
//! map, or an edit of its intensity alone, reuses it. Each `Gpu` keeps its own cache
//! (`Gpu::environments`), keyed by a hash of the texels; the few most recent maps are
//! kept. (wgpu's `Device` equality compares ids that two instances can share, so a cache
//! keyed by device would hand one device another's textures.)

use super::ibl::{irradiance_map, mip_chain};
use kiln_scene::environment::EnvironmentMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex};

/// Enough for an editor swapping between a handful of maps; a 1k map's chain takes
/// about 5 MB of GPU memory.
const KEPT: usize = 4;

pub struct PreparedEnvironment {
    /// Rgba16Float: the map at level 0, then its GGX-prefiltered levels.
    pub specular: wgpu::TextureView,
    pub levels: u32,
    /// E / π per normal (`ibl::irradiance_map`), Rgba16Float.
    pub irradiance: wgpu::TextureView,
}

/// The maps prepared on one device.
#[derive(Default)]
pub struct EnvironmentCache {
    inner: Mutex<Cache>,
}

#[derive(Default)]
struct Cache {
    entries: Vec<(u64, Arc<PreparedEnvironment>)>,
    preparations: u64,
}

impl EnvironmentCache {
    /// How many maps were prepared on this device (not found in the cache).
    pub fn preparations(&self) -> u64 {
        self.inner
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .preparations
    }
}

fn texel_hash(map: &EnvironmentMap) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (map.width, map.height).hash(&mut h);
    for t in &map.rgb {
        t.map(f32::to_bits).hash(&mut h);
    }
    h.finish()
}

/// The prepared lighting of `map` on `gpu`'s device, made now only if no recent map had
/// the same texels there.
pub fn prepare(gpu: &crate::Gpu, map: &EnvironmentMap) -> Result<Arc<PreparedEnvironment>, String> {
    let key = texel_hash(map);
    let mut cache = gpu
        .environments
        .inner
        .lock()
        .unwrap_or_else(|p| p.into_inner());
    if let Some(i) = cache.entries.iter().position(|(k, _)| *k == key) {
        let entry = cache.entries.remove(i);
        let prepared = entry.1.clone();
        cache.entries.push(entry);
        return Ok(prepared);
    }
    // Prepared while holding the lock, so two scenes loading one map at once do the work
    // once.
    let boxes = mip_chain(map);
    let module = gpu.modules.scene(&gpu.device, "scene/prefilter.wgsl")?;
    let (chain, levels) =
        super::ibl_gpu::specular_chain((&gpu.device, &gpu.queue), &module, &boxes);
    let irradiance = super::textures::environment(
        &gpu.device,
        &gpu.queue,
        std::slice::from_ref(&irradiance_map(&boxes)),
    );
    let prepared = Arc::new(PreparedEnvironment {
        specular: chain.create_view(&Default::default()),
        levels,
        irradiance,
    });
    cache.preparations += 1;
    if cache.entries.len() == KEPT {
        cache.entries.remove(0);
    }
    cache.entries.push((key, prepared.clone()));
    Ok(prepared)
}
