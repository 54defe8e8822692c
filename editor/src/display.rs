//! The frame as an egui texture: the shown texture (the output, or a captured
//! intermediate of any format) is drawn by kiln-render's preview conversion into an
//! `Rgba8Unorm` texture of the editor's own on the shared device, registered with
//! egui-wgpu once per size. egui takes a texture's values as sRGB-encoded, which is what
//! the preview's sRGB encoding writes.

use kiln_render::Gpu;
use kiln_render::preview::{Preview, PreviewSettings};

pub struct Display {
    /// A copy of a source that cannot be bound for sampling (the output target).
    staging: Option<wgpu::Texture>,
    target: wgpu::Texture,
    view: wgpu::TextureView,
    pub id: egui::TextureId,
    pub size: (u32, u32),
}

fn make(
    gpu: &Gpu,
    size: (u32, u32),
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
    label: &str,
) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d {
            width: size.0,
            height: size.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

impl Display {
    /// Draw `source` (mip 0, layer or slice 0) with `settings` into the display texture,
    /// making it at the source's size first. Returns the texture egui draws.
    pub fn show(
        slot: &mut Option<Display>,
        renderer: &mut egui_wgpu::Renderer,
        gpu: &Gpu,
        preview: &Preview,
        source: &wgpu::Texture,
        settings: &PreviewSettings,
    ) -> Result<egui::TextureId, String> {
        let size = (source.width(), source.height());
        let needs_staging = !source
            .usage()
            .contains(wgpu::TextureUsages::TEXTURE_BINDING);
        let stale = slot.as_ref().is_none_or(|d| {
            d.size != size
                || d.staging.is_some() != needs_staging
                || d.staging
                    .as_ref()
                    .is_some_and(|s| s.format() != source.format())
        });
        if stale {
            let target = make(
                gpu,
                size,
                wgpu::TextureFormat::Rgba8Unorm,
                wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::COPY_SRC,
                "editor viewport",
            );
            let staging = needs_staging.then(|| {
                make(
                    gpu,
                    size,
                    source.format(),
                    wgpu::TextureUsages::COPY_DST
                        | wgpu::TextureUsages::TEXTURE_BINDING
                        | wgpu::TextureUsages::COPY_SRC,
                    "editor viewport source",
                )
            });
            let view = target.create_view(&Default::default());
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
                staging,
                target,
                view,
                id,
                size,
            });
        }
        let display = slot.as_ref().expect("made above");
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("editor viewport"),
            });
        let read = match &display.staging {
            Some(staging) => {
                encoder.copy_texture_to_texture(
                    source.as_image_copy(),
                    staging.as_image_copy(),
                    wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                );
                staging
            }
            None => source,
        };
        preview.convert(&gpu.device, &mut encoder, read, settings, &display.view)?;
        gpu.queue.submit([encoder.finish()]);
        Ok(display.id)
    }

    /// The texture the pixel readout reads: what the preview was drawn from.
    pub fn source<'t>(&'t self, source: &'t wgpu::Texture) -> &'t wgpu::Texture {
        self.staging.as_ref().unwrap_or(source)
    }

    /// The displayed image, for tests: what egui draws.
    pub fn target(&self) -> &wgpu::Texture {
        &self.target
    }
}
