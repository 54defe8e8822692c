//! Every glTF model in ../shared/assets/gltf renders through `minimal`: the frame is made
//! without error and the model covers part of it (depth written where it is drawn). Skinned,
//! morphed and animated models are rendered posed halfway through their animations. Their
//! import warnings are asserted, model by model, in kiln-scene's `gltf_models` test. The
//! coverage check caught MetalRoughSpheresNoTextures (6 mm across) drawing nothing: the
//! framing camera's near plane of 5 cm lay beyond the whole model.

mod support;

use kiln_render::FrameView;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::{GpuScene, pose};
use std::path::{Path, PathBuf};

const SIZE: (u32, u32) = (160, 90);

fn find_models(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            find_models(&path, out);
        } else if path.extension().is_some_and(|e| e == "gltf" || e == "glb") {
            out.push(path);
        }
    }
}

#[test]
fn every_shared_model_renders_and_covers_part_of_the_frame() {
    let gpu = support::gpu();
    let root = support::root().join("../shared/assets/gltf");
    let mut models = Vec::new();
    find_models(&root, &mut models);
    models.sort();
    assert!(models.len() >= 19, "{models:?}");
    let graph = support::shipped_graph("minimal.graph.ron");
    for path in &models {
        let name = path.strip_prefix(&root).unwrap().display().to_string();
        let mut scene = kiln_scene::load(path).unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut gpu_scene = GpuScene::new(&gpu, &scene);
        let half = pose::duration(&scene) / 2.0;
        pose::pose(&gpu, &mut scene, &mut gpu_scene, half).unwrap();
        let mut exec = support::executor_reading(
            &gpu,
            &graph,
            Some((&scene, &gpu_scene)),
            SIZE,
            &["depth", "ldr"],
        );
        let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
        exec.render(&gpu, Some(&gpu_scene), &view)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let depth = read_texture(&gpu, exec.texture("depth").unwrap())
            .unwrap()
            .bytes;
        let drawn = depth.chunks_exact(4).filter(|t| *t != [0; 4]).count();
        let pixels = (SIZE.0 * SIZE.1) as usize;
        println!("{name}: covers {drawn} of {pixels} pixels at {half} s");
        assert!(
            drawn * 100 >= pixels,
            "{name}: only {drawn} of {pixels} pixels drawn"
        );
    }
}
