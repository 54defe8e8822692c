//! The specular chain prefiltered on the GPU against the CPU's (`ibl::specular_chain`),
//! level by level, on a map with a small bright patch, where a wrong lobe or a wrong mip
//! choice shows most.

use kiln_render::Gpu;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::ibl::{equirect_direction, mip_chain, specular_chain};
use kiln_render::scene_gpu::ibl_gpu;
use kiln_scene::environment::{DEFAULT_PREFILTER_SAMPLES, EnvironmentMap};

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

/// A sky brighter toward the zenith, a warm ground, and a patch a hundred times the sky.
fn patch_map(width: u32, height: u32) -> EnvironmentMap {
    let mut rgb = Vec::new();
    for y in 0..height {
        for x in 0..width {
            let d = equirect_direction(
                (x as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
                0.0,
            );
            let patch = d.dot(glam::Vec3::new(0.6, 0.5, -0.6).normalize()) > 0.995;
            rgb.push(if patch {
                [60.0, 50.0, 40.0]
            } else if d.y > 0.0 {
                [0.2 + 0.4 * d.y, 0.3 + 0.4 * d.y, 0.6 + 0.3 * d.y]
            } else {
                [0.25, 0.2, 0.15]
            });
        }
    }
    EnvironmentMap {
        path: "patch.hdr".into(),
        width,
        height,
        rgb,
        intensity: 1.0,
        rotation: 0.0,
        prefilter_samples: DEFAULT_PREFILTER_SAMPLES,
    }
}

/// Mean and largest error of a GPU level against the CPU's, relative to each texel's
/// brightest channel.
fn level_error(gpu: &Gpu, chain: &wgpu::Texture, k: u32, want: &[[f32; 3]]) -> (f64, f64) {
    let (w, h) = ((chain.width() >> k).max(1), (chain.height() >> k).max(1));
    let copy = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("level"),
        size: wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::COPY_DST | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_texture(
        wgpu::TexelCopyTextureInfo {
            texture: chain,
            mip_level: k,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        copy.as_image_copy(),
        copy.size(),
    );
    gpu.queue.submit([encoder.finish()]);
    let got = read_texture(gpu, &copy).unwrap().to_rgba_f32().unwrap();
    let (mut sum, mut worst) = (0.0f64, 0.0f64);
    for (i, t) in want.iter().enumerate() {
        let scale = f64::from(t[0].max(t[1]).max(t[2])).max(1e-3);
        let e = (0..3)
            .map(|c| (f64::from(got[i * 4 + c]) - f64::from(t[c])).abs() / scale)
            .fold(0.0, f64::max);
        sum += e;
        worst = worst.max(e);
    }
    (sum / want.len() as f64, worst)
}

fn compare(width: u32, height: u32, samples: &[u32; 5]) {
    let gpu = gpu();
    let map = patch_map(width, height);
    let boxes = mip_chain(&map);
    let cpu = specular_chain(&boxes, samples);
    let module = gpu
        .modules
        .scene(&gpu.device, "scene/prefilter.wgsl")
        .unwrap_or_else(|e| panic!("{e}"));
    let prefiltered = ibl_gpu::specular_chain((&gpu.device, &gpu.queue), &module, &boxes, samples);
    let (chain, levels) = (&prefiltered.texture, prefiltered.levels);
    assert_eq!(levels as usize, cpu.len());
    assert_eq!(
        (chain.width(), chain.height()),
        (cpu[0].width, cpu[0].height)
    );
    for (k, level) in cpu.iter().enumerate() {
        let (mean, worst) = level_error(&gpu, chain, k as u32, &level.rgb);
        println!(
            "{width}x{height} {samples:?} level {k}: mean {:.4}%, worst {:.3}%",
            mean * 100.0,
            worst * 100.0
        );
        // Half-float box mips against f32 ones, and the filtering hardware's 8-bit
        // interpolation weights: a fraction of a percent on average.
        assert!(mean < 5e-3, "level {k}: mean error {mean}");
        assert!(worst < 0.08, "level {k}: worst error {worst}");
    }
}

#[test]
fn the_gpu_prefilter_matches_the_cpu_chain() {
    compare(512, 256, &DEFAULT_PREFILTER_SAMPLES);
}

#[test]
fn the_gpu_prefilter_takes_the_scenes_sample_counts() {
    // Few samples and many, unequal per level: the GPU reads each level's count as the CPU
    // does.
    compare(512, 256, &[1, 4, 2, 64, 8]);
}

#[test]
fn the_comparison_catches_a_wrong_sample_count() {
    // A known-bad pairing: the GPU chain at one sample on level 1 against the CPU's at the
    // default sixteen misses the bounds `compare` holds each level to.
    let gpu = gpu();
    let boxes = mip_chain(&patch_map(512, 256));
    let cpu = specular_chain(&boxes, &DEFAULT_PREFILTER_SAMPLES);
    let module = gpu
        .modules
        .scene(&gpu.device, "scene/prefilter.wgsl")
        .unwrap();
    let mut few = DEFAULT_PREFILTER_SAMPLES;
    few[0] = 1;
    let chain = ibl_gpu::specular_chain((&gpu.device, &gpu.queue), &module, &boxes, &few).texture;
    let (mean, worst) = level_error(&gpu, &chain, 1, &cpu[1].rgb);
    println!("level 1 at 1 sample against 16: mean {mean:.4}, worst {worst:.3}");
    assert!(mean >= 5e-3 || worst >= 0.08, "mean {mean}, worst {worst}");
}

#[test]
fn a_small_map_is_enlarged_on_the_gpu_as_on_the_cpu() {
    compare(64, 32, &DEFAULT_PREFILTER_SAMPLES);
}

#[test]
fn the_comparison_catches_a_wrong_roughness() {
    // A known-bad chain: the CPU chain's levels shifted by one roughness step differ from
    // the GPU chain by far more than the bounds above.
    let gpu = gpu();
    let boxes = mip_chain(&patch_map(512, 256));
    let cpu = specular_chain(&boxes, &DEFAULT_PREFILTER_SAMPLES);
    let module = gpu
        .modules
        .scene(&gpu.device, "scene/prefilter.wgsl")
        .unwrap();
    let chain = ibl_gpu::specular_chain(
        (&gpu.device, &gpu.queue),
        &module,
        &boxes,
        &DEFAULT_PREFILTER_SAMPLES,
    )
    .texture;
    // Level 2 of the GPU chain against a CPU level 2 computed at level 3's roughness is not
    // available directly; compare level 1 of the GPU chain with the CPU's level 1 made blurry
    // by taking each texel from the coarser level.
    let (w, h) = (cpu[1].width as usize, cpu[1].height as usize);
    let coarse = &cpu[2];
    let blurred: Vec<[f32; 3]> = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            coarse.rgb[(y / 2).min(coarse.height as usize - 1) * coarse.width as usize
                + (x / 2).min(coarse.width as usize - 1)]
        })
        .collect();
    let (mean, worst) = level_error(&gpu, &chain, 1, &blurred);
    assert!(mean >= 5e-3 || worst >= 0.08, "mean {mean}, worst {worst}");
}
