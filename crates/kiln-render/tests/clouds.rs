//! The cloud pass (`shaders/clouds.wgsl`) seen through composite, against kiln-reference's
//! converged f64 march of each pixel's ray through the same layer, with the noise
//! evaluated in f64 at every sample (not read from the 8-bit textures), up to the surface
//! an exact BVH cast finds. Hard cases: coverage 1, a camera inside the layer and above it,
//! the sun at the horizon, and g close to 1; coverage 0 must leave the frame as it is.
//!
//! Each frame is rendered twice over an uploaded `hdr`: black, so composite gives the
//! in-scattered light alone, then white, which adds the transmittance. The pixels compared
//! are the even ones, whose rays the half-resolution texels march (clouds.wgsl), every
//! fourth in x and y.

mod support;

use glam::DVec3;
use kiln_reference::bvh::{Bvh, Sides};
use kiln_reference::camera::Pinhole;
use kiln_reference::clouds::layer::CloudField;
use kiln_reference::clouds::march::{CloudLighting, CloudScene, Steps};
use kiln_reference::clouds::relative_mse;
use kiln_reference::fog::march::FogScene;
use kiln_render::FrameView;
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::scene_gpu::textures::f32_to_f16;
use kiln_scene::scene::Scene;
use std::sync::OnceLock;
use support::{executor_reading, gpu, scene_from_text};

const SIZE: (u32, u32) = (160, 90);
/// The reference is marched at every `STRIDE`-th pixel in x and y, from pixel 0: even
/// pixels, each a half-resolution texel's own.
const STRIDE: u32 = 4;
/// The converged reference: the tests below see it settle to within 5e-5 (1.2e-5 at worst) of twice as
/// many steps.
const REFERENCE: Steps = Steps {
    view: 512,
    light: 64,
};

/// The cloud pass's parameters; `Default` is forward_plus's.
#[derive(Clone, Copy, Debug)]
struct Params {
    steps: u32,
    light_steps: u32,
    far_m: f64,
    light_far_m: f64,
    erosion: f64,
    g_forward: f64,
    g_back: f64,
    forward_weight: f64,
    octaves: u32,
    octave_scattering: f64,
    octave_extinction: f64,
    octave_anisotropy: f64,
}

impl Default for Params {
    fn default() -> Params {
        Params {
            steps: 64,
            light_steps: 6,
            far_m: 30000.0,
            light_far_m: 5000.0,
            erosion: 0.3,
            g_forward: 0.8,
            g_back: -0.3,
            forward_weight: 0.7,
            octaves: 4,
            octave_scattering: 0.5,
            octave_extinction: 0.5,
            octave_anisotropy: 0.5,
        }
    }
}

#[test]
fn the_test_defaults_are_forward_plus_parameters() {
    let graph = support::shipped_graph("forward_plus.graph.ron");
    let p = Params::default();
    for (name, value) in [
        ("steps", p.steps.to_string()),
        ("light_steps", p.light_steps.to_string()),
        ("far_m", format!("{:?}", p.far_m)),
        ("light_far_m", format!("{:?}", p.light_far_m)),
        ("erosion", format!("{:?}", p.erosion)),
        ("g_forward", format!("{:?}", p.g_forward)),
        ("g_back", format!("{:?}", p.g_back)),
        ("forward_weight", format!("{:?}", p.forward_weight)),
        ("octaves", p.octaves.to_string()),
        ("octave_scattering", format!("{:?}", p.octave_scattering)),
        ("octave_extinction", format!("{:?}", p.octave_extinction)),
        ("octave_anisotropy", format!("{:?}", p.octave_anisotropy)),
    ] {
        let entry = format!("\"{name}\": {value}");
        assert!(graph.contains(&entry), "forward_plus lacks {entry}");
    }
}

/// The cloud pass and composite as forward_plus runs them, with `p`, and the clouds at
/// `scale` times the output's resolution (forward_plus's is 0.5).
fn graph_at(p: &Params, scale: f64) -> String {
    format!(
        r#"Graph(name: "clouds", output: "hdr_final", resources: {{
        "depth": Texture(format: Depth32Float, size: Output),
        "hdr": Texture(format: Rgba16Float, size: Output, origin: Imported),
        "clouds_half": Texture(format: Rgba16Float, size: Scaled({scale:?})),
        "froxel_light": Texture(format: Rgba16Float, size: Fixed(160, 90), slices: 64),
        "hdr_final": Texture(format: Rgba16Float, size: Output),
    }}, passes: [
        Pass(name: "prepass", kind: "depth_prepass", writes: {{"depth": Depth(Clear(0.0))}}),
        Pass(name: "clouds", kind: "compute", shader: "clouds.wgsl", entry: "main", when: Has(Clouds),
             reads: {{"depth": Sampled(Depth)}}, writes: {{"clouds_half": StorageWrite}},
             params: {{"steps": {}, "light_steps": {}, "far_m": {:?}, "light_far_m": {:?}, "erosion": {:?},
                      "g_forward": {:?}, "g_back": {:?}, "forward_weight": {:?}, "octaves": {},
                      "octave_scattering": {:?}, "octave_extinction": {:?}, "octave_anisotropy": {:?}}}),
        Pass(name: "composite", kind: "fullscreen", shader: "composite.wgsl", entry: "fs_main",
             reads: {{"hdr": Sampled, "depth": Sampled(Depth), "clouds_half": Optional(Sampled),
                     "froxel_light": Optional(Sampled)}},
             writes: {{"hdr_final": Color(DontCare)}}, params: {{"fog_far_m": 200.0}}),
    ])"#,
        p.steps,
        p.light_steps,
        p.far_m,
        p.light_far_m,
        p.erosion,
        p.g_forward,
        p.g_back,
        p.forward_weight,
        p.octaves,
        p.octave_scattering,
        p.octave_extinction,
        p.octave_anisotropy,
    )
}

/// A 200 km ground plane seen from `camera` looking at `target`, under a sun whose
/// direction is from `sun` towards the origin, with the scene-file `clouds`.
fn scene(name: &str, camera: DVec3, target: DVec3, sun: DVec3, clouds: &str) -> Scene {
    let text = format!(
        r#"Scene(
    materials: {{"grey": Material(base_color: (0.3, 0.3, 0.3, 1.0))}},
    entities: [
        Entity(name: "ground", mesh: Plane(size: (200000.0, 200000.0)), material: "grey"),
        Entity(name: "camera", translation: {:?}, look_at: {:?},
               camera: Perspective(fov_y_degrees: 60.0, near: 0.5)),
        Entity(name: "sun", translation: {:?}, look_at: (0.0, 0.0, 0.0),
               light: Directional(illuminance: 100000.0)),
    ],
    {clouds}
)"#,
        tuple(camera),
        tuple(target),
        tuple(sun)
    );
    scene_from_text("clouds", &format!("{name}.scene.ron"), &text)
}

fn tuple(v: DVec3) -> (f64, f64, f64) {
    (v.x, v.y, v.z)
}

/// A sun `elevation` degrees above the horizon, `azimuth` degrees from straight ahead
/// (−Z) towards +X.
fn sun_at(elevation: f64, azimuth: f64) -> DVec3 {
    let (e, a) = (elevation.to_radians(), azimuth.to_radians());
    DVec3::new(e.cos() * a.sin(), e.sin(), -e.cos() * a.cos()) * 100.0
}

/// A point 1 km from `camera`, `pitch` degrees above the horizon straight ahead.
fn ahead(camera: DVec3, pitch: f64) -> DVec3 {
    let p = pitch.to_radians();
    camera + DVec3::new(0.0, p.sin(), -p.cos()) * 1000.0
}

const LAYER: &str = "clouds: Clouds(bottom: 1500.0, top: 4000.0, coverage: 0.5, density: 0.02),";

struct Case {
    name: &'static str,
    scene: Scene,
    params: Params,
}

const BELOW: &str = "below the layer, sun behind at 35°";
const G_NEAR_ONE: &str = "g_forward 0.99, looking towards the sun";

fn cases() -> &'static [Case] {
    static CASES: OnceLock<Vec<Case>> = OnceLock::new();
    CASES.get_or_init(|| {
        let ground = DVec3::new(0.0, 2.0, 0.0);
        let inside = DVec3::new(0.0, 2700.0, 0.0);
        let above = DVec3::new(0.0, 6000.0, 0.0);
        vec![
            Case {
                name: BELOW,
                scene: scene(
                    "below",
                    ground,
                    ahead(ground, 25.0),
                    sun_at(35.0, 150.0),
                    LAYER,
                ),
                params: Params::default(),
            },
            Case {
                name: "coverage 1",
                scene: scene(
                    "overcast",
                    ground,
                    ahead(ground, 25.0),
                    sun_at(35.0, 150.0),
                    &LAYER.replace("coverage: 0.5", "coverage: 1.0"),
                ),
                params: Params::default(),
            },
            Case {
                name: "camera inside the layer",
                scene: scene(
                    "inside",
                    inside,
                    ahead(inside, 5.0),
                    sun_at(40.0, 60.0),
                    LAYER,
                ),
                params: Params::default(),
            },
            Case {
                name: "camera above the layer, ground through the gaps",
                scene: scene(
                    "above",
                    above,
                    ahead(above, -35.0),
                    sun_at(30.0, 120.0),
                    LAYER,
                ),
                params: Params::default(),
            },
            Case {
                name: "sun at the horizon, ahead",
                scene: scene(
                    "horizon",
                    ground,
                    ahead(ground, 20.0),
                    sun_at(0.5, 10.0),
                    LAYER,
                ),
                params: Params::default(),
            },
            Case {
                name: G_NEAR_ONE,
                scene: scene(
                    "g_near_one",
                    ground,
                    ahead(ground, 25.0),
                    sun_at(25.0, 0.0),
                    LAYER,
                ),
                params: Params {
                    g_forward: 0.99,
                    ..Params::default()
                },
            },
        ]
    })
}

/// Composite's output over a black and then a white `hdr`: per pixel, the in-scattered
/// light (rgb) and the transmittance.
struct Clouds {
    light: Vec<[f64; 3]>,
    transmittance: Vec<f64>,
    exposure: f64,
}

fn upload_constant(gpu: &kiln_render::Gpu, texture: &wgpu::Texture, value: f32) {
    let size = texture.size();
    let texel: Vec<u8> = [value, value, value, 1.0]
        .iter()
        .flat_map(|c| f32_to_f16(*c).to_le_bytes())
        .collect();
    let bytes = texel.repeat((size.width * size.height) as usize);
    gpu.queue.write_texture(
        texture.as_image_copy(),
        &bytes,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size.width * 8),
            rows_per_image: Some(size.height),
        },
        size,
    );
}

fn render_on(gpu: &kiln_render::Gpu, scene: &Scene, p: &Params) -> Clouds {
    render_at(gpu, scene, p, 0.5)
}

fn render_at(gpu: &kiln_render::Gpu, scene: &Scene, p: &Params, scale: f64) -> Clouds {
    let gpu_scene = GpuScene::new(gpu, scene);
    let mut exec = executor_reading(
        gpu,
        &graph_at(p, scale),
        Some((scene, &gpu_scene)),
        SIZE,
        &["hdr_final"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    let mut frame = |value: f32| -> Vec<[f64; 3]> {
        upload_constant(gpu, exec.texture("hdr").unwrap(), value);
        exec.render(gpu, Some(&gpu_scene), &view).unwrap();
        read_texture(gpu, exec.texture("hdr_final").unwrap())
            .unwrap()
            .bytes
            .chunks_exact(8)
            .map(|t| {
                std::array::from_fn(|c| {
                    f64::from(f16_to_f32(u16::from_le_bytes([t[2 * c], t[2 * c + 1]])))
                })
            })
            .collect()
    };
    let light = frame(0.0);
    let white = frame(1.0);
    Clouds {
        transmittance: white.iter().zip(&light).map(|(w, l)| w[1] - l[1]).collect(),
        light,
        exposure: f64::from(view.exposure),
    }
}

/// The reference's view of a case: the layer and its lighting as the scene and `p` set
/// them.
fn cloud_scene(scene: &Scene, p: &Params) -> CloudScene {
    let (sun, _) = FogScene::lights_of(scene);
    let sun = sun.expect("every case has a sun");
    CloudScene {
        field: CloudField::of_scene(scene.clouds.as_ref().unwrap(), p.erosion),
        lighting: CloudLighting {
            to_sun: sun.to_sun,
            illuminance: sun.illuminance,
            g_forward: p.g_forward,
            g_back: p.g_back,
            forward_weight: p.forward_weight,
            octaves: p.octaves,
            octave_scattering: p.octave_scattering,
            octave_extinction: p.octave_extinction,
            octave_anisotropy: p.octave_anisotropy,
        },
        far_m: p.far_m,
        light_far_m: p.light_far_m,
    }
}

/// A reference pixel: its index, in-scattered light (not exposed) and transmittance.
type Sample = (usize, DVec3, f64);

/// The reference at every `stride`-th pixel, marched with `steps`.
fn reference_at(scene: &Scene, p: &Params, steps: Steps, stride: u32) -> Vec<Sample> {
    reference_from(scene, p, steps, stride, 0)
}

/// The reference at every `stride`-th pixel from pixel (`first`, `first`).
fn reference_from(scene: &Scene, p: &Params, steps: Steps, stride: u32, first: u32) -> Vec<Sample> {
    let bvh = Bvh::of_scene(scene);
    let camera = Pinhole::of_scene(scene, SIZE.0, SIZE.1).unwrap();
    let clouds = cloud_scene(scene, p);
    let eye = camera.eye();
    let pixels: Vec<(u32, u32)> = (first..SIZE.1)
        .step_by(stride as usize)
        .flat_map(|y| {
            (first..SIZE.0)
                .step_by(stride as usize)
                .map(move |x| (x, y))
        })
        .collect();
    let work = |&(x, y): &(u32, u32)| {
        let dir = camera.ray(x, y, SIZE.0, SIZE.1);
        let hit = bvh
            .closest_hit(eye, dir, 0.0, f64::INFINITY, Sides::Both)
            .map_or(f64::INFINITY, |h| h.t);
        let g = clouds.gather(eye, dir, hit, steps);
        ((y * SIZE.0 + x) as usize, g.inscattered, g.transmittance)
    };
    std::thread::scope(|s| {
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let chunk = pixels.len().div_ceil(threads);
        let workers: Vec<_> = pixels
            .chunks(chunk)
            .map(|part| s.spawn(move || part.iter().map(work).collect::<Vec<_>>()))
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap())
            .collect()
    })
}

/// The converged reference of each case, at its own parameters, computed once.
fn reference(case: usize) -> &'static [Sample] {
    static REFS: OnceLock<Vec<OnceLock<Vec<Sample>>>> = OnceLock::new();
    let refs = REFS.get_or_init(|| cases().iter().map(|_| OnceLock::new()).collect());
    refs[case].get_or_init(|| {
        let c = &cases()[case];
        reference_at(&c.scene, &c.params, REFERENCE, STRIDE)
    })
}

fn luminance(c: DVec3) -> f64 {
    c.dot(DVec3::new(0.2126, 0.7152, 0.0722))
}

#[derive(Debug)]
struct Error {
    /// relMSE of the in-scattered luminance: Σ (ΔY)² / Σ Y².
    light: f64,
    /// relMSE of the transmittance.
    transmittance: f64,
    /// Largest |ΔT|.
    worst_transmittance: f64,
}

fn error(c: &Clouds, reference: &[Sample]) -> Error {
    let light = relative_mse(reference.iter().map(|(i, l, _)| {
        (
            luminance(DVec3::from_array(c.light[*i])),
            luminance(*l * c.exposure),
        )
    }));
    let transmittance = relative_mse(reference.iter().map(|(i, _, t)| (c.transmittance[*i], *t)));
    let worst_transmittance = reference
        .iter()
        .map(|(i, _, t)| (c.transmittance[*i] - t).abs())
        .fold(0.0, f64::max);
    Error {
        light,
        transmittance,
        worst_transmittance,
    }
}

/// The target for the in-scattered light and the transmittance at the default steps:
/// relMSE at most 1e-3. Every case meets it for the transmittance; for the light only g
/// 0.99 does at 64 view steps and 6 light steps (README, "Accuracy"): the error curves
/// show both step counts limiting the others, and the 8-bit noise textures' floor below it
/// everywhere but above the layer (2.0e-3 at 512 and 64 steps).
const TARGET: f64 = 1e-3;

/// The bounds each case is held to: about 1.5 times what it measures now, against
/// regressions, with the target for the transmittance.
fn bounds(case: &str) -> (f64, f64) {
    match case {
        BELOW => (3.2e-3, TARGET),
        "coverage 1" => (2.9e-2, TARGET),
        "camera inside the layer" => (6.7e-3, TARGET),
        "camera above the layer, ground through the gaps" => (6.1e-3, TARGET),
        "sun at the horizon, ahead" => (0.33, TARGET),
        G_NEAR_ONE => (6e-5, TARGET),
        other => panic!("no bounds for {other}"),
    }
}

/// The reference settles: 512 view steps and 64 light steps against twice both, at every
/// eighth pixel of every case.
#[test]
fn the_reference_converges() {
    let mut worst: f64 = 0.0;
    for case in cases() {
        let coarse = Steps {
            view: REFERENCE.view / 2,
            light: REFERENCE.light / 2,
        };
        let fine = Steps {
            view: REFERENCE.view * 2,
            light: REFERENCE.light * 2,
        };
        let at = |s| reference_at(&case.scene, &case.params, s, 8);
        let (c, r, f) = (at(coarse), at(REFERENCE), at(fine));
        let rel = |a: &[Sample], b: &[Sample]| {
            relative_mse(
                a.iter()
                    .zip(b)
                    .map(|(x, y)| (luminance(x.1), luminance(y.1))),
            )
        };
        let (half, here) = (rel(&c, &f), rel(&r, &f));
        println!(
            "{}: relMSE against 1024/128 steps: 256/32 {half:.2e}, 512/64 {here:.2e}",
            case.name
        );
        worst = worst.max(here);
    }
    assert!(worst < 5e-5, "{worst}");
}

/// Every case at the default steps against the reference, within its bounds; and the error
/// curves against `steps` and `light_steps`, printed.
#[test]
fn clouds_against_the_f64_march() {
    let gpu = gpu();
    let mut failures = Vec::new();
    for (k, case) in cases().iter().enumerate() {
        let reference = reference(k);
        let e = error(&render_on(&gpu, &case.scene, &case.params), reference);
        println!(
            "{}: relMSE light {:.2e}, transmittance {:.2e}, worst |ΔT| {:.3}",
            case.name, e.light, e.transmittance, e.worst_transmittance
        );
        let (light_bound, transmittance_bound) = bounds(case.name);
        if e.light > light_bound || e.transmittance > transmittance_bound {
            failures.push((case.name, e));
        }
        let mut curve = String::new();
        for steps in [16, 32, 64, 128, 256] {
            let p = Params {
                steps,
                ..case.params
            };
            let e = error(&render_on(&gpu, &case.scene, &p), reference);
            curve += &format!(" {steps}: {:.2e}/{:.2e}", e.light, e.transmittance);
        }
        println!("  steps (light_steps 6), relMSE light/T:{curve}");
        let mut curve = String::new();
        for light_steps in [1, 2, 3, 6, 12, 24] {
            let p = Params {
                light_steps,
                ..case.params
            };
            let e = error(&render_on(&gpu, &case.scene, &p), reference);
            curve += &format!(" {light_steps}: {:.2e}", e.light);
        }
        println!("  light_steps (steps 64), relMSE light:{curve}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// forward_plus's final frame on the courtyard with `clouds` (a scene-file field, or
/// nothing), at 160x90, rendered on `gpu`.
fn forward_plus_ldr(gpu: &kiln_render::Gpu, clouds: &str) -> Vec<u8> {
    let text = support::courtyard_text();
    let end = text.rfind(')').unwrap();
    let text = format!("{}{clouds}\n)", &text[..end]);
    let scene = scene_from_text("clouds", "courtyard_clouds.scene.ron", &text);
    assert_eq!(scene.clouds.is_some(), !clouds.is_empty());
    let gpu_scene = GpuScene::new(gpu, &scene);
    let size = (160, 90);
    let mut exec = support::executor_in_graphs(
        gpu,
        &support::shipped_graph("forward_plus.graph.ron"),
        Some((&scene, &gpu_scene)),
        size,
        &["ldr"],
    );
    let view = FrameView::of_scene(&gpu_scene, size.0, size.1);
    exec.render(gpu, Some(&gpu_scene), &view).unwrap();
    support::ldr(gpu, &exec)
}

/// A layer just above the courtyard's camera, so that its sky shows it.
const LOW_LAYER: &str = "clouds: Clouds(bottom: 6.0, top: 40.0, coverage: COVERAGE, density: 0.05, shape_scale: 0.01, detail_scale: 0.05),";

/// Clouds of coverage 0 run the cloud pass and leave forward_plus's frame exactly as it is
/// without clouds; coverage 0.6 (the known-bad input) does not. The noise is generated once
/// on the device for both cloudy frames.
#[test]
fn coverage_zero_renders_the_frame_without_clouds_exactly() {
    let gpu = gpu();
    let none = forward_plus_ldr(&gpu, "");
    assert_eq!(gpu.cloud_noise.generations(), 0);
    let zero = forward_plus_ldr(&gpu, &LOW_LAYER.replace("COVERAGE", "0.0"));
    let some = forward_plus_ldr(&gpu, &LOW_LAYER.replace("COVERAGE", "0.6"));
    let (differ_zero, differ_some) = (
        support::differing(&none, &zero),
        support::differing(&none, &some),
    );
    println!(
        "bytes differing from the frame without clouds: coverage 0 {differ_zero}, coverage 0.6 {differ_some}"
    );
    assert_eq!(none, zero);
    assert!(differ_some > 100, "{differ_some}");
    assert_eq!(gpu.cloud_noise.generations(), 1);
}

/// A wall 60 m ahead, under clouds that fill the sky around it: every pixel of the wall, at
/// full resolution (the half-resolution texels' own and the upsampled ones between), shows
/// the frame behind it unchanged, while the sky above it is clouded.
#[test]
fn clouds_never_draw_in_front_of_nearer_geometry() {
    let ground = DVec3::new(0.0, 2.0, 0.0);
    let text = format!(
        r#"Scene(
    materials: {{"grey": Material(base_color: (0.3, 0.3, 0.3, 1.0))}},
    entities: [
        Entity(name: "wall", translation: (0.0, 0.0, -60.0), mesh: Cube(size: (40.0, 60.0, 2.0)), material: "grey"),
        Entity(name: "camera", translation: {:?}, look_at: {:?},
               camera: Perspective(fov_y_degrees: 60.0, near: 0.5)),
        Entity(name: "sun", translation: {:?}, look_at: (0.0, 0.0, 0.0),
               light: Directional(illuminance: 100000.0)),
    ],
    {}
)"#,
        tuple(ground),
        tuple(ahead(ground, 25.0)),
        tuple(sun_at(35.0, 150.0)),
        LAYER.replace("coverage: 0.5", "coverage: 1.0"),
    );
    let scene = scene_from_text("clouds", "wall.scene.ron", &text);
    let c = render_on(&gpu(), &scene, &Params::default());
    let bvh = Bvh::of_scene(&scene);
    let camera = Pinhole::of_scene(&scene, SIZE.0, SIZE.1).unwrap();
    let (mut wall, mut sky_clouded) = (0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let i = (y * SIZE.0 + x) as usize;
            let hit = bvh.closest_hit(
                camera.eye(),
                camera.ray(x, y, SIZE.0, SIZE.1),
                0.0,
                f64::INFINITY,
                Sides::Both,
            );
            match hit {
                Some(h) if h.t < 1000.0 => {
                    wall += 1;
                    assert_eq!(c.light[i], [0.0; 3], "pixel ({x}, {y})");
                    assert_eq!(c.transmittance[i], 1.0, "pixel ({x}, {y})");
                }
                None if c.transmittance[i] < 0.5 => sky_clouded += 1,
                _ => {}
            }
        }
    }
    println!("wall pixels {wall}, clouded sky pixels {sky_clouded}");
    assert!(wall > 1000 && sky_clouded > 1000, "{wall} {sky_clouded}");
}

/// Case `k` rendered with `bad` instead of its own parameters fails the case's bounds, in
/// light or in transmittance.
fn assert_fails_the_bounds(gpu: &kiln_render::Gpu, k: usize, what: &str, bad: &Params) {
    let case = &cases()[k];
    let (light_bound, transmittance_bound) = bounds(case.name);
    let e = error(&render_on(gpu, &case.scene, bad), reference(k));
    println!(
        "{what}: relMSE light {:.2e}, transmittance {:.2e}",
        e.light, e.transmittance
    );
    assert!(
        e.light > light_bound || e.transmittance > transmittance_bound,
        "{what}: {e:?}"
    );
}

/// Known-bad inputs of the bounds, on the first case: no light march (`light_steps` 0: no
/// self-shadowing), the erosion dropped, the phase's lobes swapped, and single scattering
/// alone (one octave) must each fail them.
#[test]
fn the_bounds_catch_no_light_march_no_erosion_swapped_lobes_and_one_octave() {
    let gpu = gpu();
    let case = &cases()[0];
    assert_eq!(case.name, BELOW);
    let p = case.params;
    for (what, bad) in [
        (
            "light_steps 0",
            Params {
                light_steps: 0,
                ..p
            },
        ),
        ("erosion 0", Params { erosion: 0.0, ..p }),
        (
            "lobes swapped",
            Params {
                g_forward: p.g_back,
                g_back: p.g_forward,
                ..p
            },
        ),
        ("one octave", Params { octaves: 1, ..p }),
    ] {
        assert_fails_the_bounds(&gpu, 0, what, &bad);
    }
}

/// The one case within the target is held to 1.5 times what it measures; a forward lobe of
/// 0.95 against the reference's 0.99, and half the light steps, each fail that bound.
#[test]
fn the_g_near_one_bound_catches_a_softer_lobe_and_fewer_light_steps() {
    let gpu = gpu();
    let k = cases().iter().position(|c| c.name == G_NEAR_ONE).unwrap();
    let p = cases()[k].params;
    for (what, bad) in [
        (
            "g_forward 0.95",
            Params {
                g_forward: 0.95,
                ..p
            },
        ),
        (
            "light_steps 3",
            Params {
                light_steps: 3,
                ..p
            },
        ),
    ] {
        assert_fails_the_bounds(&gpu, k, what, &bad);
    }
}

/// The pixels between the half-resolution texels, odd in x and y, which composite blends
/// from four texels by depth, on the first case. At 160x90 the clouds change a lot from
/// one pixel to the next: the mean of the exact reference at the four diagonal neighbours
/// misses these pixels by relMSE 0.161 in light and 4.17e-2 in transmittance, and the GPU
/// (0.161, 4.16e-2) loses no more than that. The bounds hold it there; the known-bad input
/// is the clouds at an eighth of the resolution, where those pixels lie up to four pixels
/// from a marched ray.
#[test]
fn upsampled_pixels_against_the_f64_march() {
    let gpu = gpu();
    let case = &cases()[0];
    let (light_bound, transmittance_bound) = (0.2, 0.055);
    let odd = reference_from(&case.scene, &case.params, REFERENCE, STRIDE, 1);
    let within = |e: &Error| e.light < light_bound && e.transmittance < transmittance_bound;
    let half = error(&render_at(&gpu, &case.scene, &case.params, 0.5), &odd);
    let eighth = error(&render_at(&gpu, &case.scene, &case.params, 0.125), &odd);
    println!(
        "{}, odd pixels: relMSE light {:.2e}, transmittance {:.2e}; clouds at 1/8 resolution {:.2e}, {:.2e}",
        case.name, half.light, half.transmittance, eighth.light, eighth.transmittance
    );
    assert!(within(&half), "{half:?}");
    assert!(!within(&eighth), "{eighth:?}");
}

/// The largest difference over slice 0 of a noise texture (RGBA8, `size`² texels) between
/// `channels` (the first `count`) of each texel and `definition` at a point of the texel:
/// its centre, or with `at_corner` its lower corner.
fn worst_texel_difference(
    texels: &[u8],
    size: u32,
    count: usize,
    definition: impl Fn(DVec3) -> [f64; 2],
    at_corner: bool,
) -> f64 {
    let offset = if at_corner { 0.0 } else { 0.5 };
    let mut worst: f64 = 0.0;
    for j in 0..size {
        for i in 0..size {
            let u = DVec3::new(
                (f64::from(i) + offset) / f64::from(size),
                (f64::from(j) + offset) / f64::from(size),
                offset / f64::from(size),
            );
            let want = definition(u);
            let at = ((j * size + i) * 4) as usize;
            for c in 0..count {
                worst = worst.max((f64::from(texels[at + c]) / 255.0 - want[c]).abs());
            }
        }
    }
    worst
}

/// The noise textures the GPU generates hold kiln-reference's f64 definition at their
/// texel centres, over the whole of slice 0: within half an 8-bit step and f32's error.
/// The known-bad reading: the definition at the texels' corners misses by several steps.
#[test]
fn the_noise_textures_hold_the_f64_definition_at_texel_centres() {
    use kiln_reference::clouds::noise::{erosion_channel, shape_channels};
    use kiln_render::cloud_noise::{EROSION_SIZE, SHAPE_SIZE, noise};
    let gpu = gpu();
    let noise = noise(&gpu).unwrap();
    let shape = read_texture(&gpu, &noise.shape_texture).unwrap().bytes;
    let erosion = read_texture(&gpu, &noise.erosion_texture).unwrap().bytes;
    let erosion_def = |u: DVec3| [erosion_channel(u), 0.0];
    let shape_centre = worst_texel_difference(&shape, SHAPE_SIZE, 2, shape_channels, false);
    let erosion_centre = worst_texel_difference(&erosion, EROSION_SIZE, 1, erosion_def, false);
    let shape_corner = worst_texel_difference(&shape, SHAPE_SIZE, 2, shape_channels, true);
    let erosion_corner = worst_texel_difference(&erosion, EROSION_SIZE, 1, erosion_def, true);
    println!(
        "worst texel against the f64 noise, in 8-bit steps: shape {:.3}, erosion {:.3}; at texel corners {:.1}, {:.1}",
        shape_centre * 255.0,
        erosion_centre * 255.0,
        shape_corner * 255.0,
        erosion_corner * 255.0
    );
    let bound = 0.6 / 255.0;
    assert!(shape_centre < bound && erosion_centre < bound);
    assert!(shape_corner > 4.0 * bound && erosion_corner > 4.0 * bound);
    assert_eq!(gpu.cloud_noise.generations(), 1);
}
