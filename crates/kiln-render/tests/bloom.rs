//! forward_plus's bloom chain (`shaders/bloom.wgsl`) on the GPU, every level read back and
//! measured against the f64 chain of `kiln_reference::bloom`: a DC gain of 1, responses that
//! are their own mirror images and centred on their input at odd and even sizes, an
//! impulse's light independent of its position, isotropy, non-finite texels that reach no
//! other texel, and per-level agreement within the Rgba16Float rounding of the levels.
//!
//! The passes are forward_plus's own lines, reading an imported Rgba16Float `hdr` in place of
//! `hdr_final`, followed by its tonemap.

mod support;

use kiln_reference::bloom::measure::{
    ANISOTROPY_BOUND, CENTROID_BOUND_TEXELS, DC_GAIN_BOUND, LIGHT_BOUND, anisotropy, block,
    centroid_error, dc_gain_error, light, relative_difference,
};
use kiln_reference::bloom::{BloomChain, DownFilter, Image, Levels, level_size};
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::textures::f32_to_f16;
use kiln_render::{Executor, Gpu};

const LEVELS: usize = 5;

/// forward_plus's bloom resources and passes, reading `hdr`, and its tonemap.
fn chain_graph() -> String {
    let shipped = support::shipped_graph("forward_plus.graph.ron");
    let lines: Vec<&str> = shipped.lines().collect();
    let mut resources = String::new();
    let mut passes = String::new();
    for (i, line) in lines.iter().enumerate() {
        let line = line.trim();
        if line.starts_with("\"bloom_") && line.contains("Texture(") {
            resources.push_str(line);
            resources.push('\n');
        }
        if line.starts_with("Pass(name: \"bloom_") {
            // Each bloom pass is two lines: its name and shader, then its accesses.
            passes.push_str(line);
            passes.push_str(lines[i + 1].trim());
            passes.push('\n');
        }
    }
    assert_eq!(resources.lines().count(), 2 * LEVELS - 1, "{resources}");
    assert_eq!(passes.lines().count(), 2 * LEVELS - 1, "{passes}");
    // The reference chain is forward_plus's: check the parameters it assumes.
    let reference = BloomChain::forward_plus();
    assert_eq!(reference.levels, LEVELS);
    assert!(passes.contains("\"karis\": true"));
    assert_eq!(passes.matches("\"radius\": 0.85").count(), LEVELS - 1);
    assert_eq!(reference.radius, 0.85);
    format!(
        r#"Graph(name: "bloom", output: "ldr", resources: {{
        "hdr": Texture(format: Rgba16Float, size: Output, origin: Imported),
        "ldr": Texture(format: Rgba8UnormSrgb, size: Output),
        {resources}
    }}, passes: [
        {passes}
        Pass(name: "tonemap", kind: "fullscreen", shader: "tonemap.wgsl", entry: "fs_main",
            reads: {{"hdr": Sampled, "bloom_up_1": Optional(Sampled)}}, writes: {{"ldr": Color(DontCare)}},
            params: {{"operator": U32(1), "exposure_ev": 0.0, "bloom_strength": 0.04}}),
    ])"#,
        passes = passes.replace("\"hdr_final\"", "\"hdr\"")
    )
}

fn level_names() -> Vec<String> {
    let down = (1..=LEVELS).map(|k| format!("bloom_{k}"));
    let up = (1..LEVELS).map(|k| format!("bloom_up_{k}"));
    down.chain(up).collect()
}

/// The chain on the GPU at one size, every level kept for reading.
struct GpuChain {
    gpu: Gpu,
    exec: Executor,
    width: usize,
    height: usize,
}

impl GpuChain {
    fn new(width: usize, height: usize) -> GpuChain {
        let gpu = support::gpu();
        let mut keep = level_names();
        keep.push("ldr".into());
        let keep: Vec<&str> = keep.iter().map(String::as_str).collect();
        let size = (width as u32, height as u32);
        let exec = support::executor_reading(&gpu, &chain_graph(), None, size, &keep);
        GpuChain {
            gpu,
            exec,
            width,
            height,
        }
    }

    /// Render `input` (each channel rounded to a half float, as the reference is given it)
    /// and read every level back; also the tonemapped frame.
    fn run(&mut self, input: &Image) -> (Levels, Vec<u8>) {
        assert_eq!((input.width, input.height), (self.width, self.height));
        let mut texels = Vec::new();
        for rgb in &input.texels {
            for c in [rgb[0], rgb[1], rgb[2], 1.0] {
                texels.extend_from_slice(&f32_to_f16(c as f32).to_le_bytes());
            }
        }
        self.gpu.queue.write_texture(
            self.exec.texture("hdr").unwrap().as_image_copy(),
            &texels,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(self.width as u32 * 8),
                rows_per_image: Some(self.height as u32),
            },
            wgpu::Extent3d {
                width: self.width as u32,
                height: self.height as u32,
                depth_or_array_layers: 1,
            },
        );
        self.exec.render_without_scene(&self.gpu).unwrap();
        let read = |name: &str| {
            let texels = read_texture(&self.gpu, self.exec.texture(name).unwrap()).unwrap();
            let floats = texels.to_rgba_f32().unwrap();
            Image {
                width: texels.width as usize,
                height: texels.height as usize,
                texels: floats
                    .chunks_exact(4)
                    .map(|p| [p[0], p[1], p[2]].map(f64::from))
                    .collect(),
            }
        };
        let down = (1..=LEVELS).map(|k| read(&format!("bloom_{k}"))).collect();
        let up = (1..LEVELS)
            .map(|k| read(&format!("bloom_up_{k}")))
            .collect();
        let ldr = read_texture(&self.gpu, self.exec.texture("ldr").unwrap())
            .unwrap()
            .bytes;
        (Levels { down, up }, ldr)
    }
}

/// `image` as the GPU is given it: each channel rounded to a half float.
fn as_halves(image: &Image) -> Image {
    let mut out = image.clone();
    for t in &mut out.texels {
        *t = t.map(|c| f64::from(f16_to_f32(f32_to_f16(c as f32))));
    }
    out
}

fn every_level(levels: &Levels) -> impl Iterator<Item = &Image> {
    levels.down.iter().chain(&levels.up)
}

/// A frame with structure everywhere: a gradient, a bright texel and a very bright one.
fn frame(width: usize, height: usize) -> Image {
    let mut image = Image::constant(width, height, [0.0; 3]);
    for y in 0..height {
        for x in 0..width {
            let g = 0.05 + (x + 2 * y) as f64 / (width + 2 * height) as f64;
            image.set(x, y, [g, 0.5 * g, 2.0 * g]);
        }
    }
    image.set(width / 4, height / 3, [40.0, 30.0, 20.0]);
    image.set(width / 2 + 1, height / 2, [500.0, 500.0, 500.0]);
    image
}

#[test]
fn level_sizes_are_the_references() {
    let mut chain = GpuChain::new(97, 75);
    let (levels, _) = chain.run(&Image::constant(97, 75, [1.0; 3]));
    for (k, level) in levels.down.iter().enumerate() {
        assert_eq!(
            (level.width, level.height),
            (level_size(97, k + 1), level_size(75, k + 1))
        );
    }
    let reference = BloomChain::forward_plus().run(&Image::constant(97, 75, [1.0; 3]));
    for (gpu, reference) in every_level(&levels).zip(every_level(&reference)) {
        assert_eq!((gpu.width, gpu.height), (reference.width, reference.height));
    }
}

#[test]
fn a_constant_image_keeps_its_value_at_every_level() {
    for (w, h) in [(160, 90), (97, 75)] {
        let mut chain = GpuChain::new(w, h);
        // 0.7 is not a half float: the input rounds to 0.69970703125, and that is the value.
        let input = as_halves(&Image::constant(w, h, [0.7; 3]));
        let value = input.texels[0][0];
        let (levels, _) = chain.run(&input);
        for (name, level) in level_names().iter().zip(every_level(&levels)) {
            let error = dc_gain_error(level, value);
            println!("{w}x{h} {name}: DC gain off by {error:.2e}");
            assert!(error <= DC_GAIN_BOUND, "{w}x{h} {name}: {error:e}");
        }
    }
}

/// The largest difference, over the levels, between the response to an impulse at (x, y)
/// and the mirror image of the response to the mirrored impulse; relative to each level's
/// peak. `mirrored_chain` gives the second response.
fn mirror_difference(a: &Levels, b: &Levels) -> f64 {
    every_level(a)
        .zip(every_level(b))
        .map(|(p, q)| relative_difference(p, &q.mirrored(true).mirrored(false)))
        .fold(0.0, f64::max)
}

fn impulse_pair(w: usize, h: usize, x: usize, y: usize) -> (Image, Image) {
    (
        Image::impulse(w, h, x, y, [1.0; 3]),
        Image::impulse(w, h, w - 1 - x, h - 1 - y, [1.0; 3]),
    )
}

/// Rounding of the levels alone: a half float holds 11 significant bits, and the 13 taps or
/// the tent meet texels at mirrored phases in a different order.
const MIRROR_BOUND: f64 = 2e-3;

#[test]
fn an_impulse_response_is_the_mirror_image_of_the_mirrored_impulse() {
    // Odd sizes (the centre texel is its own mirror), even ones (the texel beside the
    // centre), and an impulse off the centre.
    for (w, h) in [(161, 121), (160, 120), (97, 75)] {
        let mut chain = GpuChain::new(w, h);
        for (x, y) in [(w / 2, h / 2), (w / 3, h / 4)] {
            let (a, b) = impulse_pair(w, h, x, y);
            let d = mirror_difference(&chain.run(&a).0, &chain.run(&b).0);
            println!("{w}x{h}, impulse at ({x}, {y}): mirror difference {d:.2e} of the peak");
            assert!(d <= MIRROR_BOUND, "{w}x{h} at ({x}, {y}): {d:e}");
        }
    }
}

#[test]
fn a_box_moved_a_fiftieth_of_a_texel_fails_the_mirror_bound() {
    // A chain with one of its five boxes moved by 0.02 texels, measured as the GPU's is.
    let (w, h) = (97, 75);
    let mut down = DownFilter::jimenez();
    down.groups[1].centre[0] += 0.02;
    let moved = BloomChain {
        down,
        ..BloomChain::forward_plus()
    };
    for (x, y) in [(w / 2, h / 2), (w / 3, h / 4)] {
        let (a, b) = impulse_pair(w, h, x, y);
        let d = mirror_difference(&moved.run(&a), &moved.run(&b));
        println!("one box moved 0.02 texel, impulse at ({x}, {y}): mirror difference {d:.2e}");
        assert!(d > MIRROR_BOUND, "{d:e}");
    }
}

#[test]
fn responses_are_centred_at_odd_and_even_sizes() {
    for (w, h) in [(320, 240), (321, 241), (321, 240), (333, 187)] {
        let mut chain = GpuChain::new(w, h);
        let (input, centre) = block(w, h, w / 2 - 50, h / 2 - 40, 32, [1.0; 3]);
        let (levels, _) = chain.run(&input);
        let block_error = every_level(&levels)
            .map(|l| centroid_error(l, centre))
            .fold(0.0, f64::max);
        let mut impulse_error = 0.0f64;
        for i in 0..8 {
            let (x, y) = (w / 2 - 4 + i, h / 2 - 4 + (i * 3) % 8);
            let (levels, _) = chain.run(&Image::impulse(w, h, x, y, [1.0; 3]));
            let uv = [(x as f64 + 0.5) / w as f64, (y as f64 + 0.5) / h as f64];
            for level in every_level(&levels) {
                impulse_error = impulse_error.max(centroid_error(level, uv));
            }
        }
        println!(
            "{w}x{h}: block centroid within {block_error:.4} level texels, impulses {impulse_error:.4}"
        );
        assert!(
            block_error <= CENTROID_BOUND_TEXELS,
            "{w}x{h}: {block_error}"
        );
        assert!(
            impulse_error <= CENTROID_BOUND_TEXELS,
            "{w}x{h}: {impulse_error}"
        );
    }
}

/// How far the light an impulse passes to each level (see `light`) moves with the impulse's
/// position: (largest - smallest) / largest, over the positions.
fn light_spread(lights: &[f64]) -> f64 {
    let max = lights.iter().cloned().fold(f64::MIN, f64::max);
    let min = lights.iter().cloned().fold(f64::MAX, f64::min);
    (max - min) / max
}

#[test]
fn an_impulse_passes_the_same_light_wherever_it_is() {
    // Sizes with odd levels, large enough for the coarsest level to stay off the edges. An
    // impulse of 1: dimmer ones leave the coarse levels' tails in subnormal halves, where
    // rounding toward zero loses a visible share. The Karis average dims it by a few
    // percent, about alike at every position.
    let reference = BloomChain::forward_plus();
    for (w, h) in [(640, 360), (641, 361), (333, 187)] {
        let mut chain = GpuChain::new(w, h);
        let mut lights = vec![Vec::new(); 2 * LEVELS - 1];
        let mut worst_against_reference = 0.0f64;
        for i in 0..8 {
            let (x, y) = (w / 2 - 8 + 2 * i, h / 2 - 8 + (i * 7) % 16);
            let input = Image::impulse(w, h, x, y, [1.0; 3]);
            let (levels, _) = chain.run(&input);
            let want = reference.run(&input);
            for (k, (g, r)) in every_level(&levels).zip(every_level(&want)).enumerate() {
                lights[k].push(light(g, w, h));
                let d = (light(g, w, h) / light(r, w, h) - 1.0).abs();
                worst_against_reference = worst_against_reference.max(d);
            }
        }
        let spread = lights.iter().map(|l| light_spread(l)).fold(0.0, f64::max);
        println!(
            "{w}x{h}: an impulse's light moves by {spread:.4} with its position, \
             and is within {worst_against_reference:.4} of the reference's"
        );
        assert!(spread <= LIGHT_BOUND, "{w}x{h}: {spread}");
    }
}

#[test]
fn the_response_is_round_within_the_stated_bound() {
    let n = 321;
    let mut chain = GpuChain::new(n, n);
    // Where the Karis average is nearly linear, the bound; a firefly of 100, which the Karis
    // average keeps to a nearly single-texel first level, only as the reference has it.
    // (Dimmer impulses put the faint contours measured in subnormal halves.)
    for (amplitude, bounded) in [(1.0, true), (100.0, false)] {
        let input = Image::impulse(n, n, n / 2, n / 2, [amplitude; 3]);
        let (levels, _) = chain.run(&input);
        let result = &levels.up[0];
        let gpu = anisotropy(result, result.width / 2, result.height / 2);
        let reference = BloomChain::forward_plus().run(&input);
        let r = reference.result();
        let want = anisotropy(r, r.width / 2, r.height / 2);
        println!("amplitude {amplitude}: anisotropy {gpu:.4} (reference {want:.4})");
        if bounded {
            assert!(gpu <= ANISOTROPY_BOUND, "{gpu}");
        }
        assert!((gpu - want).abs() <= 0.01, "{gpu} against {want}");
    }
}

const NON_FINITE: [[f64; 3]; 4] = [
    [f64::NAN, f64::NAN, f64::NAN],
    [f64::INFINITY, f64::INFINITY, f64::INFINITY],
    [f64::NEG_INFINITY, 1.0, 1.0],
    [1.0, f64::NAN, 1.0],
];

#[test]
fn a_non_finite_texel_reaches_no_other_texel() {
    for (w, h) in [(97, 75), (64, 36)] {
        let mut chain = GpuChain::new(w, h);
        let (x, y) = (w / 2, h / 2);
        let mut black = frame(w, h);
        black.set(x, y, [0.0; 3]);
        let (want, want_ldr) = chain.run(&black);
        for bad in NON_FINITE {
            let mut input = frame(w, h);
            input.set(x, y, bad);
            let (got, ldr) = chain.run(&input);
            for (name, (g, b)) in level_names()
                .iter()
                .zip(every_level(&got).zip(every_level(&want)))
            {
                assert!(g.texels.iter().flatten().all(|c| c.is_finite()), "{name}");
                // The texel is black by the time anything filters it: the same arithmetic.
                assert_eq!(g, b, "{w}x{h} {name} with {bad:?}");
            }
            // The tonemapped frame differs at that pixel alone (where the tonemap itself
            // sanitizes the scene color).
            for (i, (p, q)) in ldr
                .chunks_exact(4)
                .zip(want_ldr.chunks_exact(4))
                .enumerate()
            {
                if i != y * w + x {
                    assert_eq!(p, q, "{w}x{h} with {bad:?}: pixel {i}");
                }
            }
        }
    }
}

/// Per level, the largest and mean difference from the reference, over the level's peak,
/// and the largest difference over the pointwise bound.
struct Agreement {
    max: f64,
    mean: f64,
    p95: f64,
    bias: f64,
    worst_over_bound: f64,
}

/// A half float's rounding: Vulkan lets the conversion of a float to a half round toward
/// zero, not only to nearest (lavapipe's levels come out below the reference on average, the
/// `bias` printed), so one ulp: at most 2^-10 of the value, and 2^-24 absolute below the
/// smallest normal half (6.1e-5), where the spacing is 2^-24.
const HALF_RELATIVE: f64 = 1.0 / 1024.0;
const HALF_ABSOLUTE: f64 = 1.0 / 16_777_216.0;

/// Levels hold non-negative values and every filter weight is positive, so a relative
/// rounding error e of a level's inputs stays at most e, pointwise, in its output. A texel
/// of down level k has been rounded k times on its way from the exact input, up level k
/// 2 * LEVELS - k times: its bound is that many half-float roundings of the reference value
/// (plus one for the f32 arithmetic and the sampler's bilinear weights in the upsample). The
/// worst texel of the inputs below measures 0.58 of this bound.
fn roundings(level: usize) -> f64 {
    if level < LEVELS {
        (level + 1) as f64
    } else {
        let up = level - LEVELS + 1;
        (2 * LEVELS - up) as f64
    }
}

fn agreement(gpu: &Levels, reference: &Levels) -> Vec<Agreement> {
    every_level(gpu)
        .zip(every_level(reference))
        .enumerate()
        .map(|(k, (g, r))| {
            let peak = r.max_channel();
            let n = roundings(k) + 1.0;
            let (mut max, mut sum, mut signed, mut worst) = (0.0f64, 0.0, 0.0, 0.0f64);
            let mut errors = Vec::with_capacity(3 * g.texels.len());
            for (p, q) in g.texels.iter().zip(&r.texels) {
                for c in 0..3 {
                    signed += p[c] - q[c];
                    let d = (p[c] - q[c]).abs();
                    errors.push(d);
                    max = max.max(d);
                    sum += d;
                    let bound = n * (HALF_RELATIVE * q[c].abs() + HALF_ABSOLUTE);
                    worst = worst.max(d / bound);
                }
            }
            Agreement {
                max: max / peak,
                mean: sum / (3 * g.texels.len()) as f64 / peak,
                p95: percentile(&mut errors, 0.95) / peak,
                bias: signed / (3 * g.texels.len()) as f64 / peak,
                worst_over_bound: worst,
            }
        })
        .collect()
}

fn percentile(values: &mut [f64], q: f64) -> f64 {
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * q).round() as usize]
}

fn hard_inputs(w: usize, h: usize) -> Vec<(&'static str, Image)> {
    let mut fireflies = frame(w, h);
    for i in 0..8 {
        fireflies.set((7 * i + 3) % w, (5 * i + 2) % h, [60000.0, 20.0, 1.0]);
    }
    vec![
        ("frame", frame(w, h)),
        ("impulse", Image::impulse(w, h, w / 2, h / 2, [1.0; 3])),
        ("fireflies", fireflies),
        ("block", block(w, h, 3, 2, 9, [4.0, 2.0, 1.0]).0),
    ]
}

#[test]
fn every_level_matches_the_reference_within_half_float_rounding() {
    let reference = BloomChain::forward_plus();
    for (w, h) in [(160, 90), (97, 75)] {
        let mut chain = GpuChain::new(w, h);
        for (what, input) in hard_inputs(w, h) {
            let input = as_halves(&input);
            let (gpu, _) = chain.run(&input);
            let want = reference.run(&input);
            for (name, a) in level_names().iter().zip(agreement(&gpu, &want)) {
                println!(
                    "{w}x{h} {what} {name}: max {:.2e}, mean {:.2e}, p95 {:.2e}, bias {:+.1e} \
                     of the peak; {:.2} of the bound",
                    a.max, a.mean, a.p95, a.bias, a.worst_over_bound
                );
                assert!(a.worst_over_bound <= 1.0, "{w}x{h} {what} {name}");
            }
        }
    }
}

/// Every box of the downsample moved by (`dx`, `dy`) destination texels.
fn shifted_boxes(dx: f64, dy: f64) -> DownFilter {
    let mut down = DownFilter::jimenez();
    for group in &mut down.groups {
        group.centre = [group.centre[0] + dx, group.centre[1] + dy];
    }
    down
}

#[test]
fn references_built_wrong_fail_the_rounding_bound() {
    let (w, h) = (97, 75);
    let mut chain = GpuChain::new(w, h);
    let input = as_halves(&frame(w, h));
    let (gpu, _) = chain.run(&input);
    let mut heavier_inner = DownFilter::jimenez();
    heavier_inner.groups[0].weight = 0.52;
    let mut wider_tent = BloomChain::forward_plus();
    wider_tent.radius = 0.9;
    let wrong = [
        (
            "inner group 0.52",
            BloomChain {
                down: heavier_inner,
                ..BloomChain::forward_plus()
            },
        ),
        (
            "boxes moved 1/64 texel",
            BloomChain {
                down: shifted_boxes(1.0 / 64.0, 0.0),
                ..BloomChain::forward_plus()
            },
        ),
        ("radius 0.9", wider_tent),
        (
            "no Karis average",
            BloomChain {
                karis: false,
                ..BloomChain::forward_plus()
            },
        ),
    ];
    for (what, reference) in wrong {
        let worst = agreement(&gpu, &reference.run(&input))
            .iter()
            .map(|a| a.worst_over_bound)
            .fold(0.0, f64::max);
        println!("{what}: {worst:.1} times the bound");
        assert!(worst > 1.0, "{what}: {worst}");
    }
}
