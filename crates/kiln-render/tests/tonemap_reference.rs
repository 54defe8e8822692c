//! The tonemap pass on the GPU against the f64 curves of kiln-reference, on the inputs that
//! break tone curves: zero, subnormal halves, the half-float maximum, inf, NaN and negative
//! values, each next to ordinary ones so that a bad texel cannot leak into its neighbors;
//! in the scene color, and in the bloom it mixes in.

mod support;

use kiln_reference::tonemap::{Operator, sanitize_hdr, srgb_encode, tonemap};
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::textures::f32_to_f16;
use support::{executor_reading, gpu};

/// Inputs, all exactly representable as halves (or special), in the order written.
const INPUTS: &[[f32; 3]] = &[
    [0.0, 0.0, 0.0],
    [5.960_464_5e-8, 1.0e-3, 0.18],
    [0.18, 0.18, 0.18],
    [1.0, 0.5, 0.25],
    [f32::INFINITY, 1.0, 0.0],
    [0.5, 0.5, 0.5],
    [f32::NAN, 0.25, 2.0],
    [4.0, 4.0, 4.0],
    [-1.0, -0.5, 0.75],
    [f32::NEG_INFINITY, 16.0, 0.1],
    [65504.0, 65504.0, 65504.0],
    [0.02, 0.08, 0.3],
    [100.0, 10.0, 1.0],
    [0.75, 0.76, 0.77],
    [8.0, 0.0, 0.0],
    [0.0, 0.0, 1000.0],
];

fn run(operator: u32, exposure_ev: f32) -> Vec<u8> {
    let text = format!(
        r#"Graph(name: "t", output: "ldr", resources: {{
        "hdr": Texture(format: Rgba16Float, size: Output, origin: Imported),
        "ldr": Texture(format: Rgba8UnormSrgb, size: Output),
    }}, passes: [
        Pass(name: "tonemap", kind: "fullscreen", shader: "tonemap.wgsl", entry: "fs_main",
            reads: {{"hdr": Sampled}}, writes: {{"ldr": Color(DontCare)}},
            params: {{"operator": U32({operator}), "exposure_ev": {exposure_ev:?}}}),
    ])"#
    );
    let gpu = gpu();
    let mut exec = executor_reading(&gpu, &text, None, (INPUTS.len() as u32, 1), &["ldr"]);
    let mut texels = Vec::new();
    for rgb in INPUTS {
        for c in [rgb[0], rgb[1], rgb[2], 1.0] {
            texels.extend_from_slice(&f32_to_f16(c).to_le_bytes());
        }
    }
    gpu.queue.write_texture(
        exec.texture("hdr").unwrap().as_image_copy(),
        &texels,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(INPUTS.len() as u32 * 8),
            rows_per_image: Some(1),
        },
        wgpu::Extent3d {
            width: INPUTS.len() as u32,
            height: 1,
            depth_or_array_layers: 1,
        },
    );
    exec.render_without_scene(&gpu).unwrap();
    read_texture(&gpu, exec.texture("ldr").unwrap())
        .unwrap()
        .bytes
}

#[test]
fn every_operator_matches_its_f64_curve_within_one_step() {
    for (operator, op) in [
        (0, Operator::Aces),
        (1, Operator::Agx),
        (2, Operator::PbrNeutral),
    ] {
        for exposure_ev in [0.0f32, -3.0, 4.0] {
            let out = run(operator, exposure_ev);
            let scale = 2f64.powf(f64::from(exposure_ev));
            let mut worst = 0i32;
            for (i, rgb) in INPUTS.iter().enumerate() {
                let exposed = rgb.map(|c| f64::from(c) * scale);
                let want = tonemap(op, sanitize_hdr(exposed));
                for c in 0..3 {
                    let expected = (srgb_encode(want[c]) * 255.0).round() as i32;
                    let got = i32::from(out[i * 4 + c]);
                    let d = (got - expected).abs();
                    worst = worst.max(d);
                    assert!(
                        d <= 1,
                        "{op:?} at {exposure_ev} EV, input {rgb:?} channel {c}: GPU {got}, reference {expected}"
                    );
                }
                assert_eq!(out[i * 4 + 3], 255);
            }
            println!("{op:?} at {exposure_ev:+} EV: worst difference {worst} steps of 255");
        }
    }
}

/// Bloom texels for `BLOOM_SCENE`: the inputs that break a mix, between ordinary ones.
const BLOOM: &[[f32; 3]] = &[
    [0.5, 0.5, 0.5],
    [f32::NAN, f32::NAN, f32::NAN],
    [2.0, 1.0, 0.5],
    [f32::INFINITY, 1.0, 1.0],
    [0.25, 0.25, 0.25],
    [f32::NEG_INFINITY, 0.0, 4.0],
    [1.0, 1.0, 1.0],
    [0.0, f32::NAN, 1.0],
];

/// The scene color under each bloom texel: ordinary and bright.
const BLOOM_SCENE: &[[f32; 3]] = &[
    [0.18, 0.18, 0.18],
    [1.0, 0.5, 0.25],
    [0.5, 0.5, 0.5],
    [4.0, 4.0, 4.0],
    [0.02, 0.08, 0.3],
    [2.0, 2.0, 2.0],
    [0.75, 0.76, 0.77],
    [8.0, 1.0, 0.5],
];

fn halves(rows: &[[f32; 3]]) -> Vec<u8> {
    let mut texels = Vec::new();
    for rgb in rows {
        for c in [rgb[0], rgb[1], rgb[2], 1.0] {
            texels.extend_from_slice(&f32_to_f16(c).to_le_bytes());
        }
    }
    texels
}

/// The tonemap (AgX, 0 EV) of `BLOOM_SCENE` with `BLOOM` mixed in at `strength`.
fn run_with_bloom(strength: f32) -> Vec<u8> {
    let text = format!(
        r#"Graph(name: "t", output: "ldr", resources: {{
        "hdr": Texture(format: Rgba16Float, size: Output, origin: Imported),
        "glow": Texture(format: Rgba16Float, size: Output, origin: Imported),
        "ldr": Texture(format: Rgba8UnormSrgb, size: Output),
    }}, passes: [
        Pass(name: "tonemap", kind: "fullscreen", shader: "tonemap.wgsl", entry: "fs_main",
            reads: {{"hdr": Sampled, "glow": Sampled}}, writes: {{"ldr": Color(DontCare)}},
            params: {{"operator": U32(1), "exposure_ev": 0.0, "bloom_strength": {strength:?}}}),
    ])"#
    );
    let width = BLOOM.len() as u32;
    let gpu = gpu();
    let mut exec = executor_reading(&gpu, &text, None, (width, 1), &["ldr"]);
    for (name, rows) in [("hdr", BLOOM_SCENE), ("glow", BLOOM)] {
        gpu.queue.write_texture(
            exec.texture(name).unwrap().as_image_copy(),
            &halves(rows),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(width * 8),
                rows_per_image: Some(1),
            },
            wgpu::Extent3d {
                width,
                height: 1,
                depth_or_array_layers: 1,
            },
        );
    }
    exec.render_without_scene(&gpu).unwrap();
    read_texture(&gpu, exec.texture("ldr").unwrap())
        .unwrap()
        .bytes
}

fn mixed(hdr: [f32; 3], glow: [f64; 3], strength: f64) -> [f64; 3] {
    std::array::from_fn(|c| f64::from(hdr[c]) * (1.0 - strength) + glow[c] * strength)
}

fn encoded(rgb: [f64; 3]) -> [i32; 3] {
    tonemap(Operator::Agx, sanitize_hdr(rgb)).map(|c| (srgb_encode(c) * 255.0).round() as i32)
}

/// A NaN or inf in the bloom is sanitized as the scene color is, before the mix: the pixel
/// keeps its scene color's share. Sanitizing only after the mix (the known-bad order
/// below) turns a NaN bloom texel into a black pixel.
#[test]
fn a_non_finite_bloom_texel_is_sanitized_before_the_mix() {
    let strength = 0.25;
    let out = run_with_bloom(strength as f32);
    for (i, (hdr, glow)) in BLOOM_SCENE.iter().zip(BLOOM).enumerate() {
        let glow = glow.map(f64::from);
        let want = encoded(mixed(*hdr, sanitize_hdr(glow), strength));
        let after_the_mix = encoded(mixed(*hdr, glow, strength));
        for c in 0..3 {
            let got = i32::from(out[i * 4 + c]);
            assert!(
                (got - want[c]).abs() <= 1,
                "texel {i} (bloom {glow:?}) channel {c}: GPU {got}, reference {}",
                want[c]
            );
        }
        if glow.iter().any(|c| c.is_nan()) {
            // The known-bad order (black where every channel is NaN) is told apart.
            if glow.iter().all(|c| c.is_nan()) {
                assert_eq!(after_the_mix, [0; 3], "texel {i}");
            }
            let apart = (0..3).map(|c| (want[c] - after_the_mix[c]).abs()).max();
            assert!(
                apart > Some(1),
                "texel {i}: the known-bad order is not told apart"
            );
        }
    }
}
