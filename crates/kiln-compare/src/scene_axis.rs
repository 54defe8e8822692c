//! Sweeps of scene fields (`scene:environment.prefilter_samples=8,16,...`): each point's
//! scene is the scene file's text with the fields set (`kiln_graph::syntax::set`, which
//! keeps everything else as written) and built again from it, its relative paths read
//! from the scene's folder as before. Such a field costs the scene's build, not its
//! frames: a sweep of scene fields measures the environment's specular prefilter, the one
//! part of a build that a field changes and the GPU runs (`prefilter_wall_ms`).

use crate::rendered::Failure;
use crate::variant::{Setting, Target};
use kiln_graph::syntax::{Step, set};
use std::path::Path;

/// The scene file's text, read for a sweep of its fields: a `*.scene.ron` file, since a
/// glTF file has no fields of this kind.
pub fn read_scene_text(scene: &Path) -> Result<String, Failure> {
    let ron = scene
        .file_name()
        .is_some_and(|n| n.to_string_lossy().to_ascii_lowercase().ends_with(".ron"));
    if !ron {
        return Err(Failure::Input(format!(
            "`{}`: a sweep of scene fields needs a *.scene.ron scene",
            scene.display()
        )));
    }
    std::fs::read_to_string(scene)
        .map_err(|e| Failure::Environment(format!("cannot read `{}`: {e}", scene.display())))
}

/// The scene built from `text` with the scene fields of `settings` set.
pub fn scene_at(
    scene: &Path,
    text: &str,
    settings: &[Setting],
) -> Result<kiln_scene::Scene, Failure> {
    let mut patched = text.to_string();
    let mut named = Vec::new();
    for s in settings {
        let Target::Scene { path } = &s.target else {
            continue;
        };
        let steps: Vec<Step> = path.iter().map(|f| Step::Field(f.clone())).collect();
        patched = set(&patched, &steps, &s.value)
            .map_err(|e| Failure::Input(format!("{}={}: {e}", s.target, s.value)))?;
        named.push(format!("{}={}", s.target, s.value));
    }
    kiln_scene::parse_scene_text(&patched, scene).map_err(|e| {
        let message = format!("{}: {e}", named.join(" "));
        if e.is_unreadable_input() {
            Failure::Environment(message)
        } else {
            Failure::Input(message)
        }
    })
}

/// The wall time of the specular prefilter of `map` on `gpu`: the chain made again for the
/// measurement, from the call (which uploads the box mips and records the dispatches) to
/// the GPU finishing, with the queue idle before; the median of `runs`. Wall time rather
/// than timestamps, because a software rasterizer's compute timestamps do not follow the
/// work (lavapipe's read 0.01 to 0.3 ms for prefilters that take seconds).
pub fn prefilter_wall_ms(
    gpu: &kiln_render::Gpu,
    map: &kiln_scene::EnvironmentMap,
    runs: usize,
) -> Result<f64, Failure> {
    let boxes = kiln_render::scene_gpu::ibl::mip_chain(map);
    let module = gpu
        .modules
        .scene(&gpu.device, "scene/prefilter.wgsl")
        .map_err(Failure::Input)?;
    let wait = || {
        gpu.device
            .poll(kiln_render::wgpu::PollType::wait_indefinitely())
            .map_err(|e| Failure::Environment(format!("waiting for the GPU: {e}")))
    };
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs.max(1) {
        wait()?;
        let start = std::time::Instant::now();
        let chain = kiln_render::scene_gpu::ibl_gpu::specular_chain(
            (&gpu.device, &gpu.queue),
            &module,
            &boxes,
            &map.prefilter_samples,
        );
        wait()?;
        times.push(start.elapsed().as_secs_f64() * 1e3);
        drop(chain);
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setting(path: &[&str], value: &str) -> Setting {
        Setting {
            target: Target::Scene {
                path: path.iter().map(|s| s.to_string()).collect(),
            },
            value: value.into(),
        }
    }

    #[test]
    fn a_scene_field_is_set_in_the_text_and_bad_values_are_refused() {
        let scene = Path::new("test.scene.ron");
        let text = "Scene(\n    fog: Fog(density: 0.01),\n)\n";
        let built = scene_at(scene, text, &[setting(&["fog", "density"], "0.5")]).unwrap();
        assert_eq!(built.fog.map(|f| f.density), Some(0.5));
        // A field the fog does not have, and a value out of range: the scene's own errors.
        let e = scene_at(scene, text, &[setting(&["fog", "densty"], "1")]).unwrap_err();
        assert!(e.message().contains("densty"), "{}", e.message());
        let e = scene_at(scene, text, &[setting(&["fog", "density"], "-1")]).unwrap_err();
        assert_eq!(e.exit_code(), 1);
        assert!(
            e.message()
                .starts_with("scene:fog.density=-1: test.scene.ron:2:"),
            "{}",
            e.message()
        );
        // A path through a field the scene does not set.
        let e = scene_at(scene, text, &[setting(&["clouds", "coverage"], "1")]).unwrap_err();
        assert!(
            e.message().contains("scene:clouds.coverage=1"),
            "{}",
            e.message()
        );
        assert!(read_scene_text(Path::new("model.glb")).is_err());
    }
}
