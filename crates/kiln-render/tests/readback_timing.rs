//! Readback and pass timing on a real adapter.

use kiln_render::Gpu;
use kiln_render::readback::read_texture;
use kiln_render::timing::PassTimer;

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

fn cleared(
    gpu: &Gpu,
    format: wgpu::TextureFormat,
    color: wgpu::Color,
    timer: Option<&PassTimer>,
) -> wgpu::Texture {
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("test target"),
        size: wgpu::Extent3d {
            width: 67,
            height: 13,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    {
        let _pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("clear"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(color),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: timer.map(|t| wgpu::RenderPassTimestampWrites {
                query_set: &t.query_sets()[0],
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
            occlusion_query_set: None,
            multiview_mask: None,
        });
    }
    if let Some(t) = timer {
        t.resolve(&mut encoder, 1);
    }
    gpu.queue.submit([encoder.finish()]);
    texture
}

#[test]
fn reads_back_every_pixel_with_odd_row_lengths() {
    let gpu = gpu();
    let t = cleared(
        &gpu,
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::Color {
            r: 1.0,
            g: 0.0,
            b: 0.5,
            a: 1.0,
        },
        None,
    );
    let img = read_texture(&gpu, &t).unwrap();
    assert_eq!(
        (img.width, img.height, img.bytes.len()),
        (67, 13, 67 * 13 * 4)
    );
    let rgba = img.to_rgba8().unwrap();
    assert!(
        rgba.chunks_exact(4)
            .all(|p| p[0] == 255 && p[1] == 0 && (p[2] == 127 || p[2] == 128) && p[3] == 255)
    );
}

#[test]
fn hdr_targets_read_back_as_halves() {
    let gpu = gpu();
    let t = cleared(
        &gpu,
        wgpu::TextureFormat::Rgba16Float,
        wgpu::Color {
            r: 2.5,
            g: -1.0,
            b: 0.25,
            a: 1.0,
        },
        None,
    );
    let img = read_texture(&gpu, &t).unwrap();
    let c = |i: usize| {
        kiln_render::readback::f16_to_f32(u16::from_le_bytes([
            img.bytes[2 * i],
            img.bytes[2 * i + 1],
        ]))
    };
    assert_eq!((c(0), c(1), c(2), c(3)), (2.5, -1.0, 0.25, 1.0));
}

#[test]
fn passes_are_timed_when_the_adapter_has_timestamps() {
    let gpu = gpu();
    if gpu.info.name.contains("llvmpipe") {
        assert!(gpu.timestamps, "lavapipe has timestamp queries");
    }
    let Some(timer) = PassTimer::new(&gpu, 1) else {
        assert!(
            !gpu.timestamps,
            "timestamps were reported but no timer was made"
        );
        return;
    };
    cleared(
        &gpu,
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::Color::BLACK,
        Some(&timer),
    );
    let ms = timer.read_ms(&gpu, 1);
    assert_eq!(ms.len(), 1);
    assert!(
        ms[0].is_finite() && ms[0] >= 0.0 && ms[0] < 1000.0,
        "{ms:?}"
    );
}
