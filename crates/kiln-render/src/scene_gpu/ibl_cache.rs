//! Image-based lighting prepared once per environment map and device: the box mips and the
//! irradiance map on the CPU, the GGX-prefiltered specular chain on the GPU
//! (`ibl_gpu.rs`; 4.5 times faster than the CPU chain even on lavapipe, which the CPU
//! version now checks in `tests/ibl_gpu.rs`). All of it depends only on the map's texels
//! and its prefilter sample counts (intensity and rotation are applied when shading), so a
//! second scene with the same map, or an edit of its intensity alone, reuses it. Each `Gpu`
//! keeps its own cache (`Gpu::environments`), keyed by a hash of the texels and the sample
//! counts; the few most recent maps are kept. (wgpu's `Device` equality compares ids that two instances can share, so a cache
//! keyed by device would hand one device another's textures.)

use super::ibl::{irradiance_map, mip_chain};
use super::prefilter_timer::PrefilterTimer;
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
    /// The GPU time of the specular prefilter, read when asked (`prefilter_gpu_ms`).
    timer: Option<PrefilterTimer>,
}

impl PreparedEnvironment {
    /// Milliseconds of GPU time the specular chain's prefilter took, from timestamps before
    /// its first dispatch and after its last; `None` on a device without timestamp queries
    /// or for a map with nothing to prefilter. The first call waits for the GPU. On lavapipe
    /// these compute timestamps do not follow the work (a tenth of a millisecond for
    /// seconds), so `kiln bench` costs the prefilter by wall time and reports these beside.
    pub fn prefilter_gpu_ms(&self, gpu: &crate::Gpu) -> Option<f64> {
        self.timer.as_ref()?.ms(&gpu.device, &gpu.queue)
    }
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

/// What the prepared lighting depends on: the texels and the prefilter's sample counts.
fn key(map: &EnvironmentMap) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (map.width, map.height, map.prefilter_samples).hash(&mut h);
    for t in &map.rgb {
        t.map(f32::to_bits).hash(&mut h);
    }
    h.finish()
}

/// The prepared lighting of `map` on `gpu`'s device, made now only if no recent map had
/// the same texels and sample counts there.
pub fn prepare(gpu: &crate::Gpu, map: &EnvironmentMap) -> Result<Arc<PreparedEnvironment>, String> {
    let key = key(map);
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
    let chain = super::ibl_gpu::specular_chain(
        (&gpu.device, &gpu.queue),
        &module,
        &boxes,
        &map.prefilter_samples,
    );
    let irradiance = super::textures::environment(
        &gpu.device,
        &gpu.queue,
        std::slice::from_ref(&irradiance_map(&boxes)),
    );
    let prepared = Arc::new(PreparedEnvironment {
        specular: chain.texture.create_view(&Default::default()),
        levels: chain.levels,
        irradiance,
        timer: chain.timer,
    });
    cache.preparations += 1;
    if cache.entries.len() == KEPT {
        cache.entries.remove(0);
    }
    cache.entries.push((key, prepared.clone()));
    Ok(prepared)
}
