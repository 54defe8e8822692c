//! What posing costs (`cargo bench -p kiln-render --bench skinning`): a grid of 65,536
//! vertices skinned to two joints, in `minimal` at 320x180 with a shadowed sun.
//!
//! - `pose`: a joint turned, then the edit followed and the posing dispatched on its own
//!   (`GpuScene::pose_now`) until the GPU is idle: the joint matrices on the CPU, the
//!   dispatch, and its completion;
//! - `frame, posed mesh` and `frame, static mesh`: one frame rendered and waited for, with
//!   the grid drawn from its posed buffer (skinned, the pose unchanged: the `skinning` pass
//!   records nothing) and from its bind-pose one (the same grid without a skin). Every pass
//!   draws either the same way, so the two should cost the same;
//! - `frame after a pose`: a joint turned and one frame rendered, whose `skinning` pass
//!   dispatches: the posing's cost is this less `frame, posed mesh`, paid once per pose
//!   however many passes draw.

use criterion::{Criterion, criterion_group, criterion_main};
use glam::{Mat4, Quat, Vec2, Vec4};
use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::scene_gpu::edit::SceneEdit;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use kiln_scene::mesh::Mesh;
use kiln_scene::scene::{Entity, Scene};
use kiln_scene::skin::Skin;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const SIZE: (u32, u32) = (320, 180);
/// 255 x 255 cells: 256 x 256 = 65,536 vertices.
const CELLS: u32 = 255;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const LIGHTS_AND_CAMERA: &str = r#"Scene(entities: [
    Entity(name: "sun", translation: (2.0, 6.0, 3.0), look_at: (0.0, 0.0, 0.0),
           light: Directional(illuminance: 100000.0, shadows: Shadows(cascades: 4, max_distance: 20.0))),
    Entity(name: "camera", translation: (0.0, 4.0, 6.0), look_at: (0.0, 0.0, 0.0),
           camera: Perspective(fov_y_degrees: 50.0, near: 0.1)),
])"#;

/// The grid, its +x half weighted more and more to the upper joint at x = 0; with `skinned`
/// its entity has the skin of the two joints.
fn grid_scene(skinned: bool) -> (Scene, usize) {
    let mut scene =
        kiln_scene::parse_scene_text(LIGHTS_AND_CAMERA, Path::new("bench.scene.ron")).unwrap();
    let mut data = kiln_scene::procedural::grid::grid(Vec2::new(4.0, 4.0), (CELLS, CELLS), |_| 0.0);
    let n = data.positions.len();
    data.joints = Some(vec![[0, 1, 0, 0]; n]);
    data.weights = Some(
        data.positions
            .iter()
            .map(|p| {
                let t = (p.x / 2.0).clamp(0.0, 1.0);
                Vec4::new(1.0 - t, t, 0.0, 0.0)
            })
            .collect(),
    );
    let material = scene.materials.len();
    scene
        .materials
        .push(kiln_scene::material::Material::scene_default());
    let primitive = data.into_primitive(material, "grid").unwrap();
    scene.meshes.push(Mesh {
        name: "grid".into(),
        primitives: vec![primitive],
    });
    let root_joint = scene.add_entity(Entity::new("root joint", Mat4::IDENTITY), None);
    let upper = scene.add_entity(Entity::new("upper joint", Mat4::IDENTITY), Some(root_joint));
    let mut grid = Entity::new("grid", Mat4::IDENTITY);
    grid.mesh = Some(scene.meshes.len() - 1);
    if skinned {
        scene.skins.push(Skin {
            name: "bench".into(),
            joints: vec![root_joint, upper],
            inverse_bind: vec![Mat4::IDENTITY; 2],
        });
        grid.skin = Some(0);
    }
    scene.add_entity(grid, None);
    scene.update_world_transforms().unwrap();
    (scene, upper)
}

fn executor(gpu: &Gpu, scene: &Scene, gpu_scene: &GpuScene) -> Executor {
    let text = std::fs::read_to_string(root().join("graphs/minimal.graph.ron")).unwrap();
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("minimal.graph.ron", &text, &mut sources, &mut diags).unwrap();
    let options = CompileOptions {
        width: SIZE.0,
        height: SIZE.1,
        features: scene.features(),
        ..CompileOptions::default()
    };
    let plan = compile(&desc, &options, &mut diags).unwrap();
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    let inputs = ExecutorInputs {
        scene: Some(gpu_scene),
        shaders,
    };
    Executor::new(gpu, plan, &kinds::builtin(), &inputs, None).unwrap()
}

fn idle(gpu: &Gpu) {
    let _ = gpu
        .device
        .poll(kiln_render::wgpu::PollType::wait_indefinitely());
}

fn benches(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a GPU adapter");
    let (mut scene, upper) = grid_scene(true);
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    assert_eq!(gpu_scene.posed_vertices(scene.entities.len() - 1).len(), 1);
    c.bench_function("pose 65536 skinned vertices", |b| {
        b.iter_custom(|iters| {
            let mut spent = Duration::ZERO;
            for i in 0..iters {
                let angle = if i % 2 == 0 { 0.5 } else { -0.5 };
                scene.entities[upper].local = Mat4::from_quat(Quat::from_rotation_z(angle));
                scene.update_world_transforms().unwrap();
                let t = Instant::now();
                gpu_scene
                    .apply(&gpu, &scene, &SceneEdit::Transform(upper))
                    .unwrap();
                gpu_scene.pose_now(&gpu);
                idle(&gpu);
                spent += t.elapsed();
            }
            spent
        })
    });
    let (still, _) = grid_scene(false);
    let still_gpu = GpuScene::new(&gpu, &still);
    assert!(
        still_gpu
            .posed_vertices(still.entities.len() - 1)
            .is_empty()
    );
    for (name, s, g) in [
        ("frame, posed mesh", &scene, &gpu_scene),
        ("frame, static mesh", &still, &still_gpu),
    ] {
        let mut exec = executor(&gpu, s, g);
        let view = FrameView::of_scene(g, SIZE.0, SIZE.1);
        exec.render(&gpu, Some(g), &view).unwrap();
        c.bench_function(name, |b| {
            b.iter(|| exec.render(&gpu, Some(g), &view).unwrap());
        });
    }
    let mut exec = executor(&gpu, &scene, &gpu_scene);
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    c.bench_function("frame after a pose", |b| {
        b.iter_custom(|iters| {
            let mut spent = Duration::ZERO;
            for i in 0..iters {
                let angle = if i % 2 == 0 { 0.5 } else { -0.5 };
                scene.entities[upper].local = Mat4::from_quat(Quat::from_rotation_z(angle));
                scene.update_world_transforms().unwrap();
                let t = Instant::now();
                gpu_scene
                    .apply(&gpu, &scene, &SceneEdit::Transform(upper))
                    .unwrap();
                exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
                spent += t.elapsed();
            }
            spent
        })
    });
}

criterion_group! {
    name = skinning;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(5));
    targets = benches
}
criterion_main!(skinning);
