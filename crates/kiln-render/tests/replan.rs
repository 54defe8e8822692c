//! Re-plans keep what did not change: after a graph edit the new plan's executor takes
//! its pass implementations from the previous one where their inputs are the same, writes
//! new parameter values in place where only those changed, and makes the rest anew. Every
//! case renders exactly what a fresh executor renders for the edited graph.

use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, PassReuse, kinds};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

fn minimal() -> String {
    std::fs::read_to_string(root().join("graphs/minimal.graph.ron")).unwrap()
}

struct Rig {
    gpu: Gpu,
    scene: kiln_scene::scene::Scene,
    gpu_scene: GpuScene,
    library: kiln_shader::ShaderLibrary,
}

impl Rig {
    fn new() -> Rig {
        let gpu = gpu();
        let scene = kiln_scene::load(&root().join("assets/scenes/courtyard.scene.ron")).unwrap();
        let gpu_scene = GpuScene::new(&gpu, &scene);
        Rig {
            gpu,
            scene,
            gpu_scene,
            library: kiln_shader::ShaderLibrary::new(root().join("shaders")),
        }
    }

    fn executor(&mut self, text: &str, size: (u32, u32), previous: Option<Executor>) -> Executor {
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let desc = parse_graph_text("edited.graph.ron", text, &mut sources, &mut diags)
            .unwrap_or_else(|| panic!("{diags:#?}"));
        let options = CompileOptions {
            width: size.0,
            height: size.1,
            features: self.scene.features(),
            read_back: vec!["ldr".into()],
            ..CompileOptions::default()
        };
        let plan = compile(&desc, &options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"));
        let shaders = GenericShaders::load(&desc, &mut self.library, &mut sources, &mut diags);
        assert!(!diags.has_errors(), "{diags:#?}");
        let inputs = ExecutorInputs {
            scene: Some(&self.gpu_scene),
            shaders,
        };
        Executor::new(&self.gpu, plan, &kinds::builtin(), &inputs, previous)
            .unwrap_or_else(|e| panic!("{e}"))
    }

    fn frame(&self, exec: &mut Executor) -> Vec<u8> {
        let view = FrameView::of_scene(&self.gpu_scene, exec.plan.width, exec.plan.height);
        exec.render(&self.gpu, Some(&self.gpu_scene), &view)
            .unwrap_or_else(|e| panic!("{e}"));
        read_texture(&self.gpu, exec.texture("ldr").unwrap())
            .unwrap()
            .bytes
    }
}

/// Re-plan from `before` to `after`; the reuse, and whether the frame matches a fresh
/// executor's and differs from the frame before the edit.
fn replan(rig: &mut Rig, before: &str, after: &str, size: (u32, u32)) -> PassReuse {
    let mut first = rig.executor(before, (160, 96), None);
    let old_frame = rig.frame(&mut first);
    let mut live = rig.executor(after, size, Some(first));
    let reuse = live.reuse;
    let got = rig.frame(&mut live);
    let mut fresh = rig.executor(after, size, None);
    assert_eq!(fresh.reuse.created, fresh.plan.passes.len());
    let want = rig.frame(&mut fresh);
    assert!(
        got == want,
        "the re-planned executor and a fresh one disagree"
    );
    if size == (160, 96) {
        assert!(got != old_frame, "the edit changed nothing on screen");
    }
    reuse
}

fn edit(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` not in the graph");
    text.replacen(from, to, 1)
}

#[test]
fn an_unchanged_graph_keeps_every_pass() {
    let mut rig = Rig::new();
    let text = minimal();
    let first = rig.executor(&text, (160, 96), None);
    let n = first.plan.passes.len();
    let again = rig.executor(&text, (160, 96), Some(first));
    assert_eq!(
        again.reuse,
        PassReuse {
            kept: n,
            params_in_place: 0,
            created: 0
        }
    );
}

#[test]
fn a_generic_parameter_is_written_in_place() {
    let mut rig = Rig::new();
    let text = minimal();
    let edited = edit(&text, r#""exposure_ev": 0.0}"#, r#""exposure_ev": 1.5}"#);
    let reuse = replan(&mut rig, &text, &edited, (160, 96));
    assert_eq!((reuse.params_in_place, reuse.created), (1, 0), "{reuse:?}");
}

#[test]
fn a_forward_parameter_is_taken_in_place_and_a_shadow_bias_makes_its_pass_anew() {
    let mut rig = Rig::new();
    let text = minimal();
    let forward = edit(
        &text,
        r#"writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))},"#,
        r#"writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}, params: {"exposure_ev": -1.0},"#,
    );
    let reuse = replan(&mut rig, &text, &forward, (160, 96));
    assert_eq!((reuse.params_in_place, reuse.created), (1, 0), "{reuse:?}");

    // A bias large enough to detach the shadows: the rasterizer state changes, so the pass
    // is made anew. (The distance would not do: the courtyard's own `Shadows` sets it.)
    let bias = edit(
        &text,
        r#""max_distance": 60.0}"#,
        r#""max_distance": 60.0, "depth_bias": 60.0, "slope_bias": 60.0}"#,
    );
    let reuse = replan(&mut rig, &text, &bias, (160, 96));
    assert_eq!((reuse.params_in_place, reuse.created), (0, 1), "{reuse:?}");
}

#[test]
fn a_structural_edit_makes_only_the_passes_whose_inputs_changed() {
    let mut rig = Rig::new();
    let text = minimal();
    // The sky goes: the passes around it keep their inputs.
    let start = text
        .find("        Pass(\n            name: \"sky\"")
        .unwrap();
    let end = start + text[start..].find("        ),\n").unwrap() + "        ),\n".len();
    let without_sky = format!("{}{}", &text[..start], &text[end..])
        .replace(r#"after: ["sky", "skinning"],"#, r#"after: ["skinning"],"#);
    let reuse = replan(&mut rig, &text, &without_sky, (160, 96));
    assert_eq!(reuse.created, 0, "{reuse:?}");

    // A resize re-creates the textures of the output's size, and the passes bound to them;
    // the shadow pass draws into the fixed-size map and stays.
    let reuse = replan(&mut rig, &text, &text, (200, 120));
    assert_eq!(reuse.kept, 1, "{reuse:?}");
}

#[test]
fn a_shader_edit_makes_only_the_passes_that_use_it_anew() {
    let mut rig = Rig::new();
    // A copy of the shaders to edit, as an editor saves a file.
    let from = root().join("shaders");
    let dir = std::env::temp_dir().join(format!("kiln-replan-shaders-{}", std::process::id()));
    let mut stack = vec![from.clone()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            let target = dir.join(path.strip_prefix(&from).unwrap());
            if path.is_dir() {
                stack.push(path);
            } else {
                std::fs::create_dir_all(target.parent().unwrap()).unwrap();
                std::fs::copy(&path, &target).unwrap();
            }
        }
    }
    rig.library = kiln_shader::ShaderLibrary::new(&dir);
    let text = minimal();
    let mut first = rig.executor(&text, (160, 96), None);
    let before = rig.frame(&mut first);
    let tonemap = std::fs::read_to_string(dir.join("tonemap.wgsl")).unwrap();
    let edited = tonemap.replace(
        "var hdr = textureLoad(scene, texel, 0).rgb;",
        "var hdr = textureLoad(scene, texel, 0).rgb * 0.5;",
    );
    assert_ne!(edited, tonemap);
    std::fs::write(dir.join("tonemap.wgsl"), edited).unwrap();
    rig.library.forget("tonemap.wgsl");
    let n = first.plan.passes.len();
    let mut live = rig.executor(&text, (160, 96), Some(first));
    assert_eq!(
        live.reuse,
        PassReuse {
            kept: n - 1,
            params_in_place: 0,
            created: 1
        }
    );
    let got = rig.frame(&mut live);
    let mut fresh = rig.executor(&text, (160, 96), None);
    let want = rig.frame(&mut fresh);
    assert!(
        got == want,
        "the re-planned executor and a fresh one disagree"
    );
    assert!(got != before, "the shader edit changed nothing on screen");
}
