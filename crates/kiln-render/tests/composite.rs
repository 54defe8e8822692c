//! The composite pass against its documented rule (shaders/composite.wgsl): the frame seen
//! through premultiplied clouds, then fog, `hdr * a + rgb` for each, with the fog's slice
//! found from the view distance of the pixel's depth. Each input is uploaded, so the CPU
//! knows exactly what the pass should make of them; the clouds are one value everywhere,
//! which their depth-aware upsample must give back exactly.

mod support;

use glam::{DVec4, Vec4Swizzles};
use kiln_render::FrameView;
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::scene_gpu::textures::f32_to_f16;
use support::{executor_reading, gpu, scene_from_text};

const SIZE: (u32, u32) = (64, 36);
const SLICES: u32 = 16;
const FAR_M: f64 = 40.0;

/// The composite pass on uploaded inputs. A volume left out is a resource nothing writes,
/// so the pass's optional read of it is dropped, as in a frame without that volume.
fn graph(clouds: bool, fog: bool) -> String {
    let origin = |present: bool| if present { ", origin: Imported" } else { "" };
    format!(
        r#"Graph(name: "composite", output: "hdr_final", resources: {{
        "depth": Texture(format: Depth32Float, size: Output),
        "hdr": Texture(format: Rgba16Float, size: Output, origin: Imported),
        "clouds_half": Texture(format: Rgba16Float, size: Scaled(0.5){}),
        "froxel_light": Texture(format: Rgba16Float, size: Fixed(8, 4), slices: {SLICES}{}),
        "hdr_final": Texture(format: Rgba16Float, size: Output),
    }}, passes: [
        Pass(name: "prepass", kind: "depth_prepass", writes: {{"depth": Depth(Clear(0.0))}}),
        Pass(name: "composite", kind: "fullscreen", shader: "composite.wgsl", entry: "fs_main",
             reads: {{"hdr": Sampled, "depth": Sampled(Depth), "clouds_half": Optional(Sampled),
                     "froxel_light": Optional(Sampled)}},
             writes: {{"hdr_final": Color(DontCare)}}, params: {{"fog_far_m": {FAR_M:?}}}),
    ])"#,
        origin(clouds),
        origin(fog)
    )
}

const SCENE: &str = r#"Scene(
    materials: {"grey": Material(base_color: (0.5, 0.5, 0.5, 1.0))},
    entities: [
        Entity(name: "ground", mesh: Plane(size: (200.0, 200.0)), material: "grey"),
        Entity(name: "camera", translation: (0.0, 2.0, 0.0), look_at: (0.0, 1.0, -10.0),
               camera: Perspective(fov_y_degrees: 60.0, near: 0.1)),
    ],
    // Around the camera, so that every pixel's ray reaches the layer and composite lays
    // the uploaded clouds over it (it skips them where a ray cannot reach the layer).
    clouds: Clouds(bottom: -1000.0, top: 1000.0),
)"#;

/// The frame's colour at pixel (x, y): a ramp, so each pixel is told apart.
fn frame_colour(x: u32, y: u32) -> [f32; 3] {
    [0.25 + x as f32 / 64.0, 0.5 + y as f32 / 32.0, 1.0]
}

/// The fog of slice k: in-scattering growing and transmittance falling with distance,
/// linear in k so that the hardware's filtering is linear too.
fn fog_slice(k: f64) -> [f64; 4] {
    [0.1 * k, 0.05 * k, 0.02 * k, 1.0 - 0.05 * k]
}

const CLOUDS: [f32; 4] = [0.75, 0.5, 0.25, 0.5];

fn upload(gpu: &kiln_render::Gpu, texture: &wgpu::Texture, texels: &[[f32; 4]]) {
    let bytes: Vec<u8> = texels
        .iter()
        .flat_map(|t| t.iter().flat_map(|c| f32_to_f16(*c).to_le_bytes()))
        .collect();
    let size = texture.size();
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

struct Composited {
    out: Vec<[f32; 4]>,
    depth: Vec<f32>,
    view_from_clip: glam::DMat4,
}

fn composite(clouds: bool, fog: bool) -> Composited {
    let gpu = gpu();
    let scene = scene_from_text("composite", "ground.scene.ron", SCENE);
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let mut exec = executor_reading(
        &gpu,
        &graph(clouds, fog),
        Some((&scene, &gpu_scene)),
        SIZE,
        &["depth", "hdr_final"],
    );
    let frame: Vec<[f32; 4]> = (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| frame_colour(x, y)))
        .map(|c| [c[0], c[1], c[2], 1.0])
        .collect();
    upload(&gpu, exec.texture("hdr").unwrap(), &frame);
    if clouds {
        upload(
            &gpu,
            exec.texture("clouds_half").unwrap(),
            &[CLOUDS; 32 * 18],
        );
    }
    if fog {
        let froxels: Vec<[f32; 4]> = (0..SLICES)
            .flat_map(|k| std::iter::repeat_n(fog_slice(f64::from(k)).map(|c| c as f32), 32))
            .collect();
        upload(&gpu, exec.texture("froxel_light").unwrap(), &froxels);
    }
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    let out = read_texture(&gpu, exec.texture("hdr_final").unwrap())
        .unwrap()
        .bytes
        .chunks_exact(8)
        .map(|t| std::array::from_fn(|c| f16_to_f32(u16::from_le_bytes([t[2 * c], t[2 * c + 1]]))))
        .collect();
    let depth = read_texture(&gpu, exec.texture("depth").unwrap())
        .unwrap()
        .bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    Composited {
        out,
        depth,
        view_from_clip: view.matrices().clip_from_view.as_dmat4().inverse(),
    }
}

/// What composite.wgsl documents for pixel i.
fn expected(c: &Composited, i: usize, clouds: bool, fog: bool) -> [f64; 3] {
    let (x, y) = (i as u32 % SIZE.0, i as u32 / SIZE.0);
    let mut colour = frame_colour(x, y).map(f64::from);
    if clouds {
        for ch in 0..3 {
            colour[ch] = colour[ch] * f64::from(CLOUDS[3]) + f64::from(CLOUDS[ch]);
        }
    }
    if fog {
        let ndc = DVec4::new(
            (f64::from(x) + 0.5) / f64::from(SIZE.0) * 2.0 - 1.0,
            1.0 - (f64::from(y) + 0.5) / f64::from(SIZE.1) * 2.0,
            f64::from(c.depth[i]),
            1.0,
        );
        let p = c.view_from_clip * ndc;
        let distance = if p.w.abs() < 1e-30 {
            f64::INFINITY
        } else {
            (p.xyz() / p.w).length()
        };
        let w = ((1.0 + distance).log2() / (1.0 + FAR_M).log2()).clamp(0.0, 1.0);
        // Linear filtering between slice centres, clamped at both ends.
        let k = (w * f64::from(SLICES) - 0.5).clamp(0.0, f64::from(SLICES - 1));
        let layer = fog_slice(k);
        for ch in 0..3 {
            colour[ch] = colour[ch] * layer[3] + layer[ch];
        }
    }
    colour
}

/// The largest difference from the rule, relative to the value.
fn worst_error(c: &Composited, clouds: bool, fog: bool) -> f64 {
    (0..c.out.len())
        .flat_map(|i| {
            let want = expected(c, i, clouds, fog);
            (0..3).map(move |ch| (i, ch, want[ch]))
        })
        .map(|(i, ch, want)| (f64::from(c.out[i][ch]) - want).abs() / want.abs().max(1e-3))
        .fold(0.0, f64::max)
}

/// Half floats hold 11 significant bits, and filtering weights have 8 bits of fraction on
/// common hardware: 1% covers both, and a slice off by one is 5 to 10 times that.
const TOLERANCE: f64 = 0.01;

#[test]
fn without_volumes_the_frame_passes_through_unchanged() {
    let c = composite(false, false);
    assert_eq!(worst_error(&c, false, false), 0.0);
}

#[test]
fn clouds_and_fog_compose_as_documented() {
    for (clouds, fog) in [(true, false), (false, true), (true, true)] {
        let c = composite(clouds, fog);
        let worst = worst_error(&c, clouds, fog);
        println!("clouds {clouds}, fog {fog}: worst relative error {worst:.2e}");
        assert!(worst <= TOLERANCE, "clouds {clouds}, fog {fog}: {worst}");
    }
}

#[test]
fn the_tolerance_catches_fog_in_the_wrong_order() {
    // The known-bad rule: fog over the frame first, then the clouds over both.
    let c = composite(true, true);
    let swapped = (0..c.out.len())
        .flat_map(|i| {
            let fogged = expected(&c, i, false, true);
            (0..3).map(move |ch| {
                (
                    i,
                    ch,
                    fogged[ch] * f64::from(CLOUDS[3]) + f64::from(CLOUDS[ch]),
                )
            })
        })
        .map(|(i, ch, want)| (f64::from(c.out[i][ch]) - want).abs() / want.abs().max(1e-3))
        .fold(0.0, f64::max);
    println!("fog before clouds: worst relative error {swapped:.2e}");
    assert!(swapped > TOLERANCE);
}
