//! The CPU time from an edit to the next recorded frame (`cargo bench -p kiln-render
//! --bench edits`), on `minimal` and the courtyard at 320x180, for each kind of edit:
//!
//! - `parameter`: the tone mapper's exposure: parse and compile the edited graph, check
//!   its shaders (cached), re-plan the executor (the parameter block is rewritten in
//!   place), record a frame;
//! - `shader`: a literal of the tone mapper's WGSL saved to disk: the shader library
//!   forgets that file and composes it again, and the pass gets a new module and pipeline;
//! - `structural`: the sky pass removed or put back;
//! - `scene transform`: an entity moved: its instance row and box, then a frame;
//! - `new light`: a point light added to a scene that has local lights (no re-plan);
//! - `first local light`: a point light added to a scene without one: the features
//!   change, so the graph is compiled again and the executor re-planned.
//!
//! Frames are recorded, not submitted; the queued uniform writes are flushed outside the
//! timed part.

use criterion::{Criterion, criterion_group, criterion_main};
use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::scene_gpu::edit::SceneEdit;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use kiln_scene::scene::{Entity, Scene};
use kiln_shader::ShaderLibrary;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const SIZE: (u32, u32) = (320, 180);

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A copy of `shaders/` in a temporary folder, so the benchmark can edit one file as an
/// editor saves it.
fn shader_copy() -> PathBuf {
    let from = root().join("shaders");
    let to = std::env::temp_dir().join(format!("kiln-bench-shaders-{}", std::process::id()));
    let mut stack = vec![from.clone()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            let target = to.join(path.strip_prefix(&from).unwrap());
            if path.is_dir() {
                stack.push(path);
            } else {
                std::fs::create_dir_all(target.parent().unwrap()).unwrap();
                std::fs::copy(&path, &target).unwrap();
            }
        }
    }
    to
}

struct Live {
    gpu: Gpu,
    scene: Scene,
    gpu_scene: GpuScene,
    library: ShaderLibrary,
    exec: Option<Executor>,
}

impl Live {
    fn new(gpu: Gpu, scene: Scene, graph: &str) -> Live {
        let gpu_scene = GpuScene::new(&gpu, &scene);
        let mut live = Live {
            gpu,
            scene,
            gpu_scene,
            library: ShaderLibrary::new(shader_copy()),
            exec: None,
        };
        live.replan(graph);
        live
    }

    /// Parse, compile and check `graph` for the scene's features and re-plan the executor.
    fn replan(&mut self, graph: &str) {
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let desc = parse_graph_text("live.graph.ron", graph, &mut sources, &mut diags).unwrap();
        let options = CompileOptions {
            width: SIZE.0,
            height: SIZE.1,
            features: self.scene.features(),
            ..CompileOptions::default()
        };
        let plan = compile(&desc, &options, &mut diags).unwrap();
        let shaders = GenericShaders::load(&desc, &mut self.library, &mut sources, &mut diags);
        let inputs = ExecutorInputs {
            scene: Some(&self.gpu_scene),
            shaders,
        };
        let previous = self.exec.take();
        self.exec =
            Some(Executor::new(&self.gpu, plan, &kinds::builtin(), &inputs, previous).unwrap());
    }

    fn record(&mut self) -> kiln_render::wgpu::CommandBuffer {
        let view = FrameView::of_scene(&self.gpu_scene, SIZE.0, SIZE.1);
        let exec = self.exec.as_mut().unwrap();
        exec.record(&self.gpu, Some(&self.gpu_scene), &view)
            .unwrap()
    }

    fn flush(&self) {
        self.gpu.queue.submit([]);
        let _ = self
            .gpu
            .device
            .poll(kiln_render::wgpu::PollType::wait_indefinitely());
    }

    /// The executor's own work for the next frame (`update` and `prepare`), without the
    /// wgpu encoding that every frame pays whether or not anything was edited.
    fn prepare(&mut self) -> usize {
        let view = FrameView::of_scene(&self.gpu_scene, SIZE.0, SIZE.1);
        let exec = self.exec.as_mut().unwrap();
        exec.update(&self.gpu, Some(&self.gpu_scene), &view)
            .unwrap();
        let mut commands = kiln_render::commands::Commands::default();
        exec.prepare(Some(&self.gpu_scene), &mut commands);
        commands.len()
    }
}

/// Time `edit` followed by the next frame, prepared (`... to prepared frame`) and recorded
/// with wgpu (`... to recorded frame`); `undo` runs untimed after each.
fn measure(
    c: &mut Criterion,
    name: &str,
    live: &mut Live,
    edit: &mut dyn FnMut(&mut Live, u64),
    undo: &mut dyn FnMut(&mut Live, u64),
) {
    for recorded in [false, true] {
        let label = if recorded { "recorded" } else { "prepared" };
        c.bench_function(&format!("{name} to {label} frame"), |b| {
            b.iter_custom(|iters| {
                let mut spent = Duration::ZERO;
                for i in 0..iters {
                    let t = Instant::now();
                    edit(live, i);
                    if recorded {
                        black_box(live.record());
                    } else {
                        black_box(live.prepare());
                    }
                    spent += t.elapsed();
                    undo(live, i);
                    if i % 64 == 63 {
                        live.flush();
                    }
                }
                live.flush();
                spent
            })
        });
    }
}

fn minimal() -> String {
    std::fs::read_to_string(root().join("graphs/minimal.graph.ron")).unwrap()
}

fn without_sky(text: &str) -> String {
    let start = text
        .find("        Pass(\n            name: \"sky\"")
        .unwrap();
    let end = start + text[start..].find("        ),\n").unwrap() + "        ),\n".len();
    format!("{}{}", &text[..start], &text[end..]).replace(r#"after: ["sky"],"#, "")
}

fn lamp() -> Entity {
    Entity::new(
        "bench lamp",
        glam::Mat4::from_translation(glam::Vec3::new(1.0, 2.0, 1.0)),
    )
}

/// Add a point light on a new entity to the document and the GPU copy.
fn add_lamp(live: &mut Live) -> bool {
    let index = live.scene.add_entity(lamp(), None);
    live.scene.entities[index].light = Some(live.scene.lights.len());
    live.scene.lights.push(kiln_scene::light::Light {
        name: "bench lamp".into(),
        entity: index,
        kind: kiln_scene::light::LightKind::Point { range: Some(8.0) },
        color: glam::Vec3::ONE,
        intensity: 300.0,
        position: glam::Vec3::ZERO,
        direction: glam::Vec3::NEG_Z,
    });
    live.scene.update_world_transforms().unwrap();
    let outcome = live
        .gpu_scene
        .apply(&live.gpu, &live.scene, &SceneEdit::Entities)
        .unwrap();
    outcome.replan
}

fn remove_lamp(live: &mut Live) -> bool {
    let last = live.scene.entities.len() - 1;
    live.scene.remove_entity(last).unwrap();
    live.gpu_scene
        .apply(&live.gpu, &live.scene, &SceneEdit::Entities)
        .unwrap()
        .replan
}

fn benches(c: &mut Criterion) {
    let courtyard = || kiln_scene::load(&root().join("assets/scenes/courtyard.scene.ron")).unwrap();
    let text = minimal();
    let exposed = text.replace(r#""exposure_ev": 0.0}"#, r#""exposure_ev": 0.5}"#);
    let mut live = Live::new(Gpu::headless().expect("a GPU adapter"), courtyard(), &text);

    let (a, b) = (text.clone(), exposed.clone());
    measure(
        c,
        "parameter edit",
        &mut live,
        &mut |l, i| l.replan(if i % 2 == 0 { &b } else { &a }),
        &mut |_, _| {},
    );
    // Whichever benchmarks ran, a parameter edit makes no pass anew.
    live.replan(&exposed);
    live.replan(&text);
    assert_eq!(live.exec.as_ref().unwrap().reuse.created, 0);

    let tonemap = std::fs::read_to_string(root().join("shaders/tonemap.wgsl")).unwrap();
    let shaders = shader_copy();
    live.library = ShaderLibrary::new(&shaders);
    let graph = text.clone();
    measure(
        c,
        "shader edit",
        &mut live,
        &mut |l, i| {
            // A new literal each time, so the composed module is new and no cache helps.
            let edited = tonemap.replace(
                "var hdr = textureLoad(scene, texel, 0).rgb;",
                &format!(
                    "var hdr = textureLoad(scene, texel, 0).rgb + vec3<f32>({}e-30);",
                    i + 1
                ),
            );
            assert_ne!(edited, tonemap);
            std::fs::write(shaders.join("tonemap.wgsl"), edited).unwrap();
            l.library.forget("tonemap.wgsl");
            l.replan(&graph);
        },
        &mut |_, _| {},
    );

    let (full, skyless) = (text.clone(), without_sky(&text));
    measure(
        c,
        "structural edit",
        &mut live,
        &mut |l, i| l.replan(if i % 2 == 0 { &skyless } else { &full }),
        &mut |_, _| {},
    );
    live.replan(&text);

    let pillar = live
        .scene
        .entities
        .iter()
        .position(|e| e.name == "pillar")
        .unwrap();
    measure(
        c,
        "scene transform edit",
        &mut live,
        &mut |l, i| {
            let x = (i % 100) as f32 * 0.01;
            l.scene.entities[pillar].local =
                glam::Mat4::from_translation(glam::Vec3::new(x, 1.25, -6.0));
            l.scene.update_world_transforms().unwrap();
            l.gpu_scene
                .apply(&l.gpu, &l.scene, &SceneEdit::Transform(pillar))
                .unwrap();
        },
        &mut |_, _| {},
    );

    measure(
        c,
        "new light",
        &mut live,
        &mut |l, _| assert!(!add_lamp(l), "the courtyard has local lights already"),
        &mut |l, _| {
            remove_lamp(l);
        },
    );

    // A scene lit by the sun alone: the first local light changes its features.
    let sunlit = {
        let mut s = courtyard();
        while let Some(i) = s
            .lights
            .iter()
            .position(|l| !matches!(l.kind, kiln_scene::light::LightKind::Directional { .. }))
        {
            let entity = s.lights[i].entity;
            s.remove_entity(entity);
        }
        s
    };
    let gpu = live.gpu;
    let mut live = Live::new(gpu, sunlit, &text);
    let graph = text.clone();
    measure(
        c,
        "first local light",
        &mut live,
        &mut |l, _| {
            assert!(add_lamp(l), "the first local light changes the features");
            l.replan(&graph);
        },
        &mut |l, _| {
            remove_lamp(l);
            l.replan(&graph);
        },
    );
}

criterion_group!(edit_benches, benches);
criterion_main!(edit_benches);
