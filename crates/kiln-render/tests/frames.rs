//! Whole frames on a real adapter (lavapipe in CI): golden images, the prepass's depth
//! against the forward pass's, and finite HDR values.
//!
//! Regenerate the goldens with `UPDATE_GOLDEN=1 cargo test -p kiln-render --test frames`,
//! then look at every image before committing it.

use kiln_graph::{
    CompileOptions, Diagnostics, FsLoader, Sources, compile, load_graph, parse_graph_text,
};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, golden, kinds};
use std::path::{Path, PathBuf};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

/// Render `desc` on the scene file; returns the executor after one frame.
fn run(gpu: &Gpu, desc: &kiln_graph::desc::GraphDesc, scene: &str, read_back: &[&str]) -> Executor {
    let scene = kiln_scene::load(&root().join(scene)).expect("scene loads");
    let options = CompileOptions {
        width: WIDTH,
        height: HEIGHT,
        features: scene.features(),
        read_back: read_back.iter().map(|s| s.to_string()).collect(),
        ..CompileOptions::default()
    };
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let plan = compile(desc, &options, &mut diags).unwrap_or_else(|| panic!("{:#?}", diags.items));
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(desc, &mut library, &mut sources, &mut diags);
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    let gpu_scene = GpuScene::new(gpu, &scene);
    let inputs = ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let mut exec = Executor::new(gpu, plan, &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));
    let view = FrameView::of_scene(&gpu_scene, WIDTH, HEIGHT);
    exec.render(gpu, Some(&gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    exec
}

fn shipped(name: &str) -> kiln_graph::desc::GraphDesc {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    load_graph(
        &root().join("graphs").join(name),
        &mut FsLoader,
        &mut sources,
        &mut diags,
    )
    .expect("graph loads")
}

fn rgba(gpu: &Gpu, exec: &Executor, name: &str) -> Vec<u8> {
    read_texture(gpu, exec.texture(name).unwrap())
        .unwrap()
        .to_rgba8()
        .unwrap()
}

/// Which CPU and driver made each golden (`tests/golden/made_on.txt`, one
/// `NAME<TAB>IDENTITY` line each): its frames are exact there only.
fn made_on_path() -> std::path::PathBuf {
    root().join("tests/golden/made_on.txt")
}

/// The file's entries, golden name to identity; none when it is missing.
fn made_on_entries() -> std::collections::BTreeMap<String, String> {
    let text = std::fs::read_to_string(made_on_path()).unwrap_or_default();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| l.split_once('\t'))
        .map(|(n, i)| (n.to_string(), i.to_string()))
        .collect()
}

fn made_on(name: &str) -> Option<String> {
    made_on_entries().remove(name)
}

/// Records that this machine made `name`'s golden. The tests of this file run at once,
/// so the file is rewritten under one lock.
fn record_made_on(name: &str, identity: &str) {
    static FILE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _held = FILE.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut entries = made_on_entries();
    entries.insert(name.to_string(), identity.to_string());
    let mut out = String::from(
        "# The CPU and driver that made each golden, written by UPDATE_GOLDEN=1: lavapipe's\n# frames are exact on them, within 1 step on 5% of the pixels elsewhere.\n",
    );
    for (n, i) in entries {
        out.push_str(&format!("{n}\t{i}\n"));
    }
    std::fs::write(made_on_path(), out).unwrap();
}

/// Compares with the golden under `kiln_render::golden`'s criterion: bit-exact on
/// lavapipe with the CPU and driver that made the golden, whose frames do not vary from
/// run to run.
fn golden(gpu: &Gpu, exec: &Executor, name: &str) {
    let pixels = rgba(gpu, exec, "ldr");
    let path = root().join("tests/golden").join(format!("{name}.png"));
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        image::save_buffer(
            &path,
            &pixels,
            WIDTH,
            HEIGHT,
            image::ExtendedColorType::Rgba8,
        )
        .unwrap();
        record_made_on(name, &golden::renderer_identity(&gpu.info));
        return;
    }
    let expected = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; run with UPDATE_GOLDEN=1", path.display()))
        .to_rgba8();
    let d = golden::diff(expected.as_raw(), &pixels);
    let maker = made_on(name);
    let tolerance = golden::Tolerance::for_golden(&gpu.info, maker.as_deref());
    eprintln!(
        "{name}: {} of {} pixels differ, by up to {} steps, from a golden made on {}",
        d.differing_pixels,
        d.pixels,
        d.max_channel,
        maker.as_deref().unwrap_or("an unrecorded machine")
    );
    if !tolerance.accepts(&d) {
        let actual = path.with_extension("actual.png");
        image::save_buffer(
            &actual,
            &pixels,
            WIDTH,
            HEIGHT,
            image::ExtendedColorType::Rgba8,
        )
        .unwrap();
        panic!(
            "{name}: {} of {} pixels differ from the golden, by up to {} steps ({tolerance:?} on {}); this frame is at {}",
            d.differing_pixels,
            d.pixels,
            d.max_channel,
            gpu.info.name,
            actual.display()
        );
    }
}

#[test]
fn minimal_on_courtyard_matches_its_golden_and_is_repeatable() {
    let gpu = gpu();
    let exec = run(
        &gpu,
        &shipped("minimal.graph.ron"),
        "assets/scenes/courtyard.scene.ron",
        &[],
    );
    golden(&gpu, &exec, "minimal_courtyard");
    let again = run(
        &gpu,
        &shipped("minimal.graph.ron"),
        "assets/scenes/courtyard.scene.ron",
        &[],
    );
    let noise = golden::diff(&rgba(&gpu, &exec, "ldr"), &rgba(&gpu, &again, "ldr"));
    assert_eq!(noise.differing_pixels, 0, "run-to-run noise: {noise:?}");
}

#[test]
fn minimal_on_helmets_matches_its_golden() {
    let gpu = gpu();
    let exec = run(
        &gpu,
        &shipped("minimal.graph.ron"),
        "assets/scenes/helmets.scene.ron",
        &[],
    );
    golden(&gpu, &exec, "minimal_helmets");
}

const SCENES: [&str; 4] = ["courtyard", "helmets", "many_lights", "valley"];

#[test]
fn forward_plus_and_deferred_match_their_goldens_on_every_scene() {
    let gpu = gpu();
    for graph in ["forward_plus", "deferred"] {
        let desc = shipped(&format!("{graph}.graph.ron"));
        for scene in SCENES {
            let exec = run(
                &gpu,
                &desc,
                &format!("assets/scenes/{scene}.scene.ron"),
                &[],
            );
            golden(&gpu, &exec, &format!("{graph}_{scene}"));
        }
    }
}

/// The volume half of forward_plus: what the valley needs and the courtyard does not.
const VOLUME_PASSES: [&str; 4] = ["clouds", "fog_inject", "fog_integrate", "composite"];

#[test]
fn the_valley_runs_every_pass_and_the_courtyard_culls_its_volumes() {
    let gpu = gpu();
    let desc = shipped("forward_plus.graph.ron");
    let valley = run(&gpu, &desc, "assets/scenes/valley.scene.ron", &[]);
    // The valley has no skinned or morphed meshes: the posing pass alone is culled.
    let culled: Vec<(&str, &str)> = valley
        .plan
        .culled
        .iter()
        .map(|c| (&*c.pass, &*c.reason))
        .collect();
    assert_eq!(
        culled,
        [("skinning", "scene has no skinned or morphed meshes")],
        "the valley needs every other pass of forward_plus"
    );
    let courtyard = run(&gpu, &desc, "assets/scenes/courtyard.scene.ron", &[]);
    let culled: Vec<&str> = courtyard.plan.culled.iter().map(|c| &*c.pass).collect();
    for pass in ["clouds", "fog_inject", "fog_integrate"] {
        assert!(
            culled.contains(&pass),
            "{pass} runs on the courtyard: {culled:?}"
        );
    }
    // What runs is what is timed: no volume pass costs the courtyard a stamp, except the
    // composite, which the output still passes through.
    let timed: Vec<&str> = courtyard.plan.passes.iter().map(|p| &*p.name).collect();
    for pass in VOLUME_PASSES.iter().filter(|p| **p != "composite") {
        assert!(!timed.contains(pass), "{pass}");
    }
}

#[test]
fn hdr_targets_hold_no_nan_or_inf() {
    let gpu = gpu();
    for (graph, scene, target) in [
        ("minimal", "courtyard", "hdr"),
        ("minimal", "helmets", "hdr"),
        ("forward_plus", "courtyard", "hdr_final"),
        ("forward_plus", "helmets", "hdr_final"),
        ("forward_plus", "many_lights", "hdr_final"),
        ("forward_plus", "valley", "hdr_final"),
        ("deferred", "helmets", "hdr_final"),
    ] {
        let scene = format!("assets/scenes/{scene}.scene.ron");
        let exec = run(
            &gpu,
            &shipped(&format!("{graph}.graph.ron")),
            &scene,
            &[target],
        );
        let scene = format!("{graph} on {scene}");
        let img = read_texture(&gpu, exec.texture(target).unwrap()).unwrap();
        let bad = img
            .bytes
            .chunks_exact(2)
            .map(|h| f16_to_f32(u16::from_le_bytes([h[0], h[1]])))
            .filter(|v| !v.is_finite())
            .count();
        assert_eq!(bad, 0, "{scene}: {bad} non-finite HDR values");
        let lit = img
            .bytes
            .chunks_exact(8)
            .filter(|p| f16_to_f32(u16::from_le_bytes([p[0], p[1]])) > 0.01)
            .count();
        assert!(
            lit > (WIDTH * HEIGHT / 4) as usize,
            "{scene}: only {lit} lit pixels"
        );
    }
}

#[test]
fn prepass_depth_is_bit_identical_to_forward_depth() {
    let gpu = gpu();
    // The same scene drawn twice: once by the depth prepass alone, once by the forward pass
    // writing its own depth. Both must produce exactly the same bits.
    let graph = |body: &str| {
        let text = format!(
            r#"Graph(name: "depth", output: "ldr", resources: {{
                "depth": Texture(format: Depth32Float, size: Output),
                "hdr": Texture(format: Rgba16Float, size: Output),
                "ldr": Texture(format: Rgba8UnormSrgb, size: Output),
            }}, passes: [{body}
                Pass(name: "tonemap", kind: "fullscreen", shader: "tonemap.wgsl", entry: "fs_main", reads: {{"hdr": Sampled}}, writes: {{"ldr": Color(DontCare)}}, params: {{"operator": U32(0), "exposure_ev": 0.0}}),
            ])"#
        );
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        parse_graph_text("depth.graph.ron", &text, &mut sources, &mut diags).expect("parses")
    };
    let with_prepass = graph(
        r#"Pass(name: "prepass", kind: "depth_prepass", writes: {"depth": Depth(Clear(0.0))}),
           Pass(name: "forward", kind: "forward_pbr", reads: {"depth": DepthReadOnly}, writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),"#,
    );
    let forward_only = graph(
        r#"Pass(name: "forward", kind: "forward_pbr", writes: {"depth": Depth(Clear(0.0)), "hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),"#,
    );
    for scene in [
        "assets/scenes/courtyard.scene.ron",
        "assets/scenes/helmets.scene.ron",
    ] {
        let a = run(&gpu, &with_prepass, scene, &["depth", "hdr"]);
        let b = run(&gpu, &forward_only, scene, &["depth", "hdr"]);
        let da = read_texture(&gpu, a.texture("depth").unwrap())
            .unwrap()
            .bytes;
        let db = read_texture(&gpu, b.texture("depth").unwrap())
            .unwrap()
            .bytes;
        let differing = da
            .chunks_exact(4)
            .zip(db.chunks_exact(4))
            .filter(|(x, y)| x != y)
            .count();
        assert_eq!(differing, 0, "{scene}: {differing} depth texels differ");
        assert!(
            da.chunks_exact(4).any(|t| t != [0, 0, 0, 0]),
            "{scene}: nothing was drawn"
        );
        // With equal depth and the Equal test, the prepass path shades the same pixels.
        let ha = read_texture(&gpu, a.texture("hdr").unwrap()).unwrap().bytes;
        let hb = read_texture(&gpu, b.texture("hdr").unwrap()).unwrap().bytes;
        let shaded = |h: &[u8]| h.chunks_exact(8).filter(|p| p[..6] != [0; 6]).count();
        assert_eq!(shaded(&ha), shaded(&hb), "{scene}");
    }
}

/// A glTF model on a floor, lit by a shadowed sun, seen by a camera at `eye` looking at
/// `target`.
fn model_on_floor(model: &str, eye: [f32; 3], target: [f32; 3]) -> kiln_scene::Scene {
    model_scene(model, eye, target, true)
}

/// The model at the origin in sunlight, seen from `eye`; on a grey floor at y = 0 or in the
/// open.
fn model_scene(model: &str, eye: [f32; 3], target: [f32; 3], floor: bool) -> kiln_scene::Scene {
    let model = root().join("../shared/assets/gltf").join(model);
    let floor = if floor {
        r#"Entity(name: "floor", mesh: Plane(size: (12.0, 12.0)), material: "floor"),"#
    } else {
        ""
    };
    let text = format!(
        r#"Scene(
    materials: {{ "floor": Material(base_color: (0.6, 0.6, 0.6, 1.0), roughness: 0.8) }},
    entities: [
        {floor}
        Entity(name: "model", model: {:?}),
        Entity(
            name: "sun",
            translation: (3.0, 6.0, 4.0),
            look_at: (0.0, 0.0, 0.0),
            light: Directional(illuminance: 100000.0, shadows: Shadows(cascades: 2, max_distance: 20.0)),
        ),
        Entity(name: "camera", translation: {}, look_at: {}, camera: Perspective(fov_y_degrees: 45.0, near: 0.1)),
    ],
)"#,
        model.display().to_string(),
        tuple(eye),
        tuple(target),
    );
    let dir = std::env::temp_dir().join(format!(
        "kiln-frames-{}-{}",
        std::process::id(),
        model.file_stem().unwrap().to_string_lossy()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("model.scene.ron");
    std::fs::write(&path, text).unwrap();
    kiln_scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// `(x, y, z)`, as scene files write a vector.
fn tuple(v: [f32; 3]) -> String {
    format!("({:?}, {:?}, {:?})", v[0], v[1], v[2])
}

/// Skinned, morphed and node-animated models through `forward_plus` (prepass, shadow
/// cascades, forward), each at two times: the first posed before upload, as `kiln render
/// --time` does, the second through `pose` on the uploaded scene, as the editor's timeline
/// does. The posed mesh must reach every pass: its shadow on the floor bends with it.
#[test]
fn animated_models_match_their_goldens_at_two_times() {
    let gpu = gpu();
    let desc = shipped("forward_plus.graph.ron");
    for (name, model, eye, target, times) in [
        (
            "simple_skin",
            "SimpleSkin/glTF/SimpleSkin.gltf",
            [0.5, 1.4, 4.5],
            [0.0, 1.0, 0.0],
            [0.0, 1.0],
        ),
        (
            "simple_morph",
            "SimpleMorph/glTF/SimpleMorph.gltf",
            [0.3, 1.4, 4.5],
            [0.5, 1.2, 0.0],
            [0.5, 2.0],
        ),
        (
            "box_animated",
            "BoxAnimated/glTF-Binary/BoxAnimated.glb",
            [2.0, 3.0, 7.0],
            [0.0, 1.2, 0.0],
            [0.0, 2.0],
        ),
    ] {
        let mut scene = model_on_floor(model, eye, target);
        assert!(scene.warnings.is_empty(), "{name}: {:?}", scene.warnings);
        scene.apply_animation(times[0]).unwrap();
        let mut gpu_scene = GpuScene::new(&gpu, &scene);
        let mut exec = executor_for(&gpu, &desc, &scene, &gpu_scene);
        for (k, &time) in times.iter().enumerate() {
            if k > 0 {
                kiln_render::scene_gpu::pose::pose(&gpu, &mut scene, &mut gpu_scene, time).unwrap();
            }
            let view = FrameView::of_scene(&gpu_scene, WIDTH, HEIGHT);
            exec.render(&gpu, Some(&gpu_scene), &view)
                .unwrap_or_else(|e| panic!("{e}"));
            golden(&gpu, &exec, &format!("{name}_{}s", time_label(time)));
        }
    }
}

/// Khronos' TextureTransformTest through `forward_plus`, seen a little from the side so
/// that its markers and quads are all in view. Whether each transform is right is judged in
/// `texture_transform.rs` against the model's own reference; this frame guards the rest of
/// what reaches the screen.
#[test]
fn the_texture_transform_model_matches_its_golden() {
    let gpu = gpu();
    let desc = shipped("forward_plus.graph.ron");
    let scene = model_scene(
        "TextureTransformTest/glTF/TextureTransformTest.gltf",
        [0.6, 0.4, 4.6],
        [0.0, 0.0, 0.0],
        false,
    );
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let mut exec = executor_for(&gpu, &desc, &scene, &gpu_scene);
    let view = FrameView::of_scene(&gpu_scene, WIDTH, HEIGHT);
    exec.render(&gpu, Some(&gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    golden(&gpu, &exec, "texture_transform_test");
}

/// An executor of `desc` for the scene at the golden frames' size, reading back `ldr`.
fn executor_for(
    gpu: &Gpu,
    desc: &kiln_graph::desc::GraphDesc,
    scene: &kiln_scene::Scene,
    gpu_scene: &GpuScene,
) -> Executor {
    let options = CompileOptions {
        width: WIDTH,
        height: HEIGHT,
        features: scene.features(),
        read_back: vec!["ldr".to_string()],
        ..CompileOptions::default()
    };
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let plan = compile(desc, &options, &mut diags).unwrap_or_else(|| panic!("{:#?}", diags.items));
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(desc, &mut library, &mut sources, &mut diags);
    let inputs = ExecutorInputs {
        scene: Some(gpu_scene),
        shaders,
    };
    Executor::new(gpu, plan, &kinds::builtin(), &inputs, None).unwrap_or_else(|e| panic!("{e}"))
}

/// `1.5` as `1_5`, for file names.
fn time_label(time: f32) -> String {
    format!("{time}").replace('.', "_")
}
