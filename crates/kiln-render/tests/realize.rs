//! Realization on a real adapter (lavapipe in CI): exact bytes, reuse across frames and
//! partial re-realization on resize.

use kiln_graph::{CompileOptions, Diagnostics, FsLoader, Sources, compile, load_graph};
use kiln_render::Gpu;
use kiln_render::realize::realize;
use std::path::Path;

/// The adapter, or a loud failure: these tests never pass by skipping.
fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

fn plan(name: &str, width: u32, height: u32) -> kiln_graph::Plan {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../graphs")
        .join(name);
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = load_graph(&path, &mut FsLoader, &mut sources, &mut diags).expect("loads");
    compile(
        &desc,
        &CompileOptions {
            width,
            height,
            ..CompileOptions::default()
        },
        &mut diags,
    )
    .expect("compiles")
}

/// The bytes the plan says its transients take, with the arena counted as the spans of
/// the buffer groups the executor makes of it (`buffer_groups`): those cover every byte a
/// buffer uses, without the arena's trailing alignment.
fn planned_transient_bytes(plan: &kiln_graph::Plan) -> u64 {
    let (groups, _) = kiln_render::buffer_groups::group_buffers(plan);
    plan.memory.physical_bytes - plan.buffer_arena_bytes
        + groups.iter().map(|g| g.size).sum::<u64>()
}

#[test]
fn allocated_bytes_equal_the_plans_physical_bytes() {
    let gpu = gpu();
    for name in [
        "minimal.graph.ron",
        "forward_plus.graph.ron",
        "deferred.graph.ron",
    ] {
        let plan = plan(name, 320, 180);
        let r = realize(&gpu.device, &plan, None);
        assert_eq!(
            r.stats.transient_bytes,
            planned_transient_bytes(&plan),
            "{name}"
        );
        assert!(
            r.stats.transient_bytes <= plan.memory.physical_bytes,
            "{name}"
        );
        // No pass binds two different buffers of one wgpu buffer.
        for pass in &plan.passes {
            let mut groups: Vec<(usize, &str)> = Vec::new();
            for a in &pass.accesses {
                let i = plan
                    .resources
                    .iter()
                    .position(|r| r.name == a.resource)
                    .unwrap();
                if let Some(g) = r.arena_buffer_of[i] {
                    let other = groups.iter().find(|(h, n)| *h == g && *n != &*a.resource);
                    assert!(
                        other.is_none(),
                        "{name}: pass `{}` uses `{}` and `{}` in one wgpu buffer",
                        pass.name,
                        a.resource,
                        other.unwrap().1
                    );
                    groups.push((g, &a.resource));
                }
            }
        }
        assert_eq!(r.physical.len(), plan.physical_textures.len());
        assert_eq!(r.stats.textures_kept, 0);
    }
}

#[test]
fn realizing_again_keeps_everything_and_a_resize_keeps_fixed_sizes() {
    let gpu = gpu();
    let small = plan("forward_plus.graph.ron", 320, 180);
    let first = realize(&gpu.device, &small, None);
    let created = first.stats.textures_created;
    let again = realize(&gpu.device, &small, Some(first));
    assert_eq!(again.stats.textures_created, 0);
    assert_eq!(again.stats.textures_kept, created);
    assert_eq!(again.stats.buffers_created, 0);
    let big = plan("forward_plus.graph.ron", 640, 360);
    let old_keys: Vec<_> = again.physical.iter().map(|t| t.key.clone()).collect();
    let resized = realize(&gpu.device, &big, Some(again));
    // What stays is exactly what has the same descriptor before and after: the fixed-size
    // shadow cascades and froxel volumes, and half-size targets that now match old
    // full-size ones.
    let mut pool = old_keys.clone();
    let mut expected_kept = 0;
    for t in &resized.physical {
        if let Some(i) = pool.iter().position(|k| *k == t.key) {
            pool.swap_remove(i);
            expected_kept += 1;
        }
    }
    assert_eq!(
        resized.stats.textures_kept, expected_kept,
        "{:?}",
        resized.stats
    );
    assert!(
        resized.physical.iter().any(
            |t| t.key.format == wgpu::TextureFormat::Depth32Float && t.key.depth_or_layers == 4
        )
    );
    assert!(expected_kept >= 3 && resized.stats.textures_created > 0);
    assert_eq!(
        resized.stats.textures_created + resized.stats.textures_kept,
        big.physical_textures.len() + resized.persistent.len()
    );
    assert_eq!(resized.stats.transient_bytes, planned_transient_bytes(&big));
}

#[test]
fn textures_get_exactly_the_plans_usages() {
    let gpu = gpu();
    let p = plan("minimal.graph.ron", 320, 180);
    let r = realize(&gpu.device, &p, None);
    for (slot, t) in p.physical_textures.iter().zip(&r.physical) {
        let mut expected = wgpu::TextureUsages::empty();
        for n in slot.usages.names() {
            expected |= match n {
                "TEXTURE_BINDING" => wgpu::TextureUsages::TEXTURE_BINDING,
                "RENDER_ATTACHMENT" => wgpu::TextureUsages::RENDER_ATTACHMENT,
                "STORAGE_BINDING" => wgpu::TextureUsages::STORAGE_BINDING,
                other => panic!("unexpected usage {other}"),
            };
        }
        if slot.transient_attachment {
            expected |= wgpu::TextureUsages::TRANSIENT_ATTACHMENT;
        }
        assert_eq!(t.texture.usage(), expected, "slot {}", slot.slot);
    }
}
