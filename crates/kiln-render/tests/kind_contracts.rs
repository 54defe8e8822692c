//! One kind, one contract: what each built-in kind's implementation supports and reads
//! agrees with its schema in `kiln_graph::kinds`, and the prepass and the G-buffer write the
//! view-space normals the schema lets a graph declare, checked against a ray cast.

mod support;

use glam::{DVec3, Vec2, Vec3};
use kiln_reference::camera::Pinhole;
use kiln_render::kinds::param::noting_reads;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, FrameView, Gpu, kinds};
use std::collections::BTreeSet;
use support::{executor_in_graphs, gpu, minimal_deferred, root, scene_from_text};

#[test]
fn every_implementation_supports_no_more_than_its_schema_allows() {
    let registry = kinds::builtin();
    for kind in registry.kinds() {
        let schema = kiln_graph::kinds::kind(kind)
            .unwrap_or_else(|| panic!("`{kind}` is implemented but has no schema"));
        let contract = registry.contract(kind).unwrap();
        assert!(
            contract.max_colors as u32 <= schema.attachments.color_max,
            "{kind}: writes more color attachments than its schema allows: {contract:?}"
        );
        assert!(
            contract.max_colors as u32 >= schema.attachments.color_min,
            "{kind}: cannot write the {} color attachment(s) its schema requires",
            schema.attachments.color_min
        );
        for slot in contract.slots {
            assert!(
                schema.slots.iter().any(|s| s.name == *slot),
                "{kind}: reads slot `{slot}`, which its schema does not have"
            );
        }
    }
}

fn executor(
    gpu: &Gpu,
    text: &str,
    scene: Option<(&kiln_scene::scene::Scene, &GpuScene)>,
    size: (u32, u32),
    read_back: &[&str],
) -> Executor {
    support::executor_reading(gpu, text, scene, size, read_back)
}

#[test]
fn every_implementation_reads_exactly_the_parameters_its_schema_declares() {
    let gpu = gpu();
    let minimal = std::fs::read_to_string(root().join("graphs/minimal.graph.ron")).unwrap();
    let scene = kiln_scene::load(&root().join("assets/scenes/helmets.scene.ron")).unwrap();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let blit_copy = r#"Graph(name: "b", output: "ldr", resources: {
        "src": Texture(format: Rgba8Unorm, size: Fixed(16, 8), origin: Imported),
        "mid": Texture(format: Rgba8Unorm, size: Output),
        "ldr": Texture(format: Rgba8Unorm, size: Output),
    }, passes: [
        Pass(name: "scale", kind: "blit", reads: {"src": Sampled}, writes: {"mid": Color(DontCare)}),
        Pass(name: "present", kind: "copy", reads: {"mid": CopySrc}, writes: {"ldr": CopyDst}),
    ])"#;
    let (_, reads) = noting_reads(|| {
        let view = FrameView::of_scene(&gpu_scene, 64, 32);
        let mut e = executor(&gpu, &minimal, Some((&scene, &gpu_scene)), (64, 32), &[]);
        e.render(&gpu, Some(&gpu_scene), &view).unwrap();
        let deferred = minimal_deferred("");
        let mut e = executor_in_graphs(&gpu, &deferred, Some((&scene, &gpu_scene)), (64, 32), &[]);
        e.render(&gpu, Some(&gpu_scene), &view).unwrap();
        let mut e = executor(&gpu, blit_copy, None, (32, 16), &[]);
        e.render_without_scene(&gpu).unwrap();
        // The helmets have no skins: SimpleSkin runs the `skinning` pass.
        let skin = root().join("../shared/assets/gltf/SimpleSkin/glTF/SimpleSkin.gltf");
        let skin = kiln_scene::load(&skin).unwrap();
        let skin_gpu = GpuScene::new(&gpu, &skin);
        let mut e = executor(&gpu, &minimal, Some((&skin, &skin_gpu)), (64, 32), &[]);
        assert!(e.plan.passes.iter().any(|p| p.kind == "skinning"));
        e.render(
            &gpu,
            Some(&skin_gpu),
            &FrameView::of_scene(&skin_gpu, 64, 32),
        )
        .unwrap();
    });
    let registry = kinds::builtin();
    let mut checked = 0;
    for kind in registry.kinds() {
        let Some(params) = kiln_graph::kinds::kind(kind).unwrap().params else {
            // Generic kinds: their parameters are their shader's.
            continue;
        };
        let declared: BTreeSet<&str> = params.iter().map(|p| p.name).collect();
        let read: BTreeSet<&str> = reads
            .iter()
            .filter(|(k, _)| k == kind)
            .map(|(_, n)| n.as_str())
            .collect();
        assert_eq!(read, declared, "`{kind}`: parameters read and declared");
        checked += 1;
    }
    assert_eq!(checked, 9, "every built-in kind with a schema was run");
}

/// A ball on a plane, seen from above and to the side.
const BALL: &str = r#"Scene(
    entities: [
        Entity(name: "ground", mesh: Plane(size: (12.0, 12.0))),
        Entity(name: "ball", translation: (0.0, 1.0, 0.0), mesh: Sphere(radius: 1.0, segments: 256, rings: 128)),
        Entity(name: "sun", translation: (3.0, 5.0, 2.0), look_at: (0.0, 0.0, 0.0), light: Directional(illuminance: 20000.0)),
        Entity(name: "camera", translation: (2.0, 3.0, 5.0), look_at: (0.0, 0.6, 0.0),
            camera: Perspective(fov_y_degrees: 45.0, near: 0.1)),
    ],
)"#;

fn decode_octahedral(e: Vec2) -> Vec3 {
    let mut n = Vec3::new(e.x, e.y, 1.0 - e.x.abs() - e.y.abs());
    if n.z < 0.0 {
        let folded =
            (Vec2::ONE - Vec2::new(n.y, n.x).abs()) * Vec2::new(n.x.signum(), n.y.signum());
        n.x = folded.x;
        n.y = folded.y;
    }
    n.normalize()
}

/// The ball scene, loaded (from a file of its own per call: two tests load it at once).
fn ball() -> kiln_scene::scene::Scene {
    scene_from_text("normals", "ball.scene.ron", BALL)
}

const NORMALS_SIZE: (u32, u32) = (160, 96);

#[test]
fn the_prepass_writes_view_space_normals_that_match_a_ray_cast() {
    let gpu = gpu();
    let scene = ball();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let graph = std::fs::read_to_string(root().join("graphs/minimal.graph.ron"))
        .unwrap()
        .replace(
            r#""hdr": Texture(format: Rgba16Float, size: Output),"#,
            r#""hdr": Texture(format: Rgba16Float, size: Output), "normals": Texture(format: Rg16Float, size: Output),"#,
        )
        .replace(
            r#"writes: {"depth": Depth(Clear(0.0))}"#,
            r#"writes: {"depth": Depth(Clear(0.0)), "normals": Color(Clear((0.0, 0.0, 0.0, 0.0)))}"#,
        );
    let exec = executor(
        &gpu,
        &graph,
        Some((&scene, &gpu_scene)),
        NORMALS_SIZE,
        &["normals"],
    );
    normals_match_a_ray_cast(&gpu, exec, &scene, &gpu_scene);
}

#[test]
fn the_gbuffer_writes_view_space_normals_that_match_a_ray_cast() {
    let gpu = gpu();
    let scene = ball();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    // The ball has no normal map: the shading normal the G-buffer keeps is the geometric one.
    let exec = executor_in_graphs(
        &gpu,
        &minimal_deferred(""),
        Some((&scene, &gpu_scene)),
        NORMALS_SIZE,
        &["normals"],
    );
    normals_match_a_ray_cast(&gpu, exec, &scene, &gpu_scene);
}

/// Render the ball with `exec` and hold its `normals` against a ray cast of the scene.
fn normals_match_a_ray_cast(
    gpu: &Gpu,
    mut exec: Executor,
    scene: &kiln_scene::scene::Scene,
    gpu_scene: &GpuScene,
) {
    let (w, h) = NORMALS_SIZE;
    let view = FrameView::of_scene(gpu_scene, w, h);
    exec.render(gpu, Some(gpu_scene), &view).unwrap();
    let texels = read_texture(gpu, exec.texture("normals").unwrap())
        .unwrap()
        .to_rgba_f32()
        .unwrap();
    let camera = &scene.cameras[0];
    let kiln_scene::camera::Projection::Perspective { fov_y, .. } = camera.projection else {
        unreachable!()
    };
    let pinhole = Pinhole {
        world_from_view: camera.world_from_view.as_dmat4(),
        fov_y: f64::from(fov_y),
        aspect: f64::from(w) / f64::from(h),
    };
    let view_from_world = camera.world_from_view.inverse().as_dmat4();
    let (mut worst, mut compared) = (0.0f64, 0);
    for y in (0..h).step_by(3) {
        for x in (0..w).step_by(3) {
            let eye = pinhole.eye();
            let d = pinhole.ray(x, y, w, h);
            // The sphere first, then the plane; skip the silhouette's mixed pixels.
            let center = DVec3::new(0.0, 1.0, 0.0);
            let oc = eye - center;
            let b = oc.dot(d);
            let disc = b * b - (oc.length_squared() - 1.0);
            let normal = if disc > 0.05 {
                (eye + d * (-b - disc.sqrt()) - center).normalize()
            } else if disc > -0.05 {
                continue;
            } else {
                let t = -eye.y / d.y;
                let at = eye + d * t;
                if t <= 0.0 || at.x.abs() > 5.8 || at.z.abs() > 5.8 {
                    continue;
                }
                DVec3::Y
            };
            let want = view_from_world.transform_vector3(normal).normalize();
            let i = ((y * w + x) * 4) as usize;
            let got = decode_octahedral(Vec2::new(texels[i], texels[i + 1])).as_dvec3();
            worst = worst.max((got - want).length());
            compared += 1;
        }
    }
    println!("normals: worst difference {worst:.5} over {compared} pixels");
    assert!(compared > 1000, "{compared}");
    // Half floats hold the encoding to about 1e-3; the sphere's interpolated normals add
    // a little at 256 segments.
    assert!(worst < 5e-3, "worst normal difference {worst}");
}

#[test]
fn the_octahedral_decoder_of_this_test_catches_a_wrong_normal() {
    // A known-bad input: the encoding of one normal decoded as another fails the bound the
    // test above uses.
    let a = decode_octahedral(Vec2::new(0.3, -0.2));
    let b = decode_octahedral(Vec2::new(0.3, -0.19));
    assert!((a - b).length() > 5e-3);
}

#[test]
fn a_gbuffer_pass_without_its_four_formats_is_refused_with_what_it_needs() {
    let gpu = gpu();
    let scene = kiln_scene::load(&root().join("assets/scenes/courtyard.scene.ron")).unwrap();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    // The albedo in half floats: two attachments then share the emission's format.
    let graph = minimal_deferred("").replace(
        r#""gbuffer_albedo": Texture(format: Rgba8UnormSrgb, size: Output),"#,
        r#""gbuffer_albedo": Texture(format: Rgba16Float, size: Output),"#,
    );
    let err =
        support::try_executor_in_graphs(&gpu, &graph, Some((&scene, &gpu_scene)), (64, 32), &[])
            .err()
            .expect("refused");
    let text = err.to_string();
    assert!(
        text.contains("a G-buffer pass needs exactly one albedo attachment in Rgba8UnormSrgb"),
        "{text}"
    );
}
