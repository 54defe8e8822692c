//! What the compiler accepts, wgpu accepts: for every format × dimension × sample count ×
//! use, a graph is compiled, and where it compiles its plan is realized on the adapter
//! (lavapipe in CI) inside a validation error scope, with a resolve recorded for the
//! resolve cases. Any wgpu error there is a rule the compiler is missing.

use kiln_graph::formats::{FORMATS, format_name};
use kiln_graph::{CompileOptions, compile_text};
use kiln_render::Gpu;
use kiln_render::realize::realize;

/// How the texture `t` is written; every case then samples it in `present`.
#[derive(Clone, Copy, Debug)]
enum Use {
    Color,
    Depth,
    Storage,
    /// `ms` (with the samples) is resolved into `t` (single-sampled).
    Resolve,
}

fn graph(format: &str, slices: &str, samples: u32, use_: Use) -> String {
    let (resources, writer) = match use_ {
        Use::Color => (
            format!(
                r#""t": Texture(format: {format}, size: Fixed(16, 16){slices}, samples: {samples}),"#
            ),
            r#"Pass(name: "w", kind: "fullscreen", shader: "w.wgsl", writes: {"t": Color(DontCare)}),"#,
        ),
        Use::Depth => (
            format!(
                r#""t": Texture(format: {format}, size: Fixed(16, 16){slices}, samples: {samples}),"#
            ),
            r#"Pass(name: "w", kind: "depth_prepass", writes: {"t": Depth(Clear(0.0))}),"#,
        ),
        Use::Storage => (
            format!(
                r#""t": Texture(format: {format}, size: Fixed(16, 16){slices}, samples: {samples}),"#
            ),
            r#"Pass(name: "w", kind: "compute", shader: "w.wgsl", writes: {"t": StorageWrite}),"#,
        ),
        Use::Resolve => (
            format!(
                r#""ms": Texture(format: {format}, size: Fixed(16, 16){slices}, samples: {samples}), "t": Texture(format: {format}, size: Fixed(16, 16){slices}),"#
            ),
            r#"Pass(name: "w", kind: "fullscreen", shader: "w.wgsl", writes: {"ms": Color(DontCare), "t": Resolve}),"#,
        ),
    };
    format!(
        r#"Graph(name: "a", output: "ldr", resources: {{{resources} "ldr": Texture(format: Rgba8Unorm, size: Fixed(16, 16))}}, passes: [
            {writer}
            Pass(name: "present", kind: "fullscreen", shader: "p.wgsl", reads: {{"t": Sampled}}, writes: {{"ldr": Color(DontCare)}}),
        ])"#
    )
}

#[test]
fn every_texture_the_compiler_accepts_wgpu_creates() {
    let gpu = Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    let device = &gpu.device;
    let mut accepted = 0;
    let mut refused_by_wgpu = Vec::new();
    for &format in FORMATS {
        let name = format_name(format);
        for slices in ["", ", slices: 4"] {
            for samples in [1, 4] {
                for use_ in [Use::Color, Use::Depth, Use::Storage, Use::Resolve] {
                    let text = graph(name, slices, samples, use_);
                    let (plan, _, _) =
                        compile_text("a.graph.ron", &text, &CompileOptions::default());
                    let Some(plan) = plan else { continue };
                    accepted += 1;
                    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
                    let realized = realize(device, &plan, None);
                    if let Use::Resolve = use_ {
                        let texture = |n: &str| {
                            let r = plan.resources.iter().find(|r| &*r.name == n).unwrap();
                            &realized.physical[r.physical_slot.unwrap() as usize].texture
                        };
                        let (ms, t) = (
                            texture("ms").create_view(&Default::default()),
                            texture("t").create_view(&Default::default()),
                        );
                        let mut encoder = device.create_command_encoder(&Default::default());
                        drop(encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                                view: &ms,
                                depth_slice: None,
                                resolve_target: Some(&t),
                                ops: wgpu::Operations {
                                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                                    store: wgpu::StoreOp::Discard,
                                },
                            })],
                            ..Default::default()
                        }));
                        gpu.queue.submit([encoder.finish()]);
                    }
                    if let Some(e) = pollster::block_on(scope.pop()) {
                        refused_by_wgpu.push(format!("{name}{slices} ×{samples} {use_:?}: {e}"));
                    }
                }
            }
        }
    }
    println!("{accepted} combinations accepted by the compiler");
    assert!(accepted > 100, "only {accepted} combinations compiled");
    assert!(
        refused_by_wgpu.is_empty(),
        "the compiler accepts what wgpu refuses:\n{}",
        refused_by_wgpu.join("\n")
    );
}
