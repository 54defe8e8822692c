//! The frame as an egui texture: the executor's output is copied into a texture of the
//! editor's own on the shared device, registered with egui-wgpu once per size.

use kiln_render::Gpu;

pub struct Display {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    pub id: egui::TextureId,
    pub size: (u32, u32),
    format: wgpu::TextureFormat,
}

/// Formats a copy can show directly: egui-wgpu samples them as sRGB-encoded colour.
pub fn shows_directly(format: wgpu::TextureFormat) -> bool {
    matches!(format, wgpu::TextureFormat::Rgba8UnormSrgb)
}

impl Display {
    /// Copy `source` (mip 0, layer 0) into the display texture, making it at the source's
    /// size and format first. Returns the texture egui draws.
    pub fn show(
        slot: &mut Option<Display>,
        renderer: &mut egui_wgpu::Renderer,
        gpu: &Gpu,
        source: &wgpu::Texture,
    ) -> Result<egui::TextureId, String> {
        let format = source.format();
        if !shows_directly(format) {
            return Err(format!(
                "a {format:?} texture needs the preview conversion to be shown"
            ));
        }
        let size = (source.width(), source.height());
        let stale = slot
            .as_ref()
            .is_none_or(|d| d.size != size || d.format != format);
        if stale {
            let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
                label: Some("editor viewport"),
                size: wgpu::Extent3d {
                    width: size.0,
                    height: size.1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            });
            let view = texture.create_view(&Default::default());
            let id = match slot.take() {
                Some(old) => {
                    renderer.update_egui_texture_from_wgpu_texture(
                        &gpu.device,
                        &view,
                        wgpu::FilterMode::Nearest,
                        old.id,
                    );
                    old.id
                }
                None => {
                    renderer.register_native_texture(&gpu.device, &view, wgpu::FilterMode::Nearest)
                }
            };
            *slot = Some(Display {
                texture,
                view,
                id,
                size,
                format,
            });
        }
        let display = slot.as_ref().expect("made above");
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("editor viewport copy"),
            });
        encoder.copy_texture_to_texture(
            source.as_image_copy(),
            display.texture.as_image_copy(),
            wgpu::Extent3d {
                width: size.0,
                height: size.1,
                depth_or_array_layers: 1,
            },
        );
        gpu.queue.submit([encoder.finish()]);
        let _ = &display.view;
        Ok(display.id)
    }
}
