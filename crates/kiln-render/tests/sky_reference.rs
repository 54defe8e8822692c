//! The sky pass's lookup tables (transmittance, multiple scattering, sky view) against
//! kiln-reference's f64 integrals of the same atmosphere (`kiln_reference::sky`), read from
//! the same scene: single scattering, the multiple-scattering term and the sunlit ground,
//! each rendered alone (the pass's `scattering` parameter) and measured alone.
//!
//! Hard cases: the sun at the zenith, at the horizon and 2 degrees below it (twilight); a
//! view straight up and straight down; a camera at 0 m and at 10 km.

mod support;

use glam::DVec3;
use kiln_reference::camera::Pinhole;
use kiln_reference::sky::air::Air;
use kiln_reference::sky::scattering::{SkyRadiance, SkyReference};
use kiln_render::FrameView;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_scene::scene::Scene;
use support::{executor_reading, gpu, scene_from_text};

const SIZE: (u32, u32) = (48, 27);
/// The reference is integrated at every `STRIDE`-th pixel in x and y, from the centre.
const STRIDE: u32 = 8;
/// Gauss–Legendre nodes per piece: within 4e-4 of twice as many
/// (`kiln-reference/tests/sky.rs`).
const ORDER: usize = 8;

/// The sky alone into a float target, with the sun's disk off (the reference has none).
fn graph(params: &str) -> String {
    format!(
        r#"Graph(name: "sky", output: "hdr", resources: {{
        "hdr": Texture(format: Rgba32Float, size: Output),
    }}, passes: [
        Pass(name: "sky", kind: "sky", writes: {{"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}},
             params: {{"sun_disk_scale": 0.0, {params}}}),
    ])"#
    )
}

struct Case {
    name: &'static str,
    scene: Scene,
    /// Bounds on the mean relative error of single scattering, the multiple-scattering
    /// term and the ground, at the pass's default quality: about 1.5 times what they
    /// measure, so a regression fails them.
    bounds: [f64; 3],
}

/// A scene with no geometry: the sun at `sun_elevation` degrees towards +Z, a camera at
/// `altitude` metres pitched by `pitch` degrees and turned by `yaw` from looking at the sun.
fn scene(name: &str, sun_elevation: f64, altitude: f64, pitch: f64, yaw: f64) -> Scene {
    let text = format!(
        r#"Scene(
    entities: [
        Entity(name: "sun", rotation: Euler(pitch: {:?}), light: Directional(illuminance: 1.0)),
        Entity(name: "camera", translation: (0.0, {altitude:?}, 0.0),
               rotation: Euler(yaw: {:?}, pitch: {pitch:?}),
               camera: Perspective(fov_y_degrees: 60.0, near: 0.1)),
    ],
    environment: Sky(turbidity: 2.5, ground_albedo: (0.3, 0.3, 0.3), intensity: 1.0),
)"#,
        -sun_elevation,
        180.0 + yaw,
    );
    scene_from_text("sky_reference", &format!("{name}.scene.ron"), &text)
}

const TWILIGHT: &str = "twilight (sun -2 degrees), at the ground, towards the sun";
const ZENITH: &str = "sun at the zenith, at the ground, the horizon";
const HORIZON: &str = "sun at the horizon, at the ground, towards it";
const UP: &str = "view straight up, sun at 30 degrees, at the ground";
const HIGH_HORIZON: &str = "sun at the horizon, from 10 km, across the horizon";
const HIGH_TWILIGHT: &str = "twilight (sun -2 degrees), from 10 km, towards the sun";
const STRAIGHT_DOWN: &str = "view straight down, sun at 30 degrees, from 10 km";

fn cases() -> Vec<Case> {
    let case = |name: &'static str, sun, altitude, pitch, yaw, bounds| Case {
        name,
        scene: scene(
            &name.replace(|c: char| !c.is_alphanumeric(), "_"),
            sun,
            altitude,
            pitch,
            yaw,
        ),
        bounds,
    };
    vec![
        case(ZENITH, 90.0, 0.0, 10.0, 0.0, [0.0015, 0.045, 0.008]),
        case(HORIZON, 0.0, 0.0, 10.0, 0.0, [0.003, 0.018, NO_GROUND]),
        case(TWILIGHT, -2.0, 0.0, 10.0, 0.0, [0.0025, 0.11, NO_GROUND]),
        case(UP, 30.0, 0.0, 90.0, 0.0, [0.001, 0.065, NO_GROUND]),
        case(STRAIGHT_DOWN, 30.0, 10e3, -90.0, 0.0, [0.0025, 0.08, 0.017]),
        case(
            HIGH_HORIZON,
            0.0,
            10e3,
            0.0,
            90.0,
            [0.0015, 0.10, NO_GROUND],
        ),
        case(
            HIGH_TWILIGHT,
            -2.0,
            10e3,
            0.0,
            0.0,
            [0.0015, 0.13, NO_GROUND],
        ),
    ]
}

/// The bound of the ground term in a case whose sampled pixels all see the sky.
const NO_GROUND: f64 = 0.01;

/// The reference of every case, integrated once for all the tests of this file.
fn references() -> &'static [Vec<(usize, SkyRadiance)>] {
    static REFERENCES: std::sync::OnceLock<Vec<Vec<(usize, SkyRadiance)>>> =
        std::sync::OnceLock::new();
    REFERENCES.get_or_init(|| {
        cases()
            .iter()
            .map(|c| reference(&c.scene, Air::of_scene(&c.scene).unwrap()))
            .collect()
    })
}

/// One term of the sky per pixel, per unit sun illuminance (the frame's exposure taken
/// out), for the pass's `scattering` choice.
fn render(scene: &Scene, params: &str) -> Vec<DVec3> {
    let gpu = gpu();
    let gpu_scene = GpuScene::new(&gpu, scene);
    let mut exec = executor_reading(
        &gpu,
        &graph(params),
        Some((scene, &gpu_scene)),
        SIZE,
        &["hdr"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    let exposure = f64::from(view.exposure);
    read_texture(&gpu, exec.texture("hdr").unwrap())
        .unwrap()
        .bytes
        .chunks_exact(16)
        .map(|t| {
            let c =
                |i: usize| f64::from(f32::from_le_bytes(t[4 * i..4 * i + 4].try_into().unwrap()));
            DVec3::new(c(0), c(1), c(2)) / exposure
        })
        .collect()
}

struct Terms {
    single: Vec<DVec3>,
    multiple: Vec<DVec3>,
    ground: Vec<DVec3>,
}

fn render_terms(scene: &Scene, extra: &str) -> Terms {
    let term = |t: &str| render(scene, &format!("\"scattering\": {t}, {extra}"));
    Terms {
        single: term("single"),
        multiple: term("multiple"),
        ground: term("ground"),
    }
}

/// The sampled pixels' indices and their f64 radiance, from the scene's own camera, sun
/// and atmosphere.
fn reference(scene: &Scene, air: Air) -> Vec<(usize, SkyRadiance)> {
    let camera = Pinhole::of_scene(scene, SIZE.0, SIZE.1).unwrap();
    let sun = &scene.lights[0];
    let to_sun = -sun.direction.as_dvec3().normalize();
    let eye = DVec3::new(0.0, air.bottom_radius + camera.eye().y.max(0.0), 0.0);
    let sky = SkyReference::new(air, ORDER);
    let pixels: Vec<(u32, u32)> = (STRIDE / 2..SIZE.1)
        .step_by(STRIDE as usize)
        .flat_map(|y| {
            (STRIDE / 2..SIZE.0)
                .step_by(STRIDE as usize)
                .map(move |x| (x, y))
        })
        .collect();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = pixels.len().div_ceil(threads);
    std::thread::scope(|s| {
        let workers: Vec<_> = pixels
            .chunks(chunk)
            .map(|part| {
                let sky = &sky;
                s.spawn(move || {
                    part.iter()
                        .map(|&(x, y)| {
                            let dir = camera.ray(x, y, SIZE.0, SIZE.1);
                            ((y * SIZE.0 + x) as usize, sky.radiance(eye, dir, to_sun))
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().unwrap())
            .collect()
    })
}

fn luminance(c: DVec3) -> f64 {
    c.dot(DVec3::new(0.2126, 0.7152, 0.0722))
}

/// Relative luminance error over the sampled pixels where the reference term has light.
#[derive(Clone, Copy, Debug, Default)]
struct Error {
    mean: f64,
    max: f64,
    pixels: usize,
}

/// Where a term is below this fraction of the case's brightest total it is left out of
/// the relative error: the ground term is zero above the horizon, and twilight's
/// single scattering vanishes in the planet's shadow.
const NEGLIGIBLE: f64 = 1e-3;

fn error(got: &[DVec3], want: &[(usize, DVec3)], scale: f64) -> Error {
    let mut e = Error::default();
    for (i, w) in want {
        let w = luminance(*w);
        if w <= NEGLIGIBLE * scale {
            continue;
        }
        let r = (luminance(got[*i]) - w).abs() / w;
        e.mean += r;
        e.max = e.max.max(r);
        e.pixels += 1;
    }
    if e.pixels > 0 {
        e.mean /= e.pixels as f64;
    }
    e
}

struct CaseErrors {
    single: Error,
    multiple: Error,
    ground: Error,
}

fn measure(gpu: &Terms, reference: &[(usize, SkyRadiance)]) -> CaseErrors {
    let scale = reference
        .iter()
        .map(|(_, r)| luminance(r.total()))
        .fold(0.0, f64::max);
    let term = |f: fn(&SkyRadiance) -> DVec3| -> Vec<(usize, DVec3)> {
        reference.iter().map(|(i, r)| (*i, f(r))).collect()
    };
    CaseErrors {
        single: error(&gpu.single, &term(|r| r.single), scale),
        multiple: error(&gpu.multiple, &term(|r| r.multiple), scale),
        ground: error(&gpu.ground, &term(|r| r.ground), scale),
    }
}

fn within(e: &CaseErrors, bounds: [f64; 3]) -> bool {
    e.single.mean <= bounds[0] && e.multiple.mean <= bounds[1] && e.ground.mean <= bounds[2]
}

fn print(name: &str, e: &CaseErrors) {
    let show = |e: &Error| {
        if e.pixels == 0 {
            "-".to_string()
        } else {
            format!(
                "mean {:.2}%, max {:.2}% ({} px)",
                100.0 * e.mean,
                100.0 * e.max,
                e.pixels
            )
        }
    };
    println!(
        "{name}: single {}; multiple {}; ground {}",
        show(&e.single),
        show(&e.multiple),
        show(&e.ground)
    );
}

#[test]
fn sky_tables_against_the_f64_integrals() {
    let mut failures = Vec::new();
    for (case, want) in cases().iter().zip(references()) {
        let gpu = render_terms(&case.scene, "");
        for term in [&gpu.single, &gpu.multiple, &gpu.ground] {
            assert!(
                term.iter().all(|c| c.is_finite() && c.min_element() >= 0.0),
                "{}",
                case.name
            );
        }
        // Not black where the reference has light, twilight included.
        for (i, r) in want {
            let total = gpu.single[*i] + gpu.multiple[*i] + gpu.ground[*i];
            if luminance(r.total()) > 0.0 {
                assert!(luminance(total) > 0.0, "{}: pixel {i} is black", case.name);
            }
        }
        let e = measure(&gpu, want);
        print(case.name, &e);
        if !within(&e, case.bounds) {
            failures.push(case.name);
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// Known-bad inputs of those bounds, each failing the bound of the term it spoils: the
/// sky rendered with the sun 5 degrees higher than the reference's (single scattering and
/// the ground), the multiple-scattering table integrated over one direction instead of 64
/// (the multiple term), and a reference without ozone (twilight's single scattering: ozone
/// is what keeps it blue). And, nearer the bound, the multiple-scattering table at
/// Hillaire's 32x32 instead of 64x64 fails it towards a sun on the horizon, where the
/// table's steps in the sun's angle are what the error is made of.
#[test]
fn the_bounds_catch_a_wrong_sun_too_few_directions_and_no_ozone() {
    let cases = cases();
    let down = cases.iter().position(|c| c.name == STRAIGHT_DOWN).unwrap();
    let (truth, want) = (&cases[down], &references()[down]);

    let higher_sun = render_terms(&scene("bad_sun", 35.0, 10e3, -90.0, 0.0), "");
    let e = measure(&higher_sun, want);
    print("sun 5 degrees higher", &e);
    assert!(e.single.mean > truth.bounds[0], "{:?}", e.single);
    assert!(e.ground.mean > truth.bounds[2], "{:?}", e.ground);

    let one_direction = render_terms(&truth.scene, "\"multiple_scattering_directions\": 1");
    let e = measure(&one_direction, want);
    print("one direction for multiple scattering", &e);
    assert!(e.multiple.mean > truth.bounds[1], "{:?}", e.multiple);

    let twilight = cases.iter().find(|c| c.name == TWILIGHT).unwrap();
    let no_ozone = Air {
        ozone_absorption: DVec3::ZERO,
        ..Air::of_scene(&twilight.scene).unwrap()
    };
    let e = measure(
        &render_terms(&twilight.scene, ""),
        &reference(&twilight.scene, no_ozone),
    );
    print("twilight against a reference without ozone", &e);
    assert!(e.single.mean > twilight.bounds[0], "{:?}", e.single);

    let horizon = cases.iter().position(|c| c.name == HORIZON).unwrap();
    let want: Vec<(usize, DVec3)> = references()[horizon]
        .iter()
        .map(|(i, r)| (*i, r.multiple))
        .collect();
    let scale = want.iter().map(|(_, r)| luminance(*r)).fold(0.0, f64::max);
    let coarse = render(
        &cases[horizon].scene,
        "\"scattering\": multiple, \"multiple_scattering_size\": 32",
    );
    let e = error(&coarse, &want, scale);
    println!(
        "sun on the horizon, 32x32 table: multiple mean {:.2}%",
        100.0 * e.mean
    );
    assert!(e.mean > cases[horizon].bounds[1], "{e:?}");
}

/// The multiple-scattering table's quality parameters move its error: from a coarse table
/// to a fine one the error of the multiple term falls, on a view straight up and towards a
/// sun on the horizon (where the table's resolution in the sun's angle matters most).
#[test]
fn multiple_scattering_quality_trades_error() {
    let settings = [(16, 4, 10), (32, 8, 20), (64, 8, 20), (64, 16, 80)];
    let cases = cases();
    for name in [UP, HORIZON] {
        let index = cases.iter().position(|c| c.name == name).unwrap();
        let case = &cases[index];
        let want: Vec<(usize, DVec3)> = references()[index]
            .iter()
            .map(|(i, r)| (*i, r.multiple))
            .collect();
        let scale = want.iter().map(|(_, r)| luminance(*r)).fold(0.0, f64::max);
        let errors: Vec<Error> = settings
            .iter()
            .map(|(size, directions, steps)| {
                let params = format!(
                    "\"scattering\": multiple, \"multiple_scattering_size\": {size}, \
                     \"multiple_scattering_directions\": {directions}, \
                     \"multiple_scattering_steps\": {steps}"
                );
                let e = error(&render(&case.scene, &params), &want, scale);
                println!(
                    "{}: table {size}x{size}, {directions}x{directions} directions, {steps} steps: \
                     multiple mean {:.2}%, max {:.2}%",
                    case.name,
                    100.0 * e.mean,
                    100.0 * e.max
                );
                e
            })
            .collect();
        let (coarse, fine) = (errors[0].mean, errors[settings.len() - 1].mean);
        assert!(
            fine < 0.5 * coarse,
            "{}: {fine} against {coarse}",
            case.name
        );
    }
}
