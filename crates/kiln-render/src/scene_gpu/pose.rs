//! Posing an uploaded scene at a moment of its animations: the scene's clips are sampled,
//! and only the transforms of the entities they move are written to the GPU copy, in place;
//! skinned and morphed meshes follow as those edits land (their joint matrices and weights
//! are written, their pose marked stale) and the next frame's `skinning` pass poses them.
//! `kiln render --time` and the editor's play and scrub both go through here.

use super::GpuScene;
use super::edit::SceneEdit;
use kiln_scene::Scene;

/// The entities some clip moves, each once.
pub fn animated_entities(scene: &Scene) -> Vec<usize> {
    let mut animated: Vec<usize> = scene
        .animations
        .iter()
        .flat_map(|c| c.channels.iter().map(|ch| ch.entity))
        .collect();
    animated.sort_unstable();
    animated.dedup();
    animated
}

/// The length of the scene's animations: its longest clip, 0 with none.
pub fn duration(scene: &Scene) -> f32 {
    scene
        .animations
        .iter()
        .map(|c| c.duration())
        .fold(0.0, f32::max)
}

/// Pose `scene` at `time` seconds and follow it in `gpu_scene`. A scene with no animations
/// is left as it is.
pub fn pose(
    gpu: &crate::Gpu,
    scene: &mut Scene,
    gpu_scene: &mut GpuScene,
    time: f32,
) -> Result<(), String> {
    if scene.animations.is_empty() {
        return Ok(());
    }
    scene.apply_animation(time).map_err(|e| e.to_string())?;
    for entity in animated_entities(scene) {
        gpu_scene
            .apply(gpu, scene, &SceneEdit::Transform(entity))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}
