//! Importing the largest shared models: time (criterion medians, the image decoding on one
//! thread and on every core, in one run) and peak heap memory (a counting allocator around
//! one import), set against the files' size on disk.
//!
//! `cargo bench -p kiln-scene --bench import`

use criterion::{Criterion, criterion_group, criterion_main};
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting the bytes held now and the most held since `reset`.
struct Counting;

static HELD: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the layout is passed on unchanged to the system allocator.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = HELD.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) };
        HELD.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn model(relative: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/assets/gltf")
        .join(relative)
}

/// The bytes of the model's folder: the file, its buffers and its images.
fn size_on_disk(model: &Path) -> u64 {
    std::fs::read_dir(model.parent().unwrap())
        .unwrap()
        .filter_map(|e| e.ok()?.metadata().ok())
        .filter(|m| m.is_file())
        .map(|m| m.len())
        .sum()
}

fn import(c: &mut Criterion) {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut group = c.benchmark_group("import");
    group.sample_size(10);
    for (name, file) in [
        ("water_bottle", "WaterBottle/glTF/WaterBottle.gltf"),
        ("flight_helmet", "FlightHelmet/glTF/FlightHelmet.gltf"),
    ] {
        let path = model(file);
        for threads in [1, cores] {
            let before = HELD.load(Ordering::Relaxed);
            PEAK.store(before, Ordering::Relaxed);
            let scene = kiln_scene::gltf_import::load_gltf_with_threads(&path, threads).unwrap();
            let peak = PEAK.load(Ordering::Relaxed) - before;
            let texels: usize = scene.textures.iter().map(|t| t.rgba8.len()).sum();
            eprintln!(
                "{name}, {threads} thread(s): peak heap {:.1} MiB during import, {:.1} MiB of decoded textures kept, {:.1} MiB on disk",
                peak as f64 / 1048576.0,
                texels as f64 / 1048576.0,
                size_on_disk(&path) as f64 / 1048576.0
            );
            drop(scene);
            group.bench_function(format!("{name}_{threads}_threads"), |b| {
                b.iter(|| kiln_scene::gltf_import::load_gltf_with_threads(&path, threads).unwrap())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, import);
criterion_main!(benches);
