//! Image-based lighting prepared once per environment map: the prefiltered specular chain
//! and the irradiance map depend only on the map's texels (intensity and rotation are
//! applied when shading), so a second scene with the same map, or an edit that changes
//! only its intensity, reuses them. Keyed by a hash of the texels; the few most recent
//! maps are kept.

use super::ibl::{MipLevel, irradiance_map, mip_chain, specular_chain};
use kiln_scene::environment::EnvironmentMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex};

/// Enough for an editor swapping between a handful of maps; each 1k map holds about
/// 12 MB of prefiltered levels.
const KEPT: usize = 4;

pub struct PreparedEnvironment {
    /// The map at level 0, then its GGX-prefiltered levels.
    pub specular: Vec<MipLevel>,
    pub irradiance: MipLevel,
}

struct Cache {
    entries: Vec<(u64, Arc<PreparedEnvironment>)>,
    preparations: u64,
}

static CACHE: Mutex<Cache> = Mutex::new(Cache {
    entries: Vec::new(),
    preparations: 0,
});

fn texel_hash(map: &EnvironmentMap) -> u64 {
    let mut h = std::collections::hash_map::DefaultHasher::new();
    (map.width, map.height).hash(&mut h);
    for t in &map.rgb {
        t.map(f32::to_bits).hash(&mut h);
    }
    h.finish()
}

/// The prepared lighting of `map`, computed now only if no recent map had the same texels.
pub fn prepare(map: &EnvironmentMap) -> Arc<PreparedEnvironment> {
    let key = texel_hash(map);
    let mut cache = CACHE.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(i) = cache.entries.iter().position(|(k, _)| *k == key) {
        let entry = cache.entries.remove(i);
        let prepared = entry.1.clone();
        cache.entries.push(entry);
        return prepared;
    }
    // Prepared while holding the lock, so two scenes loading one map at once do the work
    // once.
    let boxes = mip_chain(map);
    let prepared = Arc::new(PreparedEnvironment {
        specular: specular_chain(&boxes),
        irradiance: irradiance_map(&boxes),
    });
    cache.preparations += 1;
    if cache.entries.len() == KEPT {
        cache.entries.remove(0);
    }
    cache.entries.push((key, prepared.clone()));
    prepared
}

/// How many maps have been prepared in this process (not found in the cache).
pub fn preparations() -> u64 {
    CACHE.lock().unwrap_or_else(|p| p.into_inner()).preparations
}
