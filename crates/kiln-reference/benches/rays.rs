//! The ray caster's speed on the courtyard (`cargo bench -p kiln-reference --bench rays`):
//!
//! - `bvh`: building the hierarchy over the scene's triangles;
//! - `ao 2000 px x 512`: the AO reference at 2,000 pixels of a 320x180 frame that show a
//!   surface, XeGTAO's default radius and falloff, 512 rays each; its throughput counts
//!   the AO rays (the primary rays are 1/512 as many);
//! - `sun 2000 px`: the shadow reference at the same pixels, with a band of 8 tilted rays.
//!
//! All cores are used, as the references use them.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kiln_reference::ao::{AoSettings, traced_with};
use kiln_reference::bvh::Bvh;
use kiln_reference::camera::Pinhole;
use kiln_reference::shadows::{BandSettings, sun_direction, sun_visibility_with};
use kiln_reference::surface::primary_hit;
use std::hint::black_box;
use std::path::Path;

const SIZE: (u32, u32) = (320, 180);
const PIXELS: usize = 2000;

fn courtyard(c: &mut Criterion) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes/courtyard.scene.ron");
    let scene = kiln_scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let bvh = Bvh::of_scene(&scene);
    let camera = Pinhole::of_scene(&scene, SIZE.0, SIZE.1).unwrap();
    // Every k-th pixel that shows a surface, in scan order.
    let surface: Vec<(u32, u32)> = (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .filter(|&p| primary_hit(&bvh, &camera, p, SIZE.0, SIZE.1).is_some())
        .collect();
    let pixels: Vec<(u32, u32)> = surface
        .iter()
        .step_by(surface.len() / PIXELS)
        .take(PIXELS)
        .copied()
        .collect();
    assert_eq!(pixels.len(), PIXELS);

    let mut group = c.benchmark_group("courtyard");
    group.sample_size(10);
    group.bench_function("bvh", |b| b.iter(|| black_box(Bvh::of_scene(&scene))));
    let settings = AoSettings::XEGTAO_DEFAULT;
    group.throughput(Throughput::Elements(
        PIXELS as u64 * u64::from(settings.rays),
    ));
    group.bench_function("ao 2000 px x 512", |b| {
        b.iter(|| {
            black_box(traced_with(
                &bvh, &camera, SIZE.0, SIZE.1, &pixels, &settings,
            ))
        })
    });
    let band = BandSettings {
        cone_half_angle: 0.005,
        samples: 8,
    };
    let to_sun = sun_direction(&scene).unwrap();
    group.throughput(Throughput::Elements(PIXELS as u64 * 9));
    group.bench_function("sun 2000 px", |b| {
        b.iter(|| {
            black_box(sun_visibility_with(
                &bvh, &camera, to_sun, SIZE.0, SIZE.1, &pixels, &band,
            ))
        })
    });
    group.finish();
}

criterion_group!(benches, courtyard);
criterion_main!(benches);
