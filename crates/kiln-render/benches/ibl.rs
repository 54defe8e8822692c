//! The cost of preparing image-based lighting when a scene with an environment map is
//! uploaded: `cargo bench -p kiln-render --bench ibl`. The specular chain is measured on
//! the CPU (the reference, `ibl::specular_chain`) and on the GPU (what uploads use,
//! `ibl_gpu`), up to the GPU finishing. `prepared again` is what a second scene with the
//! same map pays: the cache's lookup, a hash of the map's texels.

use criterion::{Criterion, criterion_group, criterion_main};
use kiln_render::scene_gpu::ibl::{irradiance_map, mip_chain, specular_chain};
use kiln_render::scene_gpu::ibl_cache;
use std::hint::black_box;
use std::path::Path;

fn benches(c: &mut Criterion) {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/helmets.scene.ron");
    let scene = kiln_scene::load(&scene).expect("the helmets scene");
    let Some(kiln_scene::environment::Environment::Map(map)) = &scene.environment else {
        panic!("the helmets scene has an environment map");
    };
    let label = format!("{}x{}", map.width, map.height);
    let mut group = c.benchmark_group("ibl");
    group.sample_size(10);
    group.bench_function(format!("box mips {label}"), |b| {
        b.iter(|| black_box(mip_chain(map)))
    });
    // The two below start from the box mips, which the scene upload computes once for both.
    let boxes = mip_chain(map);
    group.bench_function(format!("irradiance map {label}"), |b| {
        b.iter(|| black_box(irradiance_map(&boxes)))
    });
    group.bench_function(format!("specular chain {label}"), |b| {
        b.iter(|| black_box(specular_chain(&boxes, &map.prefilter_samples)))
    });
    let gpu = kiln_render::Gpu::headless().expect("a GPU adapter");
    let module = gpu
        .modules
        .scene(&gpu.device, "scene/prefilter.wgsl")
        .expect("the prefilter shader");
    group.bench_function(
        format!("specular chain on {} {label}", gpu.info.name),
        |b| {
            b.iter(|| {
                let chain = kiln_render::scene_gpu::ibl_gpu::specular_chain(
                    (&gpu.device, &gpu.queue),
                    &module,
                    &boxes,
                    &map.prefilter_samples,
                )
                .texture;
                // Until the GPU has finished: the chain is usable then.
                let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
                black_box(chain)
            })
        },
    );
    let before = gpu.environments.preparations();
    black_box(ibl_cache::prepare(&gpu, map).unwrap());
    group.bench_function(format!("prepared again {label}"), |b| {
        b.iter(|| black_box(ibl_cache::prepare(&gpu, map).unwrap()))
    });
    assert_eq!(
        gpu.environments.preparations(),
        before + 1,
        "later scenes with the map hit the cache"
    );
    group.finish();
}

criterion_group!(ibl_benches, benches);
criterion_main!(ibl_benches);
