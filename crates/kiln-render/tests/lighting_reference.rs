//! Forward shading on the GPU against a CPU ground truth (kiln-reference), on surfaces known
//! exactly: for each pixel the test casts the camera ray at the analytic plane or sphere and
//! evaluates the BRDF in f64.
//!
//! - Direct light: one sun, a black environment. This measures the shading itself (GGX,
//!   height-correlated Smith, Schlick, Lambert): on a plane, whose normal is exact, and on a
//!   finely tessellated sphere, whose interpolated normals add little. What is left is
//!   half-float storage.
//! - Image-based light: no sun, a small HDR map with a bright patch, and a real beach map
//!   with the sun in it. The reference integrates the BRDF over every texel of the map, so
//!   it holds no approximation. The difference is the error of the technique: the
//!   irradiance map for diffuse, the split sum with a GGX-prefiltered chain for specular,
//!   whose assumption n = v = r fails most for smooth metals at grazing angles and with a
//!   sun in the map.
//!
//! - The dielectric's reflectance (KHR_materials_ior, KHR_materials_specular): a black
//!   dielectric plane under the sun, whose light is all specular, for several indices of
//!   refraction, specular strengths and colors. The reference's F0 comes from the Fresnel
//!   equations at the scene material's index of refraction; a frame rendered with one index
//!   fails against the reference for another. In the patch map, a black dielectric sphere's
//!   image-based light keeps the split sum's error when the index and the strength change
//!   (a bias not weighted by F90 would not).
//!
//! Run with `--nocapture` to see the figures.

use glam::DVec3;
use kiln_graph::{
    CompileOptions, Diagnostics, FsLoader, LoadOptions, Sources, compile, load_graph_with,
};
use kiln_reference::brdf::{Dielectric, MIN_PERCEPTUAL_ROUGHNESS, Material, brdf_cos};
use kiln_reference::camera::Pinhole;
use kiln_reference::exposure::{ev100_incident, exposure_from_ev100};
use kiln_reference::irradiance::{Equirect, equirect_direction};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use std::path::{Path, PathBuf};

const WIDTH: u32 = 240;
const HEIGHT: u32 = 160;
/// Every STRIDE-th pixel in each direction is compared, to keep the f64 reference quick.
const STRIDE: u32 = 3;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

#[derive(Clone, Copy, PartialEq)]
enum Surround {
    /// All black: only the sun lights the surface.
    Black,
    /// 64x32: a sky brighter toward the zenith, a warm ground, and a patch of 50 (about a
    /// hundred times the sky) that a smooth surface must reflect.
    Patch,
    /// The beach of `../shared/assets/hdr/spiaggia_di_mondello_1k.hdr`, box-filtered to
    /// 128x64 so the f64 reference can sum every texel for every pixel.
    Beach,
}

fn beach() -> Equirect {
    let path = root().join("../shared/assets/hdr/spiaggia_di_mondello_1k.hdr");
    let full = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb32f();
    let (w, h) = (128usize, 64usize);
    let (fx, fy) = (full.width() as usize / w, full.height() as usize / h);
    let mut texels = vec![[0.0f32; 3]; w * h];
    for (i, t) in texels.iter_mut().enumerate() {
        let (x, y) = (i % w, i / w);
        for sy in 0..fy {
            for sx in 0..fx {
                let p = full.get_pixel((x * fx + sx) as u32, (y * fy + sy) as u32);
                for (t, p) in t.iter_mut().zip(p.0) {
                    *t += p / (fx * fy) as f32;
                }
            }
        }
    }
    Equirect {
        width: w,
        height: h,
        texels,
    }
}

fn write_environment(path: &Path, surround: Surround) {
    if surround == Surround::Beach {
        let map = beach();
        let pixels: Vec<image::Rgb<f32>> = map.texels.iter().map(|t| image::Rgb(*t)).collect();
        let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
        image::codecs::hdr::HdrEncoder::new(file)
            .encode(&pixels, map.width, map.height)
            .unwrap();
        return;
    }
    let map = Equirect::from_fn(64, 32, |d| {
        if surround == Surround::Black {
            [0.0; 3]
        } else if d.y > 0.0 {
            let sky = [0.25 + 0.5 * d.y, 0.35 + 0.5 * d.y, 0.6 + 0.4 * d.y].map(|c| c as f32);
            let patch = DVec3::new(0.6, 0.55, -0.58).normalize();
            if d.dot(patch) > 0.985 {
                [50.0, 45.0, 40.0]
            } else {
                sky
            }
        } else {
            [0.3, 0.2, 0.12]
        }
    });
    let pixels: Vec<image::Rgb<f32>> = map.texels.iter().map(|t| image::Rgb(*t)).collect();
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    image::codecs::hdr::HdrEncoder::new(file)
        .encode(&pixels, 64, 32)
        .unwrap();
}

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    /// Radius 1 at the origin.
    Sphere,
    /// 20x20 in the y = 0 plane, seen from above with the sun's mirror image in view.
    Plane,
}

struct Case {
    name: &'static str,
    material: Material,
    sun: bool,
    shape: Shape,
    surround: Surround,
    /// The forward pass's `exposure_ev` parameter.
    exposure_ev: f32,
}

struct Frame {
    hdr: Vec<[f32; 4]>,
    /// The scene as loaded: the reference reads its camera, sun and environment here,
    /// never from what the executor uploaded.
    scene: kiln_scene::scene::Scene,
    forward_ms: Option<f64>,
}

fn render(case: &Case) -> Frame {
    let dir = std::env::temp_dir().join(format!(
        "kiln-lighting-{}-{}",
        case.name,
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    write_environment(&dir.join("env.hdr"), case.surround);
    let m = case.material;
    let sun = match (case.sun, case.shape) {
        (false, _) => "",
        (true, Shape::Sphere) => {
            r#"Entity(name: "sun", translation: (3.0, 4.0, 5.0), look_at: (0.0, 0.0, 0.0),
            light: Directional(illuminance: 10000.0)),"#
        }
        // Mirrored in the plane, the sun is seen at the center of the view.
        (true, Shape::Plane) => {
            r#"Entity(name: "sun", translation: (0.0, 3.0, -8.0), look_at: (0.0, 0.0, 0.0),
            light: Directional(illuminance: 10000.0)),"#
        }
    };
    let (mesh, eye) = match case.shape {
        Shape::Sphere => (
            "Sphere(radius: 1.0, segments: 512, rings: 256)",
            "(0.0, 0.0, 4.0)",
        ),
        Shape::Plane => ("Plane(size: (20.0, 20.0))", "(0.0, 1.5, 4.0)"),
    };
    let text = format!(
        r#"Scene(
    materials: {{"ball": Material(base_color: ({}, {}, {}, 1.0), metallic: {}, roughness: {},
        ior: {}, specular: {}, specular_color: ({}, {}, {}))}},
    entities: [
        Entity(name: "ball", mesh: {mesh}, material: "ball"),
        {sun}
        Entity(name: "camera", translation: {eye}, look_at: (0.0, 0.0, 0.0),
            camera: Perspective(fov_y_degrees: 40.0, near: 0.1)),
    ],
    environment: Hdr(path: "env.hdr", intensity: 1.0),
)"#,
        m.base_color[0],
        m.base_color[1],
        m.base_color[2],
        m.metallic,
        m.perceptual_roughness,
        m.dielectric.ior,
        m.dielectric.specular,
        m.dielectric.specular_color[0],
        m.dielectric.specular_color[1],
        m.dielectric.specular_color[2],
    );
    let scene_path = dir.join("ball.scene.ron");
    std::fs::write(&scene_path, text).unwrap();
    let scene = kiln_scene::load(&scene_path).unwrap_or_else(|e| panic!("{e}"));

    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let minimal = root().join("graphs/minimal.graph.ron");
    let graph = if case.exposure_ev == 0.0 {
        minimal
    } else {
        let path = dir.join("exposed.graph.ron");
        let text = format!(
            r#"Graph(extends: {:?}, overrides: {{"forward": Patch(params: {{"exposure_ev": {:?}}})}})"#,
            minimal.display().to_string(),
            case.exposure_ev
        );
        std::fs::write(&path, text).unwrap();
        path
    };
    // The variant lives in a temporary folder and extends the shipped graph: its reads are
    // allowed anywhere below the file system's root, which holds both.
    let options = LoadOptions {
        root: Some(PathBuf::from("/")),
        ..LoadOptions::default()
    };
    let desc = load_graph_with(&graph, &mut FsLoader, &options, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("{diags:#?}"));
    let options = CompileOptions {
        width: WIDTH,
        height: HEIGHT,
        features: scene.features(),
        read_back: vec!["hdr".into()],
        ..CompileOptions::default()
    };
    let plan = compile(&desc, &options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"));
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    let gpu = gpu();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let inputs = ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let mut exec = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));
    let view = FrameView::of_scene(&gpu_scene, WIDTH, HEIGHT);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    let times = exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    let image = read_texture(&gpu, exec.texture("hdr").unwrap()).unwrap();
    let hdr = image
        .bytes
        .chunks_exact(8)
        .map(|p| [0, 1, 2, 3].map(|i| f16_to_f32(u16::from_le_bytes([p[2 * i], p[2 * i + 1]]))))
        .collect();
    let forward_ms = times
        .passes
        .iter()
        .find(|(n, _)| &**n == "forward")
        .map(|(_, ms)| *ms);
    Frame {
        hdr,
        scene,
        forward_ms,
    }
}

/// The scene's camera as a pinhole, from the scene file's own description.
fn pinhole(scene: &kiln_scene::scene::Scene) -> Pinhole {
    let camera = &scene.cameras[0];
    let kiln_scene::camera::Projection::Perspective { fov_y, .. } = camera.projection else {
        panic!("the test scenes use a perspective camera");
    };
    Pinhole {
        world_from_view: camera.world_from_view.as_dmat4(),
        fov_y: f64::from(fov_y),
        aspect: f64::from(WIDTH) / f64::from(HEIGHT),
    }
}

/// The scene's sun: the direction towards it and its illuminance times its color, read from
/// the scene's first directional light.
fn scene_sun(scene: &kiln_scene::scene::Scene) -> Option<(DVec3, DVec3)> {
    scene.lights.iter().find_map(|l| match l.kind {
        kiln_scene::light::LightKind::Directional { .. } => Some((
            -l.direction.as_dvec3().normalize(),
            (l.color * l.intensity).as_dvec3(),
        )),
        _ => None,
    })
}

/// The exposure an incident meter gives for the light the scene is lit by: its sun, or
/// 1000 lux when it has none (`docs/scene-format.md`, "Exposure").
fn metered_exposure(scene: &kiln_scene::scene::Scene) -> f64 {
    let lux = scene_sun(scene).map_or(1000.0, |(_, e)| e.max_element());
    exposure_from_ev100(ev100_incident(lux))
}

/// The normal where the ray through pixel (x, y) meets the surface, with the direction to
/// the eye; `None` off the surface and near its edge, where a pixel is part sky.
fn hit(camera: &Pinhole, shape: Shape, x: u32, y: u32) -> Option<(DVec3, DVec3)> {
    let eye = camera.eye();
    let d = camera.ray(x, y, WIDTH, HEIGHT);
    if shape == Shape::Plane {
        let t = -eye.y / d.y;
        let at = eye + d * t;
        let inside = t > 0.0 && at.x.abs() < 9.7 && at.z.abs() < 9.7;
        return inside.then_some((DVec3::Y, -d));
    }
    // |eye + t d| = 1.
    let b = eye.dot(d);
    let c = eye.length_squared() - 1.0;
    let disc = b * b - c;
    // disc = 1 - (the ray's distance from the center)²; keep to 0.97 of the radius, clear
    // of the silhouette's mixed pixels.
    if 1.0 - disc > 0.97 * 0.97 {
        return None;
    }
    let t = -b - disc.sqrt();
    let n = (eye + d * t).normalize();
    Some((n, -d))
}

/// Outgoing radiance at a sphere point: the sun, or the sum over every environment texel.
fn reference(frame: &Frame, m: &Material, n: DVec3, v: DVec3) -> [f64; 3] {
    let mut out = [0.0; 3];
    if let Some((l, illuminance)) = scene_sun(&frame.scene) {
        let f = brdf_cos(n, v, l, m, MIN_PERCEPTUAL_ROUGHNESS);
        for c in 0..3 {
            out[c] += f[c] * illuminance[c];
        }
    }
    if let Some(kiln_scene::environment::Environment::Map(env)) = &frame.scene.environment {
        // Each texel is the mean radiance over its patch of sphere: integrate the BRDF over
        // the patch at SUB x SUB points, so a lobe narrower than a texel (or a texel as
        // bright as a sun) is summed as finely as it is shaped.
        const SUB: usize = 3;
        let (w, h) = (env.width as usize, env.height as usize);
        let d_phi = std::f64::consts::TAU / (w * SUB) as f64;
        for y in 0..h {
            for sy in 0..SUB {
                let v0 = (y * SUB + sy) as f64 / (h * SUB) as f64;
                let v1 = (y * SUB + sy + 1) as f64 / (h * SUB) as f64;
                let omega =
                    d_phi * ((std::f64::consts::PI * v0).cos() - (std::f64::consts::PI * v1).cos());
                for x in 0..w {
                    let t = env.rgb[y * w + x];
                    if t == [0.0; 3] {
                        continue;
                    }
                    for sx in 0..SUB {
                        let u = (x * SUB + sx) as f64 / (w * SUB) as f64 + 0.5 / (w * SUB) as f64;
                        let l = equirect_direction(u, 0.5 * (v0 + v1), f64::from(env.rotation));
                        if l.dot(n) <= 0.0 {
                            continue;
                        }
                        let f = brdf_cos(n, v, l, m, MIN_PERCEPTUAL_ROUGHNESS);
                        for c in 0..3 {
                            out[c] += f[c] * f64::from(t[c]) * omega * f64::from(env.intensity);
                        }
                    }
                }
            }
        }
    }
    out
}

struct Errors {
    mean: f64,
    p95: f64,
    max: f64,
    pixels: usize,
}

fn measure(case: &Case) -> (Errors, Option<f64>) {
    measure_against(case, &case.material)
}

/// The frame of `case` against the reference for `material` (the case's own, or another to
/// show that a wrong one fails).
fn measure_against(case: &Case, material: &Material) -> (Errors, Option<f64>) {
    let frame = render(case);
    let exposure = metered_exposure(&frame.scene) * f64::from(case.exposure_ev).exp2();
    let camera = pinhole(&frame.scene);
    let mut errors = Vec::new();
    for y in (0..HEIGHT).step_by(STRIDE as usize) {
        for x in (0..WIDTH).step_by(STRIDE as usize) {
            let Some((n, v)) = hit(&camera, case.shape, x, y) else {
                continue;
            };
            let want = reference(&frame, material, n, v);
            let got = frame.hdr[(y * WIDTH + x) as usize];
            assert!(got.iter().all(|c| c.is_finite()), "({x}, {y}): {got:?}");
            // Relative to the pixel's brightest channel, so dark channels do not dominate.
            let scale = want.iter().cloned().fold(0.0, f64::max).max(1e-6);
            let e = (0..3)
                .map(|c| (f64::from(got[c]) / exposure - want[c]).abs() / scale)
                .fold(0.0, f64::max);
            errors.push(e);
        }
    }
    errors.sort_by(f64::total_cmp);
    let n = errors.len();
    assert!(n > 500, "only {n} pixels on the sphere");
    let e = Errors {
        mean: errors.iter().sum::<f64>() / n as f64,
        p95: errors[n * 95 / 100],
        max: errors[n - 1],
        pixels: n,
    };
    println!(
        "{}: {} pixels, relative error mean {:.4}, p95 {:.4}, max {:.4}; forward pass {} ms",
        case.name,
        e.pixels,
        e.mean,
        e.p95,
        e.max,
        frame
            .forward_ms
            .map_or("(no timestamps)".into(), |ms| format!("{ms:.2}"))
    );
    (e, frame.forward_ms)
}

fn material(base: [f64; 3], metallic: f64, roughness: f64) -> Material {
    Material {
        base_color: base,
        metallic,
        perceptual_roughness: roughness,
        dielectric: Dielectric::GLTF,
    }
}

#[test]
fn direct_sunlight_matches_the_f64_brdf() {
    let case = |name, material, shape| Case {
        name,
        material,
        sun: true,
        shape,
        surround: Surround::Black,
        exposure_ev: 0.0,
    };
    // (case, bound on the mean, bound on the 95th percentile): measured 0.0004-0.0005 and
    // 0.0006-0.0009, the rounding of half floats.
    for (case, mean, p95) in [
        (
            case(
                "sun, plane, rough dielectric",
                material([0.8, 0.3, 0.2], 0.0, 0.7),
                Shape::Plane,
            ),
            0.001,
            0.002,
        ),
        (
            case(
                "sun, plane, smooth dielectric",
                material([0.2, 0.5, 0.8], 0.0, 0.1),
                Shape::Plane,
            ),
            0.001,
            0.002,
        ),
        (
            case(
                "sun, plane, metal",
                material([0.95, 0.64, 0.54], 1.0, 0.3),
                Shape::Plane,
            ),
            0.001,
            0.002,
        ),
        (
            case(
                "sun, sphere, rough dielectric",
                material([0.8, 0.3, 0.2], 0.0, 0.7),
                Shape::Sphere,
            ),
            0.001,
            0.002,
        ),
        (
            case(
                "sun, sphere, metal",
                material([0.95, 0.64, 0.54], 1.0, 0.4),
                Shape::Sphere,
            ),
            0.001,
            0.002,
        ),
    ] {
        let (e, _) = measure(&case);
        assert!(e.mean < mean && e.p95 < p95, "{}", case.name);
    }
}

#[test]
fn the_forward_exposure_parameter_scales_lit_radiance() {
    // One stop up and two down: the frame must match the reference times 2 and 1/4 as
    // closely as it matches it at 0 EV.
    for (name, exposure_ev) in [("sun, plane, +1 EV", 1.0), ("sun, plane, -2 EV", -2.0)] {
        let case = Case {
            name,
            material: material([0.8, 0.3, 0.2], 0.0, 0.7),
            sun: true,
            shape: Shape::Plane,
            surround: Surround::Black,
            exposure_ev,
        };
        let (e, _) = measure(&case);
        assert!(e.mean < 0.001 && e.p95 < 0.002, "{}", case.name);
    }
}

#[test]
fn image_based_light_is_within_its_measured_error() {
    let rough = material([0.8, 0.8, 0.8], 0.0, 0.8);
    let metal = material([0.95, 0.93, 0.88], 1.0, 0.35);
    // Bounds on the mean error: the figures measured, with headroom.
    for (name, m, surround, bound) in [
        (
            "environment (patch), rough dielectric",
            rough,
            Surround::Patch,
            0.03,
        ),
        ("environment (patch), metal", metal, Surround::Patch, 0.3),
        (
            "environment (beach), rough dielectric",
            rough,
            Surround::Beach,
            0.03,
        ),
        ("environment (beach), metal", metal, Surround::Beach, 0.4),
    ] {
        let case = Case {
            name,
            material: m,
            sun: false,
            shape: Shape::Sphere,
            surround,
            exposure_ev: 0.0,
        };
        let (e, _) = measure(&case);
        assert!(e.mean < bound, "{}", case.name);
    }
}

#[test]
fn ior_and_specular_move_the_reflection_as_the_fresnel_equations_say() {
    // Black, so all the plane reflects is specular: at the sun's mirror image F is F0, the
    // Fresnel reflectance of the index of refraction, tinted and scaled by the specular
    // extension.
    let dielectric = |ior, specular, specular_color| Dielectric {
        ior,
        specular,
        specular_color,
    };
    let case = |name, dielectric| Case {
        name,
        material: Material {
            dielectric,
            ..material([0.0; 3], 0.0, 0.3)
        },
        sun: true,
        shape: Shape::Plane,
        surround: Surround::Black,
        exposure_ev: 0.0,
    };
    let water = case("ior 1.33 (water)", dielectric(1.33, 1.0, [1.0; 3]));
    let dense = case("ior 2.4 (diamond)", dielectric(2.4, 1.0, [1.0; 3]));
    let cases = [
        water,
        dense,
        case("ior 0 (a reflectance of 1)", dielectric(0.0, 1.0, [1.0; 3])),
        case("specular 0.25", dielectric(1.5, 0.25, [1.0; 3])),
        case(
            "specular color (1, 0.5, 0.1), ior 1.7",
            dielectric(1.7, 1.0, [1.0, 0.5, 0.1]),
        ),
    ];
    // The bounds of the plain sunlit plane: half-float rounding.
    for case in &cases {
        let (e, _) = measure(case);
        assert!(e.mean < 0.001 && e.p95 < 0.002, "{}", case.name);
    }
    // Known bad: diamond's frame against the reference for glTF's plain 1.5 (F0 0.17 vs
    // 0.04), and the frame with specular 0.25 against strength 1.
    let (e, _) = measure_against(&cases[1], &material([0.0; 3], 0.0, 0.3));
    assert!(
        e.mean > 0.1,
        "an ignored index of refraction must fail: {}",
        e.mean
    );
    let (e, _) = measure_against(&cases[3], &material([0.0; 3], 0.0, 0.3));
    assert!(
        e.mean > 0.1,
        "an ignored specular strength must fail: {}",
        e.mean
    );
}

#[test]
fn image_based_light_follows_the_dielectric_reflectance() {
    // A black dielectric sphere in the patch map: its light is the split-sum specular term
    // alone, F0 times the fit's scale plus F90 times its bias. The technique's own error
    // (measured: mean 0.230 for glTF's plain dielectric, 0.230 for ior 2.4 and for a
    // strength of 0.5; the metal's is 0.196) must not grow when ior and strength change.
    let black = |ior, specular| Material {
        dielectric: Dielectric {
            ior,
            specular,
            specular_color: [1.0; 3],
        },
        ..material([0.0; 3], 0.0, 0.5)
    };
    let case = |name, material| Case {
        name,
        material,
        sun: false,
        shape: Shape::Sphere,
        surround: Surround::Patch,
        exposure_ev: 0.0,
    };
    let dense = case("environment (patch), black, ior 2.4", black(2.4, 1.0));
    for c in [
        case("environment (patch), black, ior 1.5", black(1.5, 1.0)),
        case("environment (patch), black, specular 0.5", black(1.5, 0.5)),
    ] {
        let (e, _) = measure(&c);
        assert!(e.mean < 0.3, "{}", c.name);
    }
    let (e, _) = measure(&dense);
    assert!(e.mean < 0.3, "{}", dense.name);
    // Known bad: the ior 2.4 frame against glass's reference.
    let (e, _) = measure_against(&dense, &black(1.5, 1.0));
    assert!(
        e.mean > 1.0,
        "an ignored index of refraction must fail: {}",
        e.mean
    );
}
