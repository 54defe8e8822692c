//! Deferred shading against forward shading: the same scene through a G-buffer and one
//! fullscreen lighting pass, and through the forward pass, gives the same LDR frame within
//! what the G-buffer rounds away. Both light with `scene/lighting.wgsl`, so the difference
//! is the G-buffer's precision alone:
//! - base color in Rgba8UnormSrgb: half an sRGB step of rounding, about half an LDR step
//!   after lighting and tonemapping, so single steps flip along bands of equal brightness:
//!   up to 0.5 of the mean;
//! - metallic, roughness, reflectance and occlusion in Rgba8Unorm: half of 1/255 each.
//!   Roughness matters most: on a smooth metal (roughness 0.05, a = 0.0025) 1/510 of
//!   roughness changes a by 8% and the GGX peak by 16%, several steps on a highlight's rim;
//! - the normal in Rg16Float octahedral: about 5e-4 rad, a fifth of that lobe's width;
//! - the position rebuilt from depth, and the shading normal standing in for the geometric
//!   one in the shadow lookup's offset: single pixels along shadow edges.
//!
//! The last three touch few pixels, so the bound is on the mean (1 step of 1/255) and the
//! 99th percentile (3 steps) of each channel's difference, as the issue proposes; the
//! largest difference is reported, not bounded. Measured at 320x180 on lavapipe: courtyard
//! mean 0.09/0.05/0.15, p99 1, max 2; helmets mean 0.65/0.61/0.52, p99 2, max 9 (five pixels
//! over 3 steps, all on the normal-mapped DamagedHelmet; with Rg32Float normals the largest
//! difference is 3 steps, so those five are the half-float normals); many lights mean
//! 0.04/0.02/0.07, p99 1, max 3. Known-bad frames fail the bound: every light 7% too bright
//! on all three scenes, and roughness floored at 0.15 (as a lighting pass decoding
//! roughness wrongly would) on the helmets.
//!
//! `frame_difference` takes any two graph texts; the shipped `deferred` against
//! `forward_plus` is held to the same bound. There GTAO adds a tail on the helmets (max 19,
//! 132 pixels over 3 steps, within the bound): it reads the G-buffer's normal-mapped normals
//! where forward_plus gives it the prepass's geometric ones.

mod support;

use kiln_render::scene_gpu::GpuScene;
use kiln_render::{FrameView, Gpu};
use kiln_scene::scene::Scene;
use support::{executor_in_graphs, gpu, minimal_deferred, shipped_graph, shipped_scene};

const SIZE: (u32, u32) = (320, 180);

/// The largest mean difference accepted, in LDR steps of 1/255.
const MEAN_STEPS: f64 = 1.0;
/// The largest 99th percentile of the difference accepted, in LDR steps.
const P99_STEPS: u8 = 3;

fn render(gpu: &Gpu, text: &str, scene: &Scene, gpu_scene: &GpuScene) -> Vec<u8> {
    let mut exec = executor_in_graphs(gpu, text, Some((scene, gpu_scene)), SIZE, &["ldr"]);
    let view = FrameView::of_scene(gpu_scene, SIZE.0, SIZE.1);
    exec.render(gpu, Some(gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    support::ldr(gpu, &exec)
}

/// How two RGBA8 frames differ in their color channels, in steps of 1/255.
#[derive(Debug)]
struct Difference {
    /// Mean absolute difference per channel (R, G, B).
    mean: [f64; 3],
    /// 99th percentile of the absolute difference per channel.
    p99: [u8; 3],
    /// The largest difference in any channel.
    max: u8,
    /// Pixels that differ by more than `P99_STEPS` in some channel.
    over_p99_bound: usize,
    /// Each pixel's largest channel difference, for an image of where they are.
    per_pixel: Vec<u8>,
}

impl Difference {
    fn within_bound(&self) -> bool {
        self.mean.iter().all(|&m| m <= MEAN_STEPS) && self.p99.iter().all(|&p| p <= P99_STEPS)
    }
}

fn difference(a: &[u8], b: &[u8]) -> Difference {
    assert_eq!(a.len(), b.len());
    let pixels = a.len() / 4;
    let mut mean = [0.0; 3];
    let mut p99 = [0; 3];
    for (c, (m, p)) in mean.iter_mut().zip(&mut p99).enumerate() {
        let mut d: Vec<u8> = a
            .chunks_exact(4)
            .zip(b.chunks_exact(4))
            .map(|(x, y)| x[c].abs_diff(y[c]))
            .collect();
        *m = d.iter().map(|&v| f64::from(v)).sum::<f64>() / pixels as f64;
        d.sort_unstable();
        *p = d[(pixels * 99).div_ceil(100) - 1];
    }
    let per_pixel: Vec<u8> = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .map(|(x, y)| (0..3).map(|c| x[c].abs_diff(y[c])).max().unwrap())
        .collect();
    Difference {
        mean,
        p99,
        max: per_pixel.iter().copied().max().unwrap_or(0),
        over_p99_bound: per_pixel.iter().filter(|&&d| d > P99_STEPS).count(),
        per_pixel,
    }
}

/// The difference of the frames two graphs render on `scene`.
fn frame_difference(gpu: &Gpu, forward: &str, deferred: &str, scene: &Scene) -> Difference {
    let gpu_scene = GpuScene::new(gpu, scene);
    let a = render(gpu, forward, scene, &gpu_scene);
    let b = render(gpu, deferred, scene, &gpu_scene);
    // A frame to compare: most of it shows something.
    let lit = a.chunks_exact(4).filter(|p| p[..3] != [0, 0, 0]).count();
    assert!(
        lit > a.len() / 4 / 2,
        "fewer than half the forward frame's pixels are lit"
    );
    difference(&a, &b)
}

/// Where the differences lie, as a grey image (16 grey levels a step), kept beside the
/// test's other output for a look.
fn save_map(name: &str, d: &Difference) {
    let dir = std::env::temp_dir().join(format!("kiln-deferred-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let grey: Vec<u8> = d.per_pixel.iter().map(|&v| v.saturating_mul(16)).collect();
    let path = dir.join(format!("{name}.png"));
    image::save_buffer(&path, &grey, SIZE.0, SIZE.1, image::ExtendedColorType::L8).unwrap();
    println!("{name}: difference map at {}", path.display());
}

fn check_scene(file: &str) {
    let gpu = gpu();
    let scene = shipped_scene(file);
    let d = frame_difference(
        &gpu,
        &shipped_graph("minimal.graph.ron"),
        &minimal_deferred(""),
        &scene,
    );
    println!(
        "{file}: mean {:.3?} p99 {:?} max {} steps; {} pixels over {P99_STEPS} steps",
        d.mean, d.p99, d.max, d.over_p99_bound
    );
    save_map(file, &d);
    assert!(
        d.within_bound(),
        "{file}: deferred differs from forward beyond the G-buffer's precision: {d:?}",
        d = (d.mean, d.p99, d.max)
    );
}

#[test]
fn deferred_matches_forward_on_the_courtyard() {
    check_scene("courtyard.scene.ron");
}

#[test]
fn deferred_matches_forward_on_the_helmets() {
    check_scene("helmets.scene.ron");
}

#[test]
fn deferred_matches_forward_on_the_many_lights() {
    check_scene("many_lights.scene.ron");
}

#[test]
fn a_deferred_frame_with_a_lighting_error_fails_the_bound() {
    let gpu = gpu();
    let forward = shipped_graph("minimal.graph.ron");
    // Every light and the ambient 7% too bright: a wrong scale in the lighting.
    let brighter = ("exposure +0.1 EV", r#""exposure_ev": 0.1"#);
    // Smooth surfaces shaded as rougher ones, as a lighting pass decoding roughness wrongly
    // would. On the courtyard only the chrome sphere's highlight shows it (about 20 pixels,
    // up to 176 steps): the bound, on the mean and the 99th percentile, does not see an
    // error that small in area, so it is tried on the helmets, where it covers the metals.
    let rougher = ("roughness floor 0.15", r#""min_roughness": 0.15"#);
    for (file, cases) in [
        ("courtyard.scene.ron", vec![brighter]),
        ("helmets.scene.ron", vec![brighter, rougher]),
        ("many_lights.scene.ron", vec![brighter]),
    ] {
        let scene = shipped_scene(file);
        for (what, params) in cases {
            let d = frame_difference(&gpu, &forward, &minimal_deferred(params), &scene);
            println!(
                "{file}, {what}: mean {:.3?} p99 {:?} max {}; {} pixels over {P99_STEPS} steps",
                d.mean, d.p99, d.max, d.over_p99_bound
            );
            assert!(
                !d.within_bound(),
                "{file}: a deferred frame with {what} passes the bound: {:?}",
                (d.mean, d.p99, d.max)
            );
        }
    }
}

#[test]
fn the_measure_sees_one_step_everywhere_and_a_few_large_ones() {
    // One step on every channel of every pixel: a mean of exactly 1 and a p99 of 1.
    let a = vec![100u8; 4 * 1000];
    let one_up: Vec<u8> = a.iter().map(|v| v + 1).collect();
    let d = difference(&a, &one_up);
    assert_eq!((d.mean, d.p99, d.max), ([1.0; 3], [1; 3], 1));
    assert!(d.within_bound());
    // Two steps everywhere: over the mean's bound.
    let two_up: Vec<u8> = a.iter().map(|v| v + 2).collect();
    assert!(!difference(&a, &two_up).within_bound());
    // 0.5% of pixels off by 100 in red: under the 99th percentile, seen in the max.
    let mut spikes = a.clone();
    for p in spikes.chunks_exact_mut(4).step_by(200) {
        p[0] = 200;
    }
    let d = difference(&a, &spikes);
    assert_eq!((d.p99[0], d.max, d.over_p99_bound), (0, 100, 5));
    assert!((d.mean[0] - 0.5).abs() < 1e-12);
    assert!(d.within_bound());
    // 2% of them: over the percentile's bound.
    for p in spikes.chunks_exact_mut(4).step_by(50) {
        p[0] = 200;
    }
    let d = difference(&a, &spikes);
    assert_eq!(d.p99[0], 100);
    assert!(!d.within_bound());
}

#[test]
fn the_shipped_deferred_graph_matches_forward_plus() {
    let gpu = gpu();
    for file in [
        "courtyard.scene.ron",
        "helmets.scene.ron",
        "many_lights.scene.ron",
    ] {
        let scene = shipped_scene(file);
        let d = frame_difference(
            &gpu,
            &shipped_graph("forward_plus.graph.ron"),
            &shipped_graph("deferred.graph.ron"),
            &scene,
        );
        println!(
            "shipped, {file}: mean {:.3?} p99 {:?} max {} steps; {} pixels over {P99_STEPS} steps",
            d.mean, d.p99, d.max, d.over_p99_bound
        );
        save_map(&format!("shipped_{file}"), &d);
        assert!(
            d.within_bound(),
            "{file}: deferred differs from forward_plus beyond the G-buffer's precision: {:?}",
            (d.mean, d.p99, d.max)
        );
    }
}
