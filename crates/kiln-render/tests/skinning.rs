//! The posing pre-pass on a real adapter, against the CPU reference
//! (`kiln_reference::skinning`, which reads the glTF itself in f64): SimpleSkin, SimpleMorph
//! and the hand-made column posed at known times, read back from the posed vertex buffers
//! every scene pass draws, must lie within 1e-4 of the posed mesh's bounding-box diagonal
//! of the reference. The bind pose (weights not applied), swapped joints and morph weights
//! left at zero must fail the same bound. Flat-shaded primitives must get the face normals
//! of their posed triangles.

mod support;

#[path = "../../kiln-scene/tests/support/bend_model.rs"]
mod bend_model;

use glam::{DVec3, Vec3};
use kiln_reference::skinning::{PosedPrimitive, pose_node};
use kiln_render::Gpu;
use kiln_render::readback::read_buffer;
use kiln_render::scene_gpu::{GpuScene, VERTEX_STRIDE, pose};
use kiln_scene::Scene;
use std::path::{Path, PathBuf};
use support::gpu;

/// The bound of the issue: a posed position may be off by this fraction of the diagonal of
/// the reference's posed bounding box.
const RELATIVE_BOUND: f64 = 1e-4;

fn shared(model: &str) -> PathBuf {
    support::root().join("../shared/assets/gltf").join(model)
}

/// The posed vertices of the scene's first deformed entity, read back, in world space:
/// positions and normals per GPU vertex, for its first primitive.
fn gpu_posed(gpu: &Gpu, scene: &Scene, gpu_scene: &GpuScene) -> (Vec<DVec3>, Vec<DVec3>) {
    let entity = (0..scene.entities.len())
        .find(|&e| scene.is_deformed(e))
        .expect("a deformed entity");
    // Outside a frame nothing has posed the upload yet: the graph's `skinning` pass would.
    gpu_scene.pose_now(gpu);
    let buffers = gpu_scene.posed_vertices(entity);
    let (primitive, buffer) = buffers.first().expect("a posed buffer");
    assert_eq!(*primitive, 0);
    let bytes = read_buffer(gpu, buffer, 0, buffer.size()).unwrap();
    let floats: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let world = scene.entities[entity].world.as_dmat4();
    let normal_matrix = world.inverse().transpose();
    let stride = VERTEX_STRIDE as usize / 4;
    floats
        .chunks_exact(stride)
        .map(|v| {
            let p = Vec3::new(v[0], v[1], v[2]).as_dvec3();
            let n = Vec3::new(v[3], v[4], v[5]).as_dvec3();
            (
                world.transform_point3(p),
                normal_matrix.transform_vector3(n).normalize(),
            )
        })
        .unzip()
}

/// The reference vertex of each GPU vertex: a primitive the importer unwelded (flat
/// normals) has one vertex per index of the file's triangle list.
fn reference_per_gpu_vertex(reference: &PosedPrimitive, gpu_vertices: usize) -> Vec<DVec3> {
    if gpu_vertices == reference.positions.len() {
        reference.positions.clone()
    } else {
        assert_eq!(gpu_vertices, reference.indices.len(), "unwelded");
        reference
            .indices
            .iter()
            .map(|&i| reference.positions[i as usize])
            .collect()
    }
}

/// The diagonal of the reference's posed box.
fn diagonal(points: &[DVec3]) -> f64 {
    let min = points.iter().copied().reduce(DVec3::min).unwrap();
    let max = points.iter().copied().reduce(DVec3::max).unwrap();
    (max - min).length()
}

/// The largest distance between matching points, and the bound for them.
fn error_and_bound(got: &[DVec3], want: &[DVec3]) -> (f64, f64) {
    assert_eq!(got.len(), want.len());
    let error = got
        .iter()
        .zip(want)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    (error, RELATIVE_BOUND * diagonal(want))
}

/// Uploads `scene` (at rest), poses it at `time` through the same path as `kiln render
/// --time`, and reads back the posed vertices.
fn posed_on_gpu(gpu: &Gpu, scene: &mut Scene, time: f32) -> (Vec<DVec3>, Vec<DVec3>) {
    let mut gpu_scene = GpuScene::new(gpu, scene);
    pose::pose(gpu, scene, &mut gpu_scene, time).unwrap();
    gpu_posed(gpu, scene, &gpu_scene)
}

/// Posed on the GPU at `time` against the reference: returns (error, bound).
fn compare(gpu: &Gpu, path: &Path, time: f32) -> (f64, f64) {
    let mut scene = kiln_scene::load(path).unwrap();
    let (got, normals) = posed_on_gpu(gpu, &mut scene, time);
    let reference = &pose_node(path, 0, time as f64).unwrap()[0];
    let want = reference_per_gpu_vertex(reference, got.len());
    let (error, bound) = error_and_bound(&got, &want);
    println!(
        "{} at {time} s: largest position error {error:.3e} m, bound {bound:.3e} m",
        path.file_name().unwrap().to_string_lossy()
    );
    // Flat primitives: each triangle's normal is the face normal of the reference triangle.
    if got.len() == reference.indices.len() {
        for (t, tri) in want.chunks_exact(3).enumerate() {
            let face = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
            for k in 0..3 {
                let n = normals[3 * t + k];
                assert!(
                    (n - face).length() < 1e-4,
                    "triangle {t}: normal {n}, face {face}"
                );
            }
        }
    }
    (error, bound)
}

#[test]
fn posed_vertices_match_the_reference_within_the_bound() {
    let gpu = gpu();
    let column = bend_model::write(
        &std::env::temp_dir().join(format!("kiln-render-skinning-{}", std::process::id())),
    );
    for (path, times) in [
        (
            shared("SimpleSkin/glTF/SimpleSkin.gltf"),
            &[0.0, 0.75, 1.0, 2.25, 4.6][..],
        ),
        (
            shared("SimpleMorph/glTF/SimpleMorph.gltf"),
            &[0.0, 1.5, 2.0, 3.3][..],
        ),
        (column.clone(), &[0.5, 1.0][..]),
    ] {
        for &time in times {
            let (error, bound) = compare(&gpu, &path, time);
            assert!(
                error <= bound,
                "{}: {error} > {bound} at {time} s",
                path.display()
            );
        }
    }
    // And the column against its hand-worked values.
    let mut scene = kiln_scene::load(&column).unwrap();
    let (got, _) = posed_on_gpu(&gpu, &mut scene, 1.0);
    let reference = pose_node(&column, 0, 1.0).unwrap();
    let by_hand = PosedPrimitive {
        positions: bend_model::BENT.map(DVec3::from).to_vec(),
        indices: reference[0].indices.clone(),
    };
    let want = reference_per_gpu_vertex(&by_hand, got.len());
    let (error, bound) = error_and_bound(&got, &want);
    assert!(error <= bound, "column by hand: {error} > {bound}");
}

/// What the bound must catch: SimpleSkin drawn in its bind pose (the weights not applied),
/// or with its two joints swapped; SimpleMorph with its weights left at zero.
#[test]
fn wrong_posing_fails_the_bound() {
    let gpu = gpu();
    let skin = shared("SimpleSkin/glTF/SimpleSkin.gltf");
    let time = 1.0;
    let reference = &pose_node(&skin, 0, time as f64).unwrap()[0];

    // Weights not applied: the mesh as stored.
    let scene = kiln_scene::load(&skin).unwrap();
    let bind: Vec<DVec3> = scene.meshes[0].primitives[0]
        .positions
        .iter()
        .map(|p| {
            scene.entities[0]
                .world
                .as_dmat4()
                .transform_point3(p.as_dvec3())
        })
        .collect();
    let want = reference_per_gpu_vertex(reference, bind.len());
    let (error, bound) = error_and_bound(&bind, &want);
    println!("SimpleSkin in its bind pose: error {error:.3e} m, bound {bound:.3e} m");
    assert!(error > 100.0 * bound, "{error}");

    // A wrong joint: every influence names the other joint.
    let mut swapped = kiln_scene::load(&skin).unwrap();
    for j in &mut swapped.meshes[0].primitives[0]
        .skin
        .as_mut()
        .unwrap()
        .joints
    {
        for k in j.iter_mut() {
            *k = 1 - (*k).min(1);
        }
    }
    let (got, _) = posed_on_gpu(&gpu, &mut swapped, time);
    let (error, bound) = error_and_bound(&got, &want);
    println!("SimpleSkin with swapped joints: error {error:.3e} m, bound {bound:.3e} m");
    assert!(error > 100.0 * bound, "{error}");

    // Morph weights not applied: SimpleMorph's animation left out.
    let morph = shared("SimpleMorph/glTF/SimpleMorph.gltf");
    let mut scene = kiln_scene::load(&morph).unwrap();
    scene.animations.clear();
    scene.entities[0].morph_weights = vec![0.0, 0.0];
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let (got, _) = gpu_posed(&gpu, &scene, &gpu_scene);
    let reference = &pose_node(&morph, 0, 1.5).unwrap()[0];
    let want = reference_per_gpu_vertex(reference, got.len());
    let (error, bound) = error_and_bound(&got, &want);
    println!("SimpleMorph without weights: error {error:.3e} m, bound {bound:.3e} m");
    assert!(error > 100.0 * bound, "{error}");
}

/// The scene's boxes follow the pose: the draw's culling box and the scene bounds hold the
/// posed vertices (SimpleSkin's upper half swings out of its bind-pose box).
#[test]
fn culling_boxes_follow_the_pose() {
    let gpu = gpu();
    let skin = shared("SimpleSkin/glTF/SimpleSkin.gltf");
    let mut scene = kiln_scene::load(&skin).unwrap();
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    let rest_min_x = gpu_scene.draws[0].bounds_min.x;
    pose::pose(&gpu, &mut scene, &mut gpu_scene, 1.0).unwrap();
    let (got, _) = gpu_posed(&gpu, &scene, &gpu_scene);
    let d = &gpu_scene.draws[0];
    for p in &got {
        for k in 0..3 {
            assert!(
                p[k] >= d.bounds_min[k] as f64 - 1e-5 && p[k] <= d.bounds_max[k] as f64 + 1e-5,
                "{p} outside {:?}..{:?}",
                d.bounds_min,
                d.bounds_max
            );
            assert!(p[k] >= gpu_scene.bounds_min[k] as f64 - 1e-5);
            assert!(p[k] <= gpu_scene.bounds_max[k] as f64 + 1e-5);
        }
    }
    assert!(
        d.bounds_min.x < rest_min_x - 0.4,
        "the box grew with the swing"
    );
}

/// A grid in the xz plane with its own normals (+y) and tangents (+x): the half x > 0.25
/// on an upper joint that is turned 30 degrees about z and then stretched 3x along x,
/// the half x < 0 on a root joint that stays. Where a vertex and its neighbours follow one
/// joint alone the posed surface is that joint's image of the plane, whose normal is the
/// cross product of the images of +z and +x, and whose tangent is the image of +x. The GPU's
/// posed normals and tangents must match them there; the bind pose's must not, nor would
/// the stretched joint's matrix applied to the normal as to a direction: that gives
/// (-0.87, 0.5, 0) where the surface's normal is (-0.19, 0.98, 0).
#[test]
fn smooth_normals_and_tangents_follow_the_posed_surface() {
    use glam::{Mat4, Quat, Vec2, Vec4};
    use kiln_scene::mesh::Mesh;
    use kiln_scene::scene::Entity;
    use kiln_scene::skin::Skin;
    let gpu = gpu();
    let mut scene = Scene::new(Path::new("grid"));
    let mut data = kiln_scene::procedural::grid::grid(Vec2::new(2.0, 2.0), (8, 8), |_| 0.0);
    let blend = |x: f32| ((x - 0.0) / 0.25).clamp(0.0, 1.0);
    data.joints = Some(vec![[0, 1, 0, 0]; data.positions.len()]);
    data.weights = Some(
        data.positions
            .iter()
            .map(|p| Vec4::new(1.0 - blend(p.x), blend(p.x), 0.0, 0.0))
            .collect(),
    );
    scene
        .materials
        .push(kiln_scene::material::Material::scene_default());
    let primitive = data.into_primitive(0, "grid").unwrap();
    assert!(!primitive.flat_normals);
    let bind_normals = primitive.normals.clone();
    let positions = primitive.positions.clone();
    scene.meshes.push(Mesh {
        name: "grid".into(),
        primitives: vec![primitive],
    });
    let root_joint = scene.add_entity(Entity::new("root joint", Mat4::IDENTITY), None);
    let upper = scene.add_entity(Entity::new("upper joint", Mat4::IDENTITY), Some(root_joint));
    let mut grid = Entity::new("grid", Mat4::IDENTITY);
    grid.mesh = Some(0);
    grid.skin = Some(0);
    scene.skins.push(Skin {
        name: "grid".into(),
        joints: vec![root_joint, upper],
        inverse_bind: vec![Mat4::IDENTITY; 2],
    });
    scene.add_entity(grid, None);
    let turn = Mat4::from_scale(Vec3::new(3.0, 1.0, 1.0))
        * Mat4::from_quat(Quat::from_rotation_z(30f32.to_radians()));
    scene.entities[upper].local = turn;
    scene.update_world_transforms().unwrap();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    gpu_scene.pose_now(&gpu);
    let (_, buffer) = gpu_scene.posed_vertices(2)[0];
    let bytes = read_buffer(&gpu, buffer, 0, buffer.size()).unwrap();
    let floats: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let stride = VERTEX_STRIDE as usize / 4;
    let image = turn.as_dmat4();
    let plane_normal = image
        .transform_vector3(DVec3::Z)
        .cross(image.transform_vector3(DVec3::X))
        .normalize();
    let plane_tangent = image.transform_vector3(DVec3::X).normalize();
    let mut checked = (0, 0);
    for (i, v) in floats.chunks_exact(stride).enumerate() {
        let n = Vec3::new(v[3], v[4], v[5]).as_dvec3();
        let t = Vec3::new(v[6], v[7], v[8]).as_dvec3();
        let x = positions[i].x;
        // One grid cell is 0.25 m: these vertices and their neighbours follow one joint.
        let (want_n, want_t) = if x >= 0.5 {
            checked.0 += 1;
            (plane_normal, plane_tangent)
        } else if x <= -0.25 {
            checked.1 += 1;
            (DVec3::Y, DVec3::X)
        } else {
            continue;
        };
        assert!(
            (n - want_n).length() < 1e-5,
            "vertex {i}: normal {n}, want {want_n}"
        );
        assert!(
            (t - want_t).length() < 1e-5,
            "vertex {i}: tangent {t}, want {want_t}"
        );
        // Without posing, the stretched half would keep its bind-pose normal, far off.
        if x >= 0.5 {
            assert!((bind_normals[i].as_dvec3() - want_n).length() > 0.1);
        }
    }
    assert!(checked.0 >= 18 && checked.1 >= 18, "{checked:?}");
}

/// A device that cannot bind a primitive's posing buffers draws it unposed and says why,
/// rather than failing validation: SimpleSkin's 24 vertices need 1,728 bytes. A device
/// with too few storage buffers per stage (WebGL-class limits) cannot pose at all.
#[test]
fn what_the_device_cannot_pose_is_drawn_unposed_with_a_reason() {
    let limits = kiln_render::wgpu::Limits {
        max_storage_buffer_binding_size: 1024,
        ..kiln_render::wgpu::Limits::default()
    };
    let gpu = Gpu::headless_with_limits(limits).expect("a GPU adapter");
    let mut scene = kiln_scene::load(&shared("SimpleSkin/glTF/SimpleSkin.gltf")).unwrap();
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    pose::pose(&gpu, &mut scene, &mut gpu_scene, 1.0).unwrap();
    assert!(gpu_scene.posed_vertices(0).is_empty());
    let why = gpu_scene.unposed();
    assert_eq!(why.len(), 1, "{why:?}");
    assert!(
        why[0].contains("needs a 1728-byte storage buffer and the device binds at most 1024"),
        "{why:?}"
    );
    assert!(
        gpu_scene.draws[0].vertices.size() == 1728,
        "the bind-pose buffer"
    );
    // With the adapter's limits the same scene is posed.
    let full = GpuScene::new(&support::gpu(), &scene);
    assert!(full.unposed().is_empty());
}
